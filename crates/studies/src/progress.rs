//! Progress of long runs as a trait the front ends implement: a run reports its stages
//! (`start`, with the number of counted steps if it has any), its steps (`inc`) and lines worth
//! keeping in a log (`note`); how that is shown — progress bars on a terminal, plain lines in a
//! log, a Python callback, nothing — is the front end's business.
//!
//! The libraries (this crate, `scenario`, the reproductions' library) only call the trait, so
//! none of them compiles a terminal library; the programs (`freeplay`, the `reproduce`
//! binary) implement it with progress bars. The trait is `Sync`: sweeps running on several
//! rayon threads report steps to the same display; reports never influence results.

/// Progress of long analyses (a sweep's points, a section run, a reproduction's stages).
pub trait Progress: Sync {
    /// A new stage (an analysis, a step of a reproduction) named `name` begins, with `total`
    /// counted steps (`0`: the stage is not counted).
    fn start(&self, name: &str, total: u64);
    /// `n` more steps of the current stage are done.
    fn inc(&self, n: u64);
    /// The current stage is done.
    fn finish(&self);
    /// A line of progress worth keeping in a log (a map's finished case); by default
    /// dropped.
    fn note(&self, _line: &str) {}
    /// An uncounted stage: [`Progress::start`] with no steps.
    fn stage(&self, name: &str) {
        self.start(name, 0);
    }
}

/// No progress reporting (library use, tests).
#[derive(Debug, Clone, Copy, Default)]
pub struct NoProgress;

impl Progress for NoProgress {
    fn start(&self, _: &str, _: u64) {}
    fn inc(&self, _: u64) {}
    fn finish(&self) {}
}

/// A sweep progress callback (`studies::sweep`'s `(done, total)` form) that advances `progress`
/// by one step per point.
pub fn ticker(progress: &dyn Progress) -> impl Fn(usize, usize) + Sync + '_ {
    move |_, _| progress.inc(1)
}
