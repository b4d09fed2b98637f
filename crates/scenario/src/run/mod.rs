//! Running a scenario's analyses: V-g-f flutter (§4.1.2, Fig. 20), time histories with LCO
//! detection (§3.1–3.3, Eq. 15), bifurcation sweeps (§3.3, §5.3.2 modal initial conditions),
//! Poincaré sections (§5.3.1), and the chapter-4 frequency-domain methods (classic ELT with
//! Eq. 16, HB3 of Eq. 17–19, iterative ELT of §4.2.2).
//!
//! Each analysis returns its JSON result and its files; a failure of one analysis (an
//! integration that cannot start, a failed eigen-decomposition) is recorded in its result and
//! the others still run. Results never hold NaN: a non-finite number becomes JSON `null` and
//! an empty CSV cell.
//!
//! One module per analysis kind (`flutter`, `simulate`, `bifurcation`, `poincare`,
//! `describing` for the describing function and HB3, `iterative`, `continuation` for
//! `lco-continuation`); this module holds what
//! they share and the dispatch in [`run`]. A new kind is one new file and one match arm.

mod bifurcation;
mod continuation;
mod describing;
mod flutter;
mod iterative;
pub mod map;
mod poincare;
mod simulate;

pub(crate) use bifurcation::sweep_values;
pub use continuation::{exploration, start_problems};
pub(crate) use describing::elt_sweep;
pub use flutter::flutter_sweep;
pub use simulate::{simulate_run, SimulateRun};

use std::fmt::Write as _;

use dynsys::AeroelasticModel;
use serde::Serialize;
use serde_json::{json, Value};

use crate::build::Built;
use crate::spec::{
    Analysis, AnalysisSpec, InitialCondition, Integration, LcoDetection, MethodSpec, Nonlinearity,
    Scenario,
};
use studies::sweep::{Case, Classification, Method, Point, RunSettings};

/// Progress of long analyses: the study library's trait, implemented by the front ends (the
/// program's progress bars, the Python package's callback).
pub use studies::progress::{NoProgress, Progress};

/// Outcome of one analysis in the results file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    /// Completed.
    Ok,
    /// Could not be computed; see `error`.
    Failed,
}

/// One analysis in the results file.
#[derive(Debug, Clone, Serialize)]
pub struct AnalysisResult {
    /// The analysis name (prefix of its files).
    pub name: String,
    /// Its kind tag.
    pub kind: String,
    /// Ok or failed.
    pub status: Status,
    /// Why it failed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// Things the user should know about the result (e.g. a nonlinearity a method ignores).
    pub warnings: Vec<String>,
    /// Files written for it, relative to the output directory.
    pub files: Vec<String>,
    /// The computed quantities (per kind; docs/scenario-reference.md).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub result: Option<Value>,
}

/// The results file.
#[derive(Debug, Clone, Serialize)]
pub struct Results {
    /// Results format version.
    pub results_version: u32,
    /// Program name and version.
    pub program: String,
    /// The scenario as run, with every default filled in.
    pub scenario: Scenario,
    /// The Table 1 parameters used (SI, per unit span); absent for a modal model.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub section: Option<aeromodel::SectionParams>,
    /// A modal model's fit report and reduction; absent for a typical section.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub modal: Option<Value>,
    /// A wing's parameters as used (a preset's segments and ailerons written out).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wing: Option<aeromodel::WingParams>,
    /// DOF names in index order.
    pub dof_names: Vec<String>,
    /// Every analysis, in scenario order.
    pub analyses: Vec<AnalysisResult>,
}

impl Results {
    /// Whether any analysis failed.
    pub fn any_failed(&self) -> bool {
        self.analyses.iter().any(|a| a.status == Status::Failed)
    }
}

/// Results and the files to write.
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// The results (written as `results.json`).
    pub results: Results,
    /// Every other file, relative path → contents.
    pub files: Vec<(String, Vec<u8>)>,
}

/// What one analysis produced.
struct Produced {
    result: Value,
    warnings: Vec<String>,
    files: Vec<(String, Vec<u8>)>,
}

type Res<T> = Result<T, String>;

/// Most samples drawn in one time-history figure (each is a marker in the SVG).
const FIGURE_POINTS: usize = 1500;

fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// A number for CSV: empty when not finite (no NaN in any output).
fn c(x: f64) -> String {
    if x.is_finite() {
        format!("{x}")
    } else {
        String::new()
    }
}

/// A number for JSON: `null` when not finite.
fn j(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        Value::Null
    }
}

/// A modal model's part of the results: the fit's method (Roger or minimum-state, with its
/// sweeps), its worst relative error per entry of `Q(ik)` over the table
/// (`rel_max_error[i][j]`), its largest entry, the table's k range, and the MGCS reduction.
fn modal_json(m: &crate::build::ModalBuilt, model: &dynsys::AeroelasticModel) -> Value {
    let r = &m.report;
    let summary = model.fit_summary();
    let rows = |a: &faer::Mat<f64>| -> Vec<Vec<Value>> {
        (0..a.nrows())
            .map(|i| (0..a.ncols()).map(|k| j(a[(i, k)])).collect())
            .collect()
    };
    let mut v = json!({
        "n_coordinates": m.model.n(),
        "dof_names": m.model.dof_names(),
        "dof_units": m.model.dof_units(),
        "b_ref_m": m.model.b_ref,
        "k_min": m.model.k.first().copied().map_or(Value::Null, j),
        "k_max": m.model.k.last().copied().map_or(Value::Null, j),
        "n_k": m.model.k.len(),
        "fit": {
            "method": match summary.method {
                aeromodel::RfaMethod::Roger => "roger",
                aeromodel::RfaMethod::MinimumState => "minimum-state",
            },
            "iterations": summary.iterations,
            "converged": summary.converged,
            "worst_rel_error": j(r.worst()),
            "rel_max_error": rows(&r.rel_max_error),
            "rel_rms_error": rows(&r.rel_rms_error),
        },
    });
    if let Some(red) = &m.reduction {
        v["mgcs"] = json!({
            "modes": red.omega.len(),
            "hinge_dofs": red.hinge_dofs,
            "locked_frequencies_hz": red.omega.iter().map(|w| j(w / std::f64::consts::TAU)).collect::<Vec<_>>(),
            "dropped_frequencies_hz": red.omega_all[red.omega.len()..].iter().map(|w| j(w / std::f64::consts::TAU)).collect::<Vec<_>>(),
        });
    }
    v
}

/// A modal model's warning when a motion at `freq_hz` and airspeed `speed` has a reduced
/// frequency `k = 2π f b_ref / V` outside the GAF table (the fit extrapolates there).
fn table_warning(ctx: &Ctx, what: &str, speed: f64, freq_hz: f64) -> Option<String> {
    let m = ctx.built.modal.as_ref()?;
    let (lo, hi) = (*m.model.k.first()?, *m.model.k.last()?);
    if !(speed > 0.0 && freq_hz > 0.0) {
        return None;
    }
    let k = std::f64::consts::TAU * freq_hz * m.model.b_ref / speed;
    (k > hi || k < lo).then(|| {
        format!(
            "{what} at {freq_hz:.4} Hz and {speed} m/s has reduced frequency k = 2 pi f b_ref / V = {k:.4}, outside the GAF table's k = {lo} to {hi} (airfoil.modal.k): the rational function fit extrapolates the aerodynamics there"
        )
    })
}

/// Internal units (radians, metres, a modal coordinate's own) to the scenario's unit of a
/// DOF (degrees for angles).
fn to_user(rotation: bool, x: f64) -> f64 {
    if rotation {
        x.to_degrees()
    } else {
        x
    }
}

fn to_internal(rotation: bool, x: f64) -> f64 {
    if rotation {
        x.to_radians()
    } else {
        x
    }
}

/// The file unit of a DOF's displacement: `deg`, or `m` (also for a modal coordinate,
/// whose `_m` fields carry its own unit).
fn unit_of(rotation: bool) -> &'static str {
    if rotation {
        "deg"
    } else {
        "m"
    }
}

struct Ctx<'a> {
    built: &'a Built,
    scenario: &'a Scenario,
    progress: &'a dyn Progress,
    options: &'a RunOptions<'a>,
}

/// How [`run_with`] obtains the cases of `map` analyses.
#[derive(Debug, Clone, Copy, Default)]
pub struct RunOptions<'a> {
    /// A directory of per-case records: each finished case is written there atomically, and
    /// a valid record found there (same case scenario, same program) is read back instead of
    /// being recomputed — an interrupted run resumes.
    pub case_store: Option<&'a std::path::Path>,
    /// Records supplied by a merge of shards: every case is taken from here, none computed.
    pub supplied: Option<&'a map::CaseRecords>,
}

impl Ctx<'_> {
    /// Figure title prefix: the scenario's name (when given and short) and the analysis'.
    fn title(&self, a: &Analysis) -> String {
        match &self.scenario.name {
            // Long names would be cut off at the figure's edge.
            Some(n) if !n.is_empty() && n.chars().count() <= 28 => format!("{n} ({})", a.name),
            _ => a.name.clone(),
        }
    }

    /// What case a figure shows, its second title line: the section and every nonlinearity
    /// with its size (in the scenario's units), e.g. `A1 · beta freeplay ±0.5 deg`.
    fn case_label(&self) -> String {
        let mut parts = vec![match &self.scenario.airfoil {
            crate::spec::Airfoil::Preset(p) => p.clone(),
            crate::spec::Airfoil::Table1(_) => "custom section (table1)".into(),
            crate::spec::Airfoil::Parts(_) => "custom section (parts)".into(),
            crate::spec::Airfoil::Modal(_) => {
                format!("modal model ({} DOFs)", self.model().n_phys())
            }
            crate::spec::Airfoil::Wing(w) => match &w.preset {
                Some(p) => format!("{p} wing ({} DOFs)", self.model().n_phys()),
                None => format!("strip-theory wing ({} DOFs)", self.model().n_phys()),
            },
        }];
        let num = |x: f64| studies::report::format_sig(x, 6);
        for n in &self.scenario.nonlinearities {
            parts.push(match n {
                Nonlinearity::Freeplay(f) => {
                    let (u, l, r) = if !self.rot(f.dof) {
                        (
                            "m",
                            f.delta_left_m.or(f.delta_m),
                            f.delta_right_m.or(f.delta_m),
                        )
                    } else {
                        (
                            "deg",
                            f.delta_left_deg.or(f.delta_deg),
                            f.delta_right_deg.or(f.delta_deg),
                        )
                    };
                    let (l, r) = (l.unwrap_or(0.0), r.unwrap_or(0.0));
                    if l == r {
                        format!("{} freeplay ±{} {u}", self.name(f.dof), num(l))
                    } else {
                        format!("{} freeplay -{}/+{} {u}", self.name(f.dof), num(l), num(r))
                    }
                }
                Nonlinearity::Friction(f) => {
                    let (v, u) = match (f.torque_nm_per_m, f.force_n_per_m) {
                        (Some(t), _) => (t, "N m/m"),
                        (None, Some(fo)) => (fo, "N/m"),
                        _ => (0.0, ""),
                    };
                    format!("{} friction {} {u}", self.name(f.dof), num(v))
                }
            });
        }
        if self.scenario.nonlinearities.is_empty() {
            parts.push("linear".into());
        }
        parts.join(" · ")
    }

    fn model(&self) -> &AeroelasticModel {
        &self.built.model
    }

    /// Whether DOF `l` is an angle.
    fn rot(&self, l: usize) -> bool {
        self.built.rotation.get(l).copied().unwrap_or(l != 0)
    }

    /// The file unit of DOF `l`.
    fn unit(&self, l: usize) -> &'static str {
        unit_of(self.rot(l))
    }

    /// Internal value of DOF `l` in the file's unit.
    fn to_user(&self, l: usize, x: f64) -> f64 {
        to_user(self.rot(l), x)
    }

    /// File value of DOF `l` in internal units.
    fn to_internal(&self, l: usize, x: f64) -> f64 {
        to_internal(self.rot(l), x)
    }

    fn name(&self, l: usize) -> String {
        self.model()
            .dof_names()
            .get(l)
            .cloned()
            .unwrap_or_else(|| format!("dof{l}"))
    }

    /// `<name>_<unit>` column label of a DOF displacement.
    fn col(&self, l: usize) -> String {
        format!("{}_{}", self.name(l), self.unit(l))
    }

    fn disp(&self, l: usize) -> Res<usize> {
        self.model()
            .displacement_index(l)
            .ok_or_else(|| format!("DOF {l} is not a state of the model"))
    }

    fn vel(&self, l: usize) -> Res<usize> {
        self.model()
            .velocity_index(l)
            .ok_or_else(|| format!("DOF {l} is not a state of the model"))
    }

    /// The nonlinear DOFs in scenario order (each once); all DOFs for a linear scenario.
    fn default_observe(&self) -> Vec<usize> {
        let mut v = Vec::new();
        for n in &self.scenario.nonlinearities {
            let d = match n {
                Nonlinearity::Freeplay(f) => f.dof,
                Nonlinearity::Friction(f) => f.dof,
            };
            if !v.contains(&d) {
                v.push(d);
            }
        }
        if v.is_empty() {
            v = (0..self.model().n_phys()).collect();
        }
        v
    }

    fn observe(&self, given: &[usize]) -> Vec<usize> {
        if given.is_empty() {
            self.default_observe()
        } else {
            given.to_vec()
        }
    }

    /// The initial state: the given conditions, or 1° (1 cm on the plunge) on `default_dof`.
    fn x0(&self, ics: &[InitialCondition], default_dof: usize) -> Res<Vec<f64>> {
        let mut x = vec![0.0; self.model().n_states()];
        if ics.is_empty() {
            let v = if self.rot(default_dof) { 1.0 } else { 0.01 };
            x[self.disp(default_dof)?] = self.to_internal(default_dof, v);
            return Ok(x);
        }
        for ic in ics {
            let l = ic.dof;
            if let Some(u) = ic.displacement_deg.or(ic.displacement_m) {
                x[self.disp(l)?] = self.to_internal(l, u);
            }
            if let Some(v) = ic.velocity_deg_s.or(ic.velocity_m_s) {
                x[self.vel(l)?] = self.to_internal(l, v);
            }
        }
        Ok(x)
    }

    fn case(&self, speed: f64, observe: Vec<usize>) -> Case {
        Case {
            model: self.model().clone(),
            speed,
            nonlinearities: self.built.nonlinearities.clone(),
            observe,
        }
    }
}

fn method(m: MethodSpec) -> Method {
    match m {
        MethodSpec::Exact => Method::Exact,
        MethodSpec::Rk4Henon => Method::Rk4Henon,
        MethodSpec::Rk5Henon => Method::Rk5Henon,
    }
}

fn run_settings(i: &Integration, l: &LcoDetection, t_max: f64) -> RunSettings {
    RunSettings {
        dt: i.dt_s,
        t_max,
        method: method(i.method),
        lco_package: l.package,
        lco_tol: l.tolerance_internal(),
        lco_packages: l.identical_packages,
        sample_dt: l.sample_dt(i.dt_s),
        n_harmonics: l.n_harmonics,
        divergence_bound: i.divergence_bound,
        ..RunSettings::default()
    }
}

fn class_name(c: Classification) -> &'static str {
    match c {
        Classification::Decay => "decay",
        Classification::Lco => "lco",
        Classification::QuasiPeriodicOrChaotic => "quasi-periodic-or-chaotic",
        Classification::Divergent => "divergent",
        Classification::Growing => "growing",
        Classification::Drift => "drift",
        Classification::Undetermined => "undetermined",
    }
}

fn svg_file(
    name: &str,
    svg: Result<String, figures::PlotError>,
    warnings: &mut Vec<String>,
    files: &mut Vec<(String, Vec<u8>)>,
) {
    match svg {
        Ok(s) => files.push((name.to_string(), s.into_bytes())),
        // A figure without data (e.g. a run that diverged at once) is a note, not a failure.
        Err(e) => warnings.push(format!("figure {name} not drawn: {e}")),
    }
}

// ---------------------------------------------------------------- flutter

/// Per observed DOF: extremes (inversion points) and their range, in the DOF's unit.
fn dof_summaries(ctx: &Ctx, observe: &[usize], p: &Point) -> Vec<Value> {
    observe
        .iter()
        .zip(&p.extremes)
        .map(|(&l, e)| {
            let u = ctx.unit(l);
            let e: Vec<f64> = e.iter().map(|&x| ctx.to_user(l, x)).collect();
            let (lo, hi) = studies::sweep::min_max(&e);
            let mut m = serde_json::Map::new();
            m.insert("dof".into(), json!(l));
            m.insert("name".into(), json!(ctx.name(l)));
            m.insert(
                format!("extremes_{u}"),
                json!(e.iter().map(|&x| j(x)).collect::<Vec<_>>()),
            );
            let some = !e.is_empty();
            m.insert(format!("max_{u}"), if some { j(hi) } else { Value::Null });
            m.insert(format!("min_{u}"), if some { j(lo) } else { Value::Null });
            m.insert(
                format!("peak_to_peak_{u}"),
                if some { j(hi - lo) } else { Value::Null },
            );
            Value::Object(m)
        })
        .collect()
}

fn point_json(ctx: &Ctx, observe: &[usize], p: &Point, value: f64) -> Value {
    let l0 = observe[0];
    let u = ctx.unit(l0);
    let mut m = serde_json::Map::new();
    m.insert("value".into(), j(value));
    m.insert("classification".into(), json!(class_name(p.class)));
    m.insert("lco_detected".into(), json!(p.class == Classification::Lco));
    m.insert("f1_hz".into(), j(p.f1_hz));
    m.insert(
        "lco_frequency_hz".into(),
        p.lco_frequency_hz.map_or(Value::Null, j),
    );
    m.insert("harmonics_dof".into(), json!(l0));
    m.insert(
        format!("harmonics_{u}"),
        json!(p
            .harmonics
            .iter()
            .map(|&x| j(ctx.to_user(l0, x)))
            .collect::<Vec<_>>()),
    );
    m.insert(format!("mean_{u}"), j(ctx.to_user(l0, p.mean)));
    m.insert("t_stop_s".into(), j(p.t_stop));
    m.insert("spectrum_dt_s".into(), j(p.spectrum_dt));
    m.insert("dofs".into(), Value::Array(dof_summaries(ctx, observe, p)));
    Value::Object(m)
}

/// What a reader of a point's numbers must know: an undetermined, growing or drifting motion,
/// a spectrum sampled more finely than asked, an f₁ that is not the detector's frequency.
fn point_notes(p: &Point, sample_dt: f64) -> Vec<String> {
    let mut v = Vec::new();
    if p.chattered {
        v.push(format!(
            "the run stopped at t = {:.4} s: its regions switched in every step for {} steps \
             (chattering; friction_model stick models the stuck hinge without it)",
            p.t_stop,
            studies::sweep::CHATTER_STEPS
        ));
    }
    match p.class {
        Classification::Undetermined if p.chattered => {}
        Classification::Undetermined => v.push(
            "the run is too short to classify its motion (fewer than 16 samples in its steady \
             window, or too few inversion points in less than two periods of the slowest mode): \
             lengthen t_end_s"
                .into(),
        ),
        Classification::Growing => v.push(
            "the motion grows through the run without reaching the divergence bound \
             (an instability slower than the run): its extremes and harmonics are not steady"
                .into(),
        ),
        Classification::Decay if p.still_decaying => v.push(
            "the motion is still decaying at the end of the run (every region of the system is \
             damped and the envelope falls through the last 60 % of the run without reaching \
             the decay tolerance): its extremes and harmonics are not steady; a longer t_end_s \
             lets it decay"
                .into(),
        ),
        Classification::Drift => v.push(
            "the motion drifts (its mean moves more than it oscillates): no f1 or harmonics".into(),
        ),
        _ => {}
    }
    if p.spectrum_dt < sample_dt {
        v.push(format!(
            "sample_dt_s = {sample_dt} s cannot resolve the harmonics up to U_{} of this motion: \
             its spectrum was sampled every {:.3e} s instead",
            p.harmonics.len(),
            p.spectrum_dt
        ));
    }
    if let Some(f) = p.lco_frequency_hz {
        if p.f1_hz > 0.0 && (p.f1_hz - f).abs() > 1e-3 * f {
            v.push(format!(
                "f1 = {:.6} Hz (the strongest line of the spectrum) differs from the LCO \
                 detector's frequency {f:.6} Hz (one over its period): the period holds {:.2} \
                 cycles of the strongest line",
                p.f1_hz,
                p.f1_hz / f
            ));
        }
    }
    v
}

/// §3.1–3.3: one run with the LCO detector of Eq. 15 (inversion points, f₁, `U₁…U_n` of
/// the steady window), and the sampled history of the same system and method.
/// The (displacement, rate) state indices of every physical DOF.
/// `t_s` and every DOF's displacement and rate in the scenario's units, one row per state
/// (time histories and Poincaré points): `u = T u_model` (a DOF that is a state is read
/// exactly; an elastic coordinate of an MGCS model, or a coordinate replaced by a hinge, is
/// reconstructed through the basis).
fn state_csv<'a>(ctx: &Ctx, rows: impl Iterator<Item = (f64, &'a [f64])>) -> String {
    let m = ctx.model();
    let (n, np) = (m.n(), m.n_phys());
    let t = m.basis();
    let mut csv = String::from("t_s");
    for l in 0..np {
        let _ = write!(csv, ",{},{}_dot_{}_s", ctx.col(l), ctx.name(l), ctx.unit(l));
    }
    csv.push('\n');
    csv.reserve(rows.size_hint().0 * (1 + 2 * np) * 22);
    // Written in place (no string per number): a long history is mostly this loop.
    let num = |csv: &mut String, x: f64| {
        if x.is_finite() {
            let _ = write!(csv, "{x}");
        }
    };
    for (time, x) in rows {
        num(&mut csv, time);
        for l in 0..np {
            let read = |off: usize| -> f64 {
                match (m.displacement_index(l), m.velocity_index(l)) {
                    (Some(d), Some(v)) => x[if off == 0 { v } else { d }],
                    _ => (0..n).map(|j| t[(l, j)] * x[off + j]).sum(),
                }
            };
            csv.push(',');
            num(&mut csv, ctx.to_user(l, read(n)));
            csv.push(',');
            num(&mut csv, ctx.to_user(l, read(0)));
        }
        csv.push('\n');
    }
    csv
}

/// The explicit-method steps of `scenario` beyond their stability limit (issue 11, item 7):
/// one problem at `analyses[i].integration.dt_s` per such analysis, naming the value of the
/// swept parameter (or the speed) where the limit is smallest. `run` refuses the same steps
/// point by point; this lets `check` refuse them before anything runs.
pub fn step_problems(scenario: &Scenario, built: &Built) -> Vec<crate::Problem> {
    let ctx = Ctx {
        built,
        scenario,
        progress: &NoProgress,
        options: &RunOptions::default(),
    };
    let mut out = Vec::new();
    for (i, a) in scenario.analyses.iter().enumerate() {
        let (integ, cases, label): (&Integration, Res<Vec<(f64, Case)>>, String) = match &a.spec {
            AnalysisSpec::Simulate(x) => (
                &x.integration,
                Ok(vec![(
                    x.speed_m_s,
                    ctx.case(x.speed_m_s, ctx.observe(&x.observe)),
                )]),
                "V".into(),
            ),
            AnalysisSpec::Poincare(x) => (
                &x.integration,
                Ok(vec![(x.speed_m_s, ctx.case(x.speed_m_s, ctx.observe(&[])))]),
                "V".into(),
            ),
            AnalysisSpec::Bifurcation(b) => (
                &b.integration,
                bifurcation::step_cases(&ctx, b),
                match b.parameter {
                    crate::spec::ParameterSpec::Airspeed => "V".into(),
                    _ => format!(
                        "the swept value (at V = {} m/s)",
                        b.speed_m_s.unwrap_or(0.0)
                    ),
                },
            ),
            _ => continue,
        };
        if integ.method == MethodSpec::Exact {
            continue;
        }
        // A case the model layer rejects is the run's to report, with its own message.
        let Ok(cases) = cases else { continue };
        let mut worst: Option<(f64, henon::StepLimit)> = None;
        for (v, case) in &cases {
            if let Ok(Some(l)) = studies::sweep::step_limit(case, method(integ.method)) {
                if worst.as_ref().is_none_or(|w| l.dt < w.1.dt) {
                    worst = Some((*v, l));
                }
            }
        }
        let Some((v, l)) = worst else { continue };
        if let Some(e) = studies::sweep::unstable_step(method(integ.method), integ.dt_s, &l) {
            let at = if label == "V" {
                format!("V = {v} m/s")
            } else {
                format!("{label} {v}")
            };
            let whole = if cases.len() > 1 {
                format!(
                    " (the smallest limit over the {} values of the sweep)",
                    cases.len()
                )
            } else {
                String::new()
            };
            out.push(crate::Problem::new(
                format!("analyses[{i}].integration.dt_s"),
                format!("{e}; at {at}{whole}"),
            ));
        }
    }
    out
}

/// Slip-only friction taken literally (Eq. 2, `sign(β̇)` with no stick phase) on a time-domain
/// analysis: wherever the friction torque exceeds the restoring torque the sign law chatters
/// and the stepped solution can gain energy (a campaign run at rest crept against its spring
/// at 10 deg/s; at 30 m/s a C = 1 N m/m friction alone gave a ±12.6° "oscillation"). The
/// warning says so on every such result; the stick model has no such artefact.
fn slip_only_warning(scenario: &Scenario, spec: &AnalysisSpec) -> Option<String> {
    let time_domain = matches!(
        spec,
        AnalysisSpec::Simulate(_) | AnalysisSpec::Bifurcation(_) | AnalysisSpec::Poincare(_)
    );
    let acts = scenario.nonlinearities.iter().any(|n| match n {
        Nonlinearity::Friction(f) => f.torque_nm_per_m.or(f.force_n_per_m).unwrap_or(0.0) > 0.0,
        Nonlinearity::Freeplay(_) => false,
    });
    (time_domain && acts && scenario.friction_model == crate::spec::FrictionModelSpec::SlipOnly)
        .then(|| {
            "friction_model slip-only (Eq. 2 literally, no stick phase): where the friction \
             exceeds the restoring force its sign chatters and the stepped solution can gain \
             energy, so amplitudes and classes may be numerical artefacts; friction_model \
             stick (the default) has a stick phase and no such artefact"
                .to_string()
        })
}

/// Largest angle \[deg\] of a DOF in a result before it carries a warning: the equations of
/// motion are linearised for small angles (§2.2.1, Eq. 4: `sin θ ≈ θ`, `cos θ ≈ 1`, `θ²`
/// neglected) and the aerodynamics are Theodorsen's thin-airfoil attached flow (§2.2.2). At
/// 15° `cos θ ≈ 1` is already 3.4 % off and `sin θ ≈ θ` 1.1 %, and real sections stall at
/// about 12–16° angle of attack: an LCO this large (a 10⁴° freeplay gave a 30 947° "LCO")
/// is a number of the model far outside the range where it describes an airfoil.
pub const SMALL_ANGLE_LIMIT_DEG: f64 = 15.0;

/// The result fields that hold angles the motion reaches (in `_deg` for a rotation DOF; the
/// inputs such as `delta_deg` are not among them).
const REACHED_ANGLE_KEYS: [&str; 8] = [
    "amplitude_deg",
    "df_amplitude_deg",
    "u3_deg",
    "max_amplitude_deg",
    "harmonics_deg",
    "max_deg",
    "min_deg",
    "extremes_deg",
];

/// The warning for a result whose angles go beyond [`SMALL_ANGLE_LIMIT_DEG`], naming the
/// largest one, its place in the result and its DOF; `None` when every angle is within it.
/// Applied to every analysis' result (time runs, sweeps, DF/HB3/iterative branches,
/// continuation orbits, a map's envelope and cases alike); points classified `divergent` are
/// skipped (their size is the divergence bound, and their class already says it).
pub(crate) fn large_angle_warning(result: &Value, dof_names: &[String]) -> Option<String> {
    type Worst = Option<(f64, String, Option<u64>)>;
    fn keep(worst: &mut Worst, x: f64, at: String, dof: Option<u64>) {
        if x.is_finite() && worst.as_ref().is_none_or(|w| x.abs() > w.0) {
            *worst = Some((x.abs(), at, dof));
        }
    }
    fn walk(v: &Value, path: &str, dof: Option<u64>, worst: &mut Worst) {
        match v {
            Value::Object(o) => {
                if o.get("classification").and_then(Value::as_str) == Some("divergent") {
                    return;
                }
                let dof = o
                    .get("dof")
                    .or_else(|| o.get("harmonics_dof"))
                    .or_else(|| o.get("amplitude_dof"))
                    .and_then(Value::as_u64)
                    .or(dof);
                for (k, x) in o {
                    let at = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    if REACHED_ANGLE_KEYS.contains(&k.as_str()) {
                        match x {
                            Value::Array(a) => {
                                for (i, y) in a.iter().enumerate() {
                                    if let Some(y) = y.as_f64() {
                                        keep(worst, y, format!("{at}[{i}]"), dof);
                                    }
                                }
                            }
                            _ => {
                                if let Some(y) = x.as_f64() {
                                    keep(worst, y, at, dof);
                                }
                            }
                        }
                    } else if x.is_object() || x.is_array() {
                        walk(x, &at, dof, worst);
                    }
                }
            }
            Value::Array(a) => {
                for (i, x) in a.iter().enumerate() {
                    walk(x, &format!("{path}[{i}]"), dof, worst);
                }
            }
            _ => {}
        }
    }
    let mut worst = None;
    walk(result, "", None, &mut worst);
    let (x, at, dof) = worst?;
    if x <= SMALL_ANGLE_LIMIT_DEG {
        return None;
    }
    let name = dof
        .and_then(|d| {
            dof_names
                .get(d as usize)
                .map(|n| format!(" of DOF {d} ({n})"))
        })
        .unwrap_or_default();
    Some(format!(
        "angles beyond the small-angle range: {}°{name} at result.{at}; the model linearises the motion for small angles (thesis Eq. 4: sin θ ≈ θ, cos θ ≈ 1) and its aerodynamics are thin-airfoil attached flow (Theodorsen), valid to about {SMALL_ANGLE_LIMIT_DEG}°: amplitudes this large are outside the model's validity, not a prediction for a real section",
        if x < 1e6 {
            format!("{x:.2}")
        } else {
            format!("{x:.3e}")
        }
    ))
}

/// Runs every analysis of a built scenario.
///
/// The scenario is validated again (it is cheap): a library caller that skipped
/// [`super::load`] gets every analysis failed with the problems, not undefined behaviour of
/// the analyses on out-of-range input.
pub fn run(scenario: &Scenario, built: &Built, progress: &dyn Progress) -> RunOutput {
    run_with(scenario, built, progress, &RunOptions::default())
}

/// [`run`], with the case store or the supplied cases of `map` analyses ([`RunOptions`]).
pub fn run_with(
    scenario: &Scenario,
    built: &Built,
    progress: &dyn Progress,
    options: &RunOptions,
) -> RunOutput {
    let ctx = Ctx {
        built,
        scenario,
        progress,
        options,
    };
    let problems = super::validate::validate(scenario);
    let invalid = (!problems.is_empty()).then(|| {
        let list: Vec<String> = problems.iter().map(|p| p.to_string()).collect();
        format!("invalid scenario: {}", list.join("; "))
    });
    let mut slots: Vec<Option<AnalysisResult>> = vec![None; scenario.analyses.len()];
    let mut files = Vec::new();
    // Two passes: an `lco-continuation` overlays the results of the scenario's other analyses
    // (its bifurcation sweeps and describing-function branches) wherever they are in the file,
    // so it runs after them; the results keep the file's order.
    for second in [false, true] {
        for (i, a) in scenario.analyses.iter().enumerate() {
            let is_continuation = matches!(a.spec, AnalysisSpec::LcoContinuation(_));
            if is_continuation != second {
                continue;
            }
            let others: Vec<(&Analysis, &Value)> = scenario
                .analyses
                .iter()
                .zip(&slots)
                .filter_map(|(a, r)| Some((a, r.as_ref()?.result.as_ref()?)))
                .collect();
            let produced = match &a.spec {
                _ if invalid.is_some() => Err(invalid.clone().unwrap_or_default()),
                AnalysisSpec::Flutter(f) => flutter::flutter(&ctx, a, f),
                AnalysisSpec::Simulate(s) => simulate::simulate(&ctx, a, s),
                AnalysisSpec::Bifurcation(b) => bifurcation::bifurcation(&ctx, a, b),
                AnalysisSpec::Poincare(p) => poincare::poincare(&ctx, a, p),
                AnalysisSpec::DescribingFunction(e) => describing::elt(&ctx, a, e, false),
                AnalysisSpec::Hb3(e) => describing::elt(&ctx, a, e, true),
                AnalysisSpec::IterativeElt(e) => iterative::iterative(&ctx, a, e),
                AnalysisSpec::Map(m) => map::map(&ctx, a, m),
                AnalysisSpec::LcoContinuation(k) => continuation::continuation(&ctx, a, k, &others),
            };
            progress.finish();
            let slip_warning = slip_only_warning(scenario, &a.spec);
            slots[i] = Some(match produced {
                Ok(mut p) => {
                    p.warnings.extend(slip_warning);
                    p.warnings
                        .extend(large_angle_warning(&p.result, built.model.dof_names()));
                    let names = p.files.iter().map(|f| f.0.clone()).collect();
                    files.extend(p.files);
                    AnalysisResult {
                        name: a.name.clone(),
                        kind: a.spec.kind().into(),
                        status: Status::Ok,
                        error: None,
                        warnings: p.warnings,
                        files: names,
                        result: Some(p.result),
                    }
                }
                Err(e) => AnalysisResult {
                    name: a.name.clone(),
                    kind: a.spec.kind().into(),
                    status: Status::Failed,
                    error: Some(e),
                    warnings: Vec::new(),
                    files: Vec::new(),
                    result: None,
                },
            });
        }
    }
    let analyses: Vec<AnalysisResult> = slots.into_iter().flatten().collect();
    RunOutput {
        results: Results {
            results_version: 1,
            program: format!("freeplay {}", env!("CARGO_PKG_VERSION")),
            scenario: scenario.clone(),
            section: built.params.clone(),
            modal: built.modal.as_ref().map(|m| modal_json(m, &built.model)),
            wing: built.wing.as_ref().map(|w| w.params().clone()),
            dof_names: built.model.dof_names().to_vec(),
            analyses,
        },
        files,
    }
}
