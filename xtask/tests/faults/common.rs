//! The xtask binary, its standard small reproduction, the reference run and
//! the comparison of output folders.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// Lines of the outputs that carry wall-clock times or the run's
/// provenance (start time, command line with its `--out`: the only bytes
/// that may differ between equal runs), and JSON keys likewise.
const CLOCK_MARKERS: [&str; 6] = [
    "wall_seconds",
    "wall time",
    "created_unix",
    "timestamp",
    "engine revision",
    "provenance",
];

fn env_or(name: &str, default: &str) -> String {
    std::env::var(name).unwrap_or_else(|_| default.to_owned())
}

/// The reproduction every fault test runs: states A and D, two samples, one
/// sample thread, output in `out`.
pub fn reproduce(out: &Path) -> Command {
    reproduce_on(out, 1)
}

/// The same reproduction with `threads` sample threads.
pub fn reproduce_on(out: &Path, threads: usize) -> Command {
    reproduce_samples(out, threads, 2)
}

/// The same reproduction with `samples` samples per state.
pub fn reproduce_samples(out: &Path, threads: usize, samples: usize) -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_xtask"));
    cmd.args(["reproduce-table-iv", "--states", "A,D"])
        .args(["--samples", &samples.to_string()])
        .args(["--n", &env_or("ISOPACK_FAULTS_N", "108")])
        .args(["--max-time", &env_or("ISOPACK_FAULTS_MAX_TIME", "20")])
        .args(["--threads", &threads.to_string(), "--out"])
        .arg(out)
        // A checkpoint at every check: kills land between checkpoints.
        .args(["--checkpoint-every", "0"])
        .env("RUST_BACKTRACE", "0");
    cmd
}

/// Runs `cmd` to its end and returns its output.
pub fn output(cmd: &mut Command) -> Output {
    cmd.output().expect("xtask starts")
}

/// Runs `cmd` and panics with its standard error unless it succeeds
/// without discarding a cache file (no fault tested here may leave one
/// that does not read back).
pub fn succeed(cmd: &mut Command) {
    let out = output(cmd);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "xtask failed: {stderr}");
    assert!(!stderr.contains("warning: cache file"), "{stderr}");
}

/// A fresh empty folder under the target's scratch directory.
pub fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("faults")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir
}

/// The uninterrupted reference run: its folder's files and its wall time.
pub struct Reference {
    pub files: BTreeMap<String, Vec<u8>>,
    pub wall: Duration,
}

/// Made once per test binary, shared by every test.
pub fn reference() -> &'static Reference {
    static REFERENCE: OnceLock<Reference> = OnceLock::new();
    REFERENCE.get_or_init(|| {
        let dir = scratch("reference");
        let start = Instant::now();
        succeed(&mut reproduce(&dir));
        let wall = start.elapsed();
        Reference {
            files: outputs(&dir),
            wall,
        }
    })
}

/// Every visible file under `dir` (relative name → bytes), the wall-clock
/// lines of text files removed. Hidden files (temporaries of killed
/// writers) are not outputs.
pub fn outputs(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut files = BTreeMap::new();
    for path in visible_files(dir) {
        let name = path
            .strip_prefix(dir)
            .expect("inside")
            .display()
            .to_string();
        let bytes = std::fs::read(&path).expect("readable output");
        let bytes = match String::from_utf8(bytes) {
            Ok(text) if name.ends_with(".json") => without_clocks(&text),
            Ok(text) if name.ends_with(".md") => text
                .lines()
                .filter(|l| !CLOCK_MARKERS.iter().any(|m| l.contains(m)))
                .collect::<Vec<_>>()
                .join("\n")
                .into_bytes(),
            Ok(text) => text.into_bytes(),
            Err(e) => e.into_bytes(),
        };
        files.insert(name, bytes);
    }
    files
}

/// A JSON text with every key naming a clock or the provenance removed, at
/// any depth (the sidecar's `created_unix`, the tables' `provenance`).
fn without_clocks(text: &str) -> Vec<u8> {
    fn strip(value: &mut serde_json::Value) {
        match value {
            serde_json::Value::Object(map) => {
                map.retain(|k, _| !CLOCK_MARKERS.iter().any(|m| k.contains(m)));
                map.values_mut().for_each(strip);
            }
            serde_json::Value::Array(items) => items.iter_mut().for_each(strip),
            _ => {}
        }
    }
    let mut value: serde_json::Value = serde_json::from_str(text).expect("output JSON parses");
    strip(&mut value);
    serde_json::to_vec_pretty(&value).expect("JSON")
}

/// Files under `dir`, recursively, sorted.
pub fn all_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).into_iter().flatten() {
        let path = entry.expect("entry").path();
        if path.is_dir() {
            out.extend(all_files(&path));
        } else {
            out.push(path);
        }
    }
    out.sort();
    out
}

/// Files under `dir` whose names do not start with a dot.
pub fn visible_files(dir: &Path) -> Vec<PathBuf> {
    all_files(dir)
        .into_iter()
        .filter(|p| {
            p.file_name()
                .is_some_and(|n| !n.to_string_lossy().starts_with('.'))
        })
        .collect()
}

/// Panics unless `dir` holds exactly the reference's files with its bytes.
pub fn assert_same_as_reference(dir: &Path, what: &str) {
    assert_same_files(&outputs(dir), &reference().files, what);
}

/// As [`assert_same_as_reference`], but `dir` may lack limit checkpoints
/// (`.limit`): a run short of disk space skips them with a warning, and a
/// later run that finds the steps stored has no run to take them from.
pub fn assert_same_as_reference_but_missing_limits(dir: &Path, what: &str) {
    let got = outputs(dir);
    let mut want = reference().files.clone();
    want.retain(|name, _| got.contains_key(name) || !name.ends_with(".limit"));
    assert_same_files(&got, &want, what);
}

/// Panics unless `got` has exactly the files of `want`, with their bytes.
pub fn assert_same_files(
    got: &BTreeMap<String, Vec<u8>>,
    want: &BTreeMap<String, Vec<u8>>,
    what: &str,
) {
    let names = |m: &BTreeMap<String, Vec<u8>>| m.keys().cloned().collect::<Vec<_>>();
    assert_eq!(names(got), names(want), "{what}: other files");
    for (name, bytes) in want {
        assert!(got[name] == *bytes, "{what}: `{name}` differs");
    }
}

/// Panics unless every visible snapshot and checkpoint (`.partial`, and
/// `.limit` of a run stopped by its time limit) of the cache reads back: no
/// partial file may pass for a finished step.
pub fn assert_cache_whole(dir: &Path, what: &str) {
    for path in visible_files(&dir.join("cache")) {
        let whole = if isopack_prep::is_checkpoint_file(&path) {
            isopack_prep::checkpoint_packing(&path)
                .map(drop)
                .map_err(|e| e.to_string())
        } else {
            isopack_io::read_snapshot(&path)
                .map(drop)
                .map_err(|e| e.to_string())
        };
        if let Err(e) = whole {
            panic!("{what}: cache file is not whole: {e}");
        }
    }
}

/// A small seeded generator (SplitMix64) for the kill moments.
pub struct SplitMix(pub u64);

impl SplitMix {
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}
