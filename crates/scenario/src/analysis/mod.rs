//! The analysis kinds, one module each, behind one trait (`Kind`, crate-private) and registered in
//! one place (the `registry!` list below).
//!
//! A kind's module holds everything that is that kind's own: its part of the scenario file
//! (the serde spec type with its defaults), its validation, its cost estimate, its run and its
//! result. What several kinds share stays where it was: the scenario's common settings
//! (integration, LCO detection, initial conditions) in [`crate::spec`], the checker in
//! [`crate::validate`], the run context and the CSV/figure helpers in [`crate::run`], the cost
//! constants in [`crate::cost`].
//!
//! Adding a kind is one new module, one line of the registry, its section of
//! docs/scenario-reference.md and its tests.

pub use context::RunOptions;
pub(crate) use context::{Ctx, Produced, Res};
pub use error::AnalysisError;
use serde_json::Value;

use crate::build::Built;
use crate::checker::Checker;
use crate::cost::Estimate;
use crate::problem::Problem;
use crate::progress::NoProgress;
use crate::spec::{FrictionModelSpec, Nonlinearity};

pub mod acceleration;
pub mod allowable;
pub mod bifurcation;
pub(crate) mod context;
pub mod continuation;
pub mod describing;
pub mod error;
pub mod flutter;
pub mod iterative;
pub(crate) mod literature;
pub mod map;
pub mod modes;
pub mod poincare;
pub mod point;
pub(crate) mod preload;
pub mod simulate;

/// An analysis with its name (output file prefix).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Analysis {
    /// Name, unique in the scenario, `[A-Za-z0-9_-]+`; default from the kind.
    pub name: String,
    /// What to compute (serialised flat, with its `kind` tag, as in the scenario file).
    #[serde(flatten)]
    pub spec: AnalysisSpec,
}

/// A parsed scenario with its analyses (see [`crate::spec::ScenarioOf`]).
pub type Scenario = crate::spec::ScenarioOf<Analysis>;

impl crate::build::ScaledHinge for Analysis {
    fn scaled_hinge(&self) -> Option<Option<usize>> {
        match &self.spec {
            AnalysisSpec::DescribingFunction(e) | AnalysisSpec::Hb3(e) => Some(e.dof),
            AnalysisSpec::IterativeElt(e) => Some(e.dof),
            _ => None,
        }
    }

    fn kind(&self) -> &'static str {
        self.spec.kind()
    }
}

/// The results of the analyses that ran before this one, with their analysis (what an
/// `lco-continuation` overlays on its figures).
pub(crate) type Earlier<'a> = [(&'a Analysis, &'a AnalysisOutput)];

/// One analysis kind: its spec (what the scenario file says), its validation, its cost, its
/// run and its result.
pub(crate) trait Kind {
    /// The kind's part of the scenario file (every field but `kind` and `name`).
    type Spec;
    /// The kind's result (the `result` object of its entry in `results.json`).
    type Output: serde::Serialize;

    /// Reads the spec from the analysis' object (without `kind` and `name`); `prefix` is its
    /// JSON path (`analyses[2]`), for the problems.
    fn parse(prefix: &str, rest: Value) -> Result<Self::Spec, Problem>;

    /// Every problem of the spec, at paths under `pre`; `nl` are the scenario's
    /// nonlinearities and `n` its number of DOFs.
    fn validate(c: &mut Checker, pre: &str, spec: &Self::Spec, nl: &[Nonlinearity], n: usize);

    /// The work of the analysis named `name` on a model of `n` states and `n_modes`
    /// structural modes.
    fn estimate(name: &str, spec: &Self::Spec, n: usize, n_modes: usize) -> Estimate;

    /// Runs it; `earlier` holds the results of the analyses run before (see
    /// [`Kind::RUNS_LAST`]).
    fn run(
        ctx: &Ctx,
        a: &Analysis,
        spec: &Self::Spec,
        earlier: &Earlier,
    ) -> Res<Produced<Self::Output>>;

    /// Problems found with the built model before anything runs (what `freeplay check`
    /// reports): an explicit step beyond its stability limit, a start that cannot begin.
    fn check(_ctx: &Ctx, _index: usize, _spec: &Self::Spec) -> Vec<Problem> {
        Vec::new()
    }

    /// Whether the kind integrates in time (and so meets slip-only friction's chatter).
    const TIME_DOMAIN: bool = false;
    /// Whether it runs after every other analysis of the scenario (it overlays their
    /// results).
    const RUNS_LAST: bool = false;
}

/// The registry: each kind's variant of [`AnalysisSpec`] and of [`AnalysisOutput`] (its
/// result type, the `Kind::Output` of its module), its `kind` tag and its module's [`Kind`].
/// Everything that dispatches on the kind is generated from this one list.
macro_rules! registry {
    ($($(#[doc = $doc:literal])* $variant:ident($spec:ty) -> $out:ty = $tag:literal by $kind:ty,)*) => {
        /// The analysis kinds (the `kind` tag of an analysis in the scenario file).
        #[derive(Debug, Clone, PartialEq, serde::Serialize)]
        #[serde(tag = "kind", rename_all = "kebab-case")]
        pub enum AnalysisSpec {
            $($(#[doc = $doc])* $variant($spec),)*
        }

        /// Every analysis kind tag, in the registry's order.
        pub const ANALYSIS_KINDS: &[&str] = &[$($tag,)*];

        /// The typed result of one analysis, by kind (the `result` of its entry in
        /// `results.json`: [`AnalysisResult::result`]).
        #[derive(Debug, Clone, PartialEq)]
        pub enum AnalysisOutput {
            $($(#[doc = $doc])* $variant($out),)*
        }

        impl AnalysisOutput {
            /// The `kind` tag of the analysis that produced it.
            pub fn kind(&self) -> &'static str {
                match self {
                    $(AnalysisOutput::$variant(_) => $tag,)*
                }
            }

            /// The result as the JSON value of `results.json` (its objects' keys sorted, as
            /// the results file has always written them).
            pub fn to_json(&self) -> Value {
                // Plain data with string keys: serialising it cannot fail.
                match self {
                    $(AnalysisOutput::$variant(r) => serde_json::to_value(r).unwrap_or(Value::Null),)*
                }
            }
        }

        /// The `(kind tag, schema of its result)` of every kind, in the registry's order
        /// (what [`crate::results_schema`] is made of).
        pub(crate) fn result_schemas(
            g: &mut schemars::SchemaGenerator,
        ) -> Vec<(&'static str, schemars::Schema)> {
            vec![$(($tag, g.subschema_for::<$out>()),)*]
        }

        /// The JSON Schema of an analysis object of kind `tag` (`None`: no such kind), as the
        /// parser reads it: the `kind` tag, with `named` the `name`, and the fields of the
        /// kind's spec type (derived from it), described by the registry's line.
        pub(crate) fn kind_schema(
            g: &mut schemars::SchemaGenerator,
            tag: &str,
            named: bool,
        ) -> Option<schemars::Schema> {
            let (mut s, doc) = match tag {
                $($tag => (
                    <$spec as schemars::JsonSchema>::json_schema(g),
                    concat!($($doc, " "),*),
                ),)*
                _ => return None,
            };
            s.insert("description".into(), doc.trim().into());
            let o = s.ensure_object();
            if let Some(props) = o.entry("properties").or_insert_with(|| serde_json::json!({})).as_object_mut() {
                props.insert("kind".into(), serde_json::json!({"type": "string", "const": tag}));
                if named {
                    props.insert("name".into(), serde_json::json!({
                        "type": "string",
                        "pattern": "^[A-Za-z0-9_-]{1,64}$",
                        "description": "analysis name, unique in the scenario (the prefix of its output files); default: the kind, numbered when it repeats"
                    }));
                }
            }
            if let Some(req) = o.entry("required").or_insert_with(|| serde_json::json!([])).as_array_mut() {
                req.insert(0, "kind".into());
            }
            Some(s)
        }

        impl AnalysisSpec {
            /// The `kind` tag.
            pub fn kind(&self) -> &'static str {
                match self {
                    $(AnalysisSpec::$variant(_) => $tag,)*
                }
            }

            /// Reads the spec of kind `kind` (one of [`ANALYSIS_KINDS`]) from an analysis'
            /// object without its `kind` and `name`.
            pub(crate) fn parse(prefix: &str, kind: &str, rest: Value) -> Result<Self, Problem> {
                match kind {
                    $($tag => <$kind as Kind>::parse(prefix, rest).map(AnalysisSpec::$variant),)*
                    _ => Err(Problem::new(
                        format!("{prefix}.kind"),
                        format!("unknown kind {kind:?}: allowed {}", ANALYSIS_KINDS.join(", ")),
                    )),
                }
            }

            pub(crate) fn validate(&self, c: &mut Checker, pre: &str, nl: &[Nonlinearity], n: usize) {
                match self {
                    $(AnalysisSpec::$variant(s) => <$kind as Kind>::validate(c, pre, s, nl, n),)*
                }
            }

            /// The estimate of this analysis, named `name`.
            pub(crate) fn estimate(&self, name: &str, n: usize, n_modes: usize) -> Estimate {
                match self {
                    $(AnalysisSpec::$variant(s) => <$kind as Kind>::estimate(name, s, n, n_modes),)*
                }
            }

            /// Runs it: its kind's typed result.
            pub(crate) fn run(
                &self,
                ctx: &Ctx,
                a: &Analysis,
                earlier: &Earlier,
            ) -> Res<Produced<AnalysisOutput>> {
                match self {
                    $(AnalysisSpec::$variant(s) => <$kind as Kind>::run(ctx, a, s, earlier)
                        .map(|p| p.map(AnalysisOutput::$variant)),)*
                }
            }

            pub(crate) fn check(&self, ctx: &Ctx, index: usize) -> Vec<Problem> {
                match self {
                    $(AnalysisSpec::$variant(s) => <$kind as Kind>::check(ctx, index, s),)*
                }
            }

            /// Whether the kind integrates in time (`Kind::TIME_DOMAIN`).
            pub fn time_domain(&self) -> bool {
                match self {
                    $(AnalysisSpec::$variant(_) => <$kind as Kind>::TIME_DOMAIN,)*
                }
            }

            /// Whether it runs after the others (`Kind::RUNS_LAST`).
            pub fn runs_last(&self) -> bool {
                match self {
                    $(AnalysisSpec::$variant(_) => <$kind as Kind>::RUNS_LAST,)*
                }
            }
        }
    };
}

registry! {
    /// V-g-f and every `g = 0` crossing.
    Flutter(flutter::FlutterSpec) -> flutter::FlutterResult = "flutter" by flutter::Flutter,
    /// One time history.
    Simulate(simulate::SimulateSpec) -> simulate::SimulateResult = "simulate" by simulate::Simulate,
    /// A bifurcation sweep.
    Bifurcation(bifurcation::BifurcationSpec) -> bifurcation::BifurcationResult = "bifurcation" by bifurcation::Bifurcation,
    /// A Poincaré section.
    Poincare(poincare::PoincareSpec) -> poincare::PoincareResult = "poincare" by poincare::Poincare,
    /// Classic ELT with Eq. 16's DF.
    DescribingFunction(describing::EltSpec) -> describing::DescribingResult = "describing-function" by describing::DescribingFunction,
    /// ELT with HB3 amplitudes.
    Hb3(describing::EltSpec) -> describing::DescribingResult = "hb3" by describing::Hb3,
    /// Iterative ELT with friction.
    IterativeElt(iterative::IterativeSpec) -> iterative::IterativeResult = "iterative-elt" by iterative::IterativeElt,
    /// A parameter map: an inner analysis in every case of an outer grid.
    Map(map::MapSpec) -> map::MapResult = "map" by map::Map,
    /// LCO branches by shooting and pseudo-arclength continuation.
    LcoContinuation(continuation::ContinuationSpec) -> continuation::ContinuationResult = "lco-continuation" by continuation::LcoContinuation,
    /// The eigenvalues and mode shapes of `A(V)` at given speeds.
    Modes(modes::ModesSpec) -> modes::ModesResult = "modes" by modes::Modes,
    /// The largest freeplay gap meeting an LCO amplitude limit over a speed range.
    FreeplayAllowable(allowable::AllowableSpec) -> allowable::AllowableResult = "freeplay-allowable" by allowable::FreeplayAllowable,
}

/// Written as its kind's result, through a JSON value: the objects' keys come out sorted, as
/// `results.json` has always had them (a value's map is sorted).
impl serde::Serialize for AnalysisOutput {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.to_json().serialize(s)
    }
}

/// The schema of one item of `analyses` (the parser reads it by hand: `kind` and `name`
/// first, then the kind's spec): one form per kind of the registry.
impl schemars::JsonSchema for Analysis {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "Analysis".into()
    }

    fn json_schema(g: &mut schemars::SchemaGenerator) -> schemars::Schema {
        let kinds: Vec<Value> = ANALYSIS_KINDS
            .iter()
            .filter_map(|k| kind_schema(g, k, true))
            .map(Value::from)
            .collect();
        schemars::json_schema!({
            "description": "an analysis: its kind, its name and the kind's fields",
            "oneOf": kinds
        })
    }
}

/// Outcome of one analysis in the results file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    /// Completed.
    Ok,
    /// Could not be computed; see `error`.
    Failed,
}

/// One analysis in the results file.
#[derive(Debug, Clone, serde::Serialize)]
pub struct AnalysisResult {
    /// The analysis name (prefix of its files).
    pub name: String,
    /// Its kind tag.
    pub kind: String,
    /// Ok or failed.
    pub status: Status,
    /// Why it failed: the typed error (its text in `results.json`; its `source()` the lower
    /// crate's error), shared by the analyses an invalid scenario fails together.
    #[serde(skip_serializing_if = "Option::is_none", serialize_with = "error_text")]
    pub error: Option<std::sync::Arc<AnalysisError>>,
    /// Things the user should know about the result (e.g. a nonlinearity a method ignores).
    pub warnings: Vec<String>,
    /// Files written for it, relative to the output directory.
    pub files: Vec<String>,
    /// The computed quantities (per kind; docs/scenario-reference.md).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub result: Option<AnalysisOutput>,
}

/// An analysis' error as `results.json` writes it: its text.
fn error_text<S: serde::Serializer>(
    e: &Option<std::sync::Arc<AnalysisError>>,
    s: S,
) -> Result<S::Ok, S::Error> {
    match e {
        Some(e) => s.collect_str(e),
        None => s.serialize_none(),
    }
}

/// The explicit-method steps of `scenario` beyond their stability limit (issue 11, item 7):
/// one problem at `analyses[i].integration.dt_s` per such analysis, naming the value of the
/// swept parameter (or the speed) where the limit is smallest. `run` refuses the same steps
/// point by point; this lets `check` refuse them before anything runs.
pub fn step_problems(scenario: &Scenario, built: &Built) -> Vec<crate::problem::Problem> {
    let ctx = Ctx::plain(built, scenario, &NoProgress);
    let mut out = Vec::new();
    for (i, a) in scenario.analyses.iter().enumerate() {
        out.extend(a.spec.check(&ctx, i));
    }
    out
}

/// Slip-only friction taken literally (Eq. 2, `sign(β̇)` with no stick phase) on a time-domain
/// analysis: wherever the friction torque exceeds the restoring torque the sign law chatters
/// and the stepped solution can gain energy (a campaign run at rest crept against its spring
/// at 10 deg/s; at 30 m/s a C = 1 N m/m friction alone gave a ±12.6° "oscillation"). The
/// warning says so on every such result; the stick model has no such artefact.
fn slip_only_warning(scenario: &Scenario, spec: &AnalysisSpec) -> Option<String> {
    let time_domain = spec.time_domain();
    let acts = scenario.nonlinearities.iter().any(|n| match n {
        Nonlinearity::Friction(f) => f.torque_nm_per_m.or(f.force_n_per_m).unwrap_or(0.0) > 0.0,
        Nonlinearity::Freeplay(_) => false,
    });
    (time_domain && acts && scenario.friction_model == FrictionModelSpec::SlipOnly).then(|| {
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

/// Runs every analysis of `ctx`'s scenario, validated again first with `ctx.validate` (a
/// scenario with problems fails each analysis with them): one result per analysis in file
/// order, and every analysis' files. Two passes: an `lco-continuation` overlays the results of the scenario's
/// other analyses (its bifurcation sweeps and describing-function branches) wherever they are
/// in the file, so it runs after them ([`Kind::RUNS_LAST`]).
pub(crate) fn run_all(ctx: &Ctx) -> (Vec<AnalysisResult>, Vec<(String, Vec<u8>)>) {
    let scenario = ctx.scenario;
    let invalid = ctx
        .validate
        .map(|v| v(scenario))
        .filter(|p| !p.is_empty())
        .map(|p| std::sync::Arc::new(AnalysisError::InvalidScenario(p)));
    let mut slots: Vec<Option<AnalysisResult>> = vec![None; scenario.analyses.len()];
    let mut files = Vec::new();
    for second in [false, true] {
        for (i, a) in scenario.analyses.iter().enumerate() {
            if a.spec.runs_last() != second {
                continue;
            }
            let others: Vec<(&Analysis, &AnalysisOutput)> = scenario
                .analyses
                .iter()
                .zip(&slots)
                .filter_map(|(a, r)| Some((a, r.as_ref()?.result.as_ref()?)))
                .collect();
            let produced = match &invalid {
                Some(e) => Err(std::sync::Arc::clone(e)),
                None => a.spec.run(ctx, a, &others).map_err(std::sync::Arc::new),
            };
            ctx.progress.finish();
            let slip_warning = slip_only_warning(scenario, &a.spec);
            slots[i] = Some(match produced {
                Ok(mut p) => {
                    p.warnings.extend(slip_warning);
                    p.warnings.extend(crate::nastran::notes(&scenario.airfoil));
                    p.warnings.extend(large_angle_warning(
                        &p.result.to_json(),
                        ctx.built.model.dof_names(),
                    ));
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
    (slots.into_iter().flatten().collect(), files)
}

/// The estimate of one analysis of a model with `n` states and `n_modes` structural modes
/// (the oscillatory modes from which §5.3.2's modal initial conditions start): its kind's own
/// count (`Kind::estimate`).
pub fn estimate_analysis(a: &Analysis, n: usize, n_modes: usize) -> Estimate {
    let mut e = a.spec.estimate(&a.name, n, n_modes);
    e.kind = a.spec.kind();
    e
}

/// The estimate of every analysis of a built scenario, in order ([`crate::cost`]).
pub fn estimate(scenario: &Scenario, built: &Built) -> Vec<Estimate> {
    let n = built.model.n_states();
    let modes = built.model.n_phys();
    scenario
        .analyses
        .iter()
        .map(|a| estimate_analysis(a, n, modes))
        .collect()
}
