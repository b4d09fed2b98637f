//! Pseudo-arclength continuation of periodic orbits in one parameter, with bifurcation
//! detection, location and branch switching.
//!
//! The unknowns are `y = (x₀ … x_{m−1}, T, p)`. A step from a converged point `y_k` with unit
//! tangent `t_k` predicts `y_k + Δs t_k` and corrects by Newton on the shooting equations, the
//! phase condition through `x₀` of `y_k`, and Keller's arclength condition
//! `⟨t_k, y − y_pred⟩ = 0`. The tangent of the new point solves `[DH; t_kᵀ] t = [0; 1]`, a
//! bordered system that stays regular at a fold, so folds are passed, not stopped at. Norms and
//! inner products are scaled: each state component by the orbit's size in it (times
//! `√(mN)`, so the whole state weighs like one scalar), `T` by the period, `p` by the
//! parameter range. `∂H/∂p` is a central difference (the family builds the system at `p ± h`),
//! evaluated once per point.
//!
//! Between two points the step is checked for
//! - **grazing**: the sequence of switchings per period changed (the orbit became tangent to
//!   a switching surface). Located by bisection on the arclength to the point where the
//!   sequence changes; the branch goes on with the new sequence. The flow locates every
//!   crossing, so an orbit never crosses a surface it does not switch on;
//! - **fold**: the parameter component of the tangent changed sign;
//! - **a multiplier crossing the unit circle** (the count of nontrivial multipliers outside
//!   it changed): located by bisection; named by the critical multiplier there — at `−1` a
//!   period doubling, a complex pair a Neimark–Sacker point, at `+1` without a fold a branch
//!   point: a symmetry-breaking pitchfork when the orbit is symmetric under the family's
//!   involution `R` and the critical eigenvector `v` is antisymmetric, i.e. the half-period map
//!   `R ∂φ(x₀, T/2)/∂x₀` sends `v` to `−v`.
//!
//! At a period doubling the branch of the doubled orbit (period `2T`) is started from
//! `x₀ + εv`; at a symmetry-breaking pitchfork the asymmetric branch is started the same way
//! and its mirror image `R x` is reported as a second branch.
//!
//! Layout: this module holds the family and monitor traits, the settings, the state of a
//! continuation (`Ctx`, the converged points) and the entry points ([`explore_with`] and its
//! wrappers, [`solve_on_branch`]); `results` the public result types; `corrector` the
//! predictor–corrector and the scaled norms; `walk` the step control along one branch;
//! `bifurcation` the detection and location of what happens between two points; `switching`
//! the start of new branches and the tests for orbits already found. Each step of a walk uses
//! all of them, but each holds one numerical concern that can be read on its own.

#![allow(non_snake_case)]

mod bifurcation;
mod corrector;
mod results;
mod switching;
mod walk;

use faer::Mat;
use henon::PiecewiseAffine;

use crate::error::{invalid, OrbitError};
use crate::flow::FlowMap;
use crate::shooting::{evaluate, lu_solve, newton, state_scale, Orbit, ShootingSettings};
use bifurcation::Found;
use corrector::{norm_w, phase_at, signature, Section};
use switching::{mirror_branch, mirror_orbit, same_orbit};
use walk::Walk;

pub use results::{
    Bifurcation, BifurcationKind, Branch, BranchOrigin, BranchPoint, EndReason, Exploration,
};

/// A one-parameter family of piecewise-affine systems.
pub trait Family: Sync {
    /// The system at one parameter value.
    type System: PiecewiseAffine + Send + Sync;
    /// The system at parameter `p` (an error for a value outside the family's domain).
    fn system(&self, p: f64) -> Result<Self::System, Box<dyn std::error::Error + Send + Sync>>;
    /// A linear involution `R` (`R² = I`) with `f_p(R x) = R f_p(x)` for every `p`, if the
    /// family has one (`x → −x` for a symmetric freeplay without preload).
    fn symmetry(&self) -> Option<Mat<f64>> {
        None
    }
    /// Whether the family is homogeneous of degree one in `(x, p)`: `f_{λp}(λx) = λ f_p(x)`
    /// for every `λ > 0` (the system at `λp` is the one at `p` with its state scaled by `λ`;
    /// e.g. the size of the only freeplay of a system with no other scale — no friction, no
    /// preload). Then every branch is a ray through the origin, `(λx, T, λp)`, and the
    /// continuation measures the states relative to the parameter (scale-free), so that the
    /// ray keeps one direction in the scaled norm down to `p → 0`. Default `false`.
    fn homogeneous(&self) -> bool {
        false
    }
}

/// What a continuation reports while it runs, and where it can be stopped: a progress and
/// cancellation hook for long explorations (a front end's progress bar, Ctrl-C).
pub trait Monitor: Sync {
    /// A point was added to a branch at parameter value `value` (not called for the first
    /// point of a walk). Called from the thread that computed it (branches and the two
    /// directions of the start branch run in parallel).
    fn point(&self, _value: f64) {}
    /// Polled before every step and every probe of a bifurcation location: `true` stops the
    /// exploration at once ([`explore_with`] returns [`OrbitError::Cancelled`]).
    fn cancelled(&self) -> bool {
        false
    }
}

/// The monitor that reports nothing and never cancels.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Monitor for Silent {}

/// Where a continuation starts: an orbit's state, its period and the parameter value.
#[derive(Debug, Clone, PartialEq)]
pub struct Start {
    /// Parameter value.
    pub parameter: f64,
    /// A state on (or near) the orbit.
    pub state: Vec<f64>,
    /// The period (or an estimate).
    pub period: f64,
    /// Optional guesses of the multiple-shooting segment starts `x(iT/m)`, `i = 0 … m−1`
    /// (`segments[0]` replaces `state`); empty: `state` is spread by the flow. A guess from a
    /// linear mode is better sampled at its own phases than flowed (the flow from a poor
    /// guess of an unstable orbit runs away from it).
    pub segments: Vec<Vec<f64>>,
}

/// Settings of a continuation.
#[derive(Debug, Clone, PartialEq)]
pub struct ContinuationSettings {
    shooting: ShootingSettings,
    from: f64,
    to: f64,
    max_points: usize,
    ds: (f64, f64, f64),
    max_branches: usize,
    locate_tol: f64,
    switch_branches: bool,
    parallel: bool,
}

impl ContinuationSettings {
    /// Continuation between the parameter values `from` and `to` (the branch is followed
    /// both ways from its start, inside `[min, max]` of the two), at most `max_points` points
    /// per branch. Defaults: scaled arclength steps from 1e-6 to 0.05, first 0.01; at most 8
    /// branches; bifurcations located to 1e-10 of the parameter range; branch switching on;
    /// branches in parallel.
    pub fn new(from: f64, to: f64, max_points: usize) -> Result<Self, OrbitError> {
        if !from.is_finite() {
            return Err(invalid("from", from, "finite"));
        }
        if !(to.is_finite() && to != from) {
            return Err(invalid("to", to, "finite and != from"));
        }
        if !(2..=100_000).contains(&max_points) {
            return Err(OrbitError::IndexOutOfRange {
                field: "max_points",
                value: max_points,
                allowed: "2..=100000".into(),
            });
        }
        Ok(Self {
            shooting: ShootingSettings::default(),
            from,
            to,
            max_points,
            ds: (1e-6, 0.01, 0.05),
            max_branches: 8,
            locate_tol: 1e-10,
            switch_branches: true,
            parallel: true,
        })
    }
    /// Shooting settings of every Newton solve.
    pub fn with_shooting(mut self, s: ShootingSettings) -> Self {
        self.shooting = s;
        self
    }
    /// Scaled arclength steps: smallest, first, largest (`0 < min ≤ first ≤ max ≤ 1`).
    pub fn with_steps(mut self, min: f64, first: f64, max: f64) -> Result<Self, OrbitError> {
        if !(min > 0.0 && min <= first && first <= max && max <= 1.0) {
            return Err(invalid("ds", first, "0 < ds_min <= ds <= ds_max <= 1"));
        }
        self.ds = (min, first, max);
        Ok(self)
    }
    /// Largest number of branches (`1..=64`).
    pub fn with_max_branches(mut self, n: usize) -> Result<Self, OrbitError> {
        if !(1..=64).contains(&n) {
            return Err(OrbitError::IndexOutOfRange {
                field: "max_branches",
                value: n,
                allowed: "1..=64".into(),
            });
        }
        self.max_branches = n;
        Ok(self)
    }
    /// Location tolerance of bifurcations, relative to the parameter range (`1e-14..1e-3`).
    pub fn with_locate_tolerance(mut self, tol: f64) -> Result<Self, OrbitError> {
        if !(1e-14..=1e-3).contains(&tol) {
            return Err(invalid("locate_tolerance", tol, "1e-14 <= tol <= 1e-3"));
        }
        self.locate_tol = tol;
        Ok(self)
    }
    /// Whether new branches are started at period doublings and symmetry-breaking pitchforks.
    pub fn with_branch_switching(mut self, on: bool) -> Self {
        self.switch_branches = on;
        self
    }
    /// Whether independent branches (and the two directions of the first) run in parallel;
    /// the results are identical either way.
    pub fn with_parallel(mut self, on: bool) -> Self {
        self.parallel = on;
        self
    }
    fn range(&self) -> f64 {
        (self.to - self.from).abs()
    }
    fn lo(&self) -> f64 {
        self.from.min(self.to)
    }
    fn hi(&self) -> f64 {
        self.from.max(self.to)
    }
}

/// A converged continuation point with what the step checks need.
#[derive(Debug, Clone)]
struct Solved {
    y: Y,
    orbit: Orbit,
    /// Unit tangent (scaled norm), unscaled components.
    tangent: Vec<f64>,
    symmetric: bool,
    signature: Vec<(usize, usize, usize)>,
    iterations: usize,
    /// The phase condition of the steps from this point ([`corrector::Section`]).
    section: Section,
}

#[derive(Debug, Clone, PartialEq)]
struct Y {
    states: Vec<Vec<f64>>,
    period: f64,
    p: f64,
}

impl Y {
    fn flat(&self) -> Vec<f64> {
        let mut v: Vec<f64> = self.states.iter().flatten().copied().collect();
        v.push(self.period);
        v.push(self.p);
        v
    }
    fn from_flat(v: &[f64], m: usize, n: usize) -> Self {
        Self {
            states: (0..m).map(|i| v[i * n..(i + 1) * n].to_vec()).collect(),
            period: v[m * n],
            p: v[m * n + 1],
        }
    }
    fn axpy(&self, a: f64, t: &[f64]) -> Self {
        let m = self.states.len();
        let n = self.states[0].len();
        let v: Vec<f64> = self.flat().iter().zip(t).map(|(y, d)| y + a * d).collect();
        Self::from_flat(&v, m, n)
    }
}

struct Ctx<'a, F: Family> {
    family: &'a F,
    s: &'a ContinuationSettings,
    sym: Option<Mat<f64>>,
    /// [`Family::homogeneous`].
    homogeneous: bool,
    monitor: &'a dyn Monitor,
}

fn family_err(value: f64) -> impl Fn(Box<dyn std::error::Error + Send + Sync>) -> OrbitError {
    move |source| OrbitError::Family { value, source }
}

fn mat_vec(A: &Mat<f64>, x: &[f64]) -> Vec<f64> {
    (0..A.nrows())
        .map(|i| (0..A.ncols()).map(|j| A[(i, j)] * x[j]).sum())
        .collect()
}

/// Continues the branch through `start` both ways between `from` and `to`, without branch
/// switching; one [`Branch`] and its bifurcations.
pub fn continue_branch<F: Family>(
    family: &F,
    start: &Start,
    settings: &ContinuationSettings,
) -> Result<Exploration, OrbitError> {
    let s = settings.clone().with_branch_switching(false);
    explore(family, start, &s)
}

/// Continues the branch through `start` both ways between `from` and `to`, then (with branch
/// switching on) every branch started at its period doublings and symmetry-breaking
/// pitchforks, up to the branch budget.
pub fn explore<F: Family>(
    family: &F,
    start: &Start,
    settings: &ContinuationSettings,
) -> Result<Exploration, OrbitError> {
    explore_with(family, start, settings, &Silent)
}

/// [`explore`] with a [`Monitor`]: told of every point as it is added, and polled before
/// every step (a cancelled exploration returns [`OrbitError::Cancelled`] within one step).
///
/// Every branch holds at most `max_points` points. The start branch shares them between its
/// two directions: each walk gets half, and a walk that ends early (at a bound, a fold into
/// a singular point) leaves the rest to the other, which then goes on where it stopped — the
/// same points, serial or parallel.
pub fn explore_with<F: Family>(
    family: &F,
    start: &Start,
    settings: &ContinuationSettings,
    monitor: &dyn Monitor,
) -> Result<Exploration, OrbitError> {
    let ctx = Ctx {
        family,
        s: settings,
        sym: family.symmetry(),
        homogeneous: family.homogeneous(),
        monitor,
    };
    let p0 = start.parameter;
    if !(p0 >= settings.lo() && p0 <= settings.hi()) {
        return Err(invalid("start parameter", p0, "between from and to"));
    }
    // The start orbit at fixed parameter.
    let sys = family.system(p0).map_err(family_err(p0))?;
    let orbit = if start.segments.is_empty() {
        crate::solver::solve(&sys, &start.state, start.period, &settings.shooting)?
    } else {
        crate::solver::solve_segments(&sys, &start.segments, start.period, &settings.shooting)?
    };
    let y0 = Y {
        states: orbit.states.clone(),
        period: orbit.period,
        p: p0,
    };
    // Its tangent: ∂H/∂p and the null vector with dp = 1 (oriented towards `to`).
    let mut fm = FlowMap::new(
        &sys,
        settings.shooting.dt(y0.period),
        settings.shooting.divergence_bound(),
    )?;
    let e = evaluate(&mut fm, &y0.states, y0.period, true)?;
    let scale = state_scale(&y0.states, &e.crossings);
    let w = ctx.weights(&y0, &scale);
    let section = ctx.section(&fm, &y0, &w)?;
    let dp = ctx.dp_column(&y0, &e.residual)?;
    let m = y0.states.len();
    let n = y0.states[0].len();
    let dim = m * n + 2;
    let mut A = ctx.dh(&e, &dp, &section, 1);
    A[(m * n + 1, dim - 1)] = 1.0;
    let mut rhs = vec![0.0; dim];
    rhs[dim - 1] = 1.0;
    let mut tan = match ctx.ray(&y0) {
        Some(r) => r,
        None => lu_solve(&A, &rhs, "start tangent system")?,
    };
    let norm = norm_w(&tan, &w);
    let toward = if settings.to > settings.from {
        1.0
    } else {
        -1.0
    };
    // dp = 1 for the bordered solve; the ray's dp is p.
    let dp_sign = if tan[dim - 1] < 0.0 { -1.0 } else { 1.0 };
    tan.iter_mut().for_each(|v| *v *= toward * dp_sign / norm);
    let symmetric = ctx.symmetric(&mut fm, &y0, &scale);
    let first = Solved {
        signature: signature(&e),
        y: y0,
        orbit,
        tangent: tan.clone(),
        symmetric,
        iterations: 0,
        section,
    };
    let mut back = first.clone();
    back.tangent.iter_mut().for_each(|v| *v = -*v);
    // The two walks share the start point: budgets summing to max_points + 1.
    let budget_fwd = settings.max_points.div_ceil(2) + 1 - settings.max_points % 2;
    let budget_bwd = settings.max_points + 1 - budget_fwd;
    let (mut fwd, mut bwd) = if settings.parallel {
        rayon::join(
            || ctx.walk(first, 0, budget_fwd),
            || ctx.walk(back, 0, budget_bwd),
        )
    } else {
        (
            ctx.walk(first, 0, budget_fwd),
            ctx.walk(back, 0, budget_bwd),
        )
    };
    if fwd.end == EndReason::Cancelled || bwd.end == EndReason::Cancelled {
        return Err(OrbitError::Cancelled);
    }
    // A walk that stopped early leaves its points to the other.
    if fwd.end != EndReason::ClosedLoop && bwd.end != EndReason::ClosedLoop {
        let spare_bwd = budget_bwd - bwd.points.len();
        let spare_fwd = budget_fwd - fwd.points.len();
        if let (Some(state), true) = (fwd.state.take(), spare_bwd > 0) {
            let n = fwd.points.len();
            fwd = ctx.walk_on(fwd, state, n + spare_bwd);
        } else if let (Some(state), true) = (bwd.state.take(), spare_fwd > 0) {
            let n = bwd.points.len();
            bwd = ctx.walk_on(bwd, state, n + spare_fwd);
        }
        if fwd.end == EndReason::Cancelled || bwd.end == EndReason::Cancelled {
            return Err(OrbitError::Cancelled);
        }
    }
    // One branch in parameter order from `from`: the backward walk reversed, then forward.
    // A step `i` of the backward walk (its points `i`, `i + 1`) is the branch's step
    // `k − i − 1`, `k + 1` the backward walk's length, walked the other way (fraction
    // `1 − s`); a step `j` of the forward walk is `k + j`.
    let k = bwd.points.len() - 1;
    let mut points: Vec<BranchPoint> = bwd.points.into_iter().skip(1).rev().collect();
    let closed = fwd.end == EndReason::ClosedLoop;
    points.extend(fwd.points);
    let mut found: Vec<Found> = bwd
        .found
        .into_iter()
        .rev()
        .map(|mut f| {
            f.bif.step = f.bif.step.map(|i| k - i - 1);
            f.bif.step_fraction = f.bif.step_fraction.map(|s| 1.0 - s);
            f
        })
        .collect();
    found.extend(fwd.found.into_iter().map(|mut f| {
        f.bif.step = f.bif.step.map(|j| k + j);
        f
    }));
    let mut branches = vec![Branch {
        id: 0,
        origin: BranchOrigin::Start,
        points,
        ends: if closed {
            vec![EndReason::ClosedLoop]
        } else {
            vec![bwd.end, fwd.end]
        },
    }];
    let mut bifurcations = Vec::new();
    let mut queue: Vec<(usize, Found)> = vec![];
    record(&mut branches, 0, found, &mut bifurcations, &mut queue);

    // Branch switching, wave by wave (deterministic ids whatever the thread count).
    while !queue.is_empty() && settings.switch_branches {
        let wave: Vec<(usize, Found)> = std::mem::take(&mut queue);
        // Every switch of the wave first (one Newton solve each); one that fails starts nothing.
        let switch = |(bif_index, f): &(usize, Found)| -> Option<Switched> {
            if ctx.monitor.cancelled() {
                return None;
            }
            let first = ctx.switch(&f.at, f.bif.kind).ok()?;
            let point = ctx.point(&first);
            Some(Switched {
                bif_index: *bif_index,
                kind: f.bif.kind,
                first,
                point,
            })
        };
        let starts: Vec<Switched> = if settings.parallel {
            use rayon::prelude::*;
            wave.par_iter().filter_map(switch).collect()
        } else {
            wave.iter().filter_map(switch).collect()
        };
        if ctx.monitor.cancelled() {
            return Err(OrbitError::Cancelled);
        }
        // The walks of the wave in its order, a batch at a time: as many as there are
        // branches left to fill (one at a time without parallelism), of starts not already
        // known. A start known when its batch begins is known when its turn comes (the known
        // branches and bifurcations only grow), so its walk, and every walk past the last
        // branch, would only be thrown away (39 % of the switched walks' points on seven
        // cases of A1's onset sample). The branches kept, and so the results, are the same
        // whatever the batches.
        let mut next = 0;
        while next < starts.len() && branches.len() < settings.max_branches {
            let slots = if settings.parallel {
                settings.max_branches - branches.len()
            } else {
                1
            };
            let mut batch = Vec::new();
            let mut end = next;
            while end < starts.len() && batch.len() < slots {
                if !already_known(&starts[end], &branches, &bifurcations, &ctx, settings) {
                    batch.push(end);
                }
                end += 1;
            }
            let run = |&j: &usize| {
                (
                    j,
                    ctx.walk(starts[j].first.clone(), usize::MAX, settings.max_points),
                )
            };
            // By start index: a walk of the batch whose branch an earlier one of the batch
            // turned out to hold is left unused.
            let mut walks: std::collections::BTreeMap<usize, Walk> = if settings.parallel {
                use rayon::prelude::*;
                batch.par_iter().map(run).collect()
            } else {
                batch.iter().map(run).collect()
            };
            if ctx.monitor.cancelled() || walks.values().any(|w| w.end == EndReason::Cancelled) {
                return Err(OrbitError::Cancelled);
            }
            for j in next..end {
                if branches.len() >= settings.max_branches {
                    break;
                }
                let Switched {
                    bif_index, kind, ..
                } = starts[j];
                // A branch already known is not added twice: the loop joining two
                // pitchforks is reached from both, and a branch switched to earlier already
                // met this bifurcation (a located point of it at the same value).
                if already_known(&starts[j], &branches, &bifurcations, &ctx, settings) {
                    bifurcations[bif_index]
                        .detail
                        .push_str("; its branch is already known");
                    continue;
                }
                // Its walk is in the batch (it was not known when the batch began); walked
                // here should that ever not hold.
                let walk = match walks.remove(&j) {
                    Some(w) => w,
                    None => run(&j).1,
                };
                if walk.end == EndReason::Cancelled {
                    return Err(OrbitError::Cancelled);
                }
                let origin = match kind {
                    BifurcationKind::PeriodDoubling => BranchOrigin::PeriodDoubling {
                        parent: bifurcations[bif_index].branch,
                        value: bifurcations[bif_index].value,
                    },
                    _ => BranchOrigin::SymmetryBreaking {
                        parent: bifurcations[bif_index].branch,
                        value: bifurcations[bif_index].value,
                    },
                };
                let id = branches.len();
                bifurcations[bif_index].started = Some(id);
                branches.push(Branch {
                    id,
                    origin,
                    points: walk.points,
                    ends: vec![walk.end],
                });
                let found: Vec<Found> = walk
                    .found
                    .into_iter()
                    .map(|mut f| {
                        f.bif.branch = id;
                        f
                    })
                    .collect();
                record(&mut branches, id, found, &mut bifurcations, &mut queue);
                if kind == BifurcationKind::SymmetryBreaking
                    && branches.len() < settings.max_branches
                {
                    if let Some(R) = &ctx.sym {
                        let mirror = mirror_branch(&branches[id], R, branches.len());
                        let mid = mirror.id;
                        let copies: Vec<Bifurcation> = bifurcations
                            .iter()
                            .filter(|b| b.branch == id)
                            .map(|b| Bifurcation {
                                branch: mid,
                                orbit: mirror_orbit(&b.orbit, R),
                                started: None,
                                ..b.clone()
                            })
                            .collect();
                        branches.push(mirror);
                        bifurcations.extend(copies);
                    }
                }
            }
            next = end;
        }
        if branches.len() >= settings.max_branches {
            break;
        }
    }
    Ok(Exploration {
        branches,
        bifurcations,
    })
}

/// The first orbit of a branch switched to at a bifurcation, before its walk.
struct Switched {
    /// Index of the bifurcation in the exploration's list.
    bif_index: usize,
    kind: BifurcationKind,
    first: Solved,
    /// `first` as a branch point (a walk's first point).
    point: BranchPoint,
}

/// Whether a switch's branch is known already: another branch met its bifurcation (a located
/// point at the same value, within 1e-6 of the range), or a switched branch holds its first
/// orbit. Both only grow with the exploration.
fn already_known<F: Family>(
    start: &Switched,
    branches: &[Branch],
    bifurcations: &[Bifurcation],
    ctx: &Ctx<'_, F>,
    settings: &ContinuationSettings,
) -> bool {
    let value = bifurcations[start.bif_index].value;
    let parent = bifurcations[start.bif_index].branch;
    let tol = 1e-6 * settings.range();
    let sym = ctx.sym.as_ref();
    bifurcations
        .iter()
        .any(|b| b.branch != parent && (b.value - value).abs() <= tol)
        || branches
            .iter()
            .skip(1)
            .any(|b| b.points.iter().any(|q| same_orbit(&start.point, q, sym)))
}

/// Adds a branch's bifurcations and its end records; queues the switchable ones.
fn record(
    branches: &mut [Branch],
    id: usize,
    found: Vec<Found>,
    bifurcations: &mut Vec<Bifurcation>,
    queue: &mut Vec<(usize, Found)>,
) {
    for f in found {
        let idx = bifurcations.len();
        bifurcations.push(f.bif.clone());
        if matches!(
            f.bif.kind,
            BifurcationKind::PeriodDoubling | BifurcationKind::SymmetryBreaking
        ) {
            queue.push((idx, f));
        }
    }
    let b = &branches[id];
    let ends: Vec<(usize, &EndReason)> = match b.ends.len() {
        2 => vec![(0, &b.ends[0]), (b.points.len() - 1, &b.ends[1])],
        _ => b.ends.iter().map(|e| (b.points.len() - 1, e)).collect(),
    };
    for (i, e) in ends {
        if *e == EndReason::ClosedLoop {
            continue;
        }
        let p = &b.points[i];
        bifurcations.push(Bifurcation {
            kind: BifurcationKind::BranchEnd,
            value: p.value,
            branch: id,
            orbit: p.orbit.clone(),
            multiplier: None,
            uncertainty: 0.0,
            detail: match e {
                EndReason::ParameterBound => "parameter bound".into(),
                EndReason::MaxPoints => "max_points reached".into(),
                EndReason::ClosedLoop => "closed loop".into(),
                EndReason::StepFailed(why) => format!("the walk stopped: {why}"),
                EndReason::NonSmooth(why) => format!("non-smooth end: {why}"),
                EndReason::Cancelled => "cancelled".into(),
            },
            started: None,
            step: None,
            step_fraction: None,
        });
    }
}

/// Every orbit of `branch` at parameter `value`, solved exactly there (Newton at fixed
/// parameter from the linear interpolation of the two branch points around it): one per
/// passage of the branch through `value` (several after folds), in branch order.
pub fn solve_on_branch<F: Family>(
    family: &F,
    branch: &Branch,
    value: f64,
    settings: &ShootingSettings,
) -> Result<Vec<Orbit>, OrbitError> {
    let mut out: Vec<Orbit> = Vec::new();
    let sys = family.system(value).map_err(family_err(value))?;
    for pair in branch.points.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        let (lo, hi) = (a.value.min(b.value), a.value.max(b.value));
        if !(value >= lo && value <= hi) || a.orbit.states.len() != b.orbit.states.len() {
            continue;
        }
        let u = if hi > lo {
            (value - a.value) / (b.value - a.value)
        } else {
            0.0
        };
        let states: Vec<Vec<f64>> = a
            .orbit
            .states
            .iter()
            .zip(&b.orbit.states)
            .map(|(x, y)| x.iter().zip(y).map(|(x, y)| x + u * (y - x)).collect())
            .collect();
        let period = a.orbit.period + u * (b.orbit.period - a.orbit.period);
        let mut fm = FlowMap::new(&sys, settings.dt(period), settings.divergence_bound())?;
        let phase = phase_at(&fm, &states[0])?;
        let orbit = newton(&mut fm, states, period, &phase, settings)?;
        // The same orbit reached from two neighbouring pairs (value at a point) counts once.
        let scale = state_scale(&orbit.states, &orbit.crossings);
        let dup = out.iter().any(|o| {
            (o.period - orbit.period).abs() < 1e-8 * orbit.period
                && o.crossings.len() == orbit.crossings.len()
                && o.states[0]
                    .iter()
                    .zip(&orbit.states[0])
                    .enumerate()
                    .all(|(k, (p, q))| ((p - q) / scale[k]).abs() < 1e-6)
        });
        if !dup {
            out.push(orbit);
        }
    }
    Ok(out)
}
