//! Step control along one branch: adaptive arclength steps (halved on a failed corrector,
//! grown after easy ones), landings on the parameter bounds, the end of a closed loop, and the
//! budget a walk shares with the other direction of the start branch. Separate from the
//! corrector and the bifurcation checks, which it calls once per step.

use super::bifurcation::{same_cycle, Found};
use super::corrector::{dist_w, weighted};
use super::{BranchPoint, Ctx, EndReason, Family, Solved, Y};
use crate::flow::dot;

impl<F: Family> Ctx<'_, F> {
    /// Follows the branch from `start` along its tangent until it ends or holds `budget`
    /// points.
    pub(super) fn walk(&self, start: Solved, branch: usize, budget: usize) -> Walk {
        let out = Walk {
            points: vec![self.point(&start)],
            found: Vec::new(),
            end: EndReason::MaxPoints,
            state: None,
        };
        let state = WalkState {
            prev: start.clone(),
            first: start,
            ds: self.s.ds.1,
            stalled: 0,
            branch,
        };
        self.walk_on(out, state, budget)
    }

    /// Numbers the bifurcations found from `before` on with the step from the walk's last
    /// point `prev` to `next`, and each with its fraction of that step's arclength
    /// (`⟨t, y − y_prev⟩_w / ⟨t, y_next − y_prev⟩_w`, the measure of the arclength condition;
    /// `y` the located orbit).
    fn number_steps(&self, out: &mut Walk, before: usize, prev: &Solved, next: &Solved) {
        if out.found.len() == before {
            return;
        }
        let step = out.points.len() - 1;
        let w = self.weights(&prev.y, &self.scale_of(prev));
        let tw = weighted(&prev.tangent, &w);
        let base = prev.y.flat();
        let along = |y: &Y| {
            let d: Vec<f64> = y.flat().iter().zip(&base).map(|(a, b)| a - b).collect();
            dot(&tw, &d)
        };
        let total = along(&next.y);
        for f in &mut out.found[before..] {
            let y = Y {
                states: f.bif.orbit.states.clone(),
                period: f.bif.orbit.period,
                p: f.bif.value,
            };
            let s = along(&y) / total;
            f.bif.step = Some(step);
            f.bif.step_fraction = s.is_finite().then(|| s.clamp(0.0, 1.0));
        }
    }

    /// Whether the step from `prev` to `next` has a fold (the tangent's `p` entry changes
    /// sign) and a change of the number of unstable multipliers by two or more: more than the
    /// fold's one. (No change is not taken as a sign: at the folds of the LPW section the
    /// critical multiplier stays at 1 + 1e-6 on both sides, next to the trivial one, and
    /// splitting such a step reported a spurious branch point beside the fold.)
    ///
    /// Only a smooth fold: where the switching sequence changes too, the branch may turn back
    /// at a grazing, its multipliers jump there, and shorter steps cannot pass the kink (A1's
    /// onset map, δ = 0.25°, C = 0.004 N m/m: a period-doubled branch ended at 8.90 m/s,
    /// where it had gone on to 10.58 m/s).
    fn hides_a_crossing(&self, prev: &Solved, next: &Solved) -> bool {
        let sgn = |s: &Solved| s.tangent[s.tangent.len() - 1] > 0.0;
        sgn(prev) != sgn(next)
            && same_cycle(&prev.signature, &next.signature)
            && prev.orbit.n_unstable().abs_diff(next.orbit.n_unstable()) >= 2
    }

    /// Adds a point to a walk and tells the monitor.
    fn push(&self, out: &mut Walk, s: &Solved) {
        out.points.push(self.point(s));
        self.monitor.point(s.y.p);
    }

    /// Goes on with a walk from `state` until it ends or holds `budget` points (a walk that
    /// stops at its budget keeps its state, to go on with a budget another walk left).
    pub(super) fn walk_on(&self, mut out: Walk, state: WalkState, budget: usize) -> Walk {
        let (ds_min, _, ds_max) = self.s.ds;
        let WalkState {
            mut prev,
            first,
            mut ds,
            mut stalled,
            branch,
        } = state;
        loop {
            if self.monitor.cancelled() {
                out.end = EndReason::Cancelled;
                return out;
            }
            if out.points.len() >= budget {
                out.end = EndReason::MaxPoints;
                out.state = Some(WalkState {
                    prev,
                    first,
                    ds,
                    stalled,
                    branch,
                });
                return out;
            }
            let t = &prev.tangent;
            let p_pred = prev.y.p + ds * t[t.len() - 1];
            // A ray of a homogeneous family ends at p = 0 (the orbit shrinks to the origin):
            // it is landed on there exactly, as a bound.
            let through_zero = self.homogeneous
                && prev.y.p != 0.0
                && p_pred * prev.y.p <= 0.0
                && self.s.lo() <= 0.0
                && self.s.hi() >= 0.0;
            if p_pred > self.s.hi() || p_pred < self.s.lo() || through_zero {
                // Land on the bound: a step of exactly the remaining parameter distance.
                let bound = if through_zero {
                    0.0
                } else if p_pred > self.s.hi() {
                    self.s.hi()
                } else {
                    self.s.lo()
                };
                if (prev.y.p - bound).abs() <= 1e-12 * self.s.range() {
                    out.end = EndReason::ParameterBound;
                    return out;
                }
                match self.fixed(&prev, bound) {
                    Ok(last) => {
                        let before = out.found.len();
                        let found = self.check_step(&prev, &last, None, branch, &mut out.found);
                        self.number_steps(&mut out, before, &prev, &last);
                        if let Some((at, end)) = found {
                            if let Some(at) = at.filter(|a| a.y != prev.y) {
                                self.push(&mut out, &at);
                            }
                            out.end = end;
                            return out;
                        }
                        self.push(&mut out, &last);
                        out.end = if bound == self.s.lo() || bound == self.s.hi() {
                            EndReason::ParameterBound
                        } else {
                            EndReason::NonSmooth(
                                "the branch is a ray of a homogeneous family: the orbit shrinks to the origin at parameter 0".into(),
                            )
                        };
                        return out;
                    }
                    Err(e) => {
                        ds *= 0.5;
                        if ds < ds_min {
                            out.end = EndReason::StepFailed(format!(
                                "no landing on the parameter bound {bound} converged, down to the smallest step ({ds_min}): {e}"
                            ));
                            return out;
                        }
                        continue;
                    }
                }
            }
            match self.at(&prev, ds) {
                Err(e) => {
                    ds *= 0.5;
                    if ds < ds_min {
                        out.end = EndReason::StepFailed(format!(
                            "no step converged near {}, down to the smallest step ({ds_min}): {e}",
                            prev.y.p
                        ));
                        return out;
                    }
                }
                Ok(next) => {
                    let w = self.weights(&prev.y, &self.scale_of(&prev));
                    let dist = dist_w(&next.y, &prev.y, &w);
                    if dist > 3.0 * ds || dot(&next.tangent, &weighted(&prev.tangent, &w)) < 0.0 {
                        // Jumped to another branch, or turned back: shorter step.
                        ds *= 0.5;
                        if ds < ds_min {
                            out.end = EndReason::StepFailed(format!(
                                "the corrector left the branch near {} at every step down to the smallest ({ds_min})",
                                prev.y.p
                            ));
                            return out;
                        }
                        continue;
                    }
                    // A fold takes one multiplier through +1. A step with a fold in which the
                    // number of unstable multipliers changes by two or more holds a second
                    // crossing, which the fold's location would hide (A1 at δ = 0.25°,
                    // C = 0.004 N m/m, p_R = 0.09: a fold at 15.458 and a period doubling at
                    // 15.603 m/s in one step, 2 -> 0 unstable): shorter steps until they
                    // separate, down to `SPLIT_MIN`.
                    if ds > SPLIT_MIN && self.hides_a_crossing(&prev, &next) {
                        ds *= 0.5;
                        continue;
                    }
                    let before = out.found.len();
                    let found = self.check_step(&prev, &next, Some(ds), branch, &mut out.found);
                    self.number_steps(&mut out, before, &prev, &next);
                    if let Some((at, end)) = found {
                        if let Some(at) = at {
                            self.push(&mut out, &at);
                        }
                        out.end = end;
                        return out;
                    }
                    // A bifurcation located again at the value of one already found on this
                    // walk is the same point seen twice (multipliers flickering about the
                    // unit circle at a degenerate point): drop it, and stop a walk that
                    // keeps finding it.
                    let tol = 1e-7 * self.s.range();
                    let mut repeats = 0;
                    let mut k = before;
                    while k < out.found.len() {
                        let f = &out.found[k].bif;
                        let seen = out.found[..before]
                            .iter()
                            .any(|g| g.bif.kind == f.kind && (g.bif.value - f.value).abs() <= tol);
                        if seen {
                            out.found.remove(k);
                            repeats += 1;
                        } else {
                            k += 1;
                        }
                    }
                    // Stalled: the same bifurcation found again, or a step at the smallest size,
                    // at 8 steps in a row. (A walk in small steps that converge is not stalled:
                    // a threshold of 1e3 ds_min ended the Goland wing's branch, every point
                    // stable and converged, at 102.553 and 122.553 m/s, issue 24.)
                    let at_min = ds <= ds_min * (1.0 + 1e-12);
                    stalled = if repeats > 0 || at_min {
                        stalled + 1
                    } else {
                        0
                    };
                    self.push(&mut out, &next);
                    if stalled >= 8 {
                        out.end = EndReason::StepFailed(if repeats > 0 {
                            format!(
                                "stalled at a degenerate point near {}: the same bifurcation was found again at {stalled} steps in a row (multipliers flickering about the unit circle)",
                                next.y.p
                            )
                        } else {
                            format!(
                                "stalled near {}: {stalled} steps in a row at the smallest step ({ds_min}), each needing more than 3 corrector iterations",
                                next.y.p
                            )
                        });
                        return out;
                    }
                    if out.points.len() > 3 {
                        let wf = self.weights(&first.y, &self.scale_of(&first));
                        // Only through the first point: a test against every earlier point
                        // also closed walks that pass near their own path (it cut A1's
                        // branch before its fold at 38 m/s).
                        if passes_near(&prev.y, &next.y, &first.y, &wf, ds)
                            && dot(&next.tangent, &weighted(&first.tangent, &wf)) > 0.0
                        {
                            out.end = EndReason::ClosedLoop;
                            return out;
                        }
                    }
                    // Step control by the corrector's iterations and by how far it moved the
                    // predicted point (relative to the step: about half the branch's curvature
                    // times the step). Why both: a large model's corrector can take 3–4
                    // iterations at any step (its last iteration only takes the residual from
                    // round-off near the tolerance to below it: the Goland wing, 117 states),
                    // and by the count alone its steps never grew from 1e-3 (0.027 m/s).
                    // A corrector that moved the prediction by under 1 % of the step is on a
                    // nearly straight branch: the step may grow.
                    let predicted = prev.y.axpy(ds, &prev.tangent);
                    let drift = dist_w(&next.y, &predicted, &w) / ds;
                    ds = match next.iterations {
                        0..=2 => (ds * 1.5).min(ds_max),
                        _ if drift < 0.01 => (ds * 1.5).min(ds_max),
                        3 => ds,
                        _ => (ds * 0.6).max(ds_min),
                    };
                    prev = next;
                }
            }
        }
    }
}

pub(super) struct Walk {
    pub(super) points: Vec<BranchPoint>,
    pub(super) found: Vec<Found>,
    pub(super) end: EndReason,
    /// Where a walk that used its budget stopped, to go on from.
    pub(super) state: Option<WalkState>,
}

/// The smallest step (scaled arclength) that is halved to separate a fold from another
/// multiplier crossing in the same step (`Ctx::hides_a_crossing`): about nine halvings from
/// the largest step. Below it the step is taken as it is and the fold alone is located.
const SPLIT_MIN: f64 = 1e-4;

/// What a walk needs to go on.
pub(super) struct WalkState {
    prev: Solved,
    /// The walk's first point (closed loops pass through it).
    first: Solved,
    ds: f64,
    stalled: usize,
    branch: usize,
}

/// Whether the step from `a` to `b` passes within a fraction of a step of `c`: the distance
/// from `c` to the chord `ab`, where the foot of the perpendicular lies on it, or to `b`.
/// Why not only `|b − c|`: a loop returns through its first point at an arbitrary phase of a
/// step, so the point nearest to it may be almost a step away.
fn passes_near(a: &Y, b: &Y, c: &Y, w: &[f64], ds: f64) -> bool {
    let (fa, fb, fc) = (a.flat(), b.flat(), c.flat());
    let d: Vec<f64> = fb
        .iter()
        .zip(&fa)
        .zip(w)
        .map(|((b, a), w)| (b - a) / w)
        .collect();
    let e: Vec<f64> = fc
        .iter()
        .zip(&fa)
        .zip(w)
        .map(|((c, a), w)| (c - a) / w)
        .collect();
    let dd = dot(&d, &d);
    let s = if dd > 0.0 { dot(&e, &d) / dd } else { 1.0 };
    if !(0.0..=1.0).contains(&s) {
        return dist_w(b, c, w) < 0.5 * ds;
    }
    let off = e
        .iter()
        .zip(&d)
        .map(|(e, d)| (e - s * d).powi(2))
        .sum::<f64>()
        .sqrt();
    off < 0.1 * dd.sqrt().max(ds)
}
