//! Sweeps that start at `V = 0`: at rest there is no aerodynamic damping, so the undamped
//! structural modes have `g = 0` exactly and the sign of the computed damping is round-off.
//! No analysis may report a crossing or an LCO branch there: a sweep from 0 finds exactly what
//! the same sweep from its first step finds.

use scenario::NoProgress;
use serde_json::{json, Value};

fn results(s: Value) -> Value {
    let (s, b) = scenario::check(&s.to_string()).unwrap_or_else(|p| panic!("{p:?}"));
    let out = scenario::run::run(&s, &b, &NoProgress);
    let r: Value = serde_json::from_str(&scenario::output::results_json(&out)).unwrap();
    for a in r["analyses"].as_array().unwrap() {
        assert_eq!(a["status"], "ok", "{a}");
    }
    r
}

fn scenario_with(analysis: Value, friction: bool) -> Value {
    let mut nl = vec![json!({"kind": "freeplay", "dof": 2, "delta_deg": 0.5})];
    if friction {
        nl.push(json!({"kind": "friction", "dof": 2, "torque_nm_per_m": 0.0025}));
    }
    json!({"version": 1, "airfoil": {"preset": "A1"}, "nonlinearities": nl,
           "analyses": [analysis]})
}

#[test]
fn flutter_from_zero_speed_has_the_crossings_of_the_default_sweep() {
    let from = |v_min: f64| {
        let r = results(scenario_with(
            json!({"kind": "flutter", "v_min_m_s": v_min, "v_max_m_s": 80.0}),
            false,
        ));
        r["analyses"][0]["result"]["crossings"]
            .as_array()
            .unwrap()
            .clone()
    };
    let (zero, first) = (from(0.0), from(0.1));
    assert!(!first.is_empty());
    assert_eq!(zero.len(), first.len(), "{zero:?}\n{first:?}");
    for (a, b) in zero.iter().zip(&first) {
        assert_eq!(a["direction"], b["direction"]);
        let (va, vb) = (
            a["speed_m_s"].as_f64().unwrap(),
            b["speed_m_s"].as_f64().unwrap(),
        );
        assert!((va - vb).abs() < 1e-5, "{a} {b}");
    }
}

/// Every LCO point of an ELT result, `(speed, frequency)`, sorted.
fn points(r: &Value) -> Vec<(f64, f64)> {
    let mut v: Vec<(f64, f64)> = r["analyses"][0]["result"]["branches"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|b| b["points"].as_array().unwrap().clone())
        .map(|p| {
            (
                p["speed_m_s"].as_f64().unwrap(),
                p["frequency_hz"].as_f64().unwrap(),
            )
        })
        .collect();
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    v
}

#[test]
fn describing_function_methods_from_zero_speed_report_no_branch_at_rest() {
    for (kind, step, friction) in [
        ("describing-function", 0.5, false),
        ("hb3", 0.5, false),
        ("iterative-elt", 1.5, true),
    ] {
        let run = |v_min: f64| {
            results(scenario_with(
                json!({"kind": kind, "v_min_m_s": v_min, "v_max_m_s": 45.0,
                       "speed_step_m_s": step, "p_count": 12}),
                friction,
            ))
        };
        let (zero, first) = (points(&run(0.0)), points(&run(step)));
        assert!(!first.is_empty(), "{kind}");
        assert!(zero.iter().all(|p| p.0 > 1e-3), "{kind}: {zero:?}");
        assert_eq!(zero.len(), first.len(), "{kind}:\n{zero:?}\n{first:?}");
        for (a, b) in zero.iter().zip(&first) {
            assert!(
                (a.0 - b.0).abs() < 1e-4 && (a.1 - b.1).abs() < 1e-4,
                "{kind}: {a:?} {b:?}"
            );
        }
    }
}
