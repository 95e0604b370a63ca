//! Bad input is reported as a typed error naming the field, axis or bead.

use isopack_core::{Cell, DVec3};
use isopack_neighbors::{NeighborError, VerletList};

#[test]
fn bad_parameters_are_named() {
    for (cutoff, skin, field) in [
        (0.0, 0.1, "cutoff"),
        (1.0, f64::NAN, "skin"),
        (-1.0, 0.1, "cutoff"),
    ] {
        match VerletList::new(cutoff, skin) {
            Err(NeighborError::InvalidParameter { field: f, .. }) => assert_eq!(f, field),
            other => panic!("expected InvalidParameter for {field}, got {other:?}"),
        }
    }
}

#[test]
fn too_small_box_names_the_axis() {
    let mut list = VerletList::new(1.0, 0.1).expect("valid");
    let cell = Cell::new(DVec3::new(5.0, 2.2, 5.0)).expect("box");
    let err = list
        .build(&cell, &[DVec3::ZERO])
        .expect_err("L2 = 2.2 ≤ 2.2");
    assert_eq!(
        err,
        NeighborError::BoxTooSmall {
            axis: 2,
            length: 2.2,
            minimum: 2.2
        }
    );
    assert!(err.to_string().contains("L2"));
}

#[test]
fn too_long_box_names_the_axis() {
    // Beyond 2²⁰ ranges the f32 test could not resolve the range.
    let mut list = VerletList::new(1.0, 0.1).expect("valid");
    let long = 1.1 * 2f64.powi(20) * 1.01;
    let cell = Cell::new(DVec3::new(5.0, 5.0, long)).expect("box");
    let err = list
        .build(&cell, &[DVec3::ZERO, DVec3::splat(0.5)])
        .expect_err("too long");
    assert!(
        matches!(err, NeighborError::BoxTooLarge { axis: 3, .. }),
        "{err:?}"
    );
    assert!(err.to_string().contains("L3"));
    assert!(!list.is_valid(&cell, &[DVec3::ZERO, DVec3::splat(0.5)]));
}

#[test]
fn bad_position_names_the_bead_and_invalidates_the_list() {
    let cell = Cell::cubic(5.0).expect("cube");
    let mut list = VerletList::new(1.0, 0.1).expect("valid");
    let good = vec![DVec3::splat(0.1), DVec3::splat(0.3), DVec3::splat(0.7)];
    list.build(&cell, &good).expect("box large enough");
    let mut bad = good.clone();
    bad[2].y = f64::NAN;
    match list.build(&cell, &bad) {
        Err(NeighborError::PositionOutOfRange {
            bead: 2, axis: 2, ..
        }) => {}
        other => panic!("expected PositionOutOfRange for bead 2, got {other:?}"),
    }
    assert!(
        !list.is_valid(&cell, &good),
        "a failed build leaves no valid list"
    );
    bad[2].y = 40.0;
    assert!(list.build(&cell, &bad).is_err());
}

#[test]
fn empty_and_single_bead_systems() {
    let cell = Cell::cubic(5.0).expect("cube");
    let mut list = VerletList::new(1.0, 0.1).expect("valid");
    list.build(&cell, &[]).expect("empty is fine");
    assert!(list.pairs().is_empty());
    assert_eq!(list.row_offsets(), &[0]);
    assert!(list.is_valid(&cell, &[]));
    list.build(&cell, &[DVec3::splat(0.5)]).expect("one bead");
    assert_eq!(list.row_offsets(), &[0, 0]);
    assert!(list.row(7).is_empty());
}
