//! The results schema (`scenario::results_schema`): every kind of the registry with its own
//! result type, draft 2020-12.

use scenario::analysis::ANALYSIS_KINDS;
use scenario::results_schema::results_schema;

/// The schema names every kind of the registry, each with its own result type.
#[test]
fn every_kind_has_its_result_schema() {
    let s = results_schema();
    let text = s.to_string();
    for kind in ANALYSIS_KINDS {
        assert!(text.contains(&format!("\"const\":\"{kind}\"")), "{kind}");
    }
    for name in [
        "FlutterResult",
        "SimulateResult",
        "BifurcationResult",
        "PoincareResult",
        "DescribingResult",
        "IterativeResult",
        "MapResult",
        "ContinuationResult",
        "ModesResult",
    ] {
        assert!(s["$defs"].get(name).is_some(), "{name} not in $defs");
    }
    assert_eq!(s["$schema"], "https://json-schema.org/draft/2020-12/schema");
}
