//! SVG figures: V-g-f diagrams (thesis Fig. 20, Fig. 36) and generic line plots.
//!
//! A V-g-f diagram has two panels sharing the speed axis: the damping `g` against the flow
//! speed `V` on top (with the line `g = 0`), the frequency `f` \[Hz\] against `V` below. Every
//! tracked mode branch ([`VgfSeries`]) gets its own colour and marker shape; following the
//! thesis convention a marker is **filled** where the branch is damped (`g < 0`) and **hollow**
//! where it is not (`g ≥ 0`). Flutter speeds (`g = 0` crossings, [`VgfMarker`]) are dashed
//! vertical lines through both panels, labelled with their speed.
//!
//! Figures are rendered with plotters' SVG backend into a `String`; text stays real SVG text,
//! so no system fonts are needed.
//!
//! Robustness: points with a non-finite coordinate are skipped (a line is interrupted there),
//! axis ranges come from the remaining data with a 5 % margin (a degenerate range is widened),
//! and a figure without any finite point is [`PlotError::NoData`]. Nothing here panics on
//! bad data.

use plotters::coord::CoordTranslate;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::report::format_sig;

/// One sample of a mode branch: damping and frequency at a flow speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VgfPoint {
    /// Flow speed `V` \[m/s\].
    pub speed_m_s: f64,
    /// Damping `g` \[-\] (negative: damped).
    pub g: f64,
    /// Frequency `f` \[Hz\].
    pub freq_hz: f64,
}

impl VgfPoint {
    /// Whether all three coordinates are finite (only such points are drawn).
    fn is_finite(&self) -> bool {
        self.speed_m_s.is_finite() && self.g.is_finite() && self.freq_hz.is_finite()
    }
}

/// One tracked mode branch, drawn as a line with markers in both panels.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct VgfSeries {
    /// Legend label, e.g. `"mode 1 (pitch)"`; an empty label gives no legend entry.
    pub label: String,
    /// Samples in drawing order (usually increasing speed).
    pub points: Vec<VgfPoint>,
}

/// A `g = 0` crossing (flutter speed), drawn as a vertical dashed line in both panels.
#[derive(Debug, Clone, PartialEq)]
pub struct VgfMarker {
    /// Speed of the crossing \[m/s\].
    pub speed_m_s: f64,
    /// Name shown before the speed, e.g. `"V_F1"` gives `"V_F1 = 5.17 m/s"`; may be empty.
    pub label: String,
}

/// A complete V-g-f diagram.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct VgfFigure {
    /// Title above both panels.
    pub title: String,
    /// The mode branches.
    pub series: Vec<VgfSeries>,
    /// Flutter-speed markers.
    pub markers: Vec<VgfMarker>,
}

impl VgfFigure {
    /// The V-g-f figure of a flutter analysis: one series per tracked mode (with at least two
    /// points), a marker at every `g = 0` crossing labelled `V<i> (+)` destabilising or
    /// `(−)` stabilising.
    pub fn from_analysis(title: &str, fa: &dynsys::FlutterAnalysis) -> VgfFigure {
        let series = fa
            .sweep
            .branches
            .iter()
            .filter(|b| b.points.len() > 1)
            .map(|b| VgfSeries {
                // The branch's own number, counted from 1 as in the results and CSVs.
                label: format!("mode {}", b.id + 1),
                points: b
                    .points
                    .iter()
                    .map(|p| VgfPoint {
                        speed_m_s: p.speed,
                        g: p.g,
                        freq_hz: p.freq_hz,
                    })
                    .collect(),
            })
            .collect();
        let markers = fa
            .crossings
            .iter()
            .enumerate()
            .map(|(i, c)| VgfMarker {
                speed_m_s: c.speed,
                label: format!(
                    "V{} ({})",
                    i + 1,
                    if c.direction == dynsys::Direction::Destabilising {
                        "+"
                    } else {
                        "-"
                    }
                ),
            })
            .collect();
        VgfFigure {
            title: title.to_string(),
            series,
            markers,
        }
    }
}

/// Errors of the plotting functions.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlotError {
    /// No finite (and, on a log axis, positive) data point to plot.
    #[error("nothing to plot: no finite data point")]
    NoData,
    /// A grid needs at least one column.
    #[error("invalid grid: columns = {columns}, must be at least 1")]
    InvalidColumns {
        /// The rejected number of columns.
        columns: usize,
    },
    /// The drawing backend failed.
    #[error("plotting backend failed: {0}")]
    Backend(String),
}

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for PlotError {
    fn from(e: DrawingAreaErrorKind<E>) -> Self {
        PlotError::Backend(e.to_string())
    }
}

/// Size in pixels of a single V-g-f diagram and of one cell of a grid.
const VGF_SIZE: (u32, u32) = (800, 900);
/// Size in pixels of a line plot.
const LINE_PLOT_SIZE: (u32, u32) = (800, 600);
/// Marker radius in pixels.
const MARKER_RADIUS: i32 = 4;
/// Font family of all text (SVG viewers substitute their sans-serif font).
const FONT: &str = "sans-serif";

/// Series colours (the "tab10" palette), cycled.
const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
];

/// Marker shapes, cycled independently of the colours (8 × 5 distinct combinations).
#[derive(Debug, Clone, Copy)]
enum Shape {
    Circle,
    Square,
    TriangleUp,
    Diamond,
    TriangleDown,
}

const SHAPES: [Shape; 5] = [
    Shape::Circle,
    Shape::Square,
    Shape::TriangleUp,
    Shape::Diamond,
    Shape::TriangleDown,
];

/// Colour and marker shape of the `i`-th series.
fn series_style(i: usize) -> (RGBColor, Shape) {
    (PALETTE[i % PALETTE.len()], SHAPES[i % SHAPES.len()])
}

/// Corner offsets (pixels) of a polygonal marker shape of radius `r`.
fn polygon(shape: Shape, r: i32) -> Vec<(i32, i32)> {
    let h = r + 1;
    match shape {
        Shape::TriangleUp => vec![(0, -h), (h, r), (-h, r)],
        Shape::TriangleDown => vec![(0, h), (h, -r), (-h, -r)],
        _ => vec![(0, -h), (h, 0), (0, h), (-h, 0)],
    }
}

/// Draws markers of `shape` at `points`: filled with `color`, or hollow (white inside, `color`
/// edge, so the line through a marker does not show).
///
/// One `draw_series` call per shape and fill, because each combination is its own element
/// type (plotters' `DynElement` would require a `'static` backend).
fn draw_markers<DB: DrawingBackend, CT: CoordTranslate>(
    chart: &mut ChartContext<'_, DB, CT>,
    points: &[CT::From],
    shape: Shape,
    color: RGBColor,
    filled: bool,
) -> Result<(), PlotError>
where
    CT::From: Clone,
{
    let r = MARKER_RADIUS;
    let fill = color.filled();
    let inside = WHITE.filled();
    let edge = color.stroke_width(1);
    let at = |p: &CT::From| EmptyElement::at(p.clone());
    match (shape, filled) {
        (Shape::Circle, true) => {
            chart.draw_series(points.iter().map(|p| at(p) + Circle::new((0, 0), r, fill)))?;
        }
        (Shape::Circle, false) => {
            chart.draw_series(
                points
                    .iter()
                    .map(|p| at(p) + Circle::new((0, 0), r, inside) + Circle::new((0, 0), r, edge)),
            )?;
        }
        (Shape::Square, true) => {
            let s = r - 1;
            chart.draw_series(
                points
                    .iter()
                    .map(|p| at(p) + Rectangle::new([(-s, -s), (s, s)], fill)),
            )?;
        }
        (Shape::Square, false) => {
            let s = r - 1;
            chart.draw_series(points.iter().map(|p| {
                at(p)
                    + Rectangle::new([(-s, -s), (s, s)], inside)
                    + Rectangle::new([(-s, -s), (s, s)], edge)
            }))?;
        }
        (_, true) => {
            let corners = polygon(shape, r);
            chart.draw_series(
                points
                    .iter()
                    .map(|p| at(p) + Polygon::new(corners.clone(), fill)),
            )?;
        }
        (_, false) => {
            let corners = polygon(shape, r);
            let mut closed = corners.clone();
            closed.extend(corners.first().copied());
            chart.draw_series(points.iter().map(|p| {
                at(p)
                    + Polygon::new(corners.clone(), inside)
                    + PathElement::new(closed.clone(), edge)
            }))?;
        }
    }
    Ok(())
}

/// Adds a legend entry `label` (a short line with a filled marker of `shape`) to the chart by
/// attaching it to an empty series.
fn add_legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    label: &str,
    shape: Shape,
    color: RGBColor,
) -> Result<(), PlotError> {
    let anno = chart.draw_series(std::iter::empty::<PathElement<CT::From>>())?;
    anno.label(label);
    let r = MARKER_RADIUS;
    let line = move |(x, y)| {
        EmptyElement::at((x, y)) + PathElement::new(vec![(0, 0), (20, 0)], color.stroke_width(1))
    };
    match shape {
        Shape::Circle => anno.legend(move |c| line(c) + Circle::new((10, 0), r, color.filled())),
        Shape::Square => anno.legend(move |c| {
            line(c) + Rectangle::new([(10 - r + 1, 1 - r), (10 + r - 1, r - 1)], color.filled())
        }),
        _ => {
            let corners: Vec<_> = polygon(shape, r)
                .into_iter()
                .map(|(dx, dy)| (10 + dx, dy))
                .collect();
            anno.legend(move |c| line(c) + Polygon::new(corners.clone(), color.filled()))
        }
    };
    Ok(())
}

/// Smallest and largest finite value, or `None` if there is none.
fn finite_bounds(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// Largest magnitude an axis end may have; keeps the tick computation finite.
const AXIS_LIMIT: f64 = 1e300;

/// Linear axis range around `[lo, hi]` with a 5 % margin; a degenerate (single-valued or
/// numerically flat) range is widened by 5 % of its magnitude, or by ±1 around zero.
fn linear_range((lo, hi): (f64, f64)) -> std::ops::Range<f64> {
    let scale = lo.abs().max(hi.abs());
    let span = hi - lo;
    let pad = if span > 1e-9 * scale && span.is_finite() {
        0.05 * span
    } else if scale > 1e-12 {
        0.05 * scale
    } else {
        1.0
    };
    (lo - pad).max(-AXIS_LIMIT)..(hi + pad).min(AXIS_LIMIT)
}

/// Logarithmic axis range around positive `[lo, hi]`: a margin of 5 % of the decades spanned
/// (at least a factor 1.2 on each side).
fn log_range((lo, hi): (f64, f64)) -> std::ops::Range<f64> {
    let decades = (hi / lo).log10();
    let factor = 10f64.powf((0.05 * decades).max(0.08));
    (lo / factor).max(f64::MIN_POSITIVE)..(hi * factor).min(AXIS_LIMIT)
}

/// Tick-label formatter: 6 significant digits on a linear axis (with ticks within rounding
/// noise of zero shown as `0`), 3 on a log axis (so `9.999999999999999e-5` reads `1e-4`).
fn tick_formatter(range: &std::ops::Range<f64>, log: bool) -> impl Fn(&f64) -> String {
    let zero = if log {
        0.0
    } else {
        1e-9 * (range.end - range.start).abs()
    };
    move |v: &f64| {
        if v.abs() <= zero {
            "0".to_owned()
        } else {
            format_sig(*v, if log { 3 } else { 6 })
        }
    }
}

/// Consecutive drawable points of one curve.
type Run = Vec<(f64, f64)>;

/// Splits `items` into maximal runs of consecutive items accepted by `keep`; items rejected by
/// `keep` interrupt the line drawn through a series.
fn runs<T: Copy>(items: &[T], keep: impl Fn(&T) -> bool) -> Vec<Vec<T>> {
    let mut out: Vec<Vec<T>> = Vec::new();
    let mut current = Vec::new();
    for item in items {
        if keep(item) {
            current.push(*item);
        } else if !current.is_empty() {
            out.push(std::mem::take(&mut current));
        }
    }
    if !current.is_empty() {
        out.push(current);
    }
    out
}

/// Whether the figure has at least one drawable point.
fn has_data(fig: &VgfFigure) -> bool {
    fig.series
        .iter()
        .any(|s| s.points.iter().any(VgfPoint::is_finite))
}

/// Text of a flutter-speed marker label.
fn marker_text(m: &VgfMarker) -> String {
    let v = format_sig(m.speed_m_s, 4);
    if m.label.is_empty() {
        format!("{v} m/s")
    } else {
        format!("{} = {v} m/s", m.label)
    }
}

/// Which quantity a V-g-f panel shows against the speed.
#[derive(Clone, Copy, PartialEq)]
enum Panel {
    Damping,
    Frequency,
}

impl Panel {
    fn value(self, p: &VgfPoint) -> f64 {
        match self {
            Panel::Damping => p.g,
            Panel::Frequency => p.freq_hz,
        }
    }

    fn label(self) -> &'static str {
        match self {
            Panel::Damping => "g [-]",
            Panel::Frequency => "f [Hz]",
        }
    }
}

/// Draws one panel of a V-g-f diagram into `area`.
fn draw_vgf_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    fig: &VgfFigure,
    panel: Panel,
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
) -> Result<(), PlotError> {
    let (fx, fy) = (tick_formatter(&x, false), tick_formatter(&y, false));
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .margin_right(25)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(x.clone(), y.clone())?;
    chart
        .configure_mesh()
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .x_desc("V [m/s]")
        .y_desc(panel.label())
        .axis_desc_style((FONT, 16))
        .label_style((FONT, 13))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;

    if panel == Panel::Damping {
        chart.draw_series(LineSeries::new(
            [(x.start, 0.0), (x.end, 0.0)],
            BLACK.stroke_width(1),
        ))?;
    }

    let flutter = fig.markers.iter().filter(|m| m.speed_m_s.is_finite());
    for (i, m) in flutter.enumerate() {
        let v = m.speed_m_s;
        chart.draw_series(DashedLineSeries::new(
            [(v, y.start), (v, y.end)],
            6,
            4,
            RGBColor(90, 90, 90).stroke_width(1),
        ))?;
        if panel == Panel::Damping {
            // Stagger labels of nearby markers; near the right edge put the label left of the
            // line so it stays inside the figure.
            let dy = 4 + 16 * (i as i32 % 8);
            let right_half = v > x.start + 0.6 * (x.end - x.start);
            let (h_pos, dx) = if right_half {
                (HPos::Right, -4)
            } else {
                (HPos::Left, 4)
            };
            let style = TextStyle::from((FONT, 14).into_font()).pos(Pos::new(h_pos, VPos::Top));
            chart.draw_series(std::iter::once(
                EmptyElement::at((v, y.end)) + Text::new(marker_text(m), (dx, dy), style),
            ))?;
        }
    }

    for (i, s) in fig.series.iter().enumerate() {
        let (color, shape) = series_style(i);
        for run in runs(&s.points, VgfPoint::is_finite) {
            chart.draw_series(LineSeries::new(
                run.iter().map(|p| (p.speed_m_s, panel.value(p))),
                color.stroke_width(1),
            ))?;
        }
        let (damped, undamped): (Vec<_>, Vec<_>) = s
            .points
            .iter()
            .filter(|p| p.is_finite())
            .partition(|p| p.g < 0.0);
        let xy = |pts: Vec<&VgfPoint>| -> Vec<(f64, f64)> {
            pts.iter().map(|p| (p.speed_m_s, panel.value(p))).collect()
        };
        draw_markers(&mut chart, &xy(damped), shape, color, true)?;
        draw_markers(&mut chart, &xy(undamped), shape, color, false)?;
        if panel == Panel::Damping && !s.label.is_empty() {
            add_legend(&mut chart, &s.label, shape, color)?;
        }
    }

    if panel == Panel::Damping && fig.series.iter().any(|s| !s.label.is_empty()) {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .label_font((FONT, 14))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
    }
    Ok(())
}

/// Draws a titled two-panel V-g-f diagram into `area`; a figure without data shows its title
/// and "no data".
fn draw_vgf<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    fig: &VgfFigure,
) -> Result<(), PlotError> {
    let body = area.titled(&fig.title, (FONT, 22))?;
    let finite = || {
        fig.series
            .iter()
            .flat_map(|s| s.points.iter())
            .filter(|p| p.is_finite())
    };
    let speeds = finite()
        .map(|p| p.speed_m_s)
        .chain(fig.markers.iter().map(|m| m.speed_m_s));
    // g = 0 is always in range so the stability boundary is visible.
    let bounds = (
        finite_bounds(speeds),
        finite_bounds(finite().map(|p| p.g).chain([0.0])),
        finite_bounds(finite().map(|p| p.freq_hz)),
    );
    let (Some(v), Some(g), Some(f)) = bounds else {
        let (w, h) = body.dim_in_pixel();
        let style =
            TextStyle::from((FONT, 18).into_font()).pos(Pos::new(HPos::Center, VPos::Center));
        body.draw_text("no data", &style, (w as i32 / 2, h as i32 / 2))?;
        return Ok(());
    };
    let v = linear_range(v);
    let (_, h) = body.dim_in_pixel();
    let (top, bottom) = body.split_vertically(h / 2);
    draw_vgf_panel(&top, fig, Panel::Damping, v.clone(), linear_range(g))?;
    draw_vgf_panel(&bottom, fig, Panel::Frequency, v, linear_range(f))?;
    Ok(())
}

/// Renders one V-g-f diagram (layout of thesis Fig. 20) as an SVG document.
///
/// # Errors
/// [`PlotError::NoData`] if no series has a point with finite `V`, `g` and `f`;
/// [`PlotError::Backend`] if drawing fails.
pub fn vgf_svg(fig: &VgfFigure) -> Result<String, PlotError> {
    if !has_data(fig) {
        return Err(PlotError::NoData);
    }
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, VGF_SIZE).into_drawing_area();
        root.fill(&WHITE)?;
        draw_vgf(&root, fig)?;
        root.present()?;
    }
    Ok(svg)
}

/// Renders several V-g-f diagrams in one SVG document, row by row in a grid of `columns`
/// columns (e.g. the four sub-linear systems of thesis Fig. 36 with `columns = 2`).
///
/// `columns` larger than `figs.len()` is reduced to `figs.len()`. A figure without data keeps
/// its cell, showing its title and "no data".
///
/// # Errors
/// [`PlotError::InvalidColumns`] if `columns == 0`; [`PlotError::NoData`] if `figs` is empty or
/// no figure has data; [`PlotError::Backend`] if drawing fails.
pub fn vgf_svg_grid(figs: &[VgfFigure], columns: usize) -> Result<String, PlotError> {
    if columns == 0 {
        return Err(PlotError::InvalidColumns { columns });
    }
    if !figs.iter().any(has_data) {
        return Err(PlotError::NoData);
    }
    let cols = columns.min(figs.len());
    let rows = figs.len().div_ceil(cols);
    let to_u32 = |n: usize| u32::try_from(n).unwrap_or(u32::MAX);
    let size = (
        VGF_SIZE.0.saturating_mul(to_u32(cols)),
        VGF_SIZE.1.saturating_mul(to_u32(rows)),
    );
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE)?;
        for (fig, cell) in figs.iter().zip(root.split_evenly((rows, cols))) {
            draw_vgf(&cell, fig)?;
        }
        root.present()?;
    }
    Ok(svg)
}

/// Draws the curves of [`line_plot_svg`] on an already chosen pair of axes (linear or log).
macro_rules! draw_curves {
    (
        $root:expr, $title:expr, $x_label:expr, $y_label:expr, $curves:expr,
        $x:expr, $y:expr, $fx:expr, $fy:expr
    ) => {{
        let mut chart = ChartBuilder::on($root)
            .caption($title, (FONT, 22))
            .margin(15)
            .margin_right(30)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d($x, $y)?;
        chart
            .configure_mesh()
            .x_label_formatter(&$fx)
            .y_label_formatter(&$fy)
            .x_desc($x_label)
            .y_desc($y_label)
            .axis_desc_style((FONT, 16))
            .label_style((FONT, 13))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()?;
        for (i, (label, runs)) in $curves.iter().enumerate() {
            let (color, shape) = series_style(i);
            for run in runs.iter().filter(|r| r.len() > 1) {
                chart.draw_series(LineSeries::new(run.iter().copied(), color.stroke_width(1)))?;
            }
            let points: Vec<(f64, f64)> = runs.iter().flatten().copied().collect();
            draw_markers(&mut chart, &points, shape, color, true)?;
            if !label.is_empty() {
                add_legend(&mut chart, label, shape, color)?;
            }
        }
        if $curves.iter().any(|(label, _)| !label.is_empty()) {
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperLeft)
                .label_font((FONT, 14))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .draw()?;
        }
    }};
}

/// Renders named curves `(label, [(x, y), …])` as an SVG line plot with markers, optionally
/// with logarithmic axes (e.g. error against step size).
///
/// Points with a non-finite coordinate, or a non-positive one on a log axis, are skipped and
/// interrupt their curve. An empty label gives no legend entry.
///
/// # Errors
/// [`PlotError::NoData`] if no point is left to plot; [`PlotError::Backend`] if drawing fails.
pub fn line_plot_svg(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[(String, Vec<(f64, f64)>)],
    log_x: bool,
    log_y: bool,
) -> Result<String, PlotError> {
    let ok = |v: f64, log: bool| v.is_finite() && (!log || v > 0.0);
    let keep = |p: &(f64, f64)| ok(p.0, log_x) && ok(p.1, log_y);
    let curves: Vec<(&String, Vec<Run>)> = series
        .iter()
        .map(|(label, pts)| (label, runs(pts, keep)))
        .collect();
    let all = || curves.iter().flat_map(|(_, r)| r.iter().flatten());
    let (Some(xb), Some(yb)) = (
        finite_bounds(all().map(|p| p.0)),
        finite_bounds(all().map(|p| p.1)),
    ) else {
        return Err(PlotError::NoData);
    };
    let range = |b, log| if log { log_range(b) } else { linear_range(b) };
    let (x, y) = (range(xb, log_x), range(yb, log_y));
    let (fx, fy) = (tick_formatter(&x, log_x), tick_formatter(&y, log_y));

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, LINE_PLOT_SIZE).into_drawing_area();
        root.fill(&WHITE)?;
        match (log_x, log_y) {
            (false, false) => draw_curves!(&root, title, x_label, y_label, curves, x, y, fx, fy),
            (true, false) => {
                draw_curves!(
                    &root,
                    title,
                    x_label,
                    y_label,
                    curves,
                    x.log_scale(),
                    y,
                    fx,
                    fy
                )
            }
            (false, true) => {
                draw_curves!(
                    &root,
                    title,
                    x_label,
                    y_label,
                    curves,
                    x,
                    y.log_scale(),
                    fx,
                    fy
                )
            }
            (true, true) => draw_curves!(
                &root,
                title,
                x_label,
                y_label,
                curves,
                x.log_scale(),
                y.log_scale(),
                fx,
                fy
            ),
        }
        root.present()?;
    }
    Ok(svg)
}

/// A scatter plot (markers only): bifurcation diagrams of inversion points, Poincaré sections.
///
/// Each point becomes its own curve segment (a non-finite separator interrupts the line), so
/// [`line_plot_svg`] draws its markers and no connecting lines.
pub fn scatter_svg(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[(String, Vec<(f64, f64)>)],
) -> Result<String, PlotError> {
    let split: Vec<(String, Vec<(f64, f64)>)> = series
        .iter()
        .map(|(l, pts)| {
            (
                l.clone(),
                pts.iter()
                    .flat_map(|&p| [p, (f64::NAN, f64::NAN)])
                    .collect(),
            )
        })
        .collect();
    line_plot_svg(title, x_label, y_label, &split, false, false)
}

#[cfg(test)]
mod tests {
    use super::*;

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

    /// Minimal well-formedness check: one root `<svg …>…</svg>`, every tag closed in order.
    fn assert_well_formed(svg: &str) {
        assert!(svg.starts_with("<svg"), "does not start with <svg");
        assert!(svg.trim_end().ends_with("</svg>"));
        let mut stack: Vec<String> = Vec::new();
        let mut rest = svg;
        while let Some(start) = rest.find('<') {
            let end = rest[start..].find('>').expect("unterminated tag") + start;
            let tag = &rest[start + 1..end];
            if let Some(name) = tag.strip_prefix('/') {
                assert_eq!(stack.pop().as_deref(), Some(name.trim()), "mismatched tag");
            } else if !tag.ends_with('/') && !tag.starts_with('?') && !tag.starts_with('!') {
                let name = tag.split_whitespace().next().unwrap_or_default();
                stack.push(name.to_owned());
            }
            rest = &rest[end + 1..];
        }
        assert!(stack.is_empty(), "unclosed tags: {stack:?}");
        assert!(
            !svg.contains("NaN") && !svg.contains("inf"),
            "non-finite number"
        );
    }

    /// Number of circles drawn filled with / outlined in colour `hex`.
    fn circles(svg: &str, hex: &str) -> (usize, usize) {
        let circles: Vec<_> = svg.lines().filter(|l| l.contains("<circle")).collect();
        let filled = format!(r#"fill="{hex}" stroke="none""#);
        let hollow = format!(r#"fill="none" stroke="{hex}""#);
        (
            circles.iter().filter(|l| l.contains(&filled)).count(),
            circles.iter().filter(|l| l.contains(&hollow)).count(),
        )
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
        // points. In each of the two panels 2 filled + 2 hollow, plus a filled legend marker.
        let fig = VgfFigure {
            title: "crossing".into(),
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
        assert_eq!(circles(&svg, "#1F77B4"), (2 * 2 + 1, 2 * 2));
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
        assert_eq!(circles(&svg, "#1F77B4"), (8 * 2 + 1, 0));
        assert!(!svg.contains("bad ="));
    }

    #[test]
    fn empty_or_all_non_finite_input_is_no_data() {
        assert_eq!(vgf_svg(&VgfFigure::default()), Err(PlotError::NoData));
        let fig = VgfFigure {
            title: "nan".into(),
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
        assert!(svg.starts_with(r#"<svg width="1600" height="1800""#));
        for i in 1..=4 {
            assert!(svg.contains(&format!("system {i}")));
        }
        assert!(svg.contains("no data"));
        // More columns than figures: one row.
        let svg = vgf_svg_grid(&figs[..2], 5).unwrap();
        assert!(svg.starts_with(r#"<svg width="1600" height="900""#));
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
            let svg =
                line_plot_svg("error vs h", "h [s]", "error [-]", &series, log_x, log_y).unwrap();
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
}
