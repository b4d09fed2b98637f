//! The `lco-continuation` analysis: LCO branches by shooting with the exact monodromy, their
//! Floquet multipliers, pseudo-arclength continuation in one parameter, bifurcations and
//! branch switching (beyond the thesis: the branches behind the time-domain sweeps of §3.3 and
//! the describing-function branches of §4.1.2; `orbits`, `studies::continuation`).
//!
//! The first branch starts from a time run that settled on an LCO (Eq. 15's detector) or from
//! a describing-function root (Eq. 16, ELT), which also reaches unstable LCOs. Every branch is
//! also solved exactly at each `report_at` value (`orbits::solve_on_branch`).
//!
//! The module's parts: the scenario file's part and its validation ([`spec`]: `from`, `to`,
//! the start, the budgets), the result types ([`result`]), and the run (`run`: tables,
//! figure, overlays); here the kind itself, the start and the exploration.

use std::sync::atomic::{AtomicU64, Ordering};

use orbits::{explore_with, ContinuationSettings, Exploration, Monitor, ShootingSettings, Start};
use serde_json::Value;
use studies::continuation::{
    solve_describing_function_start, solve_start, start_from_time_run, AeroFamily, SolvedStart,
};
use studies::sweep::Parameter;

use super::context::{err, sweep_err, Ctx, Produced, Res};
use super::error::AnalysisError;
use super::{AnalysisSpec, Earlier, Kind};
use crate::analysis::Analysis;
use crate::checker::Checker;
use crate::cost::{Estimate, Operation};
use crate::problem::Problem;
use crate::spec::{Nonlinearity, ParameterSpec};

pub mod result;
mod run;
pub mod spec;

pub use result::{ContinuationResult, StartResult};
use spec::validate_continuation;
pub use spec::{
    ContinuationSpec, ContinuationStart, DfStart, DEFAULT_START_DT, DEFAULT_T_SETTLE,
    MAX_CONTINUATION_POINTS, MAX_REPORT_AT,
};

/// The `lco-continuation` kind.
pub(crate) struct LcoContinuation;

impl Kind for LcoContinuation {
    type Spec = ContinuationSpec;
    type Output = ContinuationResult;
    /// It overlays the results of the scenario's sweeps and describing-function branches.
    const RUNS_LAST: bool = true;

    fn parse(prefix: &str, rest: Value) -> Result<ContinuationSpec, Problem> {
        crate::fields::section(prefix, rest)
    }

    fn validate(c: &mut Checker, pre: &str, k: &ContinuationSpec, nl: &[Nonlinearity], n: usize) {
        validate_continuation(c, pre, k, nl, n)
    }

    /// The start's time run (at most t_settle_s), then every orbit of every branch: an upper
    /// end, each branch using its max_points (both walk directions together) and, with branch
    /// switching, max_branches branches; report_at solves once on every branch. A branch that
    /// reaches the parameter bounds sooner costs less.
    fn estimate(name: &str, k: &ContinuationSpec, n: usize, _: usize) -> Estimate {
        use crate::cost::{orbit_seconds, DF_START_SEGMENTS, SECONDS_PER_STEP_N2, WARN_SECONDS};
        let settle = match &k.start.describing_function {
            Some(_) => 0,
            None => crate::cost::steps(
                k.start.t_settle_s.unwrap_or(DEFAULT_T_SETTLE),
                k.start.dt_s.unwrap_or(DEFAULT_START_DT),
            ),
        };
        let m = match &k.start.describing_function {
            Some(_) => DF_START_SEGMENTS,
            None => k.segments.unwrap_or(1),
        };
        let branches = if k.branch_switching {
            k.max_branches as u64
        } else {
            1
        };
        let orbits = branches * (k.max_points + k.report_at.len()) as u64;
        let nf = n as f64;
        let seconds =
            settle as f64 * nf * nf * SECONDS_PER_STEP_N2 + orbits as f64 * orbit_seconds(n, m);
        let what = format!(
            "a {settle}-step time run and up to {orbits} orbits ({branches} branch{} × ({} points + {} report_at)) of {m} shooting segment{}",
            if branches == 1 { "" } else { "es" },
            k.max_points,
            k.report_at.len(),
            if m == 1 { "" } else { "s" },
        );
        // In step units of SECONDS_PER_STEP_N2 × n², so that `work` and `count` keep their
        // meaning for a time-domain operation.
        let count = seconds / (nf * nf * SECONDS_PER_STEP_N2);
        Estimate {
            name: name.to_string(),
            kind: "",
            operation: Operation::TimeStep,
            runs: 1 + orbits,
            points_per_run: (seconds / orbits.max(1) as f64 / (nf * nf * SECONDS_PER_STEP_N2))
                .round() as u64,
            count,
            state_size: n,
            work: count * nf * nf,
            seconds,
            what,
            over_threshold: seconds > WARN_SECONDS,
        }
    }

    fn run(
        ctx: &Ctx,
        a: &Analysis,
        k: &ContinuationSpec,
        earlier: &Earlier,
    ) -> Res<Produced<ContinuationResult>> {
        run::continuation(ctx, a, k, earlier)
    }

    /// An `acceleration_at` the built model cannot place (a span station beyond the wing).
    fn check(ctx: &Ctx, index: usize, k: &ContinuationSpec) -> Vec<Problem> {
        super::acceleration::placement_problems(ctx.built, index, k.acceleration_at.as_deref())
    }
}

/// The family (the case at the start's airspeed, the library parameter), the map from the
/// scenario's unit of the parameter to the library's and back, and the parameter's unit.
struct Setup {
    family: AeroFamily,
    to_lib: super::bifurcation::Conversion,
    from_lib: super::bifurcation::Conversion,
    unit: &'static str,
    observe: Vec<usize>,
    /// Per physical DOF: an angle?
    rotation: Vec<bool>,
    /// The acceleration point's displacement per unit of each physical DOF
    /// (`acceleration_at`), when asked for.
    accel: Option<Vec<f64>>,
}

fn setup(ctx: &Ctx, k: &ContinuationSpec) -> Res<Setup> {
    let observe = ctx.observe(&k.observe);
    let view = k.parameter_view();
    let (parameter, to_lib, unit) = super::bifurcation::parameter(ctx, &view)?;
    // Only a freeplay size on a rotation changes unit (deg → rad).
    let from_lib: super::bifurcation::Conversion = match parameter {
        Parameter::FreeplaySize { .. } if unit == "deg" => Box::new(f64::to_degrees),
        _ => Box::new(|v| v),
    };
    let family = AeroFamily {
        case: ctx.case(k.start_speed(), observe.clone()),
        parameter,
    };
    let accel = match &k.acceleration_at {
        Some(pt) => Some(
            super::acceleration::weights(ctx.built, "acceleration_at", pt)
                .map_err(|p| format!("{}: {}", p.path, p.message))?,
        ),
        None => None,
    };
    Ok(Setup {
        accel,
        rotation: ctx.built.rotation.clone(),
        family,
        to_lib,
        from_lib,
        unit,
        observe,
    })
}

/// What the start gave: the library start and, for a describing-function start, its root.
/// A describing-function start is solved here (its attempts, `studies::continuation::
/// solve_describing_function_start`); a time-run start is the time run's end state and period,
/// solved by [`solve`].
fn start(ctx: &Ctx, k: &ContinuationSpec, s: &Setup) -> Res<(Start, Option<StartSolve>)> {
    let p0 = (s.to_lib)(k.start_value());
    match &k.start.describing_function {
        Some(df) => {
            solve_describing_function_start(&s.family, p0, df.speed_m_s, df.branch, &shooting(k)?)
                .map(|(solved, root)| {
                    let guess = Start {
                        period: solved.guess_period,
                        ..solved.start.clone()
                    };
                    (guess, Some((solved, Some(root))))
                })
                .map_err(|e| sweep_err(e).during("the describing-function start"))
        }
        None => {
            let x0 = ctx.x0(&k.start.initial_conditions, s.observe[0])?;
            start_from_time_run(
                &s.family,
                p0,
                &x0,
                k.start.t_settle_s.unwrap_or(DEFAULT_T_SETTLE),
                k.start.dt_s.unwrap_or(DEFAULT_START_DT),
            )
            .map(|st| (st, None))
            .map_err(err)
        }
    }
}

/// A solved start and, for a describing-function start, its root.
type StartSolve = (SolvedStart, Option<freqdomain::SpeedRoot>);

/// The start orbit at the start value: minimal period, off every switching surface, and what
/// each attempt gave (`studies::continuation::solve_start`).
fn solve(ctx: &Ctx, k: &ContinuationSpec, s: &Setup) -> Res<(Start, StartSolve)> {
    let (st, solved) = start(ctx, k, s)?;
    let solved = match solved {
        Some(done) => done,
        None => (
            solve_start(&s.family, &st, &shooting(k)?)
                .map_err(|e| sweep_err(e).during(format!("the start orbit at {}", at(k))))?,
            None,
        ),
    };
    Ok((st, solved))
}

/// The time-run starts of every `lco-continuation` that cannot begin (a time run that does not
/// settle on an LCO within `start.t_settle_s`): one problem each at `start.t_settle_s`, so that
/// `check` and `run` refuse them before anything runs (exit 2). The time run is the analysis'
/// own first step and cheap (tens of milliseconds for A1). Describing-function starts are not
/// built here (their ELT roots cost hundreds of eigen-decompositions): a root index beyond the
/// roots at that speed fails the analysis when it runs, naming `start.describing_function.branch`.
pub fn start_problems(
    scenario: &crate::Scenario,
    built: &crate::Built,
) -> Vec<crate::problem::Problem> {
    let ctx = Ctx::plain(built, scenario, &crate::progress::NoProgress);
    let mut out = Vec::new();
    for (i, a) in scenario.analyses.iter().enumerate() {
        let AnalysisSpec::LcoContinuation(k) = &a.spec else {
            continue;
        };
        if k.start.describing_function.is_some() {
            continue;
        }
        let pre = format!("analyses[{i}].start");
        let r = setup(&ctx, k).and_then(|s| start(&ctx, k, &s));
        let Err(e) = r else { continue };
        let problem = match &e {
            AnalysisError::Study(studies::sweep::SweepError::NoLcoStart { stop, .. }) => {
                let how = match stop {
                    henon::StopReason::EndTime => "it ran to the end without the LCO detector (Eq. 15, 1e-10 rad) firing: still settling, decaying to rest, or not periodic".to_string(),
                    henon::StopReason::Diverged { .. } => "it diverged (a state beyond 1e6)".to_string(),
                    henon::StopReason::TooManyEvents { .. } => "it chattered at a switching surface".to_string(),
                    henon::StopReason::Lco(_) => e.to_string(),
                };
                crate::problem::Problem::new(
                    format!("{pre}.t_settle_s"),
                    format!(
                        "value {} s: the time run from start.initial_conditions at {} did not settle on an LCO ({how}); allowed a t_settle_s long enough for the run to settle, or other initial_conditions, or a describing_function start",
                        k.start.t_settle_s.unwrap_or(DEFAULT_T_SETTLE),
                        at(k)
                    ),
                )
            }
            _ => crate::problem::Problem::new(
                pre,
                format!("the time-run start cannot be built: {e}"),
            ),
        };
        out.push(problem.caused_by(e));
    }
    out
}

/// `V = 30 m/s`, or `freeplay-size = 0.5 deg at V = 30 m/s`.
fn at(k: &ContinuationSpec) -> String {
    match k.parameter {
        ParameterSpec::Airspeed => format!("V = {} m/s", k.start_speed()),
        _ => format!(
            "{} = {} at V = {} m/s",
            parameter_name(k),
            k.start_value(),
            k.start_speed()
        ),
    }
}

fn parameter_name(k: &ContinuationSpec) -> String {
    serde_json::to_value(k.parameter)
        .ok()
        .and_then(|v| v.as_str().map(String::from))
        .unwrap_or_default()
}

/// The continuation's points as progress steps: one `inc` per point added to a branch, and
/// `inc(0)` before every step and every probe of a bifurcation location (a front end that cancels by unwinding
/// from its progress hook, as the Python module does, stops the walk there), counted so that
/// the bar can be completed when the exploration used less than its budget.
struct Points<'a> {
    progress: &'a dyn crate::progress::Progress,
    done: AtomicU64,
}

impl Monitor for Points<'_> {
    fn point(&self, _value: f64) {
        self.done.fetch_add(1, Ordering::Relaxed);
        self.progress.inc(1);
    }
    /// A zero step before every step and probe: where a front end that cancels by unwinding
    /// from its progress hook stops the walk (within a step, not at its end).
    fn cancelled(&self) -> bool {
        self.progress.inc(0);
        false
    }
}

/// The progress steps of the exploration: every point of every branch that can be walked
/// (`max_points` per branch; the start branch, and with branch switching up to
/// `max_branches − 1` more).
fn point_budget(k: &ContinuationSpec) -> u64 {
    let branches = if k.branch_switching {
        k.max_branches
    } else {
        1
    };
    (k.max_points * branches) as u64
}

/// The library call behind the analysis: the start, then [`orbits::explore`] between `from`
/// and `to` (values in the library's unit), each point a progress step of `ctx.progress`.
/// Public to the crate's tests through [`exploration`].
fn run_exploration(
    ctx: &Ctx,
    k: &ContinuationSpec,
    s: &Setup,
) -> Res<(Start, StartSolve, Exploration)> {
    let (st, solved) = solve(ctx, k, s)?;
    let settings = settings(k, s)?.with_parallel(!ctx.map_case);
    let points = Points {
        progress: ctx.progress,
        done: AtomicU64::new(0),
    };
    let ex = explore_with(&s.family, &solved.0.start, &settings, &points)
        .map_err(|e| err(e).during(format!("continuation from the start at {}", at(k))))?;
    // The budget not used (branches that ended early) is done too.
    let used = points.done.load(Ordering::Relaxed);
    ctx.progress.inc(point_budget(k).saturating_sub(used));
    Ok((st, solved, ex))
}

fn shooting(k: &ContinuationSpec) -> Res<ShootingSettings> {
    ShootingSettings::default()
        .with_segments(k.segments.unwrap_or(1))
        .map_err(err)
}

fn settings(k: &ContinuationSpec, s: &Setup) -> Res<ContinuationSettings> {
    Ok(
        ContinuationSettings::new((s.to_lib)(k.from), (s.to_lib)(k.to), k.max_points)
            .map_err(err)?
            .with_shooting(shooting(k)?)
            .with_max_branches(k.max_branches)
            .map_err(err)?
            .with_branch_switching(k.branch_switching),
    )
}

/// The exploration an `lco-continuation` analysis of a checked scenario computes, with the
/// library's values (the parameter in the library's unit), and its start as the result
/// reports it: what its results are made of, for tests that compare them with the library bit
/// for bit (one run gives both the typed orbits and the start's attempts).
pub fn exploration(
    scenario: &crate::Scenario,
    built: &crate::Built,
    k: &ContinuationSpec,
) -> Result<(AeroFamily, StartResult, Exploration), AnalysisError> {
    let ctx = Ctx::plain(built, scenario, &crate::progress::NoProgress);
    let s = setup(&ctx, k)?;
    let (st, (solved, root), ex) = run_exploration(&ctx, k, &s)?;
    let start = run::start_result(k, &st, &solved, root.as_ref());
    Ok((s.family, start, ex))
}
