//! `freeplay_lco._core`: the Python extension module under the `freeplay_lco` package. A thin
//! layer over the scenario layer and the model crates: the Python package turns keyword
//! arguments into scenario fields (docs/scenario-reference.md), this module validates and runs
//! them with the same calls as the `freeplay` program and hands back NumPy arrays made from
//! Rust vectors (no per-element copy in Python), Python exceptions that name the bad field, and
//! progress. Long calls run on a worker thread with the GIL released; the calling thread polls
//! for Ctrl-C and drives the progress callback.

use std::panic::AssertUnwindSafe;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::RecvTimeoutError;
use std::sync::{Arc, Mutex, PoisonError};
use std::time::Duration;

use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use serde_json::Value;

pub mod core;
mod dlm;
mod nastran;

use crate::core::Failure;

/// The module's allocator for its Rust allocations (crates/freeplay/Cargo.toml says why).
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

pyo3::create_exception!(
    freeplay_lco,
    ScenarioError,
    PyValueError,
    "Invalid input: `.problems` lists every (JSON path, message) pair, as `freeplay check` prints them."
);
pyo3::create_exception!(
    freeplay_lco,
    ModelError,
    ScenarioError,
    "Valid fields from which no model can be built (a Table 1 parameter out of range, a singular mass matrix); `.problems` as for ScenarioError."
);
pyo3::create_exception!(
    freeplay_lco,
    AnalysisError,
    PyRuntimeError,
    "An analysis ran and could not be computed (the results file's `error` of the analysis)."
);

/// How often the calling thread wakes to check for Ctrl-C and report progress.
const POLL: Duration = Duration::from_millis(25);

#[derive(Default)]
struct Shared {
    stage: Mutex<String>,
    total: AtomicU64,
    done: AtomicU64,
    cancel: AtomicBool,
}

/// The progress sink handed to the library: counts for the polling thread, and the place where
/// a cancelled run stops (the library has no cancellation of its own, so the hook unwinds out
/// of it; nothing is written before a run returns, so nothing is left half-written).
struct Hook(Arc<Shared>);

/// The unwind payload of a cancelled run.
struct Cancelled;

impl Hook {
    fn poll(&self) {
        if self.0.cancel.load(Ordering::Relaxed) {
            // resume_unwind: no panic message, the payload is caught in `long`.
            std::panic::resume_unwind(Box::new(Cancelled));
        }
    }
}

impl scenario::Progress for Hook {
    fn start(&self, name: &str, total: u64) {
        *self.0.stage.lock().unwrap_or_else(PoisonError::into_inner) = name.to_string();
        self.0.done.store(0, Ordering::Relaxed);
        self.0.total.store(total, Ordering::Relaxed);
        self.poll();
    }
    fn inc(&self, n: u64) {
        self.0.done.fetch_add(n, Ordering::Relaxed);
        self.poll();
    }
    fn finish(&self) {
        self.poll();
    }
}

type Job<T> = std::thread::Result<T>;

/// Runs `job` on a worker thread with the GIL released. The calling thread wakes every
/// [`POLL`]: Python signal handlers run there (Ctrl-C raises `KeyboardInterrupt` at once and
/// the worker stops at its next progress step), and `callback(stage, done, total)` is called
/// when the counts changed (an exception in it cancels the run the same way).
fn long<T: Send + 'static>(
    py: Python<'_>,
    callback: Option<Py<PyAny>>,
    job: impl FnOnce(&Hook) -> T + Send + 'static,
) -> PyResult<T> {
    let shared = Arc::new(Shared::default());
    let hook = Hook(shared.clone());
    let (tx, rx) = std::sync::mpsc::channel::<Job<T>>();
    std::thread::Builder::new()
        .name("freeplay-lco".into())
        .spawn(move || {
            faer::set_global_parallelism(faer::Par::Seq);
            let r = std::panic::catch_unwind(AssertUnwindSafe(|| job(&hook)));
            let _ = tx.send(r);
        })
        .map_err(|e| PyRuntimeError::new_err(format!("cannot start a worker thread: {e}")))?;
    let cancel = |e: PyErr| {
        shared.cancel.store(true, Ordering::Relaxed);
        e
    };
    let mut shown: Option<(String, u64, u64)> = None;
    let mut rx = rx;
    loop {
        let (back, got) = py.detach(move || {
            let got = rx.recv_timeout(POLL);
            (rx, got)
        });
        rx = back;
        if let Some(cb) = &callback {
            let now = (
                shared
                    .stage
                    .lock()
                    .unwrap_or_else(PoisonError::into_inner)
                    .clone(),
                shared.done.load(Ordering::Relaxed),
                shared.total.load(Ordering::Relaxed),
            );
            if !now.0.is_empty() && shown.as_ref() != Some(&now) {
                cb.call1(py, now.clone()).map_err(cancel)?;
                shown = Some(now);
            }
        }
        match got {
            Ok(Ok(v)) => return Ok(v),
            Ok(Err(payload)) => {
                return Err(if payload.is::<Cancelled>() {
                    PyKeyboardInterrupt::new_err("cancelled")
                } else {
                    let what = payload
                        .downcast_ref::<String>()
                        .cloned()
                        .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
                        .unwrap_or_default();
                    PyRuntimeError::new_err(format!("internal error (a bug): {what}"))
                })
            }
            Err(RecvTimeoutError::Timeout) => {}
            Err(RecvTimeoutError::Disconnected) => {
                return Err(PyRuntimeError::new_err(
                    "the worker thread ended without a result",
                ))
            }
        }
        py.check_signals().map_err(cancel)?;
    }
}

fn problems_error(py: Python<'_>, model: bool, problems: &[scenario::Problem]) -> PyErr {
    let mut msg = format!("{} problem(s):", problems.len());
    for p in problems {
        msg.push_str(&format!("\n  {p}"));
    }
    let err = if model {
        ModelError::new_err(msg)
    } else {
        ScenarioError::new_err(msg)
    };
    let list: Vec<(String, String)> = problems
        .iter()
        .map(|p| (p.path.clone(), p.message.clone()))
        .collect();
    if let Err(e) = err.value(py).setattr("problems", list) {
        return e;
    }
    err
}

fn failure(py: Python<'_>, f: Failure) -> PyErr {
    match f {
        Failure::Scenario(p) => problems_error(py, false, &p),
        Failure::Model(p) => problems_error(py, true, &p),
        Failure::Analysis(m) => AnalysisError::new_err(m),
    }
}

/// A float vector as a NumPy array that owns the vector (no copy).
fn arr1<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyAny> {
    PyArray1::from_vec(py, v).into_any()
}

fn arr1_i<'py>(py: Python<'py>, v: Vec<i64>) -> Bound<'py, PyAny> {
    PyArray1::from_vec(py, v).into_any()
}

/// A row-major `rows × cols` vector as a 2-D array viewing it (no copy).
fn arr2<'py>(
    py: Python<'py>,
    v: Vec<f64>,
    rows: usize,
    cols: usize,
) -> PyResult<Bound<'py, PyAny>> {
    Ok(PyArray1::from_vec(py, v).reshape([rows, cols])?.into_any())
}

fn mat<'py>(py: Python<'py>, m: &faer::Mat<f64>) -> PyResult<Bound<'py, PyAny>> {
    let (r, c) = (m.nrows(), m.ncols());
    let mut v = Vec::with_capacity(r * c);
    for i in 0..r {
        for j in 0..c {
            v.push(m[(i, j)]);
        }
    }
    arr2(py, v, r, c)
}

/// A JSON value as Python: objects → dicts, arrays of numbers → 1-D arrays (float64 with
/// `null` → NaN, int64 when every entry is an integer), arrays of equally long number arrays
/// → 2-D float64 arrays, other arrays → lists.
fn json_to_py<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => pyo3::types::PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(n) => match (n.as_i64(), n.as_u64()) {
            (Some(i), _) => i.into_pyobject(py)?.into_any(),
            (None, Some(u)) => u.into_pyobject(py)?.into_any(),
            _ => n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any(),
        },
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::Object(m) => {
            let d = PyDict::new(py);
            for (k, x) in m {
                d.set_item(k, json_to_py(py, x)?)?;
            }
            d.into_any()
        }
        Value::Array(a) => {
            if let Some(f) = floats(a) {
                arr1(py, f)
            } else if let Some(i) = ints(a) {
                arr1_i(py, i)
            } else if let Some((flat, cols)) = matrix(a) {
                arr2(py, flat, a.len(), cols)?
            } else {
                let items = a
                    .iter()
                    .map(|x| json_to_py(py, x))
                    .collect::<PyResult<Vec<_>>>()?;
                PyList::new(py, items)?.into_any()
            }
        }
    })
}

/// A non-empty array of numbers and nulls with at least one non-integer (or null) entry.
fn floats(a: &[Value]) -> Option<Vec<f64>> {
    let numeric = !a.is_empty() && a.iter().all(|x| x.is_number() || x.is_null());
    let float = a.iter().any(|x| x.is_f64() || x.is_null());
    (numeric && float).then(|| a.iter().map(|x| x.as_f64().unwrap_or(f64::NAN)).collect())
}

fn ints(a: &[Value]) -> Option<Vec<i64>> {
    if a.is_empty() {
        return None;
    }
    a.iter().map(|x| x.as_i64()).collect()
}

fn matrix(a: &[Value]) -> Option<(Vec<f64>, usize)> {
    let first = a.first()?.as_array()?;
    let cols = first.len();
    let mut flat = Vec::with_capacity(a.len() * cols);
    for row in a {
        let row = row.as_array()?;
        if row.len() != cols {
            return None;
        }
        flat.extend(
            floats(row).or_else(|| ints(row).map(|i| i.into_iter().map(|x| x as f64).collect()))?,
        );
    }
    Some((flat, cols))
}

/// Checks a scenario's text (what `freeplay check` checks): raises ScenarioError or
/// ModelError with every problem, returns None when it can run.
/// A modal model's files are read relative to `base` (the scenario file's directory).
#[pyfunction]
#[pyo3(signature = (text, base=None))]
fn check(py: Python<'_>, text: String, base: Option<std::path::PathBuf>) -> PyResult<()> {
    let r = py.detach(move || core::prepare_at(&text, base.as_deref()).map(|_| ()));
    r.map_err(|f| failure(py, f))
}

/// Runs a whole scenario as `freeplay run --json` does; returns the results file's text.
/// With `out`, writes the output directory too (atomically, after every analysis ran); a modal
/// model's files are read relative to `base` (the scenario file's directory).
#[pyfunction]
#[pyo3(signature = (text, out=None, progress=None, base=None))]
fn run_scenario(
    py: Python<'_>,
    text: String,
    out: Option<std::path::PathBuf>,
    progress: Option<Py<PyAny>>,
    base: Option<std::path::PathBuf>,
) -> PyResult<String> {
    if let Some(dir) = &out {
        scenario::output::resolve_target(dir, &[])
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    }
    let r = long(py, progress, move |hook| {
        let run = core::run_scenario(&text, base.as_deref(), hook)?;
        if let Some(dir) = &out {
            scenario::output::write(dir, &run, &[])
                .map_err(|e| Failure::Analysis(e.to_string()))?;
        }
        Ok(scenario::output::results_json(&run))
    })?;
    r.map_err(|f| failure(py, f))
}

/// Runs the first analysis of a scenario through the scenario runner; returns its result as a
/// dict of arrays, with `warnings`. Raises AnalysisError when the analysis failed.
#[pyfunction]
#[pyo3(signature = (text, progress=None))]
fn run_analysis<'py>(
    py: Python<'py>,
    text: String,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let r = long(py, progress, move |hook| {
        core::run_scenario(&text, None, hook)
    })?;
    let run = r.map_err(|f| failure(py, f))?;
    let Some(a) = run.results.analyses.into_iter().next() else {
        return Err(AnalysisError::new_err("the scenario has no analysis"));
    };
    if let Some(e) = a.error {
        return Err(AnalysisError::new_err(e.to_string()));
    }
    let out = match &a.result {
        Some(v) => json_to_py(py, &v.to_json())?,
        None => PyDict::new(py).into_any(),
    };
    out.set_item("warnings", a.warnings)?;
    Ok(out)
}

/// The V-g-f sweep of the first analysis (a `flutter`) of a scenario: `speed`, `frequency`
/// (None without a destabilising crossing), `crossings`, and `speeds` (every tracked speed),
/// `g`, `f`, `re`, `im` (one row per speed, one column per tracked mode, NaN where a mode has
/// no root).
#[pyfunction]
#[pyo3(signature = (text, progress=None))]
fn flutter<'py>(
    py: Python<'py>,
    text: String,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let r = long(py, progress, move |hook| {
        scenario::Progress::start(hook, "flutter", 1);
        let r = core::flutter(&text);
        scenario::Progress::inc(hook, 1);
        r
    })?;
    let (built, fa) = r.map_err(|f| failure(py, f))?;
    let mut speeds: Vec<f64> = fa
        .sweep
        .branches
        .iter()
        .flat_map(|b| b.points.iter().map(|p| p.speed))
        .collect();
    speeds.sort_by(f64::total_cmp);
    speeds.dedup();
    let (n, m) = (speeds.len(), fa.sweep.branches.len());
    let mut g = vec![f64::NAN; n * m];
    let mut f = vec![f64::NAN; n * m];
    let mut re = vec![f64::NAN; n * m];
    let mut im = vec![f64::NAN; n * m];
    for (j, b) in fa.sweep.branches.iter().enumerate() {
        for p in &b.points {
            if let Ok(i) = speeds.binary_search_by(|s| s.total_cmp(&p.speed)) {
                g[i * m + j] = p.g;
                f[i * m + j] = p.freq_hz;
                re[i * m + j] = p.lambda.re;
                im[i * m + j] = p.lambda.im;
            }
        }
    }
    let d = PyDict::new(py);
    let onset = fa.flutter();
    d.set_item("speed", onset.map(|c| c.speed))?;
    d.set_item("frequency", onset.map(|c| c.freq_hz))?;
    let crossings = PyList::empty(py);
    for c in &fa.crossings {
        let x = PyDict::new(py);
        x.set_item("speed", c.speed)?;
        x.set_item("frequency", c.freq_hz)?;
        x.set_item(
            "direction",
            match c.direction {
                dynsys::Direction::Destabilising => "destabilising",
                dynsys::Direction::Stabilising => "stabilising",
            },
        )?;
        x.set_item("mode", c.branch + 1)?;
        crossings.append(x)?;
    }
    d.set_item("crossings", crossings)?;
    d.set_item("speeds", arr1(py, speeds))?;
    d.set_item("g", arr2(py, g, n, m)?)?;
    d.set_item("f", arr2(py, f, n, m)?)?;
    d.set_item("re", arr2(py, re, n, m)?)?;
    d.set_item("im", arr2(py, im, n, m)?)?;
    d.set_item("dof_names", built.model.dof_names().to_vec())?;
    Ok(d)
}

/// The time history of the first analysis (a `simulate`) of a scenario: `t`, `x` (one row per
/// sample, one column per state, internal units m and rad), the events, the switching
/// surfaces, the LCO summary (`summary`: the results file's entry) and `extremes` per observed
/// DOF in internal units.
#[pyfunction]
#[pyo3(signature = (text, progress=None))]
fn simulate<'py>(
    py: Python<'py>,
    text: String,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let r = long(py, progress, move |hook| core::simulate(&text, hook))?;
    let a = r.map_err(|f| failure(py, f))?;
    let n = a.n_states;
    let d = PyDict::new(py);
    let rows = a.t.len();
    d.set_item("t", arr1(py, a.t))?;
    d.set_item("x", arr2(py, a.x, rows, n)?)?;
    let ev = PyDict::new(py);
    let ne = a.event_t.len();
    ev.set_item("t", arr1(py, a.event_t))?;
    ev.set_item("x", arr2(py, a.event_x, ne, n)?)?;
    ev.set_item("surface", arr1_i(py, a.event_surface))?;
    ev.set_item("region_before", arr1_i(py, a.event_from))?;
    ev.set_item("region_after", arr1_i(py, a.event_to))?;
    d.set_item("events", ev)?;
    let ns = a.surface_c.len();
    d.set_item("surface_w", arr2(py, a.surface_w, ns, n)?)?;
    d.set_item("surface_c", arr1(py, a.surface_c))?;
    let extremes = PyList::empty(py);
    for e in a.extremes {
        extremes.append(arr1(py, e))?;
    }
    d.set_item("extremes", extremes)?;
    d.set_item("dof_units", a.dof_units.clone())?;
    d.set_item("observe", a.run.observe.clone())?;
    d.set_item("x0", arr1(py, a.run.x0.clone()))?;
    d.set_item("classification", a.run.result.motion.classification)?;
    d.set_item(
        "summary",
        json_to_py(
            py,
            &serde_json::to_value(&a.run.result).unwrap_or(Value::Null),
        )?,
    )?;
    d.set_item("warnings", a.run.warnings.clone())?;
    d.set_item(
        "stop",
        match a.run.history.stop {
            henon::StopReason::Diverged { .. } => "diverged",
            henon::StopReason::TooManyEvents { .. } => "too-many-events",
            henon::StopReason::Lco(_) => "lco",
            henon::StopReason::EndTime => "end-time",
        },
    )?;
    Ok(d)
}

/// The cost of `core::simulate` on `text` timed inside Rust, `repeats` times \[s\]: the
/// reference that crates/python/bench/simulate.py sets the Python call against (the same
/// machine, process and moment; `cargo bench --bench python_simulate` is the criterion
/// benchmark of the same function).
#[pyfunction]
fn _rust_timings(py: Python<'_>, text: String, repeats: usize) -> PyResult<Vec<f64>> {
    let r = py.detach(move || {
        (0..repeats)
            .map(|_| {
                let t0 = std::time::Instant::now();
                let run = core::simulate(&text, &scenario::NoProgress)?;
                let dt = t0.elapsed().as_secs_f64();
                drop(run);
                Ok(dt)
            })
            .collect::<Result<Vec<f64>, Failure>>()
    });
    r.map_err(|f| failure(py, f))
}

/// A built model: the airfoil, aerodynamics and damping of a scenario without analyses.
#[pyclass(frozen, module = "freeplay_lco._core", name = "CoreModel")]
struct CoreModel {
    built: scenario::Built,
}

#[pymethods]
impl CoreModel {
    #[new]
    fn new(py: Python<'_>, text: String) -> PyResult<Self> {
        let r = py.detach(move || core::prepare_model(&text));
        let (_, built) = r.map_err(|f| failure(py, f))?;
        Ok(Self { built })
    }

    /// DOF names in index order (`h`, `alpha`, `beta`, `gamma`).
    #[getter]
    fn dof_names(&self) -> Vec<String> {
        self.built.model.dof_names().to_vec()
    }

    /// The scenario's unit of each DOF's displacement (`deg` for an angle, `m` otherwise),
    /// from the model's rotation flags.
    #[getter]
    fn dof_units(&self) -> Vec<&'static str> {
        core::dof_units(&self.built)
    }

    /// Size of the state vector (displacements, rates, lag states).
    #[getter]
    fn n_states(&self) -> usize {
        self.built.model.n_states()
    }

    /// Semi-chord b \[m\].
    #[getter]
    fn b(&self) -> f64 {
        self.built.model.b()
    }

    /// Air density ρ \[kg/m³\].
    #[getter]
    fn rho(&self) -> f64 {
        self.built.model.rho()
    }

    /// The Table 1 parameters used (SI per unit span), as a dict.
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v = serde_json::to_value(&self.built.params)
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        json_to_py(py, &v)
    }

    /// Index of DOF `dof`'s displacement in the state vector.
    fn displacement_index(&self, dof: usize) -> Option<usize> {
        self.built.model.displacement_index(dof)
    }

    /// Index of DOF `dof`'s rate in the state vector.
    fn velocity_index(&self, dof: usize) -> Option<usize> {
        self.built.model.velocity_index(dof)
    }

    /// Eq. 22: the state matrix A(V) at airspeed `speed` \[m/s\]. A speed out of range (not
    /// finite, negative, or so large that an entry overflows) is a ScenarioError at `speed`.
    fn state_matrix<'py>(&self, py: Python<'py>, speed: f64) -> PyResult<Bound<'py, PyAny>> {
        let speed_problem = |message: String| {
            problems_error(py, false, &[scenario::Problem::new("speed", message)])
        };
        if !(speed.is_finite() && speed >= 0.0) {
            return Err(speed_problem(format!(
                "value {speed} is out of range: allowed 0 <= V < inf m/s"
            )));
        }
        let a = self
            .built
            .model
            .dynamic_matrix(speed)
            .map_err(|e| match e {
                dynsys::DynError::OutOfRange { value, allowed, .. } => {
                    speed_problem(format!("value {value} is out of range: allowed {allowed}"))
                }
                e => AnalysisError::new_err(e.to_string()),
            })?;
        mat(py, &a)
    }

    /// Structural mass, damping and stiffness matrices (M, D, K of Eq. 25/28).
    fn structural<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let (m, d, k) = self.built.model.structural();
        Ok((mat(py, m)?, mat(py, d)?, mat(py, k)?))
    }

    /// Eq. 7: Roger's coefficient matrices Q₀ … Q_{n_lag+2}, shape (n_terms, n_dof, n_dof).
    fn roger<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        if !matches!(self.built.model.lag_states(), dynsys::LagStates::Roger) {
            return Err(ModelError::new_err(
                "the model uses the minimum-state fit (aerodynamics.rfa), which has no Roger coefficients",
            ));
        }
        let q = self.built.model.roger();
        let n = q.first().map_or(0, |m| m.nrows());
        let mut v = Vec::with_capacity(q.len() * n * n);
        for m in q {
            for i in 0..n {
                for j in 0..n {
                    v.push(m[(i, j)]);
                }
            }
        }
        Ok(PyArray1::from_vec(py, v)
            .reshape([q.len(), n, n])?
            .into_any())
    }

    /// The Roger lag parameters ϱⱼ.
    #[getter]
    fn lags(&self) -> Vec<f64> {
        self.built.aero.rfa.lags.clone()
    }

    /// The Roger fit's quality on its grid: `k`, `rel_max_error`, `rel_rms_error` (per matrix
    /// entry), `worst`. The fit is made again with the model's settings (it is deterministic:
    /// the coefficients are those of `roger()`).
    fn fit_report<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        // A modal model's report is the one its build made over the user's table; a section's
        // fit is made again with the model's own method (Roger or minimum-state).
        let report = match (&self.built.modal, &self.built.params) {
            (Some(m), _) => m.report.clone(),
            (None, Some(p)) => {
                let section = aeromodel::TypicalSection::new(p.clone())
                    .map_err(|e| ModelError::new_err(e.to_string()))?;
                let am = aeromodel::AeroMatrices::new(&section.geometry());
                aeromodel::Rfa::fit(&am, &self.built.aero.rfa)
                    .map_err(|e| ModelError::new_err(e.to_string()))?
                    .report()
                    .clone()
            }
            (None, None) => match &self.built.wing {
                Some(w) => {
                    w.roger(&self.built.aero.rfa)
                        .map_err(|e| ModelError::new_err(e.to_string()))?
                        .report
                }
                None => return Err(ModelError::new_err("the model has no fit report")),
            },
        };
        let d = PyDict::new(py);
        d.set_item("worst", report.worst())?;
        d.set_item("k", arr1(py, report.k.clone()))?;
        d.set_item("rel_max_error", mat(py, &report.rel_max_error)?)?;
        d.set_item("rel_rms_error", mat(py, &report.rel_rms_error)?)?;
        Ok(d)
    }
}

/// The extension module.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    // As the `freeplay` program: faer's own parallelism slows the small matrices down.
    faer::set_global_parallelism(faer::Par::Seq);
    let py = m.py();
    m.add("ScenarioError", py.get_type::<ScenarioError>())?;
    m.add("ModelError", py.get_type::<ModelError>())?;
    m.add("AnalysisError", py.get_type::<AnalysisError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(check, m)?)?;
    m.add_function(wrap_pyfunction!(run_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(run_analysis, m)?)?;
    m.add_function(wrap_pyfunction!(flutter, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(_rust_timings, m)?)?;
    m.add_class::<CoreModel>()?;
    dlm::register(m)?;
    nastran::register(m)?;
    Ok(())
}
