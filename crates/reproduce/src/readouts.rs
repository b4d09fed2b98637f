//! Read-outs of sweep results shared by the `ch3` and `ch5` targets: 0/1 claim records,
//! monotonicity along a parameter, contiguous runs of a property. No computation of their own.

use super::{record, ReproError};
use studies::report::Record;

/// 1 when `b` holds, 0 otherwise.
pub fn flag(b: bool) -> f64 {
    f64::from(u8::from(b))
}

/// A 0/1 record of a claim the thesis asserts (thesis value 1; ours 0 when it fails).
pub(crate) fn claim(id: &str, source: &str, holds: bool) -> Result<Record, ReproError> {
    record(id, source, Some(1.0), flag(holds), "bool")
}

/// Whether `ys` (at least two values, in parameter order) never rises (`decreasing`) or never
/// falls (otherwise) by more than `tol`.
pub fn monotone(ys: &[f64], decreasing: bool, tol: f64) -> bool {
    ys.len() >= 2
        && ys.windows(2).all(|w| {
            if decreasing {
                w[1] <= w[0] + tol
            } else {
                w[1] >= w[0] - tol
            }
        })
}

/// The longest run of consecutive `true` flags (the first of equally long ones), if any.
pub fn longest_run(flags: &[bool]) -> Option<std::ops::Range<usize>> {
    let (mut best, mut start) = (0..0, None::<usize>);
    for (i, &b) in flags.iter().chain(std::iter::once(&false)).enumerate() {
        match (b, start) {
            (true, None) => start = Some(i),
            (false, Some(s0)) => {
                if i - s0 > best.len() {
                    best = s0..i;
                }
                start = None;
            }
            _ => {}
        }
    }
    (!best.is_empty()).then_some(best)
}

/// The fraction of `flags` that hold (0 when empty).
pub fn fraction(flags: impl IntoIterator<Item = bool>) -> f64 {
    let (n, k) = flags
        .into_iter()
        .fold((0usize, 0usize), |(n, k), b| (n + 1, k + usize::from(b)));
    if n == 0 {
        0.0
    } else {
        k as f64 / n as f64
    }
}
