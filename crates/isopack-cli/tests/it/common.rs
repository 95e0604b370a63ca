//! Running the binary, scratch folders, and one small prepared packing
//! shared by the tests.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// What a run of `isopack` gave.
pub struct Run {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

/// Runs `isopack args...`.
pub fn isopack(args: &[&str]) -> Run {
    let out = Command::new(env!("CARGO_BIN_EXE_isopack"))
        .args(args)
        .output()
        .expect("the binary runs");
    let run = Run {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    };
    assert!(
        !run.stderr.contains("panicked"),
        "isopack {args:?} panicked:\n{}",
        run.stderr
    );
    run
}

/// Runs `isopack args...` and expects success.
pub fn ok(args: &[&str]) -> Run {
    let run = isopack(args);
    assert_eq!(run.code, 0, "isopack {args:?} failed:\n{}", run.stderr);
    run
}

/// Runs `isopack args...`, expects exit code 1 and `needle` in the error.
pub fn fails_with(args: &[&str], needle: &str) -> Run {
    let run = isopack(args);
    assert_eq!(
        run.code, 1,
        "isopack {args:?}: exit code {}:\n{}",
        run.code, run.stderr
    );
    // Progress lines (`[label] ...`) may come first; then the error.
    let report = run
        .stderr
        .lines()
        .skip_while(|l| l.starts_with('['))
        .collect::<Vec<_>>();
    assert!(
        report.first().is_some_and(|l| l.starts_with("error: ")),
        "{}",
        run.stderr
    );
    assert!(
        run.stderr.contains(needle),
        "isopack {args:?}:\n  stderr {}\n  wanted {needle}",
        run.stderr
    );
    assert!(
        !run.stderr.contains("Error {") && !run.stderr.contains("Some("),
        "Debug output: {}",
        run.stderr
    );
    run
}

/// A fresh empty folder.
pub fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("isopack-cli")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir
}

/// `path` as a `&str` argument.
pub fn arg(path: &Path) -> &str {
    path.to_str().expect("UTF-8 path")
}

/// The workspace's `examples/procedures/`.
pub fn procedures_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/procedures")
}

/// `isopack prepare --state A --n 32 --seed SEED --out DIR EXTRA...`,
/// expected to succeed.
pub fn prepare_a(seed: u64, dir: &Path, extra: &[&str]) -> Run {
    let seed = seed.to_string();
    let base = [
        "prepare",
        "--state",
        "A",
        "--n",
        "32",
        "--seed",
        &seed,
        "--out",
        arg(dir),
    ];
    ok(&[&base[..], extra].concat())
}

/// `isopack export FROM --format FORMAT --out TO`, expected to succeed.
pub fn export(from: &Path, format: &str, to: &Path) -> Run {
    ok(&["export", arg(from), "--format", format, "--out", arg(to)])
}

/// State A at n = 32, seed 3, prepared once for all tests: its snapshot.
pub fn small_a() -> &'static Path {
    static PATH: OnceLock<PathBuf> = OnceLock::new();
    PATH.get_or_init(|| {
        let dir = scratch("small_a");
        prepare_a(3, &dir, &[]);
        dir.join("A-3.isnap")
    })
}

/// Parses standard output as JSON.
pub fn json(run: &Run) -> serde_json::Value {
    serde_json::from_str(&run.stdout).unwrap_or_else(|e| panic!("not JSON ({e}): {}", run.stdout))
}
