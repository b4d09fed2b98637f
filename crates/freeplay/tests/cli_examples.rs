//! Every example scenario of `examples/` run by the built `freeplay` program, the A1 flutter
//! speed against the library's own reproduction path (thesis Fig. 20, 47.09 m/s), the schema
//! against the examples, and the all-or-nothing output directory.

use std::path::Path;

use aeromodel::{AeroConfig, Preset, TypicalSection};
use dynsys::{AeroelasticModel, SweepSettings};
use serde_json::Value;

use crate::common::{
    example_run, examples, examples_dir, freeplay, freeplay_in, run_ok, scenario_file, tmp,
};

/// The run of one example with `--json --quiet` into a fresh directory (once per process:
/// `common::example_run`, shared with `cli_render`), checked for what any run must satisfy:
/// exit 0, stdout is exactly the results JSON also written to the directory, every analysis
/// ok, every listed file present and free of NaN/inf.
pub(crate) fn run_example(name: &str) -> Value {
    let (o, out_dir) = example_run(name);
    assert!(o.stderr.is_empty(), "--quiet printed: {}", o.stderr);
    let r: Value = serde_json::from_str(&o.stdout).expect("stdout is one JSON document");
    let on_disk = std::fs::read_to_string(out_dir.join("results.json")).unwrap();
    assert_eq!(on_disk, o.stdout);
    let analyses = r["analyses"].as_array().unwrap();
    assert!(!analyses.is_empty());
    for a in analyses {
        assert_eq!(a["status"], "ok", "{name}: {a}");
        let files = a["files"].as_array().unwrap();
        assert!(
            files.iter().any(|f| f.as_str().unwrap().ends_with(".csv")),
            "{name}: no CSV"
        );
        assert!(
            files.iter().any(|f| f.as_str().unwrap().ends_with(".svg")),
            "{name}: no SVG"
        );
        for f in files {
            let text = std::fs::read_to_string(out_dir.join(f.as_str().unwrap())).unwrap();
            for bad in ["NaN", "inf"] {
                assert!(!text.contains(bad), "{name}: {f} contains {bad}");
            }
        }
    }
    assert!(!on_disk.contains("NaN") && !on_disk.contains("inf"));
    r
}

pub(crate) fn result(r: &Value, i: usize) -> &Value {
    &r["analyses"][i]["result"]
}

/// The flutter speed of A1 exactly as the reproduction computes it (reproduce::linear:
/// 0.1 m/s steps over 0.1–80 m/s, crossings refined to 1e-6 m/s).
fn a1_flutter_speed_library() -> f64 {
    let model = AeroelasticModel::from_section(
        &TypicalSection::new(Preset::A1.params()).unwrap(),
        &AeroConfig::default(),
    )
    .unwrap();
    let n = ((80.0f64 - 0.1) / 0.1).round() as usize + 1;
    model
        .flutter_analysis(&SweepSettings::new(0.1, 80.0, n), 1e-6)
        .unwrap()
        .flutter()
        .unwrap()
        .speed
}

#[test]
fn a1_flutter_reproduces_the_library_bit_for_bit_and_the_thesis() {
    let r = run_example("a1-flutter");
    let cli = result(&r, 0)["flutter_speed_m_s"].as_f64().unwrap();
    let lib = a1_flutter_speed_library();
    assert_eq!(cli.to_bits(), lib.to_bits(), "CLI {cli} vs library {lib}");
    // Fig. 20: V_F = 47.09 m/s.
    assert!((cli - 47.09).abs() / 47.09 < 1e-3, "{cli}");
    let crossings = result(&r, 0)["crossings"].as_array().unwrap();
    assert!(crossings.iter().any(|c| c["direction"] == "destabilising"));
    // The quick command is the same analysis.
    let o = freeplay(&["flutter", "--airfoil", "A1", "--json", "--quiet"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let q: Value = serde_json::from_str(&o.stdout).unwrap();
    assert_eq!(
        result(&q, 0)["flutter_speed_m_s"]
            .as_f64()
            .unwrap()
            .to_bits(),
        lib.to_bits()
    );
}

#[test]
fn a1_simulate_finds_the_symmetric_lco() {
    let r = run_example("a1-simulate");
    let s = result(&r, 0);
    assert_eq!(s["classification"], "lco");
    assert_eq!(s["lco_detected"], true);
    let beta = &s["dofs"][0];
    assert_eq!(beta["dof"], 2);
    let (mx, mn) = (
        beta["max_deg"].as_f64().unwrap(),
        beta["min_deg"].as_f64().unwrap(),
    );
    // Symmetric freeplay gives a symmetric LCO, larger than the gap.
    assert!((mx + mn).abs() < 1e-6 * mx, "{mx} {mn}");
    assert!(mx > 0.5);
    let f1 = s["f1_hz"].as_f64().unwrap();
    let f_lco = s["lco_frequency_hz"].as_f64().unwrap();
    assert!((f1 - f_lco).abs() < 1e-4 * f_lco);
    let h = s["harmonics_deg"].as_array().unwrap();
    assert_eq!(h.len(), 6);
    assert!(h[0].as_f64().unwrap() > 10.0 * h[2].as_f64().unwrap());
}

#[test]
fn a1_bifurcation_has_both_branches_with_the_requested_points() {
    let r = run_example("a1-bifurcation");
    let b = result(&r, 0)["branches"].as_array().unwrap();
    assert_eq!(b.len(), 3);
    // §5.3.2: one run per oscillatory mode of A(V) (three for the 3-DOF A1) at each speed.
    assert_eq!(b[2]["branch"], "modal");
    let modal = b[2]["points"].as_array().unwrap();
    assert_eq!(modal.len(), 7 * 3, "{modal:?}");
    // Modes count from 1, as everywhere in the results.
    for p in modal {
        assert!((1..=3).contains(&p["mode"].as_u64().unwrap()));
        assert!(p["mode_frequency_hz"].as_f64().unwrap() > 0.0);
    }
    let up: Vec<f64> = b[0]["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["value"].as_f64().unwrap())
        .collect();
    let down: Vec<f64> = b[1]["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["value"].as_f64().unwrap())
        .collect();
    assert_eq!(up, vec![15.0, 20.0, 25.0, 30.0, 35.0, 40.0, 45.0]);
    assert_eq!(down.iter().rev().copied().collect::<Vec<_>>(), up);
    for p in b[0]["points"].as_array().unwrap() {
        assert!(!p["dofs"][0]["extremes_deg"].as_array().unwrap().is_empty());
    }
}

#[test]
fn a3_poincare_section_is_filled_quasi_periodically() {
    let r = run_example("a3-poincare");
    let s = result(&r, 0);
    // §5.3 (sweep.rs' known answer): between V_F1 and V_F2 of the inner-tab system the
    // motion is quasi-periodic, so the section points do not repeat.
    assert_eq!(s["end"], "end-time");
    assert!(s["n_points"].as_u64().unwrap() > 20);
    assert!(s["n_distinct_points"].as_u64().unwrap() > 20);
}

fn branch_points(r: &Value) -> Vec<Value> {
    result(r, 0)["branches"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|b| b["points"].as_array().unwrap().clone())
        .collect()
}

#[test]
fn a1_describing_function_has_stable_observable_branch_points() {
    let r = run_example("a1-describing-function");
    let pts = branch_points(&r);
    assert!(!pts.is_empty());
    assert!(pts.iter().any(|p| p["observable"] == true));
    for p in &pts {
        // The inverse of Eq. 16: U1 = delta·Ū1(p), so U1 >= delta.
        let u1 = 0.5 * freqdomain::amplitude_ratio(p["p"].as_f64().unwrap()).unwrap();
        let a = p["amplitude_deg"].as_f64().unwrap();
        assert!((a - u1).abs() < 1e-12 * u1, "{a} vs {u1}");
        assert!(a >= 0.5 - 1e-12);
        assert!(p["speed_m_s"].as_f64().unwrap() <= 50.0);
    }
}

#[test]
fn a1_hb3_amplitudes_continue_the_classic_df() {
    let r = run_example("a1-hb3");
    let pts = branch_points(&r);
    assert!(!pts.is_empty());
    // HB3 on the example's p grid (p_count 40), computed here through the library.
    let grid = freqdomain::elt::uniform_p(40);
    let hb =
        freqdomain::hb3::universal_curves(&grid, &freqdomain::NewtonSettings::default()).unwrap();
    let delta = 0.5;
    let mut differs = false;
    for p in &pts {
        let i = grid
            .iter()
            .position(|&q| q == p["p"].as_f64().unwrap())
            .expect("p from the grid");
        let (hb1, df) = (
            p["amplitude_deg"]
                .as_f64()
                .expect("HB3 converged on A1's branch"),
            p["df_amplitude_deg"].as_f64().unwrap(),
        );
        assert!(
            (hb1 - delta * hb[i].u1).abs() < 1e-12 * hb1,
            "{hb1} vs {}",
            delta * hb[i].u1
        );
        assert!((p["u3_deg"].as_f64().unwrap() - delta * hb[i].u3).abs() < 1e-12);
        // The followed HB3 branch stays close to the one-harmonic DF (freqdomain::hb3).
        assert!((hb1 - df).abs() < 0.25 * df, "{hb1} vs {df}");
        differs |= (hb1 - df).abs() > 1e-6 * df;
    }
    assert!(differs, "HB3 amplitudes identical to the DF's");
}

#[test]
fn a1_iterative_elt_reports_converged_points_with_friction() {
    let r = run_example("a1-iterative-elt");
    assert_eq!(result(&r, 0)["torque_nm_per_m"].as_f64(), Some(0.0025));
    let pts = branch_points(&r);
    assert!(pts.len() > 10);
    assert!(pts.iter().all(|p| p["converged"] == true));
    assert!(pts
        .iter()
        .any(|p| p["d_hat_nm_s_per_rad_per_m"].as_f64().unwrap() > 0.0));
}

#[test]
fn custom_table1_and_parts_airfoils_run() {
    let r = run_example("custom-table1");
    assert_eq!(r["analyses"].as_array().unwrap().len(), 2);
    assert!(result(&r, 0)["flutter_speed_m_s"].as_f64().is_some());
    assert_eq!(r["section"]["damping"]["d_beta"].as_f64(), Some(0.0001));
    let r = run_example("custom-parts");
    // Eq. 26: m = m_w + m_cs; §2.4: k_alpha = I_alpha (2 pi 10 Hz)^2.
    let s = &r["section"];
    assert!((s["m"].as_f64().unwrap() - 7.5).abs() < 1e-12);
    // Eq. 26: I_alpha = b²(m_w g_w² + m_cs (g_cs + c − a)²) + I_w + I_cs with the example's
    // parts (b 0.15, a −0.4, c 0.6; wing 7.0, 0.25, 0.02; CS 0.5, 0.12, 0.0002).
    let i_alpha = 0.15f64.powi(2) * (7.0 * 0.25f64.powi(2) + 0.5 * (0.12f64 + 0.6 + 0.4).powi(2))
        + 0.02
        + 0.0002;
    assert!(
        (s["i_alpha"].as_f64().unwrap() - i_alpha).abs() < 1e-12,
        "{}",
        s["i_alpha"]
    );
    let w = (2.0 * std::f64::consts::PI * 10.0).powi(2);
    assert!((s["k_alpha"].as_f64().unwrap() - s["i_alpha"].as_f64().unwrap() * w).abs() < 1e-9);
    let pts = result(&r, 1)["branches"][0]["points"].as_array().unwrap();
    assert_eq!(pts.len(), 3);
    // With one freeplay the system is piecewise linear and homogeneous in (x, δ): the LCO
    // amplitude is proportional to the gap (values 0.25°, 0.5°, 1°).
    let amp: Vec<f64> = pts
        .iter()
        .map(|p| p["dofs"][0]["max_deg"].as_f64().unwrap())
        .collect();
    assert!(pts.iter().all(|p| p["classification"] == "lco"), "{pts:?}");
    assert!(
        (amp[1] / amp[0] - 2.0).abs() < 1e-6 && (amp[2] / amp[1] - 2.0).abs() < 1e-6,
        "{amp:?}"
    );
}

/// The "Done when" of issue 12: the A1 continuation's `report_at` orbits at 20, 30 and 40 m/s
/// are the time-domain LCOs of `simulate` runs of the same case (from the same initial
/// condition, LCO detector tolerance 1e-12 rad): max/min of beta and the frequency to 1e-8
/// relative; stable, with a trivial multiplier at 1 to 1e-9 and every multiplier listed.
#[test]
fn a1_lco_continuation_reports_the_time_domain_lcos_at_20_30_40() {
    // The run is shared with cli_render (common::example_run): near 0 s when it ran first.
    let started = std::time::Instant::now();
    let r = run_example("a1-lco-continuation");
    let c = result(&r, 0);
    eprintln!(
        "a1-lco-continuation: {:.2} s",
        started.elapsed().as_secs_f64()
    );
    assert_eq!(c["parameter"], "airspeed");
    let b0 = &c["branches"][0];
    assert_eq!(b0["origin"]["kind"], "start");
    let pts = b0["points"].as_array().unwrap();
    assert!(pts.len() > 10, "{}", pts.len());
    let lo = pts
        .iter()
        .map(|p| p["value"].as_f64().unwrap())
        .fold(f64::INFINITY, f64::min);
    let hi = pts
        .iter()
        .map(|p| p["value"].as_f64().unwrap())
        .fold(0.0, f64::max);
    assert!(lo == 5.0 && hi == 50.0, "{lo} {hi}");
    for b in c["bifurcations"].as_array().unwrap() {
        let k = b["kind"].as_str().unwrap();
        assert!(
            [
                "fold",
                "period-doubling",
                "neimark-sacker",
                "symmetry-breaking",
                "grazing",
                "branch-point",
                "branch-end"
            ]
            .contains(&k),
            "{k}"
        );
        assert!(b["value"].as_f64().unwrap().is_finite());
    }
    let runs: Vec<Value> = [20.0, 30.0, 40.0]
        .iter()
        .map(|v| {
            serde_json::json!({
                "kind": "simulate", "name": format!("v{v}"), "speed_m_s": v, "t_end_s": 200.0,
                "sample_dt_s": 0.1,
                "initial_conditions": [{"dof": 2, "displacement_deg": 1.0}],
                "lco": {"tolerance": 1e-12}
            })
        })
        .collect();
    let sim = serde_json::json!({
        "version": 1,
        "airfoil": {"preset": "A1"},
        "nonlinearities": [{"kind": "freeplay", "dof": 2, "delta_deg": 0.5}],
        "analyses": runs
    });
    let dir = tmp("cont-vs-simulate");
    let f = scenario_file(&dir, "sim.json", &sim.to_string());
    let o = run_ok(&f, &dir.join("out"), &["--json"]);
    let s: Value = serde_json::from_str(&o.stdout).unwrap();
    let reported = c["reported"].as_array().unwrap();
    assert_eq!(
        reported.len(),
        3,
        "one orbit per report_at value: {reported:?}"
    );
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    for (i, v) in [20.0, 30.0, 40.0].iter().enumerate() {
        let p = &reported[i];
        assert_eq!(p["value"].as_f64().unwrap(), *v);
        assert_eq!(p["branch"], 0);
        let t = result(&s, i);
        assert_eq!(t["classification"], "lco", "{v}");
        let (d, e) = (&p["dofs"][0], &t["dofs"][0]);
        assert_eq!(d["dof"], 2);
        for key in ["max_deg", "min_deg"] {
            let (a, b) = (d[key].as_f64().unwrap(), e[key].as_f64().unwrap());
            assert!(rel(a, b) < 1e-8, "{v} m/s {key}: {a} vs {b}");
        }
        let (f, g) = (
            p["frequency_hz"].as_f64().unwrap(),
            t["lco_frequency_hz"].as_f64().unwrap(),
        );
        assert!(rel(f, g) < 1e-8, "{v} m/s f: {f} vs {g}");
        assert_eq!(p["stable"], true);
        assert!(p["trivial_multiplier_error"].as_f64().unwrap() < 1e-9);
        assert_eq!(p["symmetric"], true);
        let mu = p["multipliers"].as_array().unwrap();
        assert_eq!(mu.iter().filter(|m| m["trivial"] == true).count(), 1);
        let abs: Vec<f64> = mu.iter().map(|m| m["abs"].as_f64().unwrap()).collect();
        assert!(
            abs.windows(2).all(|w| w[0] >= w[1]),
            "sorted by modulus: {abs:?}"
        );
        let max_nontrivial = mu
            .iter()
            .filter(|m| m["trivial"] == false)
            .map(|m| m["abs"].as_f64().unwrap())
            .fold(0.0, f64::max);
        assert_eq!(p["max_abs_multiplier"].as_f64().unwrap(), max_nontrivial);
        assert!(max_nontrivial < 1.0);
        eprintln!(
            "A1 {v} m/s: max beta {:.10} deg, f {:.10} Hz, max |mu| {:.6}, trivial error {:.2e}",
            d["max_deg"].as_f64().unwrap(),
            f,
            max_nontrivial,
            p["trivial_multiplier_error"].as_f64().unwrap()
        );
    }
}

/// A describing-function start reaches the unstable branch no time run lands on; the DF and
/// the time-domain sweep of the same scenario are overlaid on its figure.
#[test]
fn a1_lco_continuation_from_the_df_reaches_the_unstable_branch() {
    let r = run_example("a1-lco-continuation-df");
    let c = result(&r, 0);
    let df = &c["start"]["describing_function"];
    assert_eq!(df["observable"], false, "{df}");
    let reported = c["reported"].as_array().unwrap();
    assert!(!reported.is_empty());
    for p in reported {
        assert_eq!(p["stable"], false, "{p}");
        assert!(p["max_abs_multiplier"].as_f64().unwrap() > 1.0);
        assert!(p["trivial_multiplier_error"].as_f64().unwrap() < 1e-8);
    }
    // run_example's output directory (common::tmp's name for it).
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!(
            "freeplay-ex-a1-lco-continuation-df-{}",
            std::process::id()
        ))
        .join("out");
    let svg = std::fs::read_to_string(dir.join("branches.branches.svg")).unwrap();
    for label in [
        "unstable LCO",
        "DF not observable",
        "time-domain sweep",
        "start (from the DF root)",
    ] {
        assert!(svg.contains(label), "figure lacks {label}");
    }
}

/// A minimal JSON Schema checker for the keywords `freeplay schema` uses; `root` holds the
/// `$defs` that `$ref`s name.
fn conforms(v: &Value, s: &Value, root: &Value, path: &str, errs: &mut Vec<String>) {
    if let Some(r) = s.get("$ref").and_then(Value::as_str) {
        let name = r.strip_prefix("#/$defs/").expect("a reference into $defs");
        let def = &root["$defs"][name];
        assert!(def.is_object(), "{path}: {r} is not defined");
        conforms(v, def, root, path, errs);
    }
    if let Some(alts) = s.get("oneOf").and_then(Value::as_array) {
        let n = alts
            .iter()
            .filter(|a| {
                let mut e = Vec::new();
                conforms(v, a, root, path, &mut e);
                e.is_empty()
            })
            .count();
        if n != 1 {
            errs.push(format!("{path}: matches {n} of the oneOf alternatives"));
        }
        return;
    }
    if let Some(alts) = s.get("anyOf").and_then(Value::as_array) {
        let any = alts.iter().any(|a| {
            let mut e = Vec::new();
            conforms(v, a, root, path, &mut e);
            e.is_empty()
        });
        if !any {
            errs.push(format!("{path}: matches none of the anyOf alternatives"));
        }
        return;
    }
    if let Some(c) = s.get("const") {
        if v != c {
            errs.push(format!("{path}: {v} != const {c}"));
        }
    }
    if let Some(e) = s.get("enum").and_then(Value::as_array) {
        if !e.contains(v) {
            errs.push(format!("{path}: {v} not in {e:?}"));
        }
    }
    let is = |ty: &str| match ty {
        "object" => v.is_object(),
        "array" => v.is_array(),
        "number" => v.is_number(),
        "integer" => v.is_u64() || v.is_i64(),
        "string" => v.is_string(),
        "boolean" => v.is_boolean(),
        "null" => v.is_null(),
        _ => true,
    };
    let ty = s.get("type");
    let ok = match ty {
        Some(Value::String(t)) => is(t),
        Some(Value::Array(ts)) => ts.iter().filter_map(Value::as_str).any(is),
        _ => true,
    };
    if !ok {
        errs.push(format!("{path}: {v} is not {ty:?}"));
        return;
    }
    if let Some(x) = v.as_f64() {
        if let Some(m) = s.get("minimum").and_then(Value::as_f64) {
            if x < m {
                errs.push(format!("{path}: {x} < minimum {m}"));
            }
        }
        if let Some(m) = s.get("exclusiveMinimum").and_then(Value::as_f64) {
            if x <= m {
                errs.push(format!("{path}: {x} <= exclusiveMinimum {m}"));
            }
        }
        if let Some(m) = s.get("maximum").and_then(Value::as_f64) {
            if x > m {
                errs.push(format!("{path}: {x} > maximum {m}"));
            }
        }
        if let Some(m) = s.get("exclusiveMaximum").and_then(Value::as_f64) {
            if x >= m {
                errs.push(format!("{path}: {x} >= exclusiveMaximum {m}"));
            }
        }
    }
    if let (Some(o), Some(props)) = (
        v.as_object(),
        s.get("properties").and_then(Value::as_object),
    ) {
        for (k, x) in o {
            match props.get(k) {
                Some(ps) => conforms(x, ps, root, &format!("{path}.{k}"), errs),
                None => errs.push(format!("{path}.{k}: not in the schema")),
            }
        }
        for r in s
            .get("required")
            .and_then(Value::as_array)
            .into_iter()
            .flatten()
        {
            if !o.contains_key(r.as_str().unwrap()) {
                errs.push(format!("{path}.{r}: required"));
            }
        }
    }
    if let (Some(a), Some(items)) = (v.as_array(), s.get("items")) {
        for (i, x) in a.iter().enumerate() {
            conforms(x, items, root, &format!("{path}[{i}]"), errs);
        }
    }
}

#[test]
fn every_example_conforms_to_the_printed_schema_and_the_schema_catches_typos() {
    let o = freeplay(&["schema"]);
    assert_eq!(o.code, 0);
    let schema: Value = serde_json::from_str(&o.stdout).unwrap();
    let list = examples();
    assert!(list.len() >= 9, "{list:?}");
    for p in &list {
        let v: Value = serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap();
        let mut errs = Vec::new();
        conforms(&v, &schema, &schema, "$", &mut errs);
        assert!(errs.is_empty(), "{}: {errs:?}", p.display());
    }
    // The checker is not vacuous: a misspelt field and a wrong kind are caught, also in an
    // object the schema names by reference (`$defs`).
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(&list[0]).unwrap()).unwrap();
    v["analyses"][0]["v_maxx_m_s"] = 3.into();
    let mut errs = Vec::new();
    conforms(&v, &schema, &schema, "$", &mut errs);
    assert!(!errs.is_empty());
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(&list[0]).unwrap()).unwrap();
    v["aerodynamics"] = serde_json::json!({"rho_kg_m3x": 1.2});
    let mut errs = Vec::new();
    conforms(&v, &schema, &schema, "$", &mut errs);
    assert!(
        errs.iter().any(|e| e.starts_with("$.aerodynamics")),
        "{errs:?}"
    );
}

#[test]
fn a1_envelope_maps_nine_cases_and_obeys_the_homogeneity_of_freeplay() {
    let r = run_example("a1-envelope");
    let m = result(&r, 0);
    assert_eq!(m["n_cases"], 9);
    assert_eq!(m["n_failed"], 0);
    let env = m["envelope"].as_array().unwrap();
    assert_eq!(env.len(), 9);
    let per = |i: usize| env[i]["amplitude_per_freeplay"].as_f64().unwrap();
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-6 * b.abs();
    // Symmetric freeplay with friction is invariant under (x, δ, C) → (λx, λδ, λC)
    // (shared/SPEC-NOTES.md): U1/δ of the largest LCO below 40 m/s is the same for every δ
    // without friction (cases 0, 3, 6), and the same for δ, C and 2δ, 2C (cases 1 and 5:
    // 0.25°, 0.002 and 0.5°, 0.004 N m/m; cases 4 and 8).
    assert!(close(per(0), per(3)) && close(per(0), per(6)), "{env:?}");
    assert!(close(per(1), per(5)), "{} {}", per(1), per(5));
    assert!(close(per(4), per(8)), "{} {}", per(4), per(8));
    // Friction lowers the amplitude per unit freeplay, most for the smallest gap.
    assert!(per(2) < per(1) && per(1) < per(0));
    assert!(per(2) < per(5) && per(5) < per(8));
    for e in env {
        let v = e["amplitude_speed_m_s"].as_f64().unwrap();
        assert!(v <= 40.0 && e["first_converged_lco_speed_m_s"].as_f64().unwrap() <= v);
        assert!(e["f1_hz"].as_f64().unwrap() > 10.0, "{e}");
    }
}

/// Issue 28 item 1: the onset from the branches. The same invariance as the time-run envelope
/// above, (x, δ, C) → (λx, λδ, λC), now on the continuation's own numbers: without friction
/// the onset speed and kind and the stable amplitude per unit gap at every reported speed are
/// the same for every δ (cases 0, 3, 6); with friction they are the same for δ, C and 2δ, 2C
/// (cases 1 and 5, 4 and 8), and differ otherwise (friction moves the onset: a
/// Neimark–Sacker point above the range's 5 m/s for the smallest gap with the most friction).
#[test]
fn a1_onset_map_from_the_branches_obeys_the_homogeneity_of_freeplay_and_friction() {
    let r = run_example("a1-onset-map");
    let m = result(&r, 0);
    assert_eq!(m["n_cases"], 9);
    assert_eq!(m["n_failed"], 0);
    assert_eq!(m["inner_kind"], "lco-continuation");
    let env = m["envelope"].as_array().unwrap();
    let onset = |i: usize| env[i]["onset_speed_m_s"].as_f64().unwrap();
    let per_gap = |i: usize| -> Vec<f64> {
        env[i]["speeds"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["amplitude_per_gap"].as_f64().unwrap_or(f64::NAN))
            .collect()
    };
    let same = |i: usize, j: usize| {
        let (a, b) = (per_gap(i), per_gap(j));
        assert_eq!(env[i]["onset_kind"], env[j]["onset_kind"], "cases {i}, {j}");
        assert!(
            (onset(i) - onset(j)).abs() <= 1e-8 * onset(j),
            "onset {} vs {}",
            onset(i),
            onset(j)
        );
        assert_eq!(a.len(), 4);
        for (x, y) in a.iter().zip(&b) {
            if x.is_nan() || y.is_nan() {
                assert!(x.is_nan() && y.is_nan(), "cases {i}, {j}: {a:?} {b:?}");
            } else {
                assert!(
                    (x - y).abs() <= 1e-8 * y.abs(),
                    "cases {i}, {j}: {a:?} {b:?}"
                );
            }
        }
    };
    same(0, 3);
    same(0, 6);
    same(1, 5);
    same(4, 8);
    // Friction lowers the stable amplitude per gap and, for the smallest gap, raises the onset.
    assert!(per_gap(2)[3] < per_gap(1)[3] && per_gap(1)[3] < per_gap(0)[3]);
    assert_eq!(env[2]["onset_kind"], "neimark-sacker");
    assert!(onset(2) > onset(1) && onset(1) > onset(0), "{env:?}");
    // A1's equilibrium is unstable inside the gap at these speeds: any disturbance starts it.
    assert_eq!(env[0]["speeds"][0]["trigger"], "any-disturbance");
}

/// Issue 28: the allowable-freeplay examples. A1 without friction is exact by homogeneity
/// (crates/scenario/tests/allowable.rs checks it against the branches and against 4× the gap);
/// with friction and for A3's two freeplays the gap is bisected, and the bracket's ends pass
/// and fail as reported, with the largest amplitude on either side of the limit.
#[test]
fn allowable_examples_give_an_exact_gap_or_a_bracket_around_the_limit() {
    let run = run_example("a1-allowable");
    let exact = result(&run, 0);
    assert_eq!(exact["method"], "homogeneity");
    let g = exact["allowable_gap"].as_f64().unwrap();
    let r = exact["max_amplitude_per_gap"].as_f64().unwrap();
    assert_eq!(g, 1.0 / r);
    for name in ["a1-allowable-friction", "a3-allowable-two-freeplays"] {
        let run = run_example(name);
        let x = result(&run, 0);
        assert_eq!(x["method"], "bisection", "{name}");
        let lo = x["bracket"][0].as_f64().unwrap();
        let hi = x["bracket"][1].as_f64().unwrap();
        assert!(lo < hi && hi - lo <= 0.02 * hi, "{name}: [{lo}, {hi}]");
        let steps = x["steps"].as_array().unwrap();
        let at = |g: f64| steps.iter().find(|s| s["gap"].as_f64() == Some(g)).unwrap();
        let limit = x["amplitude_limit"].as_f64().unwrap();
        assert_eq!(at(lo)["passes"], true, "{name}");
        assert_eq!(at(hi)["passes"], false, "{name}");
        assert!(at(lo)["max_amplitude"].as_f64().unwrap() <= limit, "{name}");
        assert!(at(hi)["max_amplitude"].as_f64().unwrap() > limit, "{name}");
    }
}

/// Issue 13: A1 exported as a modal model (inline JSON, and `.npy` files) is A1 itself: the
/// flutter speed to 1e-6 m/s and the time-domain LCO's amplitude and f1 to 1e-8 relative of
/// the preset's (the `.npy` export is on the preset's own RFA grid; the inline one on a
/// coarser grid, so only its flutter speed is compared, to the fit's accuracy).
#[test]
fn a1_modal_examples_reproduce_the_preset() {
    let npy = run_example("a1-modal-npy");
    let inline = run_example("a1-modal-inline");
    let flutter = run_example("a1-flutter");
    let vf = |r: &Value| result(r, 0)["flutter_speed_m_s"].as_f64().unwrap();
    assert!(
        (vf(&npy) - vf(&flutter)).abs() < 1e-6,
        "{} vs {}",
        vf(&npy),
        vf(&flutter)
    );
    assert!(
        (vf(&inline) - vf(&flutter)).abs() < 0.05,
        "{} vs {}",
        vf(&inline),
        vf(&flutter)
    );
    let sim = run_example("a1-simulate");
    let (a, b) = (result(&npy, 1), result(&sim, 0));
    let rel = |x: &Value, y: &Value| {
        let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
        (x - y).abs() / y.abs()
    };
    assert_eq!(a["classification"], b["classification"]);
    assert!(
        rel(&a["f1_hz"], &b["f1_hz"]) < 1e-8,
        "{} {}",
        a["f1_hz"],
        b["f1_hz"]
    );
    assert!(
        rel(&a["dofs"][0]["max_deg"], &b["dofs"][0]["max_deg"]) < 1e-8,
        "{} {}",
        a["dofs"][0],
        b["dofs"][0]
    );
    // The fit report of the table is in the results.
    assert!(npy["modal"]["fit"]["worst_rel_error"].as_f64().unwrap() < 1e-2);
    assert_eq!(npy["modal"]["n_k"], 100);
}

/// Issue 29: the pitch-freeplay airfoil of Lee, Price & Wong (1999) in the nondimensional
/// form: its onset in U* = V/(b ω_α) near the literature's 6.2851 (exact Theodorsen is 0.45 %
/// lower than that Jones-approximation value, docs/theory/pitch-plunge.md), the in-gap system
/// flutters far below it, and the time run's LCO at 100 m/s is the continuation's orbit there.
#[test]
fn lpw_pitch_freeplay_has_its_flutter_in_u_star_and_one_lco_in_both_domains() {
    let r = run_example("lpw-pitch-freeplay");
    assert_eq!(r["dof_names"], serde_json::json!(["h", "alpha"]));
    let lin = result(&r, 0);
    let u = lin["literature"]["flutter_u_star"].as_f64().unwrap();
    let v = lin["flutter_speed_m_s"].as_f64().unwrap();
    assert_eq!(u, v / (0.5 * 50.0));
    assert!((u - 6.2851).abs() < 0.01 * 6.2851, "{u}");
    let gap = result(&r, 1)["literature"]["flutter_u_star"]
        .as_f64()
        .unwrap();
    assert!(gap < 0.5 * u, "{gap}");
    let sim = result(&r, 2);
    assert_eq!(sim["classification"], "lco");
    let a_sim = sim["dofs"][0]["max_deg"].as_f64().unwrap();
    let cont = result(&r, 3);
    let at = cont["reported"]
        .as_array()
        .unwrap()
        .iter()
        .find(|o| o["value"] == 100.0 && o["stable"] == true)
        .expect("a stable orbit at 100 m/s");
    let a_cont = at["dofs"][0]["max_deg"].as_f64().unwrap();
    assert!((a_sim - a_cont).abs() < 1e-6 * a_cont, "{a_sim} {a_cont}");
}

/// Issue 29 item 3: A1 with its β freeplay band moved by 0.2° ([−0.3°, 0.7°]), a constant
/// hinge moment and a steady angle of attack. The time run at 30 m/s settles on an LCO that
/// is not symmetric about zero (a symmetric freeplay's LCO would be: max β = −min β to
/// round-off), and the airspeed sweep runs through the loaded model.
#[test]
fn a1_preload_has_an_lco_biased_off_zero() {
    let r = run_example("a1-preload");
    let sim = result(&r, 0);
    assert_eq!(sim["classification"], "lco", "{sim}");
    let beta = &sim["dofs"][0];
    assert_eq!(beta["name"], "beta");
    let (max, min) = (
        beta["max_deg"].as_f64().unwrap(),
        beta["min_deg"].as_f64().unwrap(),
    );
    assert!(max > 0.0 && min < 0.0, "{beta}");
    assert!((max + min).abs() > 0.05, "max {max} min {min}");
    assert_eq!(r["analyses"][1]["status"], "ok", "{}", r["analyses"][1]);
}

/// Issue 28 item 2: the two sweep protocols on the Lee–Price–Wong section below its in-gap
/// flutter speed, as docs/theory/time-integration.md tabulates them: the increasing
/// continuation decays at every speed, the decreasing one follows the LCO down to 22 m/s, and
/// the start from the gap edge finds it from 23 m/s.
#[test]
fn lpw_wind_tunnel_shows_what_each_sweep_protocol_finds() {
    let r = run_example("lpw-wind-tunnel");
    let in_gap = result(&r, 0)["flutter_speed_m_s"].as_f64().unwrap();
    assert!(in_gap > 26.0, "{in_gap}");
    let classes = |a: usize, branch: &str| -> Vec<(f64, String)> {
        result(&r, a)["branches"]
            .as_array()
            .unwrap()
            .iter()
            .find(|b| b["branch"] == branch)
            .unwrap()["points"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| {
                (
                    p["value"].as_f64().unwrap(),
                    p["classification"].as_str().unwrap().to_string(),
                )
            })
            .collect()
    };
    let lco_from = |pts: &[(f64, String)]| -> Vec<f64> {
        pts.iter().filter(|p| p.1 == "lco").map(|p| p.0).collect()
    };
    let up = classes(1, "up");
    assert_eq!(up.len(), 7);
    assert!(up.iter().all(|p| p.1 == "decay"), "{up:?}");
    let mut down = lco_from(&classes(1, "down"));
    down.sort_by(f64::total_cmp);
    assert_eq!(down, [22.0, 23.0, 24.0, 25.0, 26.0]);
    let tunnel = classes(2, "initial-conditions");
    assert_eq!(lco_from(&tunnel), [23.0, 24.0, 25.0, 26.0]);
    assert!(tunnel[..3].iter().all(|p| p.1 == "decay"), "{tunnel:?}");
    // The first point of the decreasing sweep starts from the gap edge too: the same run.
    assert_eq!(
        result(&r, 1)["branches"][1]["points"][0],
        result(&r, 2)["branches"][0]["points"][6]
    );
}

/// Every example of `examples/` has a test above that runs it.
#[test]
fn every_example_is_run_by_a_test() {
    // a1-allowable-acceleration and lpw-trigger: scenario's tests allowable_acceleration and
    // trigger.
    let tested = [
        "a1-allowable-acceleration",
        "a1-allowable-friction",
        "a1-allowable",
        "a1-bifurcation",
        "a1-describing-function",
        "a1-envelope",
        "a1-flutter",
        "a1-hb3",
        "a1-iterative-elt",
        "a1-lco-continuation-df",
        "a1-lco-continuation",
        "a1-modal-inline",
        "a1-modal-npy",
        "a1-onset-map",
        "a1-preload",
        "a1-simulate",
        "a3-allowable-two-freeplays",
        "a3-poincare",
        "custom-parts",
        "custom-table1",
        "goland-aileron-freeplay",
        "goland-dlm",
        "goland-fe-modes",
        "goland-flutter",
        "goland-modes",
        "lpw-pitch-freeplay",
        "lpw-trigger",
        "lpw-wind-tunnel",
    ];
    let found: Vec<String> = examples()
        .iter()
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(found, tested, "add a test for each new example");
}

#[test]
fn every_example_passes_check_and_the_results_echo_a_loadable_scenario() {
    for p in examples() {
        let o = freeplay(&["check", p.to_str().unwrap()]);
        assert_eq!(o.code, 0, "{}: {}", p.display(), o.stderr);
        let text = std::fs::read_to_string(&p).unwrap();
        // A modal model's files are named relative to the scenario file.
        let s = scenario::load_at(&text, p.parent()).unwrap();
        // The scenario as echoed in the results (defaults filled in) is itself a scenario
        // file that loads to the same thing.
        let echoed = serde_json::to_string(&s).unwrap();
        let again = scenario::load(&echoed).unwrap_or_else(|e| panic!("{}: {e:?}", p.display()));
        assert_eq!(again, s);
    }
}

#[test]
fn presets_are_listed_as_text_and_json() {
    let o = freeplay(&["presets", "--json"]);
    assert_eq!(o.code, 0);
    let v: Value = serde_json::from_str(&o.stdout).unwrap();
    let names: Vec<&str> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["A1", "A2", "A3"]);
    assert_eq!(v[2]["n_dof"], 4);
    assert_eq!(
        v[0]["parameters"]["b"].as_f64(),
        Some(Preset::A1.params().b)
    );
    let o = freeplay(&["presets"]);
    assert!(o.stdout.contains("A2") && o.stdout.contains("k_alpha"));
}

fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let p = e.unwrap().path();
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read(&p).unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

#[test]
fn output_directory_is_replaced_whole_and_kept_on_failure() {
    let dir = tmp("atomic");
    let out = dir.join("out");
    let flutter = examples_dir().join("a1-flutter.json");
    run_ok(&flutter, &out, &[]);
    // (A file added by hand would make the directory foreign and the run refused — see
    // cli_output.rs; the older run's own files are the stale ones here.)
    let before = snapshot(&out);
    // Bad input: exit 2, the previous results untouched.
    let bad = scenario_file(
        &dir,
        "bad.json",
        r#"{"version": 1, "airfoil": {"preset": "A1"}, "analyses": [{"kind": "flutter", "v_min_m_s": -1}]}"#,
    );
    let o = freeplay(&["run", bad.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.code, 2);
    assert_eq!(snapshot(&out), before);
    // A run replaces the directory as a whole: the older run's flutter files are gone, nothing
    // half-written is left next to it.
    let sim = examples_dir().join("a1-simulate.json");
    run_ok(&sim, &out, &[]);
    let after = snapshot(&out);
    assert!(after.iter().all(|(n, _)| !n.starts_with("flutter")));
    assert!(before.iter().any(|(n, _)| n.starts_with("flutter")));
    assert!(after.iter().any(|(n, _)| n == "simulate.history.csv"));
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        // The lock file stays next to the directory by design (docs/scenario-reference.md).
        .filter(|n| n.starts_with('.') && !n.ends_with(".freeplay.lock"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    // An I/O failure (the target is a file) exits 1 and leaves the file alone.
    let file = dir.join("plain-file");
    std::fs::write(&file, "keep me").unwrap();
    let o = freeplay(&[
        "run",
        flutter.to_str().unwrap(),
        "--out",
        file.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(o.code, 1, "{}", o.stderr);
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "keep me");
    // A missing scenario file is an I/O error too.
    let o = freeplay(&["run", dir.join("missing.json").to_str().unwrap()]);
    assert_eq!(o.code, 1);
}

#[test]
fn default_output_directory_is_named_after_the_scenario() {
    let dir = tmp("default-out");
    let src = std::fs::read_to_string(examples_dir().join("a1-flutter.json")).unwrap();
    scenario_file(&dir, "my-wing.json", &src);
    let o = freeplay_in(&dir, &["run", "my-wing.json", "--quiet"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(dir.join("freeplay-out/my-wing/results.json").is_file());
}

#[test]
fn a_freeplay_dof_without_stiffness_is_rejected_before_the_run() {
    let dir = tmp("runtime");
    // k_beta = 0: the describing function of Eq. 16 cannot be formed on β (it scales k_beta),
    // which only the frequency-domain layer finds out; 70 m/s is far above A1's flutter speed.
    let f = scenario_file(
        &dir,
        "rt.json",
        r#"{"version": 1,
            "airfoil": {"table1": {"span": 0.5, "b": 0.15, "a": -0.4, "c": 0.6, "m": 7.5122,
                "i_alpha": 0.047741, "i_beta": 0.00036423, "s_alpha": 0.276426, "s_beta": 0.011187,
                "k_h": 2669.13, "k_alpha": 188.47, "k_beta": 0.0}},
            "nonlinearities": [{"kind": "freeplay", "dof": 2, "delta_deg": 0.5}],
            "analyses": [
                {"kind": "describing-function", "v_max_m_s": 30},
                {"kind": "simulate", "speed_m_s": 70, "t_end_s": 5}
            ]}"#,
    );
    let out = dir.join("out");
    let o = freeplay(&[
        "run",
        f.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--json",
        "--quiet",
    ]);
    // The build stage now finds it (issue 11: `check` catches what `run` fails): exit 2,
    // the stiffness named, nothing written.
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(
        o.stderr.contains("airfoil.table1.k_beta: value 0"),
        "{}",
        o.stderr
    );
    assert!(!out.exists());
}
