//! Parsing a scenario file into [`Scenario`], reporting the JSON path of every problem.
//!
//! serde stops at the first error, so the file is parsed in two stages: the top level (with
//! each section kept as a raw JSON value), then every section and every list item on its own,
//! so that one bad analysis does not hide a bad nonlinearity. Each serde error carries the
//! path `serde_path_to_error` recorded, prefixed with the section's own path.

use serde::de::DeserializeOwned;
use serde::Deserialize;
use serde_json::Value;

use super::spec::{
    Aerodynamics, Airfoil, Analysis, AnalysisSpec, FreeplaySpec, FrictionModelSpec, FrictionSpec,
    Nonlinearity, Scenario, ANALYSIS_KINDS, VERSION,
};
use super::Problem;

/// The top level, each section still raw.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Raw {
    version: Strict,
    #[serde(default)]
    name: Option<String>,
    #[serde(default)]
    description: Option<String>,
    airfoil: Strict,
    #[serde(default)]
    structural_damping: Option<Strict>,
    #[serde(default)]
    aerodynamics: Option<Strict>,
    #[serde(default)]
    nonlinearities: Option<Vec<Strict>>,
    #[serde(default)]
    friction_model: Option<Strict>,
    analyses: Vec<Strict>,
}

/// A JSON value that rejects a key repeated in one object: serde_json's `Value` silently
/// keeps the last, so `"speed_m_s": 10, …, "speed_m_s": 30` would run at 30 m/s unnoticed.
struct Strict(Value);

impl<'de> Deserialize<'de> for Strict {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(StrictVisitor).map(Strict)
    }
}

struct StrictVisitor;

impl<'de> serde::de::Visitor<'de> for StrictVisitor {
    type Value = Value;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("any JSON value")
    }
    fn visit_bool<E>(self, v: bool) -> Result<Value, E> {
        Ok(Value::Bool(v))
    }
    fn visit_i64<E>(self, v: i64) -> Result<Value, E> {
        Ok(Value::from(v))
    }
    fn visit_u64<E>(self, v: u64) -> Result<Value, E> {
        Ok(Value::from(v))
    }
    fn visit_f64<E>(self, v: f64) -> Result<Value, E> {
        // The JSON parser yields finite numbers only; `Null` is unreachable in practice.
        Ok(serde_json::Number::from_f64(v).map_or(Value::Null, Value::Number))
    }
    fn visit_str<E>(self, v: &str) -> Result<Value, E> {
        Ok(Value::String(v.to_string()))
    }
    fn visit_string<E>(self, v: String) -> Result<Value, E> {
        Ok(Value::String(v))
    }
    fn visit_unit<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_none<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_some<D: serde::Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        Strict::deserialize(d).map(|s| s.0)
    }
    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
        let mut v = Vec::new();
        while let Some(Strict(x)) = seq.next_element()? {
            v.push(x);
        }
        Ok(Value::Array(v))
    }
    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
        let mut m = serde_json::Map::new();
        while let Some(k) = map.next_key::<String>()? {
            if m.contains_key(&k) {
                return Err(serde::de::Error::custom(format!(
                    "duplicate field `{k}`: each field may appear once"
                )));
            }
            let Strict(v) = map.next_value()?;
            m.insert(k, v);
        }
        Ok(Value::Object(m))
    }
}

/// Joins a prefix and a `serde_path_to_error` path into `a.b[2].c`.
fn join(prefix: &str, path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut s = prefix.to_string();
    for seg in path {
        match seg {
            Segment::Seq { index } => s.push_str(&format!("[{index}]")),
            Segment::Map { key } | Segment::Enum { variant: key } => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(key);
            }
            Segment::Unknown => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push('?');
            }
        }
    }
    s
}

/// The name between the first pair of backticks of a serde message.
fn quoted(msg: &str) -> Option<&str> {
    let start = msg.find('`')? + 1;
    let len = msg[start..].find('`')?;
    Some(&msg[start..start + len])
}

/// One serde error as a [`Problem`]. serde reports an unknown or missing field at its parent
/// object; the field itself is the more useful path.
fn serde_problem(prefix: &str, e: serde_path_to_error::Error<serde_json::Error>) -> Problem {
    let mut path = join(prefix, e.path());
    let message = e.into_inner().to_string();
    let named = ["unknown field", "missing field", "duplicate field"];
    if named.iter().any(|n| message.starts_with(n)) {
        if let Some(f) = quoted(&message) {
            // Unknown fields are recorded at the field already when serde read the key.
            if !path.ends_with(f) {
                if !path.is_empty() {
                    path.push('.');
                }
                path.push_str(f);
            }
        }
    }
    if message.starts_with("unknown variant") {
        if let Some(v) = quoted(&message) {
            if path.ends_with(v) {
                path.truncate(path.len() - v.len());
                while path.ends_with('.') {
                    path.pop();
                }
            }
        }
    }
    let hint = if ["expected value", "number out of range", "invalid number"]
        .iter()
        .any(|m| message.starts_with(m))
    {
        " (JSON has no NaN or Infinity, and numbers must fit a 64-bit float)"
    } else {
        ""
    };
    // `{"method": {"exact": 1}}`: serde names the variant as a path segment; the field is
    // the useful path.
    if message.ends_with("expected unit") {
        if let Some(i) = path.rfind('.') {
            if allowed_forms(&path[..i]).is_some() {
                path.truncate(i);
            }
        }
    }
    let message = plain(&message, &path);
    Problem::new(
        if path.is_empty() { "$" } else { &path },
        format!("{message}{hint}"),
    )
}

/// The allowed forms of the fields whose values are names (serde calls them enum variants).
fn allowed_forms(path: &str) -> Option<&'static str> {
    let field = path.rsplit('.').next().unwrap_or(path);
    Some(match field {
        "airfoil" => "an object with one of `preset`, `table1`, `parts`, `modal`, `wing`",
        "friction_model" => "\"stick\" or \"slip-only\"",
        "method" => "\"exact\", \"rk4-henon\" or \"rk5-henon\"",
        "parameter" if path.contains(".axes[") => "\"freeplay-size\", \"asymmetry-ratio\", \"friction-torque\", \"freeplay-ratio\", \"hinge-stiffness\", \"structural-damping\" or \"air-density\"",
        "parameter" => "\"airspeed\", \"freeplay-size\", \"asymmetry-ratio\", \"friction-torque\" or \"freeplay-ratio\"",
        "direction" if path.contains(".section.") => "\"increasing\", \"decreasing\" or \"both\"",
        "direction" => "\"up\", \"down\" or \"both\"",
        "quantity" => "\"displacement\" or \"velocity\"",
        _ => return None,
    })
}

/// serde's Rust vocabulary (`f64`, `usize`, `unit variant`, `struct X`) in plain words.
fn plain(message: &str, path: &str) -> String {
    let mut m = message.to_string();
    // "invalid type: floating point `1.5`, expected usize" → "… number 1.5, …"
    for (from, to) in [
        ("floating point `", "number "),
        ("integer `", "number "),
        ("boolean `", "boolean "),
    ] {
        while let Some(i) = m.find(from) {
            let rest = &m[i + from.len()..];
            let Some(end) = rest.find('`') else { break };
            m = format!("{}{to}{}{}", &m[..i], &rest[..end], &rest[end + 1..]);
        }
    }
    for (from, to) in [
        ("expected f64", "expected a number"),
        ("expected f32", "expected a number"),
        ("expected usize", "expected a whole number ≥ 0"),
        ("expected u64", "expected a whole number ≥ 0"),
        ("expected u32", "expected a whole number ≥ 0"),
        ("expected u16", "expected a whole number ≥ 0"),
        ("expected u8", "expected a whole number ≥ 0"),
        ("expected a sequence", "expected an array"),
        ("expected a map", "expected an object"),
        ("invalid type: map,", "invalid type: object,"),
        ("invalid type: sequence,", "invalid type: array,"),
        ("invalid type: unit value,", "invalid type: null,"),
        (
            "expected a tuple of size 2",
            "expected an array of 2 numbers",
        ),
    ] {
        m = m.replace(from, to);
    }
    // "expected struct FlutterSpec" / "expected enum Airfoil" / "expected unit variant …" /
    // "expected string or map": say which forms are allowed.
    if let Some(i) = m.find("expected struct ") {
        m = format!("{}expected an object", &m[..i]);
    }
    if m.ends_with("expected unit") {
        m.push_str(" variant");
    }
    for marker in [
        "expected enum ",
        "expected unit variant",
        "expected string or map",
    ] {
        if let Some(i) = m.find(marker) {
            let forms = allowed_forms(path).unwrap_or("one of the names listed in the reference");
            m = format!("{}expected {forms}", &m[..i]);
        }
    }
    if m.starts_with("invalid type: string") && m.contains("unit variant") {
        if let Some(forms) = allowed_forms(path) {
            m = format!("expected {forms}");
        }
    }
    m
}

/// Deserializes `v` as `T`, naming problems below `prefix`. Object members that are `null`
/// are left out first (the reference: null counts as left out), and whole numbers written
/// as floats (`1.0`) are read as integers, as JSON Schema's `integer` reads them.
pub(crate) fn section<T: DeserializeOwned>(prefix: &str, mut v: Value) -> Result<T, Problem> {
    let mut nulls = Vec::new();
    normalise(&mut v, prefix, &mut nulls);
    serde_path_to_error::deserialize(v).map_err(|e| {
        let mut p = serde_problem(prefix, e);
        if p.message.starts_with("missing field") && nulls.contains(&p.path) {
            p.message = "value null: this field is required (null counts as left out)".into();
        }
        p
    })
}

/// Removes the `null` members of every object in `v` (recording their paths in `nulls`) and
/// turns whole-number floats into integers. Array items are kept: `[1, null]` stays an
/// error.
fn normalise(v: &mut Value, path: &str, nulls: &mut Vec<String>) {
    match v {
        Value::Object(m) => {
            m.retain(|k, x| {
                let null = x.is_null();
                if null {
                    nulls.push(if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    });
                }
                !null
            });
            for (k, x) in m.iter_mut() {
                let sub = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                normalise(x, &sub, nulls);
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter_mut().enumerate() {
                normalise(x, &format!("{path}[{i}]"), nulls);
            }
        }
        Value::Number(n) => {
            if let Some(i) = whole(n) {
                *v = i;
            }
        }
        _ => {}
    }
}

/// A float holding a whole number that fits a 64-bit integer, as that integer.
fn whole(n: &serde_json::Number) -> Option<Value> {
    if n.is_i64() || n.is_u64() {
        return None;
    }
    let f = n.as_f64()?;
    if f.fract() != 0.0 {
        return None;
    }
    // Exactly representable bounds: -2^63 and 2^64.
    if (0.0..18_446_744_073_709_551_616.0).contains(&f) {
        Some(Value::from(f as u64))
    } else if (-9_223_372_036_854_775_808.0..0.0).contains(&f) {
        Some(Value::from(f as i64))
    } else {
        None
    }
}

/// Takes the `kind` (and optionally `name`) out of a list item.
pub(crate) fn tagged(
    prefix: &str,
    v: Value,
    allowed: &[&str],
    with_name: bool,
) -> Result<(String, Option<String>, Value), Problem> {
    let Value::Object(mut map) = v else {
        return Err(Problem::new(
            prefix,
            format!("invalid type: {}, expected an object", kind_of(&v)),
        ));
    };
    let kind = match map.remove("kind") {
        Some(Value::String(k)) if allowed.contains(&k.as_str()) => k,
        Some(Value::String(k)) => {
            return Err(Problem::new(
                format!("{prefix}.kind"),
                format!("unknown kind {k:?}: allowed {}", allowed.join(", ")),
            ))
        }
        Some(other) => {
            return Err(Problem::new(
                format!("{prefix}.kind"),
                format!("invalid type: {}, expected a string", kind_of(&other)),
            ))
        }
        None => {
            return Err(Problem::new(
                format!("{prefix}.kind"),
                format!("missing field `kind`: allowed {}", allowed.join(", ")),
            ))
        }
    };
    let name = if with_name {
        match map.remove("name") {
            None | Some(Value::Null) => None,
            Some(Value::String(s)) => Some(s),
            Some(other) => {
                return Err(Problem::new(
                    format!("{prefix}.name"),
                    format!("invalid type: {}, expected a string", kind_of(&other)),
                ))
            }
        }
    } else {
        None
    };
    Ok((kind, name, Value::Object(map)))
}

fn kind_of(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "boolean",
        Value::Number(_) => "number",
        Value::String(_) => "string",
        Value::Array(_) => "array",
        Value::Object(_) => "object",
    }
}

fn nonlinearity(i: usize, v: Value) -> Result<Nonlinearity, Problem> {
    let prefix = format!("nonlinearities[{i}]");
    let (kind, _, rest) = tagged(&prefix, v, &["freeplay", "friction"], false)?;
    match kind.as_str() {
        "freeplay" => section::<FreeplaySpec>(&prefix, rest).map(Nonlinearity::Freeplay),
        _ => section::<FrictionSpec>(&prefix, rest).map(Nonlinearity::Friction),
    }
}

fn analysis(i: usize, v: Value) -> Result<(Option<String>, AnalysisSpec), Problem> {
    let prefix = format!("analyses[{i}]");
    let (kind, name, rest) = tagged(&prefix, v, ANALYSIS_KINDS, true)?;
    Ok((name, analysis_spec(&prefix, &kind, rest)?))
}

fn analysis_spec(prefix: &str, kind: &str, rest: Value) -> Result<AnalysisSpec, Problem> {
    AnalysisSpec::parse(prefix, kind, rest)
}

fn keep<T>(r: Result<T, Problem>, problems: &mut Vec<Problem>) -> Option<T> {
    match r {
        Ok(v) => Some(v),
        Err(p) => {
            problems.push(p);
            None
        }
    }
}

/// Parses a scenario file's text. Syntax errors and top-level problems stop the parse (one
/// problem); below the top level every section and list item reports its own problem.
pub fn parse(text: &str) -> Result<Scenario, Vec<Problem>> {
    match parse_partial(text) {
        (Some(p), problems) if problems.is_empty() => Ok(p.scenario),
        (_, problems) => Err(problems),
    }
}

/// What [`parse_partial`] could read despite problems in some analyses.
#[derive(Debug)]
pub struct Partial {
    /// The scenario with the analyses that parsed.
    pub scenario: Scenario,
    /// For each of its analyses, its index in the file.
    pub original_index: Vec<usize>,
    /// Whether some analyses did not parse (and are missing from `scenario`).
    pub analyses_missing: bool,
}

/// [`parse`], but also returning the scenario without the analyses that failed to parse,
/// when everything else did: then the rest can still be validated, so a type error in one
/// analysis does not hide the range problems of the others.
pub fn parse_partial(text: &str) -> (Option<Partial>, Vec<Problem>) {
    parse_partial_at(text, None)
}

/// The DOF names of an airfoil (`h, alpha, beta(, gamma)`, or a modal model's coordinates
/// and combination hinges), `None` when they cannot be known (an unknown preset).
pub fn dof_names(airfoil: &Airfoil) -> Option<Vec<String>> {
    let section = |n: usize| {
        ["h", "alpha", "beta", "gamma"][..n]
            .iter()
            .map(|s| s.to_string())
            .collect()
    };
    match airfoil {
        Airfoil::Modal(m) => Some(crate::modal::dof_names(m)),
        Airfoil::Wing(w) => crate::wing::dof_names(w),
        other => crate::validate::n_dof(other).map(section),
    }
}

/// Keys whose value is one DOF, and keys whose value is a list of DOFs.
const DOF_KEYS: &[&str] = &["dof", "plot_dof"];
const DOF_LIST_KEYS: &[&str] = &["observe", "zero_stiffness_dofs"];

/// Replaces DOF names (`"beta"`, a modal model's `"aileron"`) by their indices wherever a
/// DOF is expected, so the rest of the format reads indices only. A name that is no DOF
/// (`names` lists them), or any name when the airfoil's DOFs are not known (`names` is
/// `None`: an airfoil with problems of its own), is a problem with its path; its value is
/// then replaced by index 0, so that it is not reported a second time as a type error (a
/// problem here stops the scenario before validation, so the 0 is never used).
/// `unresolved` is set to the position in `problems` of the first name left unresolved.
fn dof_refs(
    v: &mut Value,
    path: &str,
    names: Option<&[String]>,
    problems: &mut Vec<Problem>,
    unresolved: &mut Option<usize>,
) {
    let mut resolve = |x: &mut Value, p: String, problems: &mut Vec<Problem>| {
        let Value::String(name) = x else {
            return;
        };
        let message = match names {
            Some(names) => match names.iter().position(|n| n == name) {
                Some(i) => {
                    *x = Value::from(i);
                    return;
                }
                None => format!(
                    "value {name:?} is not a DOF of this airfoil: allowed an index or one of {}",
                    names.join(", ")
                ),
            },
            None => format!(
                "value {name:?} cannot be resolved: the airfoil's DOF names are not known while the airfoil has problems (reported above); fix those, or give the DOF's index"
            ),
        };
        unresolved.get_or_insert(problems.len());
        problems.push(Problem::new(p, message));
        *x = Value::from(0);
    };
    dof_walk(v, path, &mut resolve, problems);
}

/// Calls `resolve` on every value of `v` that names a DOF (the [`DOF_KEYS`] and the entries
/// of the [`DOF_LIST_KEYS`]), with its path.
fn dof_walk(
    v: &mut Value,
    path: &str,
    resolve: &mut impl FnMut(&mut Value, String, &mut Vec<Problem>),
    problems: &mut Vec<Problem>,
) {
    match v {
        Value::Object(m) => {
            for (k, x) in m.iter_mut() {
                let sub = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                if DOF_KEYS.contains(&k.as_str()) {
                    resolve(x, sub, problems);
                } else if DOF_LIST_KEYS.contains(&k.as_str()) {
                    if let Value::Array(a) = x {
                        for (i, y) in a.iter_mut().enumerate() {
                            resolve(y, format!("{sub}[{i}]"), problems);
                        }
                    }
                } else {
                    dof_walk(x, &sub, resolve, problems);
                }
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter_mut().enumerate() {
                dof_walk(x, &format!("{path}[{i}]"), resolve, problems);
            }
        }
        _ => {}
    }
}

/// [`parse_partial`], reading the files a modal model names relative to `base` (the
/// scenario file's directory; `None`: the working directory).
pub fn parse_partial_at(
    text: &str,
    base: Option<&std::path::Path>,
) -> (Option<Partial>, Vec<Problem>) {
    // A UTF-8 byte order mark (which some editors write) is not part of the document.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    // serde would read a top-level array positionally, with confusing paths.
    if text.trim_start().starts_with('[') {
        return (
            None,
            vec![Problem::new(
                "$",
                "invalid type: array, expected a scenario object {\"version\": 1, …}",
            )],
        );
    }
    let de = &mut serde_json::Deserializer::from_str(text);
    let mut raw: Raw = match serde_path_to_error::deserialize(&mut *de) {
        Ok(r) => r,
        Err(e) => return (None, vec![serde_problem("", e)]),
    };
    // serde_json reads one value; anything but whitespace after it is an error.
    if let Err(e) = de.end() {
        return (
            None,
            vec![Problem::new(
                "$",
                format!(
                    "text after the end of the JSON document at line {} column {}: a scenario file holds one JSON object",
                    e.line(),
                    e.column()
                ),
            )],
        );
    }
    let mut problems = Vec::new();
    // A wrong version number is a validation problem (reported with the others); a version
    // that is not a number at all is a parse problem. A number that is no `u32` (1.5, -1) is
    // reported here with its value, after the other parse problems.
    let mut version_problem = None;
    let version = match &raw.version.0 {
        Value::Number(n) => Some(match n.as_u64().and_then(|v| u32::try_from(v).ok()) {
            Some(v) => v,
            None => match n.as_f64() {
                Some(f) if f == f64::from(VERSION) => VERSION,
                _ => {
                    let shown = n.as_f64().map_or_else(|| n.to_string(), crate::fmt_num);
                    version_problem = Some(Problem::new(
                        "version",
                        format!("value {shown} is not supported: allowed {VERSION}"),
                    ));
                    VERSION
                }
            },
        }),
        other => {
            problems.push(Problem::new(
                "version",
                format!(
                    "invalid type: {}, expected the integer {VERSION}",
                    kind_of(other)
                ),
            ));
            None
        }
    };
    let mut airfoil = keep(section::<Airfoil>("airfoil", raw.airfoil.0), &mut problems);
    if let Some(Airfoil::Modal(m)) = &airfoil {
        let base = base.unwrap_or(std::path::Path::new("."));
        airfoil = keep(
            crate::modal::resolve(m, base).map(Airfoil::Modal),
            &mut problems,
        );
    }
    let names = airfoil.as_ref().and_then(dof_names);
    let mut unresolved = None;
    for (i, v) in raw.nonlinearities.iter_mut().flatten().enumerate() {
        dof_refs(
            &mut v.0,
            &format!("nonlinearities[{i}]"),
            names.as_deref(),
            &mut problems,
            &mut unresolved,
        );
    }
    for (i, v) in raw.analyses.iter_mut().enumerate() {
        dof_refs(
            &mut v.0,
            &format!("analyses[{i}]"),
            names.as_deref(),
            &mut problems,
            &mut unresolved,
        );
    }
    // Names that could not be resolved stop the scenario before validation, which would
    // have reported the airfoil's own problems (an unknown preset, a wing's mode count out
    // of range): report them here, ahead of the names they leave unresolved.
    if let (None, Some(at), Some(a)) = (&names, unresolved, &airfoil) {
        for (k, p) in crate::validate::airfoil_problems(a).into_iter().enumerate() {
            problems.insert(at + k, p);
        }
    }
    let damping = match raw.structural_damping {
        None => Some(None),
        Some(v) => keep(section("structural_damping", v.0), &mut problems).map(Some),
    };
    let aero = match raw.aerodynamics {
        None => Some(Aerodynamics::default()),
        Some(v) => keep(section::<Aerodynamics>("aerodynamics", v.0), &mut problems),
    };
    let friction_model = match raw.friction_model {
        None => Some(FrictionModelSpec::default()),
        Some(v) => keep(section("friction_model", v.0), &mut problems),
    };
    let mut nonlinearities = Vec::new();
    for (i, v) in raw
        .nonlinearities
        .unwrap_or_default()
        .into_iter()
        .enumerate()
    {
        if let Some(n) = keep(nonlinearity(i, v.0), &mut problems) {
            nonlinearities.push(n);
        }
    }
    let before_analyses = problems.len();
    let mut analyses = Vec::new();
    let mut original_index = Vec::new();
    for (i, v) in raw.analyses.into_iter().enumerate() {
        if let Some(a) = keep(analysis(i, v.0), &mut problems) {
            analyses.push(a);
            original_index.push(i);
        }
    }
    let analyses_missing = problems.len() > before_analyses;
    // Everything but the analyses must have parsed for the rest to be validated meaningfully
    // (DOF counts, nonlinearity indices).
    if let Some(v) = version_problem {
        problems.insert(0, v);
    }
    if before_analyses > 0 {
        return (None, problems);
    }
    let (Some(version), Some(airfoil), Some(structural_damping), Some(aerodynamics)) =
        (version, airfoil, damping, aero)
    else {
        return (None, problems);
    };
    let friction_model = friction_model.unwrap_or_default();
    let analyses = default_names(analyses);
    let scenario = Scenario {
        version,
        name: raw.name,
        description: raw.description,
        airfoil,
        structural_damping,
        aerodynamics,
        nonlinearities,
        friction_model,
        analyses,
    };
    (
        Some(Partial {
            scenario,
            original_index,
            analyses_missing,
        }),
        problems,
    )
}

/// Unnamed analyses are named after their kind, numbered when the kind repeats.
fn default_names(analyses: Vec<(Option<String>, AnalysisSpec)>) -> Vec<Analysis> {
    let kinds: Vec<&str> = analyses.iter().map(|a| a.1.kind()).collect();
    let named: Vec<Analysis> = analyses
        .iter()
        .enumerate()
        .map(|(i, (name, spec))| {
            let k = kinds[i];
            let name = name.clone().unwrap_or_else(|| {
                if kinds.iter().filter(|&&x| x == k).count() > 1 {
                    format!("{k}-{}", i + 1)
                } else {
                    k.to_string()
                }
            });
            Analysis {
                name,
                spec: spec.clone(),
            }
        })
        .collect();
    named
}
