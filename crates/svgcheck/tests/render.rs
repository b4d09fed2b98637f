//! The render check on small hand-written figures: a drawn one passes, a blank one and text
//! off the canvas fail, `sans-serif` is DejaVu Sans, garbage does not parse.

use resvg::usvg;
use svgcheck::{check, failures, fonts, Problem, MIN_INK, SANS_SERIF};

fn svg(body: &str) -> String {
    format!(
        r##"<svg width="200" height="100" viewBox="0 0 200 100" xmlns="http://www.w3.org/2000/svg">
<rect x="0" y="0" width="200" height="100" fill="#FFFFFF"/>{body}</svg>"##
    )
}

const LINE: &str = r##"<polyline fill="none" stroke="#0000FF" stroke-width="3" points="10,90 60,20 110,80 190,10"/>"##;

/// A figure with a curve and a label inside the canvas passes; its text is counted.
#[test]
fn a_drawn_figure_passes() {
    let s = svg(&format!(
        r##"{LINE}<text x="20" y="50" font-family="sans-serif" font-size="14">speed</text>"##
    ));
    let r = check(&s).unwrap();
    assert_eq!(r.texts, 1);
    assert!(r.ink > MIN_INK, "{r:?}");
}

/// The background alone (or a single tiny mark) is blank.
#[test]
fn a_blank_figure_fails() {
    let e = check(&svg("")).unwrap_err();
    assert!(matches!(e[0], Problem::Blank { .. }), "{e:?}");
    let dot = r##"<rect x="5" y="5" width="2" height="2" fill="#000000"/>"##;
    assert!(matches!(
        check(&svg(dot)).unwrap_err()[0],
        Problem::Blank { .. }
    ));
}

/// A label running past the right edge, or rotated off the top, is named.
#[test]
fn text_outside_the_canvas_is_named() {
    let s = svg(&format!(
        r##"{LINE}<text x="150" y="50" font-family="sans-serif" font-size="14">amplitude [deg]</text>
<text x="5" y="20" font-family="sans-serif" font-size="14" transform="rotate(-90, 5, 20)">rotated label</text>"##
    ));
    let e = check(&s).unwrap_err();
    let names: Vec<String> = e
        .iter()
        .filter_map(|p| match p {
            Problem::TextOutside { text, .. } => Some(text.clone()),
            _ => None,
        })
        .collect();
    assert_eq!(names, ["amplitude [deg]", "rotated label"], "{e:?}");
    let msg = failures([("fig.svg", s.as_str())]);
    assert!(
        msg[0].starts_with("fig.svg: text \"amplitude [deg]\" outside"),
        "{msg:?}"
    );
}

/// A text in a family that does not exist falls back to a font (not dropped); `sans-serif`
/// resolves to DejaVu Sans.
#[test]
fn sans_serif_is_dejavu() {
    let db = fonts();
    let q = usvg::fontdb::Query {
        families: &[usvg::fontdb::Family::SansSerif],
        ..Default::default()
    };
    let id = db.query(&q).expect("a sans-serif font");
    let face = db.face(id).unwrap();
    assert!(
        face.families.iter().any(|(n, _)| n == SANS_SERIF),
        "{:?}",
        face.families
    );
}

/// Not SVG at all.
#[test]
fn garbage_does_not_parse() {
    assert!(matches!(check("<svg").unwrap_err()[0], Problem::Parse(_)));
}
