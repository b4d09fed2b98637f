//! A `map` over a freeplay's size and its asymmetry on two axes (issue 28's δ × friction ×
//! asymmetry grid): with a `freeplay-size` axis (δ) and an `asymmetry-ratio` axis (p_R) on the
//! same freeplay each case has `δ_L = 2δ(1 − p_R)`, `δ_R = 2δ p_R` in either axis order;
//! p_R = 0.5 is the size axis' symmetric gap bit for bit; at a fixed asymmetry a pure
//! freeplay is homogeneous in δ (docs/theory/periodic-orbits.md), so the onset does not
//! depend on δ and the amplitude per unit (mean) gap is the same for every δ; the inputs that
//! cannot mean one gap are refused with the field named. And `case_detail: envelope`, which
//! such a map of 10⁴ cases needs (each case's orbits are ~0.5 MB of JSON), gives the full
//! map's envelope bit for bit.

use scenario::analysis::AnalysisSpec;
use scenario::run::map::case_scenario;
use scenario::run::RunOptions;
use scenario::spec::Nonlinearity;
use scenario::{output, NoProgress};
use serde_json::{json, Value};

/// A2 (thesis Table 2) with one β freeplay, the map's `axes` and `inner`.
fn a2(axes: Value, inner: Value) -> Value {
    section("A2", axes, inner)
}

/// Preset `preset` with one β freeplay, the map's `axes` and `inner`.
fn section(preset: &str, axes: Value, inner: Value) -> Value {
    json!({
        "version": 1, "name": "size x asymmetry", "airfoil": {"preset": preset},
        "nonlinearities": [{"kind": "freeplay", "dof": 2, "delta_deg": 0.5}],
        "analyses": [{"kind": "map", "name": "m", "axes": axes, "inner": inner}]
    })
}

fn simulate() -> Value {
    json!({"kind": "simulate", "speed_m_s": 12.0, "t_end_s": 2.0,
           "initial_conditions": [{"dof": 2, "displacement_deg": 1.0}]})
}

fn size(values: &[f64]) -> Value {
    json!({"parameter": "freeplay-size", "nonlinearity": 0, "values": values})
}

fn asym(values: &[f64]) -> Value {
    json!({"parameter": "asymmetry-ratio", "nonlinearity": 0, "values": values})
}

fn run(v: &Value) -> Value {
    let (s, b) = scenario::check(&v.to_string()).unwrap();
    let out = scenario::run::run_with(&s, &b, &NoProgress, &RunOptions::default());
    serde_json::from_str(&output::results_json(&out)).unwrap()
}

/// `(δ_L, δ_R)` [deg] of the freeplay in each case of map `v`.
fn gaps(v: &Value) -> Vec<(f64, f64)> {
    let (s, _) = scenario::check(&v.to_string()).unwrap();
    let AnalysisSpec::Map(m) = &s.analyses[0].spec else {
        panic!("not a map")
    };
    (0..m.n_cases())
        .map(|i| {
            let cs = case_scenario(&s, "c", m, &m.case_values(i)).unwrap();
            let Nonlinearity::Freeplay(f) = &cs.nonlinearities[0] else {
                panic!("not a freeplay")
            };
            assert_eq!(f.delta_deg, None, "case {i}: the gap is the two sides");
            (f.delta_left_deg.unwrap(), f.delta_right_deg.unwrap())
        })
        .collect()
}

#[test]
fn size_and_asymmetry_axes_split_twice_the_size_in_either_order() {
    let (d, p) = ([0.25, 1.0], [0.2, 0.5, 0.9]);
    let size_first = gaps(&a2(json!([size(&d), asym(&p)]), simulate()));
    let asym_first = gaps(&a2(json!([asym(&p), size(&d)]), simulate()));
    let mut want = Vec::new();
    for &di in &d {
        for &pi in &p {
            want.push(((1.0 - pi) * (2.0 * di), pi * (2.0 * di)));
        }
    }
    assert_eq!(size_first, want);
    // The other order runs the same gaps, the asymmetry varying slowest.
    let mut reordered = Vec::new();
    for i in 0..d.len() {
        for j in 0..p.len() {
            reordered.push(asym_first[j * d.len() + i]);
        }
    }
    assert_eq!(reordered, want);
    // Mean gap δ, total 2δ; p_R = 0.5 is δ on both sides exactly.
    for (k, &(l, r)) in size_first.iter().enumerate() {
        assert!((0.5 * (l + r) - d[k / p.len()]).abs() < 1e-15);
    }
    assert_eq!(size_first[1], (0.25, 0.25));
    assert_eq!(size_first[4], (1.0, 1.0));
}

#[test]
fn half_asymmetry_is_the_symmetric_size_axis_bit_for_bit() {
    let both = run(&a2(json!([size(&[0.25, 1.0]), asym(&[0.5])]), simulate()));
    let alone = run(&a2(json!([size(&[0.25, 1.0])]), simulate()));
    let (b, a) = (&both["analyses"][0], &alone["analyses"][0]);
    assert_eq!(b["status"], "ok", "{b}");
    for i in 0..2 {
        let (cb, ca) = (&b["result"]["cases"][i], &a["result"]["cases"][i]);
        assert_eq!(cb["status"], "ok");
        assert_eq!(cb["result"], ca["result"], "case {i}");
        let (eb, ea) = (&b["result"]["envelope"][i], &a["result"]["envelope"][i]);
        assert_eq!(eb["max_amplitude_deg"], ea["max_amplitude_deg"], "case {i}");
        assert_eq!(
            eb["amplitude_per_freeplay"], ea["amplitude_per_freeplay"],
            "case {i}"
        );
    }
}

#[test]
fn at_a_fixed_asymmetry_the_onset_and_amplitude_per_gap_do_not_depend_on_the_size() {
    // A1 (thesis Table 2), δ_L = 1.4δ, δ_R = 0.6δ. The start is absolute (2° on β: 4δ and 2δ
    // for the two sizes); the orbits found must still be one homogeneous family.
    let inner = json!({"kind": "lco-continuation", "parameter": "airspeed", "from": 20.0, "to": 40.0,
        "start": {"speed_m_s": 30.0, "initial_conditions": [{"dof": 2, "displacement_deg": 2.0}],
                  "t_settle_s": 60.0},
        "report_at": [25.0, 35.0], "max_points": 200, "branch_switching": false});
    let d = [0.5, 1.0];
    let v = section("A1", json!([size(&d), asym(&[0.3])]), inner);
    let (s2, b2) = scenario::check(&v.to_string()).unwrap();
    let full_out = scenario::run::run_with(&s2, &b2, &NoProgress, &RunOptions::default());
    let full: Value = serde_json::from_str(&output::results_json(&full_out)).unwrap();
    // `case_detail: envelope` keeps the cases' envelopes without their orbits: the envelope
    // table is the full map's bit for bit, the entries lose their points.
    let mut lean = v.clone();
    lean["analyses"][0]["case_detail"] = json!("envelope");
    let (s, b) = scenario::check(&lean.to_string()).unwrap();
    let lean_out = scenario::run::run_with(&s, &b, &NoProgress, &RunOptions::default());
    let r: Value = serde_json::from_str(&output::results_json(&lean_out)).unwrap();
    let m = &r["analyses"][0]["result"];
    let fm = &full["analyses"][0]["result"];
    assert_eq!(m["envelope"], fm["envelope"]);
    let csv = |o: &scenario::RunOutput| o.files.iter().find(|f| f.0 == "m.envelope.csv").cloned();
    assert!(csv(&lean_out).is_some());
    assert_eq!(csv(&lean_out), csv(&full_out));
    for (i, c) in m["cases"].as_array().unwrap().iter().enumerate() {
        let fc = &fm["cases"][i];
        let (lr, fr) = (&c["result"], &fc["result"]);
        assert!(!fr["branches"][0]["points"].as_array().unwrap().is_empty());
        assert_eq!(lr["branches"][0]["points"], json!([]));
        assert_eq!(lr["reported"], json!([]));
        assert!(!fr["reported"].as_array().unwrap().is_empty());
        for k in [
            "envelope",
            "bifurcations",
            "start",
            "n_points",
            "n_stable_points",
        ] {
            assert_eq!(lr[k], fr[k], "case {i}: {k}");
        }
        assert_eq!(lr["branches"][0]["n_points"], fr["branches"][0]["n_points"]);
        assert!(c.to_string().len() * 10 < fc.to_string().len());
    }
    let rows = m["envelope"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    for e in rows {
        assert_eq!(e["status"], "ok", "{e}");
    }
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    let onset = |i: usize| rows[i]["onset_speed_m_s"].as_f64().unwrap();
    assert!(
        rel(onset(0), onset(1)) < 1e-9,
        "{} vs {}",
        onset(0),
        onset(1)
    );
    for k in 0..2 {
        let per = |i: usize| rows[i]["speeds"][k]["amplitude_per_gap"].as_f64().unwrap();
        let amp = |i: usize| rows[i]["speeds"][k]["stable_amplitude"].as_f64().unwrap();
        assert!(per(0) > 0.1, "a stable LCO: {}", rows[0]["speeds"][k]);
        assert!(rel(per(0), per(1)) < 1e-9, "{} vs {}", per(0), per(1));
        // Per unit mean gap δ: the amplitude divided by the size axis' value.
        assert!(rel(amp(1) / d[1], per(1)) < 1e-12);
    }
}

#[test]
fn inputs_that_give_a_gap_two_values_are_refused_with_the_field_named() {
    let problems = |v: Value| scenario::load(&v.to_string()).expect_err("refused");
    let has = |p: &[scenario::Problem], path: &str, words: &str| {
        p.iter()
            .any(|x| x.path == path && x.message.contains(words))
    };
    // A total beside a size axis: two values of one gap.
    let mut a = asym(&[0.3]);
    a["total_deg"] = json!(1.0);
    let p = problems(a2(json!([size(&[0.5]), a]), simulate()));
    assert!(
        has(&p, "analyses[0].axes[1].total_deg", "set by axes[0]"),
        "{p:?}"
    );
    // Two size axes and an asymmetry on one freeplay.
    let p = problems(a2(
        json!([size(&[0.5]), asym(&[0.3]), size(&[1.0])]),
        simulate(),
    ));
    assert!(
        has(&p, "analyses[0].axes[2].parameter", "already varies"),
        "{p:?}"
    );
    // Two asymmetry axes on one freeplay.
    let p = problems(a2(
        json!([asym(&[0.3]), asym(&[0.6]), size(&[1.0])]),
        simulate(),
    ));
    assert!(
        has(&p, "analyses[0].axes[1].parameter", "already varies"),
        "{p:?}"
    );
    // `case_detail: envelope` only where the envelope is not read from the points.
    let mut v = a2(json!([size(&[0.5])]), simulate());
    v["analyses"][0]["case_detail"] = json!("envelope");
    let p = problems(v);
    assert!(
        has(&p, "analyses[0].case_detail", "allowed \"full\""),
        "{p:?}"
    );
    // An asymmetry without a total and without a size axis.
    let p = problems(a2(json!([asym(&[0.3])]), simulate()));
    assert!(
        has(
            &p,
            "analyses[0].axes[0].total_deg",
            "or a freeplay-size axis"
        ),
        "{p:?}"
    );
    // A freeplay-ratio is no size axis: it and an asymmetry still set one gap twice.
    let v = json!({
        "version": 1, "name": "two", "airfoil": {"preset": "A3"},
        "nonlinearities": [{"kind": "freeplay", "dof": 2, "delta_deg": 0.5},
                           {"kind": "freeplay", "dof": 3, "delta_deg": 0.5}],
        "analyses": [{"kind": "map", "name": "m", "inner": simulate(), "axes": [
            {"parameter": "freeplay-ratio", "nonlinearity": 0, "reference": 1, "values": [1.0]},
            {"parameter": "asymmetry-ratio", "nonlinearity": 0, "total_deg": 1.0, "values": [0.3]}]}]
    });
    let p = problems(v);
    assert!(
        has(&p, "analyses[0].axes[1].parameter", "already varies"),
        "{p:?}"
    );
}
