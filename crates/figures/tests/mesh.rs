//! Plan views of box meshes (`figures::BoxMesh`): the planform's shape kept, the control
//! surface named in its colour, the colour bar and its round ticks.

use figures::{BoxMesh, PlotError};

use crate::common::assert_well_formed;

fn grid(nc: usize, ns: usize) -> Vec<[(f64, f64); 4]> {
    let mut out = Vec::new();
    for j in 0..ns {
        for i in 0..nc {
            let (xa, xb) = (i as f64 / nc as f64, (i + 1) as f64 / nc as f64);
            let (ya, yb) = (4.0 * j as f64 / ns as f64, 4.0 * (j + 1) as f64 / ns as f64);
            out.push([(xa, ya), (xa, yb), (xb, yb), (xb, ya)]);
        }
    }
    out
}

/// Every box is a polygon, the plot keeps the planform's shape (equal scales), the control
/// surface is filled in its colour and named, and a colour map has its bar and label.
#[test]
fn a_mesh_keeps_its_shape_and_names_its_control_surface() {
    let boxes = grid(4, 8);
    let mut group = vec![None; 32];
    group[31] = Some(0);
    let m = BoxMesh {
        title: "mesh".into(),
        boxes,
        group,
        groups: vec!["aileron".into()],
        ..BoxMesh::default()
    };
    let svg = m.svg().unwrap();
    assert_well_formed(&svg);
    assert_eq!(svg.matches("<polygon").count(), 32);
    let has_text = |svg: &str, t: &str| svg.lines().any(|l| l.trim() == t);
    assert!(has_text(&svg, "aileron"));
    // The first control surface takes the palette's second colour (the first is the series').
    let hex = "#D62728";
    assert!(svg.contains(hex), "the aileron's colour {hex}");
    // Equal scales: the 4 m span is 4 times the 1 m chord on the page.
    let pts: Vec<Vec<(f64, f64)>> = svg
        .lines()
        .filter(|l| l.contains("<polygon"))
        .map(|l| {
            let p = l
                .split("points=\"")
                .nth(1)
                .unwrap()
                .split('"')
                .next()
                .unwrap();
            p.split_whitespace()
                .map(|xy| {
                    let (x, y) = xy.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect()
        })
        .collect();
    let ext = |f: fn(&(f64, f64)) -> f64| {
        let v: Vec<f64> = pts.iter().flatten().map(f).collect();
        v.iter().copied().fold(f64::MIN, f64::max) - v.iter().copied().fold(f64::MAX, f64::min)
    };
    let ratio = ext(|p| p.0) / ext(|p| p.1);
    assert!((ratio - 4.0).abs() < 0.05, "aspect {ratio}");
    let values: Vec<f64> = (0..32).map(f64::from).collect();
    let map = BoxMesh {
        values,
        value_label: "|dcp| [1/rad]".into(),
        ..m.clone()
    };
    let svg = map.svg().unwrap();
    assert_well_formed(&svg);
    assert!(svg.contains("|dcp| [1/rad]"));
    assert!(has_text(&svg, "30"), "a colour-bar tick at 30");
    let short = BoxMesh {
        values: vec![1.0],
        ..m.clone()
    };
    assert!(matches!(short.svg(), Err(PlotError::NoData)));
    assert!(matches!(BoxMesh::default().svg(), Err(PlotError::NoData)));
}

/// The numbers written as text in `svg` below 50, in document order: with the mesh placed at
/// x, y >= 100 m the axis ticks are larger, so these are the colour bar's (or, without values,
/// the span axis's when it lies below 50).
fn small_numbers(svg: &str) -> Vec<f64> {
    svg.split("</text>")
        .filter_map(|t| t.rsplit('>').next()?.trim().parse::<f64>().ok())
        .filter(|v| *v < 50.0)
        .collect()
}

/// Boxes of a `chord` × `span` grid, corners `(x, y)` from `(x0, y0)`.
fn placed(x0: f64, chord: f64, y0: f64, span: f64) -> Vec<[(f64, f64); 4]> {
    grid(2, 4)
        .into_iter()
        .map(|b| b.map(|(x, y)| (x0 + chord * x, y0 + span * y / 4.0)))
        .collect()
}

/// The ticks are round numbers, about five, covering the range: of the colour bar
/// (0 to the largest value 6.2: 0, 2, 4, 6), of the span axis (the planform padded by 3 % of
/// its extent, here to about -0.7 … 1.3 m: -0.5, 0, 0.5, 1), and a degenerate range (every
/// value 0: the colour bar's single tick 0 — the only degenerate range the figure makes, its
/// bar starting at 0 and its axes padded).
#[test]
fn ticks_are_round() {
    let boxes = placed(100.0, 1.0, 100.0, 4.0);
    let mut values = vec![1.0; boxes.len()];
    values[3] = 6.2;
    let bar = BoxMesh {
        title: "ticks".into(),
        boxes: boxes.clone(),
        values,
        value_label: "v".into(),
        ..BoxMesh::default()
    };
    let svg = bar.svg().unwrap();
    assert_well_formed(&svg);
    assert_eq!(small_numbers(&svg), vec![0.0, 2.0, 4.0, 6.0]);
    // Span S padded by 0.03 S at both ends to -0.7 … 1.3: S = 2 / 1.06.
    let s = 2.0 / 1.06;
    let axis = BoxMesh {
        title: "ticks".into(),
        boxes: placed(100.0, 0.5, -0.7 + 0.03 * s, s),
        ..BoxMesh::default()
    };
    let svg = axis.svg().unwrap();
    assert_well_formed(&svg);
    assert_eq!(small_numbers(&svg), vec![-0.5, 0.0, 0.5, 1.0]);
    let flat = BoxMesh {
        values: vec![0.0; boxes.len()],
        ..bar
    };
    let svg = flat.svg().unwrap();
    assert_well_formed(&svg);
    assert_eq!(small_numbers(&svg), vec![0.0]);
}

/// The tick rule itself, exactly, including the degenerate range the figure never makes
/// (`[lo, lo]`: the low end alone, not 0).
#[test]
fn tick_values_are_round_and_cover_the_range() {
    assert_eq!(figures::mesh::ticks(0.0, 6.2), vec![0.0, 2.0, 4.0, 6.0]);
    assert_eq!(figures::mesh::ticks(-0.7, 1.3), vec![-0.5, 0.0, 0.5, 1.0]);
    assert_eq!(figures::mesh::ticks(1.0, 1.0), vec![1.0]);
}
