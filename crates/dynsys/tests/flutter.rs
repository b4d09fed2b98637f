//! Refinement of the `g = 0` crossings (thesis §4.1.2, Fig. 19a) against an independent
//! bisection, and the typed error of a bad tolerance.

use std::cell::Cell;

use aeromodel::{AeroConfig, Preset, TypicalSection};
use dynsys::{
    changes_sign, find_crossings, mac, oscillatory_modes, vgf_sweep, AeroelasticModel, BranchPoint,
    Direction, DynError, Mode, SweepSettings,
};
use faer::Mat;

/// The sign convention of a crossing: a mode is unstable when `Re λ > 0`.
fn unstable(re: f64) -> bool {
    re > 0.0
}

/// An independent refinement of one bracket: bisection on `Re λ` of the mode that a full
/// decomposition finds closest (by MAC) to the bracket's eigenvectors, to `tol`, the speed
/// the bisection's last midpoint.
fn bisection<F>(system: &F, real_tol: f64, p: &BranchPoint, q: &BranchPoint, tol: f64) -> f64
where
    F: Fn(f64) -> Result<Mat<f64>, DynError>,
{
    let (mut lo, mut hi) = (p.speed, q.speed);
    let lo_unstable = unstable(p.lambda.re);
    while hi - lo > tol {
        let v = 0.5 * (lo + hi);
        let modes = oscillatory_modes(&system(v).unwrap(), v, real_tol).unwrap();
        let m = modes
            .iter()
            .max_by(|x, y| {
                let s = |m: &Mode| mac(&p.vector, &m.vector) + mac(&q.vector, &m.vector);
                s(x).total_cmp(&s(y))
            })
            .unwrap();
        if unstable(m.lambda.re) == lo_unstable {
            lo = v;
        } else {
            hi = v;
        }
    }
    0.5 * (lo + hi)
}

/// Every crossing of A1 at 40 % pitch stiffness (destabilising and stabilising) lies where
/// an independent bisection puts it, to 1e-8 m/s (the bisection's own bracket is 1e-10), with
/// its bracket below the tolerance, in fewer than half the bisection's evaluations at the
/// same tolerance.
#[test]
fn refined_crossings_match_a_bisection_with_fewer_evaluations() {
    let m = AeroelasticModel::from_section(
        &TypicalSection::new(Preset::A1.params()).unwrap(),
        &AeroConfig::default(),
    )
    .unwrap();
    let mp = m
        .with_hinge_stiffness(2, 0.4 * m.hinge_stiffness()[2])
        .unwrap();
    let n = Cell::new(0usize);
    let system = |v: f64| {
        n.set(n.get() + 1);
        mp.dynamic_matrix(v)
    };
    let sweep = vgf_sweep(system, &SweepSettings::new(0.5, 55.0, 37)).unwrap();
    n.set(0);
    let ours = find_crossings(system, &sweep, 1e-6).unwrap();
    let n_ours = n.replace(0);
    let mut reference = Vec::new();
    for br in &sweep.branches {
        for w in br.points.windows(2) {
            if changes_sign(&w[0], &w[1]) {
                let direction = if unstable(w[1].lambda.re) {
                    Direction::Destabilising
                } else {
                    Direction::Stabilising
                };
                let v = bisection(&system, sweep.settings.real_tol, &w[0], &w[1], 1e-10);
                reference.push((v, br.id, direction));
            }
        }
    }
    reference.sort_by(|a, b| a.0.total_cmp(&b.0));
    assert!(reference.len() >= 2);
    assert_eq!(reference.len(), ours.len());
    for (r, c) in reference.iter().zip(&ours) {
        assert!((r.0 - c.speed).abs() < 1e-8, "{r:?} {c:?}");
        assert_eq!((r.1, r.2), (c.branch, c.direction));
        assert!(c.bracket <= 1e-6, "{c:?}");
    }
    n.set(0);
    for br in &sweep.branches {
        for w in br.points.windows(2) {
            if changes_sign(&w[0], &w[1]) {
                bisection(&system, sweep.settings.real_tol, &w[0], &w[1], 1e-6);
            }
        }
    }
    let n_bisection = n.get();
    assert!(
        2 * n_ours < n_bisection,
        "{n_ours} vs {n_bisection} evaluations"
    );
}

#[test]
fn a_bad_tolerance_is_refused_naming_it() {
    let m = AeroelasticModel::from_section(
        &TypicalSection::new(Preset::A1.params()).unwrap(),
        &AeroConfig::default(),
    )
    .unwrap();
    let sweep = vgf_sweep(|v| m.dynamic_matrix(v), &SweepSettings::new(1.0, 30.0, 10)).unwrap();
    for tol in [0.0, -1.0, f64::NAN] {
        let e = find_crossings(|v| m.dynamic_matrix(v), &sweep, tol).unwrap_err();
        assert!(e.to_string().contains("tol"), "{e}");
    }
}
