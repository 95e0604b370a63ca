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
    let (packing, cached, _) = run_with_events(pipeline, procedure, seed);
    (packing, cached)
}

/// Runs `procedure` and returns the packing, which steps came from the
/// cache, and the messages of the discarded cache files.
fn run_with_events(
    pipeline: &Pipeline,
    procedure: &Procedure,
    seed: u64,
) -> (isopack_core::Packing, Vec<bool>, Vec<String>) {
    let mut cached = Vec::new();
    let mut discarded = Vec::new();
    let (packing, _) = pipeline
        .run(procedure, seed, &mut |e| match e {
            Event::StepStarted { cached: c, .. } => cached.push(c),
            Event::CacheDiscarded { path, error, .. } => {
                discarded.push(format!("{}: {error}", path.display()))
            }
            _ => {}
        })
        .expect("pipeline runs (a bad cache file is rebuilt, not fatal)");
    (packing, cached, discarded)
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

/// The cache files of `dir` whose names start with `prefix`.
fn cache_files(dir: &std::path::Path, prefix: &str) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.file_name().unwrap().to_string_lossy().starts_with(prefix))
        .collect();
    files.sort();
    files
}

/// A damaged (bit flip), partial (truncated) or misnamed cache file is a
/// cache miss with a warning naming the file and the problem; the step is
/// rebuilt with the same bits and the file repaired.
#[test]
fn a_bad_cache_file_is_a_warned_miss_and_is_rebuilt() {
    let dir = scratch("damaged");
    let pipeline = Pipeline::new(&dir);
    let procedure = Procedure::for_state(State::A, 32, 1.0).unwrap();
    let (reference, _) = pipeline.run(&procedure, 3, &mut |_| {}).unwrap();
    let gas = cache_files(&dir, "gas-").pop().unwrap();
    let compress = cache_files(&dir, "compress-").pop().unwrap();
    let good_gas = std::fs::read(&gas).unwrap();
    let good_compress = std::fs::read(&compress).unwrap();
    let mut flipped = good_gas.clone();
    let last = flipped.len() - 1;
    flipped[last] ^= 0xff;
    // Another sample's gas under this sample's name.
    let other = Pipeline::new(dir.join("other"));
    other.run(&procedure, 4, &mut |_| {}).unwrap();
    let misnamed = std::fs::read(cache_files(&dir.join("other"), "gas-").pop().unwrap()).unwrap();
    let cases = [
        (flipped, "checksum"),
        (good_gas[..good_gas.len() / 2].to_vec(), "truncated"),
        (misnamed, "records step key"),
    ];
    for (bytes, problem) in cases {
        std::fs::write(&gas, bytes).unwrap();
        std::fs::remove_file(&compress).unwrap();
        let (packing, cached, discarded) = run_with_events(&pipeline, &procedure, 3);
        assert_eq!(cached, [false, false]);
        assert_eq!(discarded.len(), 1, "{discarded:?}");
        assert!(discarded[0].contains("gas-"), "{discarded:?}");
        assert!(discarded[0].contains(problem), "{discarded:?}");
        assert_eq!(packing, reference);
        assert_eq!(std::fs::read(&gas).unwrap(), good_gas, "repaired");
        assert_eq!(std::fs::read(&compress).unwrap(), good_compress);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Regression: the records of a resumed run are those of the fresh run, bit
/// for bit. serde_json parsed floats to within an ulp until its
/// `float_roundtrip` feature was enabled, so state D's κ came back from a
/// cached record one ulp off and the sample's JSON output changed on resume.
#[test]
fn resumed_records_equal_the_fresh_ones_bit_for_bit() {
    let dir = scratch("records-d");
    let pipeline = Pipeline::new(&dir);
    let procedure = Procedure::for_state(State::D, 32, 0.5).unwrap();
    let (_, fresh) = pipeline.run(&procedure, 5, &mut |_| {}).unwrap();
    let (_, cached, discarded) = run_with_events(&pipeline, &procedure, 5);
    let (_, resumed) = pipeline.run(&procedure, 5, &mut |_| {}).unwrap();
    assert_eq!(cached, [true, true]);
    assert!(discarded.is_empty(), "{discarded:?}");
    assert_eq!(resumed, fresh);
    assert_eq!(
        serde_json::to_string(&resumed).unwrap(),
        serde_json::to_string(&fresh).unwrap()
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
