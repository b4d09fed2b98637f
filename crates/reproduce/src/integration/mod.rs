//! `integration`: accuracy and cost of the time integrators on airfoil A1 with freeplay —
//! thesis §3.2 (Fig. 6, 7, 8) and App. B "Convergence of Methods" (Fig. 50).
//!
//! **System.** A1 (default Roger fit), `V = 30 m/s`, symmetric freeplay `δ = 0.5°` on β
//! (DOF 2), zero initial state except `β⁰ = 1°`, 20 s runs.
//!
//! **Methods.**
//! - EXACT: [`henon::ExactAffine`] at `Δt = 1e-3` (exact for any step, crossings located by
//!   Newton on the exact solution): the reference of every error here unless said otherwise.
//! - H: [`henon::RkHenon`] with RK4 (Eq. 38) and every crossing located by the Hénon step
//!   (Eq. 13).
//! - RK-frozen: the same integrator with [`henon::EventLocation::StepEnd`]: the region of the
//!   step start is kept for the whole step, crossings are applied at the step end (Fig. 4).
//! - RK-stage: classic RK4 (Eq. 38) with the region chosen at every stage from the stage state
//!   ([`dynsys::AeroPiecewise::classify_state`]), written out here ([`rk_stage`]): the
//!   "conventional RK" the thesis compares with, including its `Δt = 1e-6` reference of App. B.
//!
//! **Error metric** (App. B: "root mean square of the relative difference vector"): over the
//! common sample times (every 1e-3 s; every step for steps above 1e-3 s),
//! `e = sqrt(mean((β − β_ref)²)) / sqrt(mean(β_ref²))`.
//!
//! **Steps.** Sampling every 1e-3 s needs `Δt = 1e-3/n` or `m·1e-3` (integers `n`, `m`); the log
//! grids below are snapped to such steps ([`admissible`]). Only the bisection refining
//! "the H step matching RK-stage at 1e-5" uses arbitrary steps; there the reference is EXACT run
//! with the same step and sampling (exact for any step), samples about every 1e-3 s.
//!
//! **H matching RK-stage at 1e-5:** the largest H step whose error is at most RK-stage's at
//! 1e-5, searched on a factor-2 grid from 2e-3 s down to 1e-5 s (extended upwards if 2e-3 s
//! already matches), then six bisections in `ln Δt` between the last failing and first passing
//! grid steps. **Optimum step** (App. B's way): H against RK-stage at 1e-6 instead of EXACT on
//! 13 log-spaced steps 1e-2..1e-5 s, the smallest error wins; the RK reference's own error
//! against EXACT is reported beside it, since H's error against it cannot fall below it.
//!
//! **Fig. 8** (freeplay + friction): the thesis states neither V nor C; we use V = 30 m/s,
//! δ = 0.5°, C = 2.5e-3 N m/m on β with the stick friction model (default, shared/SPEC-NOTES.md),
//! all integrators at 1e-3 s: RK = RK-frozen, HF = Hénon on the freeplay only (friction surfaces
//! applied at the step end, [`henon::SurfaceHandling::StepEnd`]), H = every surface located;
//! errors against EXACT, normalised by RK's. The same comparison with the thesis' slip-only
//! friction (Eq. 2) is reported with ids suffixed `.slip_only` (its default handling in H is
//! "located once per step", [`henon::SurfaceHandling::OncePerStep`]).
//!
//! **Phase lag** (Fig. 7, 8b): from the upward zero crossings of β (linear interpolation between
//! samples), paired by index with the reference's, `lag_k = 360°·(t_k − t_ref,k)/T_ref,k` with
//! `T_ref,k` the reference period at crossing `k`; not wrapped (a lag of 360° is one whole
//! period behind; the thesis' Fig. 8b shows it modulo 360°, as the CSV does too).
//!
//! Wall-clock times (Fig. 50b) are measured on this machine, serially; they are informative.
//!
//! Modules: `methods` (the integrators and their runs), `metrics` (errors, phase lags,
//! slopes), `friction` (Fig. 8).

mod friction;
mod methods;
mod metrics;

use studies::progress::Progress;

use aeromodel::{AeroConfig, Preset, TypicalSection};
use dynsys::{AeroPiecewise, AeroelasticModel, Freeplay, Friction, FrictionModel, Nonlinearities};
use henon::{ButcherTableau, EventLocation, ExactAffine, RkHenon, SurfaceHandling};

use super::{record, Output, ReproError};
use figures::line_plot_svg;

use friction::friction_models;
pub use methods::{admissible, rk_stage, Run};
use methods::{henon_err, run_henon, settings, Method};
pub use metrics::{dt_for_error, loglog_slope, phase_lag, rms_rel, upward_zero_crossings};

/// Airspeed of every run [m/s] (§3.2, App. B).
pub const SPEED: f64 = 30.0;

/// Freeplay half-gap on β (deg) (Fig. 6).
pub const DELTA_DEG: f64 = 0.5;

/// Initial β (deg).
pub const BETA0_DEG: f64 = 1.0;

/// Length of every run (s).
pub const T_END: f64 = 20.0;

/// Sample spacing of the comparisons (s).
pub const SAMPLE: f64 = 1e-3;

/// Friction torque of the Fig. 8 case [N m/m] (not stated in the thesis).
pub const FRICTION_TORQUE: f64 = 2.5e-3;

fn missing(id: &str, why: impl Into<String>) -> ReproError {
    ReproError::Missing {
        id: id.into(),
        why: why.into(),
    }
}

fn svg(
    out: &mut Output,
    name: &str,
    title: &str,
    x: &str,
    y: &str,
    series: &[(String, Vec<(f64, f64)>)],
    log: (bool, bool),
) -> Result<(), ReproError> {
    super::push_figure(out, name, line_plot_svg(title, x, y, series, log.0, log.1))
}

/// β(t) in degrees, every `every` samples, within `[t0, t1]`.
fn beta_deg(run: &Run, every: usize, t0: f64, t1: f64) -> Vec<(f64, f64)> {
    run.samples
        .iter()
        .step_by(every.max(1))
        .filter(|(t, _)| *t >= t0 - 1e-9 && *t <= t1 + 1e-9)
        .map(|(t, b)| (*t, b.to_degrees()))
        .collect()
}

/// Cache of runs of the freeplay-only system by method and step.
struct Runs<'a> {
    sys: &'a AeroPiecewise,
    x0: &'a [f64],
    k_beta: usize,
    done: Vec<(Method, u64, Run)>,
}

impl Runs<'_> {
    fn get(&mut self, m: Method, dt: f64, progress: &dyn Progress) -> Result<&Run, ReproError> {
        let pos = self
            .done
            .iter()
            .position(|(mm, bits, _)| *mm == m && *bits == dt.to_bits());
        let pos = match pos {
            Some(p) => p,
            None => {
                let run = match m {
                    Method::Henon => run_henon(
                        &mut RkHenon::new(self.sys, ButcherTableau::rk4()),
                        self.x0,
                        &settings(dt)?,
                        self.k_beta,
                    )?,
                    Method::RkFrozen => run_henon(
                        &mut RkHenon::new(self.sys, ButcherTableau::rk4()),
                        self.x0,
                        &settings(dt)?.with_location(EventLocation::StepEnd),
                        self.k_beta,
                    )?,
                    Method::RkStage => rk_stage(self.sys, self.x0, dt, self.k_beta, progress)?,
                };
                self.done.push((m, dt.to_bits(), run));
                self.done.len() - 1
            }
        };
        Ok(&self.done[pos].2)
    }

    /// Every run of method `m`, by increasing step.
    fn of(&self, m: Method) -> Vec<(f64, &Run)> {
        let mut v: Vec<(f64, &Run)> = self
            .done
            .iter()
            .filter(|(mm, _, _)| *mm == m)
            .map(|(_, bits, r)| (f64::from_bits(*bits), r))
            .collect();
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        v
    }
}

fn a1() -> Result<AeroelasticModel, ReproError> {
    let s = TypicalSection::new(Preset::A1.params()).map_err(dynsys::DynError::from)?;
    Ok(AeroelasticModel::from_section(&s, &AeroConfig::default())?)
}

fn fmt_opt(e: Option<f64>) -> String {
    e.map_or_else(String::new, |v| format!("{v:e}"))
}

/// Runs the target.
pub fn run(progress: &dyn Progress) -> Result<Output, ReproError> {
    let mut out = Output::default();
    let model = a1()?;
    let k_beta = model
        .displacement_index(2)
        .ok_or_else(|| missing("A1", "β is not a state of the model"))?;
    let mut x0 = vec![0.0; model.n_states()];
    x0[k_beta] = BETA0_DEG.to_radians();
    let delta = DELTA_DEG.to_radians();
    let nl = Nonlinearities {
        freeplays: vec![Freeplay::symmetric(2, delta)],
        ..Default::default()
    };
    let sys = AeroPiecewise::new(&model, SPEED, &nl)?;

    // ω_max and Bai et al.'s 1/(20 ω_max) (App. B).
    let modes = dynsys::oscillatory_modes(&model.dynamic_matrix(SPEED)?, SPEED, 1e-6)?;
    let omega_max = modes.iter().map(|m| m.lambda.im).fold(f64::NAN, f64::max);
    if !omega_max.is_finite() {
        return Err(missing("A1.omega_max_V30", "no oscillatory mode at 30 m/s"));
    }

    // EXACT reference.
    progress.stage("EXACT (freeplay) at dt = 1e-3");
    let exact = run_henon(
        &mut ExactAffine::new(&sys).map_err(henon_err)?,
        &x0,
        &settings(SAMPLE)?,
        k_beta,
    )?;
    if exact.stopped_early {
        return Err(missing("A1.fig50", "EXACT run stopped before 20 s"));
    }

    let mut runs = Runs {
        sys: &sys,
        x0: &x0,
        k_beta,
        done: Vec::new(),
    };

    // Grids (snapped to admissible steps).
    let grid13: Vec<f64> = (0..13)
        .map(|i| admissible(10f64.powf(-2.0 - 3.0 * i as f64 / 12.0)))
        .collect();
    let order_dts = [1e-3, 5e-4, 2.5e-4, 1e-4].map(admissible);
    let mut all_dts: Vec<f64> = grid13.iter().chain(&order_dts).copied().collect();
    all_dts.sort_by(|a, b| b.total_cmp(a));
    all_dts.dedup();

    progress.stage("RK-stage reference at dt = 1e-6 (2e7 steps)");
    let rk_ref = runs.get(Method::RkStage, 1e-6, progress)?.clone();
    for m in [Method::Henon, Method::RkFrozen, Method::RkStage] {
        progress.stage(&format!(
            "{} on {} steps from 1e-2 to 1e-5",
            m.name(),
            all_dts.len()
        ));
        for &dt in &all_dts {
            runs.get(m, dt, progress)?;
        }
    }
    let rk_1e5 = runs
        .get(Method::RkStage, admissible(1e-5), progress)?
        .clone();
    let e_rk_1e5 = rms_rel(&rk_1e5, &exact)
        .ok_or_else(|| missing("A1.fig50.err_rk_dt1e-5", "RK-stage run at 1e-5 failed"))?;

    // H matching RK-stage at 1e-5: factor-2 grid from 2e-3 down, then bisection.
    progress.stage("H: largest step matching RK-stage at 1e-5");
    let mut grid2: Vec<f64> = (0..)
        .map(|k| 2e-3 / 2f64.powi(k))
        .take_while(|d| *d > 1e-5 * 1.0001)
        .map(admissible)
        .collect();
    grid2.push(admissible(1e-5));
    let h_err = |runs: &mut Runs, dt: f64| -> Result<Option<f64>, ReproError> {
        let r = runs.get(Method::Henon, dt, progress)?.clone();
        Ok(rms_rel(&r, &exact))
    };
    let passes = |e: Option<f64>| e.is_some_and(|e| e <= e_rk_1e5);
    let mut bracket: Option<(f64, Option<f64>)> = None; // (passing, failing above)
    if passes(h_err(&mut runs, grid2[0])?) {
        // Extend upwards until it fails (at most 3.2e-2).
        let mut pass = grid2[0];
        let mut fail = None;
        for k in 1..=4 {
            let d = admissible(grid2[0] * 2f64.powi(k));
            if passes(h_err(&mut runs, d)?) {
                pass = d;
            } else {
                fail = Some(d);
                break;
            }
        }
        bracket = Some((pass, fail));
    } else {
        for w in grid2.windows(2) {
            if passes(h_err(&mut runs, w[1])?) {
                bracket = Some((w[1], Some(w[0])));
                break;
            }
        }
    }
    let (mut dt_match, match_note) = match bracket {
        Some((p, None)) => (p, "App. B (largest step tried)"),
        Some((p, Some(_))) => (p, "App. B"),
        None => (
            *grid2.last().unwrap_or(&1e-5),
            "App. B (no H step down to 1e-5 matched: smallest tried)",
        ),
    };
    let mut bisect_rows = Vec::new();
    if let Some((p, Some(f))) = bracket {
        let (mut lo, mut hi) = (p.ln(), f.ln());
        for _ in 0..6 {
            let mid = (0.5 * (lo + hi)).exp();
            let st = settings(mid)?;
            let r = run_henon(
                &mut RkHenon::new(&sys, ButcherTableau::rk4()),
                &x0,
                &st,
                k_beta,
            )?;
            let ex = run_henon(
                &mut ExactAffine::new(&sys).map_err(henon_err)?,
                &x0,
                &st,
                k_beta,
            )?;
            let e = rms_rel(&r, &ex);
            bisect_rows.push((mid, e));
            if passes(e) {
                lo = mid.ln();
            } else {
                hi = mid.ln();
            }
        }
        dt_match = lo.exp();
    }

    // Errors of every run against EXACT and against the RK-stage 1e-6 reference.
    let methods = [Method::Henon, Method::RkFrozen, Method::RkStage];
    let curve = |runs: &Runs, m: Method, reference: &Run| -> Vec<(f64, f64)> {
        runs.of(m)
            .into_iter()
            .filter(|(dt, _)| *dt > 1.5e-6)
            .filter_map(|(dt, r)| rms_rel(r, reference).map(|e| (dt, e)))
            .collect()
    };
    let at = |c: &[(f64, f64)], dt: f64| {
        c.iter()
            .find(|(d, _)| *d == dt)
            .map(|(_, e)| *e)
            .ok_or_else(|| missing("A1.fig50", format!("no error at dt = {dt:e}")))
    };
    let h_exact = curve(&runs, Method::Henon, &exact);
    let rks_exact = curve(&runs, Method::RkStage, &exact);
    let rkf_exact = curve(&runs, Method::RkFrozen, &exact);
    let h_ref = curve(&runs, Method::Henon, &rk_ref);
    let rks_ref = curve(&runs, Method::RkStage, &rk_ref);
    let rkf_ref = curve(&runs, Method::RkFrozen, &rk_ref);

    let r = &mut out.records;
    let e_h_1e3 = at(&h_exact, 1e-3)?;
    r.push(record(
        "A1.fig50.err_henon_dt1e-3",
        "Fig. 50a (vs EXACT)",
        None,
        e_h_1e3,
        "-",
    )?);
    r.push(record(
        "A1.fig50.err_rk_dt1e-3",
        "Fig. 50a (vs EXACT)",
        None,
        at(&rks_exact, 1e-3)?,
        "-",
    )?);
    r.push(record(
        "A1.fig50.err_rk_dt1e-5",
        "Fig. 50a (vs EXACT)",
        None,
        e_rk_1e5,
        "-",
    )?);
    let order = |c: &[(f64, f64)], id: &str| -> Result<f64, ReproError> {
        let pts: Vec<(f64, f64)> = order_dts
            .iter()
            .filter_map(|d| c.iter().find(|(x, _)| x == d).copied())
            .collect();
        loglog_slope(&pts).ok_or_else(|| missing(id, "fewer than two errors to fit"))
    };
    r.push(record(
        "A1.fig50.order_henon_vs_exact",
        "Fig. 50a (fit over dt 1e-3..1e-4)",
        None,
        order(&h_exact, "A1.fig50.order_henon_vs_exact")?,
        "-",
    )?);
    r.push(record(
        "A1.fig50.order_rk_vs_exact",
        "Fig. 50a (fit over dt 1e-3..1e-4)",
        None,
        order(&rks_exact, "A1.fig50.order_rk_vs_exact")?,
        "-",
    )?);
    r.push(record(
        "A1.fig50.dt_henon_matching_rk_dt1e-5",
        match_note,
        Some(1e-3),
        dt_match,
        "s",
    )?);
    r.push(record(
        "A1.fig50.err_ratio_henon1e-3_over_rk1e-5",
        "App. B (\"comparable\")",
        Some(1.0),
        e_h_1e3 / e_rk_1e5,
        "-",
    )?);
    let e_rkf_1e5 = at(&rkf_exact, admissible(1e-5))?;
    r.push(record(
        "A1.fig50.err_ratio_henon1e-3_over_rk_frozen1e-5",
        "App. B (\"comparable\"; RK with the region frozen over the step)",
        Some(1.0),
        e_h_1e3 / e_rkf_1e5,
        "-",
    )?);
    let h_ref_grid: Vec<(f64, f64)> = h_ref
        .iter()
        .copied()
        .filter(|(d, _)| grid13.contains(d))
        .collect();
    let (dt_opt, _) = h_ref_grid
        .iter()
        .copied()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .ok_or_else(|| {
            missing(
                "A1.fig50.optimum_dt_vs_rk_reference",
                "no H error vs RK 1e-6",
            )
        })?;
    r.push(record(
        "A1.fig50.optimum_dt_vs_rk_reference",
        "App. B (H vs RK-stage 1e-6, 13 steps 1e-2..1e-5)",
        Some(5e-4),
        dt_opt,
        "s",
    )?);
    let e_ref_exact = rms_rel(&rk_ref, &exact)
        .ok_or_else(|| missing("A1.fig50.rk_reference_error_vs_exact", "RK 1e-6 failed"))?;
    r.push(record(
        "A1.fig50.rk_reference_error_vs_exact",
        "App. B (RK-stage 1e-6 vs EXACT)",
        None,
        e_ref_exact,
        "-",
    )?);
    r.push(record(
        "A1.omega_max_V30",
        "App. B",
        Some(111.5),
        omega_max,
        "rad/s",
    )?);
    r.push(record(
        "A1.fig50.dt_bai_1_over_20omega",
        "App. B (Bai, Wu and Yang 2023)",
        Some(4.5e-4),
        1.0 / (20.0 * omega_max),
        "s",
    )?);

    // Fig. 50b: cost.
    for (m, c, name) in [
        (Method::Henon, &h_exact, "henon"),
        (Method::RkStage, &rks_exact, "rk_stage"),
        (Method::RkFrozen, &rkf_exact, "rk_frozen"),
    ] {
        let id = format!("A1.fig50b.steps_for_err_1e-6.{name}");
        match dt_for_error(c, 1e-6) {
            Some((dt, extrapolated)) => r.push(record(
                &id,
                if extrapolated {
                    "Fig. 50b (extrapolated beyond the smallest step)"
                } else {
                    "Fig. 50b (log-log interpolation)"
                },
                None,
                T_END / dt,
                "steps",
            )?),
            None => progress.stage(&format!(
                "{}: error never reaches 1e-6 and is not decreasing: {id} omitted",
                m.name()
            )),
        }
    }
    let t_h_1e3 = runs.get(Method::Henon, 1e-3, progress)?.seconds;
    r.push(record(
        "A1.fig50b.time_henon_dt1e-3_s",
        "Fig. 50b (this machine)",
        None,
        t_h_1e3,
        "s",
    )?);

    // Fig. 6: with and without freeplay (EXACT).
    progress.stage("Fig. 6: response without freeplay");
    let lin = AeroPiecewise::new(&model, SPEED, &Nonlinearities::default())?;
    let linear = run_henon(
        &mut ExactAffine::new(&lin).map_err(henon_err)?,
        &x0,
        &settings(SAMPLE)?,
        k_beta,
    )?;
    let tail_max = |run: &Run, from: f64| {
        run.samples
            .iter()
            .filter(|(t, _)| *t >= from - 1e-9)
            .map(|(_, b)| b.abs())
            .fold(0.0f64, f64::max)
    };
    let r = &mut out.records;
    let decays =
        !linear.stopped_early && tail_max(&linear, T_END - 1.0) < 1e-3 * BETA0_DEG.to_radians();
    r.push(record(
        "A1.fig6.no_freeplay_decays",
        "Fig. 6 (max |β| over 19–20 s < 1e-3 β⁰)",
        Some(1.0),
        if decays { 1.0 } else { 0.0 },
        "bool",
    )?);
    r.push(record(
        "A1.fig6.freeplay_lco_amplitude_deg",
        "Fig. 6 (max |β| over 15–20 s, EXACT)",
        None,
        tail_max(&exact, T_END - 5.0).to_degrees(),
        "deg",
    )?);

    // Fig. 7: RK-stage 1e-3, H 1e-3, RK-stage 1e-5, EXACT.
    let rks_1e3 = runs.get(Method::RkStage, 1e-3, progress)?.clone();
    let h_1e3 = runs.get(Method::Henon, 1e-3, progress)?.clone();
    let rkf_1e3 = runs.get(Method::RkFrozen, 1e-3, progress)?.clone();
    let r = &mut out.records;
    let rel =
        |a: &Run, b: &Run, id: &str| rms_rel(a, b).ok_or_else(|| missing(id, "no common samples"));
    r.push(record(
        "A1.fig7.err_rk_dt1e-3_vs_rk_dt1e-5",
        "Fig. 7 (thesis' reference)",
        None,
        rel(&rks_1e3, &rk_1e5, "A1.fig7.err_rk_dt1e-3_vs_rk_dt1e-5")?,
        "-",
    )?);
    r.push(record(
        "A1.fig7.err_henon_dt1e-3_vs_rk_dt1e-5",
        "Fig. 7 (thesis' reference)",
        None,
        rel(&h_1e3, &rk_1e5, "A1.fig7.err_henon_dt1e-3_vs_rk_dt1e-5")?,
        "-",
    )?);
    let last_lag = |a: &Run, id: &str| -> Result<f64, ReproError> {
        phase_lag(a, &exact)
            .last()
            .map(|p| p.1)
            .ok_or_else(|| missing(id, "no paired zero crossings"))
    };
    for (id, run) in [
        ("A1.fig7.phase_lag_rk_dt1e-3_at_20s_deg", &rks_1e3),
        ("A1.fig7.phase_lag_henon_dt1e-3_at_20s_deg", &h_1e3),
        ("A1.fig7.phase_lag_rk_dt1e-5_at_20s_deg", &rk_1e5),
        ("A1.fig7.phase_lag_rk_frozen_dt1e-3_at_20s_deg", &rkf_1e3),
    ] {
        r.push(record(
            id,
            "Fig. 7 (vs EXACT, last crossing)",
            None,
            last_lag(run, id)?,
            "deg",
        )?);
    }

    // Fig. 8: freeplay + friction.
    progress.stage("Fig. 8: freeplay + friction (stick and slip-only)");
    let mut fig8_series = Vec::new();
    let mut fig8_csv = String::from("friction_model,method,err_vs_exact,err_over_rk\n");
    let mut lag_csv = String::from("friction_model,method,t_ref_s,lag_deg,lag_mod360_deg\n");
    let mut lag_series = Vec::new();
    let mut exact_by_model = Vec::new();
    for (fm, suffix) in [
        (FrictionModel::Stick, ""),
        (FrictionModel::SlipOnly, ".slip_only"),
    ] {
        let nlf = Nonlinearities {
            freeplays: vec![Freeplay::symmetric(2, delta)],
            frictions: vec![Friction {
                dof: 2,
                torque: FRICTION_TORQUE,
            }],
            friction_model: fm,
        };
        let fsys = AeroPiecewise::new(&model, SPEED, &nlf)?;
        let hf_sys = AeroPiecewise::new(&model, SPEED, &nlf)?
            .with_friction_handling(SurfaceHandling::StepEnd);
        let st = settings(SAMPLE)?;
        let ex = run_henon(
            &mut ExactAffine::new(&fsys).map_err(henon_err)?,
            &x0,
            &st,
            k_beta,
        )?;
        let rk = run_henon(
            &mut RkHenon::new(&fsys, ButcherTableau::rk4()),
            &x0,
            &st.clone().with_location(EventLocation::StepEnd),
            k_beta,
        )?;
        let hf = run_henon(
            &mut RkHenon::new(&hf_sys, ButcherTableau::rk4()),
            &x0,
            &st,
            k_beta,
        )?;
        let h = run_henon(
            &mut RkHenon::new(&fsys, ButcherTableau::rk4()),
            &x0,
            &st,
            k_beta,
        )?;
        exact_by_model.push(ex.clone());
        let label = match fm {
            FrictionModel::Stick => "stick",
            FrictionModel::SlipOnly => "slip_only",
        };
        let id8 = format!("A1.fig8a{suffix}");
        let e = |a: &Run, what: &str| {
            rms_rel(a, &ex).ok_or_else(|| {
                missing(
                    &id8,
                    format!("{what} ({label}) stopped early or has no samples"),
                )
            })
        };
        let (e_rk, e_hf, e_h) = (e(&rk, "RK")?, e(&hf, "HF")?, e(&h, "H")?);
        let r = &mut out.records;
        r.push(record(
            &format!("A1.fig8a.err_rk_vs_exact{suffix}"),
            "Fig. 8a (RK-frozen 1e-3 vs EXACT; normaliser)",
            None,
            e_rk,
            "-",
        )?);
        r.push(record(
            &format!("A1.fig8a.err_hf_over_rk{suffix}"),
            "Fig. 8a",
            None,
            e_hf / e_rk,
            "-",
        )?);
        r.push(record(
            &format!("A1.fig8a.err_h_over_rk{suffix}"),
            "Fig. 8a",
            None,
            e_h / e_rk,
            "-",
        )?);
        r.push(record(
            &format!("A1.fig8a.ordering_h_lt_hf_lt_1{suffix}"),
            "Fig. 8a (H < HF < RK)",
            Some(1.0),
            if e_h < e_hf && e_hf < e_rk { 1.0 } else { 0.0 },
            "bool",
        )?);
        for (name, ev) in [("RK", e_rk), ("HF", e_hf), ("H", e_h)] {
            fig8_csv.push_str(&format!("{label},{name},{ev:e},{:e}\n", ev / e_rk));
        }
        fig8_series.push((
            format!("{label} (1 = RK, 2 = HF, 3 = H)"),
            vec![(1.0, 1.0), (2.0, e_hf / e_rk), (3.0, e_h / e_rk)],
        ));
        for (name, run) in [("RK", &rk), ("H", &h)] {
            let lag = phase_lag(run, &ex);
            for (t, l) in &lag {
                lag_csv.push_str(&format!("{label},{name},{t},{l},{}\n", l.rem_euclid(360.0)));
            }
            let id = format!(
                "A1.fig8b.phase_lag_{}_at_20s_deg{suffix}",
                name.to_lowercase()
            );
            let last = lag
                .last()
                .map(|p| p.1)
                .ok_or_else(|| missing(&id, "no paired zero crossings"))?;
            out.records.push(record(
                &id,
                "Fig. 8b (vs EXACT, last crossing)",
                None,
                last,
                "deg",
            )?);
            lag_series.push((format!("{name} ({label})"), lag));
        }
    }

    // Whether the stick phase matters at all in this case: EXACT stick vs EXACT slip-only.
    if let [stick, slip] = exact_by_model.as_slice() {
        let id = "A1.fig8.exact_stick_vs_slip_only";
        let d = rms_rel(slip, stick).ok_or_else(|| missing(id, "no common samples"))?;
        out.records.push(record(
            id,
            "Fig. 8 (ours: e of EXACT slip-only vs EXACT stick)",
            None,
            d,
            "-",
        )?);
    }

    // Issue 3: A1 at 20 m/s with C = 5e-3 N m/m and δ = 0.5°, where the hinge torque at some
    // turning points is below C: the stick model (default) and the thesis' slip-only law.
    progress.stage("friction at 20 m/s: stick vs slip-only (300 s)");
    friction_models(&model, &mut out.records)?;

    // Figures and data.
    progress.stage("figures and data");
    let named =
        |m: Method, what: &str, c: &[(f64, f64)]| (format!("{} {what}", m.name()), c.to_vec());
    svg(
        &mut out,
        "fig50a_error_vs_dt.svg",
        "Fig. 50a: RMS relative error of beta, A1, 30 m/s",
        "dt [s]",
        "relative RMS error",
        &[
            named(Method::Henon, "vs EXACT", &h_exact),
            named(Method::RkStage, "vs EXACT", &rks_exact),
            named(Method::RkFrozen, "vs EXACT", &rkf_exact),
            named(Method::Henon, "vs RK-stage 1e-6", &h_ref),
            named(Method::RkStage, "vs RK-stage 1e-6", &rks_ref),
            named(Method::RkFrozen, "vs RK-stage 1e-6", &rkf_ref),
        ],
        (true, true),
    )?;
    let mut csv50 = String::from("method,dt_s,steps,time_s,err_vs_exact,err_vs_rk_1e-6\n");
    let mut time_series = Vec::new();
    for m in methods {
        let mut pts = Vec::new();
        for (dt, run) in runs.of(m) {
            csv50.push_str(&format!(
                "{},{dt:e},{},{},{},{}\n",
                m.name(),
                run.steps,
                run.seconds,
                fmt_opt(rms_rel(run, &exact)),
                fmt_opt(if dt > 1.5e-6 {
                    rms_rel(run, &rk_ref)
                } else {
                    None
                })
            ));
            if !run.stopped_early {
                pts.push((dt, run.seconds));
            }
        }
        time_series.push((m.name().to_string(), pts));
    }
    csv50.push_str(&format!(
        "EXACT,{SAMPLE:e},{},{},0,{}\n",
        exact.steps,
        exact.seconds,
        fmt_opt(rms_rel(&exact, &rk_ref))
    ));
    time_series.push(("EXACT".to_string(), vec![(SAMPLE, exact.seconds)]));
    out.files
        .push(("data/fig50_error_time.csv".into(), csv50.into_bytes()));
    let mut csv_match = String::from("dt_s,err_vs_exact_same_dt,passes\n");
    for (d, e) in &bisect_rows {
        csv_match.push_str(&format!("{d:e},{},{}\n", fmt_opt(*e), passes(*e)));
    }
    out.files.push((
        "data/fig50_henon_match_bisection.csv".into(),
        csv_match.into_bytes(),
    ));
    svg(
        &mut out,
        "fig50b_time_vs_dt.svg",
        "Fig. 50b: wall-clock time of 20 s, A1, 30 m/s",
        "dt [s]",
        "time [s]",
        &time_series,
        (true, true),
    )?;
    svg(
        &mut out,
        "fig8a_normalised_error.svg",
        "Fig. 8a: error / error of RK (1 = RK, 2 = HF, 3 = H), dt = 1e-3",
        "strategy",
        "normalised error",
        &fig8_series,
        (false, true),
    )?;
    out.files.push((
        "data/fig8a_normalised_error.csv".into(),
        fig8_csv.into_bytes(),
    ));
    svg(
        &mut out,
        "fig8b_phase_lag.svg",
        "Fig. 8b: phase lag vs EXACT, freeplay + friction, dt = 1e-3",
        "t [s]",
        "phase lag [deg]",
        &lag_series,
        (false, false),
    )?;
    out.files
        .push(("data/fig8b_phase_lag.csv".into(), lag_csv.into_bytes()));

    svg(
        &mut out,
        "fig6_response.svg",
        "Fig. 6: beta(t), A1, 30 m/s (EXACT)",
        "t [s]",
        "beta [deg]",
        &[
            ("freeplay 0.5 deg".into(), beta_deg(&exact, 20, 0.0, T_END)),
            ("no freeplay".into(), beta_deg(&linear, 20, 0.0, T_END)),
        ],
        (false, false),
    )?;
    let mut csv6 = String::from("t_s,beta_freeplay_deg,beta_no_freeplay_deg\n");
    for (a, b) in exact.samples.iter().zip(&linear.samples) {
        csv6.push_str(&format!(
            "{},{},{}\n",
            a.0,
            a.1.to_degrees(),
            b.1.to_degrees()
        ));
    }
    out.files
        .push(("data/fig6_response.csv".into(), csv6.into_bytes()));

    let (w0, w1) = (T_END - 5.0, T_END);
    svg(
        &mut out,
        "fig7_phase_lag_rk_vs_henon.svg",
        "Fig. 7: beta(t), 15-20 s",
        "t [s]",
        "beta [deg]",
        &[
            ("RK-stage dt = 1e-3".into(), beta_deg(&rks_1e3, 5, w0, w1)),
            ("H dt = 1e-3".into(), beta_deg(&h_1e3, 5, w0, w1)),
            ("RK-stage dt = 1e-5".into(), beta_deg(&rk_1e5, 5, w0, w1)),
            ("RK-frozen dt = 1e-3".into(), beta_deg(&rkf_1e3, 5, w0, w1)),
            ("EXACT".into(), beta_deg(&exact, 5, w0, w1)),
        ],
        (false, false),
    )?;
    let mut csv7 = String::from(
        "t_s,beta_rk_stage_1e-3_deg,beta_henon_1e-3_deg,beta_rk_stage_1e-5_deg,\
         beta_rk_frozen_1e-3_deg,beta_exact_deg\n",
    );
    for ((((a, b), c), f), d) in rks_1e3
        .samples
        .iter()
        .zip(&h_1e3.samples)
        .zip(&rk_1e5.samples)
        .zip(&rkf_1e3.samples)
        .zip(&exact.samples)
    {
        csv7.push_str(&format!(
            "{},{},{},{},{},{}\n",
            d.0,
            a.1.to_degrees(),
            b.1.to_degrees(),
            c.1.to_degrees(),
            f.1.to_degrees(),
            d.1.to_degrees()
        ));
    }
    out.files
        .push(("data/fig7_response.csv".into(), csv7.into_bytes()));
    Ok(out)
}
