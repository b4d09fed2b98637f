//! The `linear` and `ch4` targets, run once and checked twice:
//! - one quantity, one record: they (which both need A1's and A2's flutter speeds) record
//!   every id once between them; `reproduce all` refuses duplicates at run time too
//!   (`reproduce::duplicate_ids`);
//! - figures a reader can use (issue 16): every SVG figure they draw renders (resvg, through
//!   `svgcheck`) to a picture that is not blank and keeps every text inside the canvas, and
//!   the contact sheet `figures.html` shows each of them.
//!
//! They are the targets fast enough for CI (the other three take most of the ~75 s of `all`).
//! A figure that fails the render check today is listed in [`KNOWN_FAILURES`] with the reason:
//! reported on stderr, not asserted, until the plot layer fixes it (the test then asks for
//! the entry to be removed). Every other figure must pass.

use std::sync::OnceLock;

use reproduce::{duplicate_ids, figures_html, run_target, Output};
use studies::progress::NoProgress;

/// `(figure path, why it fails)`: failures of the render check found when the check was
/// introduced, to be fixed in the plot layer (crates/studies/src/plot.rs).
const KNOWN_FAILURES: &[(&str, &str)] = &[];

/// The outputs of `linear` and `ch4`, computed once for every test of this file.
fn outputs() -> &'static [(&'static str, Output); 2] {
    static OUT: OnceLock<[(&str, Output); 2]> = OnceLock::new();
    OUT.get_or_init(|| {
        faer::set_global_parallelism(faer::Par::Seq);
        let run = |t: &'static str| (t, run_target(t, &NoProgress).unwrap());
        [run("linear"), run("ch4")]
    })
}

#[test]
fn linear_and_ch4_share_no_record_id() {
    let [(_, linear), (_, ch4)] = outputs();
    let dup = duplicate_ids(&[("linear", linear), ("ch4", ch4)]);
    assert!(dup.is_empty(), "ids recorded twice: {dup:?}");
    // ch4's figures still use the flutter speeds: the ids it depends on are linear's.
    assert!(linear.records.iter().any(|r| r.id == "A2.V_F"));
    assert!(ch4.records.iter().all(|r| r.id != "A2.V_F"));
}

#[test]
fn linear_and_ch4_figures_render_with_their_text_on_the_canvas() {
    let (mut failures, mut known, mut fixed, mut checked) = (Vec::new(), Vec::new(), Vec::new(), 0);
    let mut sheet = Vec::new();
    let (mut texts, mut min_ink, mut render_s) = (0, f64::INFINITY, 0.0);
    for (target, out) in outputs() {
        let mut figs = Vec::new();
        for (rel, bytes) in out.files.iter().filter(|(rel, _)| rel.ends_with(".svg")) {
            checked += 1;
            figs.push(rel.as_str());
            let svg = std::str::from_utf8(bytes).unwrap();
            let start = std::time::Instant::now();
            let checked_svg = svgcheck::check(svg);
            render_s += start.elapsed().as_secs_f64();
            let problems: Vec<String> = match checked_svg {
                Ok(r) => {
                    texts += r.texts;
                    min_ink = min_ink.min(r.ink);
                    Vec::new()
                }
                Err(ps) => ps.iter().map(|p| format!("{target}: {rel}: {p}")).collect(),
            };
            match (
                KNOWN_FAILURES.iter().find(|(f, _)| f == rel),
                problems.is_empty(),
            ) {
                (Some(_), true) => fixed.push(rel.clone()),
                (Some((_, why)), false) => {
                    known.push(format!("{} (known: {why})", problems.join("; ")))
                }
                (None, _) => failures.extend(problems),
            }
        }
        assert!(!figs.is_empty(), "{target} drew no figure");
        sheet.push((*target, figs));
    }
    let html = figures_html(&sheet);
    for (_, figs) in &sheet {
        for f in figs {
            assert!(
                html.contains(&format!("<img src=\"{f}\"")),
                "figures.html does not show {f}"
            );
        }
    }
    eprintln!(
        "render check: {checked} figures, {texts} texts, least ink {:.1} %, {render_s:.2} s",
        100.0 * min_ink
    );
    for k in &known {
        eprintln!("known render failure, to be fixed in the plot layer: {k}");
    }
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
