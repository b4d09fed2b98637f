//! Heat maps (`figures::Heatmap`): every value written, empty cells marked, no data refused.

use figures::{Heatmap, PlotError};

#[test]
fn heatmap_writes_every_value_and_marks_empty_cells() {
    let h = Heatmap {
        title: "t".into(),
        x_label: "x [deg]".into(),
        y_label: "y [N m/m]".into(),
        x: vec![0.25, 0.5],
        y: vec![0.0, 0.002],
        z: vec![vec![Some(20.0), None], vec![Some(24.5), Some(16.0)]],
        z_label: "onset [m/s]".into(),
        empty_label: "no LCO".into(),
        ..Heatmap::default()
    };
    let svg = h.svg().unwrap();
    let texts: Vec<&str> = svg
        .split("</text>")
        .filter_map(|t| t.rsplit('>').next())
        .map(str::trim)
        .collect();
    for text in ["24.5", "16", "20", "no LCO", "0.002", "onset [m/s]"] {
        assert!(texts.contains(&text), "{text} missing from {texts:?}");
    }
    let empty = Heatmap {
        z: vec![vec![None, None], vec![None, None]],
        ..h
    };
    assert!(matches!(empty.svg(), Err(PlotError::NoData)));
}
