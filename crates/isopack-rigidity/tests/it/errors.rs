//! Bad input is a typed error naming the field, bead or contact; never a
//! panic.

use glam::DVec3;
use isopack_contact::HertzMindlin;
use isopack_core::PackingError;
use isopack_rigidity::{
    CheckParams, ContactModel, Network, RigidityChecker, RigidityError, Selection,
};

use crate::common::fcc_packing;

#[test]
fn mask_of_wrong_length_is_rejected() {
    let p = fcc_packing(2, 0.7405 * 1.003, false);
    let law = HertzMindlin::new(&p.material);
    let err = Network::new(
        &p,
        &law,
        &Selection::backbone(&[true; 5], ContactModel::Frictionless),
    )
    .unwrap_err();
    assert_eq!(
        err,
        RigidityError::SelectionLength {
            what: "bead roles",
            expected: 32,
            found: 5
        }
    );
}

#[test]
fn bad_contacts_are_named() {
    let p = fcc_packing(2, 0.7405 * 1.003, false);
    let law = HertzMindlin::new(&p.material);
    let all = Selection::whole(p.n(), ContactModel::Frictionless);
    let mut nan = p.clone();
    nan.contacts[4].branch = DVec3::new(f64::NAN, 0.0, 0.0);
    assert!(matches!(
        Network::new(&nan, &law, &all),
        Err(RigidityError::Packing(PackingError::NonFiniteContact {
            contact: 4,
            field: "branch",
            ..
        }))
    ));
    let mut out = p.clone();
    out.contacts[2].j = 99;
    assert!(matches!(
        Network::new(&out, &law, &all),
        Err(RigidityError::Packing(
            PackingError::ContactBeadOutOfRange {
                contact: 2,
                j: 99,
                ..
            }
        ))
    ));
    let mut own = p.clone();
    own.contacts[1].j = own.contacts[1].i;
    assert!(matches!(
        Network::new(&own, &law, &all),
        Err(RigidityError::Packing(PackingError::ContactOrientation {
            contact: 1,
            ..
        }))
    ));
}

#[test]
fn bad_check_parameters_are_named() {
    for (params, field) in [
        (
            CheckParams {
                anchor_stiffness: 0.0,
                ..Default::default()
            },
            "anchor_stiffness",
        ),
        (
            CheckParams {
                rolling_stiffness: f64::NAN,
                ..Default::default()
            },
            "rolling_stiffness",
        ),
        (
            CheckParams {
                pivot_tolerance: -1.0,
                ..Default::default()
            },
            "pivot_tolerance",
        ),
        (
            CheckParams {
                threads: 0,
                ..Default::default()
            },
            "threads",
        ),
    ] {
        match RigidityChecker::new(params) {
            Err(RigidityError::Param { field: f, .. }) => assert_eq!(f, field),
            other => panic!("expected an error on {field}, got {other:?}"),
        }
    }
}

#[test]
fn dense_reference_refuses_large_networks() {
    let p = crate::common::fcc_packing(7, 0.7405 * 1.003, true);
    let net = crate::common::whole(&p);
    assert!(matches!(
        isopack_rigidity::dense_rank(&net, 1e-9),
        Err(RigidityError::TooLargeForDense { rows: 24696, .. })
    ));
}

#[test]
fn contact_index_out_of_range_is_named() {
    let err = Selection::whole(4, ContactModel::Frictional)
        .keep_contacts(&[0, 7], 5)
        .unwrap_err();
    assert_eq!(err, RigidityError::ContactOutOfRange { index: 7, total: 5 });
}
