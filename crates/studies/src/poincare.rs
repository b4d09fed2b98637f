//! Poincaré sections and phase portraits from time-domain runs (thesis §5.3.1 "Poincaré
//! sections", Fig. 40–41; phase portraits of §5.3.3, Fig. 38–39, 43, 45–47).
//!
//! A Poincaré section keeps the state only at the crossings of a hyperplane `w·x = c` in one
//! direction ([`henon::Observer::section`]), instead of at every time instant. The crossings
//! are located exactly by the integrator's event machinery (the same landing as the freeplay
//! switches, §3.1.1), so every section point is the full state *on* the surface, not an
//! interpolated sample. An LCO crosses the section at one point (or a few, if it crosses the
//! section more than once per period); a quasi-periodic motion fills a closed curve; a chaotic
//! one spreads the points over a region (§5.3.1: "the more spread out the points, the more
//! chaotic the solution").
//!
//! [`run_section`] integrates a [`Case`] for `t_end` seconds and keeps the crossings with
//! `t ≥ t_from` (the thesis runs 300 s and keeps the last 200 s); [`project`] maps the points
//! to two coordinates for plotting, [`distinct_points`] clusters them (an LCO gives one
//! cluster), and [`phase_portrait`] gives `(u_l(t_i), u̇_l(t_i))` over the same steady window.

use dynsys::AeroPiecewise;
use henon::{
    Direction, EventKind, Observer, PiecewiseAffine, PiecewiseRhs, Settings, StopReason, Surface,
};

use crate::sweep::{integrate, Case, Method, SweepError};

/// Settings of one section run.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionSettings {
    /// Time step \[s\].
    pub dt: f64,
    /// Length of the run \[s\] (thesis §5.3.1: 300 s).
    pub t_end: f64,
    /// Crossings (and samples) with `t ≥ t_from` are kept \[s\] (thesis: the last 200 s, i.e.
    /// `t_from = 100` s).
    pub t_from: f64,
    /// Integration method.
    pub method: Method,
    /// The run stops as divergent once `max_i |x_i|` exceeds this bound.
    /// Default 1e3: the state mixes angles \[rad\], rates [rad/s] and lag states, and an LCO of a
    /// 26 Hz mode has rates of 10 rad/s at 1°, so a small bound stops LCOs as "divergent";
    /// flutter growth is exponential and passes any bound within a few periods.
    pub divergence_bound: f64,
    /// Sampling interval of the trajectory for phase portraits \[s\] (`None`: no samples).
    pub sample_dt: Option<f64>,
}

impl Default for SectionSettings {
    /// The thesis' §5.3.1 window: 300 s, last 200 s, exact propagator with `Δt = 1 ms`,
    /// no trajectory samples.
    fn default() -> Self {
        Self {
            dt: 1e-3,
            t_end: 300.0,
            t_from: 100.0,
            method: Method::Exact,
            divergence_bound: 1e3,
            sample_dt: None,
        }
    }
}

/// A Poincaré section: the hyperplane and the crossing direction kept.
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    /// The surface `w·x = c` (e.g. `Surface::coordinate(k, c)` for `x_k = c`).
    pub surface: Surface,
    /// The crossing direction kept (`Increasing`: `w·x` grows through `c`).
    pub direction: Direction,
}

/// One section point: the time and the full state at a located crossing.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionPoint {
    /// Time of the crossing \[s\].
    pub t: f64,
    /// State on the surface.
    pub x: Vec<f64>,
}

/// How a section run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum SectionEnd {
    /// The whole `t_end` was integrated.
    EndTime,
    /// The state grew past the divergence bound (flutter).
    Diverged,
    /// Too many events in one step (a motion sliding on a surface).
    TooManyEvents,
}

/// Result of a section run.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionRun {
    /// Section points with `t ≥ t_from`, in time order.
    pub points: Vec<SectionPoint>,
    /// Trajectory samples `(t, x)` with `t ≥ t_from` (empty without `sample_dt`).
    pub samples: Vec<SectionPoint>,
    /// How the run ended.
    pub end: SectionEnd,
    /// Time at which it ended \[s\].
    pub t_stop: f64,
    /// Final state (the next run's initial condition when following a branch).
    pub x_end: Vec<f64>,
}

fn bad(field: &str, value: f64, allowed: &str) -> SweepError {
    SweepError::OutOfRange {
        field: field.into(),
        value,
        allowed: allowed.into(),
    }
}

fn integ_err(e: henon::HenonError) -> SweepError {
    SweepError::Henon(e)
}

/// [`run_section`] for any piecewise-affine system (the aeroelastic one or a synthetic test
/// system).
pub fn run_section_system<S>(
    sys: &S,
    x0: &[f64],
    section: &Section,
    s: &SectionSettings,
) -> Result<SectionRun, SweepError>
where
    S: PiecewiseAffine + PiecewiseRhs + ?Sized,
{
    if !(s.dt > 0.0 && s.t_end > 0.0 && (0.0..=s.t_end).contains(&s.t_from)) {
        return Err(bad(
            "dt / t_end / t_from",
            s.t_from,
            "dt > 0, t_end > 0, 0 <= t_from <= t_end",
        ));
    }
    let stride = match s.sample_dt {
        Some(h) if h >= s.dt && h.is_finite() => (h / s.dt).round().max(1.0) as usize,
        Some(h) => return Err(bad("sample_dt", h, "finite and >= dt")),
        None => 0,
    };
    let settings = Settings::new(s.dt, s.t_end)
        .and_then(|st| st.with_divergence_bound(s.divergence_bound))
        .map_err(integ_err)?
        .with_sampling(stride);
    let obs = [Observer::section(
        section.surface.clone(),
        section.direction,
    )];
    let out = integrate(sys, s.method, x0, &settings, &obs)?;
    let points = out
        .events
        .iter()
        .filter(|e| e.t >= s.t_from && matches!(e.kind, EventKind::Observed { observer: 0, .. }))
        .map(|e| SectionPoint {
            t: e.t,
            x: e.x.clone(),
        })
        .collect();
    let samples = out
        .samples
        .iter()
        .filter(|x| x.t >= s.t_from)
        .map(|x| SectionPoint {
            t: x.t,
            x: x.x.clone(),
        })
        .collect();
    let end = match out.stop {
        StopReason::EndTime | StopReason::Lco(_) => SectionEnd::EndTime,
        StopReason::Diverged { .. } => SectionEnd::Diverged,
        StopReason::TooManyEvents { .. } => SectionEnd::TooManyEvents,
    };
    Ok(SectionRun {
        points,
        samples,
        end,
        t_stop: out.t,
        x_end: out.x,
    })
}

/// Runs `case` (at `case.speed`) from `x0` for `s.t_end` seconds and returns the crossings of
/// `section` with `t ≥ s.t_from` (thesis §5.3.1).
pub fn run_section(
    case: &Case,
    x0: &[f64],
    section: &Section,
    s: &SectionSettings,
) -> Result<SectionRun, SweepError> {
    let sys = AeroPiecewise::new(&case.model, case.speed, &case.nonlinearities)?;
    run_section_system(&sys, x0, section, s)
}

/// The points projected on state coordinates `(i, j)`, each multiplied by `scale` (e.g. the
/// radians-to-degrees factor); points lacking a coordinate are skipped.
pub fn project(points: &[SectionPoint], i: usize, j: usize, scale: f64) -> Vec<(f64, f64)> {
    points
        .iter()
        .filter_map(|p| Some((scale * *p.x.get(i)?, scale * *p.x.get(j)?)))
        .collect()
}

/// Representatives of the clusters of `points`: two points belong to one cluster when every
/// coordinate in `coords` differs by less than `tol` (greedy, in time order, against each
/// cluster's first point). An LCO crossing the section once per period gives one cluster.
pub fn clusters<'a>(
    points: &'a [SectionPoint],
    coords: &[usize],
    tol: f64,
) -> Vec<&'a SectionPoint> {
    let mut reps: Vec<&SectionPoint> = Vec::new();
    for p in points {
        let close = |q: &&SectionPoint| {
            coords.iter().all(|&k| match (p.x.get(k), q.x.get(k)) {
                (Some(a), Some(b)) => (a - b).abs() < tol,
                _ => true,
            })
        };
        if !reps.iter().any(close) {
            reps.push(p);
        }
    }
    reps
}

/// Number of [`clusters`] of `points`.
pub fn distinct_points(points: &[SectionPoint], coords: &[usize], tol: f64) -> usize {
    clusters(points, coords, tol).len()
}

/// Phase portrait `(x_k(t_i), x_r(t_i))` of the run's samples (displacement index `k`,
/// velocity index `r`), each multiplied by `scale`. Needs [`SectionSettings::sample_dt`].
pub fn phase_portrait(run: &SectionRun, k: usize, r: usize, scale: f64) -> Vec<(f64, f64)> {
    project(&run.samples, k, r, scale)
}
