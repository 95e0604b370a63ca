//! `isopack prepare --seeds FIRST..LAST --slurm` (issue 18): one array task
//! per seed into the shared `OUT/cache`, then a collect job writing every
//! snapshot. Against the real one-node SLURM of `.ci/slurm-up.sh` (skipped
//! with a message where `sbatch` is absent), A at n = 108 with seeds 1..3
//! gives the cache files of a local run byte for byte and the same final
//! packings; `--slurm-dry-run` writes scripts that run each seed once and
//! do not repeat `--fresh`; bad `--seeds` are named.

use std::collections::BTreeMap;
use std::fs;
use std::path::Path;
use std::process::Command;

use crate::common::{arg, fails_with, ok, scratch};
use crate::slurm_jobs::{slurm_available, submit, wait_completed};

/// `prepare` of A at n = 108, seeds 1 to 3, short compressions, into `out`.
fn prepare_a(out: &Path) -> Vec<String> {
    let words = "prepare --state A --n 108 --max-time 20 --seeds 1..3 --threads 1 --out";
    let mut args: Vec<String> = words.split(' ').map(str::to_owned).collect();
    args.push(arg(out).to_owned());
    args
}

/// Every file of `out/cache` (name → bytes).
fn cache(out: &Path) -> BTreeMap<String, Vec<u8>> {
    fs::read_dir(out.join("cache"))
        .expect("a cache folder")
        .map(|e| {
            let path = e.expect("entry").path();
            let name = path.file_name().expect("a name").to_string_lossy();
            (name.into_owned(), fs::read(&path).expect("readable"))
        })
        .filter(|(name, _)| !name.starts_with('.'))
        .collect()
}

/// The final packing of seed `seed`.
fn final_packing(out: &Path, seed: u64) -> isopack_core::Packing {
    let path = out.join(format!("A-{seed}.isnap"));
    isopack_io::read_snapshot(&path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .packing
}

#[test]
fn prepare_on_slurm_makes_the_local_runs_cache_and_packings() {
    if !slurm_available() {
        return;
    }
    let local = scratch("prepare-slurm-local");
    let words = prepare_a(&local);
    ok(&words.iter().map(String::as_str).collect::<Vec<_>>());
    let dir = scratch("prepare-slurm");
    let mut command = Command::new(env!("CARGO_BIN_EXE_isopack"));
    command.args(prepare_a(&dir)).arg("--slurm");
    let (array, collect) = submit(command);
    wait_completed(&[&array, &collect], &dir);
    let (got, want) = (cache(&dir), cache(&local));
    assert_eq!(
        got.keys().collect::<Vec<_>>(),
        want.keys().collect::<Vec<_>>()
    );
    assert!(got == want, "cache files differ");
    for seed in 1..=3 {
        assert_eq!(final_packing(&dir, seed), final_packing(&local, seed));
    }
    for d in [local, dir] {
        let _ = fs::remove_dir_all(d);
    }
}

#[test]
fn the_dry_run_writes_one_task_per_seed_without_fresh() {
    let dir = scratch("prepare-slurm-dry");
    let mut words = prepare_a(&dir);
    words.extend(["--fresh", "--slurm-dry-run", "--partition", "short"].map(str::to_owned));
    let run = ok(&words.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(run.stdout.contains("array of 3 tasks"), "{}", run.stdout);
    let script = fs::read_to_string(dir.join("slurm/sample.sh")).expect("the array script");
    for line in ["#SBATCH --array=0-2", "#SBATCH --partition=short"] {
        assert!(script.lines().any(|l| l == line), "{line} in\n{script}");
    }
    let exec = script.lines().last().expect("an exec line");
    assert!(exec.starts_with("exec "), "{exec}");
    assert!(exec.contains("/slurm/isopack prepare --state A"), "{exec}");
    assert!(exec.contains("--seeds 1..3"), "{exec}");
    assert!(
        exec.ends_with("--sample \"$SLURM_ARRAY_TASK_ID\""),
        "{exec}"
    );
    assert!(!exec.contains("--fresh"), "{exec}");
    assert!(dir.join("slurm/isopack").is_file(), "the binary copy");
    let _ = fs::remove_dir_all(dir);
}

/// A job's MD threads must fit its cores: `--md-threads 2` is refused
/// with one core per job and forwarded to the jobs with two.
#[test]
fn md_threads_must_fit_the_cores_of_a_job() {
    let dir = scratch("prepare-slurm-md-threads");
    let mut words = prepare_a(&dir);
    words.extend(["--md-threads", "2", "--slurm-dry-run"].map(str::to_owned));
    let words: Vec<&str> = words.iter().map(String::as_str).collect();
    fails_with(&words, "--md-threads 2 needs --cpus-per-task 2 or more");
    assert!(!dir.join("slurm").exists(), "refused before any file");
    ok(&[&words[..], &["--cpus-per-task", "2"]].concat());
    let script = fs::read_to_string(dir.join("slurm/sample.sh")).expect("the array script");
    let exec = script.lines().last().expect("an exec line");
    assert!(exec.contains("--md-threads 2"), "{exec}");
    let _ = fs::remove_dir_all(dir);
}

#[test]
fn bad_seed_ranges_are_named() {
    let dir = scratch("prepare-bad-seeds");
    let base = ["prepare", "--state", "A", "--n", "32", "--out", arg(&dir)];
    for (seeds, needle) in [
        ("8..1", "--seeds 8..1: the last seed is below the first"),
        ("1-8", "--seeds 1-8: expected FIRST..LAST"),
        ("a..3", "--seeds a..3: expected FIRST..LAST"),
        ("0..18446744073709551615", "--seeds 0..18446744073709551615"),
    ] {
        fails_with(&[&base[..], &["--seeds", seeds]].concat(), needle);
    }
    let run = fails_with(
        &[&base[..], &["--seeds", "1..2", "--sample", "2"]].concat(),
        "--sample 2",
    );
    assert!(run.stderr.contains("--samples 2"), "{}", run.stderr);
}
