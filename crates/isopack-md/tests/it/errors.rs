//! Bad input and exploding runs are reported as errors naming the bead, the
//! pair or the field, and the step.

use isopack_core::{Beads, Cell, DVec3, Friction, Packing};
use isopack_md::{CellControl, Equilibrium, ExternalForce, Md, MdError, MdParams, StressControl};

use crate::common::glass;

fn two_beads(gap: f64, cell_edge: f64) -> Packing {
    let cell = Cell::cubic(cell_edge).unwrap();
    let s = vec![
        DVec3::new(0.3, 0.5, 0.5),
        DVec3::new(0.3 + (1.0 + gap) / cell_edge, 0.5, 0.5),
    ];
    Packing {
        cell,
        beads: Beads::at_rest(s),
        contacts: Vec::new(),
        material: glass(Friction::None, 0.98),
    }
}

fn fixed(material_friction: Friction) -> MdParams {
    let mut params = MdParams::new(glass(material_friction, 0.98));
    params.cell = CellControl::Fixed;
    params
}

#[test]
fn a_deep_overlap_names_the_pair_and_the_step() {
    let err = Md::new(two_beads(-0.1, 5.0), fixed(Friction::None)).unwrap_err();
    match err {
        MdError::Overlap {
            step,
            i,
            j,
            overlap,
            ..
        } => {
            assert_eq!((step, i, j), (0, 0, 1));
            assert!((overlap - 0.1).abs() < 1e-12);
        }
        other => panic!("{other}"),
    }
}

#[test]
fn a_bead_outrunning_the_skin_is_named() {
    let mut packing = two_beads(2.0, 6.0);
    packing.beads.vel[1] = DVec3::new(0.0, 1e3, 0.0);
    let mut md = Md::new(packing, fixed(Friction::None)).unwrap();
    match md.step().unwrap_err() {
        MdError::TooFast { step, bead, .. } => assert_eq!((step, bead), (0, 1)),
        other => panic!("{other}"),
    }
}

/// An error leaves the engine part-way through a step (some half-kicks
/// applied, others not), so neither `step` nor `run` may go on from it.
#[test]
fn an_engine_stopped_mid_step_refuses_to_go_on() {
    let mut packing = two_beads(2.0, 6.0);
    packing.beads.vel[1] = DVec3::new(0.0, 1e3, 0.0);
    let paper = Equilibrium::paper();
    let mut md = Md::new(packing.clone(), fixed(Friction::None)).unwrap();
    let err = md.run(&paper, 10.0, &mut |_| {}).unwrap_err();
    assert!(matches!(err, MdError::TooFast { step: 0, .. }), "{err}");
    for _ in 0..2 {
        let err = md.step().unwrap_err();
        assert!(matches!(err, MdError::Broken { steps_done: 0 }), "{err}");
        assert!(err.to_string().contains("new one"), "{err}");
    }
    let mut md = Md::new(packing, fixed(Friction::None)).unwrap();
    assert!(matches!(md.step(), Err(MdError::TooFast { .. })));
    let err = md.run(&paper, 10.0, &mut |_| {}).unwrap_err();
    assert!(matches!(err, MdError::Broken { steps_done: 0 }), "{err}");
}

#[test]
fn non_finite_input_is_rejected_with_the_bead() {
    let mut packing = two_beads(0.5, 5.0);
    packing.beads.vel[1].x = f64::NAN;
    let err = Md::new(packing, fixed(Friction::None)).unwrap_err();
    assert!(err.to_string().contains("bead 1"), "{err}");
}

#[test]
fn inconsistent_parameters_are_rejected() {
    let mut params = fixed(Friction::None);
    params.frozen = vec![true; 3];
    let err = Md::new(two_beads(0.5, 5.0), params).unwrap_err();
    assert!(
        err.to_string().contains("frozen mask has 3 entries"),
        "{err}"
    );

    let mut params = fixed(Friction::None);
    params.external_forces = vec![ExternalForce {
        bead: 7,
        force: DVec3::X,
    }];
    let err = Md::new(two_beads(0.5, 5.0), params).unwrap_err();
    assert_eq!(
        err,
        MdError::BeadIndex {
            field: "external_forces",
            bead: 7,
            n: 2
        }
    );

    let mut params = fixed(Friction::None);
    params.skin = -1.0;
    let err = Md::new(two_beads(0.5, 5.0), params).unwrap_err();
    assert!(err.to_string().contains("`skin`"), "{err}");

    let mut params = MdParams::new(glass(Friction::None, 0.98));
    params.cell = CellControl::Stress(StressControl {
        max_inertia_number: Some(0.0),
        ..StressControl::isotropic(1.0)
    });
    let err = Md::new(two_beads(0.5, 5.0), params).unwrap_err();
    assert!(err.to_string().contains("max_inertia_number"), "{err}");
}

#[test]
fn a_cell_too_small_for_the_neighbour_list_is_reported() {
    let err = Md::new(two_beads(0.05, 2.1), fixed(Friction::None)).unwrap_err();
    assert!(matches!(err, MdError::Neighbors { step: 0, .. }), "{err}");
}

#[test]
fn a_run_needs_a_time_limit_and_a_check_interval() {
    let mut md = Md::new(two_beads(0.5, 5.0), fixed(Friction::None)).unwrap();
    let criteria = Equilibrium::paper();
    let err = md.run(&criteria, f64::NAN, &mut |_| {}).unwrap_err();
    assert!(err.to_string().contains("max_time"), "{err}");
    let never = Equilibrium {
        check_interval: 0.0,
        ..criteria
    };
    let err = md.run(&never, 1.0, &mut |_| {}).unwrap_err();
    assert!(err.to_string().contains("check_interval"), "{err}");
}

/// Issue 13: the kick's failure path named its bead with
/// `position(..).unwrap_or_default()`, so a check that failed on one bead
/// but whose search found none would have blamed bead 0. The bead is now
/// the fastest one (a non-finite one first), which always exists and is
/// one that failed: a bead other than 0 pushed beyond the skin by an
/// enormous external force is the one named, and so is the faster of two
/// speeding beads.
#[test]
fn issue_13_kick_errors_name_the_failing_bead_not_bead_0() {
    let mut params = fixed(Friction::Coulomb(0.3));
    params.external_forces = vec![ExternalForce {
        bead: 1,
        force: DVec3::new(1e300, 0.0, 0.0),
    }];
    let mut md = Md::new(two_beads(2.0, 6.0), params).unwrap();
    match md.step().unwrap_err() {
        MdError::TooFast { bead, .. } | MdError::NonFinite { bead, .. } => assert_eq!(bead, 1),
        other => panic!("{other}"),
    }
    let cell = Cell::cubic(12.0).unwrap();
    let s = (0..8)
        .map(|k| DVec3::new(0.1 + 0.11 * f64::from(k), 0.5, 0.5))
        .collect();
    let mut beads = Beads::at_rest(s);
    beads.vel[2] = DVec3::new(0.0, 5e2, 0.0);
    beads.vel[6] = DVec3::new(0.0, 0.0, -1e3);
    let packing = Packing {
        cell,
        beads,
        contacts: Vec::new(),
        material: glass(Friction::None, 0.98),
    };
    let mut md = Md::new(packing, fixed(Friction::None)).unwrap();
    match md.step().unwrap_err() {
        MdError::TooFast { step, bead, .. } => assert_eq!((step, bead), (0, 6)),
        other => panic!("{other}"),
    }
}

/// Random sequential addition cannot pass Φ ≈ 0.38: asked for 0.45 it
/// stops with an error naming Φ instead of searching forever.
#[test]
fn a_loose_packing_too_dense_to_place_is_an_error() {
    let material = glass(Friction::None, 0.98);
    let err = isopack_md::random_loose_packing(64, 0.45, 1, material).unwrap_err();
    assert!(matches!(err, MdError::Packing(_)), "{err}");
    assert!(err.to_string().contains("Φ = 0.45"), "{err}");
}
