//! Line and scatter plots (`figures::line`): markers and lines, linear and log axes, the
//! legend outside the plot area, diverging series clipped and marked, unstable ones dashed.

use figures::{line_plot_svg, scatter_svg, Plot, PlotError, Series};

use crate::common::{assert_well_formed, circles, svg_width, text_x};

/// Width of a line plot's drawing without its legend column \[px\] (`LINE_PLOT_SIZE` of
/// src/line.rs): the legend starts right of it.
const LINE_PLOT_SIZE_X: f64 = 800.0;

#[test]
fn scatter_has_markers_and_no_polyline_between_points() {
    let svg = scatter_svg(
        "s",
        "x",
        "y",
        &[("a".into(), vec![(0.0, 1.0), (1.0, 2.0), (2.0, 0.5)])],
    )
    .unwrap();
    assert!(svg.starts_with("<svg"));
    let lines = line_plot_svg(
        "s",
        "x",
        "y",
        &[("a".into(), vec![(0.0, 1.0), (1.0, 2.0), (2.0, 0.5)])],
        false,
        false,
    )
    .unwrap();
    // The data polylines (two or more points) are gone; axis and legend lines remain.
    assert!(
        svg.matches("<polyline").count() < lines.matches("<polyline").count(),
        "scatter still draws connecting lines"
    );
}

#[test]
fn line_plot_linear_and_log_axes() {
    let series = vec![
        (
            "RK4".to_owned(),
            (0..6)
                .map(|i| {
                    let h = 0.1 / 2f64.powi(i);
                    (h, h.powi(4))
                })
                .collect::<Vec<_>>(),
        ),
        (
            "Euler".to_owned(),
            vec![(0.1, 0.1), (0.05, 0.05), (0.025, f64::NAN), (0.0125, 0.0)],
        ),
    ];
    for (log_x, log_y) in [(false, false), (true, false), (false, true), (true, true)] {
        let svg = line_plot_svg("error vs h", "h [s]", "error [-]", &series, log_x, log_y).unwrap();
        assert_well_formed(&svg);
        for text in ["error vs h", "h [s]", "error [-]", "RK4", "Euler"] {
            assert!(svg.contains(text), "missing {text:?}");
        }
    }
    // Log axes drop the point at y = 0: 6 + 2 markers instead of 6 + 3, plus 2 legend ones.
    let count = |svg: &str| svg.matches("<circle").count() + svg.matches("<rect").count();
    let lin = line_plot_svg("t", "x", "y", &series, false, false).unwrap();
    let log = line_plot_svg("t", "x", "y", &series, true, true).unwrap();
    assert_eq!(count(&lin), count(&log) + 1);
    assert_eq!(
        line_plot_svg("t", "x", "y", &[], true, true),
        Err(PlotError::NoData)
    );
    let only_bad = vec![("a".to_owned(), vec![(-1.0, 1.0), (f64::NAN, 2.0)])];
    assert_eq!(
        line_plot_svg("t", "x", "y", &only_bad, true, false),
        Err(PlotError::NoData)
    );
}

#[test]
fn dense_series_are_lines_sparse_ones_have_markers() {
    let dense: Vec<(f64, f64)> = (0..200)
        .map(|i| (i as f64, (i as f64 * 0.1).sin()))
        .collect();
    let sparse: Vec<(f64, f64)> = (0..10).map(|i| (i as f64 * 20.0, 0.5)).collect();
    let svg = Plot::new("t", "x [s]", "y [m]")
        .with(Series::new("dense", dense))
        .with(Series::new("sparse", sparse))
        .svg()
        .unwrap();
    assert_well_formed(&svg);
    // Dense (first colour, circles): no marker but the legend has none either (a line).
    assert_eq!(circles(&svg, "#1F77B4"), (0, 0));
    // Sparse (second colour, squares): ten markers plus the legend's.
    assert_eq!(
        svg.matches(r##"fill="#D62728" stroke="none""##).count(),
        10 + 1
    );
}

#[test]
fn legend_lies_outside_the_plot_area() {
    let svg = Plot::new("t", "x [s]", "y [m]")
        .with(Series::new(
            "a long legend label that would cover data",
            vec![(0.0, 0.0), (1.0, 1.0)],
        ))
        .svg()
        .unwrap();
    let xs = text_x(&svg, "a long legend label");
    assert_eq!(xs.len(), 1);
    assert!(xs[0] > LINE_PLOT_SIZE_X, "{xs:?}");
    let width = svg_width(&svg);
    assert!(width > LINE_PLOT_SIZE_X + 40.0 * 7.0);
}

#[test]
fn diverging_series_are_clipped_to_the_bounded_range_and_marked() {
    // A DF-like branch U = 1/(1 − p) running to 1000 next to bounded points near 1–2.
    let branch: Vec<(f64, f64)> = (0..1000)
        .map(|i| {
            let p = i as f64 / 1000.0;
            (p, 1.0 / (1.0 - p))
        })
        .collect();
    let td = vec![(0.2, 1.3), (0.4, 1.7), (0.5, 2.1)];
    let plot = Plot::new("t", "p [-]", "U [deg]")
        .with(Series::new("DF", branch.clone()).may_diverge())
        .with(Series::new("time domain", td));
    let svg = plot.svg().unwrap();
    assert_well_formed(&svg);
    assert!(
        svg.contains("DF (clipped ↑)"),
        "legend does not say it is clipped"
    );
    assert!(svg.contains('↑'));
    // The y ticks stop well below the branch's 1000: the range is the data's.
    assert!(!text_x(&svg, "1000").iter().any(|_| true));
    // Without the flag the branch sets the range and nothing is clipped.
    let all = Plot::new("t", "p [-]", "U [deg]")
        .with(Series::new("DF", branch))
        .svg()
        .unwrap();
    assert!(!all.contains("clipped"));
}

#[test]
fn unstable_series_are_dashed_and_hollow() {
    let pts: Vec<(f64, f64)> = (0..100).map(|i| (i as f64, i as f64)).collect();
    let solid = Plot::new("t", "x", "y")
        .with(Series::new("s", pts.clone()))
        .svg()
        .unwrap();
    let dashed = Plot::new("t", "x", "y")
        .with(Series::new("s", pts).unstable(true))
        .svg()
        .unwrap();
    // A dashed line is drawn as many short segments.
    assert!(dashed.matches("<polyline").count() > solid.matches("<polyline").count() + 10);
    let few = vec![(0.0, 0.0), (1.0, 1.0), (2.0, 0.5)];
    let hollow = Plot::new("t", "x", "y")
        .with(Series::new("s", few).unstable(true))
        .svg()
        .unwrap();
    assert_eq!(
        circles(&hollow, "#1F77B4").0,
        0,
        "unstable markers are hollow"
    );
}
