//! The JSON Schema (draft 2020-12) of the results file `results.json` that
//! [`crate::output::results_json`] writes (`freeplay schema --results` prints it), derived
//! from the types that are written: [`crate::Results`] at the top, one
//! [`crate::analysis::AnalysisResult`] per analysis, and each kind's typed result (the
//! registry's `AnalysisOutput` variants: `FlutterResult`, `SimulateResult`, …) under `result`,
//! selected by the entry's `kind`.
//!
//! The doc comments of the result types are the descriptions, with their units. The echoed
//! scenario, section and wing are described by the input schema's own forms (`freeplay
//! schema`: the scenario file, the `table1` section `aeromodel::SectionParams`, and the
//! `aeromodel::WingParams` of the wing's segments and ailerons), their definitions carried
//! over under `input.` names: a results file whose echo is not a valid scenario is refused.

use std::borrow::Cow;

use schemars::generate::SchemaSettings;
use schemars::{json_schema, JsonSchema, Schema, SchemaGenerator};
use serde_json::{json, Value};

use crate::analysis::{result_schemas, AnalysisResult, Status, ANALYSIS_KINDS};
use crate::run::Results;

/// The schema of `results.json`, as a JSON value (draft 2020-12).
pub fn results_schema() -> Value {
    let generator = SchemaSettings::draft2020_12()
        .for_serialize()
        .into_generator();
    let mut s = generator.into_root_schema_for::<Results>();
    s.insert(
        "title".into(),
        "freeplay results file (results.json)".into(),
    );
    s.to_value()
}

/// Per analysis: its name, kind, status and files, its error when it failed, and its result
/// when it ran: the schema of the result of its `kind`.
impl JsonSchema for AnalysisResult {
    fn schema_name() -> Cow<'static, str> {
        "AnalysisResult".into()
    }

    fn json_schema(g: &mut SchemaGenerator) -> Schema {
        let status = g.subschema_for::<Status>();
        let mut by_kind: Vec<Value> = result_schemas(g)
            .into_iter()
            .map(|(tag, result)| {
                json!({
                    "if": {"properties": {"kind": {"const": tag}}, "required": ["kind"]},
                    "then": {"properties": {"result": result}}
                })
            })
            .collect();
        // A completed analysis has a result, a failed one its error.
        by_kind.push(json!({
            "if": {"properties": {"status": {"const": "ok"}}, "required": ["status"]},
            "then": {"required": ["result"]},
            "else": {"required": ["error"]}
        }));
        json_schema!({
            "description": "One analysis in the results file: its name, kind, status, warnings and files, and its result (by kind) or its error.",
            "type": "object",
            "properties": {
                "name": {"type": "string", "description": "The analysis name (prefix of its files)."},
                "kind": {"enum": ANALYSIS_KINDS, "description": "Its kind tag."},
                "status": status,
                "error": {"type": "string", "description": "Why it failed."},
                "warnings": {
                    "type": "array",
                    "items": {"type": "string"},
                    "description": "Things the user should know about the result (e.g. a nonlinearity a method ignores)."
                },
                "files": {
                    "type": "array",
                    "items": {"type": "string"},
                    "description": "Files written for it, relative to the output directory."
                },
                "result": {"description": "The computed quantities: the result of its kind (docs/scenario-reference.md)."}
            },
            "required": ["name", "kind", "status", "warnings", "files"],
            "allOf": by_kind
        })
    }
}

/// The prefix of the input schema's definitions in the results schema (its own names would
/// clash with the result types': the two schemas are generated with different settings).
const INPUT: &str = "input.";

/// `T` as the input schema describes it, as a reference into the results schema's
/// definitions, which receive the input form's own (renamed under [`INPUT`]) the first time.
fn input_form<T: JsonSchema>(g: &mut SchemaGenerator, name: &str, description: &str) -> Schema {
    let key = format!("{INPUT}{name}");
    if !g.definitions().contains_key(&key) {
        let mut root = Value::from(crate::schema::input_form::<T>());
        let defs = root.as_object_mut().and_then(|o| {
            o.remove("$schema");
            o.remove("$defs")
        });
        rename_refs(&mut root);
        if let Some(Value::Object(defs)) = defs {
            for (k, mut v) in defs {
                rename_refs(&mut v);
                g.definitions_mut()
                    .entry(format!("{INPUT}{k}"))
                    .or_insert(v);
            }
        }
        g.definitions_mut().insert(key.clone(), root);
    }
    json_schema!({"$ref": format!("#/$defs/{key}"), "description": description})
}

/// Every `#/$defs/X` reference of an input form made `#/$defs/input.X`.
fn rename_refs(v: &mut Value) {
    match v {
        Value::Object(o) => {
            for (k, x) in o.iter_mut() {
                match x {
                    Value::String(r) if k == "$ref" => {
                        if let Some(name) = r.strip_prefix("#/$defs/") {
                            *r = format!("#/$defs/{INPUT}{name}");
                        }
                    }
                    _ => rename_refs(x),
                }
            }
        }
        Value::Array(a) => a.iter_mut().for_each(rename_refs),
        _ => {}
    }
}

/// The echoed scenario: a scenario file, every default filled in (the input schema).
pub(crate) fn scenario_schema(g: &mut SchemaGenerator) -> Schema {
    input_form::<crate::parse::Raw>(
        g,
        "Scenario",
        "The scenario as run, with every default filled in: a scenario file (`freeplay schema` prints its schema).",
    )
}

/// The Table 1 parameters used (SI, per unit span): the `table1` form of the input.
pub(crate) fn section_schema(g: &mut SchemaGenerator) -> Schema {
    input_form::<aeromodel::SectionParams>(
        g,
        "SectionParams",
        "The Table 1 parameters used (SI, per unit span); absent for a modal model or a wing.",
    )
}

/// A wing's parameters as used: its segments and ailerons in the input's forms.
pub(crate) fn wing_schema(g: &mut SchemaGenerator) -> Schema {
    input_form::<aeromodel::WingParams>(
        g,
        "WingParams",
        "A wing's parameters as used (a preset's segments and ailerons written out); absent for a section or a modal model.",
    )
}
