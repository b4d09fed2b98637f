//! Bad scenario files: each class of problem exits with code 2 and one message per problem
//! naming its JSON path, the value and what is allowed — from the program (`check` and
//! `run`) and from the library's `scenario::check`.

use crate::common::{freeplay, run_ok, scenario_file, tmp};
use serde_json::json;

/// A valid base scenario with every analysis kind and both nonlinearities, as a JSON value
/// to break field by field.
fn base() -> serde_json::Value {
    serde_json::json!({
        "version": 1,
        "airfoil": {"preset": "A1"},
        "nonlinearities": [
            {"kind": "freeplay", "dof": 2, "delta_left_deg": 0.5, "delta_right_deg": 0.5},
            {"kind": "friction", "dof": 2, "torque_nm_per_m": 0.001}
        ],
        "analyses": [
            {"kind": "flutter", "v_min_m_s": 0.1, "v_max_m_s": 60.0},
            {"kind": "simulate", "speed_m_s": 30.0, "t_end_s": 5.0,
             "initial_conditions": [{"dof": 2, "displacement_deg": 1.0}],
             "integration": {"dt_s": 0.001}},
            {"kind": "describing-function", "v_max_m_s": 40.0}
        ]
    })
}

/// The problem lines `freeplay` printed on stderr (each indented under the header).
fn problem_lines(stderr: &str) -> Vec<String> {
    stderr
        .lines()
        .filter(|l| l.starts_with("  "))
        .map(|l| l.trim().to_string())
        .collect()
}

/// Asserts that `text` is rejected with exactly the problems at `paths` (in order) by the
/// library, `freeplay check` and `freeplay run`, each with exit code 2; returns the messages.
fn rejected(name: &str, text: &str, paths: &[&str]) -> Vec<String> {
    let lib = match scenario::check(text) {
        Ok(_) => panic!("{name}: accepted by the library"),
        Err(p) => p,
    };
    let lib_paths: Vec<&str> = lib.iter().map(|p| p.path.as_str()).collect();
    assert_eq!(lib_paths, paths, "{name}: {lib:?}");
    let dir = tmp(&format!("err-{name}"));
    let f = scenario_file(&dir, "s.json", text);
    for cmd in ["check", "run"] {
        let out = dir.join("out");
        let o = freeplay(
            &[cmd, f.to_str().unwrap(), "--out", out.to_str().unwrap()]
                [..if cmd == "check" { 2 } else { 4 }],
        );
        assert_eq!(o.code, 2, "{name} {cmd}: {}", o.stderr);
        assert!(o.stdout.is_empty(), "{name} {cmd}: stdout {}", o.stdout);
        let lines = problem_lines(&o.stderr);
        assert_eq!(lines.len(), paths.len(), "{name} {cmd}: {}", o.stderr);
        for (l, p) in lines.iter().zip(paths) {
            assert!(
                l.starts_with(&format!("{p}: ")),
                "{name} {cmd}: {l} does not name {p}"
            );
        }
        assert!(!out.exists(), "{name}: bad input wrote an output directory");
    }
    lib.iter().map(|p| p.to_string()).collect()
}

fn with(edit: impl FnOnce(&mut serde_json::Value)) -> String {
    let mut v = base();
    edit(&mut v);
    v.to_string()
}

#[test]
fn the_base_scenario_is_valid() {
    scenario::check(&base().to_string()).unwrap();
}

#[test]
fn unknown_fields_are_named_at_every_level() {
    rejected(
        "unknown-top",
        &with(|v| v["airfoyl"] = 1.into()),
        &["airfoyl"],
    );
    let m = rejected(
        "unknown-analysis",
        &with(|v| v["analyses"][0]["v_maxx_m_s"] = 3.into()),
        &["analyses[0].v_maxx_m_s"],
    );
    assert!(
        m[0].contains("expected one of") && m[0].contains("v_max_m_s"),
        "{m:?}"
    );
    rejected(
        "unknown-nested",
        &with(|v| v["analyses"][1]["integration"]["step"] = 3.into()),
        &["analyses[1].integration.step"],
    );
    rejected(
        "unknown-kind",
        &with(|v| v["analyses"][2]["kind"] = "df".into()),
        &["analyses[2].kind"],
    );
}

#[test]
fn wrong_types_are_named() {
    let m = rejected(
        "type-number",
        &with(|v| v["nonlinearities"][0]["delta_left_deg"] = "big".into()),
        &["nonlinearities[0].delta_left_deg"],
    );
    assert!(m[0].contains("invalid type"), "{m:?}");
    rejected(
        "type-dof",
        &with(|v| v["nonlinearities"][1]["dof"] = 1.5.into()),
        &["nonlinearities[1].dof"],
    );
    rejected(
        "type-list",
        &with(|v| v["analyses"][1]["initial_conditions"] = "beta".into()),
        &["analyses[1].initial_conditions"],
    );
    rejected(
        "type-enum",
        &with(|v| v["analyses"][1]["integration"]["method"] = "rk9".into()),
        &["analyses[1].integration.method"],
    );
    // Problems in different sections are all reported.
    rejected(
        "type-two",
        &with(|v| {
            // (A DOF may be a name, "beta"; a list is neither an index nor a name.)
            v["nonlinearities"][0]["dof"] = serde_json::json!([2]);
            v["analyses"][0]["n_points"] = (-3).into();
        }),
        &["nonlinearities[0].dof", "analyses[0].n_points"],
    );
    // A DOF name on an airfoil whose names are unknown (an unknown preset): the preset's
    // problem, then the name; a name that is no DOF: one problem, not also a type error.
    let m = rejected(
        "name-unknown-preset",
        &with(|v| {
            v["airfoil"]["preset"] = "A9".into();
            v["nonlinearities"][0]["dof"] = "beta".into();
        }),
        &["airfoil.preset", "nonlinearities[0].dof"],
    );
    assert!(m[0].contains("A1, A2, A3"), "{m:?}");
    assert!(m[1].contains("\"beta\" cannot be resolved"), "{m:?}");
    let m = rejected(
        "name-not-a-dof",
        &with(|v| v["analyses"][1]["initial_conditions"][0]["dof"] = "gamma".into()),
        &["analyses[1].initial_conditions[0].dof"],
    );
    assert!(m[0].contains("one of h, alpha, beta"), "{m:?}");
}

#[test]
fn missing_required_fields_are_named() {
    rejected(
        "missing-top",
        &with(|v| {
            v.as_object_mut().unwrap().remove("airfoil");
        }),
        &["airfoil"],
    );
    rejected(
        "missing-version",
        &with(|v| {
            v.as_object_mut().unwrap().remove("version");
        }),
        &["version"],
    );
    rejected(
        "missing-speed",
        &with(|v| {
            v["analyses"][1]
                .as_object_mut()
                .unwrap()
                .remove("speed_m_s");
        }),
        &["analyses[1].speed_m_s"],
    );
    rejected(
        "missing-table1",
        &with(
            |v| v["airfoil"] = serde_json::json!({"table1": {"span": 0.5, "b": 0.15, "a": -0.4, "c": 0.6, "m": 7.5, "i_alpha": 0.05, "i_beta": 0.0004, "s_alpha": 0.28, "s_beta": 0.011, "k_h": 2669.0, "k_alpha": 188.0}}),
        ),
        &["airfoil.table1.k_beta"],
    );
    rejected(
        "missing-gap",
        &with(|v| {
            v["nonlinearities"][0]
                .as_object_mut()
                .unwrap()
                .remove("delta_right_deg");
        }),
        &["nonlinearities[0].delta_right_deg"],
    );
}

#[test]
fn wrong_version_is_rejected() {
    let m = rejected("version", &with(|v| v["version"] = 2.into()), &["version"]);
    assert!(m[0].contains("allowed 1"), "{m:?}");
}

#[test]
fn out_of_range_values_from_the_lower_crates_are_mapped_to_json_paths() {
    // aeromodel::SectionParams::validate: the mass matrix of Eq. 25 is not positive definite.
    let m = rejected(
        "mass-matrix",
        &with(
            |v| v["airfoil"] = serde_json::json!({"table1": {"span": 0.5, "b": 0.15, "a": -0.4, "c": 0.6, "m": 7.5, "i_alpha": 0.04, "i_beta": 0.0003, "s_alpha": 5.0, "s_beta": 0.01, "k_h": 2000.0, "k_alpha": 180.0, "k_beta": 3.0}}),
        ),
        &["airfoil.table1"],
    );
    assert!(m[0].contains("positive definite"), "{m:?}");
    // aeromodel::PartMasses::inertia → SectionParams with the tab hinge ahead of the CS hinge.
    rejected(
        "parts-frequencies",
        &with(
            |v| v["airfoil"] = serde_json::json!({"parts": {"span": 0.5, "b": 0.15, "a": -0.4, "c": 0.6, "masses": {"m_w": 7.0, "g_w": 0.25, "i_w": 0.02, "m_cs": 0.5, "g_cs": 0.12, "i_cs": 0.0002}, "frequencies_hz": [3.0, 10.0]}}),
        ),
        &["airfoil.parts.frequencies_hz"],
    );
    rejected(
        "rho",
        &with(|v| v["aerodynamics"] = serde_json::json!({"rho_kg_m3": 0.0})),
        &["aerodynamics.rho_kg_m3"],
    );
    rejected(
        "lags",
        &with(|v| v["aerodynamics"] = serde_json::json!({"lags": [0.2, 0.2]})),
        &["aerodynamics.lags[1]"],
    );
    rejected(
        "semichord",
        &with(|v| v["airfoil"] = serde_json::json!({"preset": "A7"})),
        &["airfoil.preset"],
    );
}

#[test]
fn negative_freeplay_is_rejected() {
    let m = rejected(
        "freeplay",
        &with(|v| v["nonlinearities"][0]["delta_left_deg"] = (-0.5).into()),
        &["nonlinearities[0].delta_left_deg"],
    );
    assert!(m[0].contains("-0.5") && m[0].contains("allowed"), "{m:?}");
}

#[test]
fn negative_friction_is_rejected() {
    let m = rejected(
        "friction",
        &with(|v| v["nonlinearities"][1]["torque_nm_per_m"] = (-1e-3).into()),
        &["nonlinearities[1].torque_nm_per_m"],
    );
    assert!(m[0].contains("-0.001") && m[0].contains(">= 0"), "{m:?}");
}

#[test]
fn non_positive_time_step_is_rejected() {
    rejected(
        "dt-zero",
        &with(|v| v["analyses"][1]["integration"]["dt_s"] = 0.0.into()),
        &["analyses[1].integration.dt_s"],
    );
    rejected(
        "dt-negative",
        &with(|v| v["analyses"][1]["integration"]["dt_s"] = (-1e-3).into()),
        &["analyses[1].integration.dt_s"],
    );
}

#[test]
fn non_positive_end_time_is_rejected() {
    rejected(
        "t-end",
        &with(|v| v["analyses"][1]["t_end_s"] = 0.0.into()),
        &["analyses[1].t_end_s"],
    );
    rejected(
        "t-end-neg",
        &with(|v| v["analyses"][1]["t_end_s"] = (-5.0).into()),
        &["analyses[1].t_end_s"],
    );
}

#[test]
fn empty_or_negative_speed_ranges_are_rejected() {
    let m = rejected(
        "range-empty",
        &with(|v| {
            v["analyses"][0]["v_min_m_s"] = 50.0.into();
            v["analyses"][0]["v_max_m_s"] = 20.0.into();
        }),
        &["analyses[0].v_max_m_s"],
    );
    assert!(m[0].contains("empty"), "{m:?}");
    rejected(
        "range-negative",
        &with(|v| v["analyses"][0]["v_min_m_s"] = (-1.0).into()),
        &["analyses[0].v_min_m_s"],
    );
    rejected(
        "speed-negative",
        &with(|v| v["analyses"][1]["speed_m_s"] = (-3.0).into()),
        &["analyses[1].speed_m_s"],
    );
    rejected(
        "df-range",
        &with(|v| v["analyses"][2]["v_max_m_s"] = 0.2.into()),
        &["analyses[2].v_max_m_s"],
    );
}

#[test]
fn initial_conditions_and_nonlinearities_on_missing_dofs_are_rejected() {
    let m = rejected(
        "ic-dof",
        &with(|v| v["analyses"][1]["initial_conditions"][0]["dof"] = 3.into()),
        &["analyses[1].initial_conditions[0].dof"],
    );
    assert!(m[0].contains("3-DOF"), "{m:?}");
    rejected(
        "nl-dof",
        &with(|v| v["nonlinearities"][1]["dof"] = 3.into()),
        &["nonlinearities[1].dof"],
    );
    // A 4-DOF airfoil has the tab DOF.
    let ok = with(|v| {
        v["airfoil"]["preset"] = "A3".into();
        v["nonlinearities"][1]["dof"] = 3.into();
    });
    scenario::check(&ok).unwrap();
}

#[test]
fn non_finite_and_unrepresentable_numbers_are_rejected() {
    let b = base().to_string();
    for (name, lit) in [
        ("nan", "NaN"),
        ("inf", "Infinity"),
        ("minus-inf", "-Infinity"),
        ("huge", "1e999"),
    ] {
        let text = b.replace("\"v_max_m_s\":60.0", &format!("\"v_max_m_s\":{lit}"));
        assert_ne!(text, b);
        let m = rejected(name, &text, &["analyses[0].v_max_m_s"]);
        assert!(m[0].contains("NaN or Infinity"), "{m:?}");
    }
}

#[test]
fn truncated_and_empty_files_are_rejected() {
    let b = base().to_string();
    let text = &b[..b.len() / 2];
    let p = scenario::check(text).unwrap_err();
    assert_eq!(p.len(), 1);
    assert!(p[0].message.contains("line 1"), "{p:?}");
    let dir = tmp("err-trunc");
    let f = scenario_file(&dir, "s.json", text);
    let o = freeplay(&["check", f.to_str().unwrap()]);
    assert_eq!(o.code, 2);
    assert_eq!(problem_lines(&o.stderr).len(), 1);
    rejected("empty", "", &["$"]);
}

#[test]
fn every_problem_gets_its_own_message() {
    let m = rejected(
        "many",
        &with(|v| {
            v["version"] = 3.into();
            v["nonlinearities"][0]["delta_left_deg"] = (-1.0).into();
            v["nonlinearities"][1]["torque_nm_per_m"] = (-1.0).into();
            v["analyses"][0]["v_min_m_s"] = (-1.0).into();
            v["analyses"][1]["t_end_s"] = 0.0.into();
            v["analyses"][1]["integration"]["dt_s"] = 0.0.into();
            v["analyses"][1]["initial_conditions"][0]["dof"] = 9.into();
        }),
        &[
            "version",
            "nonlinearities[0].delta_left_deg",
            "nonlinearities[1].torque_nm_per_m",
            "analyses[0].v_min_m_s",
            "analyses[1].t_end_s",
            "analyses[1].integration.dt_s",
            "analyses[1].initial_conditions[0].dof",
        ],
    );
    assert_eq!(m.len(), 7);
}

#[test]
fn check_json_lists_the_problems_on_stdout() {
    let dir = tmp("err-check-json");
    let f = scenario_file(
        &dir,
        "s.json",
        &with(|v| v["analyses"][1]["t_end_s"] = 0.0.into()),
    );
    let o = freeplay(&["check", f.to_str().unwrap(), "--json"]);
    assert_eq!(o.code, 2);
    let v: serde_json::Value = serde_json::from_str(&o.stdout).unwrap();
    assert_eq!(v["ok"], false);
    assert_eq!(v["problems"][0]["path"], "analyses[1].t_end_s");
    let g = scenario_file(&dir, "g.json", &base().to_string());
    let o = freeplay(&["check", g.to_str().unwrap(), "--json"]);
    assert_eq!(o.code, 0);
    let v: serde_json::Value = serde_json::from_str(&o.stdout).unwrap();
    assert_eq!(v["ok"], true);
}

#[test]
fn a_top_level_array_is_not_a_scenario() {
    rejected("array", "[1, 2]", &["$"]);
}

#[test]
fn a_value_in_the_wrong_unit_is_one_problem() {
    let m = rejected(
        "unit",
        &with(|v| {
            v["analyses"][1]["initial_conditions"][0] =
                serde_json::json!({"dof": 2, "displacement_m": 0.01})
        }),
        &["analyses[1].initial_conditions[0].displacement_m"],
    );
    assert!(m[0].contains("deg"), "{m:?}");
    rejected(
        "unit-freeplay",
        &with(|v| {
            v["nonlinearities"][0] =
                serde_json::json!({"kind": "freeplay", "dof": 0, "delta_deg": 0.5})
        }),
        &["nonlinearities[0].delta_deg"],
    );
}

#[test]
fn the_quick_flutter_command_validates_like_a_scenario() {
    let o = freeplay(&["flutter", "--airfoil", "A1", "--v-min", "-1"]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert_eq!(
        problem_lines(&o.stderr),
        ["analyses[0].v_min_m_s: value -1 is out of range: allowed 0 <= v_min <= 1000 m/s"]
    );
    let o = freeplay(&["flutter", "--airfoil", "A9"]);
    assert_eq!(o.code, 2);
    assert!(
        problem_lines(&o.stderr)[0].starts_with("airfoil.preset: "),
        "{}",
        o.stderr
    );
}

#[test]
fn duplicate_fields_are_rejected_not_silently_overwritten() {
    let b = base().to_string();
    let text = b.replacen(
        "\"speed_m_s\":30.0",
        "\"speed_m_s\":30.0,\"speed_m_s\":10.0",
        1,
    );
    assert_ne!(text, b);
    let m = rejected("duplicate", &text, &["analyses[1].speed_m_s"]);
    assert!(m[0].contains("duplicate field"), "{m:?}");
    let text = b.replacen("\"version\":1", "\"version\":1,\"version\":1", 1);
    rejected("duplicate-top", &text, &["version"]);
}

#[test]
fn a_parse_error_in_one_analysis_does_not_hide_the_problems_elsewhere() {
    rejected(
        "partial",
        &with(|v| {
            v["analyses"][0]["v_max_m_s"] = "fast".into();
            v["nonlinearities"][1]["torque_nm_per_m"] = (-1.0).into();
            v["analyses"][2]["v_max_m_s"] = (-40.0).into();
        }),
        &[
            "analyses[0].v_max_m_s",
            "nonlinearities[1].torque_nm_per_m",
            "analyses[2].v_max_m_s",
        ],
    );
    // With every analysis broken, only their own problems are reported.
    rejected(
        "partial-none",
        &with(|v| {
            for i in 0..3 {
                v["analyses"][i]["speed_m_s"] = serde_json::json!([]);
            }
        }),
        &[
            "analyses[0].speed_m_s",
            "analyses[1].speed_m_s",
            "analyses[2].speed_m_s",
        ],
    );
}

#[test]
fn trailing_text_and_bad_versions_are_named_with_their_value() {
    let m = rejected("trailing", &format!("{} xyz", base()), &["$"]);
    assert!(m[0].contains("after the end of the JSON document"), "{m:?}");
    for (v, shown) in [(json!(1.5), "1.5"), (json!(-1), "-1"), (json!(1e3), "1000")] {
        let m = rejected("version", &with(|s| s["version"] = v.clone()), &["version"]);
        assert!(m[0].contains(&format!("value {shown} ")), "{m:?}");
    }
}

#[test]
fn a_byte_order_mark_is_accepted_by_check_and_run() {
    let dir = tmp("bom");
    let s = json!({"version": 1, "airfoil": {"preset": "A1"},
        "analyses": [{"kind": "flutter", "v_max_m_s": 5.0, "v_min_m_s": null}]});
    let f = scenario_file(&dir, "s.json", &format!("\u{feff}{s}"));
    let o = freeplay(&["check", f.to_str().unwrap()]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    run_ok(&f, &dir.join("out"), &[]);
}

#[test]
fn check_fails_where_run_would_on_the_freeplay_stiffness_and_tab_damping() {
    let table1 = |k_beta: f64, d_gamma: f64| {
        let mut p =
            serde_json::to_value(aeromodel::Preset::from_name("A1").unwrap().params()).unwrap();
        p["k_beta"] = json!(k_beta);
        p["damping"]["d_gamma"] = json!(d_gamma);
        p
    };
    let m = rejected(
        "k-beta-zero",
        &with(|s| s["airfoil"] = json!({"table1": table1(0.0, 0.0)})),
        &["airfoil.table1.k_beta"],
    );
    assert!(m[0].contains("analyses[2] (describing-function)"), "{m:?}");
    let m = rejected(
        "k-beta-huge",
        &with(|s| s["airfoil"] = json!({"table1": table1(1e308, 0.0)})),
        &["airfoil.table1.k_beta"],
    );
    assert!(
        m[0].contains("1e308") && !m[0].contains("0000000000"),
        "{m:?}"
    );
    rejected(
        "d-gamma-3dof",
        &with(|s| s["airfoil"] = json!({"table1": table1(100.0, 0.5)})),
        &["airfoil.table1.damping.d_gamma"],
    );
}

/// Issue 11 item 7: an explicit step past its stability limit is refused by `check` and by
/// `run` alike (exit 2, nothing written), not run and reported as a failed analysis.
#[test]
fn an_unstable_explicit_step_is_refused_before_running() {
    let m = rejected(
        "rk4-unstable",
        &with(|v| {
            v["analyses"][1]["integration"] = json!({"method": "rk4-henon", "dt_s": 0.01});
        }),
        &["analyses[1].integration.dt_s"],
    );
    assert!(
        m[0].contains("stability limit") && m[0].contains("V = 30 m/s"),
        "{m:?}"
    );
}

/// A valid `lco-continuation` (A1, δ = 0.5°, airspeed 20–40 m/s from a time run at 30 m/s)
/// edited by `edit`.
fn continuation(edit: impl FnOnce(&mut serde_json::Value)) -> String {
    let mut v = json!({
        "version": 1,
        "airfoil": {"preset": "A1"},
        "nonlinearities": [{"kind": "freeplay", "dof": 2, "delta_deg": 0.5}],
        "analyses": [{
            "kind": "lco-continuation", "parameter": "airspeed", "from": 20.0, "to": 40.0,
            "start": {"speed_m_s": 30.0, "t_settle_s": 60.0},
            "report_at": [25.0], "max_points": 20
        }]
    });
    edit(&mut v);
    v.to_string()
}

#[test]
fn lco_continuation_problems_are_named_with_their_paths() {
    scenario::check(&continuation(|_| {})).unwrap();
    let cases: Vec<(&str, String, &[&str])> = vec![
        (
            "cont-unknown-field",
            continuation(|v| v["analyses"][0]["start"]["speed_ms"] = 30.into()),
            &["analyses[0].start.speed_ms"],
        ),
        (
            "cont-empty-range",
            continuation(|v| v["analyses"][0]["to"] = 20.0.into()),
            // The empty range is the one problem (nothing is "outside" it).
            &["analyses[0].to"],
        ),
        (
            "cont-start-outside",
            continuation(|v| v["analyses"][0]["start"]["speed_m_s"] = 45.0.into()),
            &["analyses[0].start.speed_m_s"],
        ),
        (
            "cont-start-value-airspeed",
            continuation(|v| v["analyses"][0]["start"]["value"] = 30.0.into()),
            &["analyses[0].start.value"],
        ),
        (
            "cont-report-outside",
            continuation(|v| v["analyses"][0]["report_at"] = json!([25.0, 41.0])),
            &["analyses[0].report_at[1]"],
        ),
        (
            "cont-max-points",
            continuation(|v| v["analyses"][0]["max_points"] = 1.into()),
            &["analyses[0].max_points"],
        ),
        (
            "cont-missing-speed",
            continuation(|v| v["analyses"][0]["start"] = json!({"t_settle_s": 10.0})),
            &["analyses[0].start.speed_m_s"],
        ),
        (
            "cont-df-and-time-run",
            continuation(|v| {
                v["analyses"][0]["start"]["describing_function"] =
                    json!({"speed_m_s": 30.0, "branch": 0})
            }),
            &[
                "analyses[0].start.speed_m_s",
                "analyses[0].start.t_settle_s",
            ],
        ),
        (
            "cont-df-with-friction",
            continuation(|v| {
                v["nonlinearities"]
                    .as_array_mut()
                    .unwrap()
                    .push(json!({"kind": "friction", "dof": 2, "torque_nm_per_m": 0.01}));
                v["analyses"][0]["start"] = json!({"describing_function": {"speed_m_s": 30.0}});
            }),
            &["analyses[0].start.describing_function"],
        ),
        (
            "cont-df-segments",
            continuation(|v| {
                v["analyses"][0]["start"] = json!({"describing_function": {"speed_m_s": 30.0}});
                v["analyses"][0]["segments"] = 4.into();
            }),
            &["analyses[0].segments"],
        ),
        (
            "cont-freeplay-size-value",
            continuation(|v| {
                let a = &mut v["analyses"][0];
                a["parameter"] = "freeplay-size".into();
                a["nonlinearity"] = 0.into();
                a["from"] = 0.25.into();
                a["to"] = 1.0.into();
                a["report_at"] = json!([0.5]);
                a["start"]["value"] = 2.0.into();
            }),
            &["analyses[0].start.value"],
        ),
        (
            "cont-freeplay-size-without-index",
            continuation(|v| {
                let a = &mut v["analyses"][0];
                a["parameter"] = "freeplay-size".into();
                a["from"] = 0.25.into();
                a["to"] = 1.0.into();
                a["report_at"] = json!([0.5]);
            }),
            &["analyses[0].nonlinearity"],
        ),
    ];
    for (name, text, paths) in &cases {
        rejected(name, text, paths);
    }
}

#[test]
fn an_lco_continuation_whose_time_run_does_not_settle_names_t_settle_s() {
    let m = rejected(
        "cont-not-settled",
        &continuation(|v| v["analyses"][0]["start"]["t_settle_s"] = 0.5.into()),
        &["analyses[0].start.t_settle_s"],
    );
    assert!(
        m[0].contains("did not settle on an LCO")
            && m[0].contains("V = 30 m/s")
            && m[0].contains("value 0.5 s"),
        "{m:?}"
    );
}

/// Issue 13: a wing scenario (`"airfoil": {"wing": …}`) to break field by field: the Goland
/// wing with our aileron, 2 + 2 modes (the aileron is DOF 4), its freeplay and a flutter run.
fn wing(edit: impl FnOnce(&mut serde_json::Value)) -> String {
    let mut v = json!({
        "version": 1,
        "airfoil": {"wing": {"preset": "goland-aileron", "n_bending": 2, "n_torsion": 2}},
        "nonlinearities": [{"kind": "freeplay", "dof": 4, "delta_deg": 0.25}],
        "analyses": [{"kind": "flutter", "v_min_m_s": 20.0, "v_max_m_s": 200.0}]
    });
    edit(&mut v);
    v.to_string()
}

fn goland_segment() -> serde_json::Value {
    json!({"length": 6.096, "chord": 1.8288, "elastic_axis": 0.33, "centre_of_gravity": 0.43,
           "mass": 35.71, "i_alpha": 8.64, "ei": 9.77e6, "gj": 0.987e6})
}

fn aileron(y0: f64, y1: f64) -> serde_json::Value {
    json!({"y_start": y0, "y_end": y1, "hinge": 0.75, "i_beta": 0.348, "s_beta": 1.143,
           "k_beta": 18860.0})
}

#[test]
fn wing_problems_are_named_with_their_paths_and_ranges() {
    scenario::check(&wing(|_| {})).unwrap();
    // The aileron by name.
    scenario::check(&wing(|v| v["nonlinearities"][0]["dof"] = json!("aileron"))).unwrap();
    let m = rejected(
        "wing-gj",
        &wing(|v| {
            v["airfoil"]["wing"] = json!({"segments": [goland_segment()], "n_bending": 2, "n_torsion": 2,
                                          "ailerons": [aileron(3.6, 5.2)]});
            v["airfoil"]["wing"]["segments"][0]["gj"] = json!(-1.0);
        }),
        &["airfoil.wing.segments[0].gj"],
    );
    assert!(m[0].contains("gj > 0"), "{m:?}");
    let m = rejected(
        "wing-overlap",
        &wing(|v| {
            v["airfoil"]["wing"]["ailerons"] = json!([aileron(3.6, 4.5), aileron(4.4, 5.2)]);
        }),
        &["airfoil.wing.ailerons[1].y_start"],
    );
    assert!(m[0].contains("must not overlap"), "{m:?}");
    rejected(
        "wing-aileron-beyond-tip",
        &wing(|v| v["airfoil"]["wing"]["ailerons"] = json!([aileron(3.6, 7.0)])),
        &["airfoil.wing.ailerons[0].y_end"],
    );
    let m = rejected(
        "wing-preset",
        &wing(|v| v["airfoil"]["wing"]["preset"] = json!("boeing-747")),
        &["airfoil.wing.preset"],
    );
    assert!(m[0].contains("goland-aileron"), "{m:?}");
    rejected(
        "wing-preset-and-segments",
        &wing(|v| v["airfoil"]["wing"]["segments"] = json!([goland_segment()])),
        &["airfoil.wing.segments"],
    );
    rejected(
        "wing-no-counts",
        &wing(|v| {
            v["airfoil"]["wing"] = json!({"segments": [goland_segment()], "n_torsion": 2});
        }),
        &["airfoil.wing.n_bending"],
    );
    let m = rejected(
        "wing-zero-modes",
        &wing(|v| v["airfoil"]["wing"]["n_torsion"] = json!(0)),
        &["airfoil.wing.n_torsion"],
    );
    assert!(m[0].contains("1 <= n_torsion <= 60"), "{m:?}");
    rejected(
        "wing-too-many-modes",
        &wing(|v| v["airfoil"]["wing"]["n_bending"] = json!(1_000_000_000u64)),
        &["airfoil.wing.n_bending"],
    );
    let m = rejected(
        "wing-dof-name",
        &wing(|v| v["nonlinearities"][0]["dof"] = json!("aileron_2")),
        // The name, with the list of the wing's names, once (not again as a type error).
        &["nonlinearities[0].dof"],
    );
    assert!(m[0].contains("torsion_2"), "{m:?}");
    // An invalid wing has no DOF names to resolve: its own problem is reported, then the
    // name it leaves unresolved (before, only a type error at the name was).
    for (name, edit) in [
        ("wing-invalid-zero", json!(0)),
        ("wing-invalid-huge", json!(1_000_000_000_000u64)),
    ] {
        let m = rejected(
            name,
            &wing(|v| {
                v["airfoil"]["wing"]["n_bending"] = edit;
                v["nonlinearities"][0]["dof"] = json!("aileron");
                v["analyses"][0] = json!({"kind": "simulate", "speed_m_s": 100.0,
                    "initial_conditions": [{"dof": "torsion_1", "displacement_deg": 1.0}]});
            }),
            &[
                "airfoil.wing.n_bending",
                "nonlinearities[0].dof",
                "analyses[0].initial_conditions[0].dof",
            ],
        );
        assert!(m[0].contains("1 <= n_bending <= 60"), "{m:?}");
        assert!(
            m[1].contains("\"aileron\" cannot be resolved") && m[1].contains("index"),
            "{m:?}"
        );
    }
    rejected(
        "wing-dof-index",
        &wing(|v| v["nonlinearities"][0]["dof"] = json!(5)),
        &["nonlinearities[0].dof"],
    );
    rejected(
        "wing-damping",
        &wing(|v| v["structural_damping"] = json!({"d_h": 1.0})),
        &["structural_damping"],
    );
    rejected(
        "wing-minimum-state",
        &wing(|v| v["aerodynamics"] = json!({"rfa": "minimum-state"})),
        &["aerodynamics.rfa"],
    );
    rejected(
        "wing-df-zero-hinge",
        &wing(|v| {
            let mut a = aileron(3.6, 5.2);
            a["k_beta"] = json!(0.0);
            v["airfoil"]["wing"]["ailerons"] = json!([a]);
            v["analyses"] = json!([{"kind": "describing-function", "dof": 4, "v_max_m_s": 150.0}]);
        }),
        &["airfoil.wing.ailerons[0].k_beta"],
    );
    rejected(
        "wing-unknown-field",
        &wing(|v| v["airfoil"]["wing"]["spam"] = json!(1)),
        &["airfoil.wing.spam"],
    );
}

/// Issue 24 item 8: every subcommand that takes `--json` refuses bad input with the object
/// `check --json` prints, `{"ok": false, "problems": [{path, message}]}`, on stdout (and the
/// problem lines on stderr, exit 2), wherever the problem is found: here while building the
/// model (a modal table with fewer reduced frequencies than the fit has unknowns, a Table 1
/// mass matrix that is not positive definite), for a preset name `flutter` does not know, and
/// for a shard directory `merge` cannot merge.
#[test]
fn json_refusals_print_the_problems_object_on_stdout_for_every_subcommand() {
    let dir = tmp("err-json-everywhere");
    let section = aeromodel::TypicalSection::new(aeromodel::Preset::A1.params()).unwrap();
    let mut modal = scenario::modal::to_json(
        &aeromodel::ModalModel::from_section(&section, &aeromodel::AeroConfig::default()).unwrap(),
    );
    // 5 reduced frequencies: Roger's fit with the default 7 lags has 10 unknowns per entry.
    let k = modal["k"].as_array().unwrap()[..5].to_vec();
    modal["k"] = json!(k);
    for part in ["real", "imag"] {
        let a = modal["gaf"][part].as_array().unwrap()[..5].to_vec();
        modal["gaf"][part] = json!(a);
    }
    let few_k = with(|v| v["airfoil"] = json!({"modal": modal}));
    let bad_mass = with(
        |v| v["airfoil"] = json!({"table1": {"span": 0.5, "b": 0.15, "a": -0.4, "c": 0.6, "m": 7.5, "i_alpha": 0.04, "i_beta": 0.0003, "s_alpha": 5.0, "s_beta": 0.01, "k_h": 2000.0, "k_alpha": 180.0, "k_beta": 3.0}}),
    );
    for (name, text, path) in [
        ("few-k", &few_k, "airfoil.modal.k"),
        ("mass", &bad_mass, "airfoil.table1"),
    ] {
        // The library finds it while building (so `run` reaches it after loading).
        scenario::load(text).unwrap_or_else(|p| panic!("{name}: refused by load: {p:?}"));
        let f = scenario_file(&dir, &format!("{name}.json"), text);
        let out = dir.join(format!("{name}-out"));
        let mut objects = Vec::new();
        for args in [
            vec!["check", f.to_str().unwrap(), "--json"],
            vec![
                "run",
                f.to_str().unwrap(),
                "--json",
                "--out",
                out.to_str().unwrap(),
            ],
        ] {
            let o = freeplay(&args);
            assert_eq!(o.code, 2, "{name} {}: {}", args[0], o.stderr);
            let v: serde_json::Value = serde_json::from_str(&o.stdout)
                .unwrap_or_else(|e| panic!("{name} {}: stdout {:?}: {e}", args[0], o.stdout));
            assert_eq!(v["ok"], false, "{name} {}: {v}", args[0]);
            assert_eq!(v["problems"][0]["path"], path, "{name} {}: {v}", args[0]);
            assert_eq!(
                problem_lines(&o.stderr).len(),
                1,
                "{name} {}: {}",
                args[0],
                o.stderr
            );
            objects.push(v);
        }
        assert_eq!(objects[0], objects[1], "{name}: check and run differ");
        assert!(!out.exists(), "{name}: bad input wrote an output directory");
    }
    // `freeplay flutter` with a preset that does not exist.
    let o = freeplay(&["flutter", "--airfoil", "A7", "--json"]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    let v: serde_json::Value = serde_json::from_str(&o.stdout).unwrap();
    assert_eq!(v["ok"], false);
    assert_eq!(v["problems"][0]["path"], "airfoil.preset");
    // `freeplay merge` of a shard directory whose shards never ran.
    let map = json!({"version": 1, "airfoil": {"preset": "A1"},
        "nonlinearities": [{"kind": "freeplay", "dof": 2, "delta_deg": 0.5}],
        "analyses": [{"kind": "map", "name": "m",
            "axes": [{"parameter": "freeplay-size", "nonlinearity": 0, "values": [0.5, 1.0]}],
            "inner": {"kind": "simulate", "speed_m_s": 30.0, "t_end_s": 1.0,
                      "initial_conditions": [{"dof": 2, "displacement_deg": 1.0}]}}]});
    let m = scenario_file(&dir, "map.json", &map.to_string());
    let shards = dir.join("shards");
    let o = freeplay(&[
        "shard",
        m.to_str().unwrap(),
        "--shards",
        "2",
        "--out",
        shards.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let merged = dir.join("merged");
    let o = freeplay(&[
        "merge",
        shards.to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
        "--json",
        "--quiet",
    ]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    let v: serde_json::Value = serde_json::from_str(&o.stdout)
        .unwrap_or_else(|e| panic!("merge: stdout {:?}: {e}", o.stdout));
    assert_eq!(v["ok"], false);
    assert!(!v["problems"].as_array().unwrap().is_empty(), "merge: {v}");
    assert!(!merged.exists());
}
