//! The one error type of the figures: no data to draw, a bad grid, a failing backend.

use plotters::prelude::DrawingAreaErrorKind;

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
