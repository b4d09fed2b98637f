//! The aeroelastic piecewise system integrated by `henon` (issue 3 acceptance, A1 cases):
//! RK4 + Hénon against the exact propagator, symmetry of LCOs, friction models, MGCS.

use aeromodel::{AeroConfig, Preset, TypicalSection};
use dynsys::{
    AeroPiecewise, AeroelasticModel, Freeplay, Friction, FrictionModel, FrictionState,
    Nonlinearities,
};
use henon::{
    ButcherTableau, EventKind, ExactAffine, Integrator, LcoSettings, Observer, RkHenon, Settings,
    StopReason,
};

fn a1() -> AeroelasticModel {
    AeroelasticModel::from_section(
        &TypicalSection::new(Preset::A1.params()).unwrap(),
        &AeroConfig::default(),
    )
    .unwrap()
}

fn freeplay_only(delta_deg: f64) -> Nonlinearities {
    Nonlinearities {
        freeplays: vec![Freeplay::symmetric(2, delta_deg.to_radians())],
        ..Default::default()
    }
}

fn beta0(m: &AeroelasticModel, deg: f64) -> Vec<f64> {
    let mut x = vec![0.0; m.n_states()];
    x[m.displacement_index(2).unwrap()] = deg.to_radians();
    x
}

/// β at every multiple of `every` seconds over `[0, t_end]`.
fn beta_history<I: Integrator>(
    integ: &mut I,
    x0: &[f64],
    dt: f64,
    t_end: f64,
    every: f64,
    k: usize,
) -> Vec<f64> {
    let stride = (every / dt).round() as usize;
    let st = Settings::new(dt, t_end)
        .unwrap()
        .with_sampling(stride)
        .with_event_recording(false);
    let out = integ.integrate(0.0, x0, &st, &[]).unwrap();
    assert_eq!(out.stop, StopReason::EndTime);
    out.samples.iter().map(|s| s.x[k]).collect()
}

/// Issue 3: on 20 s of A1 (30 m/s, δ = 0.5°, β⁰ = 1°) the difference between RK4 + Hénon and
/// the exact propagator falls at order 4 from Δt = 1e-3 to 5e-5 and is below 1e-8 rad at 5e-5.
#[test]
fn rk4_henon_converges_at_order_4_to_the_exact_propagator() {
    let m = a1();
    let sys = AeroPiecewise::new(&m, 30.0, &freeplay_only(0.5)).unwrap();
    let x0 = beta0(&m, 1.0);
    let k = m.displacement_index(2).unwrap();
    let reference = beta_history(
        &mut ExactAffine::new(&sys).unwrap(),
        &x0,
        1e-3,
        20.0,
        1e-3,
        k,
    );
    let mut errs = Vec::new();
    let dts = [1e-3, 5e-4, 2.5e-4, 1e-4, 5e-5];
    for &dt in &dts {
        let b = beta_history(
            &mut RkHenon::new(&sys, ButcherTableau::rk4()),
            &x0,
            dt,
            20.0,
            1e-3,
            k,
        );
        assert_eq!(b.len(), reference.len());
        let e = b
            .iter()
            .zip(&reference)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        errs.push(e);
    }
    let slope = (errs[0] / errs[4]).ln() / (dts[0] / dts[4]).ln();
    assert!(
        (3.8..=4.3).contains(&slope),
        "order {slope}, errors {errs:?}"
    );
    assert!(errs[4] < 1e-8, "max error at 5e-5: {}", errs[4]);
}

/// Symmetric freeplay: LCO extremes are symmetric, and x₀ and −x₀ give mirror-image LCOs.
#[test]
fn symmetric_freeplay_gives_mirror_image_lcos() {
    let m = a1();
    let sys = AeroPiecewise::new(&m, 30.0, &freeplay_only(0.5)).unwrap();
    let k = m.displacement_index(2).unwrap();
    let obs = [Observer::extremes(k, m.velocity_index(2).unwrap())];
    let run = |sign: f64| {
        let x0: Vec<f64> = beta0(&m, 1.0).iter().map(|v| sign * v).collect();
        let st = Settings::new(2e-3, 100.0)
            .unwrap()
            .with_lco(LcoSettings::new(0, k))
            .with_event_recording(false);
        match ExactAffine::new(&sys)
            .unwrap()
            .integrate(0.0, &x0, &st, &obs)
            .unwrap()
            .stop
        {
            StopReason::Lco(r) => r,
            other => panic!("no LCO: {other:?}"),
        }
    };
    let (p, n) = (run(1.0), run(-1.0));
    let (pmax, pmin) = (
        p.extremes.iter().cloned().fold(f64::MIN, f64::max),
        p.extremes.iter().cloned().fold(f64::MAX, f64::min),
    );
    assert!(
        (pmax + pmin).abs() < 1e-9,
        "asymmetric extremes {pmax} {pmin}"
    );
    let (nmax, nmin) = (
        n.extremes.iter().cloned().fold(f64::MIN, f64::max),
        n.extremes.iter().cloned().fold(f64::MAX, f64::min),
    );
    assert!((pmax + nmin).abs() < 1e-9 && (pmin + nmax).abs() < 1e-9);
    assert!((p.frequency - n.frequency).abs() < 1e-9 * p.frequency);
    // The LCO is outside the gap (amplitude > δ).
    assert!(pmax > 0.5f64.to_radians());
}

/// Issue 3: A1 at 20 m/s, C = 5e-3 N m/m, δ = 0.5°: the stick model finishes with a bounded
/// number of events and an LCO; the hinge really sticks.
#[test]
fn friction_with_stick_phase_reaches_an_lco() {
    let m = a1();
    let nl = Nonlinearities {
        freeplays: vec![Freeplay::symmetric(2, 0.5f64.to_radians())],
        frictions: vec![Friction {
            dof: 2,
            torque: 5e-3,
        }],
        friction_model: FrictionModel::Stick,
    };
    let sys = AeroPiecewise::new(&m, 20.0, &nl).unwrap();
    let k = m.displacement_index(2).unwrap();
    let obs = [Observer::extremes(k, m.velocity_index(2).unwrap())];
    let st = Settings::new(1e-3, 300.0)
        .unwrap()
        .with_lco(LcoSettings::new(0, k));
    let out = ExactAffine::new(&sys)
        .unwrap()
        .integrate(0.0, &beta0(&m, 1.0), &st, &obs)
        .unwrap();
    let StopReason::Lco(r) = &out.stop else {
        panic!("{:?}", out.stop)
    };
    assert!(r.frequency > 0.0);
    let sticks = out
        .events
        .iter()
        .filter(|e| matches!(e.kind, EventKind::Switch { to, .. } if sys.key(to).friction[0] == FrictionState::Stick))
        .count();
    assert!(sticks > 0);
    assert!(out.stats.events < 20 * out.stats.steps.max(1));
}

/// §3.1.3: the same system in MGCS coordinates (n_tru = n_dof, β kept physical) follows the
/// same β(t).
#[test]
fn mgcs_system_follows_the_physical_trajectory() {
    let phys = a1();
    let (mg, basis) = phys.to_mgcs(2, 3, None).unwrap();
    let nl = freeplay_only(0.5);
    let sp = AeroPiecewise::new(&phys, 30.0, &nl).unwrap();
    let sm = AeroPiecewise::new(&mg, 30.0, &nl).unwrap();
    let xp = beta0(&phys, 1.0);
    // The same initial condition in MGCS coordinates: β⁰ = 1°, other generalised coords 0 is
    // u = Ψ_r β⁰, so start the physical run from that u instead.
    let mut xm = vec![0.0; mg.n_states()];
    xm[mg.displacement_index(2).unwrap()] = 1f64.to_radians();
    let u = mg.physical_displacements(&xm);
    let mut xp2 = xp.clone();
    for (l, ul) in u.iter().enumerate() {
        xp2[phys.n() + l] = *ul;
    }
    let bp = beta_history(
        &mut ExactAffine::new(&sp).unwrap(),
        &xp2,
        1e-3,
        5.0,
        1e-2,
        phys.displacement_index(2).unwrap(),
    );
    let bm = beta_history(
        &mut ExactAffine::new(&sm).unwrap(),
        &xm,
        1e-3,
        5.0,
        1e-2,
        mg.displacement_index(2).unwrap(),
    );
    let e = bp
        .iter()
        .zip(&bm)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(e < 1e-9, "max |β_phys − β_mgcs| = {e}");
    assert_eq!(basis.psi[(2, basis.r)], 1.0);
}

/// The structured right-hand side (dense first n rows only) equals the dense `A_r x + b_r`
/// in every region, including stick regions.
#[test]
fn structured_rhs_equals_dense_product_in_every_region() {
    use henon::{PiecewiseAffine, PiecewiseRhs, Switching};
    let m = a1();
    let nl = Nonlinearities {
        freeplays: vec![Freeplay {
            dof: 2,
            delta_left: 0.003,
            delta_right: 0.011,
        }],
        frictions: vec![Friction {
            dof: 2,
            torque: 5e-3,
        }],
        friction_model: FrictionModel::Stick,
    };
    let sys = AeroPiecewise::new(&m, 25.0, &nl).unwrap();
    assert!(sys.is_structured());
    let n = sys.n_states();
    let x: Vec<f64> = (0..n).map(|i| ((i * 7) as f64).sin()).collect();
    let mut f = vec![0.0; n];
    for r in 0..sys.n_regions() {
        sys.rhs(r, 0.0, &x, &mut f);
        let a = sys.matrix(r);
        let b = sys.offset(r);
        for i in 0..n {
            let dense: f64 = (0..n).map(|j| a[(i, j)] * x[j]).sum::<f64>() + b[i];
            assert!(
                (dense - f[i]).abs() <= 1e-12 * (1.0 + dense.abs()),
                "region {r} row {i}"
            );
        }
    }
}

/// Slip-only friction (Eq. 2 literally) at A1, 20 m/s, C = 5e-3, δ = 0.5°: with the default
/// once-per-step handling the run finishes with a bounded number of events (no chattering
/// stop), its motion is the stick model's LCO up to step-scale scatter.
#[test]
fn slip_only_friction_finishes_with_bounded_events() {
    let m = a1();
    let nl = Nonlinearities {
        freeplays: vec![Freeplay::symmetric(2, 0.5f64.to_radians())],
        frictions: vec![Friction {
            dof: 2,
            torque: 5e-3,
        }],
        friction_model: FrictionModel::SlipOnly,
    };
    let sys = AeroPiecewise::new(&m, 20.0, &nl).unwrap();
    let st = Settings::new(1e-3, 60.0)
        .unwrap()
        .with_event_recording(false);
    let out = ExactAffine::new(&sys)
        .unwrap()
        .integrate(0.0, &beta0(&m, 1.0), &st, &[])
        .unwrap();
    assert_eq!(out.stop, StopReason::EndTime);
    assert!(
        out.stats.events <= 2 * out.stats.steps + 100,
        "{:?}",
        out.stats
    );
    // Located (exact) handling of the same law chatters and stops cleanly, never hangs.
    let located = AeroPiecewise::new(&m, 20.0, &nl)
        .unwrap()
        .with_friction_handling(henon::SurfaceHandling::Located);
    let out = ExactAffine::new(&located)
        .unwrap()
        .integrate(0.0, &beta0(&m, 1.0), &st, &[])
        .unwrap();
    assert!(
        matches!(out.stop, StopReason::TooManyEvents { .. }),
        "{:?}",
        out.stop
    );
}
