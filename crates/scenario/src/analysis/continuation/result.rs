//! The result of an `lco-continuation` analysis: its start, its branches of orbits with their
//! Floquet multipliers, the orbits solved at the `report_at` values and the bifurcations.

use orbits::{BranchOrigin, EndReason, Orbit};
use schemars::JsonSchema;
use serde::Serialize;

use crate::analysis::point::{fin, Max, Min};

/// The result of an `lco-continuation` analysis (docs/scenario-reference.md,
/// "`lco-continuation` result").
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct ContinuationResult {
    /// The continued parameter (`airspeed`, `freeplay-size`, …).
    pub parameter: String,
    /// Its unit (`m/s`, `deg`, `m`, `N m/m`, `-`).
    pub unit: &'static str,
    /// The airspeed of every orbit [m/s] when the parameter is not the airspeed (null for an
    /// airspeed continuation).
    pub speed_m_s: Option<f64>,
    /// The observed DOFs (the first drives the start's LCO detector and the figure).
    pub observed_dofs: Vec<usize>,
    /// Where the first branch started.
    pub start: StartResult,
    /// Branches found.
    pub n_branches: usize,
    /// Orbits on them.
    pub n_points: usize,
    /// Of those, the stable ones (every nontrivial multiplier inside the unit circle).
    pub n_stable_points: usize,
    /// The branches.
    pub branches: Vec<OrbitBranch>,
    /// The orbits solved exactly at the `report_at` values, with their branch.
    pub reported: Vec<ReportedOrbit>,
    /// The bifurcations located along the branches.
    pub bifurcations: Vec<BifurcationPoint>,
    /// The freeplay envelope of the branches (with `envelope: true`; absent otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub envelope: Option<ContinuationEnvelope>,
}

/// The freeplay envelope of an airspeed continuation (issue 28; `studies::envelope`): the
/// onset speed, and at every `report_at` speed the stable LCO's amplitude and the trigger.
/// Amplitudes are half the peak-to-peak excursion of the hinge DOF, in its unit.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct ContinuationEnvelope {
    /// The hinge DOF (the first observed DOF).
    pub dof: usize,
    /// The unit of its amplitudes and of the half gap (`deg`, or `m`).
    pub unit: &'static str,
    /// The half gap `(δ_L + δ_R)/2` of the freeplay on that DOF (null: none there).
    pub half_gap: Option<f64>,
    /// The lowest speed of a Floquet-stable LCO on the branches (null: none).
    pub onset: Option<OnsetResult>,
    /// Per `report_at` speed.
    pub speeds: Vec<EnvelopeAtSpeed>,
}

/// Where the lowest stable LCO begins (`studies::envelope::onset`).
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct OnsetResult {
    /// The onset speed [m/s].
    pub speed_m_s: Option<f64>,
    /// The bifurcation that begins the stable segment (`fold`, `neimark-sacker`, …), or
    /// `range-bound` (stable down to `from`: the onset is at or below it), `branch-end`,
    /// `between-points`, `turning-point`.
    pub kind: String,
    /// How far it may be off [m/s].
    pub uncertainty_m_s: Option<f64>,
    /// The branch of the stable segment.
    pub branch: usize,
}

/// The envelope at one `report_at` speed.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct EnvelopeAtSpeed {
    /// The speed [m/s].
    pub speed_m_s: Option<f64>,
    /// Whether the equilibrium inside the gaps is stable (null: unknown, a steady load).
    pub equilibrium_stable: Option<bool>,
    /// The largest stable LCO amplitude there (null: no stable LCO).
    pub stable_amplitude: Option<f64>,
    /// It per unit half gap.
    pub amplitude_per_gap: Option<f64>,
    /// `any-disturbance` (the equilibrium is unstable), `amplitude` (the unstable LCO of
    /// `trigger_amplitude` bounds the stable one's basin), `not-found`, `no-stable-lco`,
    /// `unknown`.
    pub trigger: &'static str,
    /// The trigger amplitude (hinge DOF, `unit`).
    pub trigger_amplitude: Option<f64>,
    /// It per unit half gap.
    pub trigger_per_gap: Option<f64>,
}

/// The start of the first branch: the time run or the describing-function root it came from
/// and the orbit solved there.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct StartResult {
    /// The parameter value of the start (in the result's `unit`).
    pub value: Option<f64>,
    /// Its airspeed [m/s].
    pub speed_m_s: Option<f64>,
    /// The period the start gave the solver \[s\] (the time run's, or the DF root's).
    pub period_s: Option<f64>,
    /// The start orbit's (minimal) period \[s\].
    pub orbit_period_s: Option<f64>,
    /// Its frequency \[Hz\].
    pub orbit_frequency_hz: Option<f64>,
    /// Its switchings between regions per period.
    pub orbit_switchings_per_period: usize,
    /// Whether it is stable.
    pub orbit_stable: bool,
    /// How many periods of the minimal orbit the time run's period covered.
    pub cover: usize,
    /// Whether the start state was moved off a switching surface.
    pub moved_off_surface: bool,
    /// What each attempt to solve the start gave.
    pub attempts: Vec<StartAttemptResult>,
    /// The describing-function root of a `describing_function` start (null otherwise).
    pub describing_function: Option<DfRootResult>,
}

/// One attempt to solve the start orbit.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct StartAttemptResult {
    /// What was tried.
    pub what: String,
    /// Whether its orbit was taken.
    pub accepted: bool,
    /// What it gave.
    pub outcome: String,
}

/// The describing-function root (Eq. 16) a start came from.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct DfRootResult {
    /// `p = k̂/k` of the root.
    pub p: Option<f64>,
    /// Its frequency \[Hz\].
    pub frequency_hz: Option<f64>,
    /// Its amplitude `U₁/δ`.
    pub u1_over_delta: Option<f64>,
    /// Whether it is observable (stable, every other mode stable).
    pub observable: bool,
}

impl DfRootResult {
    pub(super) fn new(r: &freqdomain::SpeedRoot) -> Self {
        DfRootResult {
            p: fin(r.p),
            frequency_hz: fin(r.freq_hz),
            u1_over_delta: fin(r.u1_over_delta),
            observable: r.observable(),
        }
    }
}

/// A complex number with its modulus (a Floquet multiplier).
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct Complex {
    /// Real part.
    pub re: Option<f64>,
    /// Imaginary part.
    pub im: Option<f64>,
    /// Modulus.
    pub abs: Option<f64>,
}

impl Complex {
    /// `re + i im`.
    pub fn new(re: f64, im: f64) -> Self {
        Complex {
            re: fin(re),
            im: fin(im),
            abs: fin(re.hypot(im)),
        }
    }
}

/// A Floquet multiplier of an orbit.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct Multiplier {
    /// Its value.
    #[serde(flatten)]
    pub value: Complex,
    /// Whether it is the trivial multiplier (1 for an exact orbit, along the flow).
    pub trivial: bool,
}

/// The extremes of an observed DOF over an orbit.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct OrbitDof {
    /// The DOF's index.
    pub dof: usize,
    /// Its largest displacement over the orbit.
    #[serde(flatten)]
    pub max: Max,
    /// Its smallest.
    #[serde(flatten)]
    pub min: Min,
}

/// One orbit of a branch.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct OrbitPoint {
    /// The parameter's value (in the result's `unit`).
    pub value: Option<f64>,
    /// The period \[s\].
    pub period_s: Option<f64>,
    /// The frequency \[Hz\].
    pub frequency_hz: Option<f64>,
    /// Whether every nontrivial multiplier is inside the unit circle.
    pub stable: bool,
    /// The Floquet multipliers (eigenvalues of the exact monodromy).
    pub multipliers: Vec<Multiplier>,
    /// The largest nontrivial modulus.
    pub max_abs_multiplier: Option<f64>,
    /// Multipliers outside the unit circle.
    pub n_unstable_multipliers: usize,
    /// `|μ_trivial − 1|`: how exact the monodromy is.
    pub trivial_multiplier_error: Option<f64>,
    /// Whether the orbit is symmetric (maps onto itself under `x → −x`).
    pub symmetric: bool,
    /// Switchings between regions per period.
    pub switchings_per_period: usize,
    /// Newton iterations of its shooting solve.
    pub newton_iterations: usize,
    /// The final scaled residual.
    pub residual: Option<f64>,
    /// Per observed DOF, its extremes.
    pub dofs: Vec<OrbitDof>,
    /// The largest acceleration of the `acceleration_at` point over the period [m/s²]
    /// (absent unless asked for).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_acceleration_m_s2: Option<f64>,
}

impl OrbitPoint {
    /// The orbit `o` at `value` (scenario unit) with the extremes `(min, max)` of the DOFs
    /// `observe` (scenario units); `rotation` tells the angles.
    pub(super) fn new(
        value: f64,
        o: &Orbit,
        symmetric: bool,
        observe: &[usize],
        extremes: &[(f64, f64)],
        rotation: &[bool],
    ) -> Self {
        OrbitPoint {
            value: fin(value),
            period_s: fin(o.period),
            frequency_hz: fin(o.frequency()),
            stable: o.is_stable(),
            multipliers: o
                .multipliers
                .iter()
                .map(|m| Multiplier {
                    value: Complex::new(m.value.re, m.value.im),
                    trivial: m.trivial,
                })
                .collect(),
            max_abs_multiplier: fin(o.max_abs_multiplier()),
            n_unstable_multipliers: o.n_unstable(),
            trivial_multiplier_error: fin(o.trivial_multiplier_error()),
            symmetric,
            switchings_per_period: o.switchings(),
            newton_iterations: o.iterations,
            residual: fin(o.residual),
            dofs: observe
                .iter()
                .zip(extremes)
                .map(|(&l, &(lo, hi))| {
                    let r = rotation.get(l).copied().unwrap_or(l != 0);
                    OrbitDof {
                        dof: l,
                        max: Max::new(r, fin(hi)),
                        min: Min::new(r, fin(lo)),
                    }
                })
                .collect(),
            peak_acceleration_m_s2: None,
        }
    }
}

/// An orbit solved at a `report_at` value.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct ReportedOrbit {
    /// The orbit.
    #[serde(flatten)]
    pub orbit: OrbitPoint,
    /// The branch it lies on.
    pub branch: usize,
}

/// How a branch began.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum OriginResult {
    /// From the start orbit.
    Start,
    /// The doubled orbit born at a period doubling of branch `parent`.
    PeriodDoubling {
        /// The parent branch.
        parent: usize,
        /// The parameter value of the bifurcation (in the result's `unit`).
        value: Option<f64>,
    },
    /// The asymmetric orbit born at a symmetry-breaking pitchfork of branch `parent`.
    SymmetryBreaking {
        /// The parent branch.
        parent: usize,
        /// The parameter value (in the result's `unit`).
        value: Option<f64>,
    },
    /// The mirror image `R x` of branch `of`.
    Mirror {
        /// The mirrored branch.
        of: usize,
    },
}

impl OriginResult {
    /// The origin `o` with its values mapped by `from_lib` to the scenario's unit.
    pub(super) fn new(o: &BranchOrigin, from_lib: &dyn Fn(f64) -> f64) -> Self {
        match *o {
            BranchOrigin::Start => OriginResult::Start,
            BranchOrigin::PeriodDoubling { parent, value } => OriginResult::PeriodDoubling {
                parent,
                value: fin(from_lib(value)),
            },
            BranchOrigin::SymmetryBreaking { parent, value } => OriginResult::SymmetryBreaking {
                parent,
                value: fin(from_lib(value)),
            },
            BranchOrigin::Mirror { of } => OriginResult::Mirror { of },
        }
    }
}

/// Why a branch's walk ended (one per walk direction).
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[serde(tag = "reason", rename_all = "kebab-case")]
pub enum EndResult {
    /// It reached `from` or `to`.
    ParameterBound,
    /// It used its `max_points`.
    MaxPoints,
    /// It came back to its first point.
    ClosedLoop,
    /// No step converged.
    StepFailed {
        /// Why.
        detail: String,
    },
    /// The orbit family stops being smooth there (a grazing or sliding orbit).
    NonSmoothEnd {
        /// Why.
        detail: String,
    },
    /// Cancelled (never in a finished result).
    Cancelled,
}

impl EndResult {
    pub(super) fn new(e: &EndReason) -> Self {
        match e {
            EndReason::ParameterBound => EndResult::ParameterBound,
            EndReason::MaxPoints => EndResult::MaxPoints,
            EndReason::ClosedLoop => EndResult::ClosedLoop,
            EndReason::StepFailed(why) => EndResult::StepFailed {
                detail: why.clone(),
            },
            EndReason::NonSmooth(why) => EndResult::NonSmoothEnd {
                detail: why.clone(),
            },
            EndReason::Cancelled => EndResult::Cancelled,
        }
    }
}

/// One branch of orbits.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct OrbitBranch {
    /// The branch, from 0.
    pub id: usize,
    /// How it began.
    pub origin: OriginResult,
    /// Why its walks ended.
    pub ends: Vec<EndResult>,
    /// Its orbits.
    pub n_points: usize,
    /// The orbits, in the order of the walk.
    pub points: Vec<OrbitPoint>,
}

/// A bifurcation located on a branch.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct BifurcationPoint {
    /// `fold`, `period-doubling`, `neimark-sacker`, `symmetry-breaking`, `branch-point`,
    /// `grazing` or `branch-end`.
    pub kind: &'static str,
    /// The parameter value (in the result's `unit`).
    pub value: Option<f64>,
    /// The branch it is on.
    pub branch: usize,
    /// How far the located value may be off (in the result's `unit`).
    pub uncertainty: Option<f64>,
    /// The multiplier that crossed the unit circle (null: none, e.g. a fold or a branch end).
    pub multiplier: Option<Complex>,
    /// What was found.
    pub detail: String,
    /// The branch started there (null: none).
    pub started_branch: Option<usize>,
    /// The period of the orbit there \[s\].
    pub period_s: Option<f64>,
    /// Its frequency \[Hz\].
    pub frequency_hz: Option<f64>,
}
