//! Plan views of lifting-surface box meshes (a doublet lattice): the boxes with their control
//! surfaces highlighted, or one value per box as a colour map (e.g. `|Δc_p|` of a mode).

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use studies::report::format_sig;

use crate::heatmap::viridis;
use crate::style::{FONT, PALETTE};
use crate::PlotError;

/// Figure width in pixels; the height follows from the planform at equal scales.
const WIDTH: u32 = 1000;
/// Margins around the plot (pixels): left, right (legend or colour bar), top, bottom.
const MARGINS: (i32, i32, i32, i32) = (90, 190, 72, 64);
/// Largest plot height (pixels): a planform deeper than wide is scaled down to it.
const MAX_PLOT_HEIGHT: f64 = 560.0;

/// A box mesh in plan view: x downstream (drawn downwards, the leading edge on top), y along
/// the span (drawn to the right), both axes at the same scale so that the boxes keep their
/// shape. Without `values` the boxes are drawn white and each control surface's boxes in its
/// palette colour, named in a legend; with `values` each box is coloured by its value on a
/// sequential scale (viridis) from 0 to the largest value, with a colour bar, and the control
/// surfaces are outlined in their colours.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BoxMesh {
    /// Title above the plot.
    pub title: String,
    /// Second title line.
    pub subtitle: String,
    /// Each box's corners `(x, y)` in plan view \[m\], in order around the box.
    pub boxes: Vec<[(f64, f64); 4]>,
    /// Per box, the index in `groups` of the control surface it belongs to (may be shorter
    /// than `boxes`: the rest belong to none).
    pub group: Vec<Option<usize>>,
    /// Names of the control surfaces (the legend).
    pub groups: Vec<String>,
    /// One value per box to colour by (`≥ 0`, e.g. `|Δc_p|`); empty: the plain mesh.
    pub values: Vec<f64>,
    /// What the colours show, with its unit (the colour bar's label).
    pub value_label: String,
}

/// About five round tick values covering `[lo, hi]` (steps 1, 2 or 5 × 10ⁿ; the colour bar's
/// and the span axis' ticks of a [`BoxMesh`] figure); `[lo]` alone for an empty or NaN range.
pub fn ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = hi - lo;
    if span.is_nan() || span <= 0.0 {
        return vec![lo];
    }
    let raw = span / 5.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .into_iter()
        .map(|m| m * mag)
        .find(|&s| s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|i| i as f64 * step).collect()
}

impl BoxMesh {
    /// Renders the mesh as an SVG document.
    ///
    /// # Errors
    /// [`PlotError::NoData`] if there is no box with finite corners, or `values` is given
    /// with a length other than the number of boxes or without a finite value;
    /// [`PlotError::Backend`] if drawing fails.
    pub fn svg(&self) -> Result<String, PlotError> {
        let finite = |b: &[(f64, f64); 4]| b.iter().all(|(x, y)| x.is_finite() && y.is_finite());
        let corners = || self.boxes.iter().filter(|b| finite(b)).flatten();
        let bounds = |f: fn(&(f64, f64)) -> f64| {
            corners().map(f).fold(None, |acc: Option<(f64, f64)>, v| {
                Some(acc.map_or((v, v), |(lo, hi)| (lo.min(v), hi.max(v))))
            })
        };
        let (Some((x_lo, x_hi)), Some((y_lo, y_hi))) = (bounds(|p| p.0), bounds(|p| p.1)) else {
            return Err(PlotError::NoData);
        };
        let coloured = !self.values.is_empty();
        let v_max = self
            .values
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .fold(None, |m: Option<f64>, v| Some(m.map_or(v, |m| m.max(v))));
        if coloured && (self.values.len() != self.boxes.len() || v_max.is_none()) {
            return Err(PlotError::NoData);
        }
        let v_max = v_max.unwrap_or(0.0);
        // Equal scales: the plot is as wide as the margins allow, as deep as the planform.
        let pad = 0.03 * (x_hi - x_lo).max(y_hi - y_lo).max(1e-9);
        let (h_lo, h_hi) = (y_lo - pad, y_hi + pad);
        let (v_lo, v_hi) = (x_lo - pad, x_hi + pad);
        let (ml, mr, mt, mb) = MARGINS;
        let mut scale = f64::from(WIDTH as i32 - ml - mr) / (h_hi - h_lo);
        if (v_hi - v_lo) * scale > MAX_PLOT_HEIGHT {
            scale = MAX_PLOT_HEIGHT / (v_hi - v_lo);
        }
        let plot_h = ((v_hi - v_lo) * scale).round() as i32;
        // Room for the colour bar's ticks and the legend beside a shallow planform.
        let plot_h_min = 160;
        let height = (mt + plot_h.max(plot_h_min) + mb) as u32;
        let (x0, y0) = (ml, mt + (plot_h_min - plot_h).max(0) / 2);
        let px = |y: f64| x0 + ((y - h_lo) * scale).round() as i32;
        let py = |x: f64| y0 + ((x - v_lo) * scale).round() as i32;
        let (x1, y1) = (px(h_hi), py(v_hi));
        let group_of = |i: usize| self.group.get(i).copied().flatten();
        let group_colour = |g: usize| PALETTE[(g + 1) % PALETTE.len()];
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (WIDTH, height)).into_drawing_area();
            root.fill(&WHITE)?;
            let centre = WIDTH as i32 / 2;
            let t = TextStyle::from((FONT, 20).into_font()).pos(Pos::new(HPos::Center, VPos::Top));
            root.draw_text(&self.title, &t, (centre, 8))?;
            if !self.subtitle.is_empty() {
                let t2 = TextStyle::from((FONT, 14).into_font())
                    .color(&RGBColor(70, 70, 70))
                    .pos(Pos::new(HPos::Center, VPos::Top));
                root.draw_text(&self.subtitle, &t2, (centre, 34))?;
            }
            root.draw(&Rectangle::new(
                [(x0, y0), (x1, y1)],
                RGBColor(120, 120, 120).stroke_width(1),
            ))?;
            let edge = RGBColor(110, 110, 110);
            for (i, b) in self.boxes.iter().enumerate().filter(|(_, b)| finite(b)) {
                let pts: Vec<(i32, i32)> = b.iter().map(|&(x, y)| (px(y), py(x))).collect();
                let fill = if coloured {
                    let v = self.values[i];
                    if v.is_finite() && v_max > 0.0 {
                        viridis(v / v_max)
                    } else {
                        RGBColor(225, 225, 225)
                    }
                } else {
                    group_of(i).map_or(WHITE, group_colour)
                };
                root.draw(&Polygon::new(pts.clone(), fill.filled()))?;
                let mut ring = pts.clone();
                ring.push(pts[0]);
                root.draw(&PathElement::new(ring, edge.stroke_width(1)))?;
            }
            // A control surface's boxes outlined in its colour over the colour map.
            if coloured {
                for (i, b) in self.boxes.iter().enumerate().filter(|(_, b)| finite(b)) {
                    if let Some(g) = group_of(i) {
                        let mut ring: Vec<(i32, i32)> =
                            b.iter().map(|&(x, y)| (px(y), py(x))).collect();
                        ring.push(ring[0]);
                        root.draw(&PathElement::new(ring, group_colour(g).stroke_width(3)))?;
                    }
                }
            }
            // Axes: ticks in metres below and left of the plot.
            let label = TextStyle::from((FONT, 13).into_font());
            let below = label.clone().pos(Pos::new(HPos::Center, VPos::Top));
            for y in ticks(h_lo, h_hi) {
                let p = px(y);
                root.draw(&PathElement::new(vec![(p, y1), (p, y1 + 5)], BLACK))?;
                root.draw_text(&format_sig(y, 4), &below, (p, y1 + 8))?;
            }
            let left_of = label.clone().pos(Pos::new(HPos::Right, VPos::Center));
            for x in ticks(v_lo, v_hi) {
                let p = py(x);
                root.draw(&PathElement::new(vec![(x0 - 5, p), (x0, p)], BLACK))?;
                root.draw_text(&format_sig(x, 4), &left_of, (x0 - 8, p))?;
            }
            let desc = TextStyle::from((FONT, 15).into_font());
            root.draw_text(
                "y, along the span [m]",
                &desc.clone().pos(Pos::new(HPos::Center, VPos::Top)),
                ((x0 + x1) / 2, y1 + 30),
            )?;
            root.draw_text(
                "x, downstream [m]",
                &desc
                    .clone()
                    .transform(FontTransform::Rotate270)
                    .pos(Pos::new(HPos::Center, VPos::Top)),
                (14, (y0 + y1) / 2),
            )?;
            let right_of = label.pos(Pos::new(HPos::Left, VPos::Center));
            let (bx0, bx1) = (x1 + 30, x1 + 52);
            if coloured {
                // Colour bar from 0 (bottom) to the largest value (top).
                let (top, bottom) = (y0.min(y1 - plot_h_min), y1);
                let steps = 64;
                for s in 0..steps {
                    let t0 = f64::from(s) / f64::from(steps);
                    let t1 = f64::from(s + 1) / f64::from(steps);
                    let yt = bottom - (t1 * f64::from(bottom - top)).round() as i32;
                    let yb = bottom - (t0 * f64::from(bottom - top)).round() as i32;
                    root.draw(&Rectangle::new(
                        [(bx0, yt), (bx1, yb)],
                        viridis((t0 + t1) / 2.0).filled(),
                    ))?;
                }
                root.draw(&Rectangle::new(
                    [(bx0, top), (bx1, bottom)],
                    RGBColor(90, 90, 90).stroke_width(1),
                ))?;
                for v in ticks(0.0, v_max) {
                    let yv = bottom - (v / v_max * f64::from(bottom - top)).round() as i32;
                    root.draw(&PathElement::new(vec![(bx1, yv), (bx1 + 4, yv)], BLACK))?;
                    root.draw_text(&format_sig(v, 3), &right_of, (bx1 + 7, yv))?;
                }
                root.draw_text(
                    &self.value_label,
                    &desc
                        .transform(FontTransform::Rotate270)
                        .pos(Pos::new(HPos::Center, VPos::Top)),
                    (WIDTH as i32 - 36, (top + bottom) / 2),
                )?;
            }
            // Legend: the control surfaces (with the colour map, as outlines).
            let mut ly = if coloured { y1 + 30 } else { y0 + 10 };
            let lx = if coloured { x0 } else { bx0 - 10 };
            for (g, name) in self.groups.iter().enumerate() {
                let c = group_colour(g);
                let sq = [(lx, ly - 7), (lx + 14, ly + 7)];
                if coloured {
                    root.draw(&Rectangle::new(sq, c.stroke_width(3)))?;
                } else {
                    root.draw(&Rectangle::new(sq, c.filled()))?;
                    root.draw(&Rectangle::new(sq, edge.stroke_width(1)))?;
                }
                root.draw_text(name, &right_of, (lx + 20, ly))?;
                ly += 22;
            }
            root.present()?;
        }
        Ok(svg)
    }
}
