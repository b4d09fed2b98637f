//! The typed result of a `freeplay-allowable`: the answer, its method and bracket, and per
//! `report_at` speed (homogeneity) or per gap tried (bisection) what the continuation gave.

use schemars::JsonSchema;
use serde::Serialize;

/// The result of a `freeplay-allowable` (docs/scenario-reference.md).
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct AllowableResult {
    /// `homogeneity` (exact: pure freeplay) or `bisection`.
    pub method: &'static str,
    /// Why that method.
    pub method_note: String,
    /// `delta` (the symmetric gap δ) or `total` (δ_L + δ_R at `asymmetry_ratio`).
    pub sized: &'static str,
    /// The unit of the gaps (`deg` or `m`).
    pub gap_unit: &'static str,
    /// As given.
    pub asymmetry_ratio: Option<f64>,
    /// The limited DOF.
    pub dof: usize,
    /// The amplitude limit (the DOF's unit).
    pub amplitude_limit: Option<f64>,
    /// The limit's source, as given.
    pub limit_source: String,
    /// The disturbance, as given (null: none).
    pub disturbance: Option<f64>,
    /// The speed range `[from, to]` [m/s].
    pub speed_range_m_s: [Option<f64>; 2],
    /// The allowable gap: exact (homogeneity), or the bracket's passing end (bisection);
    /// null when even `gap_range`'s lower end fails.
    pub allowable_gap: Option<f64>,
    /// Bisection: `[largest gap that passes, smallest that fails]` (null: homogeneity).
    pub bracket: Option<[Option<f64>; 2]>,
    /// What limits it: `amplitude`, `trigger`, or `none` (no LCO at all: any gap passes).
    pub limited_by: &'static str,
    /// Homogeneity: the largest stable amplitude per unit gap over the range.
    pub max_amplitude_per_gap: Option<f64>,
    /// Its speed [m/s].
    pub max_amplitude_speed_m_s: Option<f64>,
    /// Homogeneity: per `report_at` speed, the allowable gap there.
    pub speeds: Vec<AllowableAtSpeed>,
    /// Bisection: every gap tried, in order.
    pub steps: Vec<BisectionStep>,
    /// The acceleration limit \[m/s²\], as given (absent: none).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub acceleration_limit_m_s2: Option<f64>,
    /// Its point, as given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub acceleration_at: Option<crate::analysis::acceleration::AccelerationPoint>,
    /// Homogeneity: the largest stable peak acceleration per unit gap over the range
    /// \[m/s² per gap unit\].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_acceleration_per_gap: Option<f64>,
    /// Its speed \[m/s\].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_acceleration_speed_m_s: Option<f64>,
    /// Bisection: per `report_at` speed, what the bisection's own continuations say of the
    /// allowable gap at that speed alone (no further runs: the steps were placed for the
    /// whole range, so a bracket is as narrow as they happen to make it there).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub speed_brackets: Vec<SpeedBracket>,
}

/// What the bisection's continuations say of the allowable gap at one `report_at` speed.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct SpeedBracket {
    /// The speed \[m/s\].
    pub speed_m_s: Option<f64>,
    /// The largest gap tried that passes there with every smaller gap tried passing there
    /// (null: the smallest gap tried fails there).
    pub passes_up_to: Option<f64>,
    /// The smallest gap tried that fails there (null: every gap tried passes there, the
    /// allowable gap at this speed is at least `passes_up_to`).
    pub fails_from: Option<f64>,
    /// Whether pass and fail are ordered in the gap there (every passing gap below every
    /// failing one); false: some larger gap passes again, the bracket is the first one.
    pub ordered: bool,
}

/// One gap's verdict at one `report_at` speed (bisection).
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct StepAtSpeed {
    /// The speed \[m/s\].
    pub speed_m_s: Option<f64>,
    /// The largest stable LCO amplitude there (null: no stable LCO).
    pub stable_amplitude: Option<f64>,
    /// The largest peak acceleration of its stable LCOs there \[m/s²\] (absent without an
    /// acceleration limit).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_acceleration_m_s2: Option<f64>,
    /// The trigger kind there.
    pub trigger: String,
    /// Whether the gap meets the criterion at this speed.
    pub passes: bool,
}

/// The allowable gap at one speed (homogeneity).
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct AllowableAtSpeed {
    /// The speed [m/s].
    pub speed_m_s: Option<f64>,
    /// The stable amplitude per unit gap (null: no stable LCO).
    pub amplitude_per_gap: Option<f64>,
    /// The trigger kind there (`studies::envelope::Trigger`).
    pub trigger: String,
    /// The trigger amplitude per unit gap.
    pub trigger_per_gap: Option<f64>,
    /// The largest gap meeting the amplitude limit there (null: any).
    pub allowable_by_amplitude: Option<f64>,
    /// The largest gap whose LCO the disturbance cannot trigger there (null: any, or no
    /// disturbance given).
    pub allowable_by_trigger: Option<f64>,
    /// The largest peak acceleration of the stable LCOs there per unit gap (absent without
    /// an acceleration limit).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub acceleration_per_gap: Option<f64>,
    /// The largest gap meeting the acceleration limit there.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub allowable_by_acceleration: Option<f64>,
}

/// One gap of the bisection.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct BisectionStep {
    /// The gap.
    pub gap: Option<f64>,
    /// Its largest stable LCO amplitude over the range (null: none).
    pub max_amplitude: Option<f64>,
    /// Its speed [m/s].
    pub at_speed_m_s: Option<f64>,
    /// Whether the gap meets the criterion.
    pub passes: bool,
    /// What was found (the continuation's failure, a trigger).
    pub note: String,
    /// Its largest stable peak acceleration over the range \[m/s²\] (absent without an
    /// acceleration limit).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_acceleration_m_s2: Option<f64>,
    /// Its speed \[m/s\].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub acceleration_speed_m_s: Option<f64>,
    /// Its verdict at each `report_at` speed.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub speeds: Vec<StepAtSpeed>,
}
