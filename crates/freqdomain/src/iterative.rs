//! The iterative ELT for freeplay with Coulomb friction on the same DOF (thesis §4.2.2,
//! Eq. 20, Fig. 24–25, steps 1–9; results §4.3 Fig. 33–35).
//!
//! For each `p = k̂/k`: `U₁ = δ·Ū₁(p)` (Eq. 16, step 1). The friction DF (Eq. 20) needs the LCO
//! frequency, which is an output of the eigenvalue analysis: starting from a guess `ω⁰` (the
//! frequency of the next crossing of the friction-free linear equivalent system, step 3), the
//! equivalent damping `d̂(ω)` is put on the DOF ([`AeroelasticModel::with_hinge_damping`],
//! added to its nominal damping), the airspeed is scanned in steps `ΔV` from `V₀` until a
//! `g = 0` crossing (steps 6–8, each crossing refined in V as in the classic ELT), and
//! `ω ← 2πf_{g=0}` until `|2πf_{g=0} − ω| < ε` (step 9). A non-converged crossing restarts the
//! scan at `V_i − 2ΔV` (never below the last converged crossing); after convergence the scan
//! continues above the converged crossing with `ω = ω⁰`. The iteration count is bounded and a
//! crossing that did not converge is reported as such ([`IterativePoint::converged`]).
//!
//! Reported per converged point: `(V, f, d̂, ξ_eq)` with `ξ_eq = d̂/(4π I f)` (Fig. 34).

use std::f64::consts::PI;

use rayon::prelude::*;

use dynsys::{AeroelasticModel, Crossing, Direction, SweepSettings};

use crate::df::{amplitude_ratio, damping_ratio, friction_damping};
use crate::elt::{nominal_stiffness, uniform_p, DEFAULT_P_COUNT};
use crate::error::{out_of_range, FreqError};

/// Grid steps `ΔV` per chunk of the forward scan (steps 6–8 stop at the first crossing).
const CHUNK_STEPS: usize = 8;

/// Settings of the iterative ELT.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct IterativeSettings {
    /// Physical DOF with freeplay and friction.
    pub dof: usize,
    /// Freeplay half gap `δ > 0` [rad or m].
    pub delta: f64,
    /// Friction torque `C ≥ 0` [N m/m].
    pub torque: f64,
    /// Values of `p`, in `(0, 1)`.
    pub p_values: Vec<f64>,
    /// `V_sta` [m/s].
    pub v_start: f64,
    /// `V_sto` [m/s].
    pub v_stop: f64,
    /// Scan step `ΔV` [m/s].
    pub dv: f64,
    /// Frequency tolerance `ε` of step 9 [rad/s].
    pub omega_tol: f64,
    /// Largest number of frequency updates per crossing.
    pub max_iter: usize,
    /// Crossing refinement tolerance [m/s].
    pub speed_tol: f64,
    /// Inertia of the DOF for `ξ_eq` [kg m²/m]; `None` reads it from a physical model.
    pub inertia: Option<f64>,
    /// Nominal viscous damping of the DOF, to which `d̂` is added; `None` reads it from a
    /// physical model.
    pub nominal_damping: Option<f64>,
    /// Analyse the `p` values in parallel (identical results).
    pub parallel: bool,
}

impl IterativeSettings {
    /// Defaults: [`DEFAULT_P_COUNT`] uniform `p`, `ε = 1e-6` rad/s, 50 iterations, crossings
    /// refined to 1e-6 m/s, inertia and nominal damping read from the model.
    pub fn new(dof: usize, delta: f64, torque: f64, v_start: f64, v_stop: f64, dv: f64) -> Self {
        Self {
            dof,
            delta,
            torque,
            p_values: uniform_p(DEFAULT_P_COUNT),
            v_start,
            v_stop,
            dv,
            omega_tol: 1e-6,
            max_iter: 50,
            speed_tol: 1e-6,
            inertia: None,
            nominal_damping: None,
            parallel: true,
        }
    }

    /// Checks every field.
    ///
    /// # Errors
    /// [`FreqError::OutOfRange`] naming the field.
    pub fn validate(&self) -> Result<(), FreqError> {
        if !(self.delta.is_finite() && self.delta > 0.0) {
            return Err(out_of_range("delta", self.delta, "finite delta > 0"));
        }
        if !(self.torque.is_finite() && self.torque >= 0.0) {
            return Err(out_of_range("torque", self.torque, "finite C >= 0 N m/m"));
        }
        for &p in &self.p_values {
            if !(p.is_finite() && p > 0.0 && p < 1.0) {
                return Err(out_of_range("p_values", p, "0 < p < 1"));
            }
        }
        if !(self.v_start.is_finite() && self.v_start >= 0.0) {
            return Err(out_of_range(
                "v_start",
                self.v_start,
                "finite V_sta >= 0 m/s",
            ));
        }
        if !(self.v_stop.is_finite() && self.v_stop > self.v_start) {
            return Err(out_of_range(
                "v_stop",
                self.v_stop,
                format!("V_sto > V_sta = {}", self.v_start),
            ));
        }
        if !(self.dv.is_finite() && self.dv > 0.0 && self.dv < self.v_stop - self.v_start) {
            return Err(out_of_range("dv", self.dv, "0 < dV < V_sto − V_sta"));
        }
        if !(self.omega_tol.is_finite() && self.omega_tol > 0.0) {
            return Err(out_of_range(
                "omega_tol",
                self.omega_tol,
                "finite eps > 0 rad/s",
            ));
        }
        if self.max_iter == 0 {
            return Err(out_of_range("max_iter", 0.0, "max_iter >= 1"));
        }
        if !(self.speed_tol.is_finite() && self.speed_tol > 0.0) {
            return Err(out_of_range(
                "speed_tol",
                self.speed_tol,
                "finite tol > 0 m/s",
            ));
        }
        if let Some(i) = self.inertia.filter(|i| !(i.is_finite() && *i > 0.0)) {
            return Err(out_of_range("inertia", i, "finite I > 0"));
        }
        if let Some(d) = self
            .nominal_damping
            .filter(|d| !(d.is_finite() && *d >= 0.0))
        {
            return Err(out_of_range("nominal_damping", d, "finite d >= 0"));
        }
        Ok(())
    }
}

/// One marginally stable condition found by the iteration.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct IterativePoint {
    /// `p = k̂/k`.
    pub p: f64,
    /// `U₁` [unit of δ].
    pub u1: f64,
    /// `V_{g=0}` [m/s].
    pub speed: f64,
    /// `f_{g=0}` [Hz].
    pub freq_hz: f64,
    /// Direction of the crossing with increasing V.
    pub direction: Direction,
    /// `d̂` of Eq. 20 at the final frequency [N m s/rad/m].
    pub d_hat: f64,
    /// `ξ_eq = d̂/(4π I f)`.
    pub xi_eq: f64,
    /// Frequency updates used.
    pub iterations: usize,
    /// Whether `|2πf − ω| < ε` was reached within the iteration limit.
    pub converged: bool,
}

/// Result of an iterative ELT run.
#[derive(Debug, Clone, PartialEq)]
pub struct IterativeElt {
    /// The settings used.
    pub settings: IterativeSettings,
    /// The points of each `p` (parallel to `settings.p_values`), in scan order.
    pub per_p: Vec<Vec<IterativePoint>>,
}

impl IterativeElt {
    /// Every point of every `p`.
    pub fn points(&self) -> impl Iterator<Item = &IterativePoint> {
        self.per_p.iter().flatten()
    }

    /// Number of crossings whose iteration did not converge.
    pub fn n_unconverged(&self) -> usize {
        self.points().filter(|q| !q.converged).count()
    }
}

/// Whether the basis of `model` is the identity (a physical model).
fn is_physical(model: &AeroelasticModel) -> bool {
    let t = model.basis();
    t.nrows() == t.ncols()
        && (0..t.nrows())
            .all(|i| (0..t.ncols()).all(|j| t[(i, j)] == if i == j { 1.0 } else { 0.0 }))
}

/// The first refined crossing strictly above `floor` found by scanning `[v0, v_stop]` in
/// chunks of [`CHUNK_STEPS`] steps.
fn first_crossing(
    model: &AeroelasticModel,
    v0: f64,
    floor: f64,
    s: &IterativeSettings,
) -> Result<Option<Crossing>, FreqError> {
    let mut a = v0;
    while a < s.v_stop - 1e-12 {
        let b = (a + CHUNK_STEPS as f64 * s.dv).min(s.v_stop);
        let n = (((b - a) / s.dv).round() as usize).max(1) + 1;
        let fa = model.flutter_analysis(&SweepSettings::new(a, b, n), s.speed_tol)?;
        if let Some(c) = fa.crossings.into_iter().find(|c| c.speed > floor) {
            return Ok(Some(c));
        }
        a = b;
    }
    Ok(None)
}

fn analyse_p(
    model: &AeroelasticModel,
    k: f64,
    d0: f64,
    inertia: f64,
    p: f64,
    s: &IterativeSettings,
) -> Result<Vec<IterativePoint>, FreqError> {
    let l = s.dof;
    let u1 = s.delta * amplitude_ratio(p)?; // step 1
    let mp = model.with_hinge_stiffness(l, p * k)?;
    let mut out = Vec::new();
    let mut v0 = s.v_start; // step 2
    let mut floor = f64::NEG_INFINITY;
    // Step index of the grid speed at or just above v: V_i of the thesis.
    let grid_above = |v: f64| {
        let i = ((v - s.v_start) / s.dv).ceil();
        (s.v_start + i * s.dv).min(s.v_stop)
    };
    // Step 3: ω⁰ from the next crossing of the friction-free linear equivalent system.
    while let Some(c0) = first_crossing(&mp, v0, floor, s)? {
        let mut omega = 2.0 * PI * c0.freq_hz; // step 4
        let mut iterations = 0;
        let mut scan_from = v0;
        let point = loop {
            let d_hat = friction_damping(s.torque, u1, omega, s.delta)?; // step 5
            let md = mp.with_hinge_damping(l, d0 + d_hat)?;
            // Steps 6–8.
            let Some(c) = first_crossing(&md, scan_from, floor, s)? else {
                break None;
            };
            iterations += 1;
            let w = 2.0 * PI * c.freq_hz;
            let converged = (w - omega).abs() < s.omega_tol; // step 9
            if converged || iterations >= s.max_iter {
                break Some(IterativePoint {
                    p,
                    u1,
                    speed: c.speed,
                    freq_hz: c.freq_hz,
                    direction: c.direction,
                    d_hat,
                    xi_eq: damping_ratio(d_hat, inertia, c.freq_hz),
                    iterations,
                    converged,
                });
            }
            omega = w;
            scan_from = (grid_above(c.speed) - 2.0 * s.dv).max(v0).max(s.v_start);
        };
        let Some(q) = point else {
            break;
        };
        out.push(q);
        // Continue above the converged crossing with ω⁰ again.
        floor = q.speed + s.speed_tol;
        v0 = grid_above(q.speed).max(v0);
        if v0 >= s.v_stop {
            break;
        }
        // The crossing at q.speed may sit exactly on the grid: start the scan one step below so
        // that the bracket is not lost, `floor` excludes the crossing itself.
        v0 = (v0 - s.dv).max(s.v_start);
    }
    Ok(out)
}

/// Runs the iterative ELT (§4.2.2, steps 1–9) for every `p` of the settings.
///
/// # Errors
/// Invalid settings or DOF; an inertia or nominal damping that cannot be read from a
/// non-physical model ([`FreqError::NotACoordinate`]); a failing eigen-decomposition.
pub fn iterative_elt(
    model: &AeroelasticModel,
    settings: &IterativeSettings,
) -> Result<IterativeElt, FreqError> {
    settings.validate()?;
    let l = settings.dof;
    let k = nominal_stiffness(model, l)?;
    let physical = is_physical(model);
    let diag = |what: &'static str, m: &faer::Mat<f64>| -> Result<f64, FreqError> {
        if physical {
            Ok(m[(l, l)])
        } else {
            Err(FreqError::NotACoordinate { dof: l, what })
        }
    };
    let (mass, damp, _) = model.structural();
    let inertia = match settings.inertia {
        Some(i) => i,
        None => diag("inertia", mass)?,
    };
    let d0 = match settings.nominal_damping {
        Some(d) => d,
        None => diag("nominal damping", damp)?,
    };
    let run = |&p: &f64| analyse_p(model, k, d0, inertia, p, settings);
    let per_p = if settings.parallel {
        settings
            .p_values
            .par_iter()
            .map(run)
            .collect::<Result<Vec<_>, _>>()?
    } else {
        settings
            .p_values
            .iter()
            .map(run)
            .collect::<Result<Vec<_>, _>>()?
    };
    Ok(IterativeElt {
        settings: settings.clone(),
        per_p,
    })
}
