//! The analysis registry (`scenario::analysis`): the tag serde writes for each kind is the
//! registry's.

use scenario::analysis::ANALYSIS_KINDS;
use scenario::parse::parse;
use serde_json::{json, Value};

/// The tag serde writes for each variant is the registry's: one spelling of each kind. Each
/// kind is read from a scenario file whose only analysis is the smallest object of that kind
/// (the parser hands it to the kind the registry names by its tag).
#[test]
fn serde_tags_are_the_registry_tags() {
    for kind in ANALYSIS_KINDS {
        let mut analysis = minimal(kind);
        analysis["kind"] = json!(kind);
        let file = json!({"version": 1, "name": "x", "airfoil": {"preset": "A1"},
                          "nonlinearities": [{"kind": "freeplay", "dof": 2, "delta_deg": 0.5}],
                          "analyses": [analysis]});
        let s = match parse(&file.to_string()) {
            Ok(s) => s,
            Err(p) => panic!("{kind}: {p:?}"),
        };
        let spec = &s.analyses[0].spec;
        assert_eq!(spec.kind(), *kind);
        let v = serde_json::to_value(spec).unwrap();
        assert_eq!(v["kind"], *kind, "{kind}");
    }
}

/// The smallest object each kind parses from.
fn minimal(kind: &str) -> Value {
    serde_json::from_str(match kind {
        "simulate" => r#"{"speed_m_s": 10}"#,
        "poincare" => r#"{"speed_m_s": 10, "section": {"dof": 1, "quantity": "displacement"}}"#,
        "bifurcation" => r#"{"parameter": "airspeed", "values": [10]}"#,
        "iterative-elt" => r#"{"v_max_m_s": 20}"#,
        "describing-function" | "hb3" => r#"{"v_max_m_s": 20}"#,
        "map" => {
            r#"{"axes": [{"parameter": "freeplay-size", "nonlinearity": 0, "values": [0.5]}],
                "inner": {"kind": "simulate", "speed_m_s": 10}}"#
        }
        "lco-continuation" => {
            r#"{"parameter": "airspeed", "from": 10, "to": 20, "start": {"speed_m_s": 15}}"#
        }
        "modes" => r#"{"speeds_m_s": [10]}"#,
        "freeplay-allowable" => {
            r#"{"nonlinearity": 0, "amplitude_limit_deg": 1, "limit_source": "test",
                "continuation": {"parameter": "airspeed", "from": 10, "to": 20, "start": {"speed_m_s": 15}}}"#
        }
        _ => "{}",
    })
    .unwrap()
}
