//! The look of series: the palette, marker shapes, the fixed [`Style`]s of kinds with a meaning
//! of their own (docs/figures.md), and the drawing of markers.

use plotters::coord::CoordTranslate;
use plotters::prelude::*;

use crate::PlotError;

/// Marker radius in pixels.
pub(crate) const MARKER_RADIUS: i32 = 4;
/// Font family of all text (SVG viewers substitute their sans-serif font).
pub(crate) const FONT: &str = "sans-serif";

/// Series colours (the "tab10" palette), cycled.
pub(crate) const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
];

/// Marker shapes. The first five are cycled for series without a fixed [`Style`],
/// independently of the colours (8 × 5 distinct combinations); [`Shape::Star`] and
/// [`Shape::Cross`] only appear in fixed styles.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// ●
    Circle,
    /// ■
    Square,
    /// ▲
    TriangleUp,
    /// ◆
    Diamond,
    /// ▼
    TriangleDown,
    /// ★ (five points)
    Star,
    /// ✚
    Cross,
}

pub(crate) const SHAPES: [Shape; 5] = [
    Shape::Circle,
    Shape::Square,
    Shape::TriangleUp,
    Shape::Diamond,
    Shape::TriangleDown,
];

/// Colour and marker shape of the `i`-th series.
pub(crate) fn series_style(i: usize) -> (RGBColor, Shape) {
    (PALETTE[i % PALETTE.len()], SHAPES[i % SHAPES.len()])
}

/// A fixed look of a series: the same colour and marker shape in every figure, whatever
/// else the figure holds and in whatever order (docs/figures.md). Series without one take
/// the palette in order ([`crate::Series::style`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Style {
    /// Line and marker colour (RGB).
    pub color: (u8, u8, u8),
    /// Marker shape.
    pub shape: Shape,
    /// Markers one pixel larger with a black edge: points that mark an event on a curve
    /// (a bifurcation, the start orbit), not samples of it.
    pub outlined: bool,
}

impl Style {
    const fn event(color: (u8, u8, u8), shape: Shape) -> Style {
        Style {
            color,
            shape,
            outlined: true,
        }
    }

    /// The LCO branches of a continuation (shooting): black lines, solid where stable and
    /// dashed where unstable (the `unstable` flag of the series).
    pub const LCO_BRANCH: Style = Style {
        color: (0, 0, 0),
        shape: Shape::Circle,
        outlined: false,
    };
    /// The start orbit of a continuation: a black star.
    pub const START: Style = Style::event((0, 0, 0), Shape::Star);
    /// The `report_at` orbits of a continuation: black circles (drawn hollow).
    pub const REPORTED: Style = Style {
        color: (0, 0, 0),
        shape: Shape::Circle,
        outlined: false,
    };
    /// LCOs of time-domain sweeps: blue circles (the decreasing sweep drawn hollow over the
    /// increasing one).
    pub const TIME_DOMAIN: Style = Style {
        color: (31, 119, 180),
        shape: Shape::Circle,
        outlined: false,
    };
    /// Describing-function (ELT) LCOs that are stable with every other mode stable
    /// (observable): pink; their unstable LCOs are [`Style::DF_UNSTABLE`], the same pink,
    /// dashed or hollow.
    pub const DF_OBSERVABLE: Style = Style {
        color: (227, 119, 194),
        shape: Shape::Diamond,
        outlined: false,
    };
    /// Describing-function LCOs stable in their own mode while another mode is unstable:
    /// olive.
    pub const DF_OTHER_MODE_UNSTABLE: Style = Style {
        color: (188, 189, 34),
        shape: Shape::Diamond,
        outlined: false,
    };
    /// Describing-function LCOs stable in their own mode, the other modes not examined
    /// (iterative ELT): light pink.
    pub const DF_STABLE: Style = Style {
        color: (247, 182, 210),
        shape: Shape::Diamond,
        outlined: false,
    };
    /// Unstable describing-function LCOs (∂g/∂p > 0) or, where only observability is known,
    /// the ones that are not observable: pink as [`Style::DF_OBSERVABLE`], drawn dashed
    /// (`Series::unstable`) or with hollow markers.
    pub const DF_UNSTABLE: Style = Style::DF_OBSERVABLE;
    /// Describing-function LCOs of unknown stability: grey.
    pub const DF_UNKNOWN: Style = Style {
        color: (127, 127, 127),
        shape: Shape::Diamond,
        outlined: false,
    };
    /// Where an unknown bifurcation kind is drawn: a grey cross.
    pub const OTHER_BIFURCATION: Style = Style::event((127, 127, 127), Shape::Cross);

    /// The style of a bifurcation kind, by the name results use (`orbits::BifurcationKind::
    /// name`): fold ■ red, period-doubling ▲ purple, neimark-sacker ◆ orange,
    /// symmetry-breaking ▼ cyan, branch-point ✚ brown, grazing ● green, branch-end ■ grey;
    /// any other name [`Style::OTHER_BIFURCATION`]. Keyed by name so that a new kind gets a
    /// visible default instead of a compile error here.
    pub fn bifurcation(kind: &str) -> Style {
        match kind {
            "fold" => Style::event((214, 39, 40), Shape::Square),
            "period-doubling" => Style::event((148, 103, 189), Shape::TriangleUp),
            "neimark-sacker" => Style::event((255, 127, 14), Shape::Diamond),
            "symmetry-breaking" => Style::event((23, 190, 207), Shape::TriangleDown),
            "branch-point" => Style::event((140, 86, 75), Shape::Cross),
            "grazing" => Style::event((44, 160, 44), Shape::Circle),
            "branch-end" => Style::event((127, 127, 127), Shape::Square),
            _ => Style::OTHER_BIFURCATION,
        }
    }

    pub(crate) fn rgb(self) -> RGBColor {
        RGBColor(self.color.0, self.color.1, self.color.2)
    }
}

/// How one series is drawn: colour, shape, edge of its markers (black for outlined styles)
/// and their radius.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Look {
    pub(crate) color: RGBColor,
    pub(crate) shape: Shape,
    pub(crate) edge: RGBColor,
    pub(crate) radius: i32,
}

impl Look {
    /// A series' own colour for line, fill and edge, the standard radius.
    pub(crate) fn plain(color: RGBColor, shape: Shape) -> Look {
        Look {
            color,
            shape,
            edge: color,
            radius: MARKER_RADIUS,
        }
    }
}

/// Corner offsets (pixels) of a polygonal marker shape of radius `r` (every shape but the
/// circle).
pub(crate) fn polygon(shape: Shape, r: i32) -> Vec<(i32, i32)> {
    let h = r + 1;
    match shape {
        Shape::TriangleUp => vec![(0, -h), (h, r), (-h, r)],
        Shape::TriangleDown => vec![(0, h), (h, -r), (-h, -r)],
        Shape::Square => {
            let s = r - 1;
            vec![(-s, -s), (s, -s), (s, s), (-s, s)]
        }
        Shape::Star => {
            // Five outer points at radius h + 1, inner ones at 0.45 of it.
            let outer = f64::from(h + 1);
            (0..10)
                .map(|k| {
                    let a = std::f64::consts::PI * (f64::from(k) / 5.0 - 0.5);
                    let q = if k % 2 == 0 { outer } else { 0.45 * outer };
                    ((q * a.cos()).round() as i32, (q * a.sin()).round() as i32)
                })
                .collect()
        }
        Shape::Cross => {
            let (a, b) = (h, (h / 3).max(1));
            vec![
                (-b, -a),
                (b, -a),
                (b, -b),
                (a, -b),
                (a, b),
                (b, b),
                (b, a),
                (-b, a),
                (-b, b),
                (-a, b),
                (-a, -b),
                (-b, -b),
            ]
        }
        Shape::Circle | Shape::Diamond => vec![(0, -h), (h, 0), (0, h), (-h, 0)],
    }
}

/// Draws markers of `shape` and radius `r` at `points`: filled with `color`, or hollow
/// (white inside, so the line through a marker does not show), with an `edge` of their own
/// colour or black (outlined styles).
///
/// One `draw_series` call per shape and fill, because each combination is its own element
/// type (plotters' `DynElement` would require a `'static` backend).
pub(crate) fn draw_markers<DB: DrawingBackend, CT: CoordTranslate>(
    chart: &mut ChartContext<'_, DB, CT>,
    points: &[CT::From],
    look: Look,
    filled: bool,
) -> Result<(), PlotError>
where
    CT::From: Clone,
{
    let r = look.radius;
    let inside = if filled {
        look.color.filled()
    } else {
        WHITE.filled()
    };
    let outlined = look.edge != look.color;
    let edge = if outlined || !filled {
        look.edge
    } else {
        look.color
    }
    .stroke_width(1);
    let at = |p: &CT::From| EmptyElement::at(p.clone());
    if look.shape == Shape::Circle {
        if filled && !outlined {
            chart.draw_series(
                points
                    .iter()
                    .map(|p| at(p) + Circle::new((0, 0), r, inside)),
            )?;
        } else {
            chart.draw_series(
                points
                    .iter()
                    .map(|p| at(p) + Circle::new((0, 0), r, inside) + Circle::new((0, 0), r, edge)),
            )?;
        }
        return Ok(());
    }
    if look.shape == Shape::Square {
        let q = r - 1;
        let rect = [(-q, -q), (q, q)];
        if filled && !outlined {
            chart.draw_series(points.iter().map(|p| at(p) + Rectangle::new(rect, inside)))?;
        } else {
            chart.draw_series(
                points
                    .iter()
                    .map(|p| at(p) + Rectangle::new(rect, inside) + Rectangle::new(rect, edge)),
            )?;
        }
        return Ok(());
    }
    let corners = polygon(look.shape, r);
    if filled && !outlined {
        chart.draw_series(
            points
                .iter()
                .map(|p| at(p) + Polygon::new(corners.clone(), inside)),
        )?;
    } else {
        let mut closed = corners.clone();
        closed.extend(corners.first().copied());
        chart.draw_series(points.iter().map(|p| {
            at(p) + Polygon::new(corners.clone(), inside) + PathElement::new(closed.clone(), edge)
        }))?;
    }
    Ok(())
}
