//! Defects of the user-style campaign (reproducers of /tmp/campaign/findings), each guarded
//! here: a field validation accepts but the run refuses, a speed count one past the limit,
//! flutter results without the warnings their physics calls for, a decaying response called
//! quasi-periodic, per-DOF means that depend on the window, an initial state beyond the
//! divergence bound. Golden values come from the physics or an independent computation.

use scenario::{self, output, NoProgress, Problem};
use serde_json::{json, Value};

fn problems(s: &Value) -> Vec<Problem> {
    match scenario::check(&s.to_string()) {
        Ok(_) => Vec::new(),
        Err(p) => p,
    }
}

fn run(s: Value) -> Value {
    let (sc, b) = scenario::check(&s.to_string()).unwrap_or_else(|p| panic!("rejected {p:?}"));
    let out = scenario::run::run(&sc, &b, &NoProgress);
    serde_json::from_str(&output::results_json(&out)).unwrap()
}

fn a1_freeplay(analysis: Value) -> Value {
    json!({
        "version": 1, "airfoil": {"preset": "A1"},
        "nonlinearities": [{"kind": "freeplay", "dof": 2, "delta_deg": 0.5}],
        "analyses": [analysis]
    })
}

/// F5: Eq. (15) compares n − 1 consecutive packages, so one package is no test; check used to
/// accept 1 and every run then failed in henon's LcoSettings.
#[test]
fn identical_packages_1_is_refused_with_the_range_2_to_1000() {
    let s = a1_freeplay(json!({"kind": "simulate", "speed_m_s": 30, "t_end_s": 5,
        "lco": {"identical_packages": 1}}));
    let p = problems(&s);
    assert_eq!(p.len(), 1, "{p:?}");
    assert_eq!(p[0].path, "analyses[0].lco.identical_packages", "{p:?}");
    assert!(
        p[0].message.contains("value 1") && p[0].message.contains("2 <= n <= 1000"),
        "{p:?}"
    );
    let s = a1_freeplay(json!({"kind": "bifurcation", "parameter": "airspeed",
        "values": [30], "t_max_s": 2, "lco": {"identical_packages": 1}}));
    let p = problems(&s);
    assert_eq!(p.len(), 1, "{p:?}");
    assert_eq!(p[0].path, "analyses[0].lco.identical_packages", "{p:?}");
    // The smallest allowed value runs.
    let r = run(a1_freeplay(
        json!({"kind": "simulate", "speed_m_s": 30, "t_end_s": 5,
        "lco": {"identical_packages": 2}}),
    ));
    assert_eq!(r["analyses"][0]["status"], "ok", "{r}");
}

/// F9: the run builds `round((v_max − v_min)/step) + 1` speeds; 0–1000 m/s at 0.01 m/s is
/// 100001 of them, one more than the documented 100000, and check used to accept it.
#[test]
fn speed_count_limit_counts_the_grid_as_the_run_builds_it() {
    let df = |step: f64, v_max: f64| {
        json!({"kind": "describing-function", "v_min_m_s": 0, "v_max_m_s": v_max,
            "speed_step_m_s": step, "p_count": 1})
    };
    let fl = |step: f64, v_max: f64| json!({"kind": "flutter", "v_min_m_s": 0, "v_max_m_s": v_max, "speed_step_m_s": step});
    let it = |step: f64, v_max: f64| {
        json!({"kind": "iterative-elt", "v_min_m_s": 0, "v_max_m_s": v_max,
            "speed_step_m_s": step, "p_count": 1})
    };
    for (what, a) in [
        ("df", df(0.01, 1000.0)),
        ("flutter", fl(0.01, 1000.0)),
        ("iterative", it(0.01, 1000.0)),
    ] {
        let p = problems(&a1_freeplay(a));
        assert_eq!(p.len(), 1, "{what}: {p:?}");
        assert_eq!(p[0].path, "analyses[0].speed_step_m_s", "{what}: {p:?}");
        assert!(
            p[0].message.contains("100001 speeds") && p[0].message.contains("at most 100000"),
            "{what}: {p:?}"
        );
    }
    // 0–999.99 m/s at 0.01 m/s: exactly 100000 speeds, allowed.
    for a in [df(0.01, 999.99), fl(0.01, 999.99), it(0.01, 999.99)] {
        let p = problems(&a1_freeplay(a.clone()));
        assert!(p.is_empty(), "{a}: {p:?}");
    }
    // The iterative lattice adds v_max after a short last step: 0–999.995 at 0.01 is
    // 100000 whole-step speeds plus 999.995 itself.
    let p = problems(&a1_freeplay(it(0.01, 999.995)));
    assert!(
        p.iter().any(|p| p.message.contains("100001 speeds")),
        "{p:?}"
    );
}

fn findings(name: &str) -> Value {
    let t = std::fs::read_to_string(format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR")))
        .unwrap();
    serde_json::from_str(&t).unwrap()
}

fn flutter_of(r: &Value) -> (&Value, String) {
    let a = &r["analyses"][0];
    assert_eq!(a["status"], "ok", "{a}");
    (&a["result"], a["warnings"].to_string())
}

/// F7: A1 fitted only up to k_max = 0.5 has a destabilising crossing near 8 m/s at k ≈ 1.9,
/// far outside the fit; the warning names its speed, k and the fitted range. k is computed
/// here from the crossing's own speed and frequency and A1's semi-chord b = 0.15 m (Table 1).
#[test]
fn a_crossing_beyond_the_fitted_k_range_is_flagged_as_extrapolated() {
    let r = run(findings("F7_kmax_extrapolation_spurious_flutter.json"));
    let (res, w) = flutter_of(&r);
    let low = res["crossings"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["speed_m_s"].as_f64().unwrap() < 20.0)
        .unwrap_or_else(|| panic!("{res}"));
    let (v, f) = (
        low["speed_m_s"].as_f64().unwrap(),
        low["frequency_hz"].as_f64().unwrap(),
    );
    let k = 2.0 * std::f64::consts::PI * f * 0.15 / v;
    assert!(k > 0.5, "k = {k}");
    assert!(
        (low["reduced_frequency"].as_f64().unwrap() - k).abs() <= 1e-9 * k,
        "{low}"
    );
    assert_eq!(low["extrapolated"], true, "{low}");
    assert_eq!(res["k_fit_max"], 0.5, "{res}");
    assert!(
        w.contains("extrapolated")
            && w.contains(&format!("{v:.4} m/s"))
            && w.contains(&format!("{k:.3}"))
            && w.contains("0 to 0.5"),
        "{w}"
    );
    // The default fit (k_max 2) covers A1's flutter crossing near 47 m/s: no such warning.
    let r = run(json!({"version": 1, "airfoil": {"preset": "A1"},
        "analyses": [{"kind": "flutter", "v_max_m_s": 60}]}));
    let (res, w) = flutter_of(&r);
    assert!(!w.contains("extrapolated"), "{w}");
    assert!(
        res["crossings"]
            .as_array()
            .unwrap()
            .iter()
            .all(|c| c["extrapolated"] == false),
        "{res}"
    );
}

/// F7b: at ρ = 1e-4 kg/m³ a mode of A1 is undamped already at v_min = 0.5 m/s (its g in the
/// V-g-f table is positive there): the system is unstable from the start of the range.
#[test]
fn a_mode_undamped_at_v_min_is_reported() {
    let r = run(findings("F7b_unstable_at_vmin_no_warning.json"));
    let (res, w) = flutter_of(&r);
    let modes = res["unstable_at_v_min_modes"].as_array().unwrap();
    assert!(!modes.is_empty(), "{res}");
    let v_min = res["v_min_m_s"].as_f64().unwrap();
    assert!(
        w.contains(&format!("already undamped at v_min = {v_min} m/s"))
            && w.contains("unstable from the start"),
        "{w}"
    );
    // A1 at sea level is damped at 0.5 m/s.
    let r = run(json!({"version": 1, "airfoil": {"preset": "A1"},
        "analyses": [{"kind": "flutter", "v_max_m_s": 60}]}));
    let (res, w) = flutter_of(&r);
    assert_eq!(res["unstable_at_v_min_modes"], json!([]), "{res}");
    assert!(!w.contains("already undamped"), "{w}");
    // From rest the structural modes are neutral (g = 0 to rounding), not undamped.
    let r = run(json!({"version": 1, "airfoil": {"preset": "A1"},
        "analyses": [{"kind": "flutter", "v_min_m_s": 0, "v_max_m_s": 1000, "n_points": 50}]}));
    let (res, w) = flutter_of(&r);
    assert_eq!(res["unstable_at_v_min_modes"], json!([]), "{res}");
    assert!(!w.contains("already undamped") && !w.contains("inf"), "{w}");
}

/// The static divergence speed from the statics alone: the lag states vanish at rest, so the
/// equilibrium stiffness is `K_a(V) = K − (ρV²/2) Q₀` (Eq. 24) and divergence is where
/// `det K_a(V)` changes sign; bisection to 1e-9 m/s on `[lo, hi]`.
fn divergence_from_statics(model: &dynsys::AeroelasticModel, lo: f64, hi: f64) -> f64 {
    let det = |v: f64| {
        let (_, _, k) = model.aeroelastic_matrices(v).unwrap();
        k.determinant()
    };
    let (mut lo, mut hi) = (lo, hi);
    let s_lo = det(lo).signum();
    assert_ne!(
        s_lo,
        det(hi).signum(),
        "no sign change of det K_a on [{lo}, {hi}]"
    );
    while hi - lo > 1e-9 {
        let m = 0.5 * (lo + hi);
        if det(m).signum() == s_lo {
            lo = m;
        } else {
            hi = m;
        }
    }
    0.5 * (lo + hi)
}

/// F3: Table 1 with k_alpha = 5 N m/rad/m diverges statically (a simulate at 30 m/s diverges)
/// with no g = 0 crossing to show it. The reported speed agrees with det K_a(V) = 0 to the
/// refinement tolerance speed_tol_m_s (default 1e-6 m/s) plus the bisection's 1e-9.
#[test]
fn static_divergence_is_reported_with_its_speed() {
    let s = findings("F3_static_divergence_not_reported.json");
    let (_, built) = scenario::check(&s.to_string()).unwrap();
    let r = run(s);
    let (res, w) = flutter_of(&r);
    let v = res["divergence_speed_m_s"]
        .as_f64()
        .unwrap_or_else(|| panic!("{res}"));
    let golden = divergence_from_statics(&built.model, 0.5, 40.0);
    eprintln!("divergence: reported {v} m/s, det K_a = 0 at {golden} m/s");
    assert!(
        (v - golden).abs() <= 1e-6 + 1e-9,
        "reported {v}, det K_a = 0 at {golden}"
    );
    assert!(
        w.contains("static divergence (a real root with Re λ > 0) from about V ="),
        "{w}"
    );
    assert_eq!(r["analyses"][1]["result"]["classification"], "divergent");
    // A1 has no divergence below 60 m/s: det K_a keeps its sign there.
    let r = run(json!({"version": 1, "airfoil": {"preset": "A1"},
        "analyses": [{"kind": "flutter", "v_max_m_s": 60}]}));
    let (res, w) = flutter_of(&r);
    assert!(res["divergence_speed_m_s"].is_null(), "{res}");
    assert!(!w.contains("static divergence"), "{w}");
}

/// F4: linear A1 at 46.9 m/s, just below flutter (V_F ≈ 47.2 m/s): every eigenvalue is damped
/// and the peaks fall from 1° to about 0.005° over 20 s. That is a decay still going on at the
/// end of the run, not a quasi-periodic motion.
#[test]
fn a_slow_linear_decay_is_decay_still_decaying() {
    let r = run(findings("F4_linear_decay_called_quasiperiodic.json"));
    let a = &r["analyses"][0];
    assert_eq!(a["result"]["classification"], "decay", "{a}");
    assert!(
        a["warnings"]
            .to_string()
            .contains("still decaying at the end of the run"),
        "{a}"
    );
    // A genuine freeplay LCO at 30 m/s stays an LCO.
    let r = run(a1_freeplay(
        json!({"kind": "simulate", "speed_m_s": 30, "t_end_s": 20}),
    ));
    assert_eq!(r["analyses"][0]["result"]["classification"], "lco", "{r}");
}

fn sim_result(r: &Value) -> &Value {
    let a = &r["analyses"][0];
    assert_eq!(a["status"], "ok", "{a}");
    &a["result"]
}

fn fp_sim(fp: Value, ic_deg: f64) -> Value {
    json!({"version": 1, "airfoil": {"preset": "A1"},
        "nonlinearities": [fp],
        "analyses": [{"kind": "simulate", "speed_m_s": 30, "t_end_s": 20,
            "initial_conditions": [{"dof": 2, "displacement_deg": ic_deg}]}]})
}

/// F12: a symmetric freeplay LCO (x(t + T/2) = −x(t)) has zero mean; over the whole periods
/// of its steady window the computed mean is zero to the trapezoidal rule's error on a motion
/// whose third derivative jumps at the four gap-edge crossings of a period: about
/// `Δt⁴ ω_β² |β̇| / T` ≈ (1e-3 s)⁴ · 7.7e3 1/s² · 3 rad/s / 0.066 s ≈ 3.5e-7 rad per edge
/// before cancellation, i.e. below 1e-6 of the ~1.9° (0.034 rad) amplitude at Δt = 1 ms,
/// whichever window (start) the run has (was 0.00314°, 1.6e-3 of it). Mirror-symmetric gaps
/// with mirrored starts give exactly mirrored motions: opposite means to rounding.
#[test]
fn lco_mean_is_over_whole_periods() {
    for ic in [1.0, -0.7, 2.0] {
        let r = run(fp_sim(
            json!({"kind": "freeplay", "dof": 2, "delta_deg": 0.5}),
            ic,
        ));
        let res = sim_result(&r);
        assert_eq!(res["classification"], "lco", "{res}");
        let amp = 0.5 * res["dofs"][0]["peak_to_peak_deg"].as_f64().unwrap();
        let mean = res["mean_deg"].as_f64().unwrap();
        assert!(
            mean.abs() < 1e-6 * amp,
            "start {ic}: mean {mean} deg, amplitude {amp} deg"
        );
    }
    let asym = |l: f64, r: f64, ic: f64| {
        let r = run(fp_sim(
            json!({"kind": "freeplay", "dof": 2, "delta_left_deg": l, "delta_right_deg": r}),
            ic,
        ));
        let res = sim_result(&r).clone();
        assert_eq!(res["classification"], "lco", "{res}");
        (
            res["mean_deg"].as_f64().unwrap(),
            0.5 * res["dofs"][0]["peak_to_peak_deg"].as_f64().unwrap(),
        )
    };
    let ((a, amp), (b, _)) = (asym(0.25, 0.75, 1.0), asym(0.75, 0.25, -1.0));
    assert!(a.abs() > 1e-3, "{a}");
    assert!((a + b).abs() <= 1e-9 * a.abs(), "{a} vs {b}");
    // The same start (not mirrored): the windows differ, each mean is within the bound above.
    let (c, _) = asym(0.75, 0.25, 1.0);
    assert!((a + c).abs() <= 2e-6 * amp, "{a} vs {c} (amplitude {amp})");
}

/// F6: a plunge freeplay of ±1 mm at 30 m/s lets the section slide to the edge of its gap and
/// stay there: a drift at about −1 mm, whose mean is that level, not 0.
#[test]
fn a_drift_reports_its_level_as_mean() {
    let r = run(findings("F6_drift_mean_zero.json"));
    let p = &r["analyses"][0]["result"]["branches"][0]["points"][0];
    assert_eq!(p["classification"], "drift", "{p}");
    let mean = p["mean_m"].as_f64().unwrap();
    let (lo, hi) = (
        p["dofs"][0]["min_m"].as_f64(),
        p["dofs"][0]["max_m"].as_f64(),
    );
    assert!(
        (mean + 1e-3).abs() < 1e-4,
        "mean {mean} m (extremes {lo:?} – {hi:?})"
    );
}

/// F13: the default 1° start on β (0.01745 rad) is already beyond a divergence bound of 0.01:
/// every run would stop as divergent at t = 0. Refused by check, naming both fields.
#[test]
fn an_initial_state_beyond_the_divergence_bound_is_refused() {
    let p = problems(&findings("F13_ic_beyond_divergence_bound.json"));
    assert_eq!(p.len(), 1, "{p:?}");
    assert_eq!(
        p[0].path, "analyses[0].integration.divergence_bound",
        "{p:?}"
    );
    assert!(
        p[0].message.contains("value 0.01") && p[0].message.contains("initial condition 1 deg"),
        "{p:?}"
    );
    let with_ic = |ic: Value, bound: f64| {
        a1_freeplay(json!({"kind": "simulate", "speed_m_s": 30, "t_end_s": 5,
            "initial_conditions": [ic], "integration": {"divergence_bound": bound}}))
    };
    let p = problems(&with_ic(json!({"dof": 1, "velocity_deg_s": 120.0}), 2.0));
    assert_eq!(p.len(), 1, "{p:?}");
    assert_eq!(
        p[0].path, "analyses[0].initial_conditions[0].velocity_deg_s",
        "{p:?}"
    );
    assert!(
        p[0].message
            .contains("analyses[0].integration.divergence_bound = 2"),
        "{p:?}"
    );
    // 120°/s = 2.094 rad/s; a bound of 2.1 holds it.
    assert!(problems(&with_ic(json!({"dof": 1, "velocity_deg_s": 120.0}), 2.1)).is_empty());
    let p = problems(&json!({"version": 1, "airfoil": {"preset": "A1"},
        "analyses": [{"kind": "poincare", "speed_m_s": 30, "t_end_s": 1, "t_from_s": 0,
            "section": {"dof": 2, "quantity": "displacement", "direction": "both"},
            "initial_conditions": [{"dof": 0, "displacement_m": 0.5}],
            "integration": {"divergence_bound": 0.1}}]}));
    assert_eq!(p.len(), 1, "{p:?}");
    assert_eq!(
        p[0].path, "analyses[0].initial_conditions[0].displacement_m",
        "{p:?}"
    );
}
