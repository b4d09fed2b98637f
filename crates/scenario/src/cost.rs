//! An estimate of the work of each analysis of a scenario, before it runs, so that a front end
//! can say "this takes about half an hour" (and warn) instead of starting a run that does not
//! end in any reasonable time.
//!
//! The work of an analysis is counted in its dominant operation:
//! - **frequency-domain kinds** (`flutter`, `describing-function`, `hb3`, `iterative-elt`):
//!   eigen-decompositions of the `n × n` dynamic matrix `A(V)` (Eq. 22–24) — one per speed of
//!   the V-g-f grid (§4.1.2), times the number of `p = k̂/k` values for the ELT kinds (one
//!   linear system per `p`, §4.1.2 Fig. 19), times the friction-free plus the friction scans of
//!   the iterative ELT (§4.2.2 steps 3 and 6–8). Each costs `~n³` operations;
//! - **time-domain kinds** (`simulate`, `bifurcation`, `poincare`): time steps of the
//!   integrator (§3.1, App. B), over every run — one step costs `~n²` (a matrix–vector product
//!   with the region's propagator or the right-hand side);
//! - **`lco-continuation`**: its start's time run in steps, then its orbits — every point of
//!   every branch it may walk ([`orbit_seconds`]: `~n²` per orbit for its flows, `~m² n³` for
//!   the Jacobians and the Newton matrix of `m` shooting segments, both measured), converted to
//!   time-step equivalents.
//!
//! `work = count × n³` (resp. `× n²`), and [`Estimate::seconds`] turns it into a wall time with
//! constants measured on the reference machine (2 cores, shared, release build; see
//! [`SECONDS_PER_EIG_N3`] and [`SECONDS_PER_STEP_N2`]). The counts are exact for the grids; what they do not know in
//! advance (crossing refinements, iterations of the iterative ELT beyond the first, a
//! bifurcation point's run stopped early by the LCO detector) makes the estimate a typical,
//! not a guaranteed, time. An analysis whose estimate exceeds [`WARN_SECONDS`] gets a warning.

use serde::Serialize;

/// Seconds per eigen-decomposition of an `n × n` dynamic matrix, per `n³`, MAC tracking and
/// crossing refinement included: measured with `freeplay run` (release) on the reference
/// machine — 2 cores, shared (load average 5–6 at the time) — A1 (n = 27), a
/// `describing-function` of 200 p values × 200 speeds (4·10⁴ decompositions) in 47.9 s wall,
/// i.e. 1.2e-3 s per decomposition. An idle machine is faster: the estimate is an upper end.
pub const SECONDS_PER_EIG_N3: f64 = 6.1e-8;

/// Seconds per time step of the exact integrator, per `n²` of the state size, measured as
/// [`SECONDS_PER_EIG_N3`]: A1, `simulate` at 30 m/s with δ = 0.5°, `t_end_s` 600, `dt_s` 1e-3
/// (at most 1.2·10⁶ steps: the LCO search and the history) in 1.62 s wall, i.e. 1.4e-6 s per
/// step. The Runge–Kutta methods with Hénon's step are charged [`RK_STEP_FACTOR`] times this.
pub const SECONDS_PER_STEP_N2: f64 = 2.0e-9;

/// Cost of a Runge–Kutta–Hénon step relative to an exact-integrator step: the same `simulate`
/// with `rk4-henon` took 5.29 s against 1.62 s.
pub const RK_STEP_FACTOR: f64 = 3.0;

/// Estimated wall time above which an analysis gets a warning \[s\]: 5 minutes on the reference
/// machine. In work units `WARN_SECONDS / SECONDS_PER_EIG_N3 ≈ 4.9e9 n³` — about 2.5·10⁵
/// decompositions of A1's 27-state matrix, e.g. 250 p values × 1000 speeds — or
/// `WARN_SECONDS / SECONDS_PER_STEP_N2 = 1.5e11 n²`, about 2·10⁸ exact steps of A1. The
/// examples of `examples/` are all estimated below 10 s; 2000 speeds × 10⁴ p values is 2·10⁷
/// decompositions, estimated at about 6.7 h on this (shared) machine.
pub const WARN_SECONDS: f64 = 300.0;

/// CPU seconds of one `lco-continuation` orbit per `n²` of the state size, whatever the
/// shooting segments: the flows of its Newton iterations (a period in 64 exact steps, each a
/// matrix–vector product with a cached propagator, every crossing located), the Floquet
/// multipliers and the bifurcation tests, the extremes for the tables.
///
/// This and [`ORBIT_SECONDS_SEGMENT2_N3`] are a relative least-squares fit of the CPU time
/// (user + system, one thread) per orbit of `freeplay run` (release) on the reference machine
/// (2 shared cores), each orbit's time the difference between a continuation of 20–40 points
/// and the same one of 2 points (which leaves out the model, the start's time run and the first
/// orbits): A1 (n = 27) with 1, 4, 8, 16, 32 and 64 segments, the Goland-aileron wing
/// (n = 117) with 1 and 4, a two-aileron Goland wing (n = 72) with 1. The fit is within 0.83–1.39
/// of each of the nine (docs/scenario-reference.md, "Work estimate"). An `n³` law per orbit,
/// fitted before, put the 117-state wing 3× above its measured time: with one segment the cost
/// grows as `n^2.05` from A1 to the wing.
pub const ORBIT_SECONDS_N2: f64 = 3.1e-6;

/// CPU seconds of one orbit per `m² n³` of `m` shooting segments: the `m` segment Jacobians
/// (matrix exponentials of their pieces, saltation matrices) and the dense `(m n + 2)`-square
/// Newton matrix of every iteration, assembled and factored. Over 1–64 segments of A1 the
/// measured cost grows as `m²` (3.8× from 32 to 64 segments), not as the LU's `(m n)³`:
/// negligible with one segment, nearly all of it with 64.
pub const ORBIT_SECONDS_SEGMENT2_N3: f64 = 3.5e-9;

/// Shooting segments of a describing-function start ([`crate::spec`]: always 8).
pub const DF_START_SEGMENTS: usize = 8;

/// The estimated CPU seconds of one `lco-continuation` orbit of an `n`-state model with `m`
/// shooting segments ([`ORBIT_SECONDS_N2`], [`ORBIT_SECONDS_SEGMENT2_N3`]).
pub fn orbit_seconds(n: usize, m: usize) -> f64 {
    let (n, m) = (n as f64, m as f64);
    ORBIT_SECONDS_N2 * n * n + ORBIT_SECONDS_SEGMENT2_N3 * m * m * n.powi(3)
}

/// The dominant operation of an analysis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Operation {
    /// An eigen-decomposition of the dynamic matrix (`~n³`).
    EigenDecomposition,
    /// A time step of the integrator (`~n²`).
    TimeStep,
}

/// The estimated work of one analysis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Estimate {
    /// The analysis name.
    pub name: String,
    /// Its kind.
    pub kind: &'static str,
    /// The operation counted.
    pub operation: Operation,
    /// Linear systems (`p` values, sweeps) or time-domain runs.
    pub runs: u64,
    /// Speeds per linear system, or time steps per run.
    pub points_per_run: u64,
    /// Operations in all: `runs × points_per_run` (× the scans per `p` of the iterative ELT,
    /// × 2 for the LCO search and the history of `simulate`); for `lco-continuation`, the
    /// time-step equivalents of its time run and orbits (`seconds / (n² SECONDS_PER_STEP_N2)`).
    pub count: f64,
    /// State size `n` of the dynamic matrix (Eq. 22).
    pub state_size: usize,
    /// `count × n³` for decompositions, `count × n²` (× [`RK_STEP_FACTOR`] for Runge–Kutta) for
    /// time steps.
    pub work: f64,
    /// Estimated wall time on the reference machine \[s\].
    pub seconds: f64,
    /// What was counted, in words (`"40 p values × 100 speeds"`).
    pub what: String,
    /// Whether [`Self::seconds`] exceeds [`WARN_SECONDS`].
    pub over_threshold: bool,
}

impl Estimate {
    /// The warning of an estimate over the threshold, if it is.
    pub fn warning(&self) -> Option<String> {
        self.over_threshold.then(|| {
            // A continuation's count is in time-step equivalents of its orbits: its `what`
            // (orbits, branches, segments) is what the user can change.
            let counted = if self.kind == "lco-continuation" {
                self.what.clone()
            } else {
                format!(
                    "{} = {:.2e} {}s of the {}-state system",
                    self.what,
                    self.count,
                    match self.operation {
                        Operation::EigenDecomposition => "eigen-decomposition",
                        Operation::TimeStep => "time step",
                    },
                    self.state_size,
                )
            };
            // A map's cases are independent runs: a cluster takes them as shards.
            let or_shard = if self.kind == "map" {
                ", or split its cases into shards for a cluster (`freeplay shard`)"
            } else {
                ""
            };
            format!(
                "{} ({}): estimated {} ({counted}), above the {} warning threshold; reduce the grid or the run length{or_shard}",
                self.name,
                self.kind,
                human_seconds(self.seconds),
                human_seconds(WARN_SECONDS),
            )
        })
    }
}

/// `12 s`, `4.5 min`, `2.1 h`.
pub fn human_seconds(s: f64) -> String {
    if s < 1.0 {
        "< 1 s".into()
    } else if s < 120.0 {
        format!("{s:.0} s")
    } else if s < 7200.0 {
        format!("{:.1} min", s / 60.0)
    } else {
        format!("{:.1} h", s / 3600.0)
    }
}

/// Steps of a run of `t` seconds with step `dt` (at least one).
pub(crate) fn steps(t: f64, dt: f64) -> u64 {
    (t / dt).ceil().max(1.0) as u64
}

/// An estimate of `count` operations `op` in `runs` runs of `per_run` each, described by
/// `what`, on a model of `n` states (`rk`: Runge–Kutta–Hénon steps, [`RK_STEP_FACTOR`]).
/// The kind tag is filled in by `analysis::estimate_analysis`.
pub(crate) fn priced(
    name: &str,
    op: Operation,
    (runs, per_run, count): (u64, u64, f64),
    what: String,
    rk: bool,
    n: usize,
) -> Estimate {
    let nf = n as f64;
    let (work, seconds) = match op {
        Operation::EigenDecomposition => {
            let w = count * nf.powi(3);
            (w, w * SECONDS_PER_EIG_N3)
        }
        Operation::TimeStep => {
            let w = count * nf * nf * if rk { RK_STEP_FACTOR } else { 1.0 };
            (w, w * SECONDS_PER_STEP_N2)
        }
    };
    Estimate {
        name: name.to_string(),
        kind: "",
        operation: op,
        runs,
        points_per_run: per_run,
        count,
        state_size: n,
        work,
        seconds,
        what,
        over_threshold: seconds > WARN_SECONDS,
    }
}

/// The estimate of one eigen-decomposition of `A(V)` at each of `speeds` speeds (`flutter`'s
/// grid, `modes`' list).
pub(crate) fn per_speed(name: &str, speeds: usize, n: usize) -> Estimate {
    let s = speeds as u64;
    priced(
        name,
        Operation::EigenDecomposition,
        (1, s, s as f64),
        format!("{s} speeds"),
        false,
        n,
    )
}
