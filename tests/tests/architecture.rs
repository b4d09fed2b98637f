//! Repository rules, enforced by `cargo test` (ARCHITECTURE.md, "Architecture invariants").

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

const WORKSPACE_CRATES: &[&str] = &["aeromodel", "dynsys", "henon", "freqdomain", "studies"];

/// Workspace crates a crate's manifest depends on (normal, dev and build dependencies).
fn workspace_deps(krate: &str) -> BTreeSet<String> {
    let path = root().join("crates").join(krate).join("Cargo.toml");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let doc: toml::Table = text.parse().unwrap();
    let mut out = BTreeSet::new();
    for section in ["dependencies", "dev-dependencies", "build-dependencies"] {
        if let Some(t) = doc.get(section).and_then(|v| v.as_table()) {
            for name in t.keys() {
                if WORKSPACE_CRATES.contains(&name.as_str()) {
                    out.insert(name.clone());
                }
            }
        }
    }
    out
}

/// **Architecture invariant:** dependencies point one way. `henon` and `aeromodel` import no
/// workspace crate; `dynsys` builds on `aeromodel` (and may implement `henon`'s traits);
/// `freqdomain` on `aeromodel` and `dynsys`; only `studies` sees everything.
#[test]
fn dependency_direction_is_respected() {
    let allowed: &[(&str, &[&str])] = &[
        ("aeromodel", &[]),
        ("henon", &[]),
        ("dynsys", &["aeromodel", "henon"]),
        ("freqdomain", &["aeromodel", "dynsys", "henon"]),
        ("studies", &["aeromodel", "dynsys", "henon", "freqdomain"]),
    ];
    for (krate, ok) in allowed {
        for dep in workspace_deps(krate) {
            assert!(
                ok.contains(&dep.as_str()),
                "{krate} must not depend on {dep}"
            );
        }
    }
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
