//! The pipeline caches every step, resumes from the last finished one and
//! gives the same bits for the same seed.

use std::path::PathBuf;

use isopack_prep::{Event, Pipeline, PrepError, Procedure, State, StepOutcome};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("isopack-prep-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Runs `procedure` and returns the packing and which steps came from the
/// cache.
fn run(
    pipeline: &Pipeline,
    procedure: &Procedure,
    seed: u64,
) -> (isopack_core::Packing, Vec<bool>) {
    let mut cached = Vec::new();
    let (packing, _) = pipeline
        .run(procedure, seed, &mut |e| {
            if let Event::StepStarted { cached: c, .. } = e {
                cached.push(c);
            }
        })
        .expect("pipeline runs");
    (packing, cached)
}

#[test]
fn finished_steps_are_never_redone_and_resume_is_bit_identical() {
    let dir = scratch("resume");
    let pipeline = Pipeline::new(&dir);
    // A short compression: the time limit, not equilibrium, ends it; what is
    // tested here is the caching, not the physics.
    let procedure = Procedure::for_state(State::A, 108, 5.0).unwrap();

    let (first, cached) = run(&pipeline, &procedure, 7);
    assert_eq!(cached, vec![false, false]);
    assert!(first.solid_fraction() > 0.45, "the cell was compressed");

    let (again, cached) = run(&pipeline, &procedure, 7);
    assert_eq!(cached, vec![true, true]);
    assert_eq!(first, again);

    // Kill the last step's result: only that step is recomputed, from the
    // cached gas, and it gives the same bits.
    let compress = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| {
            p.file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with("compress-")
        })
        .expect("compress step cached");
    std::fs::remove_file(compress).unwrap();
    let (resumed, cached) = run(&pipeline, &procedure, 7);
    assert_eq!(cached, vec![true, false]);
    assert_eq!(first, resumed);

    // Another seed is another sample.
    let (other, _) = run(&pipeline, &procedure, 8);
    assert_ne!(first.beads.s, other.beads.s);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn records_say_how_each_step_ended() {
    let dir = scratch("records");
    let pipeline = Pipeline::new(&dir);
    let procedure = Procedure::for_state(State::D, 32, 2.0).unwrap();
    let (_, records) = pipeline.run(&procedure, 1, &mut |_| {}).unwrap();
    assert!(
        matches!(records[0].outcome, StepOutcome::Gas { collisions_per_bead, .. } if collisions_per_bead > 0.0)
    );
    match records[1].outcome {
        StepOutcome::Md {
            equilibrium,
            duration,
            ..
        } => {
            assert!(!equilibrium, "2 τ cannot equilibrate a gas");
            assert!(duration >= 2.0);
        }
        ref other => panic!("expected an MD outcome, got {other:?}"),
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_procedures_are_refused_with_a_reason() {
    let e = Procedure::for_state(State::A, 100, 10.0).unwrap_err();
    assert_eq!(e.field, "n");
    let e = Procedure::for_state(State::A, 108, -1.0).unwrap_err();
    assert_eq!(e.field, "max_time");
    assert!("Q"
        .parse::<State>()
        .unwrap_err()
        .contains("unknown state `Q`"));

    // A compression with nothing to compress.
    let mut procedure = Procedure::for_state(State::A, 108, 1.0).unwrap();
    procedure.steps.remove(0);
    let dir = scratch("malformed");
    let err = Pipeline::new(&dir)
        .run(&procedure, 1, &mut |_| {})
        .unwrap_err();
    assert!(
        matches!(err, PrepError::Malformed { index: 0, .. }),
        "{err}"
    );
    assert!(err.to_string().contains("needs an input packing"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_damaged_cache_file_is_an_error_naming_it() {
    let dir = scratch("damaged");
    let pipeline = Pipeline::new(&dir);
    let procedure = Procedure::for_state(State::A, 32, 1.0).unwrap();
    pipeline.run(&procedure, 3, &mut |_| {}).unwrap();
    let gas = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.file_name().unwrap().to_string_lossy().starts_with("gas-"))
        .unwrap();
    let mut bytes = std::fs::read(&gas).unwrap();
    let last = bytes.len() - 1;
    bytes[last] ^= 0xff;
    std::fs::write(&gas, bytes).unwrap();
    let err = pipeline.run(&procedure, 3, &mut |_| {}).unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("gas-"), "{msg}");
    assert!(msg.contains("checksum"), "{msg}");
    std::fs::remove_dir_all(&dir).unwrap();
}
