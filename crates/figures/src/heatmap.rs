//! Heat maps over a grid of two parameters (a parameter map's envelope).

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use studies::report::format_sig;

use crate::style::FONT;
use crate::PlotError;

/// Size in pixels of a heat map (plot and colour bar).
const HEATMAP_SIZE: (u32, u32) = (900, 640);

/// A heat map over a grid of two parameters (a parameter map's envelope): one cell per
/// `(x, y)` pair, coloured by its value on a sequential scale (viridis) with the value written
/// in the cell, a colour bar, and cells without a value grey and labelled.
///
/// The grid need not be uniform: cells are drawn at equal size in the order of `x` and `y`,
/// and the axes are labelled with the values themselves.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Heatmap {
    /// Title above the plot.
    pub title: String,
    /// Second title line.
    pub subtitle: String,
    /// x-axis label with its unit.
    pub x_label: String,
    /// y-axis label with its unit.
    pub y_label: String,
    /// The column values.
    pub x: Vec<f64>,
    /// The row values.
    pub y: Vec<f64>,
    /// `z[row][column]`; `None` (or a non-finite value) where there is nothing to show.
    pub z: Vec<Vec<Option<f64>>>,
    /// What the colours show, with its unit (the colour bar's label).
    pub z_label: String,
    /// Text of cells without a value (e.g. `no LCO`).
    pub empty_label: String,
}

/// The viridis colour scale at `t ∈ [0, 1]` (linear between five anchors).
pub(crate) fn viridis(t: f64) -> RGBColor {
    const A: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * 4.0;
    let i = (x.floor() as usize).min(3);
    let f = x - i as f64;
    let mix = |a: f64, b: f64| (a + (b - a) * f).round().clamp(0.0, 255.0) as u8;
    RGBColor(
        mix(A[i].0, A[i + 1].0),
        mix(A[i].1, A[i + 1].1),
        mix(A[i].2, A[i + 1].2),
    )
}

impl Heatmap {
    /// Renders the heat map as an SVG document.
    ///
    /// # Errors
    /// [`PlotError::NoData`] if the grid is empty or has no finite value;
    /// [`PlotError::Backend`] if drawing fails.
    pub fn svg(&self) -> Result<String, PlotError> {
        let (nx, ny) = (self.x.len(), self.y.len());
        let value = |r: usize, c: usize| {
            self.z
                .get(r)
                .and_then(|row| row.get(c))
                .copied()
                .flatten()
                .filter(|v| v.is_finite())
        };
        let finite: Vec<f64> = (0..ny)
            .flat_map(|r| (0..nx).map(move |c| (r, c)))
            .filter_map(|(r, c)| value(r, c))
            .collect();
        let (Some(lo), Some(hi)) = (
            finite.iter().copied().min_by(f64::total_cmp),
            finite.iter().copied().max_by(f64::total_cmp),
        ) else {
            return Err(PlotError::NoData);
        };
        let scale = |v: f64| if hi > lo { (v - lo) / (hi - lo) } else { 0.5 };
        let size = HEATMAP_SIZE;
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
            root.fill(&WHITE)?;
            let centre = size.0 as i32 / 2;
            let t = TextStyle::from((FONT, 20).into_font()).pos(Pos::new(HPos::Center, VPos::Top));
            root.draw_text(&self.title, &t, (centre, 8))?;
            if !self.subtitle.is_empty() {
                let t2 = TextStyle::from((FONT, 15).into_font())
                    .color(&RGBColor(70, 70, 70))
                    .pos(Pos::new(HPos::Center, VPos::Top));
                root.draw_text(&self.subtitle, &t2, (centre, 34))?;
            }
            // Plot rectangle (pixels).
            let (x0, x1, y0, y1) = (120i32, 720i32, 80i32, size.1 as i32 - 80);
            let cw = f64::from(x1 - x0) / nx.max(1) as f64;
            let ch = f64::from(y1 - y0) / ny.max(1) as f64;
            let label = TextStyle::from((FONT, 13).into_font());
            let cell_font = if cw.min(ch) < 40.0 { 10 } else { 14 };
            for r in 0..ny {
                for c in 0..nx {
                    // Row 0 at the bottom.
                    let left = x0 + (c as f64 * cw).round() as i32;
                    let right = x0 + ((c + 1) as f64 * cw).round() as i32;
                    let bottom = y1 - (r as f64 * ch).round() as i32;
                    let top = y1 - ((r + 1) as f64 * ch).round() as i32;
                    let (fill, text, ink) = match value(r, c) {
                        Some(v) => {
                            let t = scale(v);
                            let ink = if t > 0.6 { BLACK } else { WHITE };
                            (viridis(t), format_sig(v, 4), ink)
                        }
                        None => (
                            RGBColor(225, 225, 225),
                            self.empty_label.clone(),
                            RGBColor(90, 90, 90),
                        ),
                    };
                    root.draw(&Rectangle::new(
                        [(left, top), (right, bottom)],
                        fill.filled(),
                    ))?;
                    root.draw(&Rectangle::new(
                        [(left, top), (right, bottom)],
                        WHITE.stroke_width(1),
                    ))?;
                    let st = TextStyle::from((FONT, cell_font).into_font())
                        .color(&ink)
                        .pos(Pos::new(HPos::Center, VPos::Center));
                    root.draw_text(&text, &st, ((left + right) / 2, (top + bottom) / 2))?;
                }
            }
            // Axis values under the columns and left of the rows.
            let below = label.clone().pos(Pos::new(HPos::Center, VPos::Top));
            for (c, v) in self.x.iter().enumerate() {
                let xc = x0 + ((c as f64 + 0.5) * cw).round() as i32;
                root.draw_text(&format_sig(*v, 4), &below, (xc, y1 + 6))?;
            }
            let left_of = label.clone().pos(Pos::new(HPos::Right, VPos::Center));
            for (r, v) in self.y.iter().enumerate() {
                let yc = y1 - ((r as f64 + 0.5) * ch).round() as i32;
                root.draw_text(&format_sig(*v, 4), &left_of, (x0 - 6, yc))?;
            }
            let desc = TextStyle::from((FONT, 16).into_font());
            root.draw_text(
                &self.x_label,
                &desc.clone().pos(Pos::new(HPos::Center, VPos::Top)),
                ((x0 + x1) / 2, y1 + 30),
            )?;
            root.draw_text(
                &self.y_label,
                &desc
                    .clone()
                    .transform(FontTransform::Rotate270)
                    .pos(Pos::new(HPos::Center, VPos::Top)),
                (30, (y0 + y1) / 2),
            )?;
            // Colour bar.
            let (bx0, bx1) = (750i32, 775i32);
            let steps = 64;
            for k in 0..steps {
                let t0 = f64::from(k) / f64::from(steps);
                let t1 = f64::from(k + 1) / f64::from(steps);
                let yt = y1 - (t1 * f64::from(y1 - y0)).round() as i32;
                let yb = y1 - (t0 * f64::from(y1 - y0)).round() as i32;
                root.draw(&Rectangle::new(
                    [(bx0, yt), (bx1, yb)],
                    viridis((t0 + t1) / 2.0).filled(),
                ))?;
            }
            root.draw(&Rectangle::new(
                [(bx0, y0), (bx1, y1)],
                RGBColor(90, 90, 90).stroke_width(1),
            ))?;
            let right_of = label.pos(Pos::new(HPos::Left, VPos::Center));
            let ticks: Vec<f64> = if hi > lo {
                vec![lo, (lo + hi) / 2.0, hi]
            } else {
                vec![lo]
            };
            for v in ticks {
                let yv = y1 - (scale(v) * f64::from(y1 - y0)).round() as i32;
                root.draw_text(&format_sig(v, 4), &right_of, (bx1 + 6, yv))?;
            }
            root.draw_text(
                &self.z_label,
                &desc
                    .transform(FontTransform::Rotate270)
                    .pos(Pos::new(HPos::Center, VPos::Top)),
                (size.0 as i32 - 40, (y0 + y1) / 2),
            )?;
            root.present()?;
        }
        Ok(svg)
    }
}
