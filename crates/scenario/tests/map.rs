//! The `map` analysis (issue 15): validation of its fields with JSON paths and allowed
//! ranges, every case equal to a standalone run of the same case scenario, parallel equal to
//! serial bit for bit, resume from a case store without recomputing finished cases, and the
//! shard plan plus a library-level merge equal to a single run.

use scenario::analysis::AnalysisSpec;
use scenario::run::map::{case_name, case_scenario, CaseRecord, CaseRecords};
use scenario::run::RunOptions;
use scenario::{output, NoProgress};
use serde_json::{json, Value};

/// A small map: A1, beta freeplay × beta friction (2 × 2), a 3-speed airspeed sweep each.
fn small(extra_axis: Option<Value>) -> Value {
    let mut axes = vec![
        json!({"parameter": "freeplay-size", "nonlinearity": 0, "values": [0.5, 1.0]}),
        json!({"parameter": "friction-torque", "nonlinearity": 1, "from": 0.0, "to": 0.003, "n_points": 2}),
    ];
    axes.extend(extra_axis);
    json!({
        "version": 1,
        "name": "small map",
        "airfoil": {"preset": "A1"},
        "nonlinearities": [
            {"kind": "freeplay", "dof": 2, "delta_deg": 0.5},
            {"kind": "friction", "dof": 2, "torque_nm_per_m": 0.0}
        ],
        "analyses": [{
            "kind": "map", "name": "m",
            "axes": axes,
            "inner": {"kind": "bifurcation", "parameter": "airspeed", "from": 24.0, "to": 32.0,
                      "n_points": 3, "t_max_s": 30.0},
            "speed_limit_m_s": 30.0,
            "case_files": true
        }]
    })
}

fn problems(v: &Value) -> Vec<scenario::Problem> {
    scenario::load(&v.to_string()).expect_err("refused")
}

fn has(p: &[scenario::Problem], path: &str, words: &str) -> bool {
    p.iter()
        .any(|x| x.path == path && x.message.contains(words))
}

#[test]
fn bad_map_fields_are_named_with_their_path_and_range() {
    let mut v = small(None);
    v["analyses"][0]["axes"][0]["values"] = json!([0.5, -1.0]);
    v["analyses"][0]["axes"][1]["nonlinearity"] = json!(0);
    v["analyses"][0]["cases"] = json!([0, 4]);
    v["analyses"][0]["speed_limit_m_s"] = json!(2000.0);
    let p = problems(&v);
    assert!(
        has(
            &p,
            "analyses[0].axes[0].values[1]",
            "allowed 0 <= value <= 10000 deg"
        ),
        "{p:?}"
    );
    assert!(
        has(
            &p,
            "analyses[0].axes[1].nonlinearity",
            "not the index of a friction"
        ),
        "{p:?}"
    );
    assert!(
        has(&p, "analyses[0].cases[1]", "allowed 0 <= case < 4"),
        "{p:?}"
    );
    assert!(
        has(&p, "analyses[0].speed_limit_m_s", "0 <= V <= 1000"),
        "{p:?}"
    );

    let mut v = small(None);
    v["analyses"][0]["inner"]["parameter"] = json!("freeplay-size");
    v["analyses"][0]["inner"]["nonlinearity"] = json!(0);
    v["analyses"][0]["inner"]["speed_m_s"] = json!(20.0);
    let p = problems(&v);
    assert!(has(&p, "analyses[0].inner.parameter", "airspeed"), "{p:?}");

    let mut v = small(Some(
        json!({"parameter": "hinge-stiffness", "values": [1.0]}),
    ));
    v["analyses"][0]["inner"]["t_max_s"] = json!(-1.0);
    let p = problems(&v);
    assert!(has(&p, "analyses[0].axes[2].dof", "missing"), "{p:?}");
    assert!(
        has(&p, "analyses[0].inner.t_max_s", "out of range"),
        "{p:?}"
    );

    let mut v = small(Some(
        json!({"parameter": "freeplay-ratio", "nonlinearity": 0, "reference": 0, "values": [1.0]}),
    ));
    v["analyses"][0]["axes"][2]["reference"] = json!(0);
    let p = problems(&v);
    assert!(
        has(
            &p,
            "analyses[0].axes[2].reference",
            "varied freeplay itself"
        ),
        "{p:?}"
    );
    assert!(
        has(&p, "analyses[0].axes[2].parameter", "already varies"),
        "{p:?}"
    );

    let mut v = small(None);
    v["analyses"][0]["inner"] = json!({"kind": "flutter"});
    let p = problems(&v);
    assert!(
        has(
            &p,
            "analyses[0].inner.kind",
            "allowed bifurcation, simulate"
        ),
        "{p:?}"
    );

    let mut v = small(None);
    v["analyses"][0]["axes"][0]["parameter"] = json!("velocity");
    let p = problems(&v);
    assert!(
        has(&p, "analyses[0].axes[0].parameter", "air-density"),
        "{p:?}"
    );

    let mut v = small(None);
    v["analyses"][0]["axes"] = json!([]);
    assert!(has(&problems(&v), "analyses[0].axes", "allowed 1 to 8"));
}

fn run(v: &Value, options: &RunOptions) -> scenario::RunOutput {
    let (s, b) = scenario::check(&v.to_string()).unwrap();
    scenario::run::run_with(&s, &b, &NoProgress, options)
}

fn result(out: &scenario::RunOutput) -> Value {
    serde_json::from_str(&output::results_json(out)).unwrap()
}

#[test]
fn every_case_is_a_standalone_run_and_parallel_equals_serial() {
    let v = small(Some(json!({"parameter": "air-density", "values": [1.225]})));
    let pool = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
    };
    let serial = pool(1).install(|| run(&v, &RunOptions::default()));
    let parallel = pool(2).install(|| run(&v, &RunOptions::default()));
    assert_eq!(output::files(&serial), output::files(&parallel));
    let r = result(&serial);
    let m = &r["analyses"][0];
    assert_eq!(m["status"], "ok", "{m}");
    assert_eq!(m["result"]["n_cases"], 4);
    let (s, _) = scenario::check(&v.to_string()).unwrap();
    let AnalysisSpec::Map(spec) = &s.analyses[0].spec else {
        panic!("not a map")
    };
    let mut lcos = 0;
    for (i, entry) in m["result"]["cases"].as_array().unwrap().iter().enumerate() {
        assert_eq!(entry["case"], i);
        let values = spec.case_values(i);
        let cs = case_scenario(&s, &case_name("m", i, 4), spec, &values).unwrap();
        let b = scenario::build::build(&cs).unwrap();
        let alone = scenario::run::run(&cs, &b, &NoProgress);
        let alone = result(&alone);
        let mut e = entry.clone();
        let o = e.as_object_mut().unwrap();
        o.remove("case");
        assert_eq!(o.remove("values").unwrap(), json!(values));
        assert_eq!(Value::Object(o.clone()), alone["analyses"][0], "case {i}");
        // The case's files are the standalone run's files.
        for f in alone["analyses"][0]["files"].as_array().unwrap() {
            let f = f.as_str().unwrap();
            let standalone = scenario::run::run(&cs, &b, &NoProgress);
            let want = standalone.files.iter().find(|x| x.0 == f).unwrap();
            assert!(serial.files.contains(want), "case {i}: file {f}");
        }
        // The envelope row is read from the case's own points.
        let row = &m["result"]["envelope"][i];
        let points: Vec<&Value> = alone["analyses"][0]["result"]["branches"][0]["points"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|p| p["classification"] == "lco")
            .collect();
        lcos += points.len();
        let onset = points
            .iter()
            .map(|p| p["value"].as_f64().unwrap())
            .reduce(f64::min);
        // A time run's lowest LCO is named for what it is (issue 28), not an onset.
        assert_eq!(
            row["first_converged_lco_speed_m_s"].as_f64(),
            onset,
            "case {i}"
        );
        assert!(row["onset_speed_m_s"].is_null(), "case {i}");
        let best = points
            .iter()
            .filter(|p| p["value"].as_f64().unwrap() <= 30.0)
            .map(|p| p["harmonics_deg"][0].as_f64().unwrap())
            .reduce(f64::max);
        assert_eq!(row["max_amplitude_deg"].as_f64(), best, "case {i}");
        if let Some(b) = best {
            let delta = values[0];
            assert_eq!(row["amplitude_per_freeplay"].as_f64(), Some(b / delta));
        }
    }
    assert!(
        lcos > 0,
        "the small map finds no LCO: the envelope test tests nothing"
    );
    for f in [
        "m.envelope.csv",
        "m.onset-map.svg",
        "m.amplitude-map.svg",
        "m.onset-vs-axis0.svg",
        "m.onset-vs-axis1.svg",
    ] {
        assert!(serial.files.iter().any(|x| x.0 == f), "{f} missing");
    }
}

#[test]
fn a_resumed_run_reuses_stored_cases_and_recomputes_the_rest() {
    let v = small(None);
    let store = std::env::temp_dir().join(format!("map-store-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&store);
    let opts = RunOptions {
        case_store: Some(&store),
        supplied: None,
    };
    let first = run(&v, &opts);
    let plain = run(&v, &RunOptions::default());
    assert_eq!(output::files(&first), output::files(&plain));
    let dir = store.join("m");
    for i in 0..4 {
        assert!(dir.join(format!("case-{i}.json")).is_file(), "record {i}");
    }
    // Case 0's record is marked (a warning added, hash untouched) and case 3's is removed: a
    // resumed run must take case 0 as stored and compute case 3 again.
    let p0 = dir.join("case-0.json");
    let mut rec: Value = serde_json::from_str(&std::fs::read_to_string(&p0).unwrap()).unwrap();
    rec["entry"]["warnings"]
        .as_array_mut()
        .unwrap()
        .push(json!("MARK: read from the store"));
    std::fs::write(&p0, rec.to_string()).unwrap();
    std::fs::remove_file(dir.join("case-3.json")).unwrap();
    let resumed = result(&run(&v, &opts));
    let plain = result(&plain);
    let cases = |r: &Value| r["analyses"][0]["result"]["cases"].clone();
    assert!(cases(&resumed)[0]["warnings"]
        .as_array()
        .unwrap()
        .contains(&json!("MARK: read from the store")));
    assert_eq!(cases(&resumed)[3], cases(&plain)[3]);
    assert!(dir.join("case-3.json").is_file(), "case 3 stored again");
    // A record of another case scenario (stale hash) is not used.
    let mut stale = rec.clone();
    stale["hash"] = json!("0000000000000000");
    std::fs::write(&p0, stale.to_string()).unwrap();
    let again_out = run(&v, &opts);
    let again = result(&again_out);
    assert_eq!(cases(&again)[0], cases(&plain)[0]);
    // Cases 1–3 came from the store, case 0 was recomputed: every file is the plain run's.
    assert_eq!(
        output::files(&again_out),
        output::files(&run(&v, &RunOptions::default()))
    );
    let _ = std::fs::remove_dir_all(&store);
}

#[test]
fn shards_merged_through_the_library_equal_one_run() {
    let v = small(None);
    let (s, _) = scenario::check(&v.to_string()).unwrap();
    let single = run(&v, &RunOptions::default());
    for n in [1, 3] {
        let plans = scenario::shard::plan(&s, n).unwrap();
        assert_eq!(plans.len(), n);
        let mut records = CaseRecords::new();
        let mut seen = Vec::new();
        for p in &plans {
            // Each shard is a valid scenario of its own.
            let text = serde_json::to_string(&p.scenario).unwrap();
            let (ss, b) = scenario::check(&text).unwrap();
            let out = scenario::run::run(&ss, &b, &NoProgress);
            let r = result(&out);
            for e in r["analyses"][0]["result"]["cases"].as_array().unwrap() {
                let ci = e["case"].as_u64().unwrap() as usize;
                seen.push(ci);
                let files = e["files"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|f| {
                        let f = f.as_str().unwrap();
                        out.files.iter().find(|x| x.0 == f).unwrap().clone()
                    })
                    .collect();
                assert!(records.insert(
                    "m",
                    ci,
                    CaseRecord {
                        entry: e.clone(),
                        files
                    }
                ));
            }
        }
        seen.sort_unstable();
        assert_eq!(seen, vec![0, 1, 2, 3]);
        let (s, b) = scenario::check(&v.to_string()).unwrap();
        let merged = scenario::run::run_with(
            &s,
            &b,
            &NoProgress,
            &RunOptions {
                case_store: None,
                supplied: Some(&records),
            },
        );
        assert_eq!(output::files(&merged), output::files(&single), "{n} shards");
    }
    // More shards than cases: the library names its own parameter (the program maps it to
    // `--shards`, crates/freeplay/tests/cli_shard.rs).
    match scenario::shard::plan(&s, 5) {
        Err(e @ scenario::shard::ShardError::OutOfRange { .. }) => assert_eq!(
            e.to_string(),
            "n_shards: value 5 is out of range: allowed 1 <= n_shards <= 4 (the cases of the scenario's maps)"
        ),
        other => panic!("more shards than cases: {other:?}"),
    }
}

/// Every case entry of a map run equals the standalone run of its case scenario.
fn cases_are_standalone(v: &Value) -> Value {
    let out = run(v, &RunOptions::default());
    let r = result(&out);
    let (s, _) = scenario::check(&v.to_string()).unwrap();
    let AnalysisSpec::Map(spec) = &s.analyses[0].spec else {
        panic!("not a map")
    };
    let m = &r["analyses"][0];
    assert_eq!(m["status"], "ok", "{m}");
    let n = spec.n_cases();
    for (i, entry) in m["result"]["cases"].as_array().unwrap().iter().enumerate() {
        let cs = case_scenario(&s, &case_name("m", i, n), spec, &spec.case_values(i)).unwrap();
        let b = scenario::build::build(&cs).unwrap();
        let alone = result(&scenario::run::run(&cs, &b, &NoProgress));
        let mut e = entry.clone();
        let o = e.as_object_mut().unwrap();
        o.remove("case");
        o.remove("values");
        // Without case_files a case keeps no files; everything else is the standalone run's.
        let mut alone = alone["analyses"][0].clone();
        assert_eq!(o.remove("files"), Some(json!([])));
        alone.as_object_mut().unwrap().remove("files");
        assert_eq!(Value::Object(o.clone()), alone, "case {i}");
    }
    m["result"].clone()
}

#[test]
fn describing_function_and_simulate_maps_are_standalone_cases_with_their_envelope() {
    let df = json!({
        "version": 1, "airfoil": {"preset": "A1"},
        "nonlinearities": [{"kind": "freeplay", "dof": 2, "delta_deg": 0.5}],
        "analyses": [{"kind": "map", "name": "m",
            "axes": [{"parameter": "freeplay-size", "nonlinearity": 0, "values": [0.5, 2.0]}],
            "inner": {"kind": "describing-function", "v_min_m_s": 5.0, "v_max_m_s": 45.0,
                      "speed_step_m_s": 1.0, "p_count": 20}}]
    });
    let r = cases_are_standalone(&df);
    // The lowest observable branch point is the onset; U1/δ of the DF does not depend on δ.
    for (i, e) in r["envelope"].as_array().unwrap().iter().enumerate() {
        let pts: Vec<&Value> = r["cases"][i]["result"]["branches"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|b| b["points"].as_array().unwrap())
            .filter(|p| p["observable"] == true && p["amplitude_deg"].is_number())
            .collect();
        assert!(
            !pts.is_empty(),
            "no observable DF branch: the test tests nothing"
        );
        let onset = pts
            .iter()
            .map(|p| p["speed_m_s"].as_f64().unwrap())
            .reduce(f64::min);
        assert_eq!(e["onset_speed_m_s"].as_f64(), onset);
    }
    let per = |i: usize| r["envelope"][i]["amplitude_per_freeplay"].as_f64().unwrap();
    assert!(
        (per(0) - per(1)).abs() <= 1e-12 * per(0),
        "{} {}",
        per(0),
        per(1)
    );

    let sim = json!({
        "version": 1, "airfoil": {"preset": "A1"},
        "nonlinearities": [{"kind": "freeplay", "dof": 2, "delta_deg": 0.5}],
        "analyses": [{"kind": "map", "name": "m",
            "axes": [
                {"parameter": "air-density", "values": [1.0, 1.225]},
                {"parameter": "structural-damping", "dof": 2, "values": [0.0]}
            ],
            "inner": {"kind": "simulate", "speed_m_s": 30.0, "t_end_s": 20.0}}]
    });
    let r = cases_are_standalone(&sim);
    for (i, e) in r["envelope"].as_array().unwrap().iter().enumerate() {
        let c = &r["cases"][i]["result"];
        if c["classification"] == "lco" {
            assert_eq!(e["first_converged_lco_speed_m_s"], json!(30.0));
            assert_eq!(e["max_amplitude_deg"], c["harmonics_deg"][0]);
        } else {
            assert!(e["first_converged_lco_speed_m_s"].is_null());
        }
        assert!(e["onset_speed_m_s"].is_null());
    }
    // The density reaches the case's model: the two cases differ.
    assert_ne!(r["cases"][0]["result"], r["cases"][1]["result"]);
}
