//! LCO detection during time integration (thesis §3.3, Eq. 15) on known limit cycles, and a
//! decaying motion that must not be reported as an LCO.

use faer::Mat;
use henon::{
    intervals, AffineSystem, ButcherTableau, ExactAffine, Integrator, LcoSettings, Observer,
    PiecewiseSystem, Rhs, RkHenon, Settings, StopReason, Surface,
};

/// Freeplay oscillator with negative damping inside the gap (`ẍ = 2μ ẋ` for `|x| < δ`) and
/// positive damping outside (`ẍ + 2ζω ẋ + ω²(x ∓ δ) = 0`): small motions grow in the gap,
/// large ones decay outside, so a stable symmetric LCO exists.
fn self_excited_freeplay(mu: f64) -> AffineSystem {
    let (w, zeta, delta) = (1.0, 0.05, 0.5);
    let outside = Mat::from_fn(2, 2, |i, j| match (i, j) {
        (0, 1) => 1.0,
        (1, 0) => -w * w,
        (1, 1) => -2.0 * zeta * w,
        _ => 0.0,
    });
    let gap = Mat::from_fn(2, 2, |i, j| match (i, j) {
        (0, 1) => 1.0,
        (1, 1) => 2.0 * mu,
        _ => 0.0,
    });
    AffineSystem::new(
        vec![
            (outside.clone(), vec![0.0, -w * w * delta]),
            (gap, vec![0.0, 0.0]),
            (outside, vec![0.0, w * w * delta]),
        ],
        vec![
            Surface::coordinate(0, -delta).unwrap(),
            Surface::coordinate(0, delta).unwrap(),
        ],
        intervals(),
    )
    .unwrap()
}

fn lco_settings(dt: f64, t_end: f64) -> Settings {
    Settings::new(dt, t_end)
        .unwrap()
        .with_lco(LcoSettings::new(0, 0))
        .with_event_recording(false)
}

#[test]
fn self_excited_freeplay_lco_is_detected_by_rk4_henon_and_exact_alike() {
    let sys = self_excited_freeplay(0.05);
    let obs = [Observer::extremes(0, 1)];
    let x0 = [0.0, 0.3];
    let exact = ExactAffine::new(&sys)
        .unwrap()
        .integrate(0.0, &x0, &lco_settings(0.05, 1e5), &obs)
        .unwrap();
    let rk = RkHenon::new(&sys, ButcherTableau::rk4())
        .integrate(0.0, &x0, &lco_settings(0.01, 1e5), &obs)
        .unwrap();
    let (StopReason::Lco(le), StopReason::Lco(lr)) = (&exact.stop, &rk.stop) else {
        panic!("no LCO: exact {:?}, rk {:?}", exact.stop, rk.stop);
    };
    eprintln!("exact: {le:?}\nrk4:   {lr:?}");
    for l in [le, lr] {
        // Symmetric freeplay gives a symmetric LCO: one maximum and one minimum per period.
        assert_eq!(l.extremes_per_period, 2);
        assert_eq!(l.package_len, 50);
        assert!(l.detector < 1e-10);
        assert!(
            (l.max + l.min).abs() < 1e-9,
            "asymmetric: {} {}",
            l.max,
            l.min
        );
        assert!(l.max > 0.5, "the LCO leaves the gap");
        assert!((l.frequency * l.period - 1.0).abs() < 1e-15);
    }
    // Stopped early, long before the end time.
    assert!(exact.t < 1e4 && rk.t < 1e4);
    // RK4 at Δt = 0.01 against the exact solution: amplitude and period to RK accuracy.
    assert!((le.max - lr.max).abs() < 1e-7, "{} vs {}", le.max, lr.max);
    assert!(
        (le.period - lr.period).abs() < 1e-7,
        "{} vs {}",
        le.period,
        lr.period
    );
}

#[test]
fn decaying_freeplay_oscillator_reports_no_lco() {
    // Positive damping in the gap too: the motion decays and finally stays inside the gap.
    let sys = self_excited_freeplay(-0.05);
    let obs = [Observer::extremes(0, 1)];
    for out in [
        ExactAffine::new(&sys)
            .unwrap()
            .integrate(0.0, &[0.0, 2.0], &lco_settings(0.05, 2000.0), &obs)
            .unwrap(),
        RkHenon::new(&sys, ButcherTableau::rk4())
            .integrate(0.0, &[0.0, 2.0], &lco_settings(0.02, 2000.0), &obs)
            .unwrap(),
    ] {
        assert_eq!(out.stop, StopReason::EndTime);
        assert_eq!(out.t, 2000.0);
        assert_eq!(out.region, 1, "at rest in the gap");
    }
}

#[test]
fn van_der_pol_period_matches_the_literature_value() {
    // ẍ − μ(1 − x²)ẋ + x = 0 with μ = 1 has the period T = 6.663286859323130 (e.g. the value
    // tabulated by Grasman, "Asymptotic methods for relaxation oscillations", 1987).
    let vdp = |_t: f64, x: &[f64], f: &mut [f64]| {
        f[0] = x[1];
        f[1] = (1.0 - x[0] * x[0]) * x[1] - x[0];
    };
    let regions: Vec<Box<dyn Rhs + Send + Sync>> = vec![Box::new(vdp)];
    let sys = PiecewiseSystem::new(2, regions, vec![], intervals()).unwrap();
    let obs = [Observer::extremes(0, 1)];
    let out = RkHenon::new(&sys, ButcherTableau::rk5())
        .integrate(0.0, &[0.5, 0.0], &lco_settings(0.005, 1e4), &obs)
        .unwrap();
    let StopReason::Lco(l) = out.stop else {
        panic!("no LCO: {:?}", out.stop);
    };
    eprintln!("van der Pol: {l:?}");
    assert_eq!(l.extremes_per_period, 2);
    assert!(
        (l.period - 6.663_286_859_323_13).abs() < 1e-8,
        "period {}",
        l.period
    );
    assert!(
        (l.max - 2.008_619_860_874_5).abs() < 1e-6,
        "amplitude {}",
        l.max
    );
}
