//! Progress of long analyses: the study library's trait, implemented by the front ends (the
//! `freeplay` program's progress bars, the Python package's callback); the library only
//! reports.

pub use studies::progress::{NoProgress, Progress};
