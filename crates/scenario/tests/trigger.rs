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
    let (family, _, ex) = scenario::analysis::continuation::exploration(&sc, &built, k).unwrap();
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

/// The disturbance criterion over the whole range (issue 28, item 3): a `freeplay-allowable`
/// with a disturbance on the same section checks the trigger at `report_at` and at 100 more
/// speeds of the range; its allowable gap is the disturbance over the largest trigger
/// amplitude per unit gap at any of them — here at the lowest check speed with a stable LCO
/// (just above the Neimark–Sacker point), not a `report_at` one: the trigger grows towards
/// the fold.
#[test]
fn the_disturbance_is_checked_over_the_whole_range() {
    let mut v = example();
    // From below the fold (20.63 m/s), so that the branch turns onto the unstable LCO.
    let (lo, hi, d, delta) = (20.0, 26.5, 0.4, 0.5);
    let k = serde_json::json!({
        "parameter": "airspeed", "from": lo, "to": hi,
        "start": { "speed_m_s": 24.0, "initial_conditions": [ { "dof": "alpha", "displacement_deg": 3.0 } ], "t_settle_s": 120.0 },
        "report_at": [23.0, 25.0], "max_points": 300
    });
    v["analyses"] = serde_json::json!([{
        "kind": "freeplay-allowable", "nonlinearity": 0, "amplitude_limit_deg": 2.0,
        "limit_source": "test", "disturbance_deg": d, "continuation": k
    }]);
    let run = |v: &Value| -> Value {
        let (sc, built) = scenario::check(&v.to_string()).unwrap();
        serde_json::from_str(&output::results_json(&scenario::run::run(
            &sc,
            &built,
            &NoProgress,
        )))
        .unwrap()
    };
    let r = run(&v);
    let x = &r["analyses"][0]["result"];
    assert_eq!(r["analyses"][0]["status"], "ok", "{r}");
    assert_eq!(x["method"], "homogeneity");
    assert_eq!(x["limited_by"], "trigger");
    assert_eq!(
        x["speeds"].as_array().unwrap().len(),
        2,
        "only report_at is listed"
    );
    // The same continuation alone, its report_at the analysis' check speeds.
    let mut alone = v.clone();
    let mut c = k.clone();
    c["kind"] = serde_json::json!("lco-continuation");
    c["envelope"] = serde_json::json!(true);
    let mut speeds = vec![23.0, 25.0];
    speeds.extend((0..100).map(|i| lo + (hi - lo) * (i as f64 + 0.5) / 100.0));
    c["report_at"] = serde_json::json!(speeds);
    alone["analyses"] = serde_json::json!([c]);
    let e = run(&alone);
    let all = e["analyses"][0]["result"]["envelope"]["speeds"]
        .as_array()
        .unwrap()
        .clone();
    // Below the Neimark–Sacker point (21.49 m/s) there is no stable LCO to trigger.
    for s in &all {
        let u = s["speed_m_s"].as_f64().unwrap();
        let want = if u < 21.48 {
            "no-stable-lco"
        } else {
            "amplitude"
        };
        if !(21.48..=21.5).contains(&u) {
            assert_eq!(s["trigger"], want, "{s}");
        }
    }
    let at: Vec<(f64, f64)> = all
        .iter()
        .filter(|s| s["trigger"] == "amplitude")
        .map(|s| {
            (
                s["speed_m_s"].as_f64().unwrap(),
                d / (s["trigger_amplitude"].as_f64().unwrap() / delta),
            )
        })
        .collect();
    let (v_min, g_min) = at
        .iter()
        .copied()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    assert_eq!(x["allowable_gap"].as_f64(), Some(g_min));
    assert!(
        v_min < 23.0,
        "the check speed that limits is below the report_at ones: {v_min}"
    );
    let at_report = at
        .iter()
        .filter(|a| a.0 == 23.0 || a.0 == 25.0)
        .map(|a| a.1)
        .fold(f64::INFINITY, f64::min);
    assert!(
        g_min < at_report,
        "{g_min} vs {at_report} at report_at only"
    );
}
