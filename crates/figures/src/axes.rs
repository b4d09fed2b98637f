//! Axes and the legend column shared by every figure: finite bounds, ranges with their margin,
//! tick labels, log-axis coordinates, the runs a non-finite point interrupts, clipping of a line
//! to a range, and the legend drawn outside the plot area.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use studies::report::format_sig;

use crate::style::{polygon, Look, Shape, FONT};
use crate::PlotError;

/// Smallest and largest finite value, or `None` if there is none.
pub(crate) fn finite_bounds(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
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
pub(crate) fn linear_range((lo, hi): (f64, f64)) -> std::ops::Range<f64> {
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

/// Tick-label formatter: 6 significant digits on a linear axis (with ticks within rounding
/// noise of zero shown as `0`), 3 on a log axis (so `9.999999999999999e-5` reads `1e-4`).
pub(crate) fn tick_formatter(range: &std::ops::Range<f64>, log: bool) -> impl Fn(&f64) -> String {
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
pub type Run = Vec<(f64, f64)>;

/// Splits `items` into maximal runs of consecutive items accepted by `keep`; items rejected by
/// `keep` interrupt the line drawn through a series.
pub(crate) fn runs<T: Copy>(items: &[T], keep: impl Fn(&T) -> bool) -> Vec<Vec<T>> {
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

/// Axis coordinate of a data value (log10 on a log axis), `None` where not drawable.
pub(crate) fn to_axis(v: f64, log: bool) -> Option<f64> {
    if !v.is_finite() || (log && v <= 0.0) {
        None
    } else if log {
        Some(v.log10())
    } else {
        Some(v)
    }
}

pub(crate) fn from_axis(v: f64, log: bool) -> f64 {
    if log {
        10f64.powf(v)
    } else {
        v
    }
}

/// Where a clipped line leaves the range: its x (axis coordinates) and whether at the top.
pub type Exit = (f64, bool);

/// Clips one polyline (axis coordinates) to `lo ≤ y ≤ hi`: the pieces inside, and every point
/// where it leaves through the top or bottom (where a line plot with a fixed y range draws
/// its curve and its "↑"/"↓" markers). A leaving or re-entering segment is cut at the bound
/// by linear interpolation; a single point outside is an exit only.
pub fn clip_run(run: &[(f64, f64)], lo: f64, hi: f64) -> (Vec<Run>, Vec<Exit>) {
    let inside = |p: &(f64, f64)| p.1 >= lo && p.1 <= hi;
    let mut pieces: Vec<Run> = Vec::new();
    let mut exits = Vec::new();
    if run.len() == 1 {
        if inside(&run[0]) {
            pieces.push(run.to_vec());
        } else {
            exits.push((run[0].0, run[0].1 > hi));
        }
        return (pieces, exits);
    }
    let mut current: Run = Vec::new();
    for w in run.windows(2) {
        let (a, b) = (w[0], w[1]);
        let at = |t: f64| (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
        let (t0, t1) = if a.1 == b.1 {
            if inside(&a) {
                (0.0, 1.0)
            } else {
                (1.0, 0.0)
            }
        } else {
            let ta = (lo - a.1) / (b.1 - a.1);
            let tb = (hi - a.1) / (b.1 - a.1);
            (ta.min(tb).max(0.0), ta.max(tb).min(1.0))
        };
        if t0 > t1 {
            // Wholly outside: a jump across the whole range still shows where it passes.
            if (a.1 > hi) != (b.1 > hi) && !current.is_empty() {
                pieces.push(std::mem::take(&mut current));
            }
            continue;
        }
        let (p, q) = (at(t0), at(t1));
        if t0 > 0.0 {
            // Entering from outside.
            if !current.is_empty() {
                pieces.push(std::mem::take(&mut current));
            }
            current.push(p);
        } else if current.is_empty() {
            current.push(p);
        }
        current.push(q);
        if t1 < 1.0 {
            exits.push((q.0, b.1 > hi));
            pieces.push(std::mem::take(&mut current));
        }
    }
    if !current.is_empty() {
        pieces.push(current);
    }
    (pieces, exits)
}

/// Width in pixels of the legend column for these labels (14 px sans-serif: DejaVu Sans
/// averages about 6.5 px a character, 7.2 leaves room; plus the sample line).
pub(crate) fn legend_width(labels: &[String]) -> u32 {
    let longest = labels.iter().map(|l| l.chars().count()).max().unwrap_or(0);
    if longest == 0 {
        0
    } else {
        (longest as f64 * 7.2 + 56.0).clamp(120.0, 520.0) as u32
    }
}

/// One legend entry: its label, look, line, markers, hollow.
pub(crate) struct LegendEntry {
    pub(crate) label: String,
    pub(crate) look: Look,
    pub(crate) line: bool,
    pub(crate) markers: bool,
    pub(crate) dashed: bool,
    pub(crate) hollow: bool,
}

/// Draws the legend entries top-down into `area` (the column right of the plot).
pub(crate) fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
    top: i32,
) -> Result<(), PlotError> {
    let style = TextStyle::from((FONT, 14).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
    for (i, e) in entries.iter().enumerate() {
        let y = top + 22 * i as i32;
        let stroke = e.look.color.stroke_width(if e.line { 2 } else { 1 });
        if e.line {
            if e.dashed {
                for x in [4, 16] {
                    area.draw(&PathElement::new(vec![(x, y), (x + 8, y)], stroke))?;
                }
            } else {
                area.draw(&PathElement::new(vec![(4, y), (28, y)], stroke))?;
            }
        }
        if e.markers {
            let l = e.look;
            let fill = if e.hollow {
                WHITE.filled()
            } else {
                l.color.filled()
            };
            let edge = l.edge.stroke_width(1);
            if l.shape == Shape::Circle {
                area.draw(&Circle::new((16, y), l.radius, fill))?;
                area.draw(&Circle::new((16, y), l.radius, edge))?;
            } else if l.shape == Shape::Square {
                let q = l.radius - 1;
                let corners = [(16 - q, y - q), (16 + q, y + q)];
                area.draw(&Rectangle::new(corners, fill))?;
                area.draw(&Rectangle::new(corners, edge))?;
            } else {
                let pts: Vec<(i32, i32)> = polygon(l.shape, l.radius)
                    .into_iter()
                    .map(|(dx, dy)| (16 + dx, y + dy))
                    .collect();
                area.draw(&Polygon::new(pts.clone(), fill))?;
                let mut closed = pts.clone();
                closed.extend(pts.first().copied());
                area.draw(&PathElement::new(closed, edge))?;
            }
        }
        area.draw_text(&e.label, &style, (36, y))?;
    }
    Ok(())
}
