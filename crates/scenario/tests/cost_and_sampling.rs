//! Issue 24, items 9 and 19: the work estimate of `lco-continuation` against measured runs of
//! different sizes, and `simulate`'s history sampled at exactly the requested `sample_dt_s`.
//!
//! The cost test measures the CPU time of a process, which the other tests of the binary
//! would add to if they ran beside it: it runs itself alone in a child process of the test
//! binary ([`MEASURE_ALONE`]).

use scenario::{self, NoProgress};
use serde_json::{json, Value};

/// Set (by the cost test, for its child process only) where the cost test measures: a child
/// process of the test binary that runs that test alone.
const MEASURE_ALONE: &str = "SCENARIO_COST_TEST_ALONE";

fn a1(analyses: Value) -> Value {
    json!({"version": 1, "name": "x", "airfoil": {"preset": "A1"},
           "nonlinearities": [{"kind": "freeplay", "dof": 2, "delta_deg": 0.5}],
           "analyses": analyses})
}

fn checked(s: &Value) -> (scenario::Scenario, scenario::Built) {
    scenario::check(&s.to_string()).unwrap_or_else(|p| panic!("rejected {p:?}"))
}

/// `(results.json, files)` of a run.
fn run(s: &Value) -> (Value, Vec<(String, Vec<u8>)>) {
    let (s, b) = checked(s);
    let out = scenario::run::run(&s, &b, &NoProgress);
    let r = serde_json::from_str(&scenario::output::results_json(&out)).unwrap();
    (r, out.files)
}

fn simulate(extra: Value) -> Value {
    let mut sim = json!({"kind": "simulate", "speed_m_s": 30.0, "t_end_s": 20.0,
                         "initial_conditions": [{"dof": 2, "displacement_deg": 1.0}]});
    for (k, v) in extra.as_object().unwrap() {
        sim[k] = v.clone();
    }
    a1(json!([sim]))
}

/// The reported case: A1 at 30 m/s for 20 s with `sample_dt_s` 0.005 (also the default) had a
/// history of 20 001 rows, one per 1 ms step, and said so in `n_samples`. It has 4001, at
/// `t = k·0.005`, and `n_samples` is the CSV's row count.
#[test]
fn simulate_history_has_one_row_per_sample_dt() {
    for extra in [json!({"sample_dt_s": 0.005}), json!({})] {
        let (r, files) = run(&simulate(extra.clone()));
        let res = &r["analyses"][0]["result"];
        assert_eq!(res["n_samples"].as_u64(), Some(4001), "{extra}: {res}");
        let csv = files
            .iter()
            .find(|(n, _)| n.ends_with(".history.csv"))
            .map(|(_, b)| String::from_utf8(b.clone()).unwrap())
            .unwrap();
        let rows: Vec<&str> = csv.lines().skip(1).collect();
        assert_eq!(rows.len(), 4001);
        for (k, row) in rows.iter().enumerate() {
            let t: f64 = row.split(',').next().unwrap().parse().unwrap();
            assert!((t - 0.005 * k as f64).abs() < 1e-12, "row {k}: t = {t}");
        }
        // The figures still draw the motion finely (the exact history is sampled again over
        // their window): more than 20 points a period of the 8 periods they show.
        let svg = files
            .iter()
            .find(|(n, _)| n.ends_with(".history.svg"))
            .map(|(_, b)| String::from_utf8(b.clone()).unwrap())
            .unwrap();
        // The longest polyline is the history (the others are axes and ticks).
        let points = svg
            .split("<polyline")
            .skip(1)
            .filter_map(|p| p.split("points=\"").nth(1)?.split('"').next())
            .map(|p| p.split_whitespace().count())
            .max()
            .unwrap();
        assert!(points > 8 * 20, "{points} points in the history figure");
    }
}

/// A sampling interval that is not a whole number of steps (1.5 steps of 1 ms) samples the
/// exact state at `k·1.5 ms`, also between switchings: the same states as a run whose steps
/// end on those times (0.5 ms steps, every third one).
#[test]
fn simulate_samples_between_steps_are_exact_states() {
    let (s1, b1) = checked(&simulate(
        json!({"t_end_s": 3.0, "sample_dt_s": 0.0015, "integration": {"dt_s": 0.001}}),
    ));
    let (s2, b2) = checked(&simulate(
        json!({"t_end_s": 3.0, "sample_dt_s": 0.0015, "integration": {"dt_s": 0.0005}}),
    ));
    let one = scenario::run::simulate_run(&s1, &b1, 0, &NoProgress, true).unwrap();
    let two = scenario::run::simulate_run(&s2, &b2, 0, &NoProgress, true).unwrap();
    assert_eq!(one.history.samples.len(), 2001);
    assert_eq!(two.history.samples.len(), one.history.samples.len());
    let switches = one
        .history
        .events
        .iter()
        .filter(|e| matches!(e.kind, henon::EventKind::Switch { .. }))
        .count();
    assert!(switches > 100, "{switches} switchings");
    let size = one
        .history
        .samples
        .iter()
        .flat_map(|q| q.x.iter())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    for (k, (a, b)) in one
        .history
        .samples
        .iter()
        .zip(&two.history.samples)
        .enumerate()
    {
        assert!((a.t - 0.0015 * k as f64).abs() < 1e-12, "{k}: t = {}", a.t);
        assert!((a.t - b.t).abs() < 1e-12);
        for (p, q) in a.x.iter().zip(&b.x) {
            assert!((p - q).abs() <= 1e-9 * size, "{k}: {p} vs {q}");
        }
    }
    assert_eq!(one.result.n_samples, 2001);
}

/// `lco.sample_dt_s` of 1.5 steps: the spectrum's samples were every second step (2 ms) but
/// read as 1.5 ms apart, so f₁ came out 4/3 of the detector's frequency. Sampled at exactly
/// 1.5 ms, f₁ is the detector's frequency.
#[test]
fn spectrum_sampling_between_steps_gives_the_true_frequency() {
    let (r, _) = run(&simulate(json!({"t_end_s": 20.0,
        "lco": {"sample_dt_s": 0.0015}, "integration": {"dt_s": 0.001}})));
    let res = &r["analyses"][0]["result"];
    let f1 = res["f1_hz"].as_f64().unwrap();
    let f = res["lco_frequency_hz"].as_f64().unwrap();
    assert!(
        (f1 / f - 1.0).abs() < 1e-3,
        "f1 = {f1} Hz, detector {f} Hz: {res}"
    );
    assert_eq!(res["spectrum_dt_s"].as_f64(), Some(0.0015));
}

/// CPU seconds (user + system) of this process so far, from `/proc/self/stat` (clock ticks of
/// 1/100 s, Linux' USER_HZ); `None` elsewhere.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name (which may hold spaces) in parentheses.
    let rest = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let (utime, stime): (f64, f64) = (f.get(11)?.parse().ok()?, f.get(12)?.parse().ok()?);
    Some((utime + stime) / 100.0)
}

/// An `lco-continuation` in airspeed from a time run at 110 m/s (30 m/s for A1) whose walk
/// down reaches the bound in a few points and whose walk up ends at `max_points`: the
/// estimate's upper end is what it does. The estimate counts the time run's whole
/// `t_settle_s`; the runs settle after 18.0 s (A1) and 19.8 s (the two-aileron wing), so
/// `t_settle_s` is 22 s rather than the default 60 s, which would count 3× the steps the run
/// takes (for the wing, as many seconds as its orbits).
fn continuation(
    airfoil: Value,
    nl: Value,
    dof: Value,
    segments: usize,
    max_points: usize,
) -> Value {
    let a1 = airfoil["preset"] == "A1";
    let (from, to, v) = if a1 {
        (29.0, 45.0, 30.0)
    } else {
        (108.0, 140.0, 110.0)
    };
    json!({"version": 1, "name": "x", "airfoil": airfoil, "nonlinearities": nl,
           "analyses": [{"kind": "lco-continuation", "parameter": "airspeed",
                         "from": from, "to": to, "max_points": max_points,
                         "branch_switching": false, "segments": segments,
                         "observe": [dof],
                         "start": {"speed_m_s": v, "t_settle_s": 22.0,
                                   "initial_conditions": [{"dof": dof, "displacement_deg": 1.0}]}}]})
}

fn a1_continuation(segments: usize, max_points: usize) -> Value {
    continuation(
        json!({"preset": "A1"}),
        json!([{"kind": "freeplay", "dof": 2, "delta_deg": 0.5}]),
        json!(2),
        segments,
        max_points,
    )
}

/// A Goland wing (3 bending, 3 torsion modes) with two ailerons, each with a ±0.25° freeplay:
/// 72 states.
fn two_aileron_continuation(max_points: usize) -> Value {
    let aileron = |y0: f64, y1: f64| {
        json!({"y_start": y0, "y_end": y1, "hinge": 0.75, "i_beta": 0.348, "s_beta": 1.143,
               "k_beta": 6287.0})
    };
    continuation(
        json!({"wing": {"preset": "goland", "n_bending": 3, "n_torsion": 3,
                        "ailerons": [aileron(3.658, 4.166), aileron(4.166, 4.674)]}}),
        json!([{"kind": "freeplay", "dof": "aileron_1", "delta_deg": 0.25},
               {"kind": "freeplay", "dof": "aileron_2", "delta_deg": 0.25}]),
        json!("aileron_1"),
        1,
        max_points,
    )
}

/// The estimate of `lco-continuation` against the CPU time of real runs of different sizes: A1
/// (27 states) with 8 and 32 shooting segments, and a two-aileron wing (72 states). An early
/// estimate (400 steps of n² per orbit, whatever the segments) was 7× low with 32 segments; a
/// later one (`n³` per orbit and segment) 2.6× high for the wing against A1 with 32 segments,
/// with a spread of 2.8–3.4 here.
///
/// What must hold on any machine is the estimate's *scaling* with the work: the ratios
/// estimate/measured of the three runs agree within a factor of 3. Their common level is the
/// machine's speed against the reference machine of `scenario::cost`, and on the reference
/// machine itself it moved by a factor of 4 with the load (0.60–1.26 at load 15 on 2026-12-21,
/// 2.5–5.0 at load 5 on 2026-12-24): it is printed, not asserted.
///
/// The test binary runs every test of the crate on parallel threads of one process, so the
/// test runs itself again in a child process of the binary, alone (`--exact`, one thread), and
/// measures there; here it passes when the child ran it and it passed.
#[test]
fn continuation_estimate_scales_within_a_factor_3_of_measured_runs() {
    if std::env::var_os(MEASURE_ALONE).is_none() {
        let module = module_path!().split_once("::").map_or("", |m| m.1);
        let name =
            format!("{module}::continuation_estimate_scales_within_a_factor_3_of_measured_runs");
        let out = std::process::Command::new(std::env::current_exe().unwrap())
            .args([name.as_str(), "--exact", "--nocapture", "--test-threads=1"])
            .env(MEASURE_ALONE, "1")
            .output()
            .unwrap();
        let (stdout, stderr) = (
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr),
        );
        eprint!("{stderr}");
        assert!(
            out.status.success() && stdout.contains("test result: ok. 1 passed"),
            "{name} alone: {}\n{stdout}\n{stderr}",
            out.status
        );
        return;
    }
    faer::set_global_parallelism(faer::Par::Seq);
    let cases = [
        ("A1, 8 segments", a1_continuation(8, 20)),
        ("A1, 32 segments", a1_continuation(32, 20)),
        ("two-aileron wing", two_aileron_continuation(20)),
    ];
    let mut ratios = Vec::new();
    for (what, s) in cases {
        let (s, b) = checked(&s);
        let est = scenario::analysis::estimate(&s, &b).remove(0);
        let Some(t0) = cpu_seconds() else { return };
        let out = scenario::run::run(&s, &b, &NoProgress);
        let t = cpu_seconds().unwrap() - t0;
        let r: Value = serde_json::from_str(&scenario::output::results_json(&out)).unwrap();
        let res = &r["analyses"][0]["result"];
        assert!(
            res["branches"][0]["n_points"].as_u64().unwrap() >= 20,
            "{what}: {res}"
        );
        let ratio = est.seconds / t;
        eprintln!(
            "{what}: estimated {:.2} s, measured {t:.2} s CPU ({ratio:.2})",
            est.seconds
        );
        ratios.push((what, ratio, est));
    }
    let lo = ratios.iter().map(|r| r.1).fold(f64::INFINITY, f64::min);
    let hi = ratios.iter().map(|r| r.1).fold(0.0, f64::max);
    assert!(
        hi / lo <= 3.0,
        "estimate/measured ratios {:?} spread by {:.2} (> 3): the estimate does not scale with the work",
        ratios
            .iter()
            .map(|r| (r.0, r.1, r.2.what.clone()))
            .collect::<Vec<_>>(),
        hi / lo
    );
}

/// The estimate counts what the continuation may do: every branch (with branch switching, up
/// to `max_branches`), its `max_points` and `report_at` orbits, and the segments (a
/// describing-function start shoots with 8). The reported wing run (Goland-aileron, 95–125
/// m/s, 55 s) is not over the 5-minute threshold.
#[test]
fn continuation_estimate_scales_with_branches_points_and_segments() {
    let est = |s: Value| {
        let (s, b) = checked(&s);
        scenario::analysis::estimate(&s, &b).remove(0)
    };
    let with = |k: &str, v: Value| {
        let mut s = a1_continuation(1, 100);
        s["analyses"][0][k] = v;
        s
    };
    let one = est(a1_continuation(1, 100));
    let orbit = scenario::cost::orbit_seconds(27, 1);
    let settle = one.seconds - 100.0 * orbit;
    assert!(settle > 0.0 && settle < one.seconds);
    let switching = est(with("branch_switching", json!(true)));
    assert!((switching.seconds - settle - 8.0 * 100.0 * orbit).abs() < 1e-9 * one.seconds);
    let four = {
        let mut s = with("branch_switching", json!(true));
        s["analyses"][0]["max_branches"] = json!(4);
        est(s)
    };
    assert!((four.seconds - settle - 4.0 * 100.0 * orbit).abs() < 1e-9 * one.seconds);
    let reports = est(with("report_at", json!([30.0, 35.0])));
    assert!((reports.seconds - settle - 102.0 * orbit).abs() < 1e-9 * one.seconds);
    let s64 = est(a1_continuation(64, 100));
    assert!(s64.seconds > 20.0 * one.seconds, "{s64:?} vs {one:?}");
    let mut df = a1_continuation(1, 100);
    df["analyses"][0]["start"] = json!({"describing_function": {"speed_m_s": 30.0}});
    df["analyses"][0]
        .as_object_mut()
        .unwrap()
        .remove("segments");
    let df = est(df);
    assert!((df.seconds - 100.0 * scenario::cost::orbit_seconds(27, 8)).abs() < 1e-9 * df.seconds);
    assert!(one.what.contains("100 points") && s64.what.contains("64 shooting segments"));
    let wing = est(json!({"version": 1, "name": "x",
        "airfoil": {"wing": {"preset": "goland-aileron"}},
        "nonlinearities": [{"kind": "freeplay", "dof": "aileron", "delta_deg": 0.25}],
        "analyses": [{"kind": "lco-continuation", "parameter": "airspeed", "from": 95.0,
                      "to": 125.0, "observe": ["aileron"],
                      "start": {"speed_m_s": 110.0,
                                "initial_conditions": [{"dof": "aileron", "displacement_deg": 1.0}]}}]}));
    assert_eq!(wing.state_size, 117);
    assert!(!wing.over_threshold && wing.warning().is_none(), "{wing:?}");
}

/// A map's estimate is its cases times the inner analysis' estimate, and a map over the
/// threshold is told it can be split into shards: issue 28's 10⁴-case onset map (estimated at
/// 10.8 h; its 40-case sample as one map took 7.3 CPU-s per case, about 10 h on two cores).
#[test]
fn a_map_estimate_is_its_cases_times_the_inner_one_and_a_long_map_is_pointed_to_shards() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/performance/a1-onset-map-10k.json"
    );
    let mut s: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let map = {
        let (sc, b) = checked(&s);
        scenario::analysis::estimate(&sc, &b).remove(0)
    };
    let inner = s["analyses"][0]["inner"].take();
    s["analyses"] = json!([inner]);
    let one = {
        let (sc, b) = checked(&s);
        scenario::analysis::estimate(&sc, &b).remove(0)
    };
    assert!((map.seconds - 1e4 * one.seconds).abs() <= 1e-9 * map.seconds);
    assert!(map.seconds > 3600.0 && one.warning().is_none(), "{map:?}");
    let w = map.warning().unwrap();
    assert!(
        w.contains("10000 cases") && w.contains("freeplay shard"),
        "{w}"
    );
}
