//! Driving a real SLURM from a test (issue 18): is it there, submit, wait
//! for jobs, read their states and logs. Shared by this crate's test of
//! `isopack prepare --slurm` and xtask's tests of the reproduce commands
//! (`xtask/tests/faults/slurm.rs` includes this file by path), so both
//! wait and report the same way. `.ci/slurm-up.sh` starts the one-node
//! cluster they need.

// Each of the two test binaries uses a part of it.
#![allow(dead_code)]

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

/// Longest wait for a job to leave the queue.
pub const QUEUE_TIMEOUT: Duration = Duration::from_secs(300);

/// True when a SLURM controller answers with a usable node; false (with a
/// message) when `sbatch` is absent. Installed but down is a failure:
/// `.ci/slurm-up.sh` starts it.
pub fn slurm_available() -> bool {
    if Command::new("sbatch").arg("--version").output().is_err() {
        eprintln!(
            "SKIPPED slurm tests: sbatch not found (.ci/slurm-up.sh installs and starts SLURM)"
        );
        return false;
    }
    let states = tool(Command::new("sinfo").args(["-h", "-o", "%T"]));
    assert!(
        states
            .lines()
            .any(|s| ["idle", "mixed", "allocated"].contains(&s.trim())),
        "sbatch is installed but no SLURM node is up (sinfo: {states:?}): run .ci/slurm-up.sh"
    );
    true
}

/// Runs a SLURM tool; panics with its standard error if it fails.
pub fn tool(cmd: &mut Command) -> String {
    let out = cmd.output().expect("SLURM tool starts");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{cmd:?} failed: {stderr}");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Runs `command` (a `--slurm` submission) and returns the array's and
/// the collect job's ids, read from what it prints.
pub fn submit(mut command: Command) -> (String, String) {
    let out = command.output().expect("the binary starts");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "--slurm failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let id = |label: &str| {
        stdout
            .lines()
            .find_map(|l| l.strip_prefix(label)?.split(':').next())
            .unwrap_or_else(|| panic!("no `{label}` line in {stdout}"))
            .to_owned()
    };
    (id("array job "), id("collect job "))
}

/// `sbatch --parsable options script`: the job id.
pub fn sbatch(options: &[String], script: &Path) -> String {
    let out = tool(
        Command::new("sbatch")
            .arg("--parsable")
            .args(options)
            .arg(script),
    );
    out.trim().split(';').next().expect("a job id").to_owned()
}

/// Waits until none of `jobs` is queued or running; then their states
/// (one per array task), as `scontrol` still knows them. `dir` is the
/// run's output folder, whose logs a timeout shows.
pub fn wait(jobs: &[&str], dir: &Path) -> Vec<String> {
    let start = Instant::now();
    let list = jobs.join(",");
    while !tool(Command::new("squeue").args(["-h", "-o", "%i", "-j", &list]))
        .trim()
        .is_empty()
    {
        if start.elapsed() > QUEUE_TIMEOUT {
            let queue = tool(&mut Command::new("squeue"));
            panic!(
                "jobs {list} still queued after {QUEUE_TIMEOUT:?}:\n{queue}{}",
                logs(dir)
            );
        }
        std::thread::sleep(Duration::from_millis(200));
    }
    jobs.iter()
        .flat_map(|job| {
            let out = Command::new("scontrol")
                .args(["show", "job", "-o", job])
                .output()
                .expect("scontrol starts");
            String::from_utf8_lossy(&out.stdout)
                .split_whitespace()
                .filter_map(|w| w.strip_prefix("JobState=").map(str::to_owned))
                .collect::<Vec<_>>()
        })
        .collect()
}

/// Waits for `jobs` and panics, with the logs, unless every one completed.
pub fn wait_completed(jobs: &[&str], dir: &Path) {
    let states = wait(jobs, dir);
    assert!(
        !states.is_empty() && states.iter().all(|s| s == "COMPLETED"),
        "job states {states:?}{}",
        logs(dir)
    );
}

/// The jobs' logs (`dir/slurm/*.out`), for a failure message.
pub fn logs(dir: &Path) -> String {
    let mut paths: Vec<_> = std::fs::read_dir(dir.join("slurm"))
        .into_iter()
        .flatten()
        .filter_map(|e| Some(e.ok()?.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "out"))
        .collect();
    paths.sort();
    paths
        .iter()
        .map(|p| {
            let text = std::fs::read_to_string(p).unwrap_or_default();
            format!("\n--- {}\n{text}", p.display())
        })
        .collect()
}
