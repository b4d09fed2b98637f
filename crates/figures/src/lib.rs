//! SVG figures of the study library's results, and HTML contact sheets of them: V-g-f diagrams
//! (thesis Fig. 20, Fig. 36; [`vgf`]), line and scatter plots ([`line`](mod@line)), heat maps of
//! parameter maps ([`heatmap`]), plan views of box meshes ([`mesh`]), the series of
//! continuation figures ([`branches`]), and the contact sheet that shows a run's figures as
//! thumbnails ([`gallery`]).
//!
//! The numerics live below, in `studies` and the numerical crates; this crate only draws what
//! they computed, so a user of the numerics does not compile plotters. Its callers are the front
//! ends and the reproductions (`scenario`, `reproduce`).
//!
//! Figures are rendered with plotters' SVG backend into a `String`; text stays real SVG text, so
//! no system fonts are needed. Every figure follows docs/figures.md: fixed [`Style`]s for kinds
//! with a meaning of their own (the same look in every figure), the palette in order for the
//! others ([`style`]), the legend outside the plot area and axes with a 5 % margin.
//!
//! Robustness: points with a non-finite coordinate are skipped (a line is interrupted there),
//! axis ranges come from the remaining data with a 5 % margin (a degenerate range is widened),
//! and a figure without any finite point is [`PlotError::NoData`]. Nothing here panics on bad
//! data.

mod axes;
pub mod branches;
mod error;
pub mod gallery;
pub mod heatmap;
pub mod line;
pub mod mesh;
pub mod style;
pub mod vgf;

pub use axes::{clip_run, Exit, Run};
pub use branches::{amplitude_series, bifurcation_series, lco_branch_series};
pub use error::PlotError;
pub use heatmap::Heatmap;
pub use line::{line_plot_svg, scatter_svg, Mark, Plot, Series, DENSE_POINTS};
pub use mesh::BoxMesh;
pub use style::{Shape, Style};
pub use vgf::{vgf_svg, vgf_svg_grid, VgfFigure, VgfMarker, VgfPoint, VgfSeries};
