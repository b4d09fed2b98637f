//! Sweep points and sweeps (`studies::sweep`): known classifications (decay, LCO, divergence,
//! growth, drift, undetermined, quasi-periodic), parallel runs equal serial ones, parameters
//! set the nonlinearities.

use aeromodel::{AeroConfig, Preset, TypicalSection};
use dynsys::{AeroelasticModel, Freeplay, Nonlinearities};
use studies::sweep::{
    independent_runs, run_point, Case, Classification, Parameter, Point, RunSettings,
};

fn a1_case(freeplay: bool) -> Case {
    let m = AeroelasticModel::from_section(
        &TypicalSection::new(Preset::A1.params()).unwrap(),
        &AeroConfig::default(),
    )
    .unwrap();
    Case {
        model: m,
        speed: 30.0,
        nonlinearities: Nonlinearities {
            freeplays: if freeplay {
                vec![Freeplay::symmetric(2, 0.5f64.to_radians())]
            } else {
                vec![]
            },
            ..Default::default()
        },
        observe: vec![2],
    }
}

fn x0(c: &Case) -> Vec<f64> {
    let mut x = vec![0.0; c.model.n_states()];
    x[c.model.displacement_index(2).unwrap()] = 1f64.to_radians();
    x
}

/// Parallel independent runs equal the serial loop bit for bit.
#[test]
fn parallel_runs_equal_serial_runs() {
    let c = a1_case(true);
    let s = RunSettings {
        t_max: 10.0,
        ..Default::default()
    };
    let jobs: Vec<(f64, Vec<f64>)> = [15.0, 25.0, 35.0].iter().map(|&v| (v, x0(&c))).collect();
    let par = independent_runs(&c, Parameter::Airspeed, &jobs, &s).unwrap();
    let ser: Vec<Point> = jobs
        .iter()
        .map(|(v, x)| run_point(&c.with(Parameter::Airspeed, *v).unwrap(), *v, x, &s).unwrap())
        .collect();
    assert_eq!(par, ser);
    let json_par = serde_json::to_string(&par).unwrap();
    let json_ser = serde_json::to_string(&ser).unwrap();
    assert_eq!(json_par, json_ser);
}

#[test]
fn parameters_set_the_nonlinearities() {
    let c = a1_case(true);
    let a = c
        .with(
            Parameter::AsymmetryRatio {
                index: 0,
                total: 1.0,
            },
            0.8,
        )
        .unwrap();
    assert!((a.nonlinearities.freeplays[0].delta_right - 0.8).abs() < 1e-15);
    assert!((a.nonlinearities.freeplays[0].delta_left - 0.2).abs() < 1e-12);
    assert!(c
        .with(
            Parameter::AsymmetryRatio {
                index: 0,
                total: 1.0
            },
            1.5
        )
        .is_err());
    assert!(c.with(Parameter::FrictionTorque { index: 0 }, 1.0).is_err());
}

/// Known answers: a linear stable system decays; A1 with freeplay at 30 m/s has a
/// symmetric LCO whose spectrum is dominated by its fundamental.
#[test]
fn decay_and_lco_are_classified() {
    let lin = a1_case(false);
    let s = RunSettings {
        t_max: 60.0,
        ..Default::default()
    };
    let p = run_point(
        &lin.with(Parameter::Airspeed, 20.0).unwrap(),
        20.0,
        &x0(&lin),
        &s,
    )
    .unwrap();
    assert_eq!(p.class, Classification::Decay);
    let fp = a1_case(true);
    let p = run_point(&fp, 30.0, &x0(&fp), &s).unwrap();
    assert_eq!(p.class, Classification::Lco);
    let e = &p.extremes[0];
    let (mx, mn) = (
        e.iter().cloned().fold(f64::MIN, f64::max),
        e.iter().cloned().fold(f64::MAX, f64::min),
    );
    assert!((mx + mn).abs() < 1e-8, "{e:?}");
    // The spectral f₁ agrees with the detector's period from located extremes.
    let f_lco = p.lco_frequency_hz.unwrap();
    assert!(
        (p.f1_hz - f_lco).abs() < 1e-5 * f_lco,
        "{} vs {f_lco}",
        p.f1_hz
    );
    assert!(p.harmonics[0] > 5.0 * p.harmonics[2], "{:?}", p.harmonics);
    // Linear flutter: above V_F the linear system diverges.
    let p = run_point(
        &lin.with(Parameter::Airspeed, 55.0).unwrap(),
        55.0,
        &x0(&lin),
        &s,
    )
    .unwrap();
    assert_eq!(p.class, Classification::Divergent);
}

/// The report's cases (issue 11, items 4 and 5) with the library: linear A1 just above
/// flutter grows without reaching the bound in 60 s (was "quasi-periodic"); a plunge
/// freeplay drifting through its gap is a drift (was "quasi-periodic" with f₁ 0.1 Hz); a
/// run of 1.5 ms is undetermined (was "decay"); dt > t_max is refused; a section with a
/// hinge stiffness of 1e12 is not divergent after its first step.
#[test]
fn growth_drift_short_runs_and_stiff_sections_are_classified() {
    let s = RunSettings {
        t_max: 60.0,
        ..Default::default()
    };
    let lin = a1_case(false);
    let p = run_point(
        &lin.with(Parameter::Airspeed, 47.2).unwrap(),
        47.2,
        &x0(&lin),
        &s,
    )
    .unwrap();
    assert_eq!(p.class, Classification::Growing);
    assert_eq!(p.periodicity, None);

    let mut drift = a1_case(false);
    drift.nonlinearities.freeplays = vec![Freeplay::symmetric(0, 0.002)];
    drift.observe = vec![0];
    let mut xh = vec![0.0; drift.model.n_states()];
    xh[drift.model.displacement_index(0).unwrap()] = 0.004;
    let p = run_point(&drift, 30.0, &xh, &s).unwrap();
    assert_eq!(p.class, Classification::Drift);
    assert_eq!(p.f1_hz, 0.0);

    let fp = a1_case(true);
    let short = RunSettings {
        t_max: 0.0015,
        ..Default::default()
    };
    let p = run_point(&fp, 30.0, &x0(&fp), &short).unwrap();
    assert_eq!(p.class, Classification::Undetermined);
    let coarse = RunSettings {
        dt: 5.0,
        t_max: 1.0,
        sample_dt: 5.0,
        ..Default::default()
    };
    assert!(run_point(&fp, 30.0, &x0(&fp), &coarse).is_err());

    let mut params = Preset::A1.params();
    params.k_beta = Some(1e12);
    let stiff = Case {
        model: AeroelasticModel::from_section(
            &TypicalSection::new(params).unwrap(),
            &AeroConfig::default(),
        )
        .unwrap(),
        ..a1_case(false)
    };
    let p = run_point(
        &stiff,
        20.0,
        &x0(&stiff),
        &RunSettings {
            t_max: 5.0,
            ..Default::default()
        },
    )
    .unwrap();
    assert_ne!(
        p.class,
        Classification::Divergent,
        "stopped at {}",
        p.t_stop
    );
}

/// Known answer from the thesis (§5.3): with tab freeplay only (A3, δ^γ = 0.4°), between
/// V_F1^γ = 2.13 and V_F2^γ = 5.47 m/s the motion is quasi-periodic, not an LCO nor a decay.
#[test]
fn tab_freeplay_between_vf1_and_vf2_is_quasi_periodic() {
    let m = AeroelasticModel::from_section(
        &TypicalSection::new(Preset::A3.params()).unwrap(),
        &AeroConfig::default(),
    )
    .unwrap();
    let mut x = vec![0.0; m.n_states()];
    x[m.displacement_index(3).unwrap()] = 0.5f64.to_radians();
    let c = Case {
        model: m,
        speed: 3.3,
        nonlinearities: Nonlinearities {
            freeplays: vec![Freeplay::symmetric(3, 0.4f64.to_radians())],
            ..Default::default()
        },
        observe: vec![3],
    };
    let p = run_point(
        &c,
        3.3,
        &x,
        &RunSettings {
            t_max: 30.0,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(p.class, Classification::QuasiPeriodicOrChaotic, "{p:?}");
    assert!(p.extremes[0].len() > 50);
}
