//! `integration`: App. B's error metric (relative RMS of the difference), the phase lag of
//! Fig. 7 and 8b from upward zero crossings, log-log slopes and the step reaching an error.

use super::methods::Run;

/// The error metric of the module doc over the samples of `a` and `reference` at common times
/// (two-pointer merge, times equal to 1e-7 s); `None` without common samples or when either
/// run stopped early.
pub fn rms_rel(a: &Run, reference: &Run) -> Option<f64> {
    if a.stopped_early || reference.stopped_early {
        return None;
    }
    let (mut i, mut j) = (0, 0);
    let (mut num, mut den, mut count) = (0.0, 0.0, 0usize);
    let (sa, sr) = (&a.samples, &reference.samples);
    while i < sa.len() && j < sr.len() {
        let d = sa[i].0 - sr[j].0;
        if d.abs() <= 1e-7 {
            num += (sa[i].1 - sr[j].1).powi(2);
            den += sr[j].1.powi(2);
            count += 1;
            i += 1;
            j += 1;
        } else if d < 0.0 {
            i += 1;
        } else {
            j += 1;
        }
    }
    (count > 0 && den > 0.0).then(|| (num / den).sqrt())
}

/// Times of the upward zero crossings of β (linear interpolation between samples).
pub fn upward_zero_crossings(samples: &[(f64, f64)]) -> Vec<f64> {
    samples
        .windows(2)
        .filter(|w| w[0].1 < 0.0 && w[1].1 >= 0.0)
        .map(|w| {
            let ((t0, b0), (t1, b1)) = (w[0], w[1]);
            t0 + (-b0) / (b1 - b0) * (t1 - t0)
        })
        .collect()
}

/// Phase lag `(t_ref,k, lag_k [deg])` of `a` behind `reference` at every paired upward zero
/// crossing (module doc).
pub fn phase_lag(a: &Run, reference: &Run) -> Vec<(f64, f64)> {
    let ta = upward_zero_crossings(&a.samples);
    let tr = upward_zero_crossings(&reference.samples);
    let m = ta.len().min(tr.len());
    (0..m)
        .filter_map(|k| {
            let period = if k + 1 < tr.len() {
                tr[k + 1] - tr[k]
            } else if k > 0 {
                tr[k] - tr[k - 1]
            } else {
                return None;
            };
            (period > 0.0).then(|| (tr[k], 360.0 * (ta[k] - tr[k]) / period))
        })
        .collect()
}

/// Least-squares slope of `ln y` against `ln x`.
pub fn loglog_slope(points: &[(f64, f64)]) -> Option<f64> {
    let p: Vec<(f64, f64)> = points
        .iter()
        .filter(|(x, y)| *x > 0.0 && *y > 0.0)
        .map(|(x, y)| (x.ln(), y.ln()))
        .collect();
    if p.len() < 2 {
        return None;
    }
    let n = p.len() as f64;
    let mx = p.iter().map(|q| q.0).sum::<f64>() / n;
    let my = p.iter().map(|q| q.1).sum::<f64>() / n;
    let sxx: f64 = p.iter().map(|q| (q.0 - mx).powi(2)).sum();
    let sxy: f64 = p.iter().map(|q| (q.0 - mx) * (q.1 - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// The step at which the error curve `(dt, e)` first reaches `target` going down from the
/// largest step, interpolated log-log between the bracketing points; extrapolated from the
/// last two points when the curve never reaches it (second value `true`).
pub fn dt_for_error(curve: &[(f64, f64)], target: f64) -> Option<(f64, bool)> {
    let mut c: Vec<(f64, f64)> = curve
        .iter()
        .copied()
        .filter(|(d, e)| *d > 0.0 && *e > 0.0)
        .collect();
    c.sort_by(|a, b| b.0.total_cmp(&a.0));
    let interp = |p: (f64, f64), q: (f64, f64)| {
        let s = (target.ln() - p.1.ln()) / (q.1.ln() - p.1.ln());
        (p.0.ln() + s * (q.0.ln() - p.0.ln())).exp()
    };
    if c.first()?.1 <= target {
        return Some((c[0].0, false));
    }
    for w in c.windows(2) {
        if w[1].1 <= target {
            return Some((interp(w[0], w[1]), false));
        }
    }
    let k = c.len();
    (k >= 2 && c[k - 1].1 < c[k - 2].1).then(|| (interp(c[k - 2], c[k - 1]), true))
}
