//! Issue 25: the `modes` analysis (every eigenvalue of A(V), its frequency, damping ratio, g,
//! normalised structural shape and MAC to the previous speed).

use aeromodel::{Preset, SectionParams};
use faer::prelude::Solve;
use faer::Mat;
use scenario::{self, output, NoProgress};
use serde_json::{json, Value};

fn run(s: &Value) -> Value {
    let (sc, b) = scenario::check(&s.to_string()).unwrap_or_else(|p| panic!("{p:?}"));
    let out = scenario::run::run(&sc, &b, &NoProgress);
    serde_json::from_str(&output::results_json(&out)).unwrap()
}

fn problems(s: &Value) -> Vec<(String, String)> {
    match scenario::check(&s.to_string()) {
        Ok(_) => Vec::new(),
        Err(p) => p.into_iter().map(|p| (p.path, p.message)).collect(),
    }
}

fn a1(rho: f64, analyses: Value) -> Value {
    json!({"version": 1, "airfoil": {"preset": "A1"},
           "aerodynamics": {"rho_kg_m3": rho}, "analyses": analyses})
}

/// The in-vacuo natural frequencies [rad/s] and mode shapes (largest entry 1) of Table 2's
/// A1: the eigenvalues of M⁻¹K, computed here with faer from the section's own M and K.
fn in_vacuo(p: &SectionParams) -> Vec<(f64, Vec<f64>)> {
    let m = p.mass_matrix();
    let k = Mat::from_fn(3, 3, |i, j| if i == j { p.stiffness()[i] } else { 0.0 });
    let mk = m.partial_piv_lu().solve(&k);
    let evd = mk.eigen().unwrap();
    let s = evd.S().column_vector();
    let u = evd.U();
    let mut out: Vec<(f64, Vec<f64>)> = (0..3)
        .map(|c| {
            let v: Vec<f64> = (0..3).map(|r| u[(r, c)].re).collect();
            let big = v
                .iter()
                .copied()
                .fold(0.0, |b: f64, x| if x.abs() > b.abs() { x } else { b });
            (s[c].re.sqrt(), v.iter().map(|x| x / big).collect())
        })
        .collect();
    out.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap());
    out
}

fn eigenvalues(r: &Value, speed: usize) -> &Vec<Value> {
    r["speeds"][speed]["eigenvalues"].as_array().unwrap()
}

/// Nearly in vacuo (ρ = 1e-6) the oscillatory eigenvalues are ±iω of M⁻¹K, undamped, with
/// the in-vacuo shapes; the list holds every eigenvalue of A(V) (27 states for A1), the
/// positive frequencies first, then the real lag roots, then the conjugates.
#[test]
fn nearly_in_vacuo_the_modes_are_the_structural_ones() {
    let r = run(&a1(
        1e-6,
        json!([{"kind": "modes", "speeds_m_s": [10]},
               {"kind": "flutter", "v_min_m_s": 1, "v_max_m_s": 2}]),
    ));
    let a = &r["analyses"][0];
    assert_eq!(a["status"], "ok", "{a}");
    let res = &a["result"];
    assert_eq!(res["dof_names"], json!(["h", "alpha", "beta"]));
    let e = eigenvalues(res, 0);
    let n = e.len();
    // Every eigenvalue of A(V): as many as the model has states (velocities, displacements
    // and the Roger lag states, as the flutter analysis reports them).
    let states = r["analyses"][1]["result"]["rfa"]["n_states"]
        .as_u64()
        .unwrap();
    assert_eq!(n as u64, states);
    let reference = in_vacuo(&Preset::A1.params());
    for (i, (omega, shape)) in reference.iter().enumerate() {
        let x = &e[i];
        let f = x["frequency_hz"].as_f64().unwrap();
        assert!(
            (f * std::f64::consts::TAU - omega).abs() < 1e-5 * omega,
            "mode {i}: {f} Hz vs ω = {omega} rad/s"
        );
        assert!(x["g"].as_f64().unwrap().abs() < 1e-5, "{x}");
        assert_eq!(
            x["damping_ratio"].as_f64().unwrap(),
            -x["g"].as_f64().unwrap()
        );
        for (l, &s) in shape.iter().enumerate() {
            let re = x["shape_re"][l].as_f64().unwrap();
            let im = x["shape_im"][l].as_f64().unwrap();
            assert!(
                (re - s).abs() < 1e-5 && im.abs() < 1e-5,
                "mode {i} DOF {l}: {re}+{im}i vs {s}"
            );
        }
        assert!(x.get("mac_previous").is_none() && x.get("previous").is_none());
        // Its conjugate is in the last third, in the same order.
        let conj = &e[n - 3 + i];
        assert_eq!(conj["frequency_hz"].as_f64().unwrap(), -f);
    }
    // Between the pairs: the real roots, by increasing Re λ.
    let real: Vec<f64> = e[3..n - 3]
        .iter()
        .map(|x| x["re_lambda"].as_f64().unwrap())
        .collect();
    assert!(real.windows(2).all(|w| w[0] <= w[1]), "{real:?}");
    assert!(e[3..n - 3]
        .iter()
        .all(|x| x["frequency_hz"].as_f64().unwrap().abs() < 1e-6));
}

/// Around the flutter speed of the `flutter` analysis (A1, 47.11 m/s, Table 5) exactly one
/// eigenvalue turns from damped (g < 0) to undamped (g > 0); close speeds keep each mode's
/// shape (MAC > 0.99 to itself, found as `previous`).
#[test]
fn one_mode_goes_unstable_at_the_flutter_speed_and_shapes_are_tracked() {
    let r = run(&a1(
        aeromodel::RHO_SEA_LEVEL,
        json!([{"kind": "flutter", "v_min_m_s": 40, "v_max_m_s": 55},
               {"kind": "modes", "speeds_m_s": [46, 46.1]}]),
    ));
    let vf = r["analyses"][0]["result"]["flutter_speed_m_s"]
        .as_f64()
        .unwrap();
    let run2 = run(&a1(
        aeromodel::RHO_SEA_LEVEL,
        json!([{"kind": "modes", "speeds_m_s": [vf - 0.05, vf + 0.05]}]),
    ));
    let res = &run2["analyses"][0]["result"];
    let undamped = |s: usize| {
        eigenvalues(res, s)
            .iter()
            .filter(|x| x["im_lambda"].as_f64().unwrap() > 0.0 && x["g"].as_f64().unwrap() > 0.0)
            .count()
    };
    assert_eq!((undamped(0), undamped(1)), (0, 1), "around {vf} m/s");
    let close = &r["analyses"][1]["result"];
    for (i, x) in eigenvalues(close, 1).iter().enumerate().take(3) {
        assert_eq!(x["previous"], json!(i), "{x}");
        let mac = x["mac_previous"][i].as_f64().unwrap();
        assert!(mac > 0.99, "mode {i}: MAC {mac}");
    }
    let csv = r["analyses"][1]["files"][0].as_str().unwrap().to_string();
    assert_eq!(csv, "modes.modes.csv");
}

/// Bad speeds are refused with their path and the allowed range.
#[test]
fn modes_refuses_empty_and_out_of_range_speeds() {
    let p = problems(&a1(1.225, json!([{"kind": "modes", "speeds_m_s": []}])));
    assert_eq!(p[0].0, "analyses[0].speeds_m_s", "{p:?}");
    assert!(p[0].1.contains("allowed 1 to"), "{p:?}");
    let p = problems(&a1(
        1.225,
        json!([{"kind": "modes", "speeds_m_s": [10, -1, 2000]}]),
    ));
    let paths: Vec<&str> = p.iter().map(|x| x.0.as_str()).collect();
    assert_eq!(
        paths,
        ["analyses[0].speeds_m_s[1]", "analyses[0].speeds_m_s[2]"],
        "{p:?}"
    );
    let p = problems(&a1(1.225, json!([{"kind": "modes"}])));
    assert!(p[0].1.contains("speeds_m_s"), "{p:?}");
}
