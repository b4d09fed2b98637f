//! The classification of a point from its extremes (`studies::sweep`: periodicity, growth and
//! drift), checked on synthetic sequences with known answers.

use studies::sweep::{drifting, growing, periodicity};

/// Known answers of [`periodicity`]: an exactly periodic sequence (period 4), an LCO still
/// converging (a geometric transient on top), and a quasi-periodic one (two incommensurate
/// frequencies).
#[test]
fn periodicity_tells_slow_lcos_from_quasi_periodic_motion() {
    let base = [1.0, -0.5, 0.7, -0.9];
    let periodic: Vec<f64> = (0..80).map(|i| base[i % 4]).collect();
    let p = periodicity(&periodic).unwrap();
    assert_eq!((p.extremes_per_period, p.residual), (4, 0.0));
    let converging: Vec<f64> = (0..80)
        .map(|i| base[i % 4] * (1.0 + 1e-5 * 0.9f64.powi(i as i32)))
        .collect();
    let c = periodicity(&converging).unwrap();
    assert_eq!(c.extremes_per_period, 4);
    assert!(c.residual < 1e-5, "{c:?}");
    let golden = 0.5 * (5f64.sqrt() - 1.0);
    let qp: Vec<f64> = (0..400)
        .map(|i| (i as f64).sin() + 0.5 * (2.0 * std::f64::consts::PI * golden * i as f64).sin())
        .collect();
    let q = periodicity(&qp).unwrap();
    assert!(q.residual > 1e-2, "{q:?}");
    assert!(periodicity(&[1.0; 10]).is_none());
    assert!(periodicity(&periodic[..5]).is_none());
}

/// The envelope tests on known signals: a growing sine, a converging one (amplitude
/// approaching its limit from below, as an LCO building up at the end of a 70 s run), a
/// steady sine with an offset, a ramp with a small ripple.
#[test]
fn growth_and_drift_are_told_from_steady_motion() {
    let sine = |a: &dyn Fn(f64) -> f64, m: &dyn Fn(f64) -> f64| -> Vec<f64> {
        (0..4000)
            .map(|i| {
                let t = i as f64 * 1e-2;
                m(t) + a(t) * (2.0 * std::f64::consts::PI * 2.0 * t).sin()
            })
            .collect()
    };
    let grow = sine(&|t| (0.05 * t).exp(), &|_| 0.0);
    assert!(growing(&grow) && !drifting(&grow));
    // Beats of two close frequencies: the envelope rises and falls within the span.
    let beats: Vec<f64> = (0..4000)
        .map(|i| {
            let t = i as f64 * 1e-2;
            (2.0 * std::f64::consts::PI * 2.0 * t).sin()
                + 0.8 * (2.0 * std::f64::consts::PI * 2.07 * t).sin()
        })
        .collect();
    assert!(!growing(&beats));
    let converging = sine(&|t| 1.0 - 0.5 * (-0.05 * (t + 50.0)).exp(), &|_| 0.0);
    assert!(!growing(&converging) && !drifting(&converging));
    let steady = sine(&|_| 1.0, &|_| 3.0);
    assert!(!growing(&steady) && !drifting(&steady));
    let ramp = sine(&|_| 1e-3, &|t| -0.01 * t);
    assert!(drifting(&ramp) && !growing(&ramp));
    assert!(!growing(&[1.0; 4]) && !drifting(&[1.0; 4]));
}
