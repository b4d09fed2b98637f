//! Clipping of a line to the y range (the axes shared by every figure), seen in the SVG of a
//! line plot with fixed ranges: where a line leaves the range it is cut at the interpolated
//! crossing and marked with an arrow, where it re-enters it starts again at the crossing, and
//! a single point outside is an arrow only.

use figures::{Mark, Plot, Series};

/// The polylines drawn in `stroke` left of the legend column (x < 800 px), as pixel points.
fn polylines(svg: &str, stroke: &str) -> Vec<Vec<(f64, f64)>> {
    svg.split("<polyline")
        .skip(1)
        .filter_map(|p| {
            let tag = p.split("/>").next()?;
            if !tag.contains(&format!(r#"stroke="{stroke}""#)) {
                return None;
            }
            let pts: Vec<(f64, f64)> = tag
                .split(r#"points=""#)
                .nth(1)?
                .split('"')
                .next()?
                .split_whitespace()
                .filter_map(|xy| {
                    let (x, y) = xy.split_once(',')?;
                    Some((x.parse().ok()?, y.parse().ok()?))
                })
                .collect();
            pts.iter().all(|p| p.0 < 800.0).then_some(pts)
        })
        .collect()
}

/// `(text, x, fill)` of every text element.
fn texts(svg: &str) -> Vec<(String, f64, String)> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let (tag, rest) = t.split_once('>')?;
            let attr = |name: &str| -> Option<String> {
                Some(
                    tag.split(&format!(" {name}=\""))
                        .nth(1)?
                        .split('"')
                        .next()?
                        .to_string(),
                )
            };
            let content = rest.split("</text>").next()?.trim().to_string();
            Some((
                content,
                attr("x")?.parse().ok()?,
                attr("fill").unwrap_or_default(),
            ))
        })
        .collect()
}

/// The line `(0, 0) (1, 2) (2, 0) (3, 0.5)` in the range −1 ≤ y ≤ 1 is two pieces,
/// `(0, 0) (0.5, 1)` and `(1.5, 1) (2, 0) (3, 0.5)`, with one exit through the top at x = 0.5
/// (the re-entry at 1.5 is no exit); a single point at y = −5 is one exit through the bottom
/// and no marker. Positions are compared in pixels through the map of a reference line
/// `(0, 1) (3, −1)` drawn in the same chart, to within the SVG's whole-pixel rounding (three
/// rounded coordinates: 1.5 px).
#[test]
fn clip_run_interpolates_where_a_line_leaves_and_reenters() {
    let svg = Plot::new("clip", "x", "y")
        .x_range(0.0, 3.0)
        .y_range(-1.0, 1.0)
        .with(
            Series::new("line", vec![(0.0, 0.0), (1.0, 2.0), (2.0, 0.0), (3.0, 0.5)])
                .mark(Mark::Line),
        )
        .with(Series::new("reference", vec![(0.0, 1.0), (3.0, -1.0)]).mark(Mark::Line))
        .with(Series::new("dot", vec![(1.0, -5.0)]).mark(Mark::Markers))
        .svg()
        .unwrap();
    let reference = polylines(&svg, "#D62728");
    assert_eq!(reference.len(), 1, "{reference:?}");
    let (top_left, bottom_right) = (reference[0][0], *reference[0].last().unwrap());
    let px = |x: f64| top_left.0 + x / 3.0 * (bottom_right.0 - top_left.0);
    let py = |y: f64| top_left.1 + (1.0 - y) / 2.0 * (bottom_right.1 - top_left.1);
    let near = |p: (f64, f64), q: (f64, f64)| (p.0 - q.0).abs() <= 1.5 && (p.1 - q.1).abs() <= 1.5;
    let pieces = polylines(&svg, "#1F77B4");
    let want = [
        vec![(0.0, 0.0), (0.5, 1.0)],
        vec![(1.5, 1.0), (2.0, 0.0), (3.0, 0.5)],
    ];
    assert_eq!(pieces.len(), want.len(), "{pieces:?}");
    for (piece, w) in pieces.iter().zip(&want) {
        assert_eq!(piece.len(), w.len(), "{pieces:?}");
        for (p, &(x, y)) in piece.iter().zip(w) {
            assert!(
                near(*p, (px(x), py(y))),
                "{p:?} is not ({x}, {y}) in {pieces:?}"
            );
        }
    }
    let arrows: Vec<_> = texts(&svg)
        .into_iter()
        .filter(|t| t.0 == "↑" || t.0 == "↓")
        .collect();
    let of = |fill: &str| -> Vec<(String, f64)> {
        arrows
            .iter()
            .filter(|t| t.2 == fill)
            .map(|t| (t.0.clone(), t.1))
            .collect()
    };
    let up = of("#1F77B4");
    assert_eq!(up.len(), 1, "{arrows:?}");
    assert!(up[0].0 == "↑" && (up[0].1 - px(0.5)).abs() <= 1.5, "{up:?}");
    assert!(of("#D62728").is_empty(), "{arrows:?}");
    let down = of("#2CA02C");
    assert_eq!(down.len(), 1, "{arrows:?}");
    assert!(
        down[0].0 == "↓" && (down[0].1 - px(1.0)).abs() <= 1.5,
        "{down:?}"
    );
    // The point outside has no marker: only its legend's triangle is drawn in its colour.
    let markers = svg
        .split("<polygon")
        .skip(1)
        .filter(|p| {
            p.split("/>")
                .next()
                .unwrap_or_default()
                .contains(r##"fill="#2CA02C""##)
        })
        .count();
    assert_eq!(markers, 1);
}

/// The clipping itself, exactly (the figure-level test above sees it through whole pixels):
/// the same line and single point, the cuts at the bound by linear interpolation.
#[test]
fn clip_run_cuts_at_the_bounds_exactly() {
    let run = vec![(0.0, 0.0), (1.0, 2.0), (2.0, 0.0), (3.0, 0.5)];
    let (pieces, exits) = figures::clip_run(&run, -1.0, 1.0);
    assert_eq!(pieces.len(), 2);
    assert_eq!(pieces[0], vec![(0.0, 0.0), (0.5, 1.0)]);
    assert_eq!(pieces[1], vec![(1.5, 1.0), (2.0, 0.0), (3.0, 0.5)]);
    assert_eq!(exits, vec![(0.5, true)]);
    // A single point outside is an exit marker only.
    assert_eq!(
        figures::clip_run(&[(1.0, -5.0)], -1.0, 1.0),
        (vec![], vec![(1.0, false)])
    );
}
