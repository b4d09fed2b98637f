//! From serde to [`Problem`]s: a section of the scenario file (or one list item) read into its
//! type with the JSON path of the first problem serde meets (`serde_path_to_error`), numbers
//! normalised first, the messages rewritten into the format's words ("allowed …"). Used by the
//! whole-file parse ([`crate::parse`]) and by every analysis kind for its own spec.

use serde::de::DeserializeOwned;
use serde_json::Value;

use crate::problem::Problem;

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
pub(crate) fn serde_problem(
    prefix: &str,
    e: serde_path_to_error::Error<serde_json::Error>,
) -> Problem {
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

pub(crate) fn kind_of(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "boolean",
        Value::Number(_) => "number",
        Value::String(_) => "string",
        Value::Array(_) => "array",
        Value::Object(_) => "object",
    }
}
