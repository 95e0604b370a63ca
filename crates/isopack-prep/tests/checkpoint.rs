//! A compression stopped mid-step resumes from its checkpoint and ends
//! with the bits (packing and record) of the run that never stopped; one
//! stopped by its time limit goes on under a later limit with the bits of
//! a run given that limit from the start; a damaged checkpoint is a warned
//! miss, and the step starts afresh.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::time::Duration;

use isopack_core::Packing;
use isopack_prep::{Event, Pipeline, Procedure, State, StepRecord};

/// MD time of the test compressions, in τ, and when the stopped run stops.
const RUN_TIME: f64 = 12.0;
const STOP_AT: f64 = 5.0;
const SEED: u64 = 11;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("isopack-ckpt-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn procedure() -> Procedure {
    procedure_until(RUN_TIME)
}

fn procedure_until(max_time: f64) -> Procedure {
    Procedure::for_state(State::A, 108, max_time).unwrap()
}

/// A pipeline in `dir` that checkpoints at every check, its MD on
/// `threads` threads.
fn pipeline(dir: &Path, threads: usize) -> Pipeline {
    Pipeline::new(dir)
        .checkpoint_every(Duration::ZERO)
        .md_threads(threads)
}

/// What a run said besides observations: (resumed at, discarded files).
#[derive(Default, Debug)]
struct Said {
    resumed: Vec<f64>,
    discarded: Vec<String>,
}

fn run(dir: &Path, threads: usize) -> (Packing, Vec<StepRecord>, Said) {
    run_procedure(dir, threads, &procedure())
}

fn run_procedure(
    dir: &Path,
    threads: usize,
    procedure: &Procedure,
) -> (Packing, Vec<StepRecord>, Said) {
    let mut said = Said::default();
    let (packing, records) = pipeline(dir, threads)
        .run(procedure, SEED, &mut |e| match e {
            Event::Resumed { time, .. } => said.resumed.push(time),
            Event::CacheDiscarded { path, error, .. } => {
                said.discarded.push(format!("{}: {error}", path.display()))
            }
            _ => {}
        })
        .unwrap();
    (packing, records, said)
}

/// Runs until the first checkpoint at or after `STOP_AT` is on disk, then
/// stops as a killed process would (the unwinding leaves the files as
/// they are); returns the checkpoint's path.
fn stop_mid_step(dir: &Path, threads: usize) -> PathBuf {
    let mut written = None;
    let stopped = catch_unwind(AssertUnwindSafe(|| {
        pipeline(dir, threads).run(&procedure(), SEED, &mut |e| {
            if let Event::Checkpointed {
                path,
                time,
                error: None,
                ..
            } = e
            {
                if time >= STOP_AT {
                    written = Some(path.to_path_buf());
                    panic!("stopped at t = {time}");
                }
            }
        })
    }));
    assert!(stopped.is_err(), "the run was stopped mid-step");
    let path = written.expect("a checkpoint was written");
    assert!(path.exists(), "{} left behind", path.display());
    path
}

/// On one MD thread and on two: the keys of the two differ from the
/// compression on (its thread count is part of its key), not before.
#[test]
fn a_stopped_compression_resumes_with_the_bits_of_an_unstopped_one() {
    let mut keys = Vec::new();
    for threads in [1, 2] {
        let whole_dir = scratch(&format!("whole-{threads}"));
        let (whole, whole_records, said) = run(&whole_dir, threads);
        assert!(
            said.resumed.is_empty() && said.discarded.is_empty(),
            "{said:?}"
        );

        let dir = scratch(&format!("stopped-{threads}"));
        let partial = stop_mid_step(&dir, threads);
        let (resumed, records, said) = run(&dir, threads);
        assert_eq!(said.resumed.len(), 1, "{said:?}");
        assert!(said.resumed[0] >= STOP_AT, "{said:?}");
        assert!(said.discarded.is_empty(), "{said:?}");
        assert_eq!(resumed, whole, "{threads} threads: the packing");
        assert_eq!(records, whole_records, "{threads} threads: the records");
        assert!(!partial.exists(), "a finished step removes its checkpoint");
        keys.push(records.iter().map(|r| r.key.clone()).collect::<Vec<_>>());
        for d in [whole_dir, dir] {
            std::fs::remove_dir_all(d).unwrap();
        }
    }
    assert_eq!(
        keys[0][0], keys[1][0],
        "the gas does not depend on MD threads"
    );
    assert_ne!(keys[0][1], keys[1][1], "the compression does");
}

/// The compression's files in `dir` whose names end with `extension`.
fn compress_files(dir: &Path, extension: &str) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = (std::fs::read_dir(dir).unwrap())
        .map(|entry| entry.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == extension))
        .collect();
    files.sort();
    files
}

/// Raising `--max-time` after a run hit its limit: the longer run goes on
/// from the limit checkpoint and ends with the bits of a run given the
/// longer limit from the start; a shorter limit afterwards neither uses
/// nor replaces the checkpoint of the longer run.
#[test]
fn a_compression_stopped_by_its_limit_goes_on_under_a_later_one() {
    const SHORT: f64 = 5.3;
    let whole_dir = scratch("limit-whole");
    let (whole, whole_records, _) = run(&whole_dir, 1);
    let dir = scratch("limit");
    let (_, short_records, said) = run_procedure(&dir, 1, &procedure_until(SHORT));
    assert!(said.resumed.is_empty(), "{said:?}");
    let isopack_prep::StepOutcome::Md {
        equilibrium: false,
        duration,
        ..
    } = short_records[1].outcome
    else {
        panic!(
            "the short run must stop at its limit: {:?}",
            short_records[1]
        );
    };
    assert!((SHORT..SHORT + 0.01).contains(&duration), "{duration}");
    let [limit] = &compress_files(&dir, "limit")[..] else {
        panic!("one limit checkpoint: {:?}", compress_files(&dir, "limit"));
    };

    let (longer, records, said) = run(&dir, 1);
    let [resumed_at] = said.resumed[..] else {
        panic!("resumed once from the limit checkpoint: {said:?}");
    };
    assert!(
        (SHORT - 0.51..SHORT).contains(&resumed_at),
        "resumed at {resumed_at} τ, the last check before {SHORT} τ"
    );
    assert!(said.discarded.is_empty(), "{said:?}");
    assert_eq!(longer, whole, "the packing");
    assert_eq!(records, whole_records, "the records");

    let kept = std::fs::read(limit).unwrap();
    let (_, _, said) = run_procedure(&dir, 1, &procedure_until(2.0));
    assert!(said.resumed.is_empty(), "{said:?}");
    assert_eq!(
        std::fs::read(limit).unwrap(),
        kept,
        "the later checkpoint kept"
    );
    for d in [whole_dir, dir] {
        std::fs::remove_dir_all(d).unwrap();
    }
}

#[test]
fn a_damaged_checkpoint_is_a_warned_miss_and_the_step_starts_afresh() {
    let whole_dir = scratch("whole-d");
    let (whole, _, _) = run(&whole_dir, 1);
    let dir = scratch("damaged");
    let partial = stop_mid_step(&dir, 1);
    let mut bytes = std::fs::read(&partial).unwrap();
    let last = bytes.len() - 1;
    bytes[last] ^= 0x40;
    std::fs::write(&partial, &bytes).unwrap();
    let (packing, _, said) = run(&dir, 1);
    assert!(said.resumed.is_empty(), "{said:?}");
    assert_eq!(said.discarded.len(), 1, "{said:?}");
    assert!(said.discarded[0].contains(".partial"), "{said:?}");
    assert!(said.discarded[0].contains("checksum"), "{said:?}");
    assert_eq!(packing, whole);
    for d in [whole_dir, dir] {
        std::fs::remove_dir_all(d).unwrap();
    }
}

/// A run killed after storing a step but before removing its checkpoint
/// leaves both: the next run reads the step from the cache and removes the
/// checkpoint (the SIGKILL fault test found this).
#[test]
fn a_checkpoint_left_beside_its_finished_step_is_removed() {
    let dir = scratch("left-behind");
    let partial = stop_mid_step(&dir, 1);
    let bytes = std::fs::read(&partial).unwrap();
    let (finished, _, _) = run(&dir, 1);
    std::fs::write(&partial, bytes).unwrap();
    let (again, _, said) = run(&dir, 1);
    assert!(
        said.resumed.is_empty(),
        "the finished step is not resumed: {said:?}"
    );
    assert_eq!(again, finished);
    assert!(!partial.exists(), "{} left behind", partial.display());
    std::fs::remove_dir_all(dir).unwrap();
}
