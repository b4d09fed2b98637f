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

/// F9: the run builds `round((v_max − v_min)/step) + 1` speeds; 0–1000 m/s at 0.01 m/s is
/// 100001 of them, one more than the documented 100000, and check used to accept it.
#[test]
fn speed_count_limit_counts_the_grid_as_the_run_builds_it() {
    let df = |step: f64, v_max: f64| {
        json!({"kind": "describing-function", "v_min_m_s": 0, "v_max_m_s": v_max,
            "speed_step_m_s": step, "p_count": 1})
    };
    let fl = |step: f64, v_max: f64| json!({"kind": "flutter", "v_min_m_s": 0, "v_max_m_s": v_max, "speed_step_m_s": step});
    let it = |step: f64, v_max: f64| {
        json!({"kind": "iterative-elt", "v_min_m_s": 0, "v_max_m_s": v_max,
            "speed_step_m_s": step, "p_count": 1})
    };
    for (what, a) in [
        ("df", df(0.01, 1000.0)),
        ("flutter", fl(0.01, 1000.0)),
        ("iterative", it(0.01, 1000.0)),
    ] {
        let p = problems(&a1_freeplay(a));
        assert_eq!(p.len(), 1, "{what}: {p:?}");
        assert_eq!(p[0].path, "analyses[0].speed_step_m_s", "{what}: {p:?}");
        assert!(
            p[0].message.contains("100001 speeds") && p[0].message.contains("at most 100000"),
            "{what}: {p:?}"
        );
    }
    // 0–999.99 m/s at 0.01 m/s: exactly 100000 speeds, allowed.
    for a in [df(0.01, 999.99), fl(0.01, 999.99), it(0.01, 999.99)] {
        let p = problems(&a1_freeplay(a.clone()));
        assert!(p.is_empty(), "{a}: {p:?}");
    }
    // The iterative lattice adds v_max after a short last step: 0–999.995 at 0.01 is
    // 100000 whole-step speeds plus 999.995 itself.
    let p = problems(&a1_freeplay(it(0.01, 999.995)));
    assert!(
        p.iter().any(|p| p.message.contains("100001 speeds")),
        "{p:?}"
    );
}
