//! Running a scenario's analyses: V-g-f flutter (§4.1.2, Fig. 20), time histories with LCO
//! detection (§3.1–3.3, Eq. 15), bifurcation sweeps (§3.3, §5.3.2 modal initial conditions),
//! Poincaré sections (§5.3.1), and the chapter-4 frequency-domain methods (classic ELT with
//! Eq. 16, HB3 of Eq. 17–19, iterative ELT of §4.2.2).
//!
//! Each analysis returns its typed result (its kind's variant of
//! [`crate::analysis::AnalysisOutput`]) and its files; a failure of one analysis (an
//! integration that cannot start, a failed eigen-decomposition) is recorded in its result and
//! the others still run. Results never hold NaN: a non-finite number is `None` (JSON `null`)
//! and an empty CSV cell.
//!
//! The analysis kinds are in [`crate::analysis`] (one module each); this module runs a
//! scenario's analyses in order ([`run`], [`run_with`]) and assembles the results file.

pub use crate::analysis::context::RunOptions;
pub use crate::analysis::continuation::{exploration, start_problems};
pub use crate::analysis::flutter::flutter_sweep;
pub use crate::analysis::map;
pub use crate::analysis::simulate::{simulate_run, SimulateRun};
pub use crate::analysis::{step_problems, AnalysisResult, Status, SMALL_ANGLE_LIMIT_DEG};
pub use crate::progress::{NoProgress, Progress};

use serde::Serialize;
use serde_json::{json, Value};

use crate::analysis::context::j;
use crate::analysis::{run_all, Ctx, Scenario};
use crate::build::Built;

/// The results file (its schema: [`crate::results_schema::results_schema`]).
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct Results {
    /// Results format version.
    pub results_version: u32,
    /// Program name and version.
    pub program: String,
    /// The scenario as run, with every default filled in (a scenario file: `freeplay schema`
    /// describes it).
    #[schemars(schema_with = "crate::results_schema::scenario_schema")]
    pub scenario: Scenario,
    /// The Table 1 parameters used (SI, per unit span); absent for a modal model.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schemars(schema_with = "crate::results_schema::section_schema")]
    pub section: Option<aeromodel::SectionParams>,
    /// A modal model's fit report and reduction; absent for a typical section.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub modal: Option<Value>,
    /// A wing's parameters as used (a preset's segments and ailerons written out).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schemars(schema_with = "crate::results_schema::wing_schema")]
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
        validate: Some(crate::validate::validate),
        map_case: false,
    };
    let (analyses, files) = run_all(&ctx);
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
