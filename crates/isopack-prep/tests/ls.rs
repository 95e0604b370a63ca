//! The LS step of A' ends at its target solid fraction with no hard-sphere
//! overlap, for any sample; C's dilation refuses a packing it does not
//! separate.

use isopack_core::Packing;
use isopack_prep::{Pipeline, PrepError, Procedure, State, Step, StepOutcome};
use proptest::prelude::*;

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("isopack-prep-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Smallest centre distance over all pairs (brute force), in a.
fn min_distance(p: &Packing) -> f64 {
    let s = &p.beads.s;
    (0..s.len())
        .flat_map(|i| (i + 1..s.len()).map(move |j| (i, j)))
        .map(|(i, j)| p.cell.separation(s[i], s[j]).length())
        .fold(f64::INFINITY, f64::min)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3, ..ProptestConfig::default() })]

    #[test]
    fn ls_growth_ends_at_the_target_without_overlap(seed in 0u64..1000, target in 0.585..0.62f64) {
        let dir = scratch(&format!("ls-{seed}"));
        let mut procedure = Procedure::for_state(State::Ap, 256, 1.0).unwrap();
        procedure.steps.truncate(2);
        procedure.steps[1] = Step::LsCompress { growth_rate: 1e-2, target_solid_fraction: target };
        let (packing, records) = Pipeline::new(&dir).run(&procedure, seed, &mut |_| {}).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        prop_assert_eq!(packing.diameter, 1.0);
        prop_assert!((packing.solid_fraction() - target).abs() < 1e-12, "Φ = {}", packing.solid_fraction());
        let d = min_distance(&packing);
        prop_assert!(d > 1.0 - 1e-12, "pair at {} a", d);
        prop_assert!(d < 1.01, "the growth ends in contact (closest pair at {} a)", d);
        prop_assert!(packing.beads.vel.iter().all(|v| *v == isopack_core::DVec3::ZERO));
        match &records[1].outcome {
            StepOutcome::Ls { solid_fraction, jammed, collisions, intervals, .. } => {
                prop_assert!(!jammed);
                prop_assert_eq!(*solid_fraction, packing.solid_fraction());
                prop_assert_eq!(collisions.pairs_per_bead * 2.0, collisions.per_bead);
                // The interval 0.49 to 0.58 is crossed; the next one ends
                // at the target or at 0.61.
                prop_assert!(intervals[0].from == 0.49 && intervals[0].to == 0.58);
                let in_intervals: f64 = intervals.iter().map(|i| i.collisions.per_bead).sum();
                prop_assert!(in_intervals > 10.0 && in_intervals < collisions.per_bead);
            }
            other => prop_assert!(false, "not an LS outcome: {:?}", other),
        }
    }
}

#[test]
fn a_dilation_that_leaves_overlaps_is_an_error_naming_the_pair() {
    let dir = scratch("overlap");
    // A short compression: its packing has overlapping contacts.
    let mut procedure = Procedure::c(108, 5.0, 1.0, 50.0).unwrap();
    let err = Pipeline::new(&dir)
        .run(&procedure, 2, &mut |_| {})
        .unwrap_err();
    assert!(
        matches!(err, PrepError::StillOverlapping { dilation, distance, .. } if dilation == 1.0 && distance < 1.0),
        "{err}"
    );
    let msg = err.to_string();
    assert!(
        msg.contains("λ = 1") && msg.contains("overlapping"),
        "{msg}"
    );
    // The same input dilated enough is mixed.
    procedure.steps[2] = Step::Mix {
        dilation: 1.1,
        collisions_per_bead: 5.0,
    };
    procedure.steps.truncate(3);
    let (packing, records) = Pipeline::new(&dir).run(&procedure, 2, &mut |_| {}).unwrap();
    assert!(min_distance(&packing) >= 1.0);
    match records[2].outcome {
        StepOutcome::Mix {
            max_input_overlap,
            collisions,
            ..
        } => {
            assert!(max_input_overlap > 0.0);
            assert_eq!(collisions.per_bead, 5.0);
        }
        ref other => panic!("not a mix outcome: {other:?}"),
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
