//! Issue 11, "no wrong number without a warning": the iterative ELT never calls a stuck hinge
//! (ξ_eq ≥ 1) a stable LCO, the ELT warnings name only the nonlinearities that act and are not
//! modelled, and every analysis' work is estimated before it runs (scenario::cost).

use scenario::analysis::{estimate, estimate_analysis};
use scenario::cost::{Operation, WARN_SECONDS};
use scenario::{self, NoProgress};
use serde_json::{json, Value};

fn run(s: &Value) -> Value {
    let (s, b) = scenario::check(&s.to_string()).unwrap_or_else(|p| panic!("rejected {p:?}"));
    let out = scenario::run::run(&s, &b, &NoProgress);
    serde_json::from_str(&scenario::output::results_json(&out)).unwrap()
}

fn a1(nonlinearities: Value, analyses: Value) -> Value {
    json!({"version": 1, "name": "x", "airfoil": {"preset": "A1"},
           "nonlinearities": nonlinearities, "analyses": analyses})
}

fn warnings(r: &Value, i: usize) -> Vec<String> {
    r["analyses"][i]["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap().to_string())
        .collect()
}

/// The reported case: C = 1 N m/m on A1's β with δ = 0.5°. The iteration converges near
/// 47.6 m/s with ξ_eq from 4 to 39 (the hinge is stuck); the time domain at 47.6 m/s decays
/// (no LCO). None of those points may appear in a branch, let alone as a stable LCO.
#[test]
fn iterative_elt_never_calls_a_stuck_hinge_an_lco() {
    let r = run(&a1(
        json!([{"kind": "freeplay", "dof": 2, "delta_deg": 0.5},
               {"kind": "friction", "dof": 2, "torque_nm_per_m": 1.0}]),
        json!([{"kind": "iterative-elt", "v_min_m_s": 0.5, "v_max_m_s": 55.0,
                "speed_step_m_s": 1.5, "p_count": 30},
               {"kind": "simulate", "speed_m_s": 47.6, "t_end_s": 30.0,
                "initial_conditions": [{"dof": 2, "displacement_deg": 1.0}]}]),
    ));
    let res = &r["analyses"][0]["result"];
    let stuck = res["stuck_points"].as_array().unwrap();
    assert!(!stuck.is_empty());
    assert_eq!(res["n_stuck"].as_u64(), Some(stuck.len() as u64));
    assert!(stuck.iter().all(|p| p["xi_eq"].as_f64().unwrap() >= 1.0));
    assert!(stuck
        .iter()
        .any(|p| (p["speed_m_s"].as_f64().unwrap() - 47.6).abs() < 0.5));
    for b in res["branches"].as_array().unwrap() {
        for p in b["points"].as_array().unwrap() {
            assert!(p["xi_eq"].as_f64().unwrap() < 1.0, "{p}");
        }
    }
    let w = warnings(&r, 0);
    assert!(w.iter().any(|w| w.contains("stuck")), "{w:?}");
    assert_ne!(r["analyses"][1]["result"]["classification"], "lco");
    // The thesis' torque keeps its branches: nothing stuck.
    let r = run(&a1(
        json!([{"kind": "freeplay", "dof": 2, "delta_deg": 0.5},
               {"kind": "friction", "dof": 2, "torque_nm_per_m": 0.0025}]),
        json!([{"kind": "iterative-elt", "v_min_m_s": 0.5, "v_max_m_s": 55.0,
                "speed_step_m_s": 1.5, "p_count": 30}]),
    ));
    let res = &r["analyses"][0]["result"];
    assert_eq!(res["n_stuck"].as_u64(), Some(0));
    assert!(res["n_branches"].as_u64().unwrap() > 0);
    assert!(warnings(&r, 0).iter().all(|w| !w.contains("stuck")));
}

/// "The other nonlinearities are not modelled" only when one acts and is not modelled: a
/// friction of torque 0 is none, nor is a freeplay of zero gap; the friction on the freeplay's
/// DOF is modelled by the iterative ELT, and has its own note for the classic ELT and HB3.
#[test]
fn elt_warnings_name_only_unmodelled_nonlinearities_that_act() {
    let elt = |kind: &str| {
        json!({"kind": kind, "name": kind, "v_min_m_s": 5.0, "v_max_m_s": 40.0,
               "speed_step_m_s": 2.5, "p_count": 4})
    };
    let all = json!([elt("iterative-elt"), elt("describing-function"), elt("hb3")]);
    let not_modelled = |w: &[String]| w.iter().any(|w| w.contains("not modelled"));
    // Friction of torque 0 on the freeplay's DOF, a zero-gap freeplay on alpha.
    let r = run(&a1(
        json!([{"kind": "freeplay", "dof": 2, "delta_deg": 0.5},
               {"kind": "friction", "dof": 2, "torque_nm_per_m": 0.0},
               {"kind": "freeplay", "dof": 1, "delta_deg": 0.0}]),
        all.clone(),
    ));
    for i in 0..3 {
        let w = warnings(&r, i);
        assert!(!not_modelled(&w), "{i}: {w:?}");
        assert!(w.iter().all(|w| !w.contains("friction")), "{i}: {w:?}");
    }
    // A friction that acts on β: modelled by the iterative ELT, one note for the others.
    let r = run(&a1(
        json!([{"kind": "freeplay", "dof": 2, "delta_deg": 0.5},
               {"kind": "friction", "dof": 2, "torque_nm_per_m": 1e-3}]),
        all.clone(),
    ));
    assert!(!not_modelled(&warnings(&r, 0)), "{:?}", warnings(&r, 0));
    for i in 1..3 {
        let w = warnings(&r, i);
        assert!(!not_modelled(&w), "{i}: {w:?}");
        assert!(w
            .iter()
            .any(|w| w.contains("friction on this DOF is ignored")));
    }
    // A freeplay with a gap on alpha and a friction on h act and are not modelled: named.
    let r = run(&a1(
        json!([{"kind": "freeplay", "dof": 2, "delta_deg": 0.5},
               {"kind": "freeplay", "dof": 1, "delta_deg": 0.2},
               {"kind": "friction", "dof": 0, "force_n_per_m": 0.1}]),
        all,
    ));
    for i in 0..3 {
        let w = warnings(&r, i);
        let m: Vec<&String> = w.iter().filter(|w| w.contains("not modelled")).collect();
        assert_eq!(m.len(), 1, "{i}: {w:?}");
        assert!(m[0].contains("nonlinearities[1]") && m[0].contains("nonlinearities[2]"));
    }
}

fn estimate_of(analysis: Value) -> scenario::cost::Estimate {
    let (s, b) = scenario::check(
        &a1(
            json!([{"kind": "freeplay", "dof": 2, "delta_deg": 0.5}]),
            json!([analysis]),
        )
        .to_string(),
    )
    .unwrap_or_else(|p| panic!("rejected {p:?}"));
    estimate(&s, &b).remove(0)
}

/// The describing function's work is linear in the number of p values and of speeds, and the
/// reported 2000 speeds × 10⁴ p values (about 30 min) is over the warning threshold.
#[test]
fn describing_function_estimate_is_linear_and_warns_for_the_reported_case() {
    let df = |p: usize, step: f64| {
        estimate_of(json!({"kind": "describing-function", "v_min_m_s": 0.5,
                           "v_max_m_s": 1000.0, "speed_step_m_s": step, "p_count": p}))
    };
    let (a, b) = (df(1000, 0.5), df(2000, 0.5));
    assert_eq!(a.operation, Operation::EigenDecomposition);
    assert_eq!(a.state_size, 27); // 2·3 + 3·7 lag states
                                  // round((v_max − v_min)/step) + 1 speeds (docs/scenario-reference.md).
    assert_eq!(a.points_per_run, 2000);
    assert_eq!(b.count, 2.0 * a.count);
    assert_eq!(b.seconds, 2.0 * a.seconds);
    let c = df(1000, 1.0);
    assert_eq!(c.points_per_run, 1001);
    assert!((c.seconds / a.seconds - 1001.0 / 2000.0).abs() < 1e-12);
    let big = estimate_of(json!({"kind": "describing-function", "v_min_m_s": 0.5,
                                 "v_max_m_s": 1000.0, "speed_step_m_s": 0.5, "p_count": 10000}));
    assert_eq!(big.count, 2000.0 * 10000.0);
    assert!(big.over_threshold && big.seconds > WARN_SECONDS);
    let w = big.warning().unwrap();
    assert!(
        w.contains("10000 p values × 2000 speeds") && !w.contains("shard"),
        "{w}"
    );
    assert!(df(40, 0.5).warning().is_none());
}

/// Time-domain estimates count every run's steps: a bifurcation's runs grow with the values,
/// the directions and the modal initial conditions; a Runge–Kutta step costs more than an
/// exact one; a run far too long warns.
#[test]
fn time_domain_estimates_count_runs_and_steps() {
    let bif = |n: usize, dir: &str, modal: bool| {
        estimate_of(
            json!({"kind": "bifurcation", "parameter": "airspeed", "from": 10.0,
                           "to": 40.0, "n_points": n, "direction": dir, "t_max_s": 20.0,
                           "modal_initial_conditions": modal}),
        )
    };
    let one = bif(5, "up", false);
    assert_eq!((one.runs, one.points_per_run), (5, 20000));
    assert_eq!(one.operation, Operation::TimeStep);
    assert_eq!(bif(5, "both", false).count, 2.0 * one.count);
    assert_eq!(bif(10, "up", false).count, 2.0 * one.count);
    assert_eq!(bif(5, "up", true).runs, 5 + 5 * 3);
    let sim = |method: &str, t: f64| {
        estimate_of(json!({"kind": "simulate", "speed_m_s": 30.0, "t_end_s": t,
                           "integration": {"method": method, "dt_s": 1e-4}}))
    };
    assert!(sim("rk4-henon", 10.0).seconds > sim("exact", 10.0).seconds);
    assert_eq!(sim("exact", 10.0).count, 2.0 * 1e5);
    assert!(!sim("exact", 10.0).over_threshold);
    // 100 speeds both ways and from each of the 3 modes, 1000 s each at 1 ms: 5·10⁸ steps.
    let long = estimate_of(
        json!({"kind": "bifurcation", "parameter": "airspeed", "from": 10.0,
                                  "to": 40.0, "n_points": 100, "direction": "both",
                                  "t_max_s": 1000.0, "modal_initial_conditions": true}),
    );
    assert_eq!(long.count, 5e8);
    assert!(long.over_threshold && long.warning().is_some());
}

/// None of the shipped examples is over the threshold.
#[test]
fn no_example_is_over_the_threshold() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "json") {
            let text = std::fs::read_to_string(&p).unwrap();
            let (s, b) = scenario::check_at(&text, p.parent()).unwrap();
            for est in estimate(&s, &b) {
                assert!(!est.over_threshold, "{}: {est:?}", p.display());
                assert!(est.warning().is_none());
                assert!(est.seconds > 0.0 && est.work > 0.0);
                n += 1;
            }
        }
    }
    assert!(n >= 9, "{n} analyses");
    // estimate_analysis is the per-analysis form of the same numbers.
    let (s, b) =
        scenario::check(&std::fs::read_to_string(dir.join("a1-hb3.json")).unwrap()).unwrap();
    assert_eq!(
        estimate(&s, &b)[0],
        estimate_analysis(&s.analyses[0], b.model.n_states(), b.model.n_phys())
    );
}
