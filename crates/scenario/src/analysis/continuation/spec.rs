//! The `lco-continuation` part of the scenario file: the continued parameter (as for
//! `bifurcation`), the range, the start (a time run or a describing-function root) and the
//! budgets, with their validation.

use serde::{Deserialize, Serialize};

use crate::analysis::bifurcation::{default_modal_amplitude, default_t_max, BifurcationSpec};
use crate::checker::{initial, observe, positive, speed, time, Checker, MAX_SPEED, MAX_STEPS};
use crate::spec::{
    InitialCondition, Integration, LcoDetection, Nonlinearity, ParameterSpec, SweepDirection,
};

/// Largest `max_points` of an `lco-continuation` branch.
pub const MAX_CONTINUATION_POINTS: usize = 100_000;

/// `lco-continuation`: LCO branches by shooting with Floquet multipliers and pseudo-arclength
/// continuation in one parameter, with bifurcation detection and branch switching (beyond the
/// thesis; `orbits`, `studies::continuation`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ContinuationSpec {
    /// The continued quantity (as for `bifurcation`).
    pub parameter: ParameterSpec,
    /// Index in `nonlinearities` of the freeplay/friction the parameter acts on.
    #[serde(default)]
    pub nonlinearity: Option<usize>,
    /// Index of the reference freeplay of `freeplay-ratio`.
    #[serde(default)]
    pub reference: Option<usize>,
    /// Total gap of `asymmetry-ratio` on a rotation \[deg\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub total_deg: Option<f64>,
    /// Total gap of `asymmetry-ratio` on the plunge \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub total_m: Option<f64>,
    /// One end of the parameter range (the branch is followed both ways from its start).
    pub from: f64,
    /// The other end.
    pub to: f64,
    /// Where the first branch starts.
    pub start: ContinuationStart,
    /// Parameter values at which every branch is also solved exactly.
    #[serde(default)]
    pub report_at: Vec<f64>,
    /// Largest number of points per branch.
    #[serde(default = "default_max_points")]
    #[schemars(range(min = 2, max = MAX_CONTINUATION_POINTS))]
    pub max_points: usize,
    /// Largest number of branches (the start branch, those switched to, mirror images).
    #[serde(default = "default_max_branches")]
    #[schemars(range(min = 1, max = 64))]
    pub max_branches: usize,
    /// Start new branches at period doublings and symmetry-breaking pitchforks.
    #[serde(default = "default_true")]
    pub branch_switching: bool,
    /// Shooting segments of a time-run start (1: single shooting); a describing-function
    /// start always uses `studies::continuation::DF_SEGMENTS`.
    #[serde(default)]
    #[schemars(range(min = 1, max = 64))]
    pub segments: Option<usize>,
    /// Observed DOFs (default: the nonlinear DOFs); the first drives the start's LCO detector
    /// and the figure's amplitude.
    #[serde(default)]
    #[schemars(with = "Vec<crate::forms::DofRef>")]
    pub observe: Vec<usize>,
    /// Also report the freeplay envelope of the branches (airspeed only): the onset speed,
    /// the stable amplitude and the trigger amplitude at every `report_at` speed
    /// (`studies::envelope`; a `map` sets it in every case).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub envelope: bool,
    /// Also report each orbit's peak acceleration at this point of the structure
    /// (`peak_acceleration_m_s2`, over one period from the exact orbit:
    /// `studies::acceleration`); a `freeplay-allowable` with an acceleration limit sets it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub acceleration_at: Option<Box<crate::analysis::acceleration::AccelerationPoint>>,
}

fn default_max_points() -> usize {
    200
}

fn default_max_branches() -> usize {
    8
}

fn default_true() -> bool {
    true
}

/// The start of an `lco-continuation`: a time run (`speed_m_s`, `initial_conditions`,
/// `t_settle_s`, `value`) or a describing-function root (`describing_function`), never both.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ContinuationStart {
    /// Airspeed of the time run [m/s]: the start value of an airspeed continuation, the
    /// airspeed of every orbit otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(range(min = 0))]
    pub speed_m_s: Option<f64>,
    /// Initial conditions of the time run (default: 1° on the first observed DOF).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub initial_conditions: Vec<InitialCondition>,
    /// Longest time run before it must have settled on an LCO \[s\] (default 60 s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("exclusiveMinimum" = 0, "default" = DEFAULT_T_SETTLE))]
    pub t_settle_s: Option<f64>,
    /// Time step of the time run \[s\] (exact propagator; default 1 ms).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("exclusiveMinimum" = 0, "default" = DEFAULT_START_DT))]
    pub dt_s: Option<f64>,
    /// The parameter value at the start when the parameter is not the airspeed (default:
    /// `from`), in the parameter's unit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub value: Option<f64>,
    /// A describing-function (ELT, Eq. 16) root instead of a time run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub describing_function: Option<DfStart>,
}

/// Default `start.t_settle_s` \[s\].
pub const DEFAULT_T_SETTLE: f64 = 60.0;

/// Default `start.dt_s` \[s\].
pub const DEFAULT_START_DT: f64 = 1e-3;

/// A start from root `branch` (in increasing `p = k̂/k`) of the classic describing function at
/// airspeed `speed_m_s`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DfStart {
    /// Airspeed [m/s].
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub speed_m_s: f64,
    /// Index of the root in increasing `p`.
    #[serde(default)]
    pub branch: usize,
}

impl ContinuationSpec {
    /// The airspeed of the start (and of every orbit when the parameter is not the airspeed).
    pub fn start_speed(&self) -> f64 {
        match (&self.start.describing_function, self.start.speed_m_s) {
            (Some(d), _) => d.speed_m_s,
            (None, Some(v)) => v,
            (None, None) => f64::NAN,
        }
    }
    /// The parameter value of the start, in the parameter's unit: the start's airspeed for an
    /// airspeed continuation, else `start.value` (default `from`).
    pub fn start_value(&self) -> f64 {
        match self.parameter {
            ParameterSpec::Airspeed => self.start_speed(),
            _ => self.start.value.unwrap_or(self.from),
        }
    }
}

impl ContinuationSpec {
    /// The parameter fields as a one-value `bifurcation` sweep at the start's airspeed: the
    /// parameter is specified, checked and mapped to the library exactly as there.
    pub fn parameter_view(&self) -> BifurcationSpec {
        BifurcationSpec {
            parameter: self.parameter,
            nonlinearity: self.nonlinearity,
            reference: self.reference,
            total_deg: self.total_deg,
            total_m: self.total_m,
            values: None,
            from: Some(self.from),
            to: Some(self.to),
            n_points: Some(2),
            speed_m_s: (self.parameter != ParameterSpec::Airspeed).then(|| self.start_speed()),
            direction: SweepDirection::Up,
            restart: Default::default(),
            t_max_s: default_t_max(),
            initial_conditions: Vec::new(),
            modal_initial_conditions: false,
            modal_amplitude: default_modal_amplitude(),
            observe: self.observe.clone(),
            integration: Integration::default(),
            lco: LcoDetection::default(),
        }
    }
}

/// Most `report_at` values of an `lco-continuation`.
pub const MAX_REPORT_AT: usize = 1000;

/// `lco-continuation`: the parameter fields by the `bifurcation` kind's own rules (through
/// [`ContinuationSpec::parameter_view`]), the range, the start and the budgets.
pub(crate) fn validate_continuation(
    c: &mut Checker,
    pre: &str,
    k: &ContinuationSpec,
    nl: &[Nonlinearity],
    n: usize,
) {
    let p = |s: &str| format!("{pre}.{s}");
    let mut sweep = Checker::default();
    crate::analysis::bifurcation::validate_bifurcation(&mut sweep, pre, &k.parameter_view(), nl, n);
    let shared = [
        "nonlinearity",
        "reference",
        "total_deg",
        "total_m",
        "from",
        "to",
    ];
    let mut range_ok = true;
    for q in sweep.problems {
        let field = q.path.strip_prefix(pre).and_then(|r| r.strip_prefix('.'));
        if field.is_some_and(|f| shared.iter().any(|s| f.starts_with(s))) {
            range_ok &= !matches!(field, Some("from") | Some("to"));
            c.problems.push(q);
        }
    }
    range_ok &= k.from.is_finite() && k.to.is_finite();
    if range_ok && k.from == k.to {
        c.fail(
            p("to"),
            format!(
                "value {} equals from: allowed a parameter range of nonzero length",
                k.to
            ),
        );
        range_ok = false;
    }
    let (lo, hi) = (k.from.min(k.to), k.from.max(k.to));
    let inside = |v: f64| v >= lo && v <= hi;
    let range = format!("from {} to {} (the continuation's range)", k.from, k.to);
    let airspeed = k.parameter == ParameterSpec::Airspeed;
    let st = &k.start;
    let sp = |s: &str| format!("{pre}.start.{s}");
    match &st.describing_function {
        Some(df) => {
            for (name, given) in [
                ("speed_m_s", st.speed_m_s.is_some()),
                ("initial_conditions", !st.initial_conditions.is_empty()),
                ("t_settle_s", st.t_settle_s.is_some()),
                ("dt_s", st.dt_s.is_some()),
            ] {
                if given {
                    c.fail(
                        sp(name),
                        "not allowed with start.describing_function: give a time-run start or a describing-function start",
                    );
                }
            }
            if k.segments.is_some() {
                c.fail(
                    p("segments"),
                    format!(
                        "not allowed with a describing-function start (it always uses {} segments, sampled from the ELT mode)",
                        studies::continuation::DF_SEGMENTS
                    ),
                );
            }
            let dp = format!("{pre}.start.describing_function.speed_m_s");
            let ok = c.num(
                &dp,
                df.speed_m_s,
                speed,
                &format!("0 <= V <= {MAX_SPEED} m/s"),
            );
            if ok && df.speed_m_s <= 0.0 {
                c.fail(
                    dp.clone(),
                    "value 0 is out of range: allowed V > 0 m/s (the ELT needs a flow)",
                );
            }
            if ok && airspeed && range_ok && !inside(df.speed_m_s) {
                c.fail(
                    dp,
                    format!("value {} is out of range: allowed {range}", df.speed_m_s),
                );
            }
            let freeplays: Vec<&crate::spec::FreeplaySpec> = nl
                .iter()
                .filter_map(|x| match x {
                    Nonlinearity::Freeplay(f) => Some(f),
                    Nonlinearity::Friction(_) => None,
                })
                .collect();
            let frictions = nl.len() - freeplays.len();
            let symmetric = |f: &crate::spec::FreeplaySpec| {
                f.delta_deg.or(f.delta_m).is_some()
                    || f.delta_left_deg.or(f.delta_left_m) == f.delta_right_deg.or(f.delta_right_m)
            };
            let why = match (freeplays.as_slice(), frictions) {
                ([f], 0) if symmetric(f) => None,
                ([_], 0) => Some("its freeplay is asymmetric".to_string()),
                ([_], _) => Some(format!("it has {frictions} friction(s)")),
                (f, _) => Some(format!("it has {} freeplays", f.len())),
            };
            if let Some(why) = why {
                c.fail(
                    format!("{pre}.start.describing_function"),
                    format!("{why}: a describing-function start (Eq. 16) needs exactly one symmetric freeplay and no friction; start from a time run instead"),
                );
            }
            if k.parameter == ParameterSpec::AsymmetryRatio {
                c.fail(
                    format!("{pre}.start.describing_function"),
                    "not allowed with parameter asymmetry-ratio (the describing function needs a symmetric freeplay); start from a time run instead",
                );
            }
        }
        None => {
            match st.speed_m_s {
                None => c.fail(
                    sp("speed_m_s"),
                    "missing: the airspeed of the time run (or give start.describing_function)",
                ),
                Some(v) => {
                    if c.num(
                        &sp("speed_m_s"),
                        v,
                        speed,
                        &format!("0 <= V <= {MAX_SPEED} m/s"),
                    ) && airspeed
                        && range_ok
                        && !inside(v)
                    {
                        c.fail(
                            sp("speed_m_s"),
                            format!("value {v} is out of range: allowed {range}"),
                        );
                    }
                }
            }
            let t = st.t_settle_s.unwrap_or(DEFAULT_T_SETTLE);
            let t_ok = time(c, &sp("t_settle_s"), t);
            let dt = st.dt_s.unwrap_or(DEFAULT_START_DT);
            if c.num(&sp("dt_s"), dt, positive, "dt > 0 s") && t_ok {
                if dt > t {
                    c.fail(
                        sp("dt_s"),
                        format!("value {dt} s is out of range: allowed dt_s <= t_settle_s = {t} s"),
                    );
                } else if t / dt > MAX_STEPS {
                    c.fail(sp("dt_s"), format!("value {dt} gives {:.3e} steps: allowed at most {MAX_STEPS:e} steps per run", t / dt));
                }
            }
            initial(c, &format!("{pre}.start"), &st.initial_conditions, n);
            if let Some(m) = k.segments {
                c.count(&p("segments"), m, 1, 64);
            }
        }
    }
    match (st.value, airspeed) {
        (Some(_), true) => c.fail(
            sp("value"),
            "not used by parameter airspeed: the start value is the start's speed_m_s",
        ),
        (Some(v), false) => {
            if c.num(&sp("value"), v, |x| x.abs() <= 1e4, "|value| <= 1e4")
                && range_ok
                && !inside(v)
            {
                c.fail(
                    sp("value"),
                    format!("value {v} is out of range: allowed {range}"),
                );
            }
        }
        (None, _) => {}
    }
    if k.report_at.len() > MAX_REPORT_AT {
        c.fail(
            p("report_at"),
            format!(
                "has {} entries: allowed at most {MAX_REPORT_AT}",
                k.report_at.len()
            ),
        );
    }
    for (i, &v) in k.report_at.iter().enumerate() {
        if range_ok {
            c.num(&format!("{pre}.report_at[{i}]"), v, inside, &range);
        } else if !v.is_finite() {
            c.fail(
                format!("{pre}.report_at[{i}]"),
                format!("value {v} is not a finite number"),
            );
        }
    }
    if k.envelope && !airspeed {
        c.fail(
            p("envelope"),
            "only allowed with parameter airspeed (the envelope's onset, amplitudes and triggers are speeds and amplitudes at speeds)",
        );
    }
    c.count(&p("max_points"), k.max_points, 2, MAX_CONTINUATION_POINTS);
    c.count(&p("max_branches"), k.max_branches, 1, 64);
    observe(c, &p("observe"), &k.observe, n);
    if let Some(a) = &k.acceleration_at {
        crate::analysis::acceleration::validate(c, &p("acceleration_at"), a, n);
    }
}
