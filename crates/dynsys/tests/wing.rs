//! Strip-theory wings: the Goland wing's flutter against published results, convergence in
//! the number of modes, and stiff ailerons against the locked wing.

use aeromodel::{AeroConfig, Wing, WingParams};
use dynsys::{AeroelasticModel, SweepSettings};

fn goland(n: usize) -> AeroelasticModel {
    let wing = Wing::new(WingParams::goland(n, n)).unwrap();
    AeroelasticModel::from_wing(&wing, &AeroConfig::default()).unwrap()
}

/// The Goland wing flutters within the spread of published strip-theory results at sea
/// level (docs/reproduction.md, `wings`): 130–145 m/s and 65–75 rad/s. The spread, not
/// a tighter band, because the published strip values differ in aerodynamics (Theodorsen,
/// Peters' inflow, lift slope) and density by this much; our own converged value is pinned
/// by the mode-convergence check below.
#[test]
fn goland_flutter_is_within_published_strip_theory_spread() {
    let m = goland(6);
    let fa = m
        .flutter_analysis(&SweepSettings::new(20.0, 250.0, 230), 1e-6)
        .unwrap();
    let f = fa.flutter().expect("a flutter crossing");
    let omega = 2.0 * std::f64::consts::PI * f.freq_hz;
    assert!((130.0..145.0).contains(&f.speed), "V_F = {}", f.speed);
    assert!((65.0..75.0).contains(&omega), "omega_F = {omega}");
}

/// Convergence in the number of modes: V_F with 4 + 4 modes and with 8 + 8 agree to
/// 0.1 %, the change from 2 + 2 to 4 + 4 is larger than from 4 + 4 to 8 + 8.
#[test]
fn goland_flutter_converges_in_the_number_of_modes() {
    let vf = |n| {
        goland(n)
            .flutter_analysis(&SweepSettings::new(20.0, 250.0, 230), 1e-6)
            .unwrap()
            .flutter()
            .unwrap()
            .speed
    };
    let (v2, v4, v8) = (vf(2), vf(4), vf(8));
    assert!((v4 - v8).abs() < 1e-3 * v8, "{v4} vs {v8}");
    assert!((v2 - v4).abs() >= (v4 - v8).abs(), "{v2} {v4} {v8}");
}

/// Three ailerons with ever stiffer hinges: the flutter speed tends to the same wing's
/// with the ailerons locked. Locked means `β_l = 0`, i.e. the wing without aileron
/// coordinates — the ailerons' mass is part of the sections' `m`, `S_α`, `I_α` (Table 1's
/// convention) and the strip `h, α` block does not depend on the hinge. The hinge springs
/// enter as a penalty, so the error falls like `1/k_β`: each tenfold stiffening cuts it
/// about tenfold (asserted between 5 and 20), and at 10⁴ × the nominal springs it is below
/// 1e-4 relative.
#[test]
fn stiff_ailerons_converge_to_the_locked_wing() {
    let n = 3;
    let sweep = SweepSettings::new(20.0, 250.0, 230);
    let vf = |p: WingParams| {
        let wing = Wing::new(p).unwrap();
        AeroelasticModel::from_wing(&wing, &AeroConfig::default())
            .unwrap()
            .flutter_analysis(&sweep, 1e-8)
            .unwrap()
            .flutter()
            .expect("a flutter crossing")
            .speed
    };
    let locked = vf(WingParams::goland(n, n));
    let errors: Vec<f64> = [1e2, 1e3, 1e4]
        .iter()
        .map(|&scale| {
            let mut p = WingParams::goland_with_ailerons(n, n, 3);
            for a in &mut p.ailerons {
                a.k_beta *= scale;
            }
            (vf(p) - locked).abs() / locked
        })
        .collect();
    eprintln!("|V_F / V_F(locked) - 1| at 1e2, 1e3, 1e4 x k_beta: {errors:?}");
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!((5.0..20.0).contains(&ratio), "errors {errors:?}");
    }
    assert!(errors[2] < 1e-4, "errors {errors:?}");
}
