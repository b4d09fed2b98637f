//! Issue 11, item 11: every user-facing quantity is in the unit its DOF uses elsewhere
//! (degrees on a rotation, metres on the plunge), modes count from 1 everywhere, and a bad
//! Roger lag is blamed on `aerodynamics.lags`, not on the mass matrix.

use scenario::{self, output, NoProgress};
use serde_json::{json, Value};

fn problems(s: &Value) -> Vec<(String, String)> {
    match scenario::check(&s.to_string()) {
        Ok(_) => Vec::new(),
        Err(p) => p.into_iter().map(|p| (p.path, p.message)).collect(),
    }
}

fn run(s: &Value) -> Value {
    let (sc, b) = scenario::check(&s.to_string()).unwrap_or_else(|p| panic!("{p:?}"));
    let out = scenario::run::run(&sc, &b, &NoProgress);
    serde_json::from_str(&output::results_json(&out)).unwrap()
}

fn a1(nonlinearities: Value, analyses: Value) -> Value {
    json!({"version": 1, "airfoil": {"preset": "A1"},
           "nonlinearities": nonlinearities, "analyses": analyses})
}

fn simulate_lco(lco: Value) -> Value {
    a1(
        json!([{"kind": "freeplay", "dof": 2, "delta_deg": 0.5}]),
        json!([{"kind": "simulate", "speed_m_s": 30.0, "t_end_s": 6.0, "lco": lco}]),
    )
}

#[test]
fn lco_tolerance_in_degrees_is_the_same_detector_as_in_radians() {
    // The detector watches β (the freeplay DOF): 1e-5° is 1e-5·π/180 rad.
    let deg = run(&simulate_lco(json!({"tolerance_deg": 1e-5, "package": 10})));
    let rad = run(&simulate_lco(
        json!({"tolerance": 1e-5f64.to_radians(), "package": 10}),
    ));
    let (d, r) = (&deg["analyses"][0]["result"], &rad["analyses"][0]["result"]);
    assert_eq!(d["t_stop_s"], r["t_stop_s"], "{d}");
    // The conversion matters: the same number read as radians stops elsewhere.
    let raw = run(&simulate_lco(json!({"tolerance": 1e-5, "package": 10})));
    assert_ne!(raw["analyses"][0]["result"]["t_stop_s"], d["t_stop_s"]);
    assert_eq!(d["classification"], r["classification"]);
    assert_eq!(d["dofs"], r["dofs"]);
}

#[test]
fn lco_tolerance_unit_follows_the_watched_dof() {
    // β watched: metres are refused, and the message names the degree field.
    let p = problems(&simulate_lco(json!({"tolerance_m": 1e-6})));
    assert!(
        p.iter()
            .any(|(k, m)| k == "analyses[0].lco.tolerance_m" && m.contains("tolerance_deg")),
        "{p:?}"
    );
    // Two forms at once are refused.
    let p = problems(&simulate_lco(
        json!({"tolerance_deg": 1e-6, "tolerance": 1e-8}),
    ));
    assert!(
        p.iter()
            .any(|(k, m)| k == "analyses[0].lco.tolerance" && m.contains("one of")),
        "{p:?}"
    );
    // The plunge watched (observe [0]): degrees are refused, metres accepted.
    let plunge = |lco: Value| {
        a1(
            json!([{"kind": "freeplay", "dof": 0, "delta_m": 0.001}]),
            json!([{"kind": "simulate", "speed_m_s": 20.0, "t_end_s": 1.0, "lco": lco}]),
        )
    };
    let p = problems(&plunge(json!({"tolerance_deg": 1e-6})));
    assert!(
        p.iter()
            .any(|(k, m)| k == "analyses[0].lco.tolerance_deg" && m.contains("tolerance_m")),
        "{p:?}"
    );
    assert!(problems(&plunge(json!({"tolerance_m": 1e-9}))).is_empty());
    assert!(!problems(&plunge(json!({"tolerance_m": -1.0}))).is_empty());
}

fn asymmetry(total: Value) -> Value {
    let mut b = json!({"kind": "bifurcation", "parameter": "asymmetry-ratio", "nonlinearity": 0,
                       "values": [0.25], "speed_m_s": 20.0, "t_max_s": 3.0,
                       "initial_conditions": [{"dof": 0, "displacement_m": 0.01}]});
    for (k, v) in total.as_object().unwrap() {
        b[k] = v.clone();
    }
    a1(
        json!([{"kind": "freeplay", "dof": 0, "delta_m": 0.001}]),
        json!([b]),
    )
}

#[test]
fn plunge_asymmetry_total_is_in_metres() {
    // total_deg on the plunge used to be read as metres without a word.
    let p = problems(&asymmetry(json!({"total_deg": 0.004})));
    assert!(
        p.iter()
            .any(|(k, m)| k == "analyses[0].total_deg" && m.contains("total_m")),
        "{p:?}"
    );
    // total_m = 4 mm at p_R = 0.25 is the freeplay δ_L = 3 mm, δ_R = 1 mm (p_R = δ_R/total).
    let r = run(&asymmetry(json!({"total_m": 0.004})));
    let point = &r["analyses"][0]["result"]["branches"][0]["points"][0];
    let direct = run(&a1(
        json!([{"kind": "freeplay", "dof": 0, "delta_left_m": 0.003, "delta_right_m": 0.001}]),
        json!([{"kind": "bifurcation", "parameter": "airspeed", "values": [20.0], "t_max_s": 3.0,
                "initial_conditions": [{"dof": 0, "displacement_m": 0.01}]}]),
    ));
    let want = &direct["analyses"][0]["result"]["branches"][0]["points"][0];
    assert_eq!(point["dofs"], want["dofs"], "{point}\n{want}");
    assert_eq!(point["classification"], want["classification"]);
    // On a rotation it stays total_deg, and total_m is refused there.
    let rot = |total: Value| {
        let mut s = asymmetry(total);
        s["nonlinearities"] = json!([{"kind": "freeplay", "dof": 2, "delta_deg": 0.5}]);
        s["analyses"][0]["initial_conditions"] = json!([]);
        s
    };
    assert!(problems(&rot(json!({"total_deg": 1.0}))).is_empty());
    let p = problems(&rot(json!({"total_m": 1.0})));
    assert!(
        p.iter()
            .any(|(k, m)| k == "analyses[0].total_m" && m.contains("total_deg")),
        "{p:?}"
    );
}

#[test]
fn modes_count_from_one_in_results_csv_and_legend() {
    let s = json!({"version": 1, "airfoil": {"preset": "A1"},
                   "analyses": [{"kind": "flutter", "v_min_m_s": 1.0, "v_max_m_s": 60.0,
                                 "speed_step_m_s": 0.5}]});
    let (sc, b) = scenario::check(&s.to_string()).unwrap();
    let out = scenario::run::run(&sc, &b, &NoProgress);
    let r: Value = serde_json::from_str(&output::results_json(&out)).unwrap();
    let res = &r["analyses"][0]["result"];
    let n = res["n_modes"].as_u64().unwrap();
    let modes: Vec<u64> = res["crossings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["mode"].as_u64().unwrap())
        .collect();
    assert!(!modes.is_empty());
    assert!(
        modes.iter().all(|&m| (1..=n).contains(&m)),
        "{modes:?} of {n}"
    );
    let files = output::files(&out);
    let text = |suffix: &str| {
        let (_, b) = files.iter().find(|(f, _)| f.ends_with(suffix)).unwrap();
        String::from_utf8(b.clone()).unwrap()
    };
    let csv_modes: std::collections::BTreeSet<u64> = text(".vgf.csv")
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(csv_modes, (1..=n).collect());
    // The destabilising crossing's mode is drawn under the same number.
    let svg = text(".vgf.svg");
    let labels: Vec<&str> = svg
        .split('<')
        .filter_map(|t| t.split_once('>').map(|(_, x)| x.trim()))
        .filter(|x| x.starts_with("mode "))
        .collect();
    assert_eq!(labels.len() as u64, n, "{labels:?}");
    for m in 1..=n {
        assert!(labels.contains(&format!("mode {m}").as_str()), "{labels:?}");
    }
}

#[test]
fn extreme_lags_are_blamed_on_the_lags() {
    for (lags, bad) in [
        (json!([1e12, 0.3]), 0),
        (json!([0.0455, 1e300]), 1),
        (json!([1e-300, 0.3]), 0),
    ] {
        let mut s = simulate_lco(json!({}));
        s["aerodynamics"] = json!({"lags": lags});
        let p = problems(&s);
        assert!(
            p.iter()
                .any(|(k, m)| k == &format!("aerodynamics.lags[{bad}]")
                    && m.contains("condition number")
                    && !m.contains("mass")),
            "{lags}: {p:?}"
        );
    }
    // Ordinary and many lags stay accepted.
    for lags in [
        json!([0.0455, 0.3]),
        json!([0.2, 0.4, 0.6, 0.8]),
        json!([0.01, 5.0]),
    ] {
        let mut s = simulate_lco(json!({}));
        s["aerodynamics"] = json!({"lags": lags});
        assert!(problems(&s).is_empty(), "{lags}");
    }
}

/// Item 7: `check` refuses an explicit step beyond its stability limit, as `run` does, and
/// names the sweep value where the limit binds (the lag roots −γV/b grow with the speed, so
/// the fastest speed of an airspeed sweep).
#[test]
fn check_refuses_an_unstable_rk_step_at_the_binding_speed() {
    let sweep = |to: f64| {
        a1(
            json!([{"kind": "freeplay", "dof": 2, "delta_deg": 0.5}]),
            json!([{"kind": "bifurcation", "parameter": "airspeed", "from": 5.0, "to": to,
                    "n_points": 5, "t_max_s": 1.0,
                    "integration": {"method": "rk4-henon", "dt_s": 0.004}}]),
        )
    };
    let p = problems(&sweep(45.0));
    assert_eq!(p.len(), 1, "{p:?}");
    assert_eq!(p[0].0, "analyses[0].integration.dt_s");
    assert!(
        p[0].1.contains("V = 45 m/s") && p[0].1.contains("stability limit"),
        "{p:?}"
    );
    // At the lower speeds the same step is stable; the check and the run agree on it.
    assert!(problems(&sweep(20.0)).is_empty());
    let r = run(&sweep(20.0));
    assert_eq!(r["analyses"][0]["status"], "ok", "{}", r["analyses"][0]);
    // The exact propagator has no limit.
    let mut s = sweep(45.0);
    s["analyses"][0]["integration"]["method"] = json!("exact");
    assert!(problems(&s).is_empty());
}

/// Campaign: slip-only friction alone at 30 m/s on A1 (C = 1 N m/m on β, β₀ = 1°) swung to
/// ±12.6° with no word, though Coulomb friction only dissipates. Every time-domain result of a
/// slip-only scenario with acting friction now carries the warning; the stick model's does not.
#[test]
fn slip_only_friction_results_carry_the_artefact_warning() {
    let s = |model: &str| {
        json!({"version": 1, "airfoil": {"preset": "A1"}, "friction_model": model,
               "nonlinearities": [{"kind": "friction", "dof": 2, "torque_nm_per_m": 1.0}],
               "analyses": [{"kind": "simulate", "speed_m_s": 30.0, "t_end_s": 2.0,
                             "initial_conditions": [{"dof": 2, "displacement_deg": 1.0}]},
                            {"kind": "flutter", "v_max_m_s": 40.0}]})
    };
    let has = |r: &Value, i: usize| {
        r["analyses"][i]["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w.as_str().unwrap().contains("slip-only"))
    };
    let slip = run(&s("slip-only"));
    assert!(has(&slip, 0), "{}", slip["analyses"][0]);
    // Not on a linear analysis, and not with the stick model.
    assert!(!has(&slip, 1));
    let stick = run(&s("stick"));
    assert!(!has(&stick, 0));
    // The stick model holds β at its initial 1° (the spring torque is below C): no extremum,
    // and the mean of the steady window is the initial deflection.
    let res = &stick["analyses"][0]["result"];
    assert_eq!(res["dofs"][0]["extremes_deg"], json!([]), "{res}");
    assert!(
        (res["mean_deg"].as_f64().unwrap() - 1.0).abs() < 1e-9,
        "{res}"
    );
}
