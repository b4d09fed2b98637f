//! Progress reporting (`studies::progress`): stages and ticks reach the implementation, also
//! from several threads.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

use studies::progress::{ticker, NoProgress, Progress};

/// Records what a run reports.
#[derive(Default)]
struct Log {
    stages: Mutex<Vec<(String, u64)>>,
    steps: AtomicU64,
}

impl Progress for Log {
    fn start(&self, name: &str, total: u64) {
        self.stages.lock().unwrap().push((name.to_string(), total));
    }
    fn inc(&self, n: u64) {
        self.steps.fetch_add(n, Ordering::Relaxed);
    }
    fn finish(&self) {}
}

/// A stage is an uncounted start, and the ticker counts one step per sweep point, also
/// from several threads at once.
#[test]
fn stages_and_ticks_reach_the_implementation() {
    let log = Log::default();
    let p: &dyn Progress = &log;
    p.stage("figures");
    p.start("sweep", 40);
    let tick = ticker(p);
    std::thread::scope(|s| {
        for _ in 0..4 {
            s.spawn(|| (0..10).for_each(|i| tick(i, 10)));
        }
    });
    assert_eq!(
        *log.stages.lock().unwrap(),
        vec![("figures".to_string(), 0), ("sweep".to_string(), 40)]
    );
    assert_eq!(log.steps.load(Ordering::Relaxed), 40);
    NoProgress.note("dropped");
}
