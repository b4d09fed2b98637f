//! The outputs users see stay byte-identical (issue 25, item 2): every example's files against
//! the SHA-256 saved in tests/golden/outputs.sha256.

use std::path::Path;

use crate::common::{example_run, examples};

/// Every file the program writes for each example (the run the example tests share) has the
/// SHA-256 saved in tests/golden/outputs.sha256 before the change under test (issue 25, item 2:
/// the outputs users see stay byte-identical; `cargo xtask golden --save` re-saves them when a
/// change is meant). The Python package's tests compare their runs with the same list.
#[test]
fn every_example_writes_its_saved_outputs_byte_for_byte() {
    use sha2::{Digest, Sha256};
    use std::collections::BTreeMap;
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/golden/outputs.sha256");
    let mut saved: BTreeMap<String, BTreeMap<String, String>> = BTreeMap::new();
    for line in std::fs::read_to_string(manifest).unwrap().lines() {
        let (digest, key) = line
            .split_once("  ")
            .expect("`<sha256>  <scenario>:<file>`");
        let (scenario, file) = key.split_once(':').expect("`<scenario>:<file>`");
        saved
            .entry(scenario.to_string())
            .or_default()
            .insert(file.to_string(), digest.to_string());
    }
    let mut moved = Vec::new();
    for p in examples() {
        let name = p.file_stem().unwrap().to_string_lossy().into_owned();
        let (_, out_dir) = example_run(&name);
        let mut written = BTreeMap::new();
        let mut stack = vec![out_dir.clone()];
        while let Some(dir) = stack.pop() {
            for e in std::fs::read_dir(&dir).unwrap() {
                let path = e.unwrap().path();
                if path.is_dir() {
                    stack.push(path);
                } else if path
                    .file_name()
                    .is_some_and(|f| f != ".freeplay-output.json")
                {
                    let rel = path
                        .strip_prefix(out_dir)
                        .unwrap()
                        .to_string_lossy()
                        .into_owned();
                    let digest = Sha256::digest(std::fs::read(&path).unwrap());
                    let hex: String = digest.iter().map(|b| format!("{b:02x}")).collect();
                    written.insert(rel, hex);
                }
            }
        }
        let key = format!("examples/{name}.json");
        let want = saved.get(&key).cloned().unwrap_or_default();
        for (file, digest) in &want {
            match written.get(file) {
                Some(d) if d == digest => {}
                Some(_) => moved.push(format!("{key}:{file} changed")),
                None => moved.push(format!("{key}:{file} not written")),
            }
        }
        for file in written.keys().filter(|f| !want.contains_key(*f)) {
            moved.push(format!("{key}:{file} written but not saved"));
        }
    }
    assert!(
        moved.is_empty(),
        "outputs differ from tests/golden/outputs.sha256 (`cargo xtask golden` shows them; \
         `--save` only when the change is meant):\n{}",
        moved.join("\n")
    );
}
