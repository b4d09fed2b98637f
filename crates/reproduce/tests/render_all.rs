//! Every figure of the slower reproduction targets (`integration`, `ch3`, `ch5`, `wings`) rendered with
//! resvg (`svgcheck`): not blank, every text drawn and inside the canvas. `linear` and `ch4`
//! are checked in CI by `unique_ids.rs`; these targets take minutes, so this test is ignored
//! in CI and run with `cargo test --release -p reproduce --test main render_all -- --ignored`.

use reproduce::run_target;
use studies::progress::NoProgress;

#[test]
#[ignore = "runs the integration, ch3, ch5 and wings targets (minutes); run with --ignored"]
fn slow_targets_figures_render_with_their_text_on_the_canvas() {
    let mut failures = Vec::new();
    let mut n = 0;
    for t in ["integration", "ch3", "ch5", "wings"] {
        let out = run_target(t, &NoProgress).unwrap();
        let svgs: Vec<(String, String)> = out
            .files
            .iter()
            .filter(|(name, _)| name.ends_with(".svg"))
            .map(|(name, bytes)| (name.clone(), String::from_utf8(bytes.clone()).unwrap()))
            .collect();
        n += svgs.len();
        failures.extend(svgcheck::failures(
            svgs.iter().map(|(a, b)| (a.as_str(), b.as_str())),
        ));
    }
    assert!(n > 40, "only {n} figures");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The `wings` target records the ids issue 13 names (a contract), each finite, the Goland
/// ones against a published value and our own variant's without one.
#[test]
#[ignore = "runs the wings target (minutes); run with --ignored"]
fn wings_records_the_contract_ids() {
    let out = run_target("wings", &NoProgress).unwrap();
    let get = |id: &str| {
        out.records
            .iter()
            .find(|r| r.id == id)
            .unwrap_or_else(|| panic!("{id} missing"))
    };
    for id in ["goland.V_F", "goland.omega_F"] {
        assert!(get(id).thesis.is_some(), "{id} has no published value");
    }
    assert!(get("goland.n_modes_converged").ours >= 1.0);
    for id in [
        "goland_aileron.V_F",
        "goland_aileron.lco_onset_V_over_VF",
        "goland_aileron.U1_over_delta_at_0.8VF",
    ] {
        let r = get(id);
        assert!(r.thesis.is_none() && r.ours.is_finite(), "{id}");
    }
}
