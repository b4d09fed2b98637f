//! Thesis reproductions: each target computes its quantities, compares them with the thesis'
//! printed numbers ([`studies::report::Record`]) and writes data and figures.
//!
//! Run through `cargo xtask reproduce <target> [--json]`, which builds the optimised
//! `reproduce` binary and writes under `target/reproduction/`.

pub mod ch3;
pub mod ch4;

pub mod ch5;
pub mod continuation;

pub mod integration;
pub mod linear;
pub mod readouts;
pub mod wings;

use std::path::{Path, PathBuf};
use studies::progress::Progress;

use studies::atomic::write_atomic;
use studies::report::{write_jsonl, Record, ReportError};

/// Errors of a reproduction run.
#[derive(Debug, thiserror::Error)]
pub enum ReproError {
    /// The model layer failed.
    #[error(transparent)]
    Model(#[from] dynsys::DynError),
    /// A record could not be built.
    #[error(transparent)]
    Report(#[from] ReportError),
    /// A figure could not be drawn.
    #[error("figure {name}: {source}")]
    Plot {
        /// Figure file name.
        name: String,
        /// Plotting error.
        source: figures::PlotError,
    },
    /// A quantity the thesis reports was not found by our computation (e.g. a missing
    /// crossing) — reported rather than silently dropped.
    #[error("{id}: {why}")]
    Missing {
        /// Record id.
        id: String,
        /// What was not found.
        why: String,
    },
    /// Writing an output failed.
    #[error("writing {path}: {source}")]
    Io {
        /// File.
        path: PathBuf,
        /// OS error.
        source: std::io::Error,
    },
    /// A time integration failed (invalid settings or system, reported by `henon`).
    #[error("integration: {0}")]
    Integration(String),
    /// Unknown target name.
    #[error("unknown reproduction target {0:?}: allowed {ALL_TARGETS:?}")]
    UnknownTarget(String),
}

/// A record, with [`ReportError`] (non-finite value) mapped into [`ReproError`].
pub(crate) fn record(
    id: &str,
    source: &str,
    thesis: Option<f64>,
    ours: f64,
    unit: &str,
) -> Result<Record, ReproError> {
    Ok(Record::new(id, source, thesis, ours, unit)?)
}

/// Adds a drawn figure as `figures/<name>`, or the drawing error as [`ReproError::Plot`].
pub(crate) fn push_figure(
    out: &mut Output,
    name: &str,
    svg: Result<String, figures::PlotError>,
) -> Result<(), ReproError> {
    let s = svg.map_err(plot_err(name))?;
    out.files.push((format!("figures/{name}"), s.into_bytes()));
    Ok(())
}

/// Maps a figure's drawing error onto [`ReproError::Plot`] naming the figure.
pub(crate) fn plot_err(name: &str) -> impl FnOnce(figures::PlotError) -> ReproError + '_ {
    move |source| ReproError::Plot {
        name: name.to_string(),
        source,
    }
}

/// The nominal flutter speed of `model` (lowest destabilising crossing in 0.1–40 m/s, refined
/// to 1e-6 m/s), the reference of the `V/V_F` axes; `id` names the record that needs it.
pub(crate) fn flutter_speed(model: &dynsys::AeroelasticModel, id: &str) -> Result<f64, ReproError> {
    model
        .flutter_analysis(&dynsys::SweepSettings::new(0.1, 40.0, 400), 1e-6)?
        .flutter()
        .map(|c| c.speed)
        .ok_or_else(|| ReproError::Missing {
            id: id.into(),
            why: "no flutter crossing in 0.1–40 m/s".into(),
        })
}

/// Settings of every bifurcation sweep of chapters 3–5: the exact piecewise-affine propagator
/// with `Δt = 2e-3` s, up to 70 s per point (§5.3), responses sampled every step.
///
/// The thesis integrates with RK4 + Hénon at `Δt = 1e-3` s because RK4's truncation error
/// needs it. The exact propagator has none: its step only sets how finely switching and
/// extremum events are *detected* (each is then landed on exactly, and a surface touched and
/// left inside one step is caught by the driver's Hermite grazing test) and the sampling of
/// the spectra (Nyquist 250 Hz, far above the sixth harmonic of any LCO here). Against
/// `Δt = 1e-3`, the LCO amplitudes, frequencies and harmonics of chapters 3 and 4 agree to
/// ~1e-9 (compared record by record, docs/reproduction.md); what moves are the records of
/// chaotic bands (§5.3 scenario iii), which any perturbation moves. It halves the time of the
/// sweeps.
///
/// Divergence is `max |xᵢ| > 1e3` over the whole state (angles in rad, rates in rad/s, lag
/// states): with the default bound of 10, the 26 Hz tab LCOs of chapter 5 near V_F (rates
/// ≈ 10 rad/s at |γ| < 1°) were stopped as divergent; true flutter growth is exponential and
/// reaches any bound within a few periods.
pub(crate) fn sweep_settings() -> studies::sweep::RunSettings {
    studies::sweep::RunSettings {
        dt: 2e-3,
        sample_dt: 2e-3,
        t_max: 70.0,
        divergence_bound: 1e3,
        // The thesis' sweeps bound the state absolutely.
        relative_divergence: false,
        ..Default::default()
    }
}

/// β(t), β̇(t) [deg, deg/s] sampled every `sample_dt` over `[t_from, t_end]` from `x0`
/// (exact propagator, Δt = 1e-3 s).
pub(crate) fn beta_history(
    case: &studies::sweep::Case,
    x0: &[f64],
    t_end: f64,
    t_from: f64,
    sample_dt: f64,
) -> Result<Vec<(f64, f64, f64)>, ReproError> {
    hinge_history(case, 2, x0, t_end, t_from, sample_dt)
}

/// `(t, x_l(t), ẋ_l(t))` of physical DOF `l` [s, deg, deg/s] sampled every `sample_dt` over
/// `[t_from, t_end]` from `x0` (exact propagator, Δt = 1e-3 s).
pub(crate) fn hinge_history(
    case: &studies::sweep::Case,
    l: usize,
    x0: &[f64],
    t_end: f64,
    t_from: f64,
    sample_dt: f64,
) -> Result<Vec<(f64, f64, f64)>, ReproError> {
    use henon::Integrator;
    let m = &case.model;
    let (k, kv) = match (m.displacement_index(l), m.velocity_index(l)) {
        (Some(k), Some(v)) => (k, v),
        _ => return Err(ReproError::Integration(format!("DOF {l} is not a state"))),
    };
    let sys = dynsys::AeroPiecewise::new(m, case.speed, &case.nonlinearities)?;
    let dt = 1e-3;
    let st = henon::Settings::new(dt, t_end)
        .map_err(|e| ReproError::Integration(e.to_string()))?
        .with_sampling((sample_dt / dt).round().max(1.0) as usize)
        .with_event_recording(false);
    let out = henon::ExactAffine::new(&sys)
        .and_then(|mut ex| ex.integrate(0.0, x0, &st, &[]))
        .map_err(|e| ReproError::Integration(e.to_string()))?;
    Ok(out
        .samples
        .iter()
        .filter(|s| s.t >= t_from)
        .map(|s| (s.t, s.x[k].to_degrees(), s.x[kv].to_degrees()))
        .collect())
}

/// Every target, in the order `all` runs them.
pub const ALL_TARGETS: &[&str] = &[
    "linear",
    "integration",
    "ch3",
    "ch4",
    "ch5",
    "continuation",
    "wings",
];

/// Output of one target: records plus named files (relative path → contents).
#[derive(Debug, Default)]
pub struct Output {
    /// Compared quantities.
    pub records: Vec<Record>,
    /// Files to write under the output directory (figures, data).
    pub files: Vec<(String, Vec<u8>)>,
}

/// Runs one target (not `all`).
pub fn run_target(name: &str, progress: &dyn Progress) -> Result<Output, ReproError> {
    match name {
        "linear" => linear::run(progress),
        "integration" => integration::run(progress),
        "ch4" => ch4::run(progress),
        "ch3" => ch3::run(progress),
        "ch5" => ch5::run(progress),
        "continuation" => continuation::run(progress),
        "wings" => wings::run(progress),
        other => Err(ReproError::UnknownTarget(other.to_string())),
    }
}

/// How a target computes its numbers, for the index's run-time table.
pub fn method_note(target: &str) -> &'static str {
    match target {
        "linear" => {
            "V-g-f sweeps with MAC tracking, every g = 0 crossing refined to 1e-6 m/s; \
             exact Theodorsen determinant as a cross-check"
        }
        "integration" => {
            "RK4/RK5 + Hénon against the exact piecewise-affine propagator; \
             RK reference at Δt = 1e-6 s"
        }
        "ch3" => {
            "14 airspeed/gap/asymmetry/friction continuation sweeps (x⁰ continuation, Eq. 15 \
             LCO stop, 70 s max) in parallel, exact propagator Δt = 2e-3 s"
        }
        "ch4" => {
            "classic ELT (100 p), HB3 Newton continuation, iterative ELT (100 p × 5 torques, \
             p in parallel, friction-free scan shared), time-domain sweeps as ch3"
        }
        "ch5" => {
            "three scenarios × 100 speeds × both directions (parallel), Poincaré sections \
             from exact event states, modal-IC runs in parallel; exact propagator Δt = 2e-3 s"
        }
        "continuation" => {
            "shooting with exact monodromy (matrix exponentials, saltation matrices), Floquet \
             multipliers, pseudo-arclength continuation with bifurcation location and branch \
             switching; starts from time-domain LCOs and every DF root (A1, A2, A3 ii/iii)"
        }
        "wings" => {
            "strip-theory Goland wing (Theodorsen strips, cantilever modes, Roger fit): V-g-f \
             with mode convergence; with an aileron freeplay: gap flutter, classic ELT, \
             time-domain airspeed sweeps up and down (exact propagator, 40 s per point)"
        }
        _ => "",
    }
}

/// Writes `out` under `dir`: every file, `<target>.md` (the comparison table) and last
/// `<target>.jsonl`, each atomically.
pub fn write_output(dir: &Path, target: &str, out: &Output) -> Result<(), ReproError> {
    let io = |path: PathBuf| move |source| ReproError::Io { path, source };
    for (rel, bytes) in &out.files {
        let p = dir.join(rel);
        write_atomic(&p, bytes).map_err(io(p.clone()))?;
    }
    let p = dir.join(format!("{target}.md"));
    let table = format!(
        "# Reproduction: `{target}`\n\n{}",
        studies::report::markdown_table(&out.records)
    );
    write_atomic(&p, table.as_bytes()).map_err(io(p.clone()))?;
    let p = dir.join(format!("{target}.jsonl"));
    write_jsonl(&p, &out.records).map_err(io(p.clone()))?;
    Ok(())
}

/// The contact sheet `figures.html` of a run: for each target that ran, in run order, a
/// heading, its method and a link to its table (`<target>.md`), then its figures (paths
/// relative to the output directory, as in [`Output::files`]) as thumbnails linking to the
/// SVGs ([`figures::gallery`]). Only what the run produced is listed.
pub fn figures_html<T: AsRef<str>, S: AsRef<str>>(targets: &[(T, Vec<S>)]) -> String {
    use figures::gallery::{escape, href, thumbnails};
    let n: usize = targets.iter().map(|(_, f)| f.len()).sum();
    let mut body = format!(
        "<p>Generated by <code>cargo xtask reproduce</code>: {n} figure(s) of {} target(s). \
         Each thumbnail links to its SVG; the comparison tables are in <a href=\"index.md\">index.md</a>.</p>\n<ul>\n",
        targets.len()
    );
    for (t, figs) in targets {
        let t = t.as_ref();
        body.push_str(&format!(
            "<li><a href=\"#{id}\"><code>{t}</code></a> ({} figure(s))</li>\n",
            figs.len(),
            id = href(t),
            t = escape(t)
        ));
    }
    body.push_str("</ul>\n");
    for (t, figs) in targets {
        let t = t.as_ref();
        body.push_str(&format!(
            "<h2 id=\"{id}\"><code>{te}</code></h2>\n<p>{}. Table: <a href=\"{id}.md\">{te}.md</a>.</p>\n",
            escape(method_note(t)),
            id = href(t),
            te = escape(t)
        ));
        if figs.is_empty() {
            body.push_str("<p>No figures.</p>\n");
        }
        body.push_str(&thumbnails(figs));
    }
    figures::gallery::page("Thesis reproduction: figures", &body)
}

/// Ids recorded more than once across `outputs` (target name, its output), each with the
/// targets that record it: one quantity has one record across `all`.
pub fn duplicate_ids(outputs: &[(&str, &Output)]) -> Vec<(String, Vec<String>)> {
    let mut by_id: std::collections::BTreeMap<&str, Vec<String>> = Default::default();
    for (target, out) in outputs {
        for r in &out.records {
            by_id.entry(&r.id).or_default().push(target.to_string());
        }
    }
    by_id
        .into_iter()
        .filter(|(_, t)| t.len() > 1)
        .map(|(id, t)| (id.to_string(), t))
        .collect()
}
