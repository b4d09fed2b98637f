//! A real trigger amplitude (issue 28, item 4): the Lee–Price–Wong section with a 0.5° pitch
//! freeplay below its in-gap flutter speed (27.05 m/s), where the equilibrium is stable and a
//! stable LCO coexists with the unstable LCO that bounds its basin
//! (`examples/lpw-trigger.json`). Time runs check that the unstable LCO is the boundary: its
//! own state scaled by 0.98 decays to rest, by 1.02 grows into the stable LCO. And that the
//! trigger amplitude is not the smallest *step* disturbance: a pitch step from rest well below
//! it already starts the LCO (the in-gap transient carries it out of the gap).

use orbits::{solve_on_branch, ShootingSettings};
use scenario::analysis::AnalysisSpec;
use scenario::{output, NoProgress};
use serde_json::Value;
use studies::sweep::Method;

fn example() -> Value {
    let p =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/lpw-trigger.json");
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

/// Half the peak-to-peak of α [deg] over the last 10 s of a 200 s exact run from `x0` at
/// `speed`.
fn settled_alpha_amplitude(built: &scenario::Built, speed: f64, x0: &[f64]) -> f64 {
    let model = &built.model;
    let sys = dynsys::AeroPiecewise::new(model, speed, &built.nonlinearities).unwrap();
    let settings = henon::Settings::new(1e-3, 200.0)
        .unwrap()
        .with_sampling(1)
        .with_recording_from(190.0);
    let out = studies::sweep::integrate(&sys, Method::Exact, x0, &settings, &[]).unwrap();
    let k = model.displacement_index(1).unwrap();
    let (lo, hi) = out
        .samples
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
            (lo.min(s.x[k]), hi.max(s.x[k]))
        });
    0.5 * (hi - lo).to_degrees()
}

#[test]
fn the_unstable_lco_bounds_the_basin_of_the_stable_one() {
    let v = example();
    let (sc, built) = scenario::check(&v.to_string()).unwrap();
    let out = scenario::run::run(&sc, &built, &NoProgress);
    let r: Value = serde_json::from_str(&output::results_json(&out)).unwrap();
    let e = &r["analyses"][0]["result"]["envelope"];
    let at24 = e["speeds"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["speed_m_s"] == 24.0)
        .unwrap();
    assert_eq!(at24["equilibrium_stable"], true, "{at24}");
    assert_eq!(at24["trigger"], "amplitude", "{at24}");
    let stable = at24["stable_amplitude"].as_f64().unwrap();
    let trigger = at24["trigger_amplitude"].as_f64().unwrap();
    assert!(trigger > 0.5 && trigger < stable, "{trigger} {stable}");

    // The unstable orbit at 24 m/s, solved on the branch as the report_at solve is.
    let AnalysisSpec::LcoContinuation(k) = &sc.analyses[0].spec else {
        panic!("an lco-continuation");
    };
    let (family, ex) = scenario::analysis::continuation::exploration(&sc, &built, k).unwrap();
    let unstable = ex
        .branches
        .iter()
        .flat_map(|b| solve_on_branch(&family, b, 24.0, &ShootingSettings::default()).unwrap())
        .find(|o| !o.is_stable())
        .expect("an unstable LCO at 24 m/s");
    let x_u = &unstable.states[0];
    let inside: Vec<f64> = x_u.iter().map(|x| 0.98 * x).collect();
    let outside: Vec<f64> = x_u.iter().map(|x| 1.02 * x).collect();
    let a_in = settled_alpha_amplitude(&built, 24.0, &inside);
    let a_out = settled_alpha_amplitude(&built, 24.0, &outside);
    assert!(a_in < 1e-6, "0.98 x the unstable LCO decays: {a_in}°");
    assert!(
        (a_out - stable).abs() < 1e-6 * stable,
        "1.02 x the unstable LCO reaches the stable LCO: {a_out}° vs {stable}°"
    );

    // A pitch step from rest: 0.28° (about half the trigger amplitude, inside the gap)
    // starts the LCO, 0.27° does not.
    let step = |deg: f64| {
        let mut x0 = vec![0.0; built.model.n_states()];
        x0[built.model.displacement_index(1).unwrap()] = deg.to_radians();
        settled_alpha_amplitude(&built, 24.0, &x0)
    };
    assert!(step(0.27) < 1e-6);
    assert!((step(0.28) - stable).abs() < 1e-6 * stable);
    assert!(
        0.28 < 0.6 * trigger,
        "the step threshold is well below the trigger amplitude"
    );
}
