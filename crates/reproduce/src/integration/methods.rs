//! `integration`: the integrators compared (EXACT, H, RK-frozen, RK-stage of §3.2 and App. B)
//! with the sampling every comparison shares.

use std::time::Instant;
use studies::progress::Progress;

use dynsys::{AeroPiecewise, Freeplay};
use henon::{Integrator, PiecewiseRhs, Settings, StopReason, Switching};

use super::{SAMPLE, T_END};
use crate::ReproError;

/// Divergence bound on `max |x_i|` of every run (physical states are of order 1e-2).
pub(super) const DIVERGENCE_BOUND: f64 = 1e3;

/// The β samples of one run.
#[derive(Debug, Clone)]
pub struct Run {
    /// `(t, β)` at the sample times [s, rad].
    pub samples: Vec<(f64, f64)>,
    /// Wall-clock time of the run (s).
    pub seconds: f64,
    /// Number of steps taken.
    pub steps: u64,
    /// Whether the run stopped early (divergence or another stop reason).
    pub stopped_early: bool,
}

/// Integration method of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Method {
    Henon,
    RkFrozen,
    RkStage,
}

impl Method {
    pub(super) fn name(self) -> &'static str {
        match self {
            Method::Henon => "H",
            Method::RkFrozen => "RK-frozen",
            Method::RkStage => "RK-stage",
        }
    }
}

/// The step closest (in log) to `target` among `1e-3/n` (n ≥ 1 integer) and `m·1e-3` with `m`
/// a divisor of 20000 (so that 20 s is a whole number of steps).
pub fn admissible(target: f64) -> f64 {
    if target <= SAMPLE {
        let n = (SAMPLE / target).round().max(1.0);
        SAMPLE / n
    } else {
        let q = target / SAMPLE;
        let best = (1..=200u32)
            .filter(|m| 20_000 % m == 0)
            .map(f64::from)
            .min_by(|a, b| (a / q).ln().abs().total_cmp(&(b / q).ln().abs()))
            .unwrap_or(1.0);
        best * SAMPLE
    }
}

/// Sampling stride (in steps) giving samples about every [`SAMPLE`] seconds.
pub(super) fn stride(dt: f64) -> usize {
    ((SAMPLE / dt).round() as usize).max(1)
}

pub(super) fn henon_err(e: henon::HenonError) -> ReproError {
    ReproError::Integration(e.to_string())
}

pub(super) fn settings(dt: f64) -> Result<Settings, ReproError> {
    Ok(Settings::new(dt, T_END)
        .map_err(henon_err)?
        .with_divergence_bound(DIVERGENCE_BOUND)
        .map_err(henon_err)?
        .with_sampling(stride(dt))
        .with_event_recording(false))
}

/// Runs a [`henon`] integrator for [`T_END`] and keeps β.
pub(super) fn run_henon<I: Integrator>(
    integ: &mut I,
    x0: &[f64],
    st: &Settings,
    k_beta: usize,
) -> Result<Run, ReproError> {
    let start = Instant::now();
    let out = integ.integrate(0.0, x0, st, &[]).map_err(henon_err)?;
    let seconds = start.elapsed().as_secs_f64();
    Ok(Run {
        samples: out.samples.iter().map(|s| (s.t, s.x[k_beta])).collect(),
        seconds,
        steps: out.stats.steps as u64,
        stopped_early: out.stop != StopReason::EndTime,
    })
}

/// Region lookup equal to [`AeroPiecewise::classify_state`] without allocating: the region of
/// every combination of freeplay zones and friction-velocity signs, tabulated once by probing
/// `classify_state`.
pub(super) struct StageClassifier {
    freeplays: Vec<(usize, Freeplay)>,
    velocities: Vec<usize>,
    table: Vec<usize>,
}

impl StageClassifier {
    fn new(sys: &AeroPiecewise) -> Self {
        let nl = sys.nonlinearities();
        let freeplays: Vec<(usize, Freeplay)> = nl
            .freeplays
            .iter()
            .enumerate()
            .map(|(i, fp)| (sys.freeplay_state(i), *fp))
            .collect();
        let velocities: Vec<usize> = (0..nl.frictions.len())
            .map(|j| sys.friction_state(j))
            .collect();
        let n_combos = 3usize.pow(freeplays.len() as u32) << velocities.len();
        let mut probe = vec![0.0; sys.n_states()];
        let table = (0..n_combos)
            .map(|c| {
                let mut rest = c;
                for (k, fp) in &freeplays {
                    probe[*k] = match rest % 3 {
                        0 => -fp.delta_left - 1.0,
                        1 => 0.5 * (fp.delta_right - fp.delta_left),
                        _ => fp.delta_right + 1.0,
                    };
                    rest /= 3;
                }
                for &v in &velocities {
                    probe[v] = if rest % 2 == 1 { 1.0 } else { -1.0 };
                    rest /= 2;
                }
                sys.classify_state(&probe)
            })
            .collect();
        Self {
            freeplays,
            velocities,
            table,
        }
    }

    fn region(&self, x: &[f64]) -> usize {
        let mut c = 0;
        let mut w = 1;
        for (k, fp) in &self.freeplays {
            c += w * match fp.zone(x[*k]) {
                dynsys::Zone::Left => 0,
                dynsys::Zone::Inside => 1,
                dynsys::Zone::Right => 2,
            };
            w *= 3;
        }
        for &v in &self.velocities {
            if x[v] >= 0.0 {
                c += w;
            }
            w *= 2;
        }
        self.table[c]
    }
}

/// Classic RK4 (Eq. 38) with the region of every stage classified from the stage state
/// ("conventional RK"); β sampled about every 1e-3 s. Allocation-free inner loop; the
/// tabulated classifier is checked against `classify_state` every 1024 steps.
pub fn rk_stage(
    sys: &AeroPiecewise,
    x0: &[f64],
    dt: f64,
    k_beta: usize,
    progress: &dyn Progress,
) -> Result<Run, ReproError> {
    let start = Instant::now();
    let n = x0.len();
    let cls = StageClassifier::new(sys);
    let n_steps = (T_END / dt - 1e-9).ceil() as u64;
    let every = stride(dt) as u64;
    let report_every = if n_steps >= 5_000_000 {
        n_steps / 10
    } else {
        u64::MAX
    };
    let mut x = x0.to_vec();
    let (mut k1, mut k2, mut k3, mut k4, mut xs) = (
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
    );
    let mut samples = Vec::with_capacity((n_steps / every + 2) as usize);
    samples.push((0.0, x[k_beta]));
    let mut stopped_early = false;
    let mut steps = 0;
    for i in 0..n_steps {
        let t = i as f64 * dt;
        let h = if i + 1 == n_steps { T_END - t } else { dt };
        let r = cls.region(&x);
        if i % 1024 == 0 && r != sys.classify_state(&x) {
            return Err(ReproError::Integration(format!(
                "tabulated stage classifier disagrees with classify_state at t = {t}"
            )));
        }
        sys.rhs(r, t, &x, &mut k1);
        for j in 0..n {
            xs[j] = x[j] + 0.5 * h * k1[j];
        }
        sys.rhs(cls.region(&xs), t + 0.5 * h, &xs, &mut k2);
        for j in 0..n {
            xs[j] = x[j] + 0.5 * h * k2[j];
        }
        sys.rhs(cls.region(&xs), t + 0.5 * h, &xs, &mut k3);
        for j in 0..n {
            xs[j] = x[j] + h * k3[j];
        }
        sys.rhs(cls.region(&xs), t + h, &xs, &mut k4);
        for j in 0..n {
            x[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
        steps += 1;
        if (i + 1) % every == 0 || i + 1 == n_steps {
            if x.iter().any(|v| v.is_nan() || v.abs() > DIVERGENCE_BOUND) {
                stopped_early = true;
                break;
            }
            samples.push(((i + 1) as f64 * dt, x[k_beta]));
        }
        if (i + 1) % report_every == 0 {
            progress.stage(&format!(
                "  RK-stage dt = {dt:e}: {} % ({:.1} s)",
                100 * (i + 1) / n_steps,
                start.elapsed().as_secs_f64()
            ));
        }
    }
    Ok(Run {
        samples,
        seconds: start.elapsed().as_secs_f64(),
        steps,
        stopped_early,
    })
}
