//! What every analysis kind runs with: the context of the run ([`Ctx`]: the built model, the
//! scenario, progress, the map options), its output type ([`Produced`]), and the helpers the
//! kinds share — numbers for CSV and JSON without NaN, the time-domain settings of
//! `studies::sweep`, the JSON of a time-domain point, the state CSV, figure files and the
//! explicit-step check.

use std::fmt::Write as _;

use dynsys::AeroelasticModel;
use serde_json::{json, Value};
use studies::sweep::{Case, Classification, Method, Point, RunSettings};

use super::error::AnalysisError;
use super::{Analysis, Scenario};
use crate::build::Built;
use crate::dof::{to_internal, to_user, unit_of};
use crate::problem::Problem;
use crate::progress::Progress;
use crate::spec::{InitialCondition, Integration, LcoDetection, MethodSpec, Nonlinearity};

/// What one analysis produced: its result (typed, or the JSON of `results.json`), its warnings
/// and its files.
pub(crate) struct Produced<T = Value> {
    pub result: T,
    pub warnings: Vec<String>,
    pub files: Vec<(String, Vec<u8>)>,
}

impl<T> Produced<T> {
    /// The same warnings and files with the result turned by `f`.
    pub(crate) fn map<U>(self, f: impl FnOnce(T) -> U) -> Produced<U> {
        Produced {
            result: f(self.result),
            warnings: self.warnings,
            files: self.files,
        }
    }
}

/// The result of an analysis step: its value, or why the analysis failed.
pub(crate) type Res<T> = Result<T, AnalysisError>;

/// Most samples drawn in one time-history figure (each is a marker in the SVG).
pub(crate) const FIGURE_POINTS: usize = 1500;

/// A lower crate's error as the analysis' error (its typed variant, the error kept as the
/// source): `.map_err(err)` where `?` alone cannot convert (a closure's value).
pub(crate) fn err<E: Into<AnalysisError>>(e: E) -> AnalysisError {
    e.into()
}

/// A sweep's error as the analysis' error ([`AnalysisError::Study`], which reads it in the
/// scenario file's words: [`super::error::sweep_message`]).
pub(crate) fn sweep_err(e: studies::sweep::SweepError) -> AnalysisError {
    AnalysisError::Study(e)
}

/// A number for CSV: empty when not finite (no NaN in any output).
pub(crate) fn c(x: f64) -> String {
    if x.is_finite() {
        format!("{x}")
    } else {
        String::new()
    }
}

/// A number for JSON: `null` when not finite.
pub(crate) fn j(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        Value::Null
    }
}

/// A modal model's warning when a motion at `freq_hz` and airspeed `speed` has a reduced
/// frequency `k = 2π f b_ref / V` outside the GAF table (the fit extrapolates there).
pub(crate) fn table_warning(ctx: &Ctx, what: &str, speed: f64, freq_hz: f64) -> Option<String> {
    let m = ctx.built.modal.as_ref()?;
    let (lo, hi) = (*m.model.k.first()?, *m.model.k.last()?);
    if !(speed > 0.0 && freq_hz > 0.0) {
        return None;
    }
    let k = std::f64::consts::TAU * freq_hz * m.model.b_ref / speed;
    // A doublet-lattice wing's table is computed at aerodynamics.k_values.
    let field = if ctx.built.dlm.is_some() {
        "aerodynamics.k_values"
    } else {
        "airfoil.modal.k"
    };
    (k > hi || k < lo).then(|| {
        format!(
            "{what} at {freq_hz:.4} Hz and {speed} m/s has reduced frequency k = 2 pi f b_ref / V = {k:.4}, outside the GAF table's k = {lo} to {hi} ({field}): the rational function fit extrapolates the aerodynamics there"
        )
    })
}

pub(crate) struct Ctx<'a> {
    pub built: &'a Built,
    pub scenario: &'a Scenario,
    pub progress: &'a dyn Progress,
    pub options: &'a RunOptions<'a>,
    /// The whole-scenario validation (`crate::validate::validate`, a layer above the kinds),
    /// for the case scenarios a `map` runs; `None` in the contexts that never run a map (the
    /// pre-run checks, a lone `simulate` run).
    pub validate: Option<fn(&Scenario) -> Vec<Problem>>,
    /// Whether this runs one case of a `map` whose cases run in parallel: the cases fill the
    /// cores, so the analysis' own parallel parts (a continuation's walks and switched
    /// branches) run in one thread. Results are identical either way; in one thread a
    /// continuation computes no switched walk it throws away (`orbits::explore_with`).
    pub map_case: bool,
}

/// How `run_with` (crate::run) obtains the cases of `map` analyses.
#[derive(Debug, Clone, Copy, Default)]
pub struct RunOptions<'a> {
    /// A directory of per-case records: each finished case is written there atomically, and
    /// a valid record found there (same case scenario, same program) is read back instead of
    /// being recomputed — an interrupted run resumes.
    pub case_store: Option<&'a std::path::Path>,
    /// Records supplied by a merge of shards: every case is taken from here, none computed.
    pub supplied: Option<&'a super::map::CaseRecords>,
}

/// The options of a run that supplies and stores no `map` cases.
const NO_OPTIONS: RunOptions<'static> = RunOptions {
    case_store: None,
    supplied: None,
};

impl<'a> Ctx<'a> {
    /// A context outside `crate::run::run_with`: no case store or supplied cases, and no
    /// whole-scenario validation (the pre-run checks and a lone `simulate` run no map).
    pub(crate) fn plain(
        built: &'a Built,
        scenario: &'a Scenario,
        progress: &'a dyn Progress,
    ) -> Self {
        Ctx {
            built,
            scenario,
            progress,
            options: &NO_OPTIONS,
            validate: None,
            map_case: false,
        }
    }
}

impl Ctx<'_> {
    /// Figure title prefix: the scenario's name (when given and short) and the analysis'.
    pub(crate) fn title(&self, a: &Analysis) -> String {
        match &self.scenario.name {
            // Long names would be cut off at the figure's edge.
            Some(n) if !n.is_empty() && n.chars().count() <= 28 => format!("{n} ({})", a.name),
            _ => a.name.clone(),
        }
    }

    /// What case a figure shows, its second title line: the section and every nonlinearity
    /// with its size (in the scenario's units), e.g. `A1 · beta freeplay ±0.5 deg`.
    pub(crate) fn case_label(&self) -> String {
        let mut parts = vec![match &self.scenario.airfoil {
            crate::spec::Airfoil::Preset(p) => p.clone(),
            crate::spec::Airfoil::Table1(_) => "custom section (table1)".into(),
            crate::spec::Airfoil::Parts(_) => "custom section (parts)".into(),
            crate::spec::Airfoil::Nondimensional(_) => "nondimensional section".into(),
            crate::spec::Airfoil::Modal(_) => {
                format!("modal model ({} DOFs)", self.model().n_phys())
            }
            crate::spec::Airfoil::Nastran(_) => "NASTRAN modal model".into(),
            crate::spec::Airfoil::FeModes(_) => {
                format!("FE modes, doublet lattice ({} DOFs)", self.model().n_phys())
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

    pub(crate) fn model(&self) -> &AeroelasticModel {
        &self.built.model
    }

    /// Whether DOF `l` is an angle.
    pub(crate) fn rot(&self, l: usize) -> bool {
        self.built.rotation.get(l).copied().unwrap_or(l != 0)
    }

    /// The file unit of DOF `l`.
    pub(crate) fn unit(&self, l: usize) -> &'static str {
        unit_of(self.rot(l))
    }

    /// Internal value of DOF `l` in the file's unit.
    pub(crate) fn to_user(&self, l: usize, x: f64) -> f64 {
        to_user(self.rot(l), x)
    }

    /// File value of DOF `l` in internal units.
    pub(crate) fn to_internal(&self, l: usize, x: f64) -> f64 {
        to_internal(self.rot(l), x)
    }

    pub(crate) fn name(&self, l: usize) -> String {
        self.model()
            .dof_names()
            .get(l)
            .cloned()
            .unwrap_or_else(|| format!("dof{l}"))
    }

    /// `<name>_<unit>` column label of a DOF displacement.
    pub(crate) fn col(&self, l: usize) -> String {
        format!("{}_{}", self.name(l), self.unit(l))
    }

    pub(crate) fn disp(&self, l: usize) -> Res<usize> {
        self.model()
            .displacement_index(l)
            .ok_or(AnalysisError::NotAState { dof: l })
    }

    pub(crate) fn vel(&self, l: usize) -> Res<usize> {
        self.model()
            .velocity_index(l)
            .ok_or(AnalysisError::NotAState { dof: l })
    }

    /// The nonlinear DOFs in scenario order (each once); all DOFs for a linear scenario.
    pub(crate) fn default_observe(&self) -> Vec<usize> {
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

    pub(crate) fn observe(&self, given: &[usize]) -> Vec<usize> {
        if given.is_empty() {
            self.default_observe()
        } else {
            given.to_vec()
        }
    }

    /// The initial state: the given conditions, or 1° (1 cm on the plunge) on `default_dof`.
    pub(crate) fn x0(&self, ics: &[InitialCondition], default_dof: usize) -> Res<Vec<f64>> {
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

    pub(crate) fn case(&self, speed: f64, observe: Vec<usize>) -> Case {
        Case {
            model: self.model().clone(),
            speed,
            nonlinearities: self.built.nonlinearities.clone(),
            observe,
        }
    }
}

pub(crate) fn method(m: MethodSpec) -> Method {
    match m {
        MethodSpec::Exact => Method::Exact,
        MethodSpec::Rk4Henon => Method::Rk4Henon,
        MethodSpec::Rk5Henon => Method::Rk5Henon,
    }
}

pub(crate) fn run_settings(i: &Integration, l: &LcoDetection, t_max: f64) -> RunSettings {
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

pub(crate) fn class_name(c: Classification) -> &'static str {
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

pub(crate) fn svg_file(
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

/// What a reader of a point's numbers must know: an undetermined, growing or drifting motion,
/// a spectrum sampled more finely than asked, an f₁ that is not the detector's frequency.
pub(crate) fn point_notes(p: &Point, sample_dt: f64) -> Vec<String> {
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
pub(crate) fn state_csv<'a>(ctx: &Ctx, rows: impl Iterator<Item = (f64, &'a [f64])>) -> String {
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

/// The time-step check of one time-domain analysis (`analyses[i]`, integrating with
/// `integ`): the stability limit of its explicit method over `cases` (the swept values `v`
/// labelled `label`, `V` for airspeeds), one problem at `integration.dt_s` where the step is
/// beyond the smallest limit.
pub(crate) fn step_problem(
    i: usize,
    integ: &Integration,
    cases: Res<Vec<(f64, Case)>>,
    label: &str,
) -> Option<crate::problem::Problem> {
    if integ.method == MethodSpec::Exact {
        return None;
    }
    // A case the model layer rejects is the run's to report, with its own message.
    let cases = cases.ok()?;
    let mut worst: Option<(f64, henon::StepLimit)> = None;
    for (v, case) in &cases {
        if let Ok(Some(l)) = studies::sweep::step_limit(case, method(integ.method)) {
            if worst.as_ref().is_none_or(|w| l.dt < w.1.dt) {
                worst = Some((*v, l));
            }
        }
    }
    let (v, l) = worst?;
    let e = studies::sweep::unstable_step(method(integ.method), integ.dt_s, &l)?;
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
    Some(
        crate::problem::Problem::new(
            format!("analyses[{i}].integration.dt_s"),
            format!("{}; at {at}{whole}", super::error::sweep_message(&e)),
        )
        .caused_by(e),
    )
}
