//! The integration driver shared by the RK + Hénon integrator and the exact propagator:
//! fixed steps, event location in time order (thesis §3.1.1 steps 1–3; App. B "single freeplay"
//! and "multiple freeplay"), observer events (§3.3 "Hénon's technique to locate extremes"),
//! LCO detection (§3.3, Eq. 15) and stop reasons.
//!
//! Per step of length `Δt` from `(t, x)` in region `r`:
//! 1. propagate with region `r` to the step end (RK step or exact exponential);
//! 2. for every active switching surface and every observer, bracket the first crossing in the
//!    step: a sign change of `s = w·x − c` between the step ends, or, with both ends on the same
//!    side, a cubic Hermite interpolant of `s` (from `s` and `ṡ = w·f` at the ends) that dips
//!    to the surface — the App. B "single freeplay" case of an extreme leaving and re-entering
//!    a region inside one step. Unclear cases are bisected with dense evaluations;
//! 3. land on each bracketed surface (Hénon step, Eq. 13, or Newton on the exact solution) and
//!    take the earliest; switch region (or record the observer event), then finish the rest
//!    of the step from the landed state — several events per step if needed.
//!
//! Layout: this module holds the run's settings, its results and the [`Integrator`] trait;
//! `search` the in-step crossing search (cubic Hermite verdicts, bisection, the bracketed
//! root finder the integrators' landings share) and `run` the step loop itself (event order,
//! region switching, observers, samples, LCO detection, stop reasons). The search is pure
//! numerics on one interval and is tested on its own; the loop is the only code with a run's
//! mutable state.

mod run;
mod search;

pub use run::run;
pub use search::{
    bracketed_root, bracketed_root_from, hermite, hermite_critical_points, hermite_slope,
};

use crate::error::HenonError;
use crate::lco::{LcoReport, LcoSettings};
use crate::surface::{Direction, Side, Surface};
use crate::system::Switching;

/// How crossings are handled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum EventLocation {
    /// Locate every crossing exactly and switch there (Hénon's technique, §3.1.1).
    #[default]
    Henon,
    /// Conventional integration: the region is chosen at the step start and kept for the whole
    /// step; crossings are only noticed (and reported) at the step end. The baseline that
    /// loses order (Fig. 4 of the thesis).
    StepEnd,
}

/// Default largest number of events located inside one step before the run stops with
/// [`StopReason::TooManyEvents`] (a chattering or sliding motion on a surface).
pub const DEFAULT_MAX_EVENTS_PER_STEP: usize = 64;
/// Default bisection depth of the crossing search inside one step (resolves `Δt/2^12`).
pub const DEFAULT_MAX_SUBDIVISIONS: usize = 12;

/// Settings of one integration run.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    dt: f64,
    t_end: f64,
    divergence_bound: f64,
    max_events_per_step: usize,
    max_subdivisions: usize,
    location: EventLocation,
    sample_every: usize,
    sample_interval: Option<f64>,
    record_events: bool,
    record_switches: bool,
    record_from: f64,
    chatter_steps: usize,
    lco: Option<LcoSettings>,
}

impl Settings {
    /// Fixed step `dt > 0` up to `t_end` (checked against the start time by the run).
    pub fn new(dt: f64, t_end: f64) -> Result<Self, HenonError> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(HenonError::OutOfRange {
                field: "dt",
                value: dt,
                allowed: "finite and > 0".into(),
            });
        }
        if !t_end.is_finite() {
            return Err(HenonError::OutOfRange {
                field: "t_end",
                value: t_end,
                allowed: "finite".into(),
            });
        }
        Ok(Self {
            dt,
            t_end,
            divergence_bound: f64::INFINITY,
            max_events_per_step: DEFAULT_MAX_EVENTS_PER_STEP,
            max_subdivisions: DEFAULT_MAX_SUBDIVISIONS,
            location: EventLocation::Henon,
            sample_every: 0,
            sample_interval: None,
            record_events: true,
            record_switches: true,
            record_from: f64::NEG_INFINITY,
            chatter_steps: usize::MAX,
            lco: None,
        })
    }

    /// Stop with [`StopReason::Diverged`] once `max_i |x_i| > bound` (`bound > 0`, may be
    /// infinite; non-finite states always stop).
    pub fn with_divergence_bound(mut self, bound: f64) -> Result<Self, HenonError> {
        if bound.is_nan() || bound <= 0.0 {
            return Err(HenonError::OutOfRange {
                field: "divergence_bound",
                value: bound,
                allowed: "> 0 (may be +inf)".into(),
            });
        }
        self.divergence_bound = bound;
        Ok(self)
    }

    /// Largest number of events in one step (`≥ 1`).
    pub fn with_max_events_per_step(mut self, n: usize) -> Result<Self, HenonError> {
        if n == 0 {
            return Err(HenonError::IndexOutOfRange {
                field: "max_events_per_step",
                value: n,
                allowed: ">= 1".into(),
            });
        }
        self.max_events_per_step = n;
        Ok(self)
    }

    /// Bisection depth of the in-step crossing search (`≤ 40`).
    pub fn with_max_subdivisions(mut self, n: usize) -> Result<Self, HenonError> {
        if n > 40 {
            return Err(HenonError::IndexOutOfRange {
                field: "max_subdivisions",
                value: n,
                allowed: "0..=40".into(),
            });
        }
        self.max_subdivisions = n;
        Ok(self)
    }

    /// Event handling (default [`EventLocation::Henon`]).
    pub fn with_location(mut self, location: EventLocation) -> Self {
        self.location = location;
        self
    }

    /// Record `(t, x)` at the start and every `every` steps (`0` = never).
    pub fn with_sampling(mut self, every: usize) -> Self {
        self.sample_every = every;
        self
    }

    /// Record `(t, x)` at the requested times `t0 + k·interval` (`k = 0, 1, …`, up to the
    /// time the run stops) instead of every few steps ([`Self::with_sampling`] is then
    /// ignored): a sample that falls inside a step (or between two events of a step) is the
    /// integrator's dense solution from the last step or event state in the region of that
    /// moment — exact for the exact propagator, the method's own step of that length for a
    /// Runge–Kutta method — and one within `1e-9` of a step from a step end is that step end's
    /// state (so that an interval of a whole number of steps samples exactly what
    /// `with_sampling` did). Events are located as without sampling.
    ///
    /// # Errors
    /// `interval` not finite and `> 0`.
    pub fn with_sample_interval(mut self, interval: f64) -> Result<Self, HenonError> {
        if !(interval > 0.0 && interval.is_finite()) {
            return Err(HenonError::OutOfRange {
                field: "sample_interval",
                value: interval,
                allowed: "finite and > 0".into(),
            });
        }
        self.sample_interval = Some(interval);
        Ok(self)
    }

    /// Whether located events are stored in [`Outcome::events`] (default `true`).
    pub fn with_event_recording(mut self, record: bool) -> Self {
        self.record_events = record;
        self
    }

    /// Whether switching events (region changes) are stored when events are recorded (default
    /// `true`; observer events are stored either way). A long run that only needs its
    /// extremes keeps memory bounded by them, not by the switching of its regions.
    pub fn with_switch_recording(mut self, record: bool) -> Self {
        self.record_switches = record;
        self
    }

    /// Store samples and events only from time `t_from` on (default: from the start); the
    /// final sample is always stored. A run whose result is read off its last part keeps
    /// memory bounded by that part.
    pub fn with_recording_from(mut self, t_from: f64) -> Self {
        self.record_from = t_from;
        self
    }

    /// Stop with [`StopReason::TooManyEvents`] once `steps` consecutive steps (`≥ 1`) each
    /// switched region at least once: chattering at a surface spread over steps (slip-only
    /// friction reversing at every step), which no per-step event limit catches (default:
    /// off).
    pub fn with_chatter_limit(mut self, steps: usize) -> Result<Self, HenonError> {
        if steps == 0 {
            return Err(HenonError::IndexOutOfRange {
                field: "chatter_steps",
                value: steps,
                allowed: ">= 1".into(),
            });
        }
        self.chatter_steps = steps;
        Ok(self)
    }

    /// Stop early once the LCO detector of §3.3 fires.
    pub fn with_lco(mut self, lco: LcoSettings) -> Self {
        self.lco = Some(lco);
        self
    }

    /// Step `Δt`.
    pub fn dt(&self) -> f64 {
        self.dt
    }
    /// End time.
    pub fn t_end(&self) -> f64 {
        self.t_end
    }
    /// Divergence bound.
    pub fn divergence_bound(&self) -> f64 {
        self.divergence_bound
    }
    /// Largest number of events per step.
    pub fn max_events_per_step(&self) -> usize {
        self.max_events_per_step
    }
    /// Event handling.
    pub fn location(&self) -> EventLocation {
        self.location
    }
    /// LCO detector settings.
    pub fn lco(&self) -> Option<&LcoSettings> {
        self.lco.as_ref()
    }
    /// The interval of [`Self::with_sample_interval`], if set.
    pub fn sample_interval(&self) -> Option<f64> {
        self.sample_interval
    }
}

/// What an observer reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ObserverKind {
    /// Extremes of `x_of`, located where its rate `x_rate` vanishes (§3.3: `u̇_l = 0`).
    Extremum {
        /// Coordinate whose extremes are observed.
        of: usize,
        /// Coordinate equal to `ẋ_of`.
        rate: usize,
    },
    /// A Poincaré section.
    Section,
}

/// An observed surface: crossings are located exactly and reported, the region is unchanged.
#[derive(Debug, Clone, PartialEq)]
pub struct Observer {
    surface: Surface,
    direction: Direction,
    kind: ObserverKind,
}

impl Observer {
    /// Extremes (maxima and minima) of `x_of`, where `x_rate = ẋ_of` (surface `x_rate = 0`).
    /// A crossing to [`Side::Below`] is a maximum, to [`Side::Above`] a minimum.
    pub fn extremes(of: usize, rate: usize) -> Self {
        Self {
            surface: Surface::coordinate(rate, 0.0).expect("0 is finite"),
            direction: Direction::Both,
            kind: ObserverKind::Extremum { of, rate },
        }
    }

    /// A Poincaré section `w·x = c` crossed in `direction`.
    pub fn section(surface: Surface, direction: Direction) -> Self {
        Self {
            surface,
            direction,
            kind: ObserverKind::Section,
        }
    }

    /// The observed surface.
    pub fn surface(&self) -> &Surface {
        &self.surface
    }
    /// The reported crossing direction.
    pub fn direction(&self) -> Direction {
        self.direction
    }
    /// What the observer reports.
    pub fn kind(&self) -> ObserverKind {
        self.kind
    }
}

/// Identifies a surface: a switching surface of the system or an observer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SurfaceId {
    /// Index into [`Switching::surfaces`].
    Switching(usize),
    /// Index into the observers of the run.
    Observer(usize),
}

/// What happened at an event.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventKind {
    /// A switching surface was crossed and the region changed (possibly to itself).
    Switch {
        /// Switching surface index.
        surface: usize,
        /// Region before.
        from: usize,
        /// Region after.
        to: usize,
        /// Side of the surface after the crossing.
        side: Side,
    },
    /// An observer surface was crossed in an accepted direction.
    Observed {
        /// Observer index.
        observer: usize,
        /// Side of the surface after the crossing.
        side: Side,
    },
}

/// A located event: full state and time on the surface.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    /// Time.
    pub t: f64,
    /// State (on the surface to round-off).
    pub x: Vec<f64>,
    /// What happened.
    pub kind: EventKind,
}

/// Why a run stopped. Every run ends with one of these; none is an error.
#[derive(Debug, Clone, PartialEq)]
pub enum StopReason {
    /// The end time was reached.
    EndTime,
    /// The LCO detector (Eq. 15) fired.
    Lco(LcoReport),
    /// `max_i |x_i|` exceeded the divergence bound, or the state became non-finite.
    Diverged {
        /// Time of the step end where it was noticed.
        t: f64,
        /// `max_i |x_i|` (NaN for a NaN state).
        norm: f64,
    },
    /// More events than allowed inside one step, or region switches in more consecutive steps
    /// than the chatter limit ([`Settings::with_chatter_limit`]): chattering at a surface.
    TooManyEvents {
        /// Time of the last located event.
        t: f64,
        /// Number of events in the step, or of consecutive switching steps.
        count: usize,
        /// Surface of the last event.
        surface: SurfaceId,
    },
}

/// A sampled point of the trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Time.
    pub t: f64,
    /// State.
    pub x: Vec<f64>,
    /// Region.
    pub region: usize,
}

/// Work counters of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Stats {
    /// Completed steps.
    pub steps: usize,
    /// Landings on a surface (Hénon steps or exact root solves), including candidates that
    /// turned out not to be the earliest.
    pub landings: usize,
    /// Landings solved in time on the dense RK solution instead of by the Hénon step, because
    /// the change of variable `t → s` was ill-conditioned there (`ṡ` varying strongly across
    /// the bracket: near-grazing crossings, crossings just after an extreme of `s`).
    pub landing_fallbacks: usize,
    /// Dense evaluations spent bisecting unclear steps.
    pub subdivisions: usize,
    /// Located events (switches and observer crossings, reported or not).
    pub events: usize,
    /// Region switches.
    pub switches: usize,
}

/// The result of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Why the run stopped.
    pub stop: StopReason,
    /// Final time.
    pub t: f64,
    /// Final state.
    pub x: Vec<f64>,
    /// Final region.
    pub region: usize,
    /// Located events in time order (if recorded).
    pub events: Vec<Event>,
    /// Sampled trajectory (if requested).
    pub samples: Vec<Sample>,
    /// Work counters.
    pub stats: Stats,
}

/// A bracketed crossing to land on: the state starts at `x0` (time `t0`) and the crossing of
/// `surface` lies in `τ ∈ [lo, hi]` (offsets from `t0`); `x_lo`, `f_lo` are the state and rate
/// at `τ = lo` (equal to `x0`, `f0` when `lo = 0`); `s_hi`, `d_hi` are `s` and `ṡ` at `hi`
/// (from the dense solution).
#[derive(Debug, Clone, Copy)]
pub struct LandingProblem<'a> {
    /// Region whose dynamics hold until the crossing.
    pub region: usize,
    /// Start time of the (remaining) step.
    pub t0: f64,
    /// State at `t0`.
    pub x0: &'a [f64],
    /// Rate at `t0`.
    pub f0: &'a [f64],
    /// Surface to land on.
    pub surface: &'a Surface,
    /// Lower end of the bracket.
    pub lo: f64,
    /// Upper end of the bracket.
    pub hi: f64,
    /// State at `lo`.
    pub x_lo: &'a [f64],
    /// Rate at `lo`.
    pub f_lo: &'a [f64],
    /// Surface function `s` at `hi` (opposite sign to `s` at `lo`, or zero).
    pub s_hi: f64,
    /// Rate `ṡ` at `hi`.
    pub d_hi: f64,
}

/// Result of a landing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Landed {
    /// Offset `τ*` of the crossing from `t0`.
    pub tau: f64,
    /// Whether the crossing was solved in time on the dense solution instead of by the Hénon
    /// step (see [`Stats::landing_fallbacks`]).
    pub fallback: bool,
}

/// A propagator of a piecewise system with event location, run by [`Integrator::integrate`].
/// Implemented by [`crate::RkHenon`] and [`crate::ExactAffine`]; the driver (event order, region
/// switching, observers, LCO detection, stop reasons) is shared.
pub trait Integrator {
    /// The piecewise system.
    type System: Switching + ?Sized;
    /// The system being integrated.
    fn system(&self) -> &Self::System;
    /// Called once per run with the fixed step (the exact propagator caches `E(Δt)`).
    fn prepare(&mut self, dt: f64) -> Result<(), HenonError>;
    /// Called before the run first uses `region` and on every switch into it (the exact
    /// propagator builds a region's cached exponentials on its first visit).
    fn enter(&mut self, region: usize) -> Result<(), HenonError> {
        let _ = region;
        Ok(())
    }
    /// `dxdt = f_region(t, x)`.
    fn rate(&mut self, region: usize, t: f64, x: &[f64], dxdt: &mut [f64]);
    /// Propagates `(t, x)` (with rate `fx`) by `tau ∈ [0, Δt]` in `region`: the step end for
    /// `tau = Δt` and the dense solution inside a step.
    fn advance(&mut self, region: usize, t: f64, x: &[f64], fx: &[f64], tau: f64, out: &mut [f64]);
    /// Lands on the bracketed crossing; writes the state on the surface to `out`.
    fn land(&mut self, problem: &LandingProblem<'_>, out: &mut [f64]) -> Landed;
    /// Integrates from `(t0, x0)` with `settings`, locating `observers`.
    fn integrate(
        &mut self,
        t0: f64,
        x0: &[f64],
        settings: &Settings,
        observers: &[Observer],
    ) -> Result<Outcome, HenonError> {
        run(self, t0, x0, settings, observers)
    }
}
