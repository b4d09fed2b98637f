//! The fixed styles of `figures::style`, drawn in a line plot: their own colour, shape and
//! edge, and no auto-styled series takes their colour.

use figures::{Mark, Plot, Series, Style};

use crate::common::{assert_well_formed, legend_line, legend_marker};

#[test]
fn fixed_styles_draw_their_own_colour_shape_and_edge() {
    let pts = vec![(0.0, 0.0), (1.0, 1.0)];
    let svg = Plot::new("t", "x", "y")
        .with(Series::new("a", pts.clone()))
        .with(Series::new("b", pts.clone()))
        .with(
            Series::new("start", pts.clone())
                .mark(Mark::Markers)
                .style(Style::START),
        )
        .with(
            Series::new("fold", pts)
                .mark(Mark::Markers)
                .style(Style::bifurcation("fold")),
        )
        .svg()
        .unwrap();
    assert_well_formed(&svg);
    let (tag, fill, corners) = legend_marker(&svg, "start");
    assert_eq!((tag.as_str(), fill.as_str()), ("polygon", "#000000"));
    assert_eq!(corners.len(), 10, "a five-pointed star");
    // Squares are drawn as plotters' rectangles (the marker tests of main count them).
    let (tag, fill, _) = legend_marker(&svg, "fold");
    assert_eq!((tag.as_str(), fill.as_str()), ("rect", "#D62728"));
    // Outlined: a black edge around the red square (chart and legend).
    assert!(svg.contains(r##"fill="#D62728""##));
    assert!(svg.matches(r##"stroke="#000000""##).count() >= 3);
    // The second auto series, red by the palette, skips the red of the fold.
    assert_ne!(legend_line(&svg, "b"), "#D62728");
}
