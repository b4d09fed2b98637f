//! Repository rules, enforced by `cargo test` (ARCHITECTURE.md, "Architecture invariants").

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// The workspace's crates under `crates/`, from the root manifest's `members`.
fn workspace_crates() -> Vec<String> {
    let text = std::fs::read_to_string(root().join("Cargo.toml")).unwrap();
    let doc: toml::Table = text.parse().unwrap();
    doc["workspace"]["members"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|m| m.as_str()?.strip_prefix("crates/").map(String::from))
        .collect()
}

fn manifest(krate: &str) -> toml::Table {
    let path = root().join("crates").join(krate).join("Cargo.toml");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.parse().unwrap()
}

/// Direct dependencies a manifest names (normal, dev and build).
fn direct_deps(doc: &toml::Table) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for section in ["dependencies", "dev-dependencies", "build-dependencies"] {
        if let Some(t) = doc.get(section).and_then(|v| v.as_table()) {
            out.extend(t.keys().cloned());
        }
    }
    out
}

/// The layers, lowest first, and the workspace crates each may depend on (ARCHITECTURE.md).
const ALLOWED: &[(&str, &[&str])] = &[
    ("aeromodel", &[]),
    ("henon", &[]),
    // Tests only: the render check of figures (a dev-dependency of the program and the
    // reproduction).
    ("svgcheck", &[]),
    // Generic lifting-surface aerodynamics (vortex and doublet lattice): boxes, Mach numbers
    // and reduced frequencies, nothing of freeplay or of the workspace's models.
    ("dlm", &[]),
    ("dynsys", &["aeromodel", "henon"]),
    // Generic periodic-orbit mathematics over the integrator (no aeroelastic knowledge).
    ("orbits", &["henon"]),
    ("freqdomain", &["aeromodel", "dynsys", "henon"]),
    (
        "studies",
        &["aeromodel", "dynsys", "henon", "orbits", "freqdomain"],
    ),
    (
        "scenario",
        &[
            "aeromodel",
            "dynsys",
            "henon",
            "orbits",
            "freqdomain",
            "studies",
        ],
    ),
    (
        "reproduce",
        &[
            "aeromodel",
            "dynsys",
            "henon",
            "orbits",
            "freqdomain",
            "studies",
            "svgcheck",
        ],
    ),
    (
        "freeplay",
        &[
            "aeromodel",
            "dynsys",
            "henon",
            "orbits",
            "freqdomain",
            "studies",
            "scenario",
            "svgcheck",
        ],
    ),
    // The Python package `freeplay_lco` (crates/python): the other top layer, a front end over
    // the scenario layer beside the program (never below it, never using it).
    (
        "python",
        &[
            "dlm",
            "aeromodel",
            "dynsys",
            "henon",
            "orbits",
            "freqdomain",
            "studies",
            "scenario",
        ],
    ),
];

/// **Architecture invariant:** dependencies point one way. `henon` and `aeromodel` import no
/// workspace crate; `dynsys` builds on `aeromodel` (and may implement `henon`'s traits);
/// `freqdomain` on `aeromodel` and `dynsys`; `studies` on the numerical crates; `scenario` and
/// `reproduce` on `studies` (neither on the other); only the front ends — the `freeplay`
/// program and the Python package (`python`) — see `scenario`. A crate missing from the table fails the test: a new crate is placed
/// deliberately.
#[test]
fn dependency_direction_is_respected() {
    let crates = workspace_crates();
    assert!(crates.len() >= 8, "workspace members: {crates:?}");
    for krate in &crates {
        let ok = ALLOWED
            .iter()
            .find(|(k, _)| k == krate)
            .unwrap_or_else(|| panic!("crate {krate} is not placed in the layer table"))
            .1;
        for dep in direct_deps(&manifest(krate)) {
            if crates.contains(&dep) {
                assert!(
                    ok.contains(&dep.as_str()),
                    "{krate} must not depend on {dep}"
                );
            }
        }
    }
}

/// **Architecture invariant:** the lifting-surface aerodynamics (`dlm`) is generic: its
/// normal dependencies are the linear algebra, the complex numbers and the thread pool only.
#[test]
fn dlm_depends_only_on_faer_num_complex_and_rayon() {
    let deps = normal_deps(&manifest("dlm"));
    for d in &deps {
        assert!(
            ["faer", "num-complex", "rayon"].contains(&d.as_str()),
            "dlm must not depend on {d}"
        );
    }
}

/// Normal dependencies a manifest names (what a downstream user of the crate compiles).
fn normal_deps(doc: &toml::Table) -> Vec<String> {
    doc.get("dependencies")
        .and_then(|v| v.as_table())
        .map(|t| t.keys().cloned().collect())
        .unwrap_or_default()
}

/// Packages a user of workspace crate `start` compiles: its normal dependencies, theirs, and so
/// on. Workspace crates are expanded from their manifests (Cargo.lock mixes in their
/// dev-dependencies, e.g. criterion, which pulls clap for its own command line); registry
/// packages from Cargo.lock (which holds only their normal and build dependencies).
fn lock_closure(start: &str) -> BTreeSet<String> {
    let text = std::fs::read_to_string(root().join("Cargo.lock")).unwrap();
    let doc: toml::Table = text.parse().unwrap();
    let packages = doc["package"].as_array().unwrap();
    let members = workspace_crates();
    let deps_of = |name: &str| -> Vec<String> {
        if members.iter().any(|m| m == name) {
            return normal_deps(&manifest(name));
        }
        packages
            .iter()
            .filter(|p| p["name"].as_str() == Some(name))
            .flat_map(|p| {
                p.get("dependencies")
                    .and_then(|d| d.as_array())
                    .into_iter()
                    .flatten()
                    // Entries are "name" or "name version" when several versions are locked.
                    .filter_map(|d| d.as_str()?.split(' ').next().map(String::from))
            })
            .collect()
    };
    let mut seen = BTreeSet::new();
    let mut todo = vec![start.to_string()];
    while let Some(n) = todo.pop() {
        for d in deps_of(&n) {
            if seen.insert(d.clone()) {
                todo.push(d);
            }
        }
    }
    seen
}

/// **Architecture invariant:** the command line (clap) lives in the program crate only. A user
/// of the study library, the scenario layer or the aerodynamics does not compile it, directly
/// or through another crate.
#[test]
fn only_the_program_depends_on_clap() {
    for krate in workspace_crates() {
        let direct = normal_deps(&manifest(&krate)).iter().any(|d| d == "clap");
        let reached = lock_closure(&krate).contains("clap");
        if krate == "freeplay" {
            assert!(
                direct,
                "the freeplay program parses its command line with clap"
            );
        } else {
            assert!(!direct && !reached, "{krate} must not depend on clap");
        }
    }
    for other in ["xtask", "tests"] {
        let text = std::fs::read_to_string(root().join(other).join("Cargo.toml")).unwrap();
        let doc: toml::Table = text.parse().unwrap();
        assert!(
            !direct_deps(&doc).contains("clap"),
            "{other} must not depend on clap"
        );
    }
}

/// The lock-file walk sees transitive dependencies (so the clap rule above can fail).
#[test]
fn lock_closure_is_transitive() {
    let from_freeplay = lock_closure("freeplay");
    assert!(from_freeplay.contains("clap") && from_freeplay.contains("clap_builder"));
    assert!(lock_closure("studies").contains("faer"));
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// Every Rust file opens with a `//!` doc saying what it holds (and, for numerical code, the
/// thesis section it implements).
#[test]
fn every_source_file_opens_with_a_module_doc() {
    let mut files = Vec::new();
    for d in ["crates", "xtask", "tests"] {
        rust_files(&root().join(d), &mut files);
    }
    assert!(files.len() > 10);
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        let first = text.lines().find(|l| !l.trim().is_empty()).unwrap_or("");
        assert!(
            first.starts_with("//!"),
            "{} does not start with a //! doc",
            f.display()
        );
    }
}

/// Issue 25 (docs/testing.md): each package's integration tests are one binary, so the test
/// command links one per package instead of one per file. A package with more than one file
/// in its `tests/` sets `autotests = false` and lists `tests/main.rs` as a `[[test]]`; every
/// other file there is then a module of it (`mod name;`) or its own `[[test]]` (with a reason
/// in Cargo.toml), so that no test file is left out of the build.
#[test]
fn integration_tests_are_one_binary_per_package_and_every_file_is_built() {
    let mut packages: Vec<PathBuf> = workspace_crates()
        .iter()
        .map(|k| root().join("crates").join(k))
        .collect();
    packages.push(root().join("tests"));
    let mut merged = 0;
    for dir in packages {
        let tests = dir.join("tests");
        let Ok(entries) = std::fs::read_dir(&tests) else {
            continue;
        };
        let mut files: Vec<String> = entries
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "rs"))
            .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
            .collect();
        files.sort();
        let doc: toml::Table = std::fs::read_to_string(dir.join("Cargo.toml"))
            .unwrap()
            .parse()
            .unwrap();
        let autotests = doc["package"]
            .get("autotests")
            .and_then(|v| v.as_bool())
            .unwrap_or(true);
        if autotests {
            assert!(
                files.len() <= 1,
                "{}: {} test files, each its own binary: make them modules of tests/main.rs",
                dir.display(),
                files.len()
            );
            continue;
        }
        merged += 1;
        let targets: Vec<String> = doc
            .get("test")
            .and_then(|t| t.as_array())
            .map(|a| {
                a.iter()
                    .filter_map(|t| t.get("path")?.as_str())
                    .filter_map(|p| p.strip_prefix("tests/")?.strip_suffix(".rs"))
                    .map(String::from)
                    .collect()
            })
            .unwrap_or_default();
        assert!(
            targets.iter().any(|t| t == "main"),
            "{}: autotests = false without tests/main.rs",
            dir.display()
        );
        let main = std::fs::read_to_string(tests.join("main.rs")).unwrap();
        let modules: BTreeSet<&str> = main
            .lines()
            .filter_map(|l| l.trim().strip_prefix("mod ")?.strip_suffix(';'))
            .collect();
        for f in &files {
            assert!(
                targets.contains(f) || modules.contains(f.as_str()),
                "{}/tests/{f}.rs is neither a module of tests/main.rs nor a [[test]]: it is never built",
                dir.display()
            );
        }
        if tests.join("common").is_dir() {
            assert!(
                modules.contains("common"),
                "{}: tests/common is not a module",
                dir.display()
            );
        }
    }
    assert!(merged >= 9, "{merged} packages with one test binary");
}
