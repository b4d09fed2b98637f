//! The peak acceleration of a point of the structure over one period of an LCO (issue 28,
//! item 3: an acceptance criterion "a peak acceleration at a point of a wing"; beyond the
//! thesis).
//!
//! The point's displacement is a fixed combination `z = wᵀ u_phys` of the physical DOFs (for a
//! typical section `z = h + (x − ab) α + (x − cb) β` aft of the hinge, the kinematics behind
//! the inertia terms of Eq. 4), so its acceleration is `z̈ = wᵀ T ü`, `ü` the first `n` rows of
//! the state derivative `ẋ = A_r x + b_r` of the region the orbit is in (Eq. 10–11, §5.2
//! Table 4). In each region that is an affine function of the state, `a = g_r·x + h_r`, and
//! its rate `ȧ = g_r·(A_r x + b_r)` is affine too: the extremes of `a` inside a region are
//! the crossings of the hyperplane `ȧ = 0`, located by the exact propagator like the
//! inversion points of §3.3. At a switching `a` may jump (Coulomb friction reverses, a stick
//! phase begins or ends; a freeplay boundary only bends it), so both sides of every switching
//! event are evaluated too. The peak is the largest `|a|` of those, and of the samples of the
//! uniform grid the orbit is integrated on (which only guard the located extremes: the
//! answer does not depend on their number to rounding, a test checks it).

use dynsys::AeroPiecewise;
use henon::{Direction, EventKind, Observer, PiecewiseAffine, Settings, Surface, Switching as _};
use orbits::Orbit;

use crate::continuation::AeroFamily;
use crate::sweep::{Method, SweepError};

/// Default number of uniform samples per period.
pub const DEFAULT_SAMPLES: usize = 256;

/// The peak acceleration of a point over one period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeakAcceleration {
    /// `max |z̈|` over the period [m/s²] (the point's weights' unit per s²).
    pub peak: f64,
    /// The time of the peak after the orbit's first state \[s\].
    pub time: f64,
    /// Extremes located inside regions (`ȧ = 0` crossings) over the period.
    pub located: usize,
}

fn bad(field: &str, value: f64, allowed: &str) -> SweepError {
    SweepError::OutOfRange {
        field: field.into(),
        value,
        allowed: allowed.into(),
    }
}

/// The peak of `|z̈|`, `z = weightsᵀ u_phys` (`weights` per physical DOF, in metres per unit
/// of that DOF: per m, per rad, per modal unit), over one period of `orbit` at parameter `p`;
/// the orbit integrated with the exact propagator on `samples` uniform steps.
///
/// # Errors
/// `weights` not of the model's physical DOF count, or not finite; `samples < 8`; the
/// integrator's errors.
pub fn orbit_peak_acceleration(
    family: &AeroFamily,
    p: f64,
    orbit: &Orbit,
    weights: &[f64],
    samples: usize,
) -> Result<PeakAcceleration, SweepError> {
    let case = family.case_at(p)?;
    let model = &case.model;
    let np = model.n_phys();
    if weights.len() != np {
        return Err(bad(
            "acceleration weights (one per physical DOF)",
            weights.len() as f64,
            &format!("{np} weights"),
        ));
    }
    if let Some(w) = weights.iter().find(|w| !w.is_finite()) {
        return Err(bad("acceleration weight", *w, "finite"));
    }
    if samples < 8 {
        return Err(bad("acceleration samples", samples as f64, ">= 8"));
    }
    let sys = AeroPiecewise::new(model, case.speed, &case.nonlinearities)?;
    let n = model.n();
    let ns = sys.n_states();
    let t = model.basis();
    // z̈ = wᵀ T ü_model: the weights of the model's accelerations (the first n rows of ẋ).
    let c: Vec<f64> = (0..n)
        .map(|j| (0..np).map(|l| weights[l] * t[(l, j)]).sum())
        .collect();
    // Per region: a = g·x + h and its rate ȧ = j·x + k.
    let mut rows = Vec::with_capacity(sys.n_regions());
    let mut observers = Vec::new();
    let mut observed_region = Vec::new();
    for r in 0..sys.n_regions() {
        let a = sys.matrix(r);
        let b = sys.offset(r);
        let g: Vec<f64> = (0..ns)
            .map(|k| (0..n).map(|i| c[i] * a[(i, k)]).sum())
            .collect();
        let h: f64 = (0..n).map(|i| c[i] * b[i]).sum();
        let jr: Vec<f64> = (0..ns)
            .map(|k| (0..ns).map(|m| g[m] * a[(m, k)]).sum())
            .collect();
        let kr: f64 = (0..ns).map(|m| g[m] * b[m]).sum();
        if jr.iter().any(|v| *v != 0.0) {
            observers.push(Observer::section(
                Surface::linear(jr, -kr)?,
                Direction::Both,
            ));
            observed_region.push(r);
        }
        rows.push((g, h));
    }
    let accel = |r: usize, x: &[f64]| -> f64 {
        let (g, h) = &rows[r];
        g.iter().zip(x).map(|(a, b)| a * b).sum::<f64>() + h
    };
    let settings = Settings::new(orbit.period / samples as f64, orbit.period)?.with_sampling(1);
    let out =
        crate::sweep::integrate(&sys, Method::Exact, &orbit.states[0], &settings, &observers)?;
    let mut best = PeakAcceleration {
        peak: 0.0,
        time: 0.0,
        located: 0,
    };
    let take = |v: f64, time: f64, best: &mut PeakAcceleration| {
        if v.abs() > best.peak {
            best.peak = v.abs();
            best.time = time;
        }
    };
    for s in &out.samples {
        take(accel(s.region, &s.x), s.t, &mut best);
    }
    let mut region = out.samples.first().map_or(out.region, |s| s.region);
    for e in &out.events {
        match e.kind {
            EventKind::Switch { from, to, .. } => {
                take(accel(from, &e.x), e.t, &mut best);
                take(accel(to, &e.x), e.t, &mut best);
                region = to;
            }
            EventKind::Observed { observer, .. } => {
                // Only the surface of the region the orbit is in is its extremum.
                if observed_region.get(observer) == Some(&region) {
                    best.located += 1;
                    take(accel(region, &e.x), e.t, &mut best);
                }
            }
        }
    }
    if !best.peak.is_finite() {
        return Err(SweepError::Integration(format!(
            "the peak acceleration over the orbit at {p} is not finite"
        )));
    }
    Ok(best)
}
