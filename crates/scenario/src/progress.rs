//! Progress of long analyses, as a trait the front ends implement (the `freeplay` program with
//! progress bars, the Python package with its callback); the library only reports.

/// Progress of long analyses (a sweep's points, a section run); implemented by the program
/// with progress bars.
pub trait Progress: Sync {
    /// A new analysis with `total` steps begins.
    fn start(&self, name: &str, total: u64);
    /// `n` more steps are done.
    fn inc(&self, n: u64);
    /// The analysis is done.
    fn finish(&self);
    /// A line of progress worth keeping in a log (a map's finished case); by default
    /// dropped.
    fn note(&self, _line: &str) {}
}

/// No progress reporting.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoProgress;

impl Progress for NoProgress {
    fn start(&self, _: &str, _: u64) {}
    fn inc(&self, _: u64) {}
    fn finish(&self) {}
}
