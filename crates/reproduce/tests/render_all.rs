//! Every figure of the slower reproduction targets (`integration`, `ch3`, `ch5`) rendered with
//! resvg (`svgcheck`): not blank, every text drawn and inside the canvas. `linear` and `ch4`
//! are checked in CI by `unique_ids.rs`; these targets take minutes, so this test is ignored
//! in CI and run with `cargo test --release -p reproduce --test render_all -- --ignored`.

use reproduce::run_target;
use studies::progress::Progress;

#[test]
#[ignore = "runs the integration, ch3 and ch5 targets (minutes); run with --ignored"]
fn slow_targets_figures_render_with_their_text_on_the_canvas() {
    let mut failures = Vec::new();
    let mut n = 0;
    for t in ["integration", "ch3", "ch5"] {
        let out = run_target(t, &Progress::new(t, true)).unwrap();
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
