//! The `lco-continuation` analysis against the library: the results of the A1 example are the
//! `orbits`/`studies::continuation` calls made by hand, bit for bit (branch points, Floquet
//! multipliers, extremes, `report_at` orbits, bifurcations), and the JSON Schema and the parser
//! agree on valid and invalid continuation inputs.

use aeromodel::{AeroConfig, Preset, TypicalSection};
use dynsys::{AeroelasticModel, Freeplay, Nonlinearities};
use orbits::{explore, solve_on_branch, ContinuationSettings, ShootingSettings};
use serde_json::{json, Value};
use studies::continuation::{orbit_extremes, start_from_time_run, AeroFamily};
use studies::sweep::{Case, Parameter};

fn example(name: &str) -> String {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name);
    std::fs::read_to_string(p).unwrap()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

#[test]
fn a1_results_are_the_library_calls_bit_for_bit() {
    let (s, b) = scenario::check(&example("a1-lco-continuation.json")).unwrap();
    let out = scenario::run::run(&s, &b, &scenario::NoProgress);
    let a = &out.results.analyses[0];
    assert!(a.error.is_none(), "{:?}", a.error);
    let r = &a.result.as_ref().unwrap().to_json();

    // The same study by hand: A1 (Table 2), δ = 0.5° on β, a time run at 30 m/s from β = 1°.
    let model = AeroelasticModel::from_section(
        &TypicalSection::new(Preset::A1.params()).unwrap(),
        &AeroConfig::default(),
    )
    .unwrap();
    let mut x0 = vec![0.0; model.n_states()];
    x0[model.displacement_index(2).unwrap()] = 1f64.to_radians();
    let fam = AeroFamily {
        case: Case {
            model,
            speed: 30.0,
            nonlinearities: Nonlinearities {
                freeplays: vec![Freeplay::symmetric(2, 0.5f64.to_radians())],
                ..Default::default()
            },
            observe: vec![2],
        },
        parameter: Parameter::Airspeed,
    };
    let start = start_from_time_run(&fam, 30.0, &x0, 60.0, 1e-3).unwrap();
    let ex = explore(
        &fam,
        &start,
        &ContinuationSettings::new(5.0, 50.0, 200).unwrap(),
    )
    .unwrap();

    let branches = r["branches"].as_array().unwrap();
    assert_eq!(branches.len(), ex.branches.len());
    for (jb, lb) in branches.iter().zip(&ex.branches) {
        assert_eq!(jb["id"], lb.id);
        let pts = jb["points"].as_array().unwrap();
        assert_eq!(pts.len(), lb.points.len());
        for (jp, lp) in pts.iter().zip(&lb.points) {
            assert_eq!(f(&jp["value"]), lp.value);
            assert_eq!(f(&jp["period_s"]), lp.orbit.period);
            assert_eq!(f(&jp["frequency_hz"]), lp.orbit.frequency());
            assert_eq!(jp["stable"], lp.orbit.is_stable());
            assert_eq!(jp["symmetric"], lp.symmetric);
            assert_eq!(jp["switchings_per_period"], lp.orbit.switchings());
            assert_eq!(f(&jp["max_abs_multiplier"]), lp.orbit.max_abs_multiplier());
            assert_eq!(
                f(&jp["trivial_multiplier_error"]),
                lp.orbit.trivial_multiplier_error()
            );
            let mu = jp["multipliers"].as_array().unwrap();
            assert_eq!(mu.len(), lp.orbit.multipliers.len());
            for (jm, lm) in mu.iter().zip(&lp.orbit.multipliers) {
                assert_eq!(f(&jm["re"]), lm.value.re);
                assert_eq!(f(&jm["im"]), lm.value.im);
                assert_eq!(jm["trivial"], lm.trivial);
            }
            let ext = orbit_extremes(&fam, lp.value, &lp.orbit).unwrap();
            assert_eq!(f(&jp["dofs"][0]["max_deg"]), ext[0].1.to_degrees());
            assert_eq!(f(&jp["dofs"][0]["min_deg"]), ext[0].0.to_degrees());
        }
    }
    let reported = r["reported"].as_array().unwrap();
    let mut i = 0;
    for v in [20.0, 30.0, 40.0] {
        for o in solve_on_branch(&fam, &ex.branches[0], v, &ShootingSettings::default()).unwrap() {
            let jp = &reported[i];
            i += 1;
            assert_eq!(f(&jp["value"]), v);
            assert_eq!(f(&jp["period_s"]), o.period);
            assert_eq!(f(&jp["max_abs_multiplier"]), o.max_abs_multiplier());
            let ext = orbit_extremes(&fam, v, &o).unwrap();
            assert_eq!(f(&jp["dofs"][0]["max_deg"]), ext[0].1.to_degrees());
        }
    }
    assert_eq!(i, reported.len());
    let bif = r["bifurcations"].as_array().unwrap();
    assert_eq!(bif.len(), ex.bifurcations.len());
    for (jb, lb) in bif.iter().zip(&ex.bifurcations) {
        assert_eq!(jb["kind"], lb.kind.name());
        assert_eq!(f(&jb["value"]), lb.value);
        assert_eq!(jb["branch"], lb.branch);
    }
    // The analysis' own library entry point gives the same exploration.
    let k = match &s.analyses[0].spec {
        scenario::analysis::AnalysisSpec::LcoContinuation(k) => k,
        _ => unreachable!(),
    };
    let (_, _, again) = scenario::run::exploration(&s, &b, k).unwrap();
    assert_eq!(again.branches[0].points.len(), ex.branches[0].points.len());
}

/// Continuation inputs the schema and the parser both accept, or both reject.
#[test]
fn schema_and_parser_agree_on_continuation_inputs() {
    let v = jsonschema::validator_for(&scenario::schema::schema()).unwrap();
    let base = json!({
        "version": 1, "airfoil": {"preset": "A1"},
        "nonlinearities": [{"kind": "freeplay", "dof": 2, "delta_deg": 0.5}],
        "analyses": [{"kind": "lco-continuation", "parameter": "airspeed", "from": 20, "to": 40,
                      "start": {"speed_m_s": 30}, "report_at": [25]}]
    });
    let edit = |e: &dyn Fn(&mut Value)| {
        let mut x = base.clone();
        e(&mut x["analyses"][0]);
        x
    };
    let valid = [
        base.clone(),
        edit(&|a| a["start"] = json!({"describing_function": {"speed_m_s": 30, "branch": 1}})),
        edit(&|a| a["start"]["t_settle_s"] = Value::Null),
        edit(&|a| a["segments"] = json!(4)),
        edit(&|a| a["max_points"] = json!(50)),
        edit(&|a| a["branch_switching"] = json!(false)),
        edit(&|a| a["observe"] = json!([2, 1])),
        edit(&|a| {
            a["parameter"] = json!("freeplay-size");
            a["nonlinearity"] = json!(0);
            a["from"] = json!(0.25);
            a["to"] = json!(1.0);
            a["report_at"] = json!([0.5]);
            a["start"]["value"] = json!(0.5);
        }),
    ];
    let invalid = [
        edit(&|a| a["start"]["speed_ms"] = json!(30)),
        edit(&|a| a["strat"] = json!({})),
        edit(&|a| {
            a.as_object_mut().unwrap().remove("start");
        }),
        edit(&|a| {
            a.as_object_mut().unwrap().remove("to");
        }),
        edit(&|a| a["max_points"] = json!(1)),
        edit(&|a| a["max_points"] = json!(2.5)),
        edit(&|a| a["max_branches"] = json!(0)),
        edit(&|a| a["segments"] = json!(0)),
        edit(&|a| a["start"]["t_settle_s"] = json!(-1)),
        edit(&|a| a["start"] = json!({"describing_function": {"branch": 1}})),
        edit(&|a| a["start"] = json!({"describing_function": {"speed_m_s": 30, "branch": -1}})),
        edit(&|a| a["report_at"] = json!(25)),
        edit(&|a| a["branch_switching"] = json!("yes")),
    ];
    for x in &valid {
        let errs: Vec<String> = v.iter_errors(x).map(|e| e.to_string()).collect();
        assert!(errs.is_empty(), "{x}: {errs:?}");
        scenario::load(&x.to_string()).unwrap_or_else(|p| panic!("{x}: {p:?}"));
    }
    for x in &invalid {
        assert!(!v.is_valid(x), "schema accepts {x}");
        assert!(
            scenario::load(&x.to_string()).is_err(),
            "parser accepts {x}"
        );
    }
}

/// A describing-function root index beyond the roots at that speed fails the analysis when it
/// runs (the roots are not computed by `check`), naming the field and the number of roots.
#[test]
fn a_missing_df_root_fails_the_analysis_with_its_field() {
    let text = json!({
        "version": 1, "airfoil": {"preset": "A1"},
        "nonlinearities": [{"kind": "freeplay", "dof": 2, "delta_deg": 0.5}],
        "analyses": [{"kind": "lco-continuation", "parameter": "airspeed", "from": 20, "to": 40,
                      "start": {"describing_function": {"speed_m_s": 30, "branch": 7}}}]
    })
    .to_string();
    let (s, b) = scenario::check(&text).unwrap();
    let out = scenario::run::run(&s, &b, &scenario::NoProgress);
    let e = out.results.analyses[0].error.as_ref().unwrap().to_string();
    assert!(
        e.contains("start.describing_function.branch") && e.contains("0..2"),
        "{e}"
    );
}
