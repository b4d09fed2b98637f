//! What the `reproduce` program writes beside the records: the contact sheet of the figures by
//! target, and the check for record ids repeated within or across targets.

use reproduce::{duplicate_ids, figures_html, Output};
use studies::report::Record;

fn out(ids: &[&str]) -> Output {
    Output {
        records: ids
            .iter()
            .map(|id| Record::new(*id, "test", None, 1.0, "-").unwrap())
            .collect(),
        files: vec![],
    }
}

/// One heading per target in run order, each followed by its own figures only; names are
/// escaped in text and percent-encoded in links; a target without figures says so.
#[test]
fn figures_html_groups_by_target_and_escapes_names() {
    let page = figures_html(&[
        ("ch4", vec!["figures/fig33_b.svg", "figures/a<&\"x\">.svg"]),
        ("linear", vec!["figures/fig20_A1_vgf.svg"]),
        ("integration", vec![]),
    ]);
    let pos = |s: &str| {
        page.find(s)
            .unwrap_or_else(|| panic!("{s} missing:\n{page}"))
    };
    let (h4, hl, hi) = (
        pos("<h2 id=\"ch4\">"),
        pos("<h2 id=\"linear\">"),
        pos("<h2 id=\"integration\">"),
    );
    assert!(h4 < hl && hl < hi);
    let b = pos("href=\"figures/fig33_b.svg\"");
    let x = pos("<figcaption>a&lt;&amp;&quot;x&quot;&gt;</figcaption>");
    let a1 = pos("<figcaption>fig20_A1_vgf</figcaption>");
    assert!(h4 < b && b < x && x < hl && hl < a1 && a1 < hi);
    assert!(page.contains("href=\"figures/a%3C%26%22x%22%3E.svg\""));
    assert!(!page.contains("a<&"));
    assert!(page[hi..].contains("No figures."));
    assert_eq!(page.matches("loading=\"lazy\"").count(), 3);
    assert!(page.contains("3 figure(s) of 3 target(s)"));
    assert!(page.contains("<a href=\"ch4.md\">ch4.md</a>"));
}

/// A repeated id is found within one target and across targets; distinct ids pass.
#[test]
fn duplicate_ids_are_found() {
    let (a, b) = (out(&["x", "y"]), out(&["z", "x"]));
    assert_eq!(
        duplicate_ids(&[("a", &a), ("b", &b)]),
        vec![("x".to_string(), vec!["a".to_string(), "b".to_string()])]
    );
    let c = out(&["w", "w"]);
    assert_eq!(duplicate_ids(&[("c", &c)]).len(), 1);
    assert!(duplicate_ids(&[("a", &a), ("c", &out(&["q"]))]).is_empty());
}
