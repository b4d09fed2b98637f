//! The flow map's Jacobian (matrix exponentials and saltation matrices) against central
//! finite differences of the flow map, with rate jumps (`S ≠ I`) and kinks (`S = I`).

#![allow(non_snake_case)]

use crate::common;

use faer::Mat;
use henon::{AffineSystem, PiecewiseAffine, Switching};
use orbits::FlowMap;

fn fd_jacobian(fm: &mut FlowMap<'_, AffineSystem>, x0: &[f64], t: f64, h: f64) -> Mat<f64> {
    let n = x0.len();
    let mut J = Mat::<f64>::zeros(n, n);
    for j in 0..n {
        let mut xp = x0.to_vec();
        let mut xm = x0.to_vec();
        xp[j] += h;
        xm[j] -= h;
        let fp = fm.flow(&xp, t, false).unwrap().x;
        let fmn = fm.flow(&xm, t, false).unwrap().x;
        for i in 0..n {
            J[(i, j)] = (fp[i] - fmn[i]) / (2.0 * h);
        }
    }
    J
}

fn max_diff(a: &Mat<f64>, b: &Mat<f64>) -> f64 {
    let mut d = 0.0f64;
    for i in 0..a.nrows() {
        for j in 0..a.ncols() {
            d = d.max((a[(i, j)] - b[(i, j)]).abs());
        }
    }
    d
}

/// The product of the segment exponentials alone (no saltation), for the negative check.
fn without_saltation(sys: &AffineSystem, flow: &orbits::Flow, t: f64) -> Mat<f64> {
    let n = sys.n_states();
    let mut J = Mat::<f64>::identity(n, n);
    let mut t_prev = 0.0;
    let mut region = flow.start_region;
    let mut times: Vec<(f64, usize)> = flow.crossings.iter().map(|c| (c.t, c.to)).collect();
    times.push((t, usize::MAX));
    for (tc, to) in times {
        let a = sys.matrix(region);
        let E = henon::expm(Mat::from_fn(n, n, |i, j| a[(i, j)] * (tc - t_prev)).as_ref()).unwrap();
        J = &E * &J;
        t_prev = tc;
        region = to;
    }
    J
}

#[test]
fn monodromy_matches_finite_differences_where_the_rate_jumps() {
    // Damping switches at |x| = 1: the rate jumps by 2Δζ·v on the surface, so S ≠ I.
    let sys = common::damping_switch(-0.1, 0.3);
    let mut fm = FlowMap::new(&sys, 0.05, 1e6).unwrap();
    let x0 = [0.3, 1.4];
    let t = 9.0;
    let flow = fm.flow(&x0, t, true).unwrap();
    assert!(
        flow.crossings.len() >= 4,
        "crossings: {}",
        flow.crossings.len()
    );
    let J = flow.jacobian.clone().unwrap();
    let fd = fd_jacobian(&mut fm, &x0, t, 1e-6);
    let err = max_diff(&J, &fd);
    assert!(err < 1e-7, "exact vs FD: {err:e}");
    // Leaving the saltation matrices out is detectably wrong.
    let plain = without_saltation(&sys, &flow, t);
    let err_plain = max_diff(&plain, &fd);
    assert!(err_plain > 1e-2, "without saltation: {err_plain:e}");
    // det J = exp(∫ tr A) · Π (w·f⁺)/(w·f⁻) (Liouville with the saltation determinants).
    let mut log_det = 0.0;
    let mut t_prev = 0.0;
    let mut region = flow.start_region;
    for c in &flow.crossings {
        log_det += -2.0 * zeta_of(region) * (c.t - t_prev);
        let (fm_, fp_) = (rate(&sys, c.from, &c.x), rate(&sys, c.to, &c.x));
        log_det += (fp_[0] / fm_[0]).ln();
        t_prev = c.t;
        region = c.to;
    }
    log_det += -2.0 * zeta_of(region) * (t - t_prev);
    let det = J[(0, 0)] * J[(1, 1)] - J[(0, 1)] * J[(1, 0)];
    assert!(
        (det / log_det.exp() - 1.0).abs() < 1e-11,
        "{det} vs {}",
        log_det.exp()
    );
}

fn zeta_of(region: usize) -> f64 {
    if region == 1 {
        -0.1
    } else {
        0.3
    }
}

fn rate(sys: &AffineSystem, r: usize, x: &[f64]) -> Vec<f64> {
    let a = sys.matrix(r);
    let b = sys.offset(r);
    (0..2)
        .map(|i| b[i] + a[(i, 0)] * x[0] + a[(i, 1)] * x[1])
        .collect()
}

#[test]
fn monodromy_matches_finite_differences_at_kinks() {
    // Stiffness changes at |x| = c: continuous rate, S = I.
    let sys = common::with_stop(-0.1, 0.3, 1.5, 4.0);
    let mut fm = FlowMap::new(&sys, 0.05, 1e6).unwrap();
    let x0 = [0.2, 2.5];
    let t = 7.0;
    let flow = fm.flow(&x0, t, true).unwrap();
    assert!(
        flow.crossings.iter().any(|c| c.surface == 3),
        "reaches the stop"
    );
    let J = flow.jacobian.clone().unwrap();
    let fd = fd_jacobian(&mut fm, &x0, t, 1e-6);
    assert!(max_diff(&J, &fd) < 1e-7, "{:e}", max_diff(&J, &fd));
}

#[test]
fn friction_sign_changes_need_their_saltation() {
    // ẍ − 2ζẋ + x = −C sign(ẋ): negative damping pumps energy in, Coulomb friction takes it
    // out; at each turning point |x| > C, so the sign change is transversal and the rate
    // jumps by 2C.
    use henon::{intervals, Surface};
    let (zeta, c) = (0.05, 0.2);
    let reg = |s: f64| {
        let a = Mat::from_fn(2, 2, |i, j| match (i, j) {
            (0, 1) => 1.0,
            (1, 0) => -1.0,
            (1, 1) => 2.0 * zeta,
            _ => 0.0,
        });
        (a, vec![0.0, -s * c])
    };
    let sys = AffineSystem::new(
        vec![reg(-1.0), reg(1.0)],
        vec![Surface::coordinate(1, 0.0).unwrap()],
        intervals(),
    )
    .unwrap();
    let mut fm = FlowMap::new(&sys, 0.05, 1e6).unwrap();
    let x0 = [1.5, 0.3];
    let t = 8.0;
    let flow = fm.flow(&x0, t, true).unwrap();
    assert!(flow.crossings.len() >= 2);
    let J = flow.jacobian.clone().unwrap();
    let fd = fd_jacobian(&mut fm, &x0, t, 1e-6);
    let err = max_diff(&J, &fd);
    assert!(err < 1e-7, "{err:e}");
    let err_plain = max_diff(&without_saltation(&sys, &flow, t), &fd);
    assert!(err_plain > 1e-2, "without saltation: {err_plain:e}");
}

/// A badly scaled system (undamped oscillators `ẍ = −ω² x`, ω = 10 … 10⁴ rad/s, in `[x, v]`
/// coordinates: `‖A‖₁ = 10⁸` against a spectral radius of 10⁴) is balanced by the flow's
/// propagator, and so are its segment exponentials: the flow Jacobian over a time that is no
/// multiple of any period matches the closed form `[[cos ωt, sin ωt/ω], [−ω sin ωt, cos ωt]]`
/// per oscillator to 1e-10 of each block's scale `max(1, ω, 1/ω)` (unbalanced, the
/// exponential of `A t` with `‖A t‖₁ ≈ 10⁶` needs ~22 squarings, each amplifying its error).
#[test]
fn badly_scaled_segment_jacobians_are_balanced_and_exact() {
    use henon::{intervals, Surface};
    let omegas = [10.0, 100.0, 1000.0, 1e4];
    let n = 2 * omegas.len();
    let mut a = Mat::<f64>::zeros(n, n);
    for (k, w) in omegas.iter().enumerate() {
        a[(2 * k, 2 * k + 1)] = 1.0;
        a[(2 * k + 1, 2 * k)] = -w * w;
    }
    // One surface far outside the motion: a region of its own that is never entered.
    let sys = AffineSystem::new(
        vec![(a.clone(), vec![0.0; n]), (a, vec![0.0; n])],
        vec![Surface::coordinate(0, 10.0).unwrap()],
        intervals(),
    )
    .unwrap();
    let mut fm = FlowMap::new(&sys, 2e-3, 1e12).unwrap();
    let x0: Vec<f64> = (0..n)
        .map(|i| 1e-3 * (i as f64 * 0.7 + 0.3).sin())
        .collect();
    let t = 0.0123456;
    let J = fm.flow(&x0, t, true).unwrap().jacobian.unwrap();
    let mut worst = 0.0f64;
    for (k, w) in omegas.iter().enumerate() {
        let (c, s) = ((w * t).cos(), (w * t).sin());
        let want = [[c, s / w], [-w * s, c]];
        let block = 1.0f64.max(*w).max(1.0 / w);
        for (i, row) in want.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                let got = J[(2 * k + i, 2 * k + j)];
                worst = worst.max((got - v).abs() / block);
            }
        }
    }
    assert!(worst < 1e-10, "{worst:e}");
}
