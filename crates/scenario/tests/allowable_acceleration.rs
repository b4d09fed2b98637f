//! The peak-acceleration criterion of `freeplay-allowable` (issue 28, item 3): the peak
//! acceleration of a point over an exact orbit against an independent finite-difference
//! computation on a finely sampled period of the same orbit; its independence of the sample
//! count; homogeneity (the allowable gap is exactly the limit over the largest peak per unit
//! gap); with friction, the bisection's bracket against time runs at its ends; the bisection's
//! per-speed brackets; and the point's validation.

use scenario::{output, NoProgress};
use serde_json::{json, Value};
use studies::acceleration::{orbit_peak_acceleration, DEFAULT_SAMPLES};
use studies::sweep::Method;

fn example(name: &str) -> Value {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(format!("{name}.json"));
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

fn run(v: &Value) -> Value {
    let (s, b) = scenario::check(&v.to_string()).unwrap();
    let out = scenario::run::run(&s, &b, &NoProgress);
    serde_json::from_str(&output::results_json(&out)).unwrap()
}

/// A1's trailing edge (x/b = 1): `z = h + b(1 − a)α + b(1 − c)β` (Eq. 4's kinematics).
fn trailing_edge_weights(b: &scenario::Built) -> Vec<f64> {
    let p = b.params.as_ref().unwrap();
    vec![1.0, p.b * (1.0 - p.a), p.b * (1.0 - p.c.unwrap())]
}

/// The continuation of `a1-allowable-acceleration.json` alone, as an `lco-continuation`.
fn continuation_alone(v: &Value) -> Value {
    let mut alone = v.clone();
    let mut k = v["analyses"][0]["continuation"].clone();
    k["kind"] = json!("lco-continuation");
    k["acceleration_at"] = v["analyses"][0]["acceleration_at"].clone();
    alone["analyses"] = json!([k]);
    alone
}

#[test]
fn peak_acceleration_equals_finite_differences_of_the_sampled_orbit() {
    let v = continuation_alone(&example("a1-allowable-acceleration"));
    let (sc, built) = scenario::check(&v.to_string()).unwrap();
    let scenario::analysis::AnalysisSpec::LcoContinuation(k) = &sc.analyses[0].spec else {
        panic!("an lco-continuation");
    };
    let (family, _, ex) = scenario::analysis::continuation::exploration(&sc, &built, k).unwrap();
    let w = trailing_edge_weights(&built);
    let branch = &ex.branches[0];
    // Three orbits along the branch (low, middle, high speed).
    let picks = [0, branch.points.len() / 2, branch.points.len() - 1];
    let results = run(&v);
    let points = results["analyses"][0]["result"]["branches"][0]["points"]
        .as_array()
        .unwrap()
        .clone();
    for &i in &picks {
        let p = &branch.points[i];
        let o = &p.orbit;
        let peak = orbit_peak_acceleration(&family, p.value, o, &w, DEFAULT_SAMPLES).unwrap();
        // The scenario's result is this computation, bit for bit.
        assert_eq!(
            points[i]["peak_acceleration_m_s2"].as_f64(),
            Some(peak.peak),
            "point {i}"
        );
        // The located extremes make the peak independent of the sampling grid.
        for n in [64, 1024] {
            let other = orbit_peak_acceleration(&family, p.value, o, &w, n).unwrap();
            assert!(
                (other.peak - peak.peak).abs() <= 1e-12 * peak.peak,
                "{n} samples: {} vs {}",
                other.peak,
                peak.peak
            );
        }
        assert!(peak.located >= 2, "extremes located inside regions");
        // Independent: the displacement z = wᵀu of the point on 40 000 exact steps of the
        // period (u read from the state, never its derivative) and its central second
        // difference, the largest |D²z| refined by the parabola through its neighbours.
        // Truncation (2πh/T)²/12 · (harmonic content) ≈ 1e-8 relative, rounding
        // ε/(ωh)² ≈ 1e-8: 1e-6 leaves room for both.
        let case = family.case_at(p.value).unwrap();
        let sys =
            dynsys::AeroPiecewise::new(&case.model, case.speed, &case.nonlinearities).unwrap();
        let n = 40_000;
        let h = o.period / n as f64;
        let settings = henon::Settings::new(h, 2.0 * o.period)
            .unwrap()
            .with_sampling(1);
        let out =
            studies::sweep::integrate(&sys, Method::Exact, &o.states[0], &settings, &[]).unwrap();
        let model = &case.model;
        let z: Vec<f64> = out
            .samples
            .iter()
            .map(|s| {
                let u = model.physical_displacements(&s.x);
                u.iter().zip(&w).map(|(a, b)| a * b).sum()
            })
            .collect();
        let d2: Vec<f64> = (1..z.len() - 1)
            .map(|j| (z[j + 1] - 2.0 * z[j] + z[j - 1]) / (h * h))
            .collect();
        let (j, _) = d2
            .iter()
            .enumerate()
            .skip(1)
            .take(d2.len() - 2)
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
            .unwrap();
        let (a, b, c) = (d2[j - 1].abs(), d2[j].abs(), d2[j + 1].abs());
        let fd = b + (a - c) * (a - c) / (8.0 * (2.0 * b - a - c));
        eprintln!(
            "orbit {i} at {} m/s: peak {} m/s^2, finite differences {fd} (rel. {:.1e})",
            p.value,
            peak.peak,
            (fd - peak.peak).abs() / peak.peak
        );
        assert!(
            (fd - peak.peak).abs() <= 1e-6 * peak.peak,
            "orbit {i} at {} m/s: finite differences {fd} vs {}",
            p.value,
            peak.peak
        );
    }
}

#[test]
fn pure_freeplay_allowable_gap_is_the_limit_over_the_largest_peak_per_gap() {
    let v = example("a1-allowable-acceleration");
    let r = run(&v);
    let a = &r["analyses"][0];
    assert_eq!(a["status"], "ok", "{a}");
    let x = &a["result"];
    assert_eq!(x["method"], "homogeneity");
    assert_eq!(x["limited_by"], "acceleration");
    let limit = v["analyses"][0]["acceleration_limit_m_s2"]
        .as_f64()
        .unwrap();
    let delta = v["nonlinearities"][0]["delta_deg"].as_f64().unwrap();
    let c = &run(&continuation_alone(&v))["analyses"][0]["result"];
    let max_per_gap = c["branches"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|b| b["points"].as_array().unwrap())
        .chain(c["reported"].as_array().unwrap())
        .filter(|p| p["stable"] == true)
        .filter(|p| (5.0..=45.0).contains(&p["value"].as_f64().unwrap()))
        .map(|p| p["peak_acceleration_m_s2"].as_f64().unwrap() / delta)
        .fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(x["max_acceleration_per_gap"].as_f64(), Some(max_per_gap));
    let allowable = x["allowable_gap"].as_f64().unwrap();
    assert_eq!(
        allowable,
        limit / max_per_gap,
        "exactly limit / max(peak/δ)"
    );
    // Homogeneity, not a formula: at 3 times the gap (the start scaled with it) the same.
    let mut big = v.clone();
    big["nonlinearities"][0]["delta_deg"] = json!(3.0 * delta);
    big["analyses"][0]["continuation"]["start"]["initial_conditions"][0]["displacement_deg"] =
        json!(3.0);
    let g3 = run(&big)["analyses"][0]["result"]["allowable_gap"]
        .as_f64()
        .unwrap();
    assert!(
        (g3 - allowable).abs() <= 1e-9 * allowable,
        "{g3} vs {allowable}"
    );
}

/// The peak acceleration of the trailing edge over the last `window` s of a time run of
/// `t_end` s from `x0` (exact propagator): the state equation `ẋ = A_r x + b_r` at every
/// step of 1e-4 s (and on both sides of every switching), the largest |z̈| refined by the
/// parabola through its neighbours — another integration than the continuation's orbits.
fn time_run_peak(v: &Value, gap: f64, speed: f64, t_end: f64) -> (f64, f64) {
    use henon::PiecewiseRhs as _;
    let mut s = v.clone();
    s["nonlinearities"][0]["delta_deg"] = json!(gap);
    let (_, built) = scenario::check(&s.to_string()).unwrap();
    let w = trailing_edge_weights(&built);
    let model = &built.model;
    let sys = dynsys::AeroPiecewise::new(model, speed, &built.nonlinearities).unwrap();
    let mut x0 = vec![0.0; model.n_states()];
    x0[model.displacement_index(2).unwrap()] = 3f64.to_radians();
    let window = 3.0;
    let settings = henon::Settings::new(1e-4, t_end)
        .unwrap()
        .with_sampling(1)
        .with_recording_from(t_end - window);
    let out = studies::sweep::integrate(&sys, Method::Exact, &x0, &settings, &[]).unwrap();
    let n = model.n();
    let t = model.basis();
    let accel = |r: usize, x: &[f64]| -> f64 {
        let mut dx = vec![0.0; x.len()];
        sys.rhs(r, 0.0, x, &mut dx);
        (0..model.n_phys())
            .map(|l| w[l] * (0..n).map(|j| t[(l, j)] * dx[j]).sum::<f64>())
            .sum()
    };
    let a: Vec<f64> = out
        .samples
        .iter()
        .map(|s| accel(s.region, &s.x).abs())
        .collect();
    let mut peak = 0.0f64;
    for j in 1..a.len() - 1 {
        if a[j] >= a[j - 1]
            && a[j] >= a[j + 1]
            && out.samples[j - 1].region == out.samples[j + 1].region
        {
            let (p, q, r) = (a[j - 1], a[j], a[j + 1]);
            let den = 2.0 * q - p - r;
            let v = if den > 0.0 {
                q + (p - r) * (p - r) / (8.0 * den)
            } else {
                q
            };
            peak = peak.max(v);
        } else {
            peak = peak.max(a[j]);
        }
    }
    for e in &out.events {
        if let henon::EventKind::Switch { from, to, .. } = e.kind {
            peak = peak.max(accel(from, &e.x).abs()).max(accel(to, &e.x).abs());
        }
    }
    // β's half peak-to-peak over the window: an LCO, not a decay, if it is outside the gap.
    let k = model.displacement_index(2).unwrap();
    let (lo, hi) = out
        .samples
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
            (lo.min(s.x[k]), hi.max(s.x[k]))
        });
    (peak, 0.5 * (hi - lo).to_degrees())
}

#[test]
fn with_friction_the_acceleration_bracket_is_confirmed_by_time_runs_at_its_ends() {
    let mut v = example("a1-allowable-friction");
    let limit = 60.0;
    let alloc = &mut v["analyses"][0];
    alloc.as_object_mut().unwrap().remove("amplitude_limit_deg");
    alloc["acceleration_limit_m_s2"] = json!(limit);
    alloc["acceleration_at"] = json!({"x_over_b": 1.0});
    let r = run(&v);
    let a = &r["analyses"][0];
    assert_eq!(a["status"], "ok", "{a}");
    let x = &a["result"];
    assert_eq!(x["method"], "bisection");
    assert_eq!(x["limited_by"], "acceleration");
    let [lo, hi] = [0, 1].map(|i| x["bracket"][i].as_f64().unwrap());
    assert!(lo < hi && hi - lo <= 0.01 * hi, "[{lo}, {hi}]");
    let steps = x["steps"].as_array().unwrap();
    let at = |g: f64| steps.iter().find(|s| s["gap"].as_f64() == Some(g)).unwrap();
    assert_eq!(at(lo)["passes"], true);
    assert_eq!(at(hi)["passes"], false);
    assert!(at(hi)["max_acceleration_m_s2"].as_f64().unwrap() > limit);
    assert!(at(lo)["max_acceleration_m_s2"].as_f64().unwrap() <= limit);
    let v_star = at(hi)["acceleration_speed_m_s"].as_f64().unwrap();
    // Time runs of 120 s from the continuation's own start (3° on beta).
    let (beyond, amp) = time_run_peak(&v, hi, v_star, 120.0);
    eprintln!("bracket [{lo}, {hi}] deg; time run at {hi} deg, {v_star} m/s: {beyond} m/s^2");
    assert!(amp > hi, "an LCO at the failing end: {amp}°");
    assert!(
        beyond > limit,
        "just beyond the bracket: {beyond} m/s^2 at {v_star} m/s"
    );
    for u in [10.0, 20.0, 30.0, 40.0, v_star] {
        let (within, _) = time_run_peak(&v, lo, u, 120.0);
        eprintln!("time run at {lo} deg, {u} m/s: {within} m/s^2");
        assert!(
            within <= limit,
            "at the passing end {lo}°, {u} m/s: {within} m/s^2 > {limit}"
        );
    }
    // The per-speed brackets come from the same steps: at the worst report_at speed the
    // bracket is no wider than the steps there; every passes_up_to passes at that speed.
    let brackets = x["speed_brackets"].as_array().unwrap();
    assert_eq!(brackets.len(), 4);
    for b in brackets {
        let u = b["speed_m_s"].as_f64();
        let p = b["passes_up_to"].as_f64().unwrap();
        let passes_there = |g: f64| {
            at(g)["speeds"]
                .as_array()
                .unwrap()
                .iter()
                .find(|s| s["speed_m_s"].as_f64() == u)
                .unwrap()["passes"]
                == true
        };
        assert!(passes_there(p));
        assert!(
            p >= lo,
            "a gap passing the whole range passes at each speed"
        );
        if let Some(f) = b["fails_from"].as_f64() {
            assert!(!passes_there(f) && f > p);
        }
    }
}

#[test]
fn bad_acceleration_points_are_named_with_their_path() {
    let problems = |v: &Value| -> Vec<String> {
        match scenario::check(&v.to_string()) {
            Ok(_) => Vec::new(),
            Err(p) => p
                .iter()
                .map(|p| format!("{}: {}", p.path, p.message))
                .collect(),
        }
    };
    let base = example("a1-allowable-acceleration");
    let with = |f: &dyn Fn(&mut Value)| {
        let mut v = base.clone();
        f(&mut v);
        problems(&v)
    };
    let has = |ps: &[String], path: &str, word: &str| {
        assert!(
            ps.iter().any(|p| p.starts_with(path) && p.contains(word)),
            "{path} / {word}: {ps:?}"
        );
    };
    let ps = with(&|v| v["analyses"][0]["acceleration_at"] = json!({"x_over_b": 1.5}));
    has(
        &ps,
        "analyses[0].acceleration_at.x_over_b",
        "-1 <= x/b <= 1",
    );
    let ps = with(&|v| {
        v["analyses"][0]["acceleration_at"] = json!({"span_station_m": 1.0, "chord_fraction": 0.5})
    });
    has(
        &ps,
        "analyses[0].acceleration_at.span_station_m",
        "strip-theory wing",
    );
    let ps = with(&|v| v["analyses"][0]["acceleration_at"] = json!({"dof_weights": [1.0, 0.0]}));
    has(&ps, "analyses[0].acceleration_at.dof_weights", "exactly 3");
    let ps = with(&|v| v["analyses"][0]["acceleration_at"] = json!({}));
    has(&ps, "analyses[0].acceleration_at", "exactly one");
    let ps = with(&|v| {
        v["analyses"][0]
            .as_object_mut()
            .unwrap()
            .remove("acceleration_at");
    });
    has(&ps, "analyses[0].acceleration_at", "missing");
    let ps = with(&|v| {
        v["analyses"][0]
            .as_object_mut()
            .unwrap()
            .remove("acceleration_limit_m_s2");
    });
    has(
        &ps,
        "analyses[0].amplitude_limit_deg",
        "acceleration_limit_m_s2",
    );
    let ps = with(&|v| v["analyses"][0]["acceleration_limit_m_s2"] = json!(-3.0));
    has(&ps, "analyses[0].acceleration_limit_m_s2", "0 < limit");
    let ps =
        with(&|v| v["analyses"][0]["continuation"]["acceleration_at"] = json!({"x_over_b": 1.0}));
    has(
        &ps,
        "analyses[0].continuation.acceleration_at",
        "not allowed",
    );
    // A wing: a span station beyond the semi-span is refused when checked, naming it.
    let mut wing = serde_json::from_str::<Value>(
        &std::fs::read_to_string(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../../examples/goland-aileron-freeplay.json"),
        )
        .unwrap(),
    )
    .unwrap();
    wing["analyses"] = json!([{
        "kind": "lco-continuation", "parameter": "airspeed", "from": 100.0, "to": 120.0,
        "start": {"speed_m_s": 110.0, "t_settle_s": 1.0},
        "acceleration_at": {"span_station_m": 9.0, "chord_fraction": 1.0}
    }]);
    let ps = problems(&wing);
    has(
        &ps,
        "analyses[0].acceleration_at.span_station_m",
        "semi-span",
    );
}

#[test]
fn a_wing_point_moves_with_the_modes_it_should() {
    // Goland wing with its aileron: the tip's leading and trailing edges, and a point on the
    // aileron aft of its hinge. Bending coordinates are tip deflections (φ(L) = 1), torsion
    // coordinates tip twists (ψ(L) = 1): at the tip z = w_i + (x − x_ea) θ_j exactly.
    let w = aeromodel::Wing::new(aeromodel::WingParams::goland_with_aileron(2, 2)).unwrap();
    let s = aeromodel::wing::GOLAND_SEGMENT;
    let tip = w.point_displacement(s.length, 1.0).unwrap();
    let arm = (1.0 - s.elastic_axis) * s.chord;
    for (got, want) in tip.iter().zip([1.0, 1.0, arm, arm, 0.0]) {
        assert!((got - want).abs() <= 1e-12, "{tip:?}");
    }
    let le = w.point_displacement(s.length, 0.0).unwrap();
    assert!((le[2] + s.elastic_axis * s.chord).abs() <= 1e-12, "{le:?}");
    let a = aeromodel::wing::goland_aileron();
    let y = 0.5 * (a.y_start + a.y_end);
    let on = w.point_displacement(y, 0.95).unwrap();
    assert!(
        (on[4] - (0.95 - a.hinge) * s.chord).abs() <= 1e-12,
        "{on:?}"
    );
    assert_eq!(w.point_displacement(y, a.hinge - 0.01).unwrap()[4], 0.0);
    // At the root the clamped modes do not move.
    let root = w.point_displacement(0.0, 1.0).unwrap();
    assert!(root[..4].iter().all(|v| v.abs() <= 1e-12), "{root:?}");
    assert!(w.point_displacement(7.0, 0.5).is_err());
}
