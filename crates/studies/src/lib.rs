//! Scenario drivers and thesis reproductions (thesis chapters 2–5).

pub mod plot;
pub mod poincare;
pub mod progress;
pub mod report;
pub mod reproduce;
pub mod scenario;
pub mod spectrum;
pub mod sweep;
