//! V-g-f diagrams (`figures::vgf`): well formed, markers filled below and hollow above g = 0,
//! non-finite points skipped, no data refused, grids, labels in the legend column.

use figures::{vgf_svg, vgf_svg_grid, PlotError, VgfFigure, VgfMarker, VgfPoint, VgfSeries};

use crate::common::{assert_well_formed, circles, svg_width, text_x};

/// Width of a V-g-f diagram without its legend column \[px\] (`VGF_SIZE` of src/vgf.rs): the
/// legend column starts right of it.
const VGF_SIZE_X: f64 = 800.0;

fn pt(speed_m_s: f64, g: f64, freq_hz: f64) -> VgfPoint {
    VgfPoint {
        speed_m_s,
        g,
        freq_hz,
    }
}

/// Two branches, the second crossing g = 0 at 5 m/s.
fn sample() -> VgfFigure {
    VgfFigure {
        title: "Fig. 20 test".into(),
        subtitle: String::new(),
        series: vec![
            VgfSeries {
                label: "plunge".into(),
                points: (0..=10)
                    .map(|i| pt(i as f64, -0.05 - 0.01 * i as f64, 3.0 - 0.05 * i as f64))
                    .collect(),
            },
            VgfSeries {
                label: "pitch".into(),
                points: (0..=10)
                    .map(|i| pt(i as f64, 0.02 * (i as f64 - 5.0), 5.0 - 0.1 * i as f64))
                    .collect(),
            },
        ],
        markers: vec![VgfMarker {
            speed_m_s: 5.0,
            label: "V_F1".into(),
        }],
    }
}

#[test]
fn vgf_is_well_formed_with_title_legend_axes_and_marker_label() {
    let svg = vgf_svg(&sample()).unwrap();
    assert_well_formed(&svg);
    for text in [
        "Fig. 20 test",
        "plunge",
        "pitch",
        "V [m/s]",
        "g [-]",
        "f [Hz]",
        "V_F1 = 5 m/s",
    ] {
        assert!(svg.contains(text), "missing text {text:?}");
    }
}

#[test]
fn markers_filled_below_and_hollow_above_g_zero() {
    // Series 0 (circles, first palette colour): branch crosses g = 0; g < 0 at 2 of 4
    // points. In each of the two panels 2 filled + 2 hollow, plus the legend marker (a
    // filled disc with its outline).
    let fig = VgfFigure {
        title: "crossing".into(),
        subtitle: String::new(),
        series: vec![VgfSeries {
            label: "mode".into(),
            points: vec![
                pt(1.0, -0.2, 2.0),
                pt(2.0, -0.1, 2.1),
                pt(3.0, 0.0, 2.2),
                pt(4.0, 0.1, 2.3),
            ],
        }],
        markers: vec![],
    };
    let svg = vgf_svg(&fig).unwrap();
    assert_eq!(circles(&svg, "#1F77B4"), (2 * 2 + 1, 2 * 2 + 1));
}

#[test]
fn non_finite_points_are_skipped() {
    let mut fig = sample();
    fig.series[0].points[3].g = f64::NAN;
    fig.series[0].points[4].freq_hz = f64::INFINITY;
    fig.series[0].points[5].speed_m_s = f64::NEG_INFINITY;
    fig.markers.push(VgfMarker {
        speed_m_s: f64::NAN,
        label: "bad".into(),
    });
    let svg = vgf_svg(&fig).unwrap();
    assert_well_formed(&svg);
    // Series 0 is all damped: 8 finite points in 2 panels, plus the legend marker.
    assert_eq!(circles(&svg, "#1F77B4"), (8 * 2 + 1, 1));
    assert!(!svg.contains("bad ="));
}

#[test]
fn empty_or_all_non_finite_input_is_no_data() {
    assert_eq!(vgf_svg(&VgfFigure::default()), Err(PlotError::NoData));
    let fig = VgfFigure {
        title: "nan".into(),
        subtitle: String::new(),
        series: vec![VgfSeries {
            label: "x".into(),
            points: vec![pt(f64::NAN, 0.0, 1.0)],
        }],
        markers: vec![VgfMarker {
            speed_m_s: 3.0,
            label: String::new(),
        }],
    };
    assert_eq!(vgf_svg(&fig), Err(PlotError::NoData));
    assert_eq!(vgf_svg_grid(&[], 2), Err(PlotError::NoData));
    assert_eq!(vgf_svg_grid(&[fig], 1), Err(PlotError::NoData));
    assert_eq!(
        vgf_svg_grid(&[sample()], 0),
        Err(PlotError::InvalidColumns { columns: 0 })
    );
}

#[test]
fn degenerate_data_does_not_panic() {
    let cases = [
        vec![pt(5.0, 0.0, 2.0)],                      // single point, g = 0
        vec![pt(5.0, -0.1, 2.0), pt(5.0, -0.1, 2.0)], // all equal
        vec![pt(0.0, 0.0, 0.0)],
        vec![pt(1e-300, -1e-300, 1e-300)],
        vec![pt(-1e300, 1e300, 1e300), pt(1e300, -1e300, -1e300)],
        vec![pt(1.0, 1e-18, 3.0), pt(1.0 + 1e-15, 2e-18, 3.0 + 1e-15)],
    ];
    for points in cases {
        let fig = VgfFigure {
            title: "degenerate".into(),
            subtitle: String::new(),
            series: vec![
                VgfSeries {
                    label: String::new(),
                    points,
                },
                VgfSeries::default(),
            ],
            markers: vec![],
        };
        assert_well_formed(&vgf_svg(&fig).unwrap());
    }
}

#[test]
fn grid_places_all_titles_and_keeps_empty_cells() {
    let figs: Vec<_> = (1..=4)
        .map(|i| {
            let mut f = sample();
            f.title = format!("system {i}");
            if i == 3 {
                f.series.clear();
            }
            f
        })
        .collect();
    let svg = vgf_svg_grid(&figs, 2).unwrap();
    assert_well_formed(&svg);
    // Each cell is the diagram plus its legend column, outside the plot area: as wide as the
    // single diagram of the widest legend (that of `sample()`, whose labels the empty figure's
    // legend is a subset of).
    let cell = svg_width(&vgf_svg(&sample()).unwrap()) as u32;
    assert!(svg.starts_with(&format!(r#"<svg width="{}" height="1800""#, 2 * cell)));
    for i in 1..=4 {
        assert!(svg.contains(&format!("system {i}")));
    }
    assert!(svg.contains("no data"));
    // More columns than figures: one row.
    let svg = vgf_svg_grid(&figs[..2], 5).unwrap();
    assert!(svg.starts_with(&format!(r#"<svg width="{}" height="900""#, 2 * cell)));
}

#[test]
fn vgf_labels_sit_in_the_legend_column_and_dense_branches_have_no_markers() {
    let many = |g0: f64| -> Vec<VgfPoint> {
        (0..300)
            .map(|i| pt(i as f64 * 0.2, g0 + 0.002 * i as f64, 3.0 + 0.01 * i as f64))
            .collect()
    };
    let fig = VgfFigure {
        title: "dense".into(),
        subtitle: "A1 · linear".into(),
        series: vec![
            VgfSeries {
                label: "mode 1".into(),
                points: many(-0.3),
            },
            VgfSeries {
                label: "mode 2".into(),
                points: many(-0.1),
            },
        ],
        markers: vec![
            VgfMarker {
                speed_m_s: 10.0,
                label: "V1 (+)".into(),
            },
            VgfMarker {
                speed_m_s: 10.3,
                label: "V2 (-)".into(),
            },
        ],
    };
    let svg = vgf_svg(&fig).unwrap();
    assert_well_formed(&svg);
    assert!(svg.contains("A1 · linear"));
    // No data marker: only the legend's line samples.
    assert_eq!(circles(&svg, "#1F77B4"), (0, 0));
    for label in ["V1 (+) = 10 m/s", "V2 (-) = 10.3 m/s"] {
        let xs = text_x(&svg, label);
        assert_eq!(xs.len(), 1, "{label}");
        assert!(xs[0] > VGF_SIZE_X - 10.0, "{label} at {xs:?}");
    }
    // The two tags of nearby crossings are stacked, not drawn on top of each other.
    let ys: Vec<f64> = svg
        .split("<text")
        .skip(1)
        .filter(|t| {
            t.split_once('>').is_some_and(|(_, r)| {
                matches!(r.split('<').next().map(str::trim), Some("V1" | "V2"))
            })
        })
        .filter_map(|t| t.split("y=\"").nth(1)?.split('"').next()?.parse().ok())
        .collect();
    assert_eq!(ys.len(), 2);
    assert!((ys[0] - ys[1]).abs() >= 12.0, "{ys:?}");
}
