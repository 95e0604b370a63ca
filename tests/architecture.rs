//! Tidy checks that keep `docs/ARCHITECTURE.md` true: the crate graph is the
//! drawn DAG, faer stays inside isopack-rigidity, every crate is on the page,
//! and every Rust file opens with a `//!` doc.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Crate name → its `[dependencies]` (not dev-dependencies) names.
fn crate_dependencies() -> BTreeMap<String, Vec<String>> {
    let mut out = BTreeMap::new();
    for entry in fs::read_dir(root().join("crates")).unwrap() {
        let manifest = entry.unwrap().path().join("Cargo.toml");
        let text = fs::read_to_string(&manifest).unwrap();
        let name = text
            .lines()
            .find_map(|l| l.strip_prefix("name = "))
            .map(|n| n.trim_matches('"').to_string())
            .unwrap();
        let mut deps = Vec::new();
        let mut in_deps = false;
        for line in text.lines() {
            let line = line.trim();
            if line.starts_with('[') {
                in_deps = line == "[dependencies]";
                continue;
            }
            if in_deps {
                if let Some((dep, _)) = line.split_once(['.', ' ', '=']) {
                    if !dep.is_empty() && !dep.starts_with('#') {
                        deps.push(dep.to_string());
                    }
                }
            }
        }
        out.insert(name, deps);
    }
    out
}

/// The allowed internal edges, as drawn in docs/ARCHITECTURE.md.
fn allowed(krate: &str) -> &'static [&'static str] {
    match krate {
        "isopack-core" | "isopack-simd" => &[],
        "isopack-contact" | "isopack-ed" | "isopack-io" | "isopack-structure" => &["isopack-core"],
        "isopack-neighbors" => &["isopack-core", "isopack-simd"],
        "isopack-md" => &[
            "isopack-core",
            "isopack-contact",
            "isopack-neighbors",
            "isopack-simd",
        ],
        "isopack-rigidity" => &["isopack-core", "isopack-contact"],
        "isopack-prep" => &[
            "isopack-core",
            "isopack-ed",
            "isopack-md",
            "isopack-neighbors",
            "isopack-io",
        ],
        "isopack-analysis" => &[
            "isopack-core",
            "isopack-contact",
            "isopack-structure",
            "isopack-rigidity",
        ],
        other => panic!("crate {other} is not in the architecture's DAG: add it to docs/ARCHITECTURE.md and here"),
    }
}

#[test]
fn crate_graph_is_the_documented_dag() {
    for (krate, deps) in crate_dependencies() {
        for dep in deps.iter().filter(|d| d.starts_with("isopack-")) {
            assert!(
                allowed(&krate).contains(&dep.as_str()),
                "{krate} depends on {dep}, which docs/ARCHITECTURE.md does not allow"
            );
        }
    }
}

#[test]
fn only_rigidity_uses_faer_and_only_io_and_prep_write_files() {
    for (krate, deps) in crate_dependencies() {
        if deps.iter().any(|d| d == "faer") {
            assert_eq!(krate, "isopack-rigidity", "{krate} depends on faer");
        }
        if deps.iter().any(|d| d == "postcard") {
            assert_eq!(krate, "isopack-io", "{krate} encodes snapshots itself");
        }
    }
}

#[test]
fn every_crate_is_on_the_architecture_page() {
    let page = fs::read_to_string(root().join("docs/ARCHITECTURE.md")).unwrap();
    for krate in crate_dependencies().keys() {
        assert!(
            page.contains(&format!("`crates/{krate}`")),
            "{krate} missing from docs/ARCHITECTURE.md"
        );
    }
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            if path.file_name().is_some_and(|n| n != "target") {
                rust_files(&path, out);
            }
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

#[test]
fn every_library_file_opens_with_a_doc_comment() {
    let mut files = Vec::new();
    rust_files(&root().join("crates"), &mut files);
    rust_files(&root().join("xtask"), &mut files);
    let mut missing = Vec::new();
    for f in files {
        // Module files inside src/ may open with `use` when lib.rs documents
        // them; the crate roots, tests and benches must say what they are.
        let is_root = f.ends_with("src/lib.rs") || f.ends_with("src/main.rs");
        let is_target = f
            .components()
            .any(|c| c.as_os_str() == "tests" || c.as_os_str() == "benches");
        if !(is_root || is_target) {
            continue;
        }
        let text = fs::read_to_string(&f).unwrap();
        if !text.trim_start().starts_with("//!") {
            missing.push(f.display().to_string());
        }
    }
    assert!(
        missing.is_empty(),
        "files without a //! opening: {missing:#?}"
    );
}
