//! Line plots and scatter plots ([`Plot`], [`Series`]): named series over linear or
//! logarithmic axes, dense series as lines and sparse ones with markers, unstable ones dashed and
//! hollow, diverging ones clipped and marked, the legend outside the plot area.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::axes::{
    clip_run, draw_legend, finite_bounds, from_axis, legend_width, linear_range, runs,
    tick_formatter, to_axis, Exit, LegendEntry, Run,
};
use crate::style::{draw_markers, Look, Style, FONT, MARKER_RADIUS, PALETTE, SHAPES};
use crate::PlotError;

/// Size in pixels of a line plot.
const LINE_PLOT_SIZE: (u32, u32) = (800, 600);

/// How a series is drawn ([`Series`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Mark {
    /// Lines for dense series (at least [`DENSE_POINTS`] points: a branch, a time history),
    /// lines with markers for sparse ones (time-domain sweep points).
    #[default]
    Auto,
    /// A line only.
    Line,
    /// Markers only (discrete points: inversion points, Poincaré intersections).
    Markers,
    /// A line with a marker at every point.
    LineMarkers,
}

/// A series of at least this many finite points is dense: [`Mark::Auto`] draws it as a line
/// without markers (markers on hundreds of points merge into a thick band).
pub const DENSE_POINTS: usize = 40;

/// One named curve of a [`Plot`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    /// Legend label (empty: no legend entry).
    pub label: String,
    /// `(x, y)` in drawing order; a non-finite point interrupts the line.
    pub points: Vec<(f64, f64)>,
    /// Line, markers or both.
    pub mark: Mark,
    /// Dashed line and hollow markers: the convention for unstable solutions (stable ones are
    /// solid and filled).
    pub unstable: bool,
    /// Hollow markers (white inside), so that a series drawn on top of another at the same
    /// points leaves both visible (e.g. a decreasing sweep over an increasing one).
    pub hollow: bool,
    /// The series may run off to large values (a describing-function or HB3 branch as
    /// `p → 1`, a divergent run): it does not set the axis range; where it leaves the range it
    /// is clipped, marked with an arrow, and its legend entry says so.
    pub may_diverge: bool,
    /// A fixed colour and marker shape (a kind with a meaning of its own: an LCO branch, a
    /// bifurcation kind); `None` takes the palette in order.
    pub style: Option<Style>,
}

impl Series {
    /// A series drawn by the [`Mark::Auto`] rule, stable, setting the axis range.
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series {
            label: label.into(),
            points,
            ..Series::default()
        }
    }

    /// Draws it with `mark`.
    pub fn mark(mut self, mark: Mark) -> Self {
        self.mark = mark;
        self
    }

    /// Draws it as unstable (dashed, hollow markers).
    pub fn unstable(mut self, unstable: bool) -> Self {
        self.unstable = unstable;
        self
    }

    /// Draws its markers hollow.
    pub fn hollow(mut self, hollow: bool) -> Self {
        self.hollow = hollow;
        self
    }

    /// Draws it in a fixed style, the same in every figure.
    pub fn style(mut self, style: Style) -> Self {
        self.style = Some(style);
        self
    }

    /// Lets it run beyond the axis range (clipped and marked).
    pub fn may_diverge(mut self) -> Self {
        self.may_diverge = true;
        self
    }
}

/// A line plot or scatter plot: named series over linear or logarithmic axes, the legend
/// outside the plot area (it never covers data), every rule of docs/figures.md applied.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Plot {
    /// Title above the plot.
    pub title: String,
    /// Second title line: what case the figure shows (section, gap, friction, direction).
    pub subtitle: String,
    /// x-axis label with its unit.
    pub x_label: String,
    /// y-axis label with its unit.
    pub y_label: String,
    /// The curves.
    pub series: Vec<Series>,
    /// Logarithmic x axis.
    pub log_x: bool,
    /// Logarithmic y axis.
    pub log_y: bool,
    /// Fixed x range (e.g. the thesis figure's), instead of the data's.
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range; data beyond it is clipped and marked like a diverging series.
    pub y_range: Option<(f64, f64)>,
}

impl Plot {
    /// An empty plot with its title and axis labels.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Plot {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..Plot::default()
        }
    }

    /// Adds a series.
    pub fn with(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }

    /// Sets the second title line.
    pub fn subtitle(mut self, s: impl Into<String>) -> Self {
        self.subtitle = s.into();
        self
    }

    /// Logarithmic axes.
    pub fn log(mut self, log_x: bool, log_y: bool) -> Self {
        self.log_x = log_x;
        self.log_y = log_y;
        self
    }

    /// A fixed y range.
    pub fn y_range(mut self, lo: f64, hi: f64) -> Self {
        self.y_range = Some((lo, hi));
        self
    }

    /// A fixed x range.
    pub fn x_range(mut self, lo: f64, hi: f64) -> Self {
        self.x_range = Some((lo, hi));
        self
    }

    /// Renders the plot as an SVG document.
    ///
    /// # Errors
    /// [`PlotError::NoData`] if no point is left to plot; [`PlotError::Backend`] if drawing
    /// fails.
    pub fn svg(&self) -> Result<String, PlotError> {
        render_plot(self)
    }
}

/// A diverging series without bounded company is cut at this multiple of its median |y|
/// (a describing-function branch `U₁(p)` grows like `1/(1 − p)`; its median is a few δ).
const DIVERGE_MEDIAN_FACTOR: f64 = 4.0;
/// A diverging series may extend the range set by the bounded ones by this share of it.
const DIVERGE_OVERSHOOT: f64 = 0.25;

/// The y range in axis coordinates: from the bounded series, diverging ones allowed a little
/// overshoot (or, alone, cut at a multiple of their median).
fn y_axis_bounds(plot: &Plot, runs: &[Vec<Run>]) -> Option<(f64, f64)> {
    let values = |bounded: bool| -> Vec<f64> {
        plot.series
            .iter()
            .zip(runs)
            .filter(|(s, _)| s.may_diverge != bounded)
            .flat_map(|(_, r)| r.iter().flatten().map(|p| p.1))
            .collect()
    };
    let bounded = values(true);
    let diverging = values(false);
    let b = finite_bounds(bounded.iter().copied());
    // A diverging value is shown when it lies near the bounded data's range, or below a
    // multiple of the diverging series' own median (|y|; on a log axis one decade above the
    // median of log10 y): a branch is seen rising, not only where the bounded data is.
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied()
    };
    let cap = if plot.log_y {
        median(diverging.clone()).map(|m| m + 1.0)
    } else {
        median(diverging.iter().map(|v| v.abs()).collect()).map(|m| DIVERGE_MEDIAN_FACTOR * m)
    };
    let below_cap = |v: f64| cap.is_some_and(|c| if plot.log_y { v <= c } else { v.abs() <= c });
    let near = |v: f64| match b {
        Some((lo, hi)) => {
            let over = DIVERGE_OVERSHOOT * (hi - lo).max(1e-300);
            v >= lo - over && v <= hi + over
        }
        None => false,
    };
    let d = finite_bounds(
        diverging
            .iter()
            .copied()
            .filter(|&v| near(v) || below_cap(v)),
    );
    match (b, d) {
        (Some(b), Some(d)) => Some((b.0.min(d.0), b.1.max(d.1))),
        (x, None) | (None, x) => x,
    }
}

/// What is drawn of one series after the range is known.
struct Prepared {
    pieces: Vec<Run>,
    exits: Vec<Exit>,
    line: bool,
    markers: bool,
}

/// Draws the prepared series on an already chosen pair of axes (linear or log).
macro_rules! draw_curves {
    ($area:expr, $plot:expr, $prepared:expr, $x:expr, $y:expr, $fx:expr, $fy:expr, $yr:expr) => {{
        let mut chart = ChartBuilder::on($area)
            .margin(15)
            .margin_right(10)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d($x, $y)?;
        chart
            .configure_mesh()
            .x_label_formatter(&$fx)
            .y_label_formatter(&$fy)
            .x_desc($plot.x_label.as_str())
            .y_desc($plot.y_label.as_str())
            .axis_desc_style((FONT, 16))
            .label_style((FONT, 13))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()?;
        let data = |p: &(f64, f64)| (from_axis(p.0, $plot.log_x), from_axis(p.1, $plot.log_y));
        let looks = plot_looks(&$plot.series);
        for ((s, pr), look) in $plot.series.iter().zip($prepared).zip(looks) {
            let color = look.color;
            let width = if pr.markers { 1 } else { 2 };
            if pr.line {
                for piece in pr.pieces.iter().filter(|r| r.len() > 1) {
                    let pts = piece.iter().map(data);
                    if s.unstable {
                        chart.draw_series(DashedLineSeries::new(
                            pts,
                            6,
                            4,
                            color.stroke_width(width),
                        ))?;
                    } else {
                        chart.draw_series(LineSeries::new(pts, color.stroke_width(width)))?;
                    }
                }
            }
            if pr.markers {
                let points: Vec<(f64, f64)> = pr.pieces.iter().flatten().map(data).collect();
                draw_markers(&mut chart, &points, look, !(s.unstable || s.hollow))?;
            }
            // An arrow at the edge where the series leaves the range.
            for &(x, top) in &pr.exits {
                let (arrow, y, v) = if top {
                    ("↑", $yr.1, VPos::Top)
                } else {
                    ("↓", $yr.0, VPos::Bottom)
                };
                let style = TextStyle::from((FONT, 16).into_font())
                    .color(&color)
                    .pos(Pos::new(HPos::Center, v));
                chart.draw_series(std::iter::once(Text::new(
                    arrow,
                    (from_axis(x, $plot.log_x), from_axis(y, $plot.log_y)),
                    style,
                )))?;
            }
        }
    }};
}

fn render_plot(plot: &Plot) -> Result<String, PlotError> {
    // Drawable runs in axis coordinates.
    let runs: Vec<Vec<Run>> = plot
        .series
        .iter()
        .map(|s| {
            let pts: Vec<Option<(f64, f64)>> = s
                .points
                .iter()
                .map(|&(x, y)| Some((to_axis(x, plot.log_x)?, to_axis(y, plot.log_y)?)))
                .collect();
            runs(&pts, Option::is_some)
                .into_iter()
                .map(|r| r.into_iter().flatten().collect())
                .collect()
        })
        .collect();
    let xb = match plot.x_range {
        Some((a, b)) => to_axis(a, plot.log_x).zip(to_axis(b, plot.log_x)),
        None => finite_bounds(runs.iter().flatten().flatten().map(|p| p.0)),
    };
    let yb = match plot.y_range {
        Some((a, b)) => to_axis(a, plot.log_y).zip(to_axis(b, plot.log_y)),
        None => y_axis_bounds(plot, &runs),
    };
    let (Some(xb), Some(yb)) = (xb, yb) else {
        return Err(PlotError::NoData);
    };
    // Ranges with their margin (a fixed range is used as given).
    let axis = |b: (f64, f64), fixed: bool| -> (f64, f64) {
        if fixed {
            b
        } else {
            let r = linear_range(b);
            (r.start, r.end)
        }
    };
    let xr = axis(xb, plot.x_range.is_some());
    let yr = axis(yb, plot.y_range.is_some());
    let prepared: Vec<Prepared> = plot
        .series
        .iter()
        .zip(&runs)
        .map(|(s, rs)| {
            let n: usize = rs.iter().map(Vec::len).sum();
            let (line, markers) = match s.mark {
                Mark::Auto => (true, n < DENSE_POINTS),
                Mark::Line => (true, false),
                Mark::Markers => (false, true),
                Mark::LineMarkers => (true, true),
            };
            let mut pieces = Vec::new();
            let mut exits = Vec::new();
            for r in rs {
                // Scattered points are clipped one by one (no line joins them).
                let parts: Vec<&[(f64, f64)]> = if line {
                    vec![r.as_slice()]
                } else {
                    r.chunks(1).collect()
                };
                for part in parts {
                    let (p, e) = clip_run(part, yr.0, yr.1);
                    pieces.extend(p);
                    exits.extend(e);
                }
            }
            // One arrow per 2 % of the width is enough to show where.
            exits.sort_by(|a, b| a.0.total_cmp(&b.0));
            let min_gap = 0.02 * (xr.1 - xr.0);
            let mut kept: Vec<Exit> = Vec::new();
            for e in exits {
                if kept
                    .iter()
                    .rev()
                    .find(|k| k.1 == e.1)
                    .is_none_or(|k| e.0 - k.0 > min_gap)
                {
                    kept.push(e);
                }
            }
            Prepared {
                pieces,
                exits: kept,
                line,
                markers,
            }
        })
        .collect();
    if prepared.iter().all(|p| p.pieces.is_empty()) {
        return Err(PlotError::NoData);
    }
    let looks = plot_looks(&plot.series);
    let entries: Vec<LegendEntry> = plot
        .series
        .iter()
        .zip(&prepared)
        .enumerate()
        .filter(|(_, (s, _))| !s.label.is_empty())
        .map(|(i, (s, p))| {
            let look = looks[i];
            let clipped = if p.exits.is_empty() {
                String::new()
            } else {
                " (clipped ↑)".to_string()
            };
            LegendEntry {
                label: format!("{}{clipped}", s.label),
                look,
                line: p.line,
                markers: p.markers,
                dashed: s.unstable,
                hollow: s.unstable || s.hollow,
            }
        })
        .collect();
    let labels: Vec<String> = entries.iter().map(|e| e.label.clone()).collect();
    let lw = legend_width(&labels);
    let size = (LINE_PLOT_SIZE.0 + lw, LINE_PLOT_SIZE.1);
    let x = xr.0..xr.1;
    let y = yr.0..yr.1;
    let ticks = |r: &std::ops::Range<f64>, log: bool| {
        let data = from_axis(r.start, log)..from_axis(r.end, log);
        tick_formatter(&data, log)
    };
    let (fx, fy) = (ticks(&x, plot.log_x), ticks(&y, plot.log_y));
    let dx = |r: std::ops::Range<f64>, log: bool| from_axis(r.start, log)..from_axis(r.end, log);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE)?;
        let title_h = if plot.subtitle.is_empty() { 36 } else { 58 };
        let (head, body) = root.split_vertically(title_h);
        let centre = (size.0 as i32 / 2, 8);
        let t = TextStyle::from((FONT, 20).into_font()).pos(Pos::new(HPos::Center, VPos::Top));
        head.draw_text(&plot.title, &t, centre)?;
        if !plot.subtitle.is_empty() {
            let t2 = TextStyle::from((FONT, 15).into_font())
                .color(&RGBColor(70, 70, 70))
                .pos(Pos::new(HPos::Center, VPos::Top));
            head.draw_text(&plot.subtitle, &t2, (centre.0, 34))?;
        }
        let (area, legend) = body.split_horizontally(LINE_PLOT_SIZE.0);
        let (xd, yd) = (dx(x, plot.log_x), dx(y, plot.log_y));
        match (plot.log_x, plot.log_y) {
            (false, false) => draw_curves!(&area, plot, &prepared, xd, yd, fx, fy, yr),
            (true, false) => draw_curves!(&area, plot, &prepared, xd.log_scale(), yd, fx, fy, yr),
            (false, true) => draw_curves!(&area, plot, &prepared, xd, yd.log_scale(), fx, fy, yr),
            (true, true) => {
                draw_curves!(
                    &area,
                    plot,
                    &prepared,
                    xd.log_scale(),
                    yd.log_scale(),
                    fx,
                    fy,
                    yr
                )
            }
        }
        draw_legend(&legend, &entries, 30)?;
        root.present()?;
    }
    Ok(svg)
}

/// Renders named curves `(label, [(x, y), …])` as an SVG line plot, optionally with
/// logarithmic axes (e.g. error against step size): a [`Plot`] of [`Mark::Auto`] series
/// (lines for dense series, lines with markers for sparse ones).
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
    series
        .iter()
        .fold(Plot::new(title, x_label, y_label), |p, (l, pts)| {
            p.with(Series::new(l.clone(), pts.clone()))
        })
        .log(log_x, log_y)
        .svg()
}

/// A scatter plot (markers only): bifurcation diagrams of inversion points, Poincaré sections.
///
/// # Errors
/// As [`line_plot_svg`].
pub fn scatter_svg(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[(String, Vec<(f64, f64)>)],
) -> Result<String, PlotError> {
    series
        .iter()
        .fold(Plot::new(title, x_label, y_label), |p, (l, pts)| {
            p.with(Series::new(l.clone(), pts.clone()).mark(Mark::Markers))
        })
        .svg()
}

/// The look of every series of a plot: a fixed [`Style`] where a series has one; the others
/// take the palette and shapes in order, skipping the colours the fixed styles of this plot
/// use, so that no two kinds share a colour within a figure.
pub(crate) fn plot_looks(series: &[Series]) -> Vec<Look> {
    let reserved: Vec<RGBColor> = series
        .iter()
        .filter_map(|s| s.style.map(Style::rgb))
        .collect();
    let free: Vec<RGBColor> = PALETTE
        .iter()
        .copied()
        .filter(|c| !reserved.contains(c))
        .collect();
    let free = if free.is_empty() {
        PALETTE.to_vec()
    } else {
        free
    };
    let mut auto = 0;
    series
        .iter()
        .map(|s| match s.style {
            Some(st) => Look {
                color: st.rgb(),
                shape: st.shape,
                edge: if st.outlined { BLACK } else { st.rgb() },
                radius: MARKER_RADIUS + i32::from(st.outlined),
            },
            None => {
                let look = Look::plain(free[auto % free.len()], SHAPES[auto % SHAPES.len()]);
                auto += 1;
                look
            }
        })
        .collect()
}
