//! The start orbits of `lco-continuation` (issue 24, items 1, 3 and 18), each with the
//! scenario of the report: a time-run start whose detector period holds three cycles, a
//! time-run start stopped on the friction surface, and a describing-function start whose
//! Newton solve failed. Golden values come from independent computations in the tests (a time
//! integration by the exact propagator over the claimed period, the orbit's neighbours on its
//! branch), not from the code under test.

use orbits::Family;
use scenario::analysis::continuation::ContinuationSpec;
use scenario::analysis::AnalysisSpec;
use scenario::{self, output, NoProgress};
use serde_json::{json, Value};
use studies::sweep::Method;

fn checked(s: &Value) -> (scenario::Scenario, scenario::Built) {
    scenario::check(&s.to_string()).unwrap_or_else(|p| panic!("rejected {p:?}"))
}

fn run(s: &Value) -> Value {
    let (sc, b) = checked(s);
    let out = scenario::run::run(&sc, &b, &NoProgress);
    serde_json::from_str(&output::results_json(&out)).unwrap()
}

fn spec(sc: &scenario::Scenario) -> &ContinuationSpec {
    match &sc.analyses[0].spec {
        AnalysisSpec::LcoContinuation(k) => k,
        _ => unreachable!(),
    }
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn points(r: &Value) -> Vec<&Value> {
    r["branches"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|b| b["points"].as_array().unwrap())
        .collect()
}

/// `max_k |a_k − b_k| / s_k` with `s_k` the largest `|b_k|`-ish size floored at 1e-6 of the
/// largest component.
fn scaled_distance(a: &[f64], b: &[f64]) -> f64 {
    let top = b.iter().map(|v| v.abs()).fold(0.0, f64::max);
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / y.abs().max(1e-3 * top))
        .fold(0.0, f64::max)
}

/// The state after `t` from `x0` by the exact propagator (an integration independent of the
/// shooting code).
fn flow(sys: &dynsys::AeroPiecewise, x0: &[f64], t: f64) -> Vec<f64> {
    let settings = henon::Settings::new(t / 4096.0, t).unwrap();
    studies::sweep::integrate(sys, Method::Exact, x0, &settings, &[])
        .unwrap()
        .x
}

/// Item 1: A1, a time run at 10.2318 m/s from β = 3°. Its detector matched Eq. 15's packages
/// only after three cycles (a transient with a multiplier near e^{±2πi/3}), and the whole
/// branch was the three-times covered orbit: 4.54 Hz and 12 switchings. The orbit closes after
/// a third of that period (checked here by an independent time integration), so the start and
/// every point of its branch have that minimal period: 13.64 Hz, 4 switchings.
#[test]
fn a_time_run_start_holding_three_cycles_is_reduced_to_its_minimal_period() {
    let s = json!({
        "version": 1, "airfoil": {"preset": "A1"},
        "nonlinearities": [{"kind": "freeplay", "dof": 2, "delta_deg": 0.5}],
        "analyses": [{"kind": "lco-continuation", "parameter": "airspeed", "from": 9, "to": 12,
            "start": {"speed_m_s": 10.231839256168996,
                      "initial_conditions": [{"dof": 2, "displacement_deg": 3}]},
            "report_at": [10, 11]}]
    });
    // Independently: the detector's period, and the time run's end state flowed over a third
    // of it by the exact propagator, comes back to itself.
    let (sc, b) = checked(&s);
    let (fam, _) = scenario::run::exploration(&sc, &b, spec(&sc))
        .map(|(fam, _, ex)| (fam, ex.branches.len()))
        .unwrap();
    let v0 = 10.231839256168996;
    let mut x0 = vec![0.0; fam.case.model.n_states()];
    x0[fam.case.model.displacement_index(2).unwrap()] = 3f64.to_radians();
    let st = studies::continuation::start_from_time_run(&fam, v0, &x0, 60.0, 1e-3).unwrap();
    let sys = fam.system(v0).unwrap();
    let third = flow(&sys, &st.state, st.period / 3.0);
    assert!(
        scaled_distance(&third, &st.state) < 1e-5,
        "the time run's state does not close after T/3: {}",
        scaled_distance(&third, &st.state)
    );
    let f_min = 3.0 / st.period;

    let out = run(&s);
    let a = &out["analyses"][0];
    assert!(a["error"].is_null(), "{}", a["error"]);
    let r = &a["result"];
    let start = points(r)
        .into_iter()
        .min_by(|p, q| {
            (f(&p["value"]) - v0)
                .abs()
                .total_cmp(&(f(&q["value"]) - v0).abs())
        })
        .unwrap();
    assert!(
        (f(&start["frequency_hz"]) / f_min - 1.0).abs() < 1e-6,
        "start orbit {} Hz, minimal {f_min} Hz",
        f(&start["frequency_hz"])
    );
    assert!(f_min > 13.6 && f_min < 13.7, "{f_min}");
    assert_eq!(r["start"]["cover"], 3, "{}", r["start"]);
    for p in points(r) {
        assert_eq!(p["switchings_per_period"], 4, "at {}", p["value"]);
        assert!(f(&p["frequency_hz"]) > 13.0, "at {}", p["value"]);
    }
    for p in r["reported"].as_array().unwrap() {
        assert_eq!(p["switchings_per_period"], 4);
        assert!(f(&p["frequency_hz"]) > 13.0);
    }
    assert!(!r["start"]["attempts"].as_array().unwrap().is_empty());
}

/// Item 3: A1 with 0.0025 N m/m friction on β, a time run at 30 m/s. The detector stops at an
/// extreme, u̇_β = 0, which is the friction's sign/stick surface; the start orbit was accepted
/// there after 0 Newton iterations with 5 instead of 6 switchings and a trivial multiplier
/// 0.98397, and the walk reported two spurious grazings at 30 ± 8e-10 m/s. The start orbit now
/// has its neighbours' switchings (6) and an exact trivial multiplier, and no grazing sits at
/// the start.
#[test]
fn a_time_run_start_on_the_friction_surface_is_moved_off_it() {
    let s = json!({
        "version": 1, "airfoil": {"preset": "A1"},
        "nonlinearities": [{"kind": "freeplay", "dof": 2, "delta_deg": 0.5},
                           {"kind": "friction", "dof": 2, "torque_nm_per_m": 0.0025}],
        "analyses": [{"kind": "lco-continuation", "parameter": "airspeed", "from": 28, "to": 32,
            "start": {"speed_m_s": 30}, "report_at": [30]}]
    });
    let out = run(&s);
    let a = &out["analyses"][0];
    assert!(a["error"].is_null(), "{}", a["error"]);
    let r = &a["result"];
    let pts = points(r);
    let near: Vec<&&Value> = pts
        .iter()
        .filter(|p| (f(&p["value"]) - 30.0).abs() < 0.3)
        .collect();
    assert!(near.len() >= 3, "{} points near 30 m/s", near.len());
    for p in &near {
        assert_eq!(p["switchings_per_period"], 6, "at {}", p["value"]);
        assert!(
            f(&p["trivial_multiplier_error"]) < 1e-9,
            "at {}: {}",
            p["value"],
            p["trivial_multiplier_error"]
        );
    }
    let rep = &r["reported"][0];
    assert_eq!(rep["switchings_per_period"], 6);
    assert!(f(&rep["trivial_multiplier_error"]) < 1e-9);
    for bf in r["bifurcations"].as_array().unwrap() {
        assert!(
            !(bf["kind"] == "grazing" && (f(&bf["value"]) - 30.0).abs() < 1e-3),
            "spurious grazing at the start: {bf}"
        );
    }
    assert_eq!(r["start"]["moved_off_surface"], true, "{}", r["start"]);
}

/// Item 18: A1 with Table 2's stiffnesses as `table1` (k_β = 2.82), ±0.5°, DF root 0 at
/// 20 m/s: "Newton did not converge in 20 iterations" (the report's 15–25 m/s narrowed to
/// 19–21 m/s: the start is the same, the walk shorter). The unstable LCO near the root's
/// low-frequency guess is found; checked independently: the exact propagator over its period
/// returns to its state, it is unstable (the DF root is not observable), and its frequency
/// is near the root's. The result lists what each start attempt gave.
#[test]
fn a_describing_function_start_that_failed_reaches_the_unstable_lco() {
    let s = json!({
        "version": 1,
        "airfoil": {"table1": {"span": 0.5, "b": 0.15, "a": -0.4, "c": 0.6, "m": 7.5122,
            "i_alpha": 0.047741, "i_beta": 0.00036423, "s_alpha": 0.276426, "s_beta": 0.011187,
            "k_h": 2669.12, "k_alpha": 188.47, "k_beta": 2.82}},
        "nonlinearities": [{"kind": "freeplay", "dof": 2, "delta_deg": 0.5}],
        "analyses": [{"kind": "lco-continuation", "parameter": "airspeed", "from": 19, "to": 21,
            "start": {"describing_function": {"speed_m_s": 20, "branch": 0}}}]
    });
    // One run: the exploration with the start as the result reports it (the analysis' JSON
    // is this typed start serialised; the run twice cost 31 s of the test command).
    let (sc, b) = checked(&s);
    let (fam, start, ex) = scenario::run::exploration(&sc, &b, spec(&sc)).unwrap();
    let df = start
        .describing_function
        .as_ref()
        .expect("the start's describing-function root");
    let f_root = df.frequency_hz.expect("the root's frequency");
    assert!(!df.observable);
    let attempts = &start.attempts;
    assert!(attempts.len() >= 2, "{attempts:?}");
    assert_eq!(
        attempts.iter().filter(|a| a.accepted).count(),
        1,
        "{attempts:?}"
    );

    let p0 = ex.branches[0]
        .points
        .iter()
        .find(|p| p.value == 20.0)
        .expect("the start point");
    let o = &p0.orbit;
    assert!(!o.is_stable(), "max |mu| {}", o.max_abs_multiplier());
    assert!(
        (o.frequency() / f_root - 1.0).abs() < 0.1,
        "orbit {} Hz, DF root {f_root} Hz",
        o.frequency()
    );
    let sys = fam.system(20.0).unwrap();
    // Segment by segment (the orbit is unstable: one long flow amplifies round-off).
    let m = o.states.len();
    for i in 0..m {
        let end = flow(&sys, &o.states[i], o.period / m as f64);
        let d = scaled_distance(&end, &o.states[(i + 1) % m]);
        assert!(d < 1e-6, "segment {i}: {d}");
    }
}
