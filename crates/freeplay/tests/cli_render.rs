//! Figures a reader can use (issue 16): every SVG that `freeplay run` writes for each example
//! of `examples/` renders (resvg, through `svgcheck`) to a picture that is not blank and keeps
//! every text inside the canvas; `index.html` shows every one of them.
//!
//! A figure that fails today is listed in [`KNOWN_FAILURES`] with the reason: it is reported
//! on stderr, not asserted, until the plot layer fixes it (the test then asks for the entry to
//! be removed). Every other figure must pass.

use std::path::Path;

use crate::common::{example_run, examples};

/// `(example stem, figure file, why it fails)`: failures of the render check found when the
/// check was introduced, to be fixed in the plot layer (crates/studies/src/plot.rs).
const KNOWN_FAILURES: &[(&str, &str, &str)] = &[];

/// The SVG files directly in `dir`, sorted.
fn svgs(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".svg"))
        .collect();
    v.sort();
    v
}

#[test]
fn every_figure_of_every_example_renders_with_its_text_on_the_canvas() {
    let (mut failures, mut known, mut checked) = (Vec::new(), Vec::new(), 0);
    let mut fixed: Vec<String> = Vec::new();
    let (mut texts, mut min_ink, mut render_s) = (0, f64::INFINITY, 0.0);
    for ex in examples() {
        let stem = ex.file_stem().unwrap().to_string_lossy().into_owned();
        // The run `cli_examples` checks too (common::example_run: once per process).
        let (o, out) = example_run(&stem);
        assert_eq!(o.code, 0, "{stem}: {}", o.stderr);
        let figures = svgs(out);
        assert!(!figures.is_empty(), "{stem}: no SVG written");
        let index = std::fs::read_to_string(out.join("index.html")).unwrap();
        for f in &figures {
            checked += 1;
            let svg = std::fs::read_to_string(out.join(f)).unwrap();
            assert!(
                index.contains(&format!("<img src=\"{f}\"")),
                "{stem}: index.html does not show {f}"
            );
            let start = std::time::Instant::now();
            let checked_svg = svgcheck::check(&svg);
            render_s += start.elapsed().as_secs_f64();
            let problems = match checked_svg {
                Ok(r) => {
                    texts += r.texts;
                    min_ink = min_ink.min(r.ink);
                    Vec::new()
                }
                Err(ps) => ps.iter().map(|p| format!("{stem}/{f}: {p}")).collect(),
            };
            let listed = KNOWN_FAILURES.iter().find(|(s, n, _)| *s == stem && n == f);
            match (listed, problems.is_empty()) {
                (Some(_), true) => fixed.push(format!("{stem}/{f}")),
                (Some((_, _, why)), false) => {
                    known.push(format!("{} (known: {why})", problems.join("; ")))
                }
                (None, _) => failures.extend(problems),
            }
        }
    }
    eprintln!(
        "render check: {checked} figures, {texts} texts, least ink {:.1} %, {render_s:.2} s",
        100.0 * min_ink
    );
    for k in &known {
        eprintln!("known render failure, to be fixed in the plot layer: {k}");
    }
    assert!(checked >= examples().len(), "{checked} figures");
    assert!(
        fixed.is_empty(),
        "these figures pass now: remove them from KNOWN_FAILURES: {fixed:?}"
    );
    assert!(
        failures.is_empty(),
        "{} problem(s) in {checked} figures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
