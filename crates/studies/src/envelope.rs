//! Freeplay-envelope queries on the LCO branches of an airspeed continuation (issue 28,
//! beyond the thesis): the **onset speed** (the lowest speed with a Floquet-stable LCO), the
//! **stable amplitude** at a speed, the **trigger amplitude** (the unstable LCO that bounds the
//! stable one's basin, or "any disturbance" where the equilibrium itself is unstable), and the
//! stability of the equilibrium inside the gaps.
//!
//! These are the one set of branch queries behind the `map` with an inner `lco-continuation`
//! and the `freeplay-allowable` analysis: both read the branches through these functions and
//! nothing else. They work on plain branch data ([`BranchOrbit`], [`Located`]) in the user's
//! units, so that a stored or merged record gives the same answer as a fresh run.
//!
//! The amplitude of an orbit is half its peak-to-peak excursion on the hinge DOF,
//! `(max − min)/2` (for a symmetric orbit its maximum), in that DOF's unit.

use crate::sweep::{Case, SweepError};

/// One orbit of a branch: its airspeed, its amplitude on the hinge DOF and its Floquet
/// stability.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BranchOrbit {
    /// Airspeed [m/s].
    pub speed: f64,
    /// Half the peak-to-peak excursion of the hinge DOF (its unit).
    pub amplitude: f64,
    /// Every nontrivial Floquet multiplier inside the unit circle.
    pub stable: bool,
}

/// A bifurcation located on a branch (as `orbits` reports it).
#[derive(Debug, Clone, PartialEq)]
pub struct Located {
    /// Its kind's name (`fold`, `neimark-sacker`, `period-doubling`, …).
    pub kind: String,
    /// Its airspeed [m/s].
    pub speed: f64,
    /// The branch it is on.
    pub branch: usize,
    /// The width of its final bracket [m/s].
    pub uncertainty: f64,
    /// The step of the branch it lies in: between its orbits `step` and `step + 1`
    /// (`orbits::Bifurcation::step`); `None`: not known, matched by speed
    /// alone.
    pub step: Option<usize>,
    /// Where in that step, as the fraction of its arclength from orbit `step`
    /// (`orbits::Bifurcation::step_fraction`); `None`: ordered by speed.
    pub step_fraction: Option<f64>,
}

/// Where the lowest stable LCO begins, and what ends stability there.
#[derive(Debug, Clone, PartialEq)]
pub struct Onset {
    /// The onset speed [m/s].
    pub speed: f64,
    /// `fold`, `neimark-sacker`, `period-doubling`, … (the located bifurcation where the
    /// stable segment begins); `range-bound` when the stable segment reaches the lower end of
    /// the continuation's range (the onset is at or below it); `branch-end` when the branch
    /// stopped there for another reason (its point budget, a failed step); `between-points`
    /// when stability changes between two points with no located bifurcation between them.
    pub kind: String,
    /// How far the onset may be off [m/s] (the bifurcation's bracket, or half the gap
    /// between the two points of `between-points`; 0 at a range bound).
    pub uncertainty: f64,
    /// The branch of the stable segment.
    pub branch: usize,
}

/// The onset speed: the lowest airspeed of a Floquet-stable orbit over every branch, and what
/// begins the stable segment there (issue 28, item 1). `branches[i]` are the orbits of branch
/// `i` in walk order, `located` its bifurcations, `range_lo` the lower end of the
/// continuation's range. `None`: no stable orbit on any branch.
///
/// The lowest stable point of a segment lies next to an unstable one (stability changes
/// between them, at the located bifurcation whose speed lies between the two: its speed and
/// kind are the onset), or at an end of the branch (`range-bound` at `range_lo`,
/// `branch-end` otherwise), or inside the segment (a turning point of stable orbits, a
/// non-smooth fold: the located bifurcation between its neighbours, or the point itself).
pub fn onset(branches: &[Vec<BranchOrbit>], located: &[Located], range_lo: f64) -> Option<Onset> {
    let mut best: Option<Onset> = None;
    for (b, pts) in branches.iter().enumerate() {
        for (i, p) in pts.iter().enumerate() {
            if !p.stable {
                continue;
            }
            // Only the local minima in speed of the stable points can be the onset.
            let lower = |j: Option<&BranchOrbit>| j.is_none_or(|q| !q.stable || q.speed >= p.speed);
            let (prev, next) = (i.checked_sub(1).and_then(|j| pts.get(j)), pts.get(i + 1));
            if !(lower(prev) && lower(next)) {
                continue;
            }
            // The located bifurcations of the step from `p` to its neighbour `q` (index `j`):
            // those numbered with that step, or, for one without a step, any whose speed lies
            // between the two. Why the step: after a fold the branch passes the same speeds
            // again, and a bifurcation of another passage may lie between the two speeds (A1
            // at δ = 1.22°, C = 0.0036 N m/m, p_R = 0.12: a period doubling at 7.290 m/s on the
            // passage down, between points at 7.03 and 7.41 m/s of the passage up).
            let in_step = |j: usize, q: &BranchOrbit| {
                let (lo, hi) = (q.speed.min(p.speed), q.speed.max(p.speed));
                let step = i.min(j);
                located
                    .iter()
                    .filter(move |l| l.branch == b && l.kind != "branch-end")
                    .filter(move |l| match l.step {
                        Some(s) => s == step,
                        None => l.speed >= lo && l.speed <= hi,
                    })
            };
            let between = |j: usize, q: &BranchOrbit| {
                in_step(j, q).min_by(|x, y| x.speed.total_cmp(&y.speed))
            };
            // From the unstable neighbour `q` to `p` the orbit may cross several bifurcations
            // in one step (A1 at δ = 0.44°, C = 0.0027 N m/m, p_R = 0.82: a Neimark–Sacker
            // point at 9.404 and a period doubling at 9.547 m/s between points at 9.27 and
            // 10.02 m/s); it becomes stable at the last of them on the way to `p`: by their
            // places in the step where known (a fold in the step turns the speed back, so
            // the nearest in speed need not be the last), else the one nearest to `p` in
            // speed.
            let last_crossing = |j: usize, q: &BranchOrbit| {
                // Step `j` ends at `p` when `q` comes first, and starts there otherwise.
                let towards_p = |l: &Located| {
                    let f = l.step_fraction.unwrap_or(0.0);
                    if j < i {
                        f
                    } else {
                        1.0 - f
                    }
                };
                let by_place = in_step(j, q).all(|l| l.step_fraction.is_some());
                in_step(j, q).max_by(|x, y| {
                    if by_place {
                        towards_p(x).total_cmp(&towards_p(y))
                    } else {
                        (y.speed - p.speed)
                            .abs()
                            .total_cmp(&(x.speed - p.speed).abs())
                    }
                })
            };
            let neighbours = [i.checked_sub(1).zip(prev), next.map(|q| (i + 1, q))];
            let unstable_side = neighbours.into_iter().flatten().find(|(_, q)| !q.stable);
            let candidate = match unstable_side {
                Some((j, q)) => match last_crossing(j, q) {
                    Some(l) => Onset {
                        speed: l.speed,
                        kind: l.kind.clone(),
                        uncertainty: l.uncertainty,
                        branch: b,
                    },
                    None => Onset {
                        speed: 0.5 * (p.speed + q.speed),
                        kind: "between-points".into(),
                        uncertainty: 0.5 * (p.speed - q.speed).abs(),
                        branch: b,
                    },
                },
                None if prev.is_none() || next.is_none() => {
                    let at_bound = (p.speed - range_lo).abs() <= 1e-9 * range_lo.abs().max(1.0);
                    Onset {
                        speed: p.speed,
                        kind: if at_bound {
                            "range-bound"
                        } else {
                            "branch-end"
                        }
                        .into(),
                        uncertainty: 0.0,
                        branch: b,
                    }
                }
                None => {
                    let turn = neighbours
                        .into_iter()
                        .flatten()
                        .filter_map(|(j, q)| between(j, q))
                        .min_by(|x, y| x.speed.total_cmp(&y.speed));
                    match turn {
                        Some(l) => Onset {
                            speed: l.speed.min(p.speed),
                            kind: l.kind.clone(),
                            uncertainty: l.uncertainty,
                            branch: b,
                        },
                        None => Onset {
                            speed: p.speed,
                            kind: "turning-point".into(),
                            uncertainty: 0.0,
                            branch: b,
                        },
                    }
                }
            };
            if best.as_ref().is_none_or(|o| candidate.speed < o.speed) {
                best = Some(candidate);
            }
        }
    }
    best
}

/// The stable LCO amplitude at a speed: the largest amplitude among the stable orbits solved
/// exactly at that speed (`orbits` at one speed, e.g. the `report_at` solves of every branch);
/// `None` when none is stable.
pub fn stable_amplitude(orbits_at: &[BranchOrbit]) -> Option<f64> {
    orbits_at
        .iter()
        .filter(|o| o.stable)
        .map(|o| o.amplitude)
        .max_by(f64::total_cmp)
}

/// The stable orbit of largest amplitude over every branch with its speed in `[lo, hi]`
/// (the worst LCO an amplitude limit is checked against); `None` when none is stable there.
pub fn max_stable_amplitude(
    branches: &[Vec<BranchOrbit>],
    lo: f64,
    hi: f64,
) -> Option<BranchOrbit> {
    branches
        .iter()
        .flatten()
        .filter(|o| o.stable && o.speed >= lo && o.speed <= hi && o.amplitude.is_finite())
        .copied()
        .max_by(|x, y| {
            x.amplitude
                .total_cmp(&y.amplitude)
                .then(y.speed.total_cmp(&x.speed))
        })
}

/// The smallest disturbance that can start the stable LCO at one speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Trigger {
    /// The equilibrium is itself unstable: any disturbance grows into an LCO.
    AnyDisturbance,
    /// The amplitude (hinge DOF, its unit) of the unstable LCO bounding the stable one's
    /// basin: the largest unstable amplitude below the stable one.
    Amplitude(f64),
    /// The equilibrium is stable and no unstable orbit below the stable one was found on the
    /// branches (the basin's boundary lies on a branch the continuation did not reach).
    NotFound,
    /// No stable LCO at this speed.
    NoStableLco,
    /// The equilibrium's stability is not known (a steady load moves it off the origin).
    Unknown,
}

impl Trigger {
    /// `any-disturbance`, `amplitude`, `not-found`, `no-stable-lco`, `unknown`.
    pub fn name(self) -> &'static str {
        match self {
            Trigger::AnyDisturbance => "any-disturbance",
            Trigger::Amplitude(_) => "amplitude",
            Trigger::NotFound => "not-found",
            Trigger::NoStableLco => "no-stable-lco",
            Trigger::Unknown => "unknown",
        }
    }

    /// The amplitude of [`Trigger::Amplitude`].
    pub fn amplitude(self) -> Option<f64> {
        match self {
            Trigger::Amplitude(a) => Some(a),
            _ => None,
        }
    }
}

/// The trigger at one speed from the orbits solved exactly there and the stability of the
/// equilibrium (`None`: unknown): "any disturbance" when the equilibrium is unstable, else the
/// largest unstable amplitude below the largest stable one ([`stable_amplitude`]).
pub fn trigger(orbits_at: &[BranchOrbit], equilibrium_stable: Option<bool>) -> Trigger {
    let Some(stable) = stable_amplitude(orbits_at) else {
        return Trigger::NoStableLco;
    };
    match equilibrium_stable {
        None => Trigger::Unknown,
        Some(false) => Trigger::AnyDisturbance,
        Some(true) => orbits_at
            .iter()
            .filter(|o| !o.stable && o.amplitude < stable)
            .map(|o| o.amplitude)
            .max_by(f64::total_cmp)
            .map_or(Trigger::NotFound, Trigger::Amplitude),
    }
}

/// Growth rate above which an eigenvalue of the in-gap system counts as unstable \[1/s\]
/// (far below any structural or aerodynamic rate; the zero stiffness leaves no exact zero
/// root at `V > 0`).
pub const EQUILIBRIUM_GROWTH_TOL: f64 = 1e-9;

/// Whether the equilibrium at the origin is stable at `speed`: every eigenvalue of the linear
/// system inside every gap (thesis Table 4, "inner of all": zero hinge stiffness on every
/// freeplay DOF; Coulomb friction is absent inside a gap, Eq. 2) has `Re λ ≤`
/// [`EQUILIBRIUM_GROWTH_TOL`]. `None` when the model carries a steady load (a preload or a
/// steady angle of attack moves the equilibrium off the origin, possibly out of the gap).
pub fn equilibrium_stable(case: &Case, speed: f64) -> Result<Option<bool>, SweepError> {
    if case.model.has_steady_loads() {
        return Ok(None);
    }
    let dofs: Vec<usize> = case
        .nonlinearities
        .freeplays
        .iter()
        .filter(|f| f.delta_left + f.delta_right > 0.0)
        .map(|f| f.dof)
        .collect();
    let m = case
        .model
        .with_zero_stiffness(&dofs)
        .map_err(|e| SweepError::Integration(e.to_string()))?;
    let a = m
        .dynamic_matrix(speed)
        .map_err(|e| SweepError::Integration(e.to_string()))?;
    let modes =
        dynsys::eigen::eigenpairs(&a, speed).map_err(|e| SweepError::Integration(e.to_string()))?;
    Ok(Some(
        modes.iter().all(|m| m.lambda.re <= EQUILIBRIUM_GROWTH_TOL),
    ))
}

/// The half gap `(δ_L + δ_R)/2` of the freeplay on `dof` [rad or m]; `None` without one.
pub fn half_gap(case: &Case, dof: usize) -> Option<f64> {
    case.nonlinearities
        .freeplays
        .iter()
        .find(|f| f.dof == dof)
        .map(|f| 0.5 * (f.delta_left + f.delta_right))
}
