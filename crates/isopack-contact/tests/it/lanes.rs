//! The batched law: each lane of `update_lanes` gives the same bits as
//! `update` on that contact alone, whatever its neighbours in the batch
//! (sticking, sliding, separating, large pivots, NaN).

use crate::common::{material, MU};
use crate::friction::{case, Case};
use isopack_contact::{ForceLanes, HertzMindlin, HistoryLanes, KinematicsLanes, LANES};
use isopack_core::Friction;
use proptest::prelude::*;
use proptest::strategy::ValueTree;

/// A batch of contacts: cases of the friction tests, some turned into
/// separations (h ≤ 0) or given a pivot beyond the sin/cos series range.
fn batch() -> impl Strategy<Value = Vec<Case>> {
    prop::collection::vec((case(1.5, 2.0), 0..6u8), LANES).prop_map(|cases| {
        cases
            .into_iter()
            .map(|(mut c, kind)| {
                match kind {
                    0 => c.kinematics.overlap = -c.kinematics.overlap,
                    1 => c.kinematics.pivot_angle *= 30.0,
                    _ => {}
                }
                c
            })
            .collect()
    })
}

/// The batch through `update_lanes`: forces and updated histories.
fn run_lanes(law: &HertzMindlin, cases: &[Case]) -> (ForceLanes<LANES>, HistoryLanes<LANES>) {
    let mut kinematics = KinematicsLanes::<LANES>::default();
    let mut history = HistoryLanes::<LANES>::default();
    for (l, c) in cases.iter().enumerate() {
        kinematics.set(l, &c.kinematics);
        history.set(l, &c.history);
    }
    let mut out = ForceLanes::<LANES>::default();
    law.update_lanes(&kinematics, &mut history, &mut out);
    (out, history)
}

fn assert_lanes_match_scalar(law: &HertzMindlin, cases: &[Case]) -> Result<(), TestCaseError> {
    let (out, history) = run_lanes(law, cases);
    for (l, c) in cases.iter().enumerate() {
        let mut alone = c.history;
        let f = law.update(&c.kinematics, &mut alone);
        // Debug formatting prints every bit of each f64 (and NaN as NaN).
        prop_assert_eq!(format!("{:?}", out.get(l)), format!("{f:?}"), "lane {}", l);
        prop_assert_eq!(
            format!("{:?}", history.get(l)),
            format!("{alone:?}"),
            "lane {}",
            l
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn each_lane_is_the_scalar_law(cases in batch(), friction in 0..3u8) {
        let friction = match friction {
            0 => Friction::None,
            1 => Friction::Coulomb(MU),
            _ => Friction::Infinite,
        };
        let law = HertzMindlin::new(&material(friction, 0.98));
        assert_lanes_match_scalar(&law, &cases)?;
    }
}

#[test]
fn a_nan_lane_stays_in_its_lane() {
    let law = HertzMindlin::new(&material(Friction::Coulomb(MU), 0.98));
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let mut cases = batch().new_tree(&mut runner).expect("strategy").current();
    cases[3].kinematics.overlap = f64::NAN;
    assert_lanes_match_scalar(&law, &cases).expect("lanes match");
    let (out, _) = run_lanes(&law, &cases);
    for l in 0..LANES {
        assert_eq!(out.normal[l].is_nan(), l == 3, "lane {l}: {:?}", out.get(l));
    }
}
