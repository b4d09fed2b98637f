//! Which models the time-domain runs balance (`henon::ExactAffine::with_auto_balancing`, used
//! by `studies::sweep` and by the periodic-orbit flows): the thesis' typical sections A1–A3
//! never, at any speed up to past flutter and any step the thesis or our scenarios use, so
//! their reproduced numbers keep every bit; the strip-theory Goland wings with 6 + 6 and
//! 20 + 20 modes always, where balancing removes 12–17 of 16–29 dyadic levels. The test
//! fails if a model drifts across `henon::AUTO_BALANCE_MIN_SAVING`.

use aeromodel::{AeroConfig, Preset, TypicalSection, Wing, WingParams};
use dynsys::{AeroPiecewise, AeroelasticModel, Freeplay, Nonlinearities};
use henon::{ExactAffine, Integrator, MAX_TAYLOR_NORM};

/// Whether the time runs (default Taylor bound) and the orbit flows (`MAX_TAYLOR_NORM`)
/// balance `m` with freeplays on `hinges`, at `speed` and step `dt`.
fn balanced(m: &AeroelasticModel, hinges: &[usize], speed: f64, dt: f64) -> [bool; 2] {
    let nl = Nonlinearities {
        freeplays: hinges
            .iter()
            .map(|&h| Freeplay::symmetric(h, 0.5f64.to_radians()))
            .collect(),
        ..Default::default()
    };
    let sys = AeroPiecewise::new(m, speed, &nl).unwrap();
    let mut run = ExactAffine::new(&sys).unwrap().with_auto_balancing();
    run.prepare(dt).unwrap();
    let mut flow = ExactAffine::new(&sys)
        .unwrap()
        .with_taylor_norm(MAX_TAYLOR_NORM)
        .unwrap()
        .with_auto_balancing();
    flow.prepare(dt).unwrap();
    [run.balanced(), flow.balanced()]
}

#[test]
fn typical_sections_keep_the_plain_halvings_and_many_mode_wings_are_balanced() {
    for p in Preset::ALL {
        let params = p.params();
        let m = AeroelasticModel::from_section(
            &TypicalSection::new(params.clone()).unwrap(),
            &AeroConfig::default(),
        )
        .unwrap();
        let hinges: Vec<usize> = (2..params.n_dof()).collect();
        for speed in [0.5, 5.0, 13.0, 25.0, 40.0, 60.0] {
            for dt in [1e-4, 5e-4, 1e-3, 2e-3, 5e-3, 1e-2] {
                assert_eq!(
                    balanced(&m, &hinges, speed, dt),
                    [false, false],
                    "{} at {speed} m/s, dt {dt}",
                    p.name()
                );
            }
        }
    }
    for (nb, nt, ailerons) in [(6, 6, 1), (20, 20, 3)] {
        let wing = Wing::new(WingParams::goland_with_ailerons(nb, nt, ailerons)).unwrap();
        let m = AeroelasticModel::from_wing(&wing, &AeroConfig::default()).unwrap();
        for speed in [20.0, 110.0, 150.0] {
            for dt in [5e-4, 2e-3] {
                assert_eq!(
                    balanced(&m, &wing.hinge_indices(), speed, dt),
                    [true, true],
                    "Goland {nb} + {nt} modes at {speed} m/s, dt {dt}"
                );
            }
        }
    }
}
