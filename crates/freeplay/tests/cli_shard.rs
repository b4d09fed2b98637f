//! `freeplay shard` and `freeplay merge` (issue 15) through the built program and the
//! shard directory's own `submit.sbatch`, run without Slurm (`SLURM_ARRAY_TASK_ID=K bash
//! submit.sbatch` in the directory): merges of 1, 2 and 3 shards are byte for byte the
//! output of one `freeplay run`; a missing shard is named and `--only-missing` re-creates just
//! it; results of another scenario and a case delivered twice are refused; bad requests
//! exit 2 and write nothing; an interrupted map run resumes from its finished cases.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::common::{freeplay, scenario_file, tmp};

/// A small map (2 × 2 cases, 3-speed airspeed sweeps) with every case's files kept.
const SMALL: &str = r#"{
  "version": 1,
  "name": "small map",
  "airfoil": {"preset": "A1"},
  "nonlinearities": [
    {"kind": "freeplay", "dof": 2, "delta_deg": 0.5},
    {"kind": "friction", "dof": 2, "torque_nm_per_m": 0.0}
  ],
  "analyses": [
    {"kind": "flutter", "v_max_m_s": 60.0, "speed_step_m_s": 0.5},
    {"kind": "map", "name": "m",
     "axes": [
       {"parameter": "freeplay-size", "nonlinearity": 0, "values": [0.5, 1.0]},
       {"parameter": "friction-torque", "nonlinearity": 1, "values": [0.0, 0.003]}
     ],
     "inner": {"kind": "bifurcation", "parameter": "airspeed", "from": 24.0, "to": 32.0,
               "n_points": 3, "t_max_s": 30.0},
     "case_files": true}
  ]
}"#;

/// Every file under `dir` (relative path → bytes), hidden ones included.
fn tree(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let mut todo = vec![PathBuf::new()];
    while let Some(rel) = todo.pop() {
        for e in std::fs::read_dir(dir.join(&rel)).unwrap() {
            let e = e.unwrap();
            let r = rel.join(e.file_name());
            if e.file_type().unwrap().is_dir() {
                todo.push(r);
            } else {
                out.push((
                    r.to_string_lossy().into_owned(),
                    std::fs::read(e.path()).unwrap(),
                ));
            }
        }
    }
    out.sort();
    out
}

/// Asserts two trees are equal, naming the first file that differs (not printing bytes).
fn same_tree(got: &[(String, Vec<u8>)], want: &[(String, Vec<u8>)], what: &str) {
    let names = |t: &[(String, Vec<u8>)]| t.iter().map(|f| f.0.clone()).collect::<Vec<_>>();
    assert_eq!(names(got), names(want), "{what}: other files");
    for (g, w) in got.iter().zip(want) {
        assert!(g.1 == w.1, "{what}: {} differs", g.0);
    }
}

/// Runs task `k` of the shard directory as the tests (and a user without Slurm) do.
fn task(dir: &Path, k: usize) {
    let o = Command::new("bash")
        .arg("submit.sbatch")
        .current_dir(dir)
        .env("SLURM_ARRAY_TASK_ID", k.to_string())
        .env("RAYON_NUM_THREADS", "1")
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "task {k}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

fn shard(scen: &Path, n: usize, dir: &Path, extra: &[&str]) -> common::Out {
    let mut args = vec![
        "shard",
        scen.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
    ];
    let n = n.to_string();
    args.extend(["--shards", &n]);
    args.extend(extra);
    freeplay(&args)
}

fn merge(dir: &Path, out: &Path) -> common::Out {
    freeplay(&[
        "merge",
        dir.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ])
}

#[test]
fn merged_shards_are_one_run_byte_for_byte_and_bad_shards_are_named() {
    let root = tmp("shard");
    let scen = scenario_file(&root, "small.json", SMALL);
    let single = root.join("single");
    let o = freeplay(&[
        "run",
        scen.to_str().unwrap(),
        "--out",
        single.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let want = tree(&single);
    assert!(want.iter().any(|f| f.0 == "m-case-3.points.csv"));
    for n in [1, 2, 3] {
        let dir = root.join(format!("shards{n}"));
        let o = shard(&scen, n, &dir, &[]);
        assert_eq!(o.code, 0, "{}", o.stderr);
        let sbatch = std::fs::read_to_string(dir.join("submit.sbatch")).unwrap();
        assert!(
            sbatch.contains(&format!("#SBATCH --array=0-{}", n - 1)),
            "{sbatch}"
        );
        assert!(sbatch.contains("#SBATCH --cpus-per-task=1"));
        for k in 0..n {
            assert!(dir.join(format!("shard-{k}.json")).is_file());
            task(&dir, k);
            assert!(dir.join(format!("shard-{k}/results.json")).is_file());
        }
        let out = root.join(format!("merged{n}"));
        let o = merge(&dir, &out);
        assert_eq!(o.code, 0, "{n} shards: {}", o.stderr);
        assert_eq!(
            tree(&out),
            want,
            "{n} shards: the merge differs from one run"
        );
    }

    // A killed (missing) shard is named, nothing is written, and --only-missing re-creates
    // just that one.
    let dir = root.join("shards3");
    let shard1 = std::fs::read(dir.join("shard-1.json")).unwrap();
    std::fs::remove_dir_all(dir.join("shard-1")).unwrap();
    std::fs::remove_file(dir.join("shard-1.json")).unwrap();
    let out = root.join("merged-missing");
    let o = merge(&dir, &out);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(
        o.stderr.contains("shard-1: no shard-1/results.json"),
        "{}",
        o.stderr
    );
    assert!(!o.stderr.contains("shard-0:") && !o.stderr.contains("shard-2:"));
    assert!(!out.exists());
    let o = shard(&scen, 3, &dir, &["--only-missing"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert_eq!(o.stdout.trim(), "1");
    assert_eq!(std::fs::read(dir.join("shard-1.json")).unwrap(), shard1);
    task(&dir, 1);
    assert_eq!(merge(&dir, &out).code, 0);
    same_tree(&tree(&out), &want, "after --only-missing");
    // Nothing missing now.
    assert_eq!(shard(&scen, 3, &dir, &["--only-missing"]).stdout.trim(), "");
    // --only-missing with another shard count refuses.
    assert_eq!(shard(&scen, 2, &dir, &["--only-missing"]).code, 2);

    // Results of another scenario (hash mismatch) are refused.
    let r0 = dir.join("shard-0/results.json");
    let good = std::fs::read_to_string(&r0).unwrap();
    std::fs::write(&r0, good.replacen("\"small map\"", "\"other map\"", 1)).unwrap();
    let o = merge(&dir, &root.join("merged-hash"));
    assert_eq!(o.code, 2);
    assert!(
        o.stderr
            .contains("shard-0: shard-0/results.json was computed from another scenario"),
        "{}",
        o.stderr
    );
    std::fs::write(&r0, &good).unwrap();

    // A case delivered by a second shard is refused.
    let r2 = dir.join("shard-2/results.json");
    let text2 = std::fs::read_to_string(&r2).unwrap();
    let mut v2: serde_json::Value = serde_json::from_str(&text2).unwrap();
    let v0: serde_json::Value = serde_json::from_str(&good).unwrap();
    let stolen = v0["analyses"][0]["result"]["cases"][0].clone();
    v2["analyses"][0]["result"]["cases"]
        .as_array_mut()
        .unwrap()
        .push(stolen);
    std::fs::write(&r2, serde_json::to_string_pretty(&v2).unwrap()).unwrap();
    let o = merge(&dir, &root.join("merged-dup"));
    assert_eq!(o.code, 2);
    assert!(
        o.stderr
            .contains("shard-2: case 0 of m does not belong to this shard"),
        "{}",
        o.stderr
    );
    std::fs::write(&r2, &text2).unwrap();
    assert_eq!(merge(&dir, &root.join("merged-again")).code, 0);
}

#[test]
fn bad_shard_requests_exit_2_and_write_nothing() {
    let root = tmp("shard-bad");
    let scen = scenario_file(&root, "small.json", SMALL);
    for (n, words) in [
        (0, "allowed 1 <= shards <= 4"),
        (5, "allowed 1 <= shards <= 4"),
    ] {
        let dir = root.join(format!("d{n}"));
        let o = shard(&scen, n, &dir, &[]);
        assert_eq!(o.code, 2, "{}", o.stderr);
        assert!(o.stderr.contains(words), "{}", o.stderr);
        assert!(!dir.exists());
    }
    let flutter = scenario_file(
        &root,
        "flutter.json",
        r#"{"version": 1, "airfoil": {"preset": "A1"}, "analyses": [{"kind": "flutter"}]}"#,
    );
    let o = shard(&flutter, 2, &root.join("d"), &[]);
    assert_eq!(o.code, 2);
    assert!(o.stderr.contains("no map analysis"), "{}", o.stderr);
    let bad = scenario_file(
        &root,
        "bad.json",
        &SMALL.replace("\"values\": [0.5, 1.0]", "\"values\": [0.5, -1.0]"),
    );
    let o = shard(&bad, 2, &root.join("d"), &[]);
    assert_eq!(o.code, 2);
    assert!(
        o.stderr.contains("analyses[1].axes[0].values[1]"),
        "{}",
        o.stderr
    );
    assert!(!root.join("d").exists());
    // The same scenario is refused by `run` too, with nothing written.
    let d = root.join("d");
    let o = freeplay(&["run", bad.to_str().unwrap(), "--out", d.to_str().unwrap()]);
    assert_eq!(o.code, 2);
    assert!(
        o.stderr.contains(
            "analyses[1].axes[0].values[1]: value -1 is out of range: allowed 0 <= value <= 10000 deg"
        ),
        "{}",
        o.stderr
    );
    assert!(!d.exists() && !root.join(".d.cases").exists());
    // A non-empty directory is refused without --only-missing.
    let o = shard(&scen, 2, &root, &[]);
    assert_eq!(o.code, 2);
    assert!(
        o.stderr
            .contains("is not empty: choose a new directory, or give --only-missing"),
        "{}",
        o.stderr
    );
    // The shard library's parameters by the program's flags.
    let o = shard(&scen, 0, &root.join("zero"), &[]);
    assert_eq!(o.code, 2);
    assert!(
        o.stderr
            .contains("error: --shards: value 0 is out of range: allowed 1 <= shards <= "),
        "{}",
        o.stderr
    );
    let o = shard(&scen, 2, &root.join("cpus"), &["--cpus-per-task", "0"]);
    assert_eq!(o.code, 2);
    assert!(
        o.stderr
            .contains("error: --cpus-per-task: value 0 is out of range: allowed 1 to 4096"),
        "{}",
        o.stderr
    );
    // A task index beyond the shards.
    let dir = root.join("ok");
    assert_eq!(shard(&scen, 2, &dir, &[]).code, 0);
    let o = Command::new("bash")
        .arg("submit.sbatch")
        .current_dir(&dir)
        .env("SLURM_ARRAY_TASK_ID", "2")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    // `--freeplay NAME`: the tasks find the program on PATH (e.g. after `module load`).
    let dir = root.join("on-path");
    assert_eq!(shard(&scen, 1, &dir, &["--freeplay", "freeplay"]).code, 0);
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(m["freeplay"], "freeplay");
    let bin = Path::new(env!("CARGO_BIN_EXE_freeplay")).parent().unwrap();
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let o = Command::new("bash")
        .arg("submit.sbatch")
        .current_dir(&dir)
        .env("SLURM_ARRAY_TASK_ID", "0")
        .env("PATH", path)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(dir.join("shard-0/results.json").is_file());
    // Merging a directory that is no shard directory.
    let o = merge(&root, &root.join("out"));
    assert_eq!(o.code, 2);
    assert!(o.stderr.contains("manifest.json"), "{}", o.stderr);
}

#[test]
fn an_interrupted_map_run_resumes_from_its_finished_cases() {
    let root = tmp("resume");
    let scen = scenario_file(&root, "small.json", SMALL);
    let full = root.join("full");
    assert_eq!(
        freeplay(&[
            "run",
            scen.to_str().unwrap(),
            "--out",
            full.to_str().unwrap(),
            "--quiet"
        ])
        .code,
        0
    );
    // Start a run, kill it once its first case is stored.
    let out = root.join("out");
    let store = root.join(".out.cases/m");
    let mut child = Command::new(env!("CARGO_BIN_EXE_freeplay"))
        .args([
            "run",
            scen.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .env("RAYON_NUM_THREADS", "1")
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let t0 = std::time::Instant::now();
    let stored = |d: &Path| {
        std::fs::read_dir(d).map_or(0, |r| {
            r.filter(|e| {
                e.as_ref()
                    .is_ok_and(|e| e.file_name().to_string_lossy().starts_with("case-"))
            })
            .count()
        })
    };
    while stored(&store) == 0 && t0.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().unwrap();
    let _ = child.wait();
    if out.exists() {
        // The run finished before it could be killed: nothing to resume on this machine.
        return;
    }
    let before = stored(&store);
    assert!(before >= 1);
    let o = freeplay(&[
        "run",
        scen.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let reused = o.stderr.matches(" reused in ").count();
    assert_eq!(reused, before, "{}", o.stderr);
    assert_eq!(
        reused + o.stderr.matches(" done in ").count(),
        4,
        "{}",
        o.stderr
    );
    same_tree(&tree(&out), &tree(&full), "resumed");
    assert!(
        !root.join(".out.cases").exists(),
        "the store is removed once written"
    );
}

/// A map of `n` short `simulate` cases (cheap: what is tested is the shard index and the
/// merge's progress, not the numbers).
fn many_cases(n: usize) -> String {
    let values: Vec<String> = (1..=n).map(|i| format!("{:.2}", i as f64 * 0.01)).collect();
    format!(
        r#"{{
  "version": 1,
  "name": "many cases",
  "airfoil": {{"preset": "A1"}},
  "nonlinearities": [{{"kind": "freeplay", "dof": 2, "delta_deg": 0.5}}],
  "analyses": [
    {{"kind": "map", "name": "m",
     "axes": [{{"parameter": "freeplay-size", "nonlinearity": 0, "values": [{}]}}],
     "inner": {{"kind": "simulate", "speed_m_s": 20.0, "t_end_s": 0.05}}}}
  ]
}}"#,
        values.join(", ")
    )
}

#[test]
fn merge_progress_lines_come_in_case_order() {
    // Issue 24 item 16: the merge printed its per-case lines in the order rayon's threads
    // reached them ("case 80 (1/160)", "case 0 (2/160)", …; on this 2-core machine one merge
    // in two of 160 cases, every merge of 400). Several merges, each in order.
    let root = tmp("shard-order");
    let n = 160;
    let scen = scenario_file(&root, "many.json", &many_cases(n));
    let dir = root.join("d");
    assert_eq!(shard(&scen, 2, &dir, &[]).code, 0);
    task(&dir, 0);
    task(&dir, 1);
    let want: Vec<(usize, usize)> = (0..n).map(|i| (i, i + 1)).collect();
    for attempt in 0..5 {
        let out = root.join(format!("merged{attempt}"));
        let o = Command::new(env!("CARGO_BIN_EXE_freeplay"))
            .args([
                "merge",
                dir.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ])
            .env("RAYON_NUM_THREADS", "8")
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{stderr}");
        // `m: case 3 (4/160) merged in …`: (case, count) of every line.
        let lines: Vec<(usize, usize)> = stderr
            .lines()
            .filter(|l| l.contains(" merged in "))
            .filter_map(|l| {
                let rest = l.split_once(": case ")?.1;
                let (case, rest) = rest.split_once(" (")?;
                let (k, _) = rest.split_once('/')?;
                Some((case.parse().ok()?, k.parse().ok()?))
            })
            .collect();
        assert!(lines == want, "merge {attempt} out of order: {lines:?}");
    }
}

#[test]
fn a_task_index_with_leading_zeros_runs_the_shard_it_names() {
    // Issue 24 item 16: SLURM_ARRAY_TASK_ID=01 passed the index check of submit.sbatch,
    // then failed on shard-01.json (exit 1). The index is normalised to the files' names.
    let root = tmp("shard-index");
    let scen = scenario_file(&root, "many.json", &many_cases(4));
    let dir = root.join("d");
    assert_eq!(shard(&scen, 2, &dir, &[]).code, 0);
    let run = |id: &str| {
        Command::new("bash")
            .arg("submit.sbatch")
            .current_dir(&dir)
            .env("SLURM_ARRAY_TASK_ID", id)
            .env("RAYON_NUM_THREADS", "1")
            .output()
            .unwrap()
    };
    for (id, k) in [("01", 1), ("000", 0)] {
        let o = run(id);
        assert!(
            o.status.success(),
            "{id}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(
            dir.join(format!("shard-{k}/results.json")).is_file(),
            "{id}"
        );
    }
    assert!(!dir.join("shard-01").exists() && !dir.join("shard-000").exists());
    // The two tasks are the whole map.
    assert_eq!(merge(&dir, &root.join("merged")).code, 0);
    // Out of range or not a number: exit 2, with the index as given.
    for (id, words) in [
        (
            "02",
            "SLURM_ARRAY_TASK_ID=02 is out of range: allowed 0 to 1",
        ),
        (
            "99999999999999999999",
            "SLURM_ARRAY_TASK_ID=99999999999999999999 is out of range",
        ),
        ("1x", "is not a shard index"),
        ("-1", "is not a shard index"),
        ("", "SLURM_ARRAY_TASK_ID is not set"),
    ] {
        let o = run(id);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{id:?}: {err}");
        assert!(err.contains(words), "{id:?}: {err}");
    }
}
