//! Progress of long runs on stderr: a bar with the current stage, its elapsed time and, for
//! counted stages (sweeps), points done out of the total.
//!
//! On a terminal the bar redraws in place (indicatif); when stderr is not a terminal (CI, a
//! pipe, a log file) each stage is one plain line `[<prefix> <seconds> s] <stage>` instead, so
//! logs stay readable. `quiet` silences both. The counting is atomic, so sweeps running on
//! several rayon threads tick the same bar; ticks never influence results.

use std::io::IsTerminal;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// A stage display for one run (e.g. one reproduction target).
#[derive(Debug)]
pub struct Progress {
    prefix: String,
    bar: Option<ProgressBar>,
    log: bool,
    start: Instant,
}

impl Progress {
    /// A display labelled `prefix`; nothing is shown when `quiet`.
    pub fn new(prefix: &str, quiet: bool) -> Self {
        let terminal = std::io::stderr().is_terminal();
        let bar = (!quiet && terminal).then(|| {
            let b = ProgressBar::with_draw_target(Some(0), ProgressDrawTarget::stderr());
            b.set_prefix(prefix.to_string());
            b.enable_steady_tick(std::time::Duration::from_millis(200));
            b
        });
        Self {
            prefix: prefix.to_string(),
            bar,
            log: !quiet && !terminal,
            start: Instant::now(),
        }
    }

    /// A display that shows nothing (library use, tests).
    pub fn hidden() -> Self {
        Self::new("", true)
    }

    /// Seconds since the display was created.
    pub fn elapsed(&self) -> f64 {
        self.start.elapsed().as_secs_f64()
    }

    /// Starts an uncounted stage.
    pub fn stage(&self, msg: &str) {
        self.stage_counted(msg, 0);
    }

    /// Starts a stage of `total` counted units (e.g. sweep points over all branches).
    pub fn stage_counted(&self, msg: &str, total: u64) {
        if let Some(b) = &self.bar {
            let template = if total > 0 {
                "{spinner} {prefix} [{elapsed_precise}] {msg} {bar:30} {pos}/{len}"
            } else {
                "{spinner} {prefix} [{elapsed_precise}] {msg}"
            };
            if let Ok(style) = ProgressStyle::with_template(template) {
                b.set_style(style);
            }
            b.set_length(total);
            b.set_position(0);
            b.set_message(msg.to_string());
        }
        if self.log {
            eprintln!("[{} {:6.2} s] {msg}", self.prefix, self.elapsed());
        }
    }

    /// One unit of the current stage done.
    pub fn tick(&self) {
        if let Some(b) = &self.bar {
            b.inc(1);
        }
    }

    /// A sweep progress callback (`studies::sweep`'s `(done, total)` form) that ticks.
    pub fn ticker(&self) -> impl Fn(usize, usize) + Sync + '_ {
        move |_, _| self.tick()
    }

    /// A final line (kept on a terminal, printed when logging).
    pub fn finish(&self, msg: &str) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
        if self.log || self.bar.is_some() {
            eprintln!("[{} {:6.2} s] {msg}", self.prefix, self.elapsed());
        }
    }
}
