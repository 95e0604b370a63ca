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

/// A pipeline in `dir` that checkpoints at every check.
fn pipeline(dir: &Path) -> Pipeline {
    Pipeline::new(dir).checkpoint_every(Duration::ZERO)
}

/// What a run said besides observations: (resumed at, discarded files).
#[derive(Default, Debug)]
struct Said {
    resumed: Vec<f64>,
    discarded: Vec<String>,
}

fn run(dir: &Path) -> (Packing, Vec<StepRecord>, Said) {
    let mut said = Said::default();
    let (packing, records) = pipeline(dir)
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
fn stop_mid_step(dir: &Path) -> PathBuf {
    let mut written = None;
    let stopped = catch_unwind(AssertUnwindSafe(|| {
        pipeline(dir).run(&procedure(), SEED, &mut |e| {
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

#[test]
fn a_stopped_compression_resumes_with_the_bits_of_an_unstopped_one() {
    let whole_dir = scratch("whole");
    let (whole, whole_records, said) = run(&whole_dir);
    assert!(
        said.resumed.is_empty() && said.discarded.is_empty(),
        "{said:?}"
    );

    let dir = scratch("stopped");
    let partial = stop_mid_step(&dir);
    let (resumed, records, said) = run(&dir);
    assert_eq!(said.resumed.len(), 1, "{said:?}");
    assert!(said.resumed[0] >= STOP_AT, "{said:?}");
    assert!(said.discarded.is_empty(), "{said:?}");
    assert_eq!(resumed, whole, "the packing");
    assert_eq!(records, whole_records, "the records");
    assert!(!partial.exists(), "a finished step removes its checkpoint");
    for d in [whole_dir, dir] {
        std::fs::remove_dir_all(d).unwrap();
    }
}

#[test]
fn a_damaged_checkpoint_is_a_warned_miss_and_the_step_starts_afresh() {
    let whole_dir = scratch("whole-d");
    let (whole, _, _) = run(&whole_dir);
    let dir = scratch("damaged");
    let partial = stop_mid_step(&dir);
    let mut bytes = std::fs::read(&partial).unwrap();
    let last = bytes.len() - 1;
    bytes[last] ^= 0x40;
    std::fs::write(&partial, &bytes).unwrap();
    let (packing, _, said) = run(&dir);
    assert!(said.resumed.is_empty(), "{said:?}");
    assert_eq!(said.discarded.len(), 1, "{said:?}");
    assert!(said.discarded[0].contains(".partial"), "{said:?}");
    assert!(said.discarded[0].contains("checksum"), "{said:?}");
    assert_eq!(packing, whole);
    for d in [whole_dir, dir] {
        std::fs::remove_dir_all(d).unwrap();
    }
}
