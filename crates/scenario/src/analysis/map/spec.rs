//! The `map` part of the scenario file: its outer axes, its case list and its inner analysis
//! (one of [`MAP_INNER_KINDS`], parsed and validated as that kind is), with its validation.

use serde::{Deserialize, Serialize};
use serde_json::{json, Value};

use crate::analysis::AnalysisSpec;
use crate::checker::{grid, speed, Checker, MAX_DENSITY, MAX_SPEED, MIN_DENSITY};
use crate::problem::Problem;
use crate::spec::{Nonlinearity, ParameterSpec};

/// The kinds a `map` runs in each of its cases (`bifurcation` and `lco-continuation` only in
/// the airspeed; an `airspeed` axis only with `simulate`).
pub const MAP_INNER_KINDS: &[&str] = &[
    "bifurcation",
    "simulate",
    "describing-function",
    "hb3",
    "lco-continuation",
];

/// An outer axis quantity of a `map`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum MapParameter {
    /// Gap δ of freeplay `nonlinearity` [deg, or m on the plunge]: the symmetric gap
    /// `δ_L = δ_R = δ`, or, with an `asymmetry-ratio` axis on the same freeplay, the mean
    /// `(δ_L + δ_R)/2 = δ` that axis splits (the total is `2δ`).
    FreeplaySize,
    /// `p_R = δ_R/(δ_L + δ_R)` of freeplay `nonlinearity` at fixed `total_deg` / `total_m`,
    /// or at the total `2δ` of a `freeplay-size` axis on the same freeplay (then no total).
    AsymmetryRatio,
    /// Friction torque of friction `nonlinearity` [N m/m, or N/m on the plunge].
    FrictionTorque,
    /// `R = δ_varied/δ_reference`: freeplay `nonlinearity` gets the symmetric gap `R·δ_R` of
    /// freeplay `reference`.
    FreeplayRatio,
    /// Hinge stiffness of DOF `dof` [N m/rad/m, or N/m/m on the plunge].
    HingeStiffness,
    /// Structural viscous damping of DOF `dof` [N m s/rad/m, or N s/m/m on the plunge].
    StructuralDamping,
    /// Air density [kg/m³].
    AirDensity,
    /// Airspeed of an inner `simulate` [m/s] (its `speed_m_s`).
    Airspeed,
}

/// How much of each case's inner result a `map` keeps in its `cases` list.
#[derive(
    Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "kebab-case")]
pub enum CaseDetail {
    /// The inner analysis' whole entry, as a run of the case alone gives it.
    #[default]
    Full,
    /// An inner `lco-continuation`'s entry without its orbits: every branch keeps its origin,
    /// its ends and `n_points` but not its `points`, and `reported` is empty; the envelope, the
    /// bifurcations, the start and the counts stay. The envelope table is read from those
    /// alone, so it is the full map's bit for bit. Why: a case's points with their Floquet
    /// multipliers are ~0.5 MB of JSON (A1, 60 points, 19 multipliers each), 5 GB for 10⁴
    /// cases.
    Envelope,
}

/// One outer axis of a `map`: the quantity and its values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MapAxis {
    /// The quantity.
    pub parameter: MapParameter,
    /// Index in `nonlinearities` the quantity acts on (freeplay/friction axes).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nonlinearity: Option<usize>,
    /// Reference freeplay of `freeplay-ratio`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference: Option<usize>,
    /// Total gap of `asymmetry-ratio` on a rotation \[deg\] (left out when a `freeplay-size`
    /// axis on the same freeplay gives the total, `2δ`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub total_deg: Option<f64>,
    /// Total gap of `asymmetry-ratio` on the plunge \[m\] (left out when a `freeplay-size`
    /// axis on the same freeplay gives the total, `2δ`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub total_m: Option<f64>,
    /// Physical DOF of `hinge-stiffness` and `structural-damping`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(with = "Option<crate::forms::DofRef>")]
    pub dof: Option<usize>,
    /// Explicit values (instead of `from`/`to`/`n_points`), in this order.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub values: Option<Vec<f64>>,
    /// First value of a uniform grid.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from: Option<f64>,
    /// Last value of a uniform grid.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub to: Option<f64>,
    /// Number of grid values.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(range(min = 1))]
    pub n_points: Option<usize>,
}

impl MapAxis {
    /// The axis' values: `values` as given, or the uniform grid `from … to` (one value when
    /// `n_points` is 1).
    pub fn grid(&self) -> Vec<f64> {
        match (&self.values, self.from, self.to, self.n_points) {
            (Some(v), ..) => v.clone(),
            (None, Some(f), Some(t), Some(n)) if n > 1 => (0..n)
                .map(|i| f + (t - f) * i as f64 / (n - 1) as f64)
                .collect(),
            (None, Some(f), ..) => vec![f],
            _ => Vec::new(),
        }
    }
}

/// `map`: an outer grid of independent cases (the Cartesian product of its axes, the last
/// axis varying fastest) and, in each case, the inner analysis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapSpec {
    /// The outer axes (1 to 8).
    pub axes: Vec<MapAxis>,
    /// The analysis run in every case: `bifurcation` in the airspeed, `simulate`,
    /// `describing-function`, `hb3` or `lco-continuation` in the airspeed.
    pub inner: Box<AnalysisSpec>,
    /// The envelope's largest amplitude is taken over LCOs at or below this speed [m/s]
    /// (default: every speed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_limit_m_s: Option<f64>,
    /// Also write every case's own files (CSV, SVG) into the output directory.
    #[serde(default)]
    pub case_files: bool,
    /// How much of each case's inner result the `cases` list keeps (default `full`;
    /// `envelope` only with an inner `lco-continuation`).
    #[serde(default, skip_serializing_if = "is_full")]
    pub case_detail: CaseDetail,
    /// Only these cases (global indices, as `freeplay shard` writes them); default every case.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cases: Option<Vec<usize>>,
}

fn is_full(d: &CaseDetail) -> bool {
    *d == CaseDetail::Full
}

/// The fields of a `map` other than `inner` (which is parsed as an analysis of its own), as
/// [`MapSpec`]'s.
#[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MapFields {
    /// The outer axes (1 to 8); the cases are their Cartesian product, the last axis fastest.
    pub axes: Vec<MapAxis>,
    /// The envelope's largest amplitude is taken over LCOs at or below this speed [m/s]
    /// (default: every speed).
    #[serde(default)]
    #[schemars(range(min = 0))]
    pub speed_limit_m_s: Option<f64>,
    /// Also write every case's own files (CSV, SVG) into the output directory.
    #[serde(default)]
    pub case_files: bool,
    /// How much of each case's inner result the `cases` list keeps: `full` (default) or
    /// `envelope` (an inner `lco-continuation` without its branch points and `report_at`
    /// orbits; for maps of 10⁴ cases).
    #[serde(default)]
    pub case_detail: CaseDetail,
    /// Only these cases (global indices, as `freeplay shard` writes them); default every case.
    #[serde(default)]
    pub cases: Option<Vec<usize>>,
}

/// The schema of a map as `map_spec` reads it: [`MapFields`] and `inner`, an analysis of
/// one of the [`MAP_INNER_KINDS`] without a name.
impl schemars::JsonSchema for MapSpec {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "MapSpec".into()
    }

    fn json_schema(g: &mut schemars::SchemaGenerator) -> schemars::Schema {
        let mut s = MapFields::json_schema(g);
        let inner: Vec<Value> = MAP_INNER_KINDS
            .iter()
            .filter_map(|k| crate::analysis::kind_schema(g, k, false))
            .map(Value::from)
            .map(speed_set_by_an_axis)
            .collect();
        let o = s.ensure_object();
        if let Some(props) = o.get_mut("properties").and_then(Value::as_object_mut) {
            props.insert(
                "inner".into(),
                json!({
                    "description": "the analysis run in every case: bifurcation (in the airspeed), simulate, describing-function, hb3 or lco-continuation (in the airspeed), without a name",
                    "oneOf": inner
                }),
            );
        }
        if let Some(req) = o.get_mut("required").and_then(Value::as_array_mut) {
            req.push("inner".into());
        }
        s
    }
}

/// An inner `simulate`'s `speed_m_s` is not required: a map's `airspeed` axis sets it (the
/// program's validation requires one of the two).
fn speed_set_by_an_axis(mut inner: Value) -> Value {
    if inner["properties"]["kind"]["const"] == "simulate" {
        if let Some(req) = inner.get_mut("required").and_then(Value::as_array_mut) {
            req.retain(|r| r != "speed_m_s");
        }
    }
    inner
}

impl MapSpec {
    /// The `freeplay-size` axis that gives the total gap of `asymmetry-ratio` axis `k` (one on
    /// the same freeplay), if there is one: `δ_L + δ_R = 2δ` in every case.
    pub fn size_partner(&self, k: usize) -> Option<usize> {
        let a = self.axes.get(k)?;
        if a.parameter != MapParameter::AsymmetryRatio || a.nonlinearity.is_none() {
            return None;
        }
        self.axes.iter().position(|b| {
            b.parameter == MapParameter::FreeplaySize && b.nonlinearity == a.nonlinearity
        })
    }

    /// Whether `freeplay-size` axis `k` is split by an `asymmetry-ratio` axis on the same
    /// freeplay (which then sets the gap from both values).
    pub fn split_by_asymmetry(&self, k: usize) -> bool {
        self.axes.get(k).is_some_and(|a| {
            a.parameter == MapParameter::FreeplaySize
                && (0..self.axes.len()).any(|j| self.size_partner(j) == Some(k))
        })
    }

    /// Number of cases of the whole grid (the product of the axes' lengths).
    pub fn n_cases(&self) -> usize {
        self.axes
            .iter()
            .map(|a| a.grid().len())
            .fold(1usize, usize::saturating_mul)
    }

    /// The values of case `index` on every axis (the last axis varies fastest).
    pub fn case_values(&self, index: usize) -> Vec<f64> {
        let grids: Vec<Vec<f64>> = self.axes.iter().map(MapAxis::grid).collect();
        let mut rest = index;
        let mut out = vec![0.0; grids.len()];
        for (k, g) in grids.iter().enumerate().rev() {
            let n = g.len().max(1);
            out[k] = g.get(rest % n).copied().unwrap_or(f64::NAN);
            rest /= n;
        }
        out
    }

    /// The cases this analysis runs, ascending: `cases`, or every case.
    pub fn selected(&self) -> Vec<usize> {
        match &self.cases {
            Some(c) => {
                let mut c = c.clone();
                c.sort_unstable();
                c.dedup();
                c
            }
            None => (0..self.n_cases()).collect(),
        }
    }
}

/// Most outer axes of a `map`.
pub const MAX_MAP_AXES: usize = 8;

/// Most cases of a `map` (the product of its axes' lengths).
pub const MAX_MAP_CASES: usize = 10_000_000;

/// A `map`: its axes (each acting on an existing freeplay, friction or DOF, with values in
/// range), its case list, and its inner analysis, validated as that kind is at
/// `{pre}.inner`.
pub(super) fn validate_map(c: &mut Checker, pre: &str, m: &MapSpec, nl: &[Nonlinearity], n: usize) {
    let p = |x: &str| format!("{pre}.{x}");
    if m.axes.is_empty() || m.axes.len() > MAX_MAP_AXES {
        c.fail(
            p("axes"),
            format!(
                "has {} entries: allowed 1 to {MAX_MAP_AXES} axes",
                m.axes.len()
            ),
        );
    }
    let kind_at = |i: usize| nl.get(i).map(|x| matches!(x, Nonlinearity::Freeplay(_)));
    let dof_of = |i: usize| {
        nl.get(i).map(|x| match x {
            Nonlinearity::Freeplay(f) => f.dof,
            Nonlinearity::Friction(f) => f.dof,
        })
    };
    let mut targets: Vec<((&str, usize), usize)> = Vec::new();
    for (k, a) in m.axes.iter().enumerate() {
        let ap = |x: &str| format!("{pre}.axes[{k}].{x}");
        let want_nl = !matches!(
            a.parameter,
            MapParameter::HingeStiffness
                | MapParameter::StructuralDamping
                | MapParameter::AirDensity
                | MapParameter::Airspeed
        );
        let want_dof = matches!(
            a.parameter,
            MapParameter::HingeStiffness | MapParameter::StructuralDamping
        );
        let name = serde_json::to_value(a.parameter)
            .ok()
            .and_then(|v| v.as_str().map(String::from))
            .unwrap_or_default();
        // Which freeplay/friction or DOF the axis acts on.
        let mut target = None;
        if want_nl {
            let want_fp = a.parameter != MapParameter::FrictionTorque;
            let what = if want_fp { "freeplay" } else { "friction" };
            match a.nonlinearity {
                None => c.fail(
                    ap("nonlinearity"),
                    format!("missing: the index in nonlinearities of the {what} {name} acts on"),
                ),
                Some(i) if kind_at(i) != Some(want_fp) => c.fail(
                    ap("nonlinearity"),
                    format!(
                        "value {i} is not the index of a {what} in nonlinearities (which has {} items)",
                        nl.len()
                    ),
                ),
                Some(i) => target = Some(i),
            }
        } else if a.nonlinearity.is_some() {
            c.fail(ap("nonlinearity"), format!("not used by parameter {name}"));
        }
        if want_dof {
            match a.dof {
                None => c.fail(ap("dof"), format!("missing: the DOF whose {name} varies")),
                Some(d) => {
                    if !c.dof(&ap("dof"), d, n) {
                    } else if c.wing_hinges.as_ref().is_some_and(|h| !h.contains(&d)) {
                        // A wing's only springs and dampers of their own are the hinges'.
                        let names: Vec<String> = c
                            .wing_hinges
                            .iter()
                            .flatten()
                            .map(|&h| {
                                format!("{h} ({})", c.names.get(h).map_or("", |s| s.as_str()))
                            })
                            .collect();
                        c.fail(
                            ap("dof"),
                            format!(
                                "value {d} is not an aileron of this wing ({name} sets an aileron's k_beta or d_beta): allowed {}",
                                if names.is_empty() { "none (the wing has no ailerons)".to_string() } else { names.join(", ") }
                            ),
                        );
                    } else {
                        target = Some(d);
                    }
                }
            }
        } else if a.dof.is_some() {
            c.fail(ap("dof"), format!("not used by parameter {name}"));
        }
        if a.parameter == MapParameter::FreeplayRatio {
            match a.reference {
                None => c.fail(
                    ap("reference"),
                    "missing: the index in nonlinearities of the freeplay whose gap is the reference of the ratio R",
                ),
                Some(r) if kind_at(r) != Some(true) => c.fail(
                    ap("reference"),
                    format!("value {r} is not the index of a freeplay in nonlinearities"),
                ),
                Some(r) if Some(r) == a.nonlinearity => c.fail(
                    ap("reference"),
                    "is the varied freeplay itself: allowed another freeplay",
                ),
                Some(_) => {}
            }
        } else if a.reference.is_some() {
            c.fail(
                ap("reference"),
                "only allowed with parameter freeplay-ratio",
            );
        }
        let plunge = target
            .and_then(|i| if want_nl { dof_of(i) } else { Some(i) })
            .is_some_and(|d| c.lin(d));
        let partner = m.size_partner(k);
        if let Some(j) = partner {
            // The total is the size axis' 2δ in every case: a total given too would be a
            // second, contradicting value of the same gap.
            for (f, v) in [("total_deg", a.total_deg), ("total_m", a.total_m)] {
                if v.is_some() {
                    c.fail(
                        ap(f),
                        format!("is set by axes[{j}] (freeplay-size on the same freeplay): the total gap delta_L + delta_R is 2 delta in every case: leave it out"),
                    );
                }
            }
        } else if a.parameter == MapParameter::AsymmetryRatio {
            let (want, other, unit) = if plunge {
                ("total_m", "total_deg", "m")
            } else {
                ("total_deg", "total_m", "deg")
            };
            let (given, wrong) = if plunge {
                (a.total_m, a.total_deg)
            } else {
                (a.total_deg, a.total_m)
            };
            if wrong.is_some() {
                c.fail(
                    ap(other),
                    format!("the freeplay's total gap is {want} [{unit}]"),
                );
            }
            match given {
                Some(t) => {
                    c.num(
                        &ap(want),
                        t,
                        |v| v > 0.0 && v <= 1e4,
                        &format!("0 < total <= 1e4 {unit}"),
                    );
                }
                None if wrong.is_none() => c.fail(
                    ap(want),
                    "missing: asymmetry-ratio needs the total gap delta_L + delta_R (or a freeplay-size axis on the same freeplay, whose 2 delta is the total)",
                ),
                None => {}
            }
        } else {
            for (f, v) in [("total_deg", a.total_deg), ("total_m", a.total_m)] {
                if v.is_some() {
                    c.fail(ap(f), "only allowed with parameter asymmetry-ratio");
                }
            }
        }
        // What the axis writes: a freeplay's gap, a friction level, a DOF's stiffness or
        // damping, the density. Two axes writing the same quantity would overwrite each other.
        let written = match a.parameter {
            MapParameter::FreeplaySize
            | MapParameter::AsymmetryRatio
            | MapParameter::FreeplayRatio => target.map(|t| ("the gap of freeplay", t)),
            MapParameter::FrictionTorque => target.map(|t| ("friction", t)),
            MapParameter::HingeStiffness => target.map(|t| ("the hinge stiffness of DOF", t)),
            MapParameter::StructuralDamping => target.map(|t| ("the damping of DOF", t)),
            MapParameter::AirDensity => Some(("the air density", usize::MAX)),
            MapParameter::Airspeed => Some(("the airspeed", usize::MAX)),
        };
        if let Some(w) = written {
            // A freeplay's size and its asymmetry are the one pair of axes that set the same
            // gap together (δ_L = 2δ(1 − p_R), δ_R = 2δ p_R).
            let pair = |j: usize| {
                partner == Some(j)
                    || (a.parameter == MapParameter::FreeplaySize && m.size_partner(j) == Some(k))
            };
            if let Some(&(_, j)) = targets.iter().find(|x| x.0 == w && !pair(x.1)) {
                let what = if w.1 == usize::MAX {
                    w.0.to_string()
                } else {
                    format!("{} {}", w.0, w.1)
                };
                c.fail(
                    ap("parameter"),
                    format!("{name} sets {what}, which axes[{j}] already varies: allowed one axis per quantity (a freeplay's gap: one freeplay-size axis and one asymmetry-ratio axis together)"),
                );
            }
            targets.push((w, k));
        }
        let (lo, hi, unit): (f64, f64, &str) = match a.parameter {
            MapParameter::FreeplaySize => (0.0, 1e4, if plunge { "m" } else { "deg" }),
            MapParameter::AsymmetryRatio => (0.0, 1.0, "(p_R)"),
            MapParameter::FrictionTorque => (0.0, 1e4, if plunge { "N/m" } else { "N m/m" }),
            MapParameter::FreeplayRatio => (0.0, 1e4, "(R)"),
            MapParameter::HingeStiffness => (0.0, 1e9, if plunge { "N/m/m" } else { "N m/rad/m" }),
            MapParameter::StructuralDamping => {
                (0.0, 1e6, if plunge { "N s/m/m" } else { "N m s/rad/m" })
            }
            MapParameter::AirDensity => (MIN_DENSITY, MAX_DENSITY, "kg/m^3"),
            MapParameter::Airspeed => (0.0, MAX_SPEED, "m/s"),
        };
        if a.parameter == MapParameter::Airspeed
            && !matches!(m.inner.as_ref(), AnalysisSpec::Simulate(_))
        {
            c.fail(
                ap("parameter"),
                format!(
                    "airspeed sets the speed of an inner simulate, and the inner kind is {}, which sets its own speeds: allowed with inner kind simulate",
                    m.inner.kind()
                ),
            );
        }
        let allowed = format!(
            "{} <= value <= {} {unit}",
            crate::problem::fmt_num(lo),
            crate::problem::fmt_num(hi)
        );
        let in_range = |v: f64| v >= lo && v <= hi;
        grid(
            c,
            &format!("{pre}.axes[{k}]"),
            (&a.values, a.from, a.to, a.n_points),
            &in_range,
            &allowed,
            true,
        );
    }
    let total = m.n_cases();
    if total > MAX_MAP_CASES {
        c.fail(
            p("axes"),
            format!("give {total} cases: allowed at most {MAX_MAP_CASES} cases per map"),
        );
    }
    if let Some(list) = &m.cases {
        if list.is_empty() {
            c.fail(
                p("cases"),
                "is empty: allowed 1 or more case indices (or leave it out: every case)",
            );
        }
        for (i, &k) in list.iter().enumerate() {
            if k >= total {
                c.fail(
                    format!("{pre}.cases[{i}]"),
                    format!(
                        "value {k} is out of range: allowed 0 <= case < {total} (the map's cases)"
                    ),
                );
            } else if list[..i].contains(&k) {
                c.fail(
                    format!("{pre}.cases[{i}]"),
                    format!("value {k}: case given twice"),
                );
            }
        }
    }
    if let Some(v) = m.speed_limit_m_s {
        c.num(
            &p("speed_limit_m_s"),
            v,
            speed,
            &format!("0 <= V <= {MAX_SPEED} m/s"),
        );
    }
    if m.case_detail == CaseDetail::Envelope
        && !matches!(m.inner.as_ref(), AnalysisSpec::LcoContinuation(_))
    {
        c.fail(
            p("case_detail"),
            format!(
                "value \"envelope\" keeps an inner lco-continuation's envelope without its orbits, and the inner kind is {}, whose envelope is read from its points: allowed \"full\"",
                m.inner.kind()
            ),
        );
    }
    let ip = p("inner");
    match m.inner.as_ref() {
        AnalysisSpec::Bifurcation(b) => {
            if b.parameter != ParameterSpec::Airspeed {
                c.fail(
                    format!("{ip}.parameter"),
                    "a map's inner bifurcation sweeps the airspeed: allowed \"airspeed\" (the outer axes vary the rest)",
                );
            }
            crate::analysis::bifurcation::validate_bifurcation(c, &ip, b, nl, n)
        }
        AnalysisSpec::LcoContinuation(k) => {
            if k.parameter != ParameterSpec::Airspeed {
                c.fail(
                    format!("{ip}.parameter"),
                    "a map's inner lco-continuation continues in the airspeed: allowed \"airspeed\" (the outer axes vary the rest)",
                );
            }
            crate::analysis::continuation::spec::validate_continuation(c, &ip, k, nl, n)
        }
        AnalysisSpec::Simulate(x) => {
            let airspeed_axis = m
                .axes
                .iter()
                .position(|a| a.parameter == MapParameter::Airspeed);
            let mut x = x.clone();
            if let Some(k) = airspeed_axis {
                if x.speed_m_s.is_some() {
                    c.fail(
                        format!("{ip}.speed_m_s"),
                        format!("is set by axes[{k}] (airspeed) in every case: leave it out"),
                    );
                }
                // Each case's speed is the axis' value, checked on the axis.
                x.speed_m_s = Some(0.0);
            }
            crate::analysis::simulate::validate_simulate(c, &ip, &x, nl, n)
        }
        AnalysisSpec::DescribingFunction(e) | AnalysisSpec::Hb3(e) => {
            crate::analysis::describing::validate_elt(c, &ip, e, nl, n)
        }
        other => c.fail(
            format!("{ip}.kind"),
            format!(
                "unknown kind {:?}: allowed {}",
                other.kind(),
                MAP_INNER_KINDS.join(", ")
            ),
        ),
    }
}

/// A `map`: its own fields, and `inner` parsed as an analysis of one of
/// [`MAP_INNER_KINDS`] (without a name: the cases are named after the map).
/// The spec of a map: its inner analysis (one of [`MAP_INNER_KINDS`]) parsed as that kind
/// is, then its own fields.
pub(super) fn map_spec(prefix: &str, v: Value) -> Result<MapSpec, Problem> {
    let Value::Object(mut m) = v else {
        return Err(Problem::new(prefix, "invalid type: expected an object"));
    };
    let inner_path = format!("{prefix}.inner");
    let inner = match m.remove("inner") {
        Some(Value::Null) | None => {
            return Err(Problem::new(
                &inner_path,
                format!(
                    "missing field `inner`: the analysis run in every case, one of {}",
                    MAP_INNER_KINDS.join(", ")
                ),
            ))
        }
        Some(x) => x,
    };
    let (kind, _, rest) = crate::fields::tagged(&inner_path, inner, MAP_INNER_KINDS, false)?;
    let inner = AnalysisSpec::parse(&inner_path, &kind, rest)?;
    let f = crate::fields::section::<MapFields>(prefix, Value::Object(m))?;
    Ok(MapSpec {
        axes: f.axes,
        inner: Box::new(inner),
        speed_limit_m_s: f.speed_limit_m_s,
        case_files: f.case_files,
        case_detail: f.case_detail,
        cases: f.cases,
    })
}
