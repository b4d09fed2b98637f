//! `freeplay export-modal` (issue 13): the round trip of a typical section through a
//! modal-model file with Karpel's minimum-state fit, and every way the command can fail —
//! each with its documented exit code (1 for I/O: the scenario unreadable, the output not
//! writable; 2 for bad input), a message naming the file or the JSON path, and no output
//! file (complete or partial) and no temporary left behind.

use std::path::{Path, PathBuf};

use crate::common::{freeplay, freeplay_closed_stdout, listing, run_ok, scenario_file, tmp};
use aeromodel::{Preset, TypicalSection};
use dynsys::exact_flutter_points;
use serde_json::{json, Value};

/// A1 with a flutter analysis, with the given aerodynamics.
fn a1(aero: Value) -> Value {
    json!({
        "version": 1,
        "airfoil": {"preset": "A1"},
        "aerodynamics": aero,
        "analyses": [{"kind": "flutter", "v_min_m_s": 0.1, "v_max_m_s": 60.0, "n_points": 600}]
    })
}

/// `freeplay run SCENARIO --json`: its results.
fn run(dir: &Path, scenario: &Path) -> Value {
    let out = dir.join(format!(
        "out-{}",
        scenario.file_stem().unwrap().to_string_lossy()
    ));
    run_ok(scenario, &out, &[]);
    serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap()
}

fn flutter_speed(r: &Value) -> f64 {
    r["analyses"][0]["result"]["flutter_speed_m_s"]
        .as_f64()
        .unwrap()
}

/// Item 1: A1 exported by `export-modal` (inline JSON and `.npy`) and read back with
/// `"rfa": "minimum-state"` is the preset's minimum-state model: the table is the preset's
/// own RFA grid with the exact Theodorsen samples (JSON numbers round-trip exactly, `.npy` is
/// binary), so the alternating least squares make the same sweeps to the same `A`, `D`, `E`
/// and the flutter speed is the preset's to round-off (asserted: 1e-9 m/s; the fit reports
/// and sweep counts equal). Hence its distance from the exact flutter determinant's V_F
/// (Theodorsen, no RFA; `dynsys::exact`, an independent computation) is the section's —
/// +0.074 % recorded for A1 (dynsys/tests/minstate.rs) — asserted within 0.2 %.
#[test]
fn a1_exported_and_read_back_with_minimum_state_is_the_preset() {
    let dir = tmp("export-ms");
    let preset = scenario_file(
        &dir,
        "a1-ms.json",
        &a1(json!({"rfa": "minimum-state"})).to_string(),
    );
    let reference = run(&dir, &preset);
    let v_preset = flutter_speed(&reference);
    let fit = &reference["analyses"][0]["result"]["rfa"];
    assert_eq!(fit["method"], "minimum-state", "{fit}");

    let s = TypicalSection::new(Preset::A1.params()).unwrap();
    let exact = exact_flutter_points(&s, 1.225, &s.stiffness(), 1e-3, 300.0, 4000).unwrap();
    let v_exact = exact
        .iter()
        .map(|e| e.speed)
        .min_by(|a, b| (a - v_preset).abs().total_cmp(&(b - v_preset).abs()))
        .expect("an exact flutter point");

    for npy in [false, true] {
        let name = if npy { "a1-npy" } else { "a1-inline" };
        let file = dir.join(format!("{name}.json"));
        let mut args = vec![
            "export-modal",
            preset.to_str().unwrap(),
            "--out",
            file.to_str().unwrap(),
        ];
        if npy {
            args.push("--npy");
        }
        let o = freeplay(&args);
        assert_eq!(o.code, 0, "{}", o.stderr);
        let modal = scenario_file(
            &dir,
            &format!("{name}-ms.json"),
            &json!({
                "version": 1,
                "airfoil": {"modal": {"file": format!("{name}.json")}},
                "aerodynamics": {"rfa": "minimum-state"},
                "analyses": [{"kind": "flutter", "v_min_m_s": 0.1, "v_max_m_s": 60.0,
                              "n_points": 600}]
            })
            .to_string(),
        );
        let r = run(&dir, &modal);
        let v = flutter_speed(&r);
        let res = &r["analyses"][0]["result"];
        assert!(
            (v - v_preset).abs() <= 1e-9,
            "{name}: {v} vs preset {v_preset}"
        );
        assert_eq!(
            res["rfa"], *fit,
            "{name}: the same fit, state size and sweeps"
        );
        assert_eq!(r["modal"]["fit"]["method"], "minimum-state", "{name}");
        assert_eq!(
            r["modal"]["fit"]["worst_rel_error"], fit["worst_rel_error"],
            "{name}: the fit report over the table"
        );
        assert_eq!(r["modal"]["fit"]["iterations"], fit["iterations"], "{name}");
        let (d_modal, d_preset) = (v / v_exact - 1.0, v_preset / v_exact - 1.0);
        println!(
            "{name}: V_F minimum-state {v:.6} m/s (preset {v_preset:.6}), exact {v_exact:.4}: \
             {:+.4} % (preset {:+.4} %)",
            100.0 * d_modal,
            100.0 * d_preset
        );
        assert!((d_modal - d_preset).abs() < 1e-10, "{name}");
        assert!(d_modal.abs() < 2e-3, "{name}: {v} vs exact {v_exact}");
    }
}

/// Runs `export-modal` and asserts the failure: `code`, a message on stderr containing every
/// one of `names`, nothing on stdout, and `dir` unchanged (no output, no temporary).
fn fails(dir: &Path, args: &[&str], code: i32, names: &[&str]) -> String {
    let before = listing(dir);
    let mut all = vec!["export-modal"];
    all.extend_from_slice(args);
    let o = freeplay(&all);
    assert_eq!(o.code, code, "{args:?}: {}", o.stderr);
    assert!(o.stdout.is_empty(), "{args:?}: stdout {}", o.stdout);
    for n in names {
        assert!(
            o.stderr.contains(n),
            "{args:?}: {} does not name {n}",
            o.stderr
        );
    }
    assert!(!o.stderr.contains("panicked"), "{args:?}: {}", o.stderr);
    assert_eq!(listing(dir), before, "{args:?}: files written");
    o.stderr
}

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Item 2: the input errors. A missing scenario file is an I/O error (exit 1, naming the
/// file); malformed JSON and an invalid modal model are bad input (exit 2, one message per
/// problem naming its JSON path), and nothing is written.
#[test]
fn bad_scenarios_are_refused_and_nothing_is_written() {
    let dir = tmp("export-bad-input");
    let out_dir = dir.join("out");
    std::fs::create_dir(&out_dir).unwrap();
    let out = out_dir.join("m.json");
    let missing = dir.join("missing.json");
    fails(
        &out_dir,
        &[path(&missing), "--out", path(&out)],
        1,
        &["error: reading", "missing.json"],
    );
    fails(
        &out_dir,
        &[path(&missing), "--out", path(&out), "--npy"],
        1,
        &["missing.json"],
    );

    let text = a1(json!({})).to_string();
    let malformed = scenario_file(&dir, "malformed.json", &text[..text.len() / 2]);
    fails(
        &out_dir,
        &[path(&malformed), "--out", path(&out)],
        2,
        &["malformed.json", "problem"],
    );

    // A modal model whose mass matrix is not symmetric: its JSON path and why.
    let mut m: Value =
        serde_json::from_str(&std::fs::read_to_string(export_a1(&dir, "good")).unwrap()).unwrap();
    m["mass"][0][1] = json!(1.0);
    let bad = scenario_file(
        &dir,
        "bad-model.json",
        &json!({
            "version": 1, "airfoil": {"modal": m},
            "analyses": [{"kind": "flutter", "v_max_m_s": 60.0}]
        })
        .to_string(),
    );
    let err = fails(
        &out_dir,
        &[path(&bad), "--out", path(&out), "--npy"],
        2,
        &["airfoil.modal.mass", "symmetric"],
    );
    assert!(
        err.lines().any(|l| l.starts_with("  airfoil.modal.mass: ")),
        "{err}"
    );
    // A field out of range in the scenario itself: named with its path and allowed range.
    let bad_lags = scenario_file(
        &dir,
        "bad-lags.json",
        &a1(json!({"rfa": "minimum-state", "lags": [-0.1]})).to_string(),
    );
    fails(
        &out_dir,
        &[path(&bad_lags), "--out", path(&out)],
        2,
        &["aerodynamics.lags"],
    );
    assert!(listing(&out_dir).is_empty());
}

/// A1 exported inline into `dir/NAME.json` (a valid modal model to break).
fn export_a1(dir: &Path, name: &str) -> PathBuf {
    let s = scenario_file(
        dir,
        &format!("{name}-scenario.json"),
        &a1(json!({})).to_string(),
    );
    let out = dir.join(format!("{name}.json"));
    let o = freeplay(&["export-modal", path(&s), "--out", path(&out)]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    out
}

/// Item 2: the output errors, all I/O errors (exit 1) naming the path: a directory that does
/// not exist, a regular file where the directory should be (also for the `.npy` files, which
/// go next to FILE), an existing directory where a file (FILE or one of its `.npy` files) is
/// to be written, and a directory nothing can be written to. In each case no file — not the
/// modal-model file, not one of the `.npy` files, no temporary — is written, and an existing
/// FILE keeps its old contents.
#[test]
fn unwritable_outputs_are_refused_and_nothing_is_written() {
    let dir = tmp("export-bad-output");
    let scenario = scenario_file(&dir, "a1.json", &a1(json!({})).to_string());
    let s = path(&scenario);
    let out_dir = dir.join("out");
    std::fs::create_dir(&out_dir).unwrap();

    let nowhere = out_dir.join("no-such-dir").join("m.json");
    for npy in [false, true] {
        let mut args = vec![s, "--out", path(&nowhere)];
        if npy {
            args.push("--npy");
        }
        fails(&out_dir, &args, 1, &["writing", "no-such-dir"]);
    }

    // A regular file where the output directory should be.
    let plain = out_dir.join("plain.txt");
    std::fs::write(&plain, "not a directory").unwrap();
    let under_file = plain.join("m.json");
    for npy in [false, true] {
        let mut args = vec![s, "--out", path(&under_file)];
        if npy {
            args.push("--npy");
        }
        fails(&out_dir, &args, 1, &["plain.txt", "not a directory"]);
    }

    // FILE itself an existing directory.
    let is_dir = out_dir.join("taken.json");
    std::fs::create_dir(&is_dir).unwrap();
    fails(
        &out_dir,
        &[s, "--out", path(&is_dir)],
        1,
        &["taken.json", "is a directory"],
    );

    // --npy: one of the .npy files (the last one, `STEM-gaf.npy`) an existing directory; an
    // existing FILE keeps its contents and none of the other .npy files appears.
    let old = out_dir.join("m.json");
    std::fs::write(&old, "old contents").unwrap();
    std::fs::create_dir(out_dir.join("m-gaf.npy")).unwrap();
    fails(
        &out_dir,
        &[s, "--out", path(&old), "--npy"],
        1,
        &["m-gaf.npy", "is a directory"],
    );
    assert_eq!(std::fs::read_to_string(&old).unwrap(), "old contents");

    // A directory nothing can be created in: /proc (a read-only virtual file system, even
    // for root), and a directory without write permission when not running as root.
    #[cfg(target_os = "linux")]
    {
        let o = freeplay(&["export-modal", s, "--out", "/proc/freeplay-m.json", "--npy"]);
        assert_eq!(o.code, 1, "{}", o.stderr);
        assert!(o.stderr.contains("/proc/freeplay-m"), "{}", o.stderr);
        assert!(o.stdout.is_empty());
        assert!(!Path::new("/proc/freeplay-m.json").exists());
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt as _;
        let ro = dir.join("read-only");
        std::fs::create_dir(&ro).unwrap();
        std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o555)).unwrap();
        let probe = ro.join("probe");
        let root = std::fs::write(&probe, "").is_ok();
        let _ = std::fs::remove_file(&probe);
        if !root {
            fails(
                &ro,
                &[s, "--out", path(&ro.join("m.json"))],
                1,
                &["read-only", "m.json"],
            );
        }
        std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o755)).unwrap();
    }
}

/// Item 2: `export-modal` prints the paths it wrote. With stdout closed before it writes, the
/// files are complete all the same and the program ends quietly (exit 0, no panic, no
/// "Broken pipe"); the files are those of an export with stdout open.
#[test]
fn a_closed_stdout_leaves_complete_files() {
    let dir = tmp("export-pipe");
    let scenario = scenario_file(&dir, "a1.json", &a1(json!({})).to_string());
    let open = dir.join("open");
    let closed = dir.join("closed");
    for d in [&open, &closed] {
        std::fs::create_dir(d).unwrap();
    }
    let o = freeplay(&[
        "export-modal",
        path(&scenario),
        "--out",
        path(&open.join("m.json")),
        "--npy",
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert_eq!(o.stdout.lines().count(), 6, "{}", o.stdout);
    let o = freeplay_closed_stdout(&[
        "export-modal",
        path(&scenario),
        "--out",
        path(&closed.join("m.json")),
        "--npy",
    ]);
    let err = &o.stderr;
    assert_eq!(o.code, 0, "{err}");
    assert!(
        !err.contains("panicked") && !err.contains("Broken pipe"),
        "{err}"
    );
    assert_eq!(listing(&closed), listing(&open));
    for f in listing(&open) {
        assert_eq!(
            std::fs::read(open.join(&f)).unwrap(),
            std::fs::read(closed.join(&f)).unwrap(),
            "{f}"
        );
    }
}
