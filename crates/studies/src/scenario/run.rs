//! Running a scenario's analyses: V-g-f flutter (§4.1.2, Fig. 20), time histories with LCO
//! detection (§3.1–3.3, Eq. 15), bifurcation sweeps (§3.3, §5.3.2 modal initial conditions),
//! Poincaré sections (§5.3.1), and the chapter-4 frequency-domain methods (classic ELT with
//! Eq. 16, HB3 of Eq. 17–19, iterative ELT of §4.2.2).
//!
//! Each analysis returns its JSON result and its files; a failure of one analysis (an
//! integration that cannot start, a failed eigen-decomposition) is recorded in its result and
//! the others still run. Results never hold NaN: a non-finite number becomes JSON `null` and
//! an empty CSV cell.

use std::fmt::Write as _;

use dynsys::{AeroelasticModel, Direction, SweepSettings};
use freqdomain::{classic_elt, hb3, iterative_elt, EltSettings, IterativeSettings, NewtonSettings};
use henon::Surface;
use serde::Serialize;
use serde_json::{json, Value};

use super::build::Built;
use super::spec::{
    Analysis, AnalysisSpec, BifurcationSpec, CrossingSpec, EltSpec, FlutterSpec, InitialCondition,
    Integration, IterativeSpec, LcoDetection, MethodSpec, Nonlinearity, ParameterSpec,
    PoincareSpec, Scenario, SectionQuantity, SimulateSpec, SweepDirection,
};
use super::validate::{elt_freeplay, unit};
use crate::plot::{line_plot_svg, scatter_svg, vgf_svg, VgfFigure};
use crate::poincare::{distinct_points, run_section, Section, SectionEnd, SectionSettings};
use crate::sweep::{
    independent_runs, run_point, sweep, sweep_both, Case, Classification, Method, Parameter, Point,
    RunSettings,
};

/// Progress of long analyses (a sweep's points, a section run); implemented by the program
/// with progress bars.
pub trait Progress: Sync {
    /// A new analysis with `total` steps begins.
    fn start(&self, name: &str, total: u64);
    /// `n` more steps are done.
    fn inc(&self, n: u64);
    /// The analysis is done.
    fn finish(&self);
}

/// No progress reporting.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoProgress;

impl Progress for NoProgress {
    fn start(&self, _: &str, _: u64) {}
    fn inc(&self, _: u64) {}
    fn finish(&self) {}
}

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
    /// The Table 1 parameters used (SI, per unit span).
    pub section: aeromodel::SectionParams,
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

/// Radians (metres on the plunge) to the scenario's unit of a DOF.
fn to_user(dof: usize, x: f64) -> f64 {
    if dof == 0 {
        x
    } else {
        x.to_degrees()
    }
}

fn to_internal(dof: usize, x: f64) -> f64 {
    if dof == 0 {
        x
    } else {
        x.to_radians()
    }
}

struct Ctx<'a> {
    built: &'a Built,
    scenario: &'a Scenario,
    progress: &'a dyn Progress,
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

    fn model(&self) -> &AeroelasticModel {
        &self.built.model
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
        format!("{}_{}", self.name(l), unit(l))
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
            let v = if default_dof == 0 { 0.01 } else { 1.0 };
            x[self.disp(default_dof)?] = to_internal(default_dof, v);
            return Ok(x);
        }
        for ic in ics {
            let l = ic.dof;
            if let Some(u) = ic.displacement_deg.or(ic.displacement_m) {
                x[self.disp(l)?] = to_internal(l, u);
            }
            if let Some(v) = ic.velocity_deg_s.or(ic.velocity_m_s) {
                x[self.vel(l)?] = to_internal(l, v);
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
        lco_tol: l.tolerance,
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
    }
}

fn svg_file(
    name: &str,
    svg: Result<String, crate::plot::PlotError>,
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

/// The V-g-f grid: `round((v_max − v_min)/step) + 1` speeds, the reproduction's rule
/// (reproduce::linear), so a preset scenario takes the same code path as Table 5.
pub fn flutter_sweep(f: &FlutterSpec) -> SweepSettings {
    let n = f
        .n_points
        .unwrap_or_else(|| ((f.v_max_m_s - f.v_min_m_s) / f.speed_step_m_s).round() as usize + 1);
    SweepSettings::new(f.v_min_m_s, f.v_max_m_s, n.max(2))
}

fn direction_name(d: Direction) -> &'static str {
    match d {
        Direction::Destabilising => "destabilising",
        Direction::Stabilising => "stabilising",
    }
}

/// §4.1.2, Fig. 20 (and Table 4–5 with `zero_stiffness_dofs`): the MAC-tracked V-g-f sweep
/// of `A(V)` (Eq. 22) and every `g = 0` crossing refined to `speed_tol_m_s`.
fn flutter(ctx: &Ctx, a: &Analysis, f: &FlutterSpec) -> Res<Produced> {
    let model = if f.zero_stiffness_dofs.is_empty() {
        ctx.model().clone()
    } else {
        ctx.model()
            .with_zero_stiffness(&f.zero_stiffness_dofs)
            .map_err(err)?
    };
    let settings = flutter_sweep(f);
    let fa = model
        .flutter_analysis(&settings, f.speed_tol_m_s)
        .map_err(err)?;
    let onset = fa.flutter();
    let crossings: Vec<Value> = fa
        .crossings
        .iter()
        .map(|c| {
            json!({
                "speed_m_s": j(c.speed),
                "frequency_hz": j(c.freq_hz),
                "direction": direction_name(c.direction),
                "mode": c.branch,
            })
        })
        .collect();
    let mut csv = String::from("mode,speed_m_s,g,frequency_hz,re_lambda,im_lambda\n");
    for b in &fa.sweep.branches {
        for p in &b.points {
            let _ = writeln!(
                csv,
                "{},{},{},{},{},{}",
                b.id,
                c(p.speed),
                c(p.g),
                c(p.freq_hz),
                c(p.lambda.re),
                c(p.lambda.im)
            );
        }
    }
    let mut ccsv = String::from("speed_m_s,frequency_hz,direction,mode\n");
    for x in &fa.crossings {
        let _ = writeln!(
            ccsv,
            "{},{},{},{}",
            c(x.speed),
            c(x.freq_hz),
            direction_name(x.direction),
            x.branch
        );
    }
    let mut warnings = Vec::new();
    if !ctx.scenario.nonlinearities.is_empty() && f.zero_stiffness_dofs.is_empty() {
        warnings.push("the flutter analysis is linear: it uses the nominal stiffnesses (outside every freeplay) and ignores friction".into());
    }
    if onset.is_none() {
        warnings.push(format!(
            "no destabilising crossing in {}–{} m/s",
            f.v_min_m_s, f.v_max_m_s
        ));
    }
    let mut files = vec![
        (format!("{}.vgf.csv", a.name), csv.into_bytes()),
        (format!("{}.crossings.csv", a.name), ccsv.into_bytes()),
    ];
    let title = format!("{}: V-g-f", ctx.title(a));
    svg_file(
        &format!("{}.vgf.svg", a.name),
        vgf_svg(&VgfFigure::from_analysis(&title, &fa)),
        &mut warnings,
        &mut files,
    );
    Ok(Produced {
        result: json!({
            "flutter_speed_m_s": onset.map(|c| j(c.speed)),
            "flutter_frequency_hz": onset.map(|c| j(c.freq_hz)),
            "crossings": crossings,
            "n_modes": fa.sweep.branches.len(),
            "v_min_m_s": settings.v_min,
            "v_max_m_s": settings.v_max,
            "n_points": settings.n_points,
            "speed_tol_m_s": f.speed_tol_m_s,
            "zero_stiffness_dofs": f.zero_stiffness_dofs,
        }),
        warnings,
        files,
    })
}

// ---------------------------------------------------------------- time domain

/// Per observed DOF: extremes (inversion points) and their range, in the DOF's unit.
fn dof_summaries(ctx: &Ctx, observe: &[usize], p: &Point) -> Vec<Value> {
    observe
        .iter()
        .zip(&p.extremes)
        .map(|(&l, e)| {
            let u = unit(l);
            let e: Vec<f64> = e.iter().map(|&x| to_user(l, x)).collect();
            let (lo, hi) = crate::sweep::min_max(&e);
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
    let u = unit(l0);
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
            .map(|&x| j(to_user(l0, x)))
            .collect::<Vec<_>>()),
    );
    m.insert(format!("mean_{u}"), j(to_user(l0, p.mean)));
    m.insert("t_stop_s".into(), j(p.t_stop));
    m.insert("dofs".into(), Value::Array(dof_summaries(ctx, observe, p)));
    Value::Object(m)
}

/// §3.1–3.3: one run with the LCO detector of Eq. 15 (inversion points, f₁, `U₁…U_n` of
/// the steady window), and the sampled history of the same system and method.
/// The (displacement, rate) state indices of every physical DOF.
fn state_indices(ctx: &Ctx) -> Res<Vec<(usize, usize)>> {
    (0..ctx.model().n_phys())
        .map(|l| Ok((ctx.disp(l)?, ctx.vel(l)?)))
        .collect()
}

/// `t_s` and every DOF's displacement and rate in the scenario's units, one row per state
/// (time histories and Poincaré points).
fn state_csv<'a>(
    ctx: &Ctx,
    idx: &[(usize, usize)],
    rows: impl Iterator<Item = (f64, &'a [f64])>,
) -> String {
    let mut csv = String::from("t_s");
    for l in 0..idx.len() {
        let _ = write!(csv, ",{},{}_dot_{}_s", ctx.col(l), ctx.name(l), unit(l));
    }
    csv.push('\n');
    for (t, x) in rows {
        csv.push_str(&c(t));
        for (l, &(k, v)) in idx.iter().enumerate() {
            let _ = write!(csv, ",{},{}", c(to_user(l, x[k])), c(to_user(l, x[v])));
        }
        csv.push('\n');
    }
    csv
}

fn simulate(ctx: &Ctx, a: &Analysis, s: &SimulateSpec) -> Res<Produced> {
    let observe = ctx.observe(&s.observe);
    let x0 = ctx.x0(&s.initial_conditions, observe[0])?;
    let case = ctx.case(s.speed_m_s, observe.clone());
    let rs = run_settings(&s.integration, &s.lco, s.t_end_s);
    ctx.progress.start(&a.name, 2);
    let summary = run_point(&case, s.speed_m_s, &x0, &rs).map_err(err)?;
    ctx.progress.inc(1);
    // The time history: the same system and method, sampled, without the LCO stop.
    let sys = dynsys::AeroPiecewise::new(ctx.model(), s.speed_m_s, &ctx.built.nonlinearities)
        .map_err(err)?;
    let stride = (s.history_dt() / s.integration.dt_s).round().max(1.0) as usize;
    let settings = henon::Settings::new(s.integration.dt_s, s.t_end_s)
        .and_then(|st| st.with_divergence_bound(s.integration.divergence_bound))
        .map_err(err)?
        .with_sampling(stride)
        .with_event_recording(false);
    let out = crate::sweep::integrate(&sys, method(s.integration.method), &x0, &settings, &[])
        .map_err(err)?;
    ctx.progress.inc(1);
    let idx = state_indices(ctx)?;
    let csv = state_csv(ctx, &idx, out.samples.iter().map(|q| (q.t, q.x.as_slice())));
    let mut warnings = Vec::new();
    let mut files = vec![(format!("{}.history.csv", a.name), csv.into_bytes())];
    // The figures show the steady end of the run: the last 8 periods of f₁ (a 15 Hz LCO over
    // 60 s is a solid band otherwise), thinned to at most FIGURE_POINTS samples; the CSV has
    // every sample.
    let t_last = out.samples.last().map_or(0.0, |x| x.t);
    let window = if summary.f1_hz > 0.0 {
        8.0 / summary.f1_hz
    } else {
        f64::INFINITY
    };
    let t_from = (t_last - window).max(0.0);
    let shown: Vec<&henon::Sample> = out.samples.iter().filter(|x| x.t >= t_from).collect();
    let every = shown.len().div_ceil(FIGURE_POINTS).max(1);
    let shown: Vec<&henon::Sample> = shown.into_iter().step_by(every).collect();
    let series: Vec<(String, Vec<(f64, f64)>)> = observe
        .iter()
        .map(|&l| {
            let k = idx[l].0;
            (
                ctx.col(l),
                shown.iter().map(|s| (s.t, to_user(l, s.x[k]))).collect(),
            )
        })
        .collect();
    svg_file(
        &format!("{}.history.svg", a.name),
        line_plot_svg(
            &format!(
                "{}: time history at {} m/s, t = {:.3}-{:.3} s",
                ctx.title(a),
                s.speed_m_s,
                t_from,
                t_last
            ),
            "t [s]",
            "displacement [deg, m]",
            &series,
            false,
            false,
        ),
        &mut warnings,
        &mut files,
    );
    let l0 = observe[0];
    let (k, v) = idx[l0];
    let portrait = vec![(
        ctx.name(l0),
        shown
            .iter()
            .map(|s| (to_user(l0, s.x[k]), to_user(l0, s.x[v])))
            .collect(),
    )];
    svg_file(
        &format!("{}.phase.svg", a.name),
        line_plot_svg(
            &format!(
                "{}: phase portrait of {}, t = {:.3}-{:.3} s",
                ctx.title(a),
                ctx.name(l0),
                t_from,
                t_last
            ),
            &format!("{} [{}]", ctx.name(l0), unit(l0)),
            &format!("d{}/dt [{}/s]", ctx.name(l0), unit(l0)),
            &portrait,
            false,
            false,
        ),
        &mut warnings,
        &mut files,
    );
    let history_end = match out.stop {
        henon::StopReason::Diverged { .. } => "diverged",
        henon::StopReason::TooManyEvents { .. } => "too-many-events",
        _ => "end-time",
    };
    if history_end == "too-many-events" {
        warnings.push("the time history stopped early: too many switching events in one step (chattering; try friction_model stick or a smaller dt_s)".into());
    }
    let mut result = point_json(ctx, &observe, &summary, s.speed_m_s);
    if let Value::Object(m) = &mut result {
        m.remove("value");
        m.insert("speed_m_s".into(), j(s.speed_m_s));
        m.insert("history_end".into(), json!(history_end));
        m.insert("history_t_end_s".into(), j(out.t));
        m.insert("n_samples".into(), json!(out.samples.len()));
    }
    Ok(Produced {
        result,
        warnings,
        files,
    })
}

/// Scenario unit → library unit of a swept value.
type Conversion = Box<dyn Fn(f64) -> f64 + Sync>;

/// The library parameter and the value mapping (scenario unit → library unit).
fn parameter(ctx: &Ctx, b: &BifurcationSpec) -> Res<(Parameter, Conversion, &'static str)> {
    let idx = |i: Option<usize>| -> Res<(usize, usize)> {
        let i = i.ok_or("missing nonlinearity index")?;
        let (_, k) = *ctx.built.index.get(i).ok_or("bad nonlinearity index")?;
        let dof = match &ctx.scenario.nonlinearities[i] {
            Nonlinearity::Freeplay(f) => f.dof,
            Nonlinearity::Friction(f) => f.dof,
        };
        Ok((k, dof))
    };
    Ok(match b.parameter {
        ParameterSpec::Airspeed => (Parameter::Airspeed, Box::new(|v| v), "m/s"),
        ParameterSpec::FreeplaySize => {
            let (k, dof) = idx(b.nonlinearity)?;
            (
                Parameter::FreeplaySize { index: k },
                Box::new(move |v| to_internal(dof, v)),
                unit(dof),
            )
        }
        ParameterSpec::AsymmetryRatio => {
            let (k, dof) = idx(b.nonlinearity)?;
            let total = to_internal(dof, b.total_deg.unwrap_or(0.0));
            (
                Parameter::AsymmetryRatio { index: k, total },
                Box::new(|v| v),
                "-",
            )
        }
        ParameterSpec::FrictionTorque => {
            let (k, dof) = idx(b.nonlinearity)?;
            (
                Parameter::FrictionTorque { index: k },
                Box::new(|v| v),
                if dof == 0 { "N/m" } else { "N m/m" },
            )
        }
        ParameterSpec::FreeplayRatio => {
            let (v, _) = idx(b.nonlinearity)?;
            let (r, _) = idx(b.reference)?;
            (
                Parameter::FreeplayRatio {
                    varied: v,
                    reference: r,
                },
                Box::new(|v| v),
                "-",
            )
        }
    })
}

/// The grid of a sweep, ascending.
fn sweep_values(b: &BifurcationSpec) -> Vec<f64> {
    let mut v = match (&b.values, b.from, b.to, b.n_points) {
        (Some(v), ..) => v.clone(),
        (None, Some(f), Some(t), Some(n)) if n > 1 => (0..n)
            .map(|i| f + (t - f) * i as f64 / (n - 1) as f64)
            .collect(),
        (None, Some(f), ..) => vec![f],
        _ => Vec::new(),
    };
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

/// §3.3 bifurcation diagrams by continuation (`x⁰ᵢ₊₁ = xᵉⁿᵈᵢ`), up, down or both in
/// parallel, plus §5.3.2's independent runs from modal initial conditions.
fn bifurcation(ctx: &Ctx, a: &Analysis, b: &BifurcationSpec) -> Res<Produced> {
    let observe = ctx.observe(&b.observe);
    let (param, conv, param_unit) = parameter(ctx, b)?;
    let values = sweep_values(b);
    let lib: Vec<f64> = values.iter().map(|&v| conv(v)).collect();
    let speed = b.speed_m_s.unwrap_or(values[0]);
    let case = ctx.case(speed, observe.clone());
    let x0 = ctx.x0(&b.initial_conditions, observe[0])?;
    let rs = run_settings(&b.integration, &b.lco, b.t_max_s);
    let n_branches = if b.direction == SweepDirection::Both {
        2
    } else {
        1
    };
    let mut modal_jobs = Vec::new();
    let mut modal_meta = Vec::new();
    if b.modal_initial_conditions {
        let amp = to_internal(observe[0], b.modal_amplitude);
        for (&v, &lv) in values.iter().zip(&lib) {
            let cv = case.with(param, lv).map_err(err)?;
            for (mode, (f, x)) in
                crate::sweep::modal_initial_states(&cv.model, cv.speed, observe[0], amp)
                    .map_err(err)?
                    .into_iter()
                    .enumerate()
            {
                modal_jobs.push((lv, x));
                modal_meta.push((v, mode, f));
            }
        }
    }
    ctx.progress.start(
        &a.name,
        (n_branches * values.len() + modal_jobs.len()) as u64,
    );
    let tick = |_: usize, _: usize| ctx.progress.inc(1);
    let mut branches: Vec<(String, Vec<f64>, Vec<Point>)> = Vec::new();
    match b.direction {
        SweepDirection::Up => {
            let pts = sweep(&case, param, &lib, &x0, &rs, &tick).map_err(err)?;
            branches.push(("up".into(), values.clone(), pts));
        }
        SweepDirection::Down => {
            let down: Vec<f64> = lib.iter().rev().copied().collect();
            let pts = sweep(&case, param, &down, &x0, &rs, &tick).map_err(err)?;
            branches.push(("down".into(), values.iter().rev().copied().collect(), pts));
        }
        SweepDirection::Both => {
            let (up, down) = sweep_both(&case, param, &lib, &x0, &rs, &tick).map_err(err)?;
            branches.push(("up".into(), values.clone(), up));
            branches.push(("down".into(), values.iter().rev().copied().collect(), down));
        }
    }
    let modal = if modal_jobs.is_empty() {
        Vec::new()
    } else {
        independent_runs(&case, param, &modal_jobs, &rs).map_err(err)?
    };
    ctx.progress.inc(modal.len() as u64);
    let l0 = observe[0];
    let u0 = unit(l0);
    let mut csv = format!(
        "branch,mode,value,classification,f1_hz,lco_frequency_hz,{}",
        (1..=b.lco.n_harmonics)
            .map(|h| format!("U{h}_{u0}"))
            .collect::<Vec<_>>()
            .join(",")
    );
    csv.push('\n');
    let mut inv = String::from("branch,mode,value,dof,extreme\n");
    let mut out_branches = Vec::new();
    let mut scatter: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    let mut add = |label: &str,
                   mode: Option<(usize, f64)>,
                   v: f64,
                   p: &Point,
                   pts_json: &mut Vec<Value>,
                   sc: &mut Vec<(f64, f64)>| {
        let ms = mode.map_or(String::new(), |m| m.0.to_string());
        let _ = write!(
            csv,
            "{label},{ms},{},{},{},{}",
            c(v),
            class_name(p.class),
            c(p.f1_hz),
            p.lco_frequency_hz.map_or(String::new(), c)
        );
        for h in &p.harmonics {
            let _ = write!(csv, ",{}", c(to_user(l0, *h)));
        }
        csv.push('\n');
        for (&l, e) in observe.iter().zip(&p.extremes) {
            for &x in e {
                let _ = writeln!(inv, "{label},{ms},{},{},{}", c(v), l, c(to_user(l, x)));
            }
        }
        if let Some(e) = p.extremes.first() {
            sc.extend(e.iter().map(|&x| (v, to_user(l0, x))));
        }
        let mut pj = point_json(ctx, &observe, p, v);
        if let (Some((m, f)), Value::Object(o)) = (mode, &mut pj) {
            o.insert("mode".into(), json!(m));
            o.insert("mode_frequency_hz".into(), j(f));
        }
        pts_json.push(pj);
    };
    for (label, vals, pts) in &branches {
        let mut pj = Vec::new();
        let mut sc = Vec::new();
        for (v, p) in vals.iter().zip(pts) {
            add(label, None, *v, p, &mut pj, &mut sc);
        }
        out_branches.push(json!({"branch": label, "points": pj}));
        scatter.push((format!("{label} sweep"), sc));
    }
    if !modal.is_empty() {
        let mut pj = Vec::new();
        let mut sc = Vec::new();
        for (p, &(v, mode, f)) in modal.iter().zip(&modal_meta) {
            add("modal", Some((mode, f)), v, p, &mut pj, &mut sc);
        }
        out_branches.push(json!({"branch": "modal", "points": pj}));
        scatter.push(("modal initial conditions".into(), sc));
    }
    let mut warnings = Vec::new();
    let mut files = vec![
        (format!("{}.points.csv", a.name), csv.into_bytes()),
        (format!("{}.extremes.csv", a.name), inv.into_bytes()),
    ];
    let pname = serde_json::to_value(b.parameter)
        .ok()
        .and_then(|v| v.as_str().map(String::from))
        .unwrap_or_default();
    svg_file(
        &format!("{}.bifurcation.svg", a.name),
        scatter_svg(
            &format!(
                "{}: inversion points of {} vs {pname}",
                ctx.title(a),
                ctx.name(l0)
            ),
            &format!("{pname} [{param_unit}]"),
            &format!("{} inversion points [{u0}]", ctx.name(l0)),
            &scatter,
        ),
        &mut warnings,
        &mut files,
    );
    Ok(Produced {
        result: json!({
            "parameter": pname,
            "unit": param_unit,
            "speed_m_s": b.speed_m_s.map(j),
            "observed_dofs": observe,
            "branches": out_branches,
        }),
        warnings,
        files,
    })
}

/// §5.3.1: the crossings of `u_l = c` or `u̇_l = c`, each the exact state on the surface.
fn poincare(ctx: &Ctx, a: &Analysis, p: &PoincareSpec) -> Res<Produced> {
    let sec = &p.section;
    let k = match sec.quantity {
        SectionQuantity::Displacement => ctx.disp(sec.dof)?,
        SectionQuantity::Velocity => ctx.vel(sec.dof)?,
    };
    let surface = Surface::coordinate(k, to_internal(sec.dof, sec.value)).map_err(err)?;
    let direction = match sec.direction {
        CrossingSpec::Increasing => henon::Direction::Increasing,
        CrossingSpec::Decreasing => henon::Direction::Decreasing,
        CrossingSpec::Both => henon::Direction::Both,
    };
    let plot = p.plot_dof.unwrap_or_else(|| ctx.default_observe()[0]);
    let x0 = ctx.x0(&p.initial_conditions, plot)?;
    let case = ctx.case(p.speed_m_s, vec![plot]);
    let settings = SectionSettings {
        dt: p.integration.dt_s,
        t_end: p.t_end_s,
        t_from: p.t_from_s,
        method: method(p.integration.method),
        divergence_bound: p.integration.divergence_bound,
        sample_dt: None,
    };
    ctx.progress.start(&a.name, 1);
    let run = run_section(&case, &x0, &Section { surface, direction }, &settings).map_err(err)?;
    ctx.progress.inc(1);
    let idx = state_indices(ctx)?;
    let csv = state_csv(ctx, &idx, run.points.iter().map(|q| (q.t, q.x.as_slice())));
    let disp: Vec<usize> = idx.iter().map(|x| x.0).collect();
    let distinct = distinct_points(&run.points, &disp, 1e-6);
    let (kd, kv) = idx[plot];
    let pts: Vec<(f64, f64)> = run
        .points
        .iter()
        .map(|q| (to_user(plot, q.x[kd]), to_user(plot, q.x[kv])))
        .collect();
    let mut warnings = Vec::new();
    let end = match run.end {
        SectionEnd::EndTime => "end-time",
        SectionEnd::Diverged => "diverged",
        SectionEnd::TooManyEvents => "too-many-events",
    };
    if run.end != SectionEnd::EndTime {
        warnings.push(format!("the run stopped at t = {} s: {end}", run.t_stop));
    }
    let mut files = vec![(format!("{}.section.csv", a.name), csv.into_bytes())];
    svg_file(
        &format!("{}.section.svg", a.name),
        scatter_svg(
            &format!("{}: Poincaré section at {} m/s", ctx.title(a), p.speed_m_s),
            &format!("{} [{}]", ctx.name(plot), unit(plot)),
            &format!("d{}/dt [{}/s]", ctx.name(plot), unit(plot)),
            &[(format!("{} points", run.points.len()), pts)],
        ),
        &mut warnings,
        &mut files,
    );
    Ok(Produced {
        result: json!({
            "speed_m_s": j(p.speed_m_s),
            "end": end,
            "t_stop_s": j(run.t_stop),
            "n_points": run.points.len(),
            "n_distinct_points": distinct,
            "plot_dof": plot,
        }),
        warnings,
        files,
    })
}

// ---------------------------------------------------------------- frequency domain

/// The freeplay (DOF, symmetric δ in the library unit) an ELT acts on, and warnings about the
/// nonlinearities it does not model.
fn elt_target(
    ctx: &Ctx,
    dof: Option<usize>,
    with_friction: bool,
) -> Res<(usize, f64, f64, Vec<String>)> {
    let nl = &ctx.scenario.nonlinearities;
    let i = elt_freeplay(nl, dof).ok_or("no freeplay on the requested DOF")?;
    let (_, k) = ctx.built.index[i];
    let fp = ctx.built.nonlinearities.freeplays[k];
    let torque = ctx
        .built
        .nonlinearities
        .frictions
        .iter()
        .find(|f| f.dof == fp.dof)
        .map_or(0.0, |f| f.torque);
    let mut w = Vec::new();
    if nl.len() > 1 + usize::from(with_friction && torque > 0.0) {
        w.push(format!("only the freeplay on DOF {} is linearised; the other nonlinearities are not modelled (their DOFs keep the nominal stiffness)", fp.dof));
    }
    if !with_friction && torque > 0.0 {
        w.push("the friction on this DOF is ignored by this method (use iterative-elt)".into());
    }
    Ok((fp.dof, fp.delta_right, torque, w))
}

fn elt_sweep(v_min: f64, v_max: f64, step: f64) -> SweepSettings {
    let n = ((v_max - v_min) / step).round() as usize + 1;
    SweepSettings::new(v_min, v_max, n.max(2))
}

/// A branch point as JSON, with the amplitude in the DOF's unit.
fn lco_point(dof: usize, speed: f64, u1: f64, f: f64, extra: Vec<(&str, Value)>) -> Value {
    let mut m = serde_json::Map::new();
    m.insert("speed_m_s".into(), j(speed));
    m.insert(format!("amplitude_{}", unit(dof)), j(to_user(dof, u1)));
    m.insert("frequency_hz".into(), j(f));
    for (k, v) in extra {
        m.insert(k.into(), v);
    }
    Value::Object(m)
}

/// How a branch point is drawn and listed.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    /// Stable, and every other mode stable: an LCO one can see.
    Observable,
    /// Stable in its own mode, but another mode is unstable there.
    StableOtherUnstable,
    /// Stable in its own mode (the other modes not examined: iterative ELT).
    Stable,
    /// Unstable (∂g/∂p > 0).
    Unstable,
    /// No neighbour on the branch to judge from.
    Unknown,
}

impl Kind {
    fn label(self) -> &'static str {
        match self {
            Kind::Observable => "stable LCO, other modes stable (observable)",
            Kind::StableOtherUnstable => "stable LCO, another mode unstable",
            Kind::Stable => "stable LCO",
            Kind::Unstable => "unstable LCO",
            Kind::Unknown => "stability unknown",
        }
    }
}

/// One LCO branch point of the CSV and the figure.
struct Row {
    branch: usize,
    speed: f64,
    /// In the DOF's unit.
    amplitude: f64,
    freq_hz: f64,
    stable: Option<bool>,
    kind: Kind,
}

/// CSV and figure of LCO branches.
fn lco_files(
    name: &str,
    title: &str,
    dof: usize,
    rows: &[Row],
    warnings: &mut Vec<String>,
) -> Vec<(String, Vec<u8>)> {
    let u = unit(dof);
    let mut csv = format!("branch,speed_m_s,amplitude_{u},frequency_hz,stable\n");
    for &Row {
        branch: b,
        speed: v,
        amplitude: a,
        freq_hz: f,
        stable: s,
        ..
    } in rows
    {
        let _ = writeln!(
            csv,
            "{b},{},{},{},{}",
            c(v),
            c(a),
            c(f),
            s.map_or(String::new(), |s| s.to_string())
        );
    }
    let mut files = vec![(format!("{name}.branches.csv"), csv.into_bytes())];
    let series: Vec<(String, Vec<(f64, f64)>)> = [
        Kind::Observable,
        Kind::StableOtherUnstable,
        Kind::Stable,
        Kind::Unstable,
        Kind::Unknown,
    ]
    .into_iter()
    .map(|k| {
        (
            k.label().to_string(),
            rows.iter()
                .filter(|r| r.kind == k)
                .map(|r| (r.speed, r.amplitude))
                .collect::<Vec<_>>(),
        )
    })
    .filter(|(_, pts)| !pts.is_empty())
    .collect();
    svg_file(
        &format!("{name}.branches.svg"),
        scatter_svg(
            title,
            "V [m/s]",
            &format!("LCO amplitude U1 [{u}]"),
            &series,
        ),
        warnings,
        &mut files,
    );
    files
}

/// §4.1.2 (Fig. 19–21): the classic ELT, amplitudes from the inverse of Eq. 16 or, with
/// `with_hb3`, from HB3's first harmonic at the same `p` (§4.2.1, Eq. 17–19).
fn elt(ctx: &Ctx, a: &Analysis, e: &EltSpec, with_hb3: bool) -> Res<Produced> {
    let (dof, delta, _, mut warnings) = elt_target(ctx, e.dof, false)?;
    let settings = EltSettings::new(dof, elt_sweep(e.v_min_m_s, e.v_max_m_s, e.speed_step_m_s))
        .with_p_count(e.p_count)
        .map_err(err)?;
    ctx.progress.start(&a.name, 1);
    let r = classic_elt(ctx.model(), &settings).map_err(err)?;
    let hb = if with_hb3 {
        Some(hb3::universal_curves(&r.settings.p_values, &NewtonSettings::default()).map_err(err)?)
    } else {
        None
    };
    ctx.progress.inc(1);
    let p_index = |p: f64| r.settings.p_values.iter().position(|&q| q == p);
    let mut rows = Vec::new();
    let mut branches = Vec::new();
    let mut n_unconverged = 0usize;
    for b in &r.branches {
        let mut pts = Vec::new();
        for q in &b.points {
            let (u1, u3) = match &hb {
                None => (delta * q.u1_over_delta, None),
                Some(h) => match p_index(q.p)
                    .map(|i| &h[i])
                    .filter(|x| x.stop == hb3::NewtonStop::Converged)
                {
                    Some(x) => (delta * x.u1, Some(delta * x.u3)),
                    None => {
                        n_unconverged += 1;
                        (f64::NAN, None)
                    }
                },
            };
            let mut extra = vec![
                ("p", j(q.p)),
                ("stable", json!(q.stable)),
                ("others_stable", json!(q.others_stable)),
                ("observable", json!(q.observable())),
                ("direction", json!(direction_name(q.direction))),
                ("reduced_frequency", j(q.reduced_frequency)),
            ];
            let u3_key = format!("u3_{}", unit(dof));
            let df_key = format!("df_amplitude_{}", unit(dof));
            if with_hb3 {
                extra.push((
                    u3_key.as_str(),
                    u3.map_or(Value::Null, |x| j(to_user(dof, x))),
                ));
                extra.push((df_key.as_str(), j(to_user(dof, delta * q.u1_over_delta))));
            }
            pts.push(lco_point(dof, q.speed, u1, q.freq_hz, extra));
            let kind = match (q.stable, q.others_stable) {
                (true, true) => Kind::Observable,
                (true, false) => Kind::StableOtherUnstable,
                (false, _) => Kind::Unstable,
            };
            rows.push(Row {
                branch: b.id,
                speed: q.speed,
                amplitude: to_user(dof, u1),
                freq_hz: q.freq_hz,
                stable: Some(q.stable),
                kind,
            });
        }
        branches.push(
            json!({"id": b.id, "folds": b.folds, "observable": b.has_observable(), "points": pts}),
        );
    }
    if n_unconverged > 0 {
        warnings.push(format!("HB3's Newton iteration did not converge at {n_unconverged} branch points (amplitude null)"));
    }
    if r.branches.is_empty() {
        warnings.push(format!(
            "no LCO branch in {}–{} m/s",
            e.v_min_m_s, e.v_max_m_s
        ));
    }
    let method = if with_hb3 {
        "HB3"
    } else {
        "classic DF (Eq. 16)"
    };
    let files = lco_files(
        &a.name,
        &format!("{}: LCO branches, ELT with {method}", ctx.title(a)),
        dof,
        &rows,
        &mut warnings,
    );
    Ok(Produced {
        result: json!({
            "dof": dof,
            format!("delta_{}", unit(dof)): j(to_user(dof, delta)),
            "method": if with_hb3 { "hb3" } else { "describing-function" },
            "n_branches": r.branches.len(),
            "branches": branches,
        }),
        warnings,
        files,
    })
}

/// §4.2.2 steps 1–9: the iterative ELT with the friction DF of Eq. 20 on the freeplay DOF.
fn iterative(ctx: &Ctx, a: &Analysis, e: &IterativeSpec) -> Res<Produced> {
    let (dof, delta, torque, mut warnings) = elt_target(ctx, e.dof, true)?;
    let mut s = IterativeSettings::new(
        dof,
        delta,
        torque,
        e.v_min_m_s,
        e.v_max_m_s,
        e.speed_step_m_s,
    );
    s.p_values = freqdomain::elt::uniform_p(e.p_count);
    s.omega_tol = e.omega_tol_rad_s;
    s.max_iter = e.max_iter;
    ctx.progress.start(&a.name, 1);
    let r = iterative_elt(ctx.model(), &s).map_err(err)?;
    ctx.progress.inc(1);
    let chains = link(&r.per_p);
    let mut branches = Vec::new();
    let mut rows = Vec::new();
    for (id, chain) in chains.iter().enumerate() {
        let mut pts = Vec::new();
        for (k, &(jp, i)) in chain.iter().enumerate() {
            let q = &r.per_p[jp][i];
            // The branch-slope form of the ELT criterion (freqdomain::elt): with ∂g/∂V > 0
            // (destabilising) the LCO is stable where V* grows with p, and conversely.
            let nb = if k + 1 < chain.len() {
                Some(chain[k + 1])
            } else if k > 0 {
                Some(chain[k - 1])
            } else {
                None
            };
            let stable = nb.map(|(jn, i_n)| {
                let o = &r.per_p[jn][i_n];
                let slope = (o.speed - q.speed) / (o.p - q.p);
                match q.direction {
                    Direction::Destabilising => slope > 0.0,
                    Direction::Stabilising => slope < 0.0,
                }
            });
            pts.push(lco_point(
                dof,
                q.speed,
                q.u1,
                q.freq_hz,
                vec![
                    ("p", j(q.p)),
                    ("stable", stable.map_or(Value::Null, |s| json!(s))),
                    ("direction", json!(direction_name(q.direction))),
                    ("d_hat_nm_s_per_rad_per_m", j(q.d_hat)),
                    ("xi_eq", j(q.xi_eq)),
                    ("iterations", json!(q.iterations)),
                    ("converged", json!(q.converged)),
                ],
            ));
            let kind = match stable {
                Some(true) => Kind::Stable,
                Some(false) => Kind::Unstable,
                None => Kind::Unknown,
            };
            rows.push(Row {
                branch: id,
                speed: q.speed,
                amplitude: to_user(dof, q.u1),
                freq_hz: q.freq_hz,
                stable,
                kind,
            });
        }
        branches.push(json!({"id": id, "points": pts}));
    }
    let unconverged = r.n_unconverged();
    if unconverged > 0 {
        warnings.push(format!(
            "{unconverged} crossings did not converge in frequency (left out of the branches)"
        ));
    }
    let files = lco_files(
        &a.name,
        &format!(
            "{}: LCO branches, iterative ELT (C = {torque} N m/m)",
            ctx.title(a)
        ),
        dof,
        &rows,
        &mut warnings,
    );
    Ok(Produced {
        result: json!({
            "dof": dof,
            format!("delta_{}", unit(dof)): j(to_user(dof, delta)),
            "torque_nm_per_m": j(torque),
            "method": "iterative-elt",
            "n_branches": branches.len(),
            "n_unconverged": unconverged,
            "branches": branches,
        }),
        warnings,
        files,
    })
}

/// Links the converged crossings of consecutive `p` into branches: same direction, frequency
/// within 5 % (the reproduction's same-mode rule), nearest in speed; returns
/// `(p index, point index)` chains in increasing `p`.
fn link(per_p: &[Vec<freqdomain::IterativePoint>]) -> Vec<Vec<(usize, usize)>> {
    let mut chains: Vec<Vec<(usize, usize)>> = Vec::new();
    let mut open: Vec<usize> = Vec::new();
    for (jp, pts) in per_p.iter().enumerate() {
        let mut next_open = Vec::new();
        let mut taken = vec![false; pts.len()];
        for &ci in &open {
            let &(lj, li) = chains[ci].last().unwrap_or(&(0, 0));
            let last = &per_p[lj][li];
            let best = pts
                .iter()
                .enumerate()
                .filter(|(i, q)| {
                    !taken[*i]
                        && q.converged
                        && q.direction == last.direction
                        && (q.freq_hz - last.freq_hz).abs() < 0.05 * last.freq_hz.abs()
                })
                .min_by(|x, y| {
                    (x.1.speed - last.speed)
                        .abs()
                        .total_cmp(&(y.1.speed - last.speed).abs())
                });
            if let Some((i, _)) = best {
                taken[i] = true;
                chains[ci].push((jp, i));
                next_open.push(ci);
            }
        }
        for (i, q) in pts.iter().enumerate() {
            if !taken[i] && q.converged {
                chains.push(vec![(jp, i)]);
                next_open.push(chains.len() - 1);
            }
        }
        open = next_open;
    }
    chains
}

/// Runs every analysis of a built scenario.
///
/// The scenario is validated again (it is cheap): a library caller that skipped
/// [`super::load`] gets every analysis failed with the problems, not undefined behaviour of
/// the analyses on out-of-range input.
pub fn run(scenario: &Scenario, built: &Built, progress: &dyn Progress) -> RunOutput {
    let ctx = Ctx {
        built,
        scenario,
        progress,
    };
    let problems = super::validate::validate(scenario);
    let invalid = (!problems.is_empty()).then(|| {
        let list: Vec<String> = problems.iter().map(|p| p.to_string()).collect();
        format!("invalid scenario: {}", list.join("; "))
    });
    let mut analyses = Vec::new();
    let mut files = Vec::new();
    for a in &scenario.analyses {
        let produced = match &a.spec {
            _ if invalid.is_some() => Err(invalid.clone().unwrap_or_default()),
            AnalysisSpec::Flutter(f) => flutter(&ctx, a, f),
            AnalysisSpec::Simulate(s) => simulate(&ctx, a, s),
            AnalysisSpec::Bifurcation(b) => bifurcation(&ctx, a, b),
            AnalysisSpec::Poincare(p) => poincare(&ctx, a, p),
            AnalysisSpec::DescribingFunction(e) => elt(&ctx, a, e, false),
            AnalysisSpec::Hb3(e) => elt(&ctx, a, e, true),
            AnalysisSpec::IterativeElt(e) => iterative(&ctx, a, e),
        };
        progress.finish();
        analyses.push(match produced {
            Ok(p) => {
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
    RunOutput {
        results: Results {
            results_version: 1,
            program: format!("freeplay {}", env!("CARGO_PKG_VERSION")),
            scenario: scenario.clone(),
            section: built.params.clone(),
            dof_names: built.model.dof_names().to_vec(),
            analyses,
        },
        files,
    }
}
