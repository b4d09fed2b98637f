//! V-g-f diagrams (thesis Fig. 20, Fig. 36): two panels sharing the speed axis, the damping
//! `g` against the flow speed `V` on top (with the line `g = 0`), the frequency `f` \[Hz\]
//! against `V` below. Every tracked mode branch ([`VgfSeries`]) gets its own colour and marker
//! shape; following the thesis convention a marker is **filled** where the branch is damped
//! (`g < 0`) and **hollow** where it is not (`g ≥ 0`). Flutter speeds (`g = 0` crossings,
//! [`VgfMarker`]) are dashed vertical lines through both panels, tagged at the top and labelled
//! with their speed in the legend column.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use studies::report::format_sig;

use crate::axes::{
    draw_legend, finite_bounds, legend_width, linear_range, runs, tick_formatter, LegendEntry,
};
use crate::line::DENSE_POINTS;
use crate::style::{draw_markers, series_style, Look, FONT};
use crate::PlotError;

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
    /// Second title line: the case shown (section, nonlinearities); may be empty.
    pub subtitle: String,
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
            subtitle: String::new(),
            series,
            markers,
        }
    }
}

/// Size in pixels of a single V-g-f diagram and of one cell of a grid.
const VGF_SIZE: (u32, u32) = (800, 900);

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

    let flutter: Vec<&VgfMarker> = fig
        .markers
        .iter()
        .filter(|m| m.speed_m_s.is_finite())
        .collect();
    // Short tags at the lines (the full labels are in the legend column): tags closer than
    // TAG_GAP pixels are stacked so that none covers another.
    let width = (area.dim_in_pixel().0 as f64 - 105.0).max(1.0);
    let px = |v: f64| (v - x.start) / (x.end - x.start) * width;
    let mut placed: Vec<(f64, i32)> = Vec::new();
    for (i, m) in flutter.iter().enumerate() {
        let v = m.speed_m_s;
        chart.draw_series(DashedLineSeries::new(
            [(v, y.start), (v, y.end)],
            6,
            4,
            RGBColor(90, 90, 90).stroke_width(1),
        ))?;
        if panel == Panel::Damping {
            const TAG_GAP: f64 = 34.0;
            let mut row = 0;
            while placed
                .iter()
                .any(|&(p, r)| r == row && (p - px(v)).abs() < TAG_GAP)
            {
                row += 1;
            }
            placed.push((px(v), row));
            let style = TextStyle::from((FONT, 13).into_font())
                .color(&RGBColor(60, 60, 60))
                .pos(Pos::new(HPos::Center, VPos::Top));
            chart.draw_series(std::iter::once(
                EmptyElement::at((v, y.end)) + Text::new(vgf_tag(i), (0, 3 + 15 * row), style),
            ))?;
        }
    }

    for (i, s) in fig.series.iter().enumerate() {
        let (color, shape) = series_style(i);
        let dense = s.points.iter().filter(|p| p.is_finite()).count() >= DENSE_POINTS;
        for run in runs(&s.points, VgfPoint::is_finite) {
            // Solid where damped (g < 0), dashed where not: the stability convention of every
            // figure. A piece keeps the boundary point so the curve is continuous.
            let mut start = 0;
            for k in 1..=run.len() {
                let split = k == run.len() || ((run[k].g < 0.0) != (run[start].g < 0.0));
                if !split {
                    continue;
                }
                let end = (k + 1).min(run.len());
                let pts = run[start..end]
                    .iter()
                    .map(|p| (p.speed_m_s, panel.value(p)));
                let w = if dense { 2 } else { 1 };
                if run[start].g < 0.0 {
                    chart.draw_series(LineSeries::new(pts, color.stroke_width(w)))?;
                } else {
                    chart.draw_series(DashedLineSeries::new(pts, 6, 4, color.stroke_width(w)))?;
                }
                start = k;
            }
        }
        if dense {
            continue;
        }
        let (damped, undamped): (Vec<_>, Vec<_>) = s
            .points
            .iter()
            .filter(|p| p.is_finite())
            .partition(|p| p.g < 0.0);
        let xy = |pts: Vec<&VgfPoint>| -> Vec<(f64, f64)> {
            pts.iter().map(|p| (p.speed_m_s, panel.value(p))).collect()
        };
        let look = Look::plain(color, shape);
        draw_markers(&mut chart, &xy(damped), look, true)?;
        draw_markers(&mut chart, &xy(undamped), look, false)?;
    }
    Ok(())
}

/// Tag of the `i`-th flutter-speed line (its full label is in the legend).
fn vgf_tag(i: usize) -> String {
    format!("V{}", i + 1)
}

/// Legend of a V-g-f diagram: modes (line style as drawn), then the crossings by tag.
fn vgf_legend(fig: &VgfFigure) -> (Vec<LegendEntry>, Vec<String>) {
    let modes = fig
        .series
        .iter()
        .enumerate()
        .filter(|(_, s)| !s.label.is_empty())
        .map(|(i, s)| {
            let (color, shape) = series_style(i);
            LegendEntry {
                label: s.label.clone(),
                look: Look::plain(color, shape),
                line: true,
                markers: s.points.iter().filter(|p| p.is_finite()).count() < DENSE_POINTS,
                dashed: false,
                hollow: false,
            }
        })
        .collect();
    let crossings = fig
        .markers
        .iter()
        .filter(|m| m.speed_m_s.is_finite())
        .enumerate()
        .map(|(i, m)| {
            let t = marker_text(m);
            let tag = vgf_tag(i);
            if t.starts_with(&format!("{tag} ")) {
                t
            } else {
                format!("{tag}: {t}")
            }
        })
        .collect();
    (modes, crossings)
}

/// Legend column width of a V-g-f diagram.
fn vgf_legend_width(fig: &VgfFigure) -> u32 {
    let (modes, crossings) = vgf_legend(fig);
    let mut labels: Vec<String> = modes.into_iter().map(|e| e.label).collect();
    labels.extend(crossings);
    labels.push("solid: damped (g < 0)".into());
    legend_width(&labels)
}

/// Draws a titled two-panel V-g-f diagram into `area`; a figure without data shows its title
/// and "no data".
fn draw_vgf<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    fig: &VgfFigure,
) -> Result<(), PlotError> {
    let mut body = area.titled(&fig.title, (FONT, 22))?;
    if !fig.subtitle.is_empty() {
        body = body.titled(
            &fig.subtitle,
            (FONT, 15).into_font().color(&RGBColor(70, 70, 70)),
        )?;
    }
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
    let (w, h) = body.dim_in_pixel();
    let lw = vgf_legend_width(fig).min(w / 2);
    let (plots, legend) = body.split_horizontally(w - lw);
    let (top, bottom) = plots.split_vertically(h / 2);
    draw_vgf_panel(&top, fig, Panel::Damping, v.clone(), linear_range(g))?;
    draw_vgf_panel(&bottom, fig, Panel::Frequency, v, linear_range(f))?;
    let (modes, crossings) = vgf_legend(fig);
    draw_legend(&legend, &modes, 30)?;
    let style = TextStyle::from((FONT, 14).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
    let mut y = 30 + 22 * modes.len() as i32 + 12;
    for line in ["solid: damped (g < 0)", "dashed: g >= 0"] {
        legend.draw_text(line, &style.color(&RGBColor(70, 70, 70)), (4, y))?;
        y += 22;
    }
    y += 10;
    for c in &crossings {
        legend.draw_text(c, &style, (4, y))?;
        y += 22;
    }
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
        let size = (VGF_SIZE.0 + vgf_legend_width(fig), VGF_SIZE.1);
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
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
        (VGF_SIZE.0 + figs.iter().map(vgf_legend_width).max().unwrap_or(0))
            .saturating_mul(to_u32(cols)),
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
