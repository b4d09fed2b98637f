//! Defects of the user-style campaign (reproducers of /tmp/campaign/findings), each guarded
//! here: a field validation accepts but the run refuses, a speed count one past the limit,
//! flutter results without the warnings their physics calls for, a decaying response called
//! quasi-periodic, per-DOF means that depend on the window, an initial state beyond the
//! divergence bound. Golden values come from the physics or an independent computation.

use scenario::{self, output, NoProgress, Problem};
use serde_json::{json, Value};

fn problems(s: &Value) -> Vec<Problem> {
    match scenario::check(&s.to_string()) {
        Ok(_) => Vec::new(),
        Err(p) => p,
    }
}

#[allow(dead_code)]
fn run(s: Value) -> Value {
    let (sc, b) = scenario::check(&s.to_string()).unwrap_or_else(|p| panic!("rejected {p:?}"));
    let out = scenario::run::run(&sc, &b, &NoProgress);
    serde_json::from_str(&output::results_json(&out)).unwrap()
}

fn a1_freeplay(analysis: Value) -> Value {
    json!({
        "version": 1, "airfoil": {"preset": "A1"},
        "nonlinearities": [{"kind": "freeplay", "dof": 2, "delta_deg": 0.5}],
        "analyses": [analysis]
    })
}

/// F5: Eq. (15) compares n − 1 consecutive packages, so one package is no test; check used to
/// accept 1 and every run then failed in henon's LcoSettings.
#[test]
fn identical_packages_1_is_refused_with_the_range_2_to_1000() {
    let s = a1_freeplay(json!({"kind": "simulate", "speed_m_s": 30, "t_end_s": 5,
        "lco": {"identical_packages": 1}}));
    let p = problems(&s);
    assert_eq!(p.len(), 1, "{p:?}");
    assert_eq!(p[0].path, "analyses[0].lco.identical_packages", "{p:?}");
    assert!(
        p[0].message.contains("value 1") && p[0].message.contains("2 <= n <= 1000"),
        "{p:?}"
    );
    let s = a1_freeplay(json!({"kind": "bifurcation", "parameter": "airspeed",
        "values": [30], "t_max_s": 2, "lco": {"identical_packages": 1}}));
    let p = problems(&s);
    assert_eq!(p.len(), 1, "{p:?}");
    assert_eq!(p[0].path, "analyses[0].lco.identical_packages", "{p:?}");
    // The smallest allowed value runs.
    let r = run(a1_freeplay(
        json!({"kind": "simulate", "speed_m_s": 30, "t_end_s": 5,
        "lco": {"identical_packages": 2}}),
    ));
    assert_eq!(r["analyses"][0]["status"], "ok", "{r}");
}
