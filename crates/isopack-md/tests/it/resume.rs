//! A run stopped at a checkpoint and resumed, after a trip through bytes,
//! ends bit for bit where the run that never stopped ends, also when the
//! first run was stopped by a shorter time limit; a checkpoint
//! whose parts disagree is refused with an error naming the problem.

use isopack_core::{Friction, Packing};
use isopack_md::{
    Checkpoint, Equilibrium, Md, MdError, MdParams, Observation, RunOutcome, RunReport,
};

use crate::common::{glass, random_gas};

/// Compression time of the test runs, in τ: long enough for the cell to
/// shrink, contacts to form and the list to be rebuilt many times.
const RUN_TIME: f64 = 24.0;
/// Time at which the checkpoint is taken, in τ.
const PAUSE_AT: f64 = 9.0;

/// Criteria checked every 0.5 τ that are never all met (the kinetic
/// energy bound), with loose force bounds and a short stall window, so
/// that the stall watch, part of the checkpoint, quenches the run.
fn criteria() -> Equilibrium {
    Equilibrium {
        max_force: 0.05,
        max_moment: 0.05,
        stress_tolerance: 0.02,
        max_kinetic_energy_per_bead: 1e-14,
        check_interval: 0.5,
        stall_window: 2.0,
    }
}

fn start(threads: usize) -> (Packing, MdParams) {
    let material = glass(Friction::Coulomb(0.3), 0.5);
    let mut params = MdParams::new(material);
    params.threads = threads;
    (random_gas(160, 0.3, 77, material), params)
}

/// A whole run: its report, the observations of its checks, the final
/// packing and list builds, and the checkpoint taken at the first check at
/// or after `PAUSE_AT` (the run goes on past it).
struct Whole {
    report: RunReport,
    observations: Vec<Observation>,
    packing: Packing,
    builds: u64,
    checkpoint: Option<Checkpoint>,
}

fn finish(md: &mut Md, progress: Option<isopack_md::RunProgress>) -> Whole {
    let mut observations = Vec::new();
    let mut checkpoint = None;
    let report = md
        .run_checkpointed(
            &criteria(),
            RUN_TIME,
            progress,
            &mut |o| observations.push(*o),
            &mut |paused| {
                if checkpoint.is_none() && paused.time() >= PAUSE_AT {
                    checkpoint = Some(paused.checkpoint());
                }
            },
        )
        .unwrap();
    Whole {
        report,
        observations,
        packing: md.packing(),
        builds: md.list_builds(),
        checkpoint,
    }
}

fn through_bytes(checkpoint: &Checkpoint) -> Checkpoint {
    let bytes = postcard::to_stdvec(checkpoint).unwrap();
    postcard::from_bytes(&bytes).unwrap()
}

#[test]
fn a_resumed_run_ends_where_the_run_that_never_stopped_ends() {
    for threads in [1, 2] {
        let (packing, params) = start(threads);
        let mut md = Md::new(packing.clone(), params.clone()).unwrap();
        let plain = md.run(&criteria(), RUN_TIME, &mut |_| {}).unwrap();
        let whole = finish(&mut Md::new(packing, params).unwrap(), None);
        assert_eq!(whole.report, plain, "pausing changed the run");
        assert!(
            whole.report.quenches > 0 && whole.builds > 10,
            "the test run must quench and rebuild: {:?}, {} builds",
            whole.report,
            whole.builds
        );
        let checkpoint = whole.checkpoint.expect("a check past PAUSE_AT");
        let paused_at = checkpoint.time();
        let (mut resumed, progress) = Md::resume(through_bytes(&checkpoint)).unwrap();
        let rest = finish(&mut resumed, Some(progress));
        assert_eq!(rest.report, whole.report, "{threads} threads: the report");
        assert_eq!(
            rest.packing, whole.packing,
            "{threads} threads: the packing"
        );
        assert_eq!(rest.builds, whole.builds, "{threads} threads: list builds");
        let seen_after: Vec<_> = (whole.observations.iter())
            .filter(|o| o.time >= paused_at)
            .collect();
        assert_eq!(
            rest.observations.iter().collect::<Vec<_>>(),
            seen_after,
            "{threads} threads: the checks after the pause"
        );
    }
}

/// A run with `max_time` = `LIMIT`, off the grid of checks, stopped by its
/// limit, goes on under the longer `RUN_TIME` from the checkpoint of its
/// last check before the limit, and then ends bit for bit where a run
/// started with `RUN_TIME` ends: a time limit can be raised after the
/// fact.
#[test]
fn a_run_stopped_by_its_time_limit_goes_on_under_a_later_one() {
    const LIMIT: f64 = 9.3;
    let (packing, params) = start(1);
    let whole = finish(&mut Md::new(packing.clone(), params.clone()).unwrap(), None);
    let mut md = Md::new(packing, params).unwrap();
    let mut last = Vec::new();
    let short = md
        .run_checkpointed(&criteria(), LIMIT, None, &mut |_| {}, &mut |paused| {
            if paused.is_last_before_limit() {
                last.push(paused.checkpoint());
            }
        })
        .unwrap();
    assert_eq!(short.outcome, RunOutcome::TimeLimit);
    let [checkpoint] = &last[..] else {
        panic!(
            "{} checks were the last before the limit, not 1",
            last.len()
        );
    };
    let before = LIMIT - checkpoint.elapsed();
    let interval = criteria().check_interval;
    assert!(
        before > 0.0 && before <= interval + md.dt(),
        "the last check before the limit came {before} τ before it"
    );
    let (mut resumed, progress) = Md::resume(through_bytes(checkpoint)).unwrap();
    let rest = finish(&mut resumed, Some(progress));
    assert_eq!(rest.report, whole.report, "the report");
    assert_eq!(rest.packing, whole.packing, "the packing");
    assert_eq!(rest.builds, whole.builds, "list builds");
}

/// The checkpoint as JSON, edited by `edit`, read back.
fn edited(checkpoint: &Checkpoint, edit: impl FnOnce(&mut serde_json::Value)) -> Checkpoint {
    let mut json = serde_json::to_value(checkpoint).unwrap();
    edit(&mut json);
    serde_json::from_value(json).unwrap()
}

fn refusal(checkpoint: Checkpoint) -> String {
    match Md::resume(checkpoint) {
        Err(e @ MdError::Checkpoint(_)) => e.to_string(),
        Err(e) => panic!("refused for another reason: {e}"),
        Ok(_) => panic!("a checkpoint whose parts disagree was accepted"),
    }
}

#[test]
fn a_checkpoint_whose_parts_disagree_is_refused() {
    let (packing, params) = start(1);
    let whole = finish(&mut Md::new(packing, params).unwrap(), None);
    let checkpoint = whole.checkpoint.unwrap();
    let fewer_velocities = edited(&checkpoint, |j| {
        j["sdot"].as_array_mut().unwrap().pop();
    });
    assert!(refusal(fewer_velocities).contains("velocities"));
    let moved_list = edited(&checkpoint, |j| {
        j["list"]["reference"][3] = serde_json::json!([0.5, 0.5, 0.5]);
    });
    let message = refusal(moved_list);
    assert!(message.contains("pairs"), "{message}");
    let short_column = edited(&checkpoint, |j| {
        let slots = &mut j["contacts"]["store"]["chunks"][0]["slots"];
        slots["j"].as_array_mut().unwrap().pop();
    });
    assert!(refusal(short_column).contains("unequal lengths"));
    let more_threads = edited(&checkpoint, |j| j["params"]["threads"] = 2.into());
    assert!(refusal(more_threads).contains("chunks"));
}
