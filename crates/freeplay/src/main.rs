//! `freeplay`: flutter, LCO and bifurcation analyses of a user's own typical section from a
//! JSON scenario file (docs/scenario-reference.md), without writing Rust.
//!
//! A thin command line over [`scenario`]. Exit codes: 0 success; 1 I/O error;
//! 2 bad input (one message per problem on stderr, each naming its JSON path); 3 the run
//! completed and its results were written, but at least one analysis failed (see its
//! `error` in the results).

use std::io::{IsTerminal as _, Write as _};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Mutex;

use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use aeromodel::Preset;
use scenario::analysis::flutter::FlutterSpec;
use scenario::analysis::{Analysis, AnalysisSpec, Scenario};
use scenario::spec::Airfoil;
use scenario::{self, output, Problem, Progress, RunOutput};
use studies::atomic::Staged;

/// `eprintln!` that never panics: a closed or full stderr loses the message, nothing more.
macro_rules! note {
    ($($arg:tt)*) => {{
        let _ = writeln!(std::io::stderr(), $($arg)*);
    }};
}

/// Writes `text` to stdout. A closed pipe (`freeplay presets | head -1`) is not an error: the
/// reader has what it wanted, and the rest is dropped quietly. Any other write error (a full
/// disk) is an I/O error: its message on stderr and exit code 1.
fn emit(text: &str) -> Result<(), ExitCode> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => {
            note!("error: writing to stdout: {e}");
            Err(ExitCode::from(1))
        }
    }
}

/// [`emit`] of `text` and a newline, returning from the calling function with exit code 1 on
/// an I/O error.
macro_rules! say {
    ($($arg:tt)*) => {
        if let Err(code) = emit(&format!("{}\n", format!($($arg)*))) {
            return code;
        }
    };
}

mod modal_files;
mod shards;

use modal_files::{export_modal, import_nastran};
use shards::{merge, shard};

#[derive(Parser)]
#[command(
    name = "freeplay",
    version,
    about = "Flutter and limit cycle oscillations of typical sections with freeplay and friction"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run every analysis of a scenario; write results.json, CSV and SVG files to a directory.
    Run {
        /// The scenario file (JSON).
        scenario: PathBuf,
        /// Output directory (default freeplay-out/STEM, STEM the scenario file name without its extension); written when new or empty, replaced as a whole only when it is an earlier freeplay output.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Print the results JSON on stdout (and nothing else there).
        #[arg(long)]
        json: bool,
        /// No progress bars or messages on stderr (errors still go there).
        #[arg(long)]
        quiet: bool,
    },
    /// Validate a scenario and build its model, without running any analysis.
    Check {
        /// The scenario file (JSON).
        scenario: PathBuf,
        /// Print the problems as JSON on stdout.
        #[arg(long)]
        json: bool,
    },
    /// List the built-in airfoils (thesis Table 2) with their parameters.
    Presets {
        /// JSON on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Print the JSON Schema of scenario files (with --results: of results.json).
    Schema {
        /// The schema of the results file `results.json` instead (every analysis' result by
        /// its kind).
        #[arg(long)]
        results: bool,
    },
    /// Write the model of a scenario (any airfoil form) as a modal-model file, which a
    /// scenario reads back as `"airfoil": {"modal": {"file": "FILE"}}`.
    ExportModal {
        /// The scenario file (JSON).
        scenario: PathBuf,
        /// The modal-model file to write (JSON).
        #[arg(long)]
        out: PathBuf,
        /// Write the matrices, k and the GAF table as NumPy .npy files next to FILE
        /// (FILE-STEM-mass.npy, …) and name them in FILE, instead of inline JSON.
        #[arg(long)]
        npy: bool,
    },
    /// Read a NASTRAN modal model (MHH, KHH, BHH, QHH in an OUTPUT4 file) and write it as a
    /// modal-model file, which a scenario reads as `"airfoil": {"modal": {"file": "FILE"}}`.
    ImportNastran {
        /// A scenario whose airfoil is `{"nastran": …}`, or a JSON file holding that `nastran`
        /// object; its `op4` is relative to this file.
        input: PathBuf,
        /// The modal-model file to write (JSON).
        #[arg(long)]
        out: PathBuf,
        /// Write the matrices, k and the GAF table as NumPy .npy files next to FILE, as
        /// `export-modal --npy` does.
        #[arg(long)]
        npy: bool,
    },
    /// Draw a doublet-lattice wing's boxes (the ailerons highlighted) and |delta c_p| of one
    /// coordinate at one reduced frequency over the boxes: dlm-mesh.svg, dlm-pressure.svg and
    /// dlm-pressure.csv in DIR (the lattice only: no GAF table is computed).
    DlmFigures {
        /// The scenario file (JSON): a wing with aerodynamics.theory "dlm".
        scenario: PathBuf,
        /// The coordinate whose motion loads the boxes (bending_1, torsion_1, aileron, …;
        /// default the first torsion coordinate).
        #[arg(long)]
        coordinate: Option<String>,
        /// Reduced frequency k = omega b_ref / V of that motion.
        #[arg(long, default_value_t = 0.5)]
        k: f64,
        /// Output directory (created; default freeplay-out/STEM-dlm).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Split a scenario's map cases into N shard scenarios with a Slurm job-array script.
    Shard {
        /// The scenario file (JSON) with at least one `map` analysis.
        scenario: PathBuf,
        /// Number of shards (Slurm array tasks).
        #[arg(long)]
        shards: usize,
        /// The shard directory: shard-K.json, manifest.json, submit.sbatch (new or empty).
        #[arg(long)]
        out: PathBuf,
        /// Cores per array task (#SBATCH --cpus-per-task; rayon uses as many threads).
        #[arg(long, default_value_t = 1)]
        cpus_per_task: usize,
        /// The freeplay program the tasks run: an absolute path, or a name looked up on PATH
        /// (e.g. after `module load`); default this program's absolute path.
        #[arg(long)]
        freeplay: Option<String>,
        /// Re-create only the shards of OUT without a complete result (prints their indices,
        /// comma-separated, on stdout: `sbatch --array=$(…) submit.sbatch`).
        #[arg(long)]
        only_missing: bool,
        /// No messages on stderr.
        #[arg(long)]
        quiet: bool,
    },
    /// Merge the shards' results into the output one `freeplay run` of the scenario writes.
    Merge {
        /// The shard directory written by `freeplay shard`.
        dir: PathBuf,
        /// Output directory (as `freeplay run --out`).
        #[arg(long)]
        out: PathBuf,
        /// Print the results JSON on stdout.
        #[arg(long)]
        json: bool,
        /// No messages on stderr.
        #[arg(long)]
        quiet: bool,
    },
    /// Flutter speed of a built-in airfoil (the `flutter` analysis with its defaults).
    Flutter {
        /// Airfoil preset: A1, A2 or A3.
        #[arg(long)]
        airfoil: String,
        /// First speed [m/s].
        #[arg(long, allow_negative_numbers = true, default_value_t = 0.1)]
        v_min: f64,
        /// Last speed [m/s].
        #[arg(long, allow_negative_numbers = true, default_value_t = 80.0)]
        v_max: f64,
        /// Speed step [m/s].
        #[arg(long, allow_negative_numbers = true, default_value_t = 0.1)]
        step: f64,
        /// Also write the output directory.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Print the results JSON on stdout.
        #[arg(long)]
        json: bool,
        /// No messages on stderr.
        #[arg(long)]
        quiet: bool,
    },
}

/// Progress bars on stderr (indicatif hides them when stderr is not a terminal), with the
/// elapsed time, indicatif's ETA from the steps done, and the estimate of `scenario::cost`.
struct Bars {
    quiet: bool,
    /// Whether stderr is a terminal: progress lines go above the bar, else one per line.
    terminal: bool,
    bar: Mutex<Option<ProgressBar>>,
    /// `(analysis name, estimated seconds)` from `scenario::analysis::estimate`.
    estimates: Vec<(String, f64)>,
}

impl Progress for Bars {
    fn start(&self, name: &str, total: u64) {
        let bar = if self.quiet {
            ProgressBar::hidden()
        } else {
            let b = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
            if let Ok(style) = ProgressStyle::with_template(
                "{prefix:>16} [{bar:30}] {pos}/{len} {elapsed_precise} eta {eta} {msg}",
            ) {
                b.set_style(style.progress_chars("=> "));
            }
            b.set_prefix(name.to_string());
            if let Some((_, secs)) = self.estimates.iter().find(|(n, _)| n == name) {
                b.set_message(format!(
                    "(estimated {})",
                    scenario::cost::human_seconds(*secs)
                ));
            }
            b
        };
        if let Ok(mut g) = self.bar.lock() {
            *g = Some(bar);
        }
    }

    fn inc(&self, n: u64) {
        if let Ok(g) = self.bar.lock() {
            if let Some(b) = g.as_ref() {
                b.inc(n);
            }
        }
    }

    fn finish(&self) {
        if let Ok(mut g) = self.bar.lock() {
            if let Some(b) = g.take() {
                b.finish_and_clear();
            }
        }
    }

    fn note(&self, line: &str) {
        if self.quiet {
            return;
        }
        if self.terminal {
            if let Ok(g) = self.bar.lock() {
                if let Some(b) = g.as_ref() {
                    b.println(line);
                    return;
                }
            }
        }
        note!("{line}");
    }
}

/// [`report_problems`], and with `--json` first the object `check --json` prints for a
/// rejected scenario, `{"ok": false, "problems": [{path, message}, …]}`, on stdout: every
/// subcommand that takes `--json` refuses bad input the same way, wherever the problem is
/// found (parsing, validation, building the model, the step and start checks, a shard
/// directory that cannot be merged), so a script reading stdout always gets one object.
fn refuse(path: &Path, problems: &[Problem], json: bool) -> ExitCode {
    if json {
        say!("{}", serde_json::json!({"ok": false, "problems": problems}));
    }
    report_problems(path, problems)
}

fn report_problems(path: &Path, problems: &[Problem]) -> ExitCode {
    note!(
        "error: {} has {} problem(s):",
        path.display(),
        problems.len()
    );
    for p in problems {
        note!("  {p}");
    }
    ExitCode::from(2)
}

/// `freeplay dlm-figures`: the lattice's box mesh and one coordinate's pressure at one k
/// (figures and a CSV), all files or none ([`modal_files::write_all_or_nothing`]); exit 1 on
/// an unreadable scenario or an unwritable output, 2 on a rejected scenario.
fn dlm_figures(path: &Path, coordinate: Option<&str>, k: f64, out: Option<PathBuf>) -> ExitCode {
    let text = match read(path) {
        Ok(t) => t,
        Err(c) => return c,
    };
    let s = match scenario::load_at(&text, Some(base_dir(path))) {
        Ok(s) => s,
        Err(p) => return report_problems(path, &p),
    };
    let files = match scenario::wing::dlm_figures(&s, coordinate, k) {
        Ok(f) => f,
        Err(p) => return report_problems(path, &[p]),
    };
    let dir = out.unwrap_or_else(|| {
        let stem = path
            .file_stem()
            .map_or("scenario".into(), |s| s.to_string_lossy().into_owned());
        PathBuf::from("freeplay-out").join(format!("{stem}-dlm"))
    });
    if let Err(e) = std::fs::create_dir_all(&dir) {
        note!("error: {}: {e}", dir.display());
        return ExitCode::from(1);
    }
    let targets: Vec<(PathBuf, Vec<u8>)> = files
        .iter()
        .map(|(name, bytes)| (dir.join(name), bytes.clone()))
        .collect();
    if let Err(e) = modal_files::write_all_or_nothing(&targets) {
        note!("error: {e}");
        return ExitCode::from(1);
    }
    say!("wrote {} files to {}", files.len(), dir.display());
    ExitCode::SUCCESS
}

/// The directory a scenario's relative file names (a modal model's files) are read from.
fn base_dir(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

fn read(path: &Path) -> Result<String, ExitCode> {
    std::fs::read_to_string(path).map_err(|e| {
        note!("error: reading {}: {e}", path.display());
        if e.kind() == std::io::ErrorKind::InvalidData {
            ExitCode::from(2)
        } else {
            ExitCode::from(1)
        }
    })
}

/// One line per analysis (and its notes): what it found.
fn summary(out: &RunOutput) -> Vec<String> {
    use scenario::analysis::AnalysisOutput as O;
    let mut lines = Vec::new();
    for a in &out.results.analyses {
        let line = match (&a.error, &a.result) {
            (Some(e), _) => format!("FAILED: {e}"),
            (None, Some(r)) => match r {
                O::Flutter(f) => match f.flutter_speed_m_s {
                    Some(v) => format!(
                        "flutter speed {v:.4} m/s at {:.3} Hz ({} crossings)",
                        f.flutter_frequency_hz.unwrap_or(f64::NAN),
                        f.crossings.len()
                    ),
                    None => "no flutter crossing in the speed range".into(),
                },
                O::Simulate(s) => format!(
                    "{}, f1 = {:.4} Hz",
                    s.motion.classification,
                    s.motion.f1_hz.unwrap_or(f64::NAN)
                ),
                O::Poincare(p) => format!(
                    "{} section points, {} distinct",
                    p.n_points, p.n_distinct_points
                ),
                O::Map(m) => format!(
                    "{} of {} cases run, {} failed",
                    m.n_run, m.n_cases, m.n_failed
                ),
                O::Bifurcation(b) => format!("{} branch(es)", b.branches.len()),
                O::LcoContinuation(c) => format!(
                    "{} orbit branch(es), {} points, {} bifurcation(s), {} report_at orbit(s)",
                    c.n_branches,
                    c.n_points,
                    c.bifurcations.len(),
                    c.reported.len()
                ),
                O::DescribingFunction(d) | O::Hb3(d) => format!("{} LCO branch(es)", d.n_branches),
                O::IterativeElt(i) => format!("{} LCO branch(es)", i.n_branches),
                O::Modes(m) => {
                    format!("eigenvalues and mode shapes at {} speed(s)", m.speeds.len())
                }
                O::FreeplayAllowable(x) => match (x.allowable_gap, x.bracket) {
                    (_, Some([lo, hi])) => format!(
                        "allowable {} in [{}, {}] {} (bisection, {} steps)",
                        x.sized,
                        lo.map_or("?".into(), |v| format!("{v:.6}")),
                        hi.map_or("?".into(), |v| format!("{v:.6}")),
                        x.gap_unit,
                        x.steps.len()
                    ),
                    (Some(g), None) => format!(
                        "allowable {} {g:.6} {} (exact by homogeneity, limited by {})",
                        x.sized, x.gap_unit, x.limited_by
                    ),
                    (None, None) => "no gap limited by the branches found".into(),
                },
            },
            (None, None) => String::new(),
        };
        lines.push(format!("{:>20} ({}): {line}", a.name, a.kind));
        for w in &a.warnings {
            lines.push(format!("{:>20}   note: {w}", ""));
        }
    }
    lines
}

/// Runs a loaded scenario and writes/prints its results.
fn execute(
    s: &Scenario,
    out_dir: Option<&Path>,
    json: bool,
    quiet: bool,
    label: &Path,
    scenario_file: Option<&Path>,
    summary_on_stdout: bool,
    supplied: Option<&scenario::run::map::CaseRecords>,
) -> ExitCode {
    let build_bars = Bars {
        quiet,
        terminal: std::io::stderr().is_terminal(),
        bar: Mutex::new(None),
        estimates: Vec::new(),
    };
    // A doublet-lattice table can take minutes: its progress is shown.
    let built = match scenario::build::build_with(s, scenario::build::Tables::Compute(&build_bars))
    {
        Ok(b) => b,
        Err(p) => return refuse(label, &[p], json),
    };
    // What `check` refuses after building, `run` refuses too (exit 2, nothing written).
    let unstable = scenario::run::step_problems(s, &built);
    if !unstable.is_empty() {
        return refuse(label, &unstable, json);
    }
    let starts = scenario::run::start_problems(s, &built);
    if !starts.is_empty() {
        return refuse(label, &starts, json);
    }
    let keep: Vec<&Path> = scenario_file.into_iter().collect();
    // Refused before the analyses run, not after minutes of work (checked again, under the
    // lock, when the directory is written).
    if let Some(dir) = out_dir {
        if let Err(e) = output::resolve_target(dir, &keep) {
            note!("error: {e}");
            return ExitCode::from(1);
        }
    }
    let estimates = scenario::analysis::estimate(s, &built);
    if !quiet {
        for w in estimates
            .iter()
            .filter_map(scenario::cost::Estimate::warning)
        {
            note!("warning: {w}");
        }
    }
    let bars = Bars {
        quiet,
        terminal: std::io::stderr().is_terminal(),
        bar: Mutex::new(None),
        estimates: estimates
            .iter()
            .map(|e| (e.name.clone(), e.seconds))
            .collect(),
    };
    // A map keeps every finished case next to the output until it is written, so that an
    // interrupted run resumes where it stopped (merges supply the cases instead).
    let store = match (out_dir, supplied) {
        (Some(dir), None) if has_map(s) => match output::case_store(dir) {
            Ok(p) => Some(p),
            Err(e) => {
                note!("error: {e}");
                return ExitCode::from(1);
            }
        },
        _ => None,
    };
    let options = scenario::RunOptions {
        case_store: store.as_deref(),
        supplied,
    };
    let out = scenario::run::run_with(s, &built, &bars, &options);
    if let Some(dir) = out_dir {
        if let Err(e) = output::write(dir, &out, &keep) {
            note!("error: {e}");
            return ExitCode::from(1);
        }
        if let Some(p) = &store {
            // Everything is in the output now.
            let _ = std::fs::remove_dir_all(p);
        }
    }
    if json {
        if let Err(code) = emit(&output::results_json(&out)) {
            return code;
        }
    }
    if summary_on_stdout && !json {
        // `freeplay flutter`: the summary is the result.
        for l in summary(&out) {
            say!("{}", l.trim_start());
        }
    } else if !quiet {
        for l in summary(&out) {
            note!("{l}");
        }
    }
    if !quiet {
        if let Some(dir) = out_dir {
            // results.json, index.html and the analyses' files.
            note!("wrote {} files to {}", out.files.len() + 2, dir.display());
        }
    }
    if out.results.any_failed() {
        ExitCode::from(3)
    } else {
        ExitCode::SUCCESS
    }
}

fn has_map(s: &Scenario) -> bool {
    s.analyses
        .iter()
        .any(|a| matches!(a.spec, AnalysisSpec::Map(_)))
}

fn presets(json: bool) -> ExitCode {
    let list: Vec<serde_json::Value> = Preset::ALL
        .iter()
        .map(|p| {
            let params = p.params();
            serde_json::json!({
                "name": p.name(),
                "n_dof": params.n_dof(),
                "uncoupled_frequencies_hz": p.uncoupled_frequencies_hz(),
                "parameters": params,
            })
        })
        .collect();
    if json {
        say!(
            "{}",
            serde_json::to_string_pretty(&list).unwrap_or_default()
        );
        return ExitCode::SUCCESS;
    }
    say!("Built-in airfoils (thesis Table 2; stiffnesses k = I(2 pi f)^2 from the frequencies, SPEC-NOTES):\n");
    for p in Preset::ALL {
        let q = p.params();
        say!(
            "{} ({}-DOF), uncoupled frequencies {:?} Hz",
            p.name(),
            q.n_dof(),
            p.uncoupled_frequencies_hz()
        );
        say!(
            "  span {} m, b {} m, a {}, c {}, m {} kg/m",
            q.span,
            q.b,
            q.a,
            q.c.unwrap_or(f64::NAN),
            q.m
        );
        say!(
            "  i_alpha {} kg m^2/m, i_beta {} kg m^2/m, s_alpha {} kg m/m, s_beta {} kg m/m",
            q.i_alpha,
            q.i_beta.unwrap_or(f64::NAN),
            q.s_alpha,
            q.s_beta.unwrap_or(f64::NAN)
        );
        say!(
            "  k_h {:.6} N/m/m, k_alpha {:.6} N m/rad/m, k_beta {:.6} N m/rad/m",
            q.k_h,
            q.k_alpha,
            q.k_beta.unwrap_or(f64::NAN)
        );
        if let Some(t) = q.tab {
            say!(
                "  tab: d {}, i_gamma {} kg m^2/m, s_gamma {} kg m/m, k_gamma {:.6} N m/rad/m",
                t.d,
                t.i_gamma,
                t.s_gamma,
                t.k_gamma
            );
        }
        say!("");
    }
    ExitCode::SUCCESS
}

/// The program's allocator (the dependency's note in Cargo.toml says why).
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> ExitCode {
    faer::set_global_parallelism(faer::Par::Seq);
    let cli = Cli::parse();
    match cli.command {
        Command::Run {
            scenario: path,
            out,
            json,
            quiet,
        } => {
            let text = match read(&path) {
                Ok(t) => t,
                Err(c) => return c,
            };
            let s = match scenario::load_at(&text, Some(base_dir(&path))) {
                Ok(s) => s,
                Err(p) => return refuse(&path, &p, json),
            };
            let stem = path
                .file_stem()
                .map_or("scenario".into(), |s| s.to_string_lossy().into_owned());
            let dir = out.unwrap_or_else(|| PathBuf::from("freeplay-out").join(stem));
            execute(&s, Some(&dir), json, quiet, &path, Some(&path), false, None)
        }
        Command::Check {
            scenario: path,
            json,
        } => {
            let text = match read(&path) {
                Ok(t) => t,
                Err(c) => return c,
            };
            match scenario::preflight_at(&text, Some(base_dir(&path))) {
                Ok((s, b)) => {
                    let estimates = scenario::analysis::estimate(&s, &b);
                    let warnings: Vec<String> = scenario::nastran::notes(&s.airfoil)
                        .into_iter()
                        .chain(b.dlm.iter().flat_map(|d| d.warnings.iter().cloned()))
                        .chain(
                            estimates
                                .iter()
                                .filter_map(scenario::cost::Estimate::warning),
                        )
                        .collect();
                    if json {
                        let mut v = serde_json::json!({"ok": true, "problems": [], "n_dof": b.n_dof(), "analyses": s.analyses.len(), "estimates": estimates, "warnings": warnings});
                        if let Some(d) = &b.dlm {
                            v["dlm"] = serde_json::json!(d);
                        }
                        if let Some(sp) = &b.spline {
                            v["spline"] = serde_json::json!(sp);
                        }
                        say!("{v}");
                    } else {
                        say!(
                            "{}: ok ({}-DOF {}, {} nonlinearities, {} analyses)",
                            path.display(),
                            b.n_dof(),
                            if b.spline.is_some() {
                                "FE modes, doublet lattice"
                            } else if b.dlm.is_some() {
                                "wing, doublet lattice"
                            } else if b.modal.is_some() {
                                "modal model"
                            } else if b.wing.is_some() {
                                "wing"
                            } else {
                                "airfoil"
                            },
                            s.nonlinearities.len(),
                            s.analyses.len()
                        );
                        if let Some(d) = &b.dlm {
                            say!(
                                "  doublet lattice: M = {}, {} boxes ({} chordwise x {} spanwise, half span, root plane as mirror), box aspect ratio {:.2} to {:.2}, {} reduced frequencies k = {} to {} (k_max dx/c_ref = {:.3}, guideline < {:.3}), {:.3e} kernel pairs, estimated {} (computed by run, not by check)",
                                d.mach,
                                d.boxes,
                                d.chordwise,
                                d.spanwise,
                                d.aspect_ratio_min,
                                d.aspect_ratio_max,
                                d.n_k,
                                d.k_min,
                                d.k_max,
                                d.k_dx_over_c_ref,
                                scenario::wing::DLM_K_DX_LIMIT,
                                d.kernel_pairs,
                                scenario::cost::human_seconds(d.estimated_seconds)
                            );
                        }
                        if let Some(sp) = &b.spline {
                            let max = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
                            say!(
                                "  spline: {} from {} grid points, {} modes, fit residual {:.2e}, leave-one-out residual {}, {} boxes far outside the grid (up to {:.2} of its size)",
                                sp.method,
                                sp.grid_points,
                                sp.modes,
                                max(&sp.fit_residual),
                                sp.leave_one_out.as_deref().map_or("n/a".to_string(), |l| format!("{:.2e}", max(l))),
                                sp.boxes_far_outside,
                                sp.max_outside
                            );
                        }
                        for e in &estimates {
                            say!(
                                "  {} ({}): {} = {:.3e} {} of the {}-state system, estimated {}",
                                e.name,
                                e.kind,
                                e.what,
                                e.count,
                                match e.operation {
                                    scenario::cost::Operation::EigenDecomposition =>
                                        "eigen-decompositions",
                                    scenario::cost::Operation::TimeStep => "time steps",
                                },
                                e.state_size,
                                scenario::cost::human_seconds(e.seconds)
                            );
                        }
                    }
                    for w in &warnings {
                        note!("warning: {w}");
                    }
                    ExitCode::SUCCESS
                }
                Err(p) => refuse(&path, &p, json),
            }
        }
        Command::Presets { json } => presets(json),
        Command::Shard {
            scenario: path,
            shards,
            out,
            cpus_per_task,
            freeplay,
            only_missing,
            quiet,
        } => shard(
            &path,
            shards,
            &out,
            cpus_per_task,
            freeplay,
            only_missing,
            quiet,
        ),
        Command::Merge {
            dir,
            out,
            json,
            quiet,
        } => merge(&dir, &out, json, quiet),
        Command::ExportModal {
            scenario: path,
            out,
            npy,
        } => export_modal(&path, &out, npy),
        Command::ImportNastran {
            input: path,
            out,
            npy,
        } => import_nastran(&path, &out, npy),
        Command::DlmFigures {
            scenario: path,
            coordinate,
            k,
            out,
        } => dlm_figures(&path, coordinate.as_deref(), k, out),
        Command::Schema { results } => {
            let schema = if results {
                scenario::results_schema::results_schema()
            } else {
                scenario::schema::schema()
            };
            say!(
                "{}",
                serde_json::to_string_pretty(&schema).unwrap_or_default()
            );
            ExitCode::SUCCESS
        }
        Command::Flutter {
            airfoil,
            v_min,
            v_max,
            step,
            out,
            json,
            quiet,
        } => {
            let s = Scenario {
                version: scenario::spec::VERSION,
                name: Some(format!("{airfoil} flutter")),
                description: None,
                airfoil: Airfoil::Preset(airfoil.clone()),
                structural_damping: None,
                aerodynamics: Default::default(),
                nonlinearities: Vec::new(),
                friction_model: Default::default(),
                analyses: vec![Analysis {
                    name: "flutter".into(),
                    spec: AnalysisSpec::Flutter(FlutterSpec {
                        v_min_m_s: v_min,
                        v_max_m_s: v_max,
                        speed_step_m_s: step,
                        n_points: None,
                        speed_tol_m_s: 1e-6,
                        zero_stiffness_dofs: Vec::new(),
                        literature_units: false,
                    }),
                }],
            };
            let label = PathBuf::from(format!("--airfoil {airfoil}"));
            let problems = scenario::validate::validate(&s);
            if !problems.is_empty() {
                return refuse(&label, &problems, json);
            }
            execute(&s, out.as_deref(), json, quiet, &label, None, true, None)
        }
    }
}
