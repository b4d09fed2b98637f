//! The `freeplay-allowable` analysis (issue 28, item 3; beyond the thesis): the largest gap of
//! one freeplay — its symmetric `δ`, or its total `δ_L + δ_R` at a given asymmetry — for which
//! no Floquet-stable LCO over a speed range exceeds the user's amplitude limit on a DOF (or
//! peak-acceleration limit at a point) and, optionally, no LCO can be triggered by a
//! disturbance of a given size.
//!
//! The branches come from an airspeed `lco-continuation` (the analysis' `continuation`, run
//! as a scenario of its own at each gap, its `from`–`to` the speed range and its `report_at`
//! the speeds of the exact solves) and are read through `studies::envelope`, the branch queries
//! the `map` uses too.
//!
//! - **Pure freeplay** (this freeplay alone, no friction, no preload, no band offset, no
//!   steady load): the system at `λ g` is the one at `g` with the state scaled by `λ`
//!   (docs/theory/periodic-orbits.md, homogeneity), so every LCO amplitude is `∝ g` and the
//!   onset does not depend on `g`. One continuation at the scenario's gap `g₀` gives the
//!   largest stable amplitude per unit gap `r = max A/g₀`, and the allowable gap is exactly
//!   `limit / r` (and `disturbance / (t/g₀)` for a trigger amplitude `t`).
//! - **Otherwise**: bisection on the gap inside the user's `gap_range`, one continuation per
//!   step; the result is the bracket `[passes, fails]`.
//!
//! The limit is the user's (`amplitude_limit_deg`/`_m`, or a peak acceleration at a point,
//! `acceleration_limit_m_s2` at `acceleration_at` (`super::acceleration`,
//! `studies::acceleration`; it scales with the gap as the amplitude does), with
//! `limit_source` naming where it comes from): the program holds no regulation's number.
//!
//! A bisection answers for the whole range; per `report_at` speed it reports what its own
//! steps say there (`speed_brackets`), not a bisection per speed. With a disturbance the
//! trigger is checked at `report_at` and at [`DISTURBANCE_SPEEDS`] more speeds of the range,
//! each solved exactly on the branches (the unstable LCO at the stable one's speed).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use studies::envelope::{max_stable_amplitude, BranchOrbit};

use super::context::{Ctx, Produced, Res};
use super::continuation::result::OrbitPoint;
use super::continuation::{ContinuationResult, ContinuationSpec};
use super::point::fin;
use super::{AnalysisOutput, AnalysisSpec, Earlier, Kind};
use crate::analysis::Analysis;
use crate::checker::Checker;
use crate::cost::Estimate;
use crate::problem::Problem;
use crate::progress::NoProgress;
use crate::spec::{Nonlinearity, ParameterSpec};

mod output;
mod result;

use output::{bisection_figure, csv, figures};
pub use result::{AllowableAtSpeed, AllowableResult, BisectionStep, SpeedBracket, StepAtSpeed};

/// Most bisection steps of a `freeplay-allowable`.
pub const MAX_BISECTIONS: usize = 60;

/// With a disturbance, the speeds of the trigger check besides `report_at`: the midpoints of
/// this many equal intervals of the speed range, each solved exactly on every branch like a
/// `report_at` speed (the trigger is the unstable LCO at the stable one's speed, which the
/// branch points, each at its own speed, do not give).
pub const DISTURBANCE_SPEEDS: usize = 100;

/// The speeds of the trigger check besides the user's `report_at` (see
/// [`DISTURBANCE_SPEEDS`]), within the continuation's budget of `report_at` values.
fn disturbance_grid(k: &ContinuationSpec) -> Vec<f64> {
    let (lo, hi) = (k.from.min(k.to), k.from.max(k.to));
    let room = super::continuation::MAX_REPORT_AT.saturating_sub(k.report_at.len());
    (0..DISTURBANCE_SPEEDS)
        .map(|i| lo + (hi - lo) * (i as f64 + 0.5) / DISTURBANCE_SPEEDS as f64)
        .filter(|v| !k.report_at.contains(v))
        .take(room)
        .collect()
}

/// `freeplay-allowable`: the largest gap of freeplay `nonlinearity` that meets the user's
/// acceptance criterion over the speed range of `continuation`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AllowableSpec {
    /// Index in `nonlinearities` of the freeplay whose gap is sized.
    pub nonlinearity: usize,
    /// `p_R = δ_R/(δ_L + δ_R)`: size the total gap `δ_L + δ_R` at this asymmetry (default:
    /// the symmetric gap `δ`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(range(min = 0, max = 1))]
    pub asymmetry_ratio: Option<f64>,
    /// The DOF whose LCO amplitude is limited (default: the freeplay's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(with = "Option<crate::forms::DofRef>")]
    pub dof: Option<usize>,
    /// Largest allowed LCO amplitude (half peak-to-peak) of `dof`, a rotation \[deg\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub amplitude_limit_deg: Option<f64>,
    /// The same on a length DOF \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub amplitude_limit_m: Option<f64>,
    /// Largest allowed peak acceleration \[m/s²\] of the point `acceleration_at` over the
    /// period of every stable LCO (instead of, or with, the amplitude limit).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub acceleration_limit_m_s2: Option<f64>,
    /// The point whose acceleration `acceleration_limit_m_s2` limits (one form per model:
    /// docs/scenario-reference.md, "The acceleration point").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub acceleration_at: Option<Box<super::acceleration::AccelerationPoint>>,
    /// Where the limit comes from (the user's company rule, a military or civil
    /// specification and its clause): reported with the result, never interpreted.
    pub limit_source: String,
    /// Optional: a disturbance of `dof` \[deg\] that must not be able to start an LCO (the
    /// trigger amplitude at every `report_at` speed must exceed it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub disturbance_deg: Option<f64>,
    /// The same on a length DOF \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub disturbance_m: Option<f64>,
    /// `[lo, hi]` of the gap for the bisection (the sized quantity, the freeplay DOF's unit);
    /// required unless the freeplay is pure (homogeneous).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gap_range: Option<[f64; 2]>,
    /// Relative width `(hi − lo)/hi` at which the bisection stops.
    #[serde(default = "default_tolerance")]
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub tolerance: f64,
    /// The airspeed `lco-continuation` run at each gap (without `kind` and `name`): `from`–`to`
    /// is the speed range, `report_at` the speeds of the exact solves.
    pub continuation: ContinuationSpec,
}

fn default_tolerance() -> f64 {
    1e-3
}

/// The `freeplay-allowable` kind.
pub(crate) struct FreeplayAllowable;

impl Kind for FreeplayAllowable {
    type Spec = AllowableSpec;
    type Output = AllowableResult;

    fn parse(prefix: &str, rest: Value) -> Result<AllowableSpec, Problem> {
        crate::fields::section(prefix, rest)
    }

    fn validate(c: &mut Checker, pre: &str, s: &AllowableSpec, nl: &[Nonlinearity], n: usize) {
        let p = |x: &str| format!("{pre}.{x}");
        let fp = match nl.get(s.nonlinearity) {
            Some(Nonlinearity::Freeplay(f)) => Some(f),
            _ => {
                c.fail(
                    p("nonlinearity"),
                    format!(
                        "value {} is not the index of a freeplay in nonlinearities (which has {} items)",
                        s.nonlinearity,
                        nl.len()
                    ),
                );
                None
            }
        };
        let dof = s.dof.or(fp.map(|f| f.dof));
        if let Some(d) = s.dof {
            c.dof(&p("dof"), d, n);
        }
        let lin = dof.is_some_and(|d| c.lin(d));
        let (want, other, unit) = if lin {
            ("amplitude_limit_m", "amplitude_limit_deg", "m")
        } else {
            ("amplitude_limit_deg", "amplitude_limit_m", "deg")
        };
        let (given, wrong) = if lin {
            (s.amplitude_limit_m, s.amplitude_limit_deg)
        } else {
            (s.amplitude_limit_deg, s.amplitude_limit_m)
        };
        if wrong.is_some() {
            c.fail(
                p(other),
                format!(
                    "the limited DOF is {}: give its limit as {want} [{unit}] only, not {other}",
                    if lin { "a length" } else { "an angle" }
                ),
            );
        }
        match (given, s.acceleration_limit_m_s2) {
            (Some(v), _) => {
                c.num(&p(want), v, |x| x > 0.0 && x <= 1e4, &format!("0 < limit <= 1e4 {unit}"));
            }
            (None, Some(_)) => {}
            (None, None) => c.fail(
                p(want),
                format!("missing: the largest allowed LCO amplitude of the limited DOF [{unit}], or acceleration_limit_m_s2 with acceleration_at, from your acceptance criterion"),
            ),
        }
        match (s.acceleration_limit_m_s2, &s.acceleration_at) {
            (Some(v), Some(pt)) => {
                c.num(
                    &p("acceleration_limit_m_s2"),
                    v,
                    |x| x > 0.0 && x <= 1e6,
                    "0 < limit <= 1e6 m/s^2",
                );
                super::acceleration::validate(c, &p("acceleration_at"), pt, n);
            }
            (Some(_), None) => c.fail(
                p("acceleration_at"),
                "missing: the point whose peak acceleration acceleration_limit_m_s2 limits (x_over_b on a typical section, span_station_m with chord_fraction on a strip-theory wing, or dof_weights)",
            ),
            (None, Some(_)) => c.fail(
                p("acceleration_limit_m_s2"),
                "missing: acceleration_at is given, so give the largest allowed peak acceleration there [m/s^2] (or leave acceleration_at out)",
            ),
            (None, None) => {}
        }
        if s.continuation.acceleration_at.is_some() {
            c.fail(
                p("continuation.acceleration_at"),
                "not allowed here: give the point as the analysis' own acceleration_at (with acceleration_limit_m_s2); the analysis sets it on its continuation",
            );
        }
        let (dw, dother) = if lin {
            ("disturbance_m", "disturbance_deg")
        } else {
            ("disturbance_deg", "disturbance_m")
        };
        let (dgiven, dwrong) = if lin {
            (s.disturbance_m, s.disturbance_deg)
        } else {
            (s.disturbance_deg, s.disturbance_m)
        };
        if dwrong.is_some() {
            c.fail(
                p(dother),
                format!("the limited DOF's disturbance is {dw} [{unit}]"),
            );
        }
        if let Some(v) = dgiven {
            c.num(
                &p(dw),
                v,
                |x| x > 0.0 && x <= 1e4,
                &format!("0 < disturbance <= 1e4 {unit}"),
            );
        }
        if s.limit_source.trim().is_empty() {
            c.fail(
                p("limit_source"),
                "is empty: name where the limit comes from (your company's rule, a military or civil specification and its clause)",
            );
        }
        if let Some(r) = s.asymmetry_ratio {
            c.num(
                &p("asymmetry_ratio"),
                r,
                |x| (0.0..=1.0).contains(&x),
                "0 <= p_R <= 1",
            );
        }
        if let Some([lo, hi]) = s.gap_range {
            if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo && hi <= 1e4) {
                c.fail(
                    p("gap_range"),
                    format!("[{lo}, {hi}]: allowed 0 < lo < hi <= 1e4 (the gap's unit)"),
                );
            }
        }
        c.num(
            &p("tolerance"),
            s.tolerance,
            |x| x > 0.0 && x < 1.0,
            "0 < tolerance < 1",
        );
        let cp = p("continuation");
        if s.continuation.parameter != ParameterSpec::Airspeed {
            c.fail(
                format!("{cp}.parameter"),
                "the continuation of a freeplay-allowable is in the airspeed: allowed \"airspeed\"",
            );
        }
        super::continuation::spec::validate_continuation(c, &cp, &s.continuation, nl, n);
    }

    /// One continuation (homogeneity), or one per bisection step: at most
    /// `2 + log2(1/tolerance)` plus the bracket's two ends.
    fn estimate(name: &str, s: &AllowableSpec, n: usize, n_modes: usize) -> Estimate {
        let inner =
            AnalysisSpec::LcoContinuation(s.continuation.clone()).estimate(name, n, n_modes);
        let runs = if s.gap_range.is_some() {
            2.0 + (1.0 / s.tolerance).log2().ceil().max(1.0)
        } else {
            1.0
        };
        Estimate {
            runs: (inner.runs as f64 * runs) as u64,
            count: inner.count * runs,
            work: inner.work * runs,
            seconds: inner.seconds * runs,
            what: format!("up to {runs} continuations × ({})", inner.what),
            over_threshold: inner.seconds * runs > crate::cost::WARN_SECONDS,
            ..inner
        }
    }

    fn run(
        ctx: &Ctx,
        a: &Analysis,
        s: &AllowableSpec,
        _: &Earlier,
    ) -> Res<Produced<AllowableResult>> {
        allowable(ctx, a, s)
    }

    /// An `acceleration_at` the built model cannot place (a span station beyond the wing).
    fn check(ctx: &Ctx, index: usize, s: &AllowableSpec) -> Vec<Problem> {
        super::acceleration::placement_problems(ctx.built, index, s.acceleration_at.as_deref())
    }
}

/// Why the freeplay is not pure (homogeneous in its gap), or `None` when it is.
fn not_homogeneous(ctx: &Ctx, s: &AllowableSpec) -> Option<String> {
    let mut why = Vec::new();
    for (i, n) in ctx.scenario.nonlinearities.iter().enumerate() {
        match n {
            Nonlinearity::Freeplay(f) if i == s.nonlinearity => {
                if f.band_offset_deg.or(f.band_offset_m).unwrap_or(0.0) != 0.0 {
                    why.push("its band offset".to_string());
                }
                if f.preload_nm_per_m.or(f.preload_n_per_m).unwrap_or(0.0) != 0.0 {
                    why.push("its preload".to_string());
                }
            }
            Nonlinearity::Freeplay(_) => {
                why.push(format!("a second freeplay (nonlinearities[{i}])"))
            }
            Nonlinearity::Friction(f) => {
                if f.torque_nm_per_m.or(f.force_n_per_m).unwrap_or(0.0) > 0.0 {
                    why.push(format!("friction (nonlinearities[{i}])"));
                }
            }
        }
    }
    if why.is_empty() && ctx.model().has_steady_loads() {
        why.push("a steady load (a preload or a steady angle of attack)".into());
    }
    (!why.is_empty()).then(|| why.join(", "))
}

/// The scenario with the sized freeplay at gap `g` (δ, or the total at the asymmetry) and the
/// continuation (with its envelope) as its only analysis.
fn gap_scenario(ctx: &Ctx, a: &Analysis, s: &AllowableSpec, g: f64) -> Res<crate::Scenario> {
    let mut sc = ctx.scenario.clone();
    let rot = ctx.rot(fp_dof(ctx, s)?);
    let Some(Nonlinearity::Freeplay(f)) = sc.nonlinearities.get_mut(s.nonlinearity) else {
        return Err(format!("nonlinearities[{}] is not a freeplay", s.nonlinearity).into());
    };
    let (sym, l, r) = match s.asymmetry_ratio {
        None => (Some(g), None, None),
        Some(p) => (None, Some((1.0 - p) * g), Some(p * g)),
    };
    if rot {
        (f.delta_deg, f.delta_left_deg, f.delta_right_deg) = (sym, l, r);
    } else {
        (f.delta_m, f.delta_left_m, f.delta_right_m) = (sym, l, r);
    }
    let mut k = s.continuation.clone();
    k.envelope = true;
    if s.acceleration_limit_m_s2.is_some() {
        k.acceleration_at = s.acceleration_at.clone();
    }
    if s.disturbance_deg.or(s.disturbance_m).is_some() {
        let grid = disturbance_grid(&k);
        k.report_at.extend(grid);
    }
    if let Some(d) = s.dof {
        if k.observe.first() != Some(&d) {
            k.observe.retain(|&x| x != d);
            k.observe.insert(0, d);
        }
    }
    sc.analyses = vec![Analysis {
        name: format!("{}-gap", a.name),
        spec: AnalysisSpec::LcoContinuation(k),
    }];
    Ok(sc)
}

fn fp_dof(ctx: &Ctx, s: &AllowableSpec) -> Res<usize> {
    match ctx.scenario.nonlinearities.get(s.nonlinearity) {
        Some(Nonlinearity::Freeplay(f)) => Ok(f.dof),
        _ => Err(format!("nonlinearities[{}] is not a freeplay", s.nonlinearity).into()),
    }
}

/// The scenario's own gap of the sized freeplay (δ, or δ_L + δ_R with an asymmetry).
fn own_gap(ctx: &Ctx, s: &AllowableSpec) -> Res<f64> {
    let rot = ctx.rot(fp_dof(ctx, s)?);
    let Some(Nonlinearity::Freeplay(f)) = ctx.scenario.nonlinearities.get(s.nonlinearity) else {
        return Err("not a freeplay".into());
    };
    let (sym, l, r) = if rot {
        (f.delta_deg, f.delta_left_deg, f.delta_right_deg)
    } else {
        (f.delta_m, f.delta_left_m, f.delta_right_m)
    };
    let total = sym
        .map(|d| 2.0 * d)
        .or_else(|| Some(l? + r?))
        .unwrap_or(0.0);
    Ok(match s.asymmetry_ratio {
        None => total / 2.0,
        Some(_) => total,
    })
}

/// The continuation at gap `g`, run as a scenario of its own (validated, built and run as the
/// map runs a case): its result, or why it failed.
fn continuation_at(
    ctx: &Ctx,
    a: &Analysis,
    s: &AllowableSpec,
    g: f64,
) -> Res<Result<ContinuationResult, String>> {
    let sc = gap_scenario(ctx, a, s, g)?;
    let b = match crate::build::build(&sc) {
        Ok(b) => b,
        Err(p) => return Ok(Err(format!("the model at gap {g}: {p}"))),
    };
    let sub = Ctx {
        validate: ctx.validate,
        map_case: ctx.map_case,
        ..Ctx::plain(&b, &sc, &NoProgress)
    };
    let (mut results, _) = crate::analysis::run_all(&sub);
    let r = results.pop().ok_or("the continuation gave no result")?;
    Ok(match r.result {
        Some(AnalysisOutput::LcoContinuation(c)) => Ok(c),
        _ => Err(r
            .error
            .map_or_else(|| "failed".to_string(), |e| e.to_string())),
    })
}

/// The branches of a continuation result as `studies::envelope` orbits of its first observed
/// DOF (amplitude: half the peak-to-peak, the DOF's unit).
pub(crate) fn branch_orbits(r: &ContinuationResult) -> Vec<Vec<BranchOrbit>> {
    r.branches
        .iter()
        .map(|b| {
            b.points
                .iter()
                .filter_map(|p| {
                    let d = p.dofs.first()?;
                    Some(BranchOrbit {
                        speed: p.value?,
                        amplitude: 0.5 * ((*d.max.value())? - (*d.min.value())?),
                        stable: p.stable,
                    })
                })
                .collect()
        })
        .collect()
}

/// Half the peak-to-peak of an orbit's first observed DOF (its unit).
fn amplitude(p: &OrbitPoint) -> Option<f64> {
    let d = p.dofs.first()?;
    Some(0.5 * ((*d.max.value())? - (*d.min.value())?))
}

/// The orbit's peak acceleration at `acceleration_at` \[m/s²\].
fn acceleration(p: &OrbitPoint) -> Option<f64> {
    p.peak_acceleration_m_s2
}

/// Every orbit of a continuation — its branches' points, then its `report_at` solves — as
/// `studies::envelope` orbits whose "amplitude" is `q` of the orbit.
fn orbits_of(r: &ContinuationResult, q: fn(&OrbitPoint) -> Option<f64>) -> Vec<Vec<BranchOrbit>> {
    let of = |pts: &mut dyn Iterator<Item = &OrbitPoint>| -> Vec<BranchOrbit> {
        pts.filter_map(|p| {
            Some(BranchOrbit {
                speed: p.value?,
                amplitude: q(p)?,
                stable: p.stable,
            })
        })
        .collect()
    };
    let mut b: Vec<Vec<BranchOrbit>> = r
        .branches
        .iter()
        .map(|b| of(&mut b.points.iter()))
        .collect();
    b.push(of(&mut r.reported.iter().map(|p| &p.orbit)));
    b
}

/// The largest stable amplitude of a continuation over the branches and its `report_at`
/// orbits, with its speed.
fn worst(r: &ContinuationResult, lo: f64, hi: f64) -> Option<BranchOrbit> {
    max_stable_amplitude(&orbits_of(r, amplitude), lo, hi)
}

/// The largest stable peak acceleration of a continuation over the branches and its
/// `report_at` orbits, with its speed (`amplitude` holds the acceleration).
fn worst_acceleration(r: &ContinuationResult, lo: f64, hi: f64) -> Option<BranchOrbit> {
    max_stable_amplitude(&orbits_of(r, acceleration), lo, hi)
}

/// The largest peak acceleration of the stable `report_at` orbits at speed `v`.
fn acceleration_at_speed(r: &ContinuationResult, v: Option<f64>) -> Option<f64> {
    r.reported
        .iter()
        .filter(|p| p.orbit.stable && p.orbit.value == v)
        .filter_map(|p| p.orbit.peak_acceleration_m_s2)
        .reduce(f64::max)
}

/// The user's acceptance criterion.
#[derive(Debug, Clone, Copy)]
struct Criterion {
    /// Amplitude limit of the limited DOF (its unit).
    amplitude: Option<f64>,
    /// Peak-acceleration limit \[m/s²\].
    acceleration: Option<f64>,
    /// A disturbance of the limited DOF that must not trigger an LCO.
    disturbance: Option<f64>,
}

/// What a continuation at one gap says of the criterion.
struct Verdict {
    pass: bool,
    amplitude: Option<BranchOrbit>,
    acceleration: Option<BranchOrbit>,
    note: String,
    /// The amplitude limit alone passes (for `limited_by`).
    amplitude_ok: bool,
    /// The disturbance fails it somewhere (for `limited_by`).
    triggered: bool,
    speeds: Vec<StepAtSpeed>,
}

/// Whether a continuation at gap `g` meets the criterion, over the range and at each
/// `report_at` speed.
fn judge(r: &ContinuationResult, k: Criterion, lo: f64, hi: f64, n_user: usize) -> Verdict {
    let w = worst(r, lo, hi);
    let wa = k.acceleration.and_then(|_| worst_acceleration(r, lo, hi));
    let mut notes = Vec::new();
    let amplitude_ok = match k.amplitude {
        Some(l) => w.is_none_or(|w| w.amplitude <= l),
        None => true,
    };
    let mut pass = amplitude_ok;
    if let (Some(l), Some(a)) = (k.acceleration, wa) {
        if a.amplitude > l {
            pass = false;
            notes.push(format!(
                "peak acceleration {} m/s^2 above the limit {l} m/s^2 at {} m/s",
                a.amplitude, a.speed
            ));
        }
    }
    let mut speeds = Vec::new();
    // The check speeds between the report_at ones that the disturbance fails: counted.
    let mut grid_fails: Vec<f64> = Vec::new();
    let mut triggered = false;
    if let Some(e) = &r.envelope {
        for (i, x) in e.speeds.iter().enumerate() {
            let v = x.speed_m_s.unwrap_or(f64::NAN);
            let mut here = true;
            if let Some(d) = k.disturbance {
                let why = match (x.trigger, x.trigger_amplitude) {
                    ("any-disturbance", _) => {
                        Some(format!("any disturbance starts the LCO at {v} m/s"))
                    }
                    (_, Some(t)) if t <= d => Some(format!(
                        "a {d} disturbance triggers the LCO at {v} m/s (trigger {t})"
                    )),
                    _ => None,
                };
                if let Some(why) = why {
                    pass = false;
                    here = false;
                    triggered = true;
                    if i < n_user {
                        notes.push(why);
                    } else {
                        grid_fails.push(v);
                    }
                }
            }
            if i >= n_user {
                continue;
            }
            let acc = k
                .acceleration
                .and_then(|_| acceleration_at_speed(r, x.speed_m_s));
            if let (Some(l), Some(a)) = (k.amplitude, x.stable_amplitude) {
                here &= a <= l;
            }
            if let (Some(l), Some(a)) = (k.acceleration, acc) {
                here &= a <= l;
            }
            speeds.push(StepAtSpeed {
                speed_m_s: x.speed_m_s,
                stable_amplitude: x.stable_amplitude,
                peak_acceleration_m_s2: acc.and_then(fin),
                trigger: x.trigger.to_string(),
                passes: here,
            });
        }
    }
    if let (Some(first), Some(last)) = (grid_fails.first(), grid_fails.last()) {
        notes.push(format!(
            "the disturbance starts (triggers) the LCO at {} of the {DISTURBANCE_SPEEDS} check speeds between, {first}–{last} m/s",
            grid_fails.len()
        ));
    }
    Verdict {
        pass,
        amplitude: w,
        acceleration: wa,
        note: notes.join("; "),
        amplitude_ok,
        triggered,
        speeds,
    }
}

/// Per `report_at` speed, the bracket the bisection's steps give there (see [`SpeedBracket`]).
fn speed_brackets(steps: &[BisectionStep]) -> Vec<SpeedBracket> {
    let n = steps.iter().map(|s| s.speeds.len()).max().unwrap_or(0);
    (0..n)
        .map(|i| {
            let mut at: Vec<(f64, bool)> = steps
                .iter()
                .filter_map(|s| Some((s.gap?, s.speeds.get(i)?.passes)))
                .collect();
            at.sort_by(|a, b| a.0.total_cmp(&b.0));
            let fails_from = at.iter().find(|x| !x.1).map(|x| x.0);
            let passes_up_to = at.iter().take_while(|x| x.1).last().map(|x| x.0);
            let ordered = fails_from.is_none_or(|f| at.iter().all(|x| !x.1 || x.0 < f));
            SpeedBracket {
                speed_m_s: steps
                    .iter()
                    .find_map(|s| s.speeds.get(i).and_then(|x| x.speed_m_s)),
                passes_up_to,
                fails_from,
                ordered,
            }
        })
        .collect()
}

fn allowable(ctx: &Ctx, a: &Analysis, s: &AllowableSpec) -> Res<Produced<AllowableResult>> {
    let fdof = fp_dof(ctx, s)?;
    let dof = s.dof.unwrap_or(fdof);
    let gap_unit = ctx.unit(fdof);
    let limit = s.amplitude_limit_deg.or(s.amplitude_limit_m);
    let alimit = s.acceleration_limit_m_s2;
    if limit.is_none() && alimit.is_none() {
        return Err("no amplitude or acceleration limit".into());
    }
    let disturbance = s.disturbance_deg.or(s.disturbance_m);
    let crit = Criterion {
        amplitude: limit,
        acceleration: alimit,
        disturbance,
    };
    let k = &s.continuation;
    let (lo, hi) = (k.from.min(k.to), k.from.max(k.to));
    // The user's report_at speeds come first in the envelope; the disturbance's check speeds
    // follow them.
    let n_user = k.report_at.len();
    let mut warnings = Vec::new();
    let mut files = Vec::new();
    let base = |method, note: String| AllowableResult {
        method,
        method_note: note,
        sized: if s.asymmetry_ratio.is_some() {
            "total"
        } else {
            "delta"
        },
        gap_unit,
        asymmetry_ratio: s.asymmetry_ratio,
        dof,
        amplitude_limit: limit.and_then(fin),
        limit_source: s.limit_source.clone(),
        disturbance: disturbance.and_then(fin),
        speed_range_m_s: [fin(lo), fin(hi)],
        allowable_gap: None,
        bracket: None,
        limited_by: "none",
        max_amplitude_per_gap: None,
        max_amplitude_speed_m_s: None,
        speeds: Vec::new(),
        steps: Vec::new(),
        acceleration_limit_m_s2: alimit.and_then(fin),
        acceleration_at: alimit.and(s.acceleration_at.as_deref().cloned()),
        max_acceleration_per_gap: None,
        max_acceleration_speed_m_s: None,
        speed_brackets: Vec::new(),
    };
    let result = match not_homogeneous(ctx, s) {
        None => {
            let g0 = own_gap(ctx, s)?;
            if g0 <= 0.0 {
                return Err(format!(
                    "nonlinearities[{}]: the freeplay's gap is 0; homogeneity scales the scenario's own gap, so give it a gap > 0",
                    s.nonlinearity
                ).into());
            }
            ctx.progress.start(&a.name, 1);
            let r = continuation_at(ctx, a, s, g0)?.map_err(|e| {
                format!("the continuation at the scenario's gap {g0} {gap_unit}: {e}")
            })?;
            ctx.progress.inc(1);
            let mut out = base(
                "homogeneity",
                "pure freeplay (one freeplay, no friction, no preload, no band offset, no steady load): every LCO amplitude is proportional to the gap and the onset does not depend on it, so one continuation at the scenario's gap gives the allowable gap exactly, limit / max(amplitude / gap)".into(),
            );
            let w = worst(&r, lo, hi);
            let ratio = w.map(|w| w.amplitude / g0);
            out.max_amplitude_per_gap = ratio.and_then(fin);
            out.max_amplitude_speed_m_s = w.and_then(|w| fin(w.speed));
            let by_amp = limit.and_then(|l| ratio.filter(|&x| x > 0.0).map(|x| l / x));
            // The peak acceleration is homogeneous in the gap too: the whole orbit scales.
            let wa = alimit.and_then(|_| worst_acceleration(&r, lo, hi));
            let ratio_a = wa.map(|w| w.amplitude / g0);
            if alimit.is_some() {
                out.max_acceleration_per_gap = ratio_a.and_then(fin);
                out.max_acceleration_speed_m_s = wa.and_then(|w| fin(w.speed));
            }
            let by_acc = alimit.and_then(|l| ratio_a.filter(|&x| x > 0.0).map(|x| l / x));
            let mut by_trig: Option<f64> = None;
            // Check speeds between the report_at ones where the trigger is not known.
            let mut unchecked = 0;
            if let Some(e) = &r.envelope {
                for (i, x) in e.speeds.iter().enumerate() {
                    let amp = x.stable_amplitude.map(|v| v / g0);
                    let trig = x.trigger_amplitude.map(|v| v / g0);
                    let at_trig = match (disturbance, x.trigger) {
                        (Some(_), "any-disturbance") => Some(0.0),
                        (Some(d), _) => trig.filter(|&t| t > 0.0).map(|t| d / t),
                        _ => None,
                    };
                    if let Some(t) = at_trig {
                        by_trig = Some(by_trig.map_or(t, |b: f64| b.min(t)));
                    }
                    let unknown = matches!(x.trigger, "not-found" | "unknown");
                    if i >= n_user {
                        unchecked += usize::from(disturbance.is_some() && unknown);
                        continue;
                    }
                    if disturbance.is_some() && unknown {
                        warnings.push(format!(
                            "at {} m/s the trigger is {}: the disturbance criterion could not be checked there",
                            x.speed_m_s.unwrap_or(f64::NAN),
                            x.trigger
                        ));
                    }
                    let acc = alimit
                        .and_then(|_| acceleration_at_speed(&r, x.speed_m_s))
                        .map(|v| v / g0);
                    out.speeds.push(AllowableAtSpeed {
                        speed_m_s: x.speed_m_s,
                        amplitude_per_gap: amp.and_then(fin),
                        trigger: x.trigger.to_string(),
                        trigger_per_gap: trig.and_then(fin),
                        allowable_by_amplitude: limit
                            .and_then(|l| amp.filter(|&v| v > 0.0).map(|v| l / v))
                            .and_then(fin),
                        allowable_by_trigger: at_trig.and_then(fin),
                        acceleration_per_gap: acc.and_then(fin),
                        allowable_by_acceleration: alimit
                            .and_then(|l| acc.filter(|&v| v > 0.0).map(|v| l / v))
                            .and_then(fin),
                    });
                }
            }
            if unchecked > 0 {
                warnings.push(format!(
                    "at {unchecked} of the {DISTURBANCE_SPEEDS} check speeds between the report_at speeds the trigger is not-found or unknown: the disturbance criterion could not be checked there"
                ));
            }
            // The smallest of the criteria's gaps (the first named on a tie).
            let (gap, by) = [
                ("amplitude", by_amp),
                ("acceleration", by_acc),
                ("trigger", by_trig),
            ]
            .into_iter()
            .fold((None, "none"), |(g, by), (name, x)| match (g, x) {
                (None, Some(x)) => (Some(x), name),
                (Some(g), Some(x)) if x < g => (Some(x), name),
                _ => (g, by),
            });
            if gap.is_none() {
                warnings.push(format!(
                    "no stable LCO between {lo} and {hi} m/s on the branches found: no gap is limited by them (other LCOs may exist off these branches)"
                ));
            }
            out.allowable_gap = gap.and_then(fin);
            out.limited_by = by;
            figures(ctx, a, s, &r, g0, crit, &out, &mut warnings, &mut files);
            out
        }
        Some(why) => {
            let Some([mut g_pass, mut g_fail]) = s.gap_range else {
                return Err(format!(
                    "gap_range: missing: the freeplay is not pure ({why}), so the allowable gap is bisected and needs a bracket [lo, hi] of the gap [{gap_unit}]"
                ).into());
            };
            let mut out = base(
                "bisection",
                format!("not a pure freeplay ({why}): the amplitude is not proportional to the gap, so the gap is bisected with a continuation at each step; the answer is the bracket"),
            );
            let steps_max = 2
                + ((g_fail - g_pass) / (s.tolerance * g_fail))
                    .log2()
                    .ceil()
                    .clamp(1.0, MAX_BISECTIONS as f64) as usize;
            ctx.progress.start(&a.name, steps_max as u64);
            // Per step: whether the amplitude limit alone passed, whether a disturbance failed.
            let mut amp_ok: Vec<bool> = Vec::new();
            let mut triggered = false;
            let mut step = |g: f64, out: &mut AllowableResult| -> Res<bool> {
                let v = match continuation_at(ctx, a, s, g)? {
                    Ok(r) => judge(&r, crit, lo, hi, n_user),
                    Err(e) => Verdict {
                        pass: true,
                        amplitude: None,
                        acceleration: None,
                        note: format!("no LCO branch found (the continuation failed: {e}); counted as passing"),
                        amplitude_ok: true,
                        triggered: false,
                        speeds: Vec::new(),
                    },
                };
                ctx.progress.inc(1);
                amp_ok.push(v.amplitude_ok);
                triggered |= v.triggered;
                out.steps.push(BisectionStep {
                    gap: fin(g),
                    max_amplitude: v.amplitude.and_then(|w| fin(w.amplitude)),
                    at_speed_m_s: v.amplitude.and_then(|w| fin(w.speed)),
                    passes: v.pass,
                    note: v.note,
                    max_acceleration_m_s2: v.acceleration.and_then(|w| fin(w.amplitude)),
                    acceleration_speed_m_s: v.acceleration.and_then(|w| fin(w.speed)),
                    speeds: v.speeds,
                });
                Ok(v.pass)
            };
            let lo_ok = step(g_pass, &mut out)?;
            let hi_ok = step(g_fail, &mut out)?;
            if !lo_ok {
                warnings.push(format!("the gap_range's lower end {g_pass} {gap_unit} already fails: the allowable gap is below it"));
                out.bracket = Some([None, fin(g_pass)]);
            } else if hi_ok {
                warnings.push(format!("the gap_range's upper end {g_fail} {gap_unit} still passes: the allowable gap is at least that"));
                out.allowable_gap = fin(g_fail);
                out.bracket = Some([fin(g_fail), None]);
            } else {
                while g_fail - g_pass > s.tolerance * g_fail && out.steps.len() < MAX_BISECTIONS + 2
                {
                    let mid = 0.5 * (g_pass + g_fail);
                    if step(mid, &mut out)? {
                        g_pass = mid;
                    } else {
                        g_fail = mid;
                    }
                }
                out.allowable_gap = fin(g_pass);
                out.bracket = Some([fin(g_pass), fin(g_fail)]);
                let failing_end = out
                    .steps
                    .iter()
                    .position(|x| x.gap == fin(g_fail))
                    .unwrap_or(0);
                out.limited_by = if triggered {
                    "trigger"
                } else if amp_ok.get(failing_end) == Some(&true) {
                    "acceleration"
                } else {
                    "amplitude"
                };
            }
            out.speed_brackets = speed_brackets(&out.steps);
            bisection_figure(ctx, a, s, crit, &out, &mut warnings, &mut files);
            if out
                .steps
                .iter()
                .any(|x| x.note.contains("counted as passing"))
            {
                warnings.push("at some gaps the continuation found no LCO branch (its time-run start did not settle on an LCO) and the gap was counted as passing; other starts could find LCOs there (see steps)".into());
            }
            out
        }
    };
    files.insert(
        0,
        (
            format!("{}.allowable.csv", a.name),
            csv(&result).into_bytes(),
        ),
    );
    Ok(Produced {
        result,
        warnings,
        files,
    })
}
