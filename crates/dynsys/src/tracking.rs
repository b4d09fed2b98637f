//! V-g-f analysis over an airspeed range with mode tracking (thesis §4.1.2, §5.2, Fig. 20, 36).
//!
//! Modes are followed from one speed to the next by the modal assurance criterion (MAC) of
//! their full state eigenvectors, not by sorting on frequency, so that two modes whose
//! frequencies cross keep their identity. Where the best match is weak the speed step is
//! halved (up to [`SweepSettings::max_subdivisions`] times) before matching again.

use faer::Mat;
use num_complex::Complex64;

use crate::eigen::{mac, oscillatory_modes, Mode};
use crate::error::{out_of_range, DynError};

/// Settings of a V-g-f sweep.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SweepSettings {
    /// First airspeed [m/s], `≥ 0`.
    pub v_min: f64,
    /// Last airspeed [m/s], `> v_min`.
    pub v_max: f64,
    /// Number of uniformly spaced speeds, `≥ 2`.
    pub n_points: usize,
    /// Roots with `|Im λ| ≤ real_tol·max(|λ|, 1)` are real (lag/divergence roots) and not
    /// tracked.
    pub real_tol: f64,
    /// Below this MAC a match is considered doubtful and the step is subdivided.
    pub mac_min: f64,
    /// Maximum number of step halvings for one doubtful step.
    pub max_subdivisions: u32,
}

impl SweepSettings {
    /// `n_points` speeds from `v_min` to `v_max` with default tracking tolerances.
    pub fn new(v_min: f64, v_max: f64, n_points: usize) -> Self {
        Self {
            v_min,
            v_max,
            n_points,
            real_tol: 1e-6,
            mac_min: 0.9,
            max_subdivisions: 6,
        }
    }

    /// Checks the range and tolerances.
    pub fn validate(&self) -> Result<(), DynError> {
        if !(self.v_min.is_finite() && self.v_min >= 0.0) {
            return Err(out_of_range("v_min", self.v_min, "finite v_min >= 0 m/s"));
        }
        if !(self.v_max.is_finite() && self.v_max > self.v_min) {
            return Err(out_of_range(
                "v_max",
                self.v_max,
                format!("finite v_max > v_min = {}", self.v_min),
            ));
        }
        if self.n_points < 2 {
            return Err(out_of_range(
                "n_points",
                self.n_points as f64,
                "n_points >= 2",
            ));
        }
        if !(self.real_tol.is_finite() && self.real_tol >= 0.0) {
            return Err(out_of_range(
                "real_tol",
                self.real_tol,
                "finite real_tol >= 0",
            ));
        }
        if !(self.mac_min > 0.0 && self.mac_min <= 1.0) {
            return Err(out_of_range("mac_min", self.mac_min, "0 < mac_min <= 1"));
        }
        Ok(())
    }

    /// The grid speeds.
    pub fn speeds(&self) -> Vec<f64> {
        let n = self.n_points;
        (0..n)
            .map(|i| self.v_min + (self.v_max - self.v_min) * i as f64 / (n - 1) as f64)
            .collect()
    }
}

/// One tracked eigenvalue at one speed.
#[derive(Debug, Clone, PartialEq)]
pub struct BranchPoint {
    /// Airspeed [m/s].
    pub speed: f64,
    /// Eigenvalue [1/s].
    pub lambda: Complex64,
    /// `Re λ/|λ|`.
    pub g: f64,
    /// `Im λ/2π` \[Hz\].
    pub freq_hz: f64,
    /// Unit eigenvector (for continuation and crossing refinement).
    pub vector: Vec<Complex64>,
}

/// A mode followed over speed. A branch ends when its root becomes real (or is lost) and a
/// new one starts when a root becomes oscillatory.
#[derive(Debug, Clone, PartialEq)]
pub struct Branch {
    /// Index of the branch in [`VgfSweep::branches`].
    pub id: usize,
    /// Points in increasing speed.
    pub points: Vec<BranchPoint>,
}

/// Result of a V-g-f sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct VgfSweep {
    /// The settings used.
    pub settings: SweepSettings,
    /// Tracked modes.
    pub branches: Vec<Branch>,
    /// Number of eigen-decompositions performed (grid plus subdivisions).
    pub n_evaluations: usize,
}

/// Greedy MAC assignment of `next` modes to `prev` vectors: returns for each `prev` the index
/// into `next` (or `None`), and the smallest accepted MAC.
pub(crate) fn assign(
    prev: &[&[Complex64]],
    next: &[Mode],
    accept: f64,
) -> (Vec<Option<usize>>, f64) {
    let mut pairs: Vec<(f64, usize, usize)> = Vec::with_capacity(prev.len() * next.len());
    for (i, p) in prev.iter().enumerate() {
        for (j, m) in next.iter().enumerate() {
            pairs.push((mac(p, &m.vector), i, j));
        }
    }
    pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut out = vec![None; prev.len()];
    let mut used = vec![false; next.len()];
    let mut min_mac = 1.0f64;
    for (m, i, j) in pairs {
        if m < accept {
            break;
        }
        if out[i].is_none() && !used[j] {
            out[i] = Some(j);
            used[j] = true;
            min_mac = min_mac.min(m);
        }
    }
    (out, min_mac)
}

/// Tracks the oscillatory eigenvalues of `system(V)` over `settings`' speeds.
///
/// `system` returns the dynamic matrix at a speed (e.g. `|v| model.dynamic_matrix(v)`).
pub fn vgf_sweep<F>(system: F, settings: &SweepSettings) -> Result<VgfSweep, DynError>
where
    F: Fn(f64) -> Result<Mat<f64>, DynError>,
{
    settings.validate()?;
    let modes_at = |v: f64| -> Result<Vec<Mode>, DynError> {
        oscillatory_modes(&system(v)?, v, settings.real_tol)
    };
    let speeds = settings.speeds();
    let mut branches: Vec<Branch> = Vec::new();
    // Indices of branches still alive, parallel to the modes of the current speed.
    let mut active: Vec<usize> = Vec::new();
    let mut evals = 1;
    let first = modes_at(speeds[0])?;
    for m in first {
        active.push(branches.len());
        branches.push(Branch {
            id: branches.len(),
            points: vec![point(speeds[0], m)],
        });
    }
    for w in speeds.windows(2) {
        step(
            &modes_at,
            settings,
            w[0],
            w[1],
            0,
            &mut branches,
            &mut active,
            &mut evals,
        )?;
    }
    Ok(VgfSweep {
        settings: settings.clone(),
        branches,
        n_evaluations: evals,
    })
}

fn point(speed: f64, m: Mode) -> BranchPoint {
    BranchPoint {
        speed,
        lambda: m.lambda,
        g: m.g,
        freq_hz: m.freq_hz,
        vector: m.vector,
    }
}

#[allow(clippy::too_many_arguments)]
fn step<G>(
    modes_at: &G,
    s: &SweepSettings,
    va: f64,
    vb: f64,
    depth: u32,
    branches: &mut Vec<Branch>,
    active: &mut Vec<usize>,
    evals: &mut usize,
) -> Result<(), DynError>
where
    G: Fn(f64) -> Result<Vec<Mode>, DynError>,
{
    let next = modes_at(vb)?;
    *evals += 1;
    let prev: Vec<&[Complex64]> = active
        .iter()
        .map(|&b| branches[b].points.last().unwrap().vector.as_slice())
        .collect();
    let (assignment, min_mac) = assign(&prev, &next, 0.3);
    let all_matched = assignment.iter().all(Option::is_some) && next.len() == active.len();
    if (min_mac < s.mac_min || !all_matched) && depth < s.max_subdivisions {
        let vm = 0.5 * (va + vb);
        step(modes_at, s, va, vm, depth + 1, branches, active, evals)?;
        return step(modes_at, s, vm, vb, depth + 1, branches, active, evals);
    }
    let mut taken = vec![false; next.len()];
    let mut still: Vec<usize> = Vec::with_capacity(next.len());
    for (k, a) in assignment.iter().enumerate() {
        if let Some(j) = *a {
            taken[j] = true;
            branches[active[k]].points.push(point(vb, next[j].clone()));
            still.push(active[k]);
        }
    }
    for (j, m) in next.into_iter().enumerate() {
        if !taken[j] {
            still.push(branches.len());
            branches.push(Branch {
                id: branches.len(),
                points: vec![point(vb, m)],
            });
        }
    }
    *active = still;
    Ok(())
}
