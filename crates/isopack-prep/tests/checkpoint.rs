//! A compression stopped mid-step resumes from its checkpoint and ends
//! with the bits (packing and record) of the run that never stopped; a
//! damaged checkpoint is a warned miss, and the step starts afresh.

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
    Procedure::for_state(State::A, 108, RUN_TIME).unwrap()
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
    let mut said = Said::default();
    let (packing, records) = pipeline(dir, threads)
        .run(&procedure(), SEED, &mut |e| match e {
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
