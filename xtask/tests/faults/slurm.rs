//! `--slurm` of every reproduce command against a real SLURM (issue 18;
//! `.ci/run` starts a one-node cluster with `.ci/slurm-up.sh`):
//! `reproduce-table-iv` with states A and D, four samples, one array task
//! each; `reproduce-table-iii` (two rows) and `reproduce` (a table and a
//! figure) with two. Each collected folder must equal a local run of the
//! same seeds byte for byte (clock and provenance lines aside, and without
//! `slurm/`, the scripts, logs and binary copy); and so must a run whose
//! task was cancelled with `scancel` after its first step file appeared in
//! the cache, then resubmitted: it resumes from the steps already cached
//! (their files are not rewritten). Skipped with a message where `sbatch`
//! is absent.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;
use std::time::{Duration, Instant, SystemTime};

use crate::common::{
    assert_cache_whole, assert_same_files, outputs, reproduce_samples, scratch, succeed,
    visible_files,
};
use crate::slurm_jobs::{
    logs, sbatch, slurm_available, submit, tool, wait, wait_completed, QUEUE_TIMEOUT,
};

/// Samples of the `reproduce-table-iii` and `reproduce` runs.
const SMALL_SAMPLES: usize = 2;

const SAMPLES: usize = 4;
/// The reproduction's first seed (its default): sample K has seed 1 + K.
const FIRST_SEED: u64 = 1;

/// The local run of the same seeds, made once: its outputs.
fn local() -> &'static BTreeMap<String, Vec<u8>> {
    static LOCAL: OnceLock<BTreeMap<String, Vec<u8>>> = OnceLock::new();
    LOCAL.get_or_init(|| {
        let dir = scratch("slurm-local");
        succeed(&mut reproduce_samples(&dir, 2, SAMPLES));
        outputs(&dir)
    })
}

/// The outputs of `dir` without the SLURM folder.
fn outputs_without_slurm(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut files = outputs(dir);
    files.retain(|name, _| !name.starts_with("slurm/"));
    files
}

#[test]
fn a_slurm_array_collects_the_local_runs_bits() {
    if !slurm_available() {
        return;
    }
    let want = local();
    let dir = scratch("slurm-array");
    let got = run_on_slurm(reproduce_samples(&dir, 1, SAMPLES), &dir);
    assert_same_files(&got, want, "SLURM array");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Submits `command` (writing into `dir`) with `--slurm`, waits for its
/// jobs, checks that each completed, and returns the outputs.
fn run_on_slurm(mut command: Command, dir: &Path) -> BTreeMap<String, Vec<u8>> {
    command.arg("--slurm");
    let (array, collect) = submit(command);
    wait_completed(&[&array, &collect], dir);
    comparable(outputs_without_slurm(dir))
}

/// The outputs with the per-job wall seconds of `table-iii.md` (the last
/// column of its sample table) removed: a clock, not a result.
fn comparable(mut files: BTreeMap<String, Vec<u8>>) -> BTreeMap<String, Vec<u8>> {
    if let Some(md) = files.get_mut("table-iii.md") {
        let text = String::from_utf8(md.clone()).expect("Markdown is UTF-8");
        let mut in_wall_table = false;
        let lines: Vec<String> = text
            .lines()
            .map(|line| {
                in_wall_table =
                    line.starts_with('|') && (in_wall_table || line.ends_with("| wall s |"));
                match line.trim_end_matches('|').rsplit_once('|') {
                    Some((kept, _)) if in_wall_table => format!("{kept}|"),
                    _ => line.to_owned(),
                }
            })
            .collect();
        *md = lines.join("\n").into_bytes();
    }
    files
}

/// `xtask` with `args` at n = 108, `SMALL_SAMPLES` samples, short
/// compressions, one sample thread, into `dir`.
fn small(args: &[&str], dir: &Path) -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_xtask"));
    cmd.args(args)
        .args(["--n", "108", "--samples", &SMALL_SAMPLES.to_string()])
        .args(["--max-time", "20", "--threads", "1", "--out"])
        .arg(dir)
        .env("RUST_BACKTRACE", "0");
    cmd
}

/// `args` run locally and on SLURM give the same files, byte for byte,
/// among them `made`.
fn slurm_matches_local(name: &str, args: &[&str], made: &[&str]) {
    let local = scratch(&format!("{name}-local"));
    succeed(&mut small(args, &local));
    let want = comparable(outputs(&local));
    let dir = scratch(name);
    let got = run_on_slurm(small(args, &dir), &dir);
    for file in made {
        assert!(got.contains_key(*file), "{file} not in {:?}", got.keys());
    }
    assert_same_files(&got, &want, name);
    for d in [local, dir] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn table_iii_on_slurm_collects_the_local_runs_bits() {
    if slurm_available() {
        // Row 1 (D) and row 5 (QS to 10 kPa, continuing D's steps).
        let args = ["reproduce-table-iii", "--rows", "1,5"];
        let made = ["table-iii.md", "table-iii.json", "iii-5-1.dump"];
        slurm_matches_local("slurm-table-iii", &args, &made);
    }
}

#[test]
fn reproduce_on_slurm_collects_the_local_runs_bits() {
    if slurm_available() {
        // A table and a figure, both of A and A'.
        let args = ["reproduce", "--table", "I", "--figure", "2"];
        let made = ["table-i.json", "figure-2.png", "figure-2.svg", "Ap-1.dump"];
        slurm_matches_local("slurm-reproduce", &args, &made);
    }
}

/// Sample `k`'s cache files with their modification times.
fn sample_steps(dir: &Path, k: usize) -> BTreeMap<PathBuf, SystemTime> {
    visible_files(&dir.join("cache"))
        .into_iter()
        .filter_map(|path| {
            let snapshot = isopack_io::read_snapshot(&path).ok()?;
            let modified = std::fs::metadata(&path).ok()?.modified().ok()?;
            (snapshot.provenance.seed == FIRST_SEED + k as u64).then_some((path, modified))
        })
        .collect()
}

/// Cancels task `k` of `array` once its first step file is in the cache
/// and waits until it has left the queue; returns its cached steps.
fn cancel_after_first_step(dir: &Path, array: &str, k: usize) -> BTreeMap<PathBuf, SystemTime> {
    let start = Instant::now();
    while sample_steps(dir, k).is_empty() {
        assert!(
            start.elapsed() < QUEUE_TIMEOUT,
            "no step of sample {k}{}",
            logs(dir)
        );
        std::thread::sleep(Duration::from_millis(10));
    }
    let task = format!("{array}_{k}");
    tool(Command::new("scancel").arg(&task));
    wait(&[&task], dir);
    sample_steps(dir, k)
}

#[test]
fn a_task_cancelled_mid_run_and_resubmitted_gives_the_same_bits() {
    if !slurm_available() {
        return;
    }
    let want = local();
    let steps = want
        .keys()
        .filter(|n| n.starts_with("cache/") && n.ends_with(".snap"));
    let steps_per_sample = steps.count() / SAMPLES;
    let dir = scratch("slurm-scancel");
    let mut command = reproduce_samples(&dir, 1, SAMPLES);
    command.arg("--slurm");
    let (array, collect) = submit(command);
    // Sample 1 first; the next one if a loaded machine let it finish
    // before the cancel landed.
    let (k, cached) = (1..SAMPLES)
        .find_map(|k| {
            let cached = cancel_after_first_step(&dir, &array, k);
            (cached.len() < steps_per_sample).then_some((k, cached))
        })
        .expect("every cancelled task had finished: no mid-run kill");
    let states = wait(&[&array, &collect], &dir);
    assert!(
        states.contains(&"CANCELLED".to_owned()),
        "states {states:?}"
    );
    assert_cache_whole(&dir, "after scancel");

    let task = sbatch(&[format!("--array={k}")], &dir.join("slurm/sample.sh"));
    let collect = sbatch(
        &[format!("--dependency=afterok:{task}")],
        &dir.join("slurm/collect.sh"),
    );
    wait_completed(&[&task, &collect], &dir);
    let after = sample_steps(&dir, k);
    for (path, modified) in &cached {
        assert_eq!(
            after.get(path),
            Some(modified),
            "{} was rebuilt",
            path.display()
        );
    }
    assert_eq!(after.len(), steps_per_sample);
    eprintln!(
        "scancel: sample {k} cancelled after {} of {steps_per_sample} steps, resubmitted, resumed from them",
        cached.len()
    );
    assert_same_files(
        &outputs_without_slurm(&dir),
        want,
        "cancelled and resubmitted",
    );
    let _ = std::fs::remove_dir_all(&dir);
}
