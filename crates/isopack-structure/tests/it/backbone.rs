//! Rattler identification on hand-built networks with known answers.

use isopack_core::{DVec3, Friction, PackingError};
use isopack_structure::{Backbone, StructureError, Threshold};

use crate::common::{add_bead, fcc_at_contact, network};

#[test]
fn fcc_crystal_has_no_rattler() {
    let p = fcc_at_contact(2, Friction::None);
    let b = Backbone::identify(&p, Threshold::paper(Friction::None)).expect("valid");
    assert!(b.rattlers.is_empty());
    assert_eq!(b.contacts.len(), 6 * 32);
    assert!(b.valence.iter().all(|&v| v == 12));
    assert_eq!(b.sweeps, 0);
}

/// A chain hanging from an FCC backbone: bead 32 (two backbone contacts and
/// one chain contact), bead 33 (two backbone contacts, two chain contacts),
/// bead 34 (one chain contact). Without friction the first sweep removes 32
/// and 34, which leaves 33 with two contacts for the second sweep. With
/// friction (two contacts suffice) only the dangling end 34 goes.
fn fcc_with_chain(friction: Friction) -> isopack_core::Packing {
    let mut p = fcc_at_contact(2, friction);
    let at = |z| DVec3::new(0.5, 0.5, z);
    add_bead(&mut p, at(0.5), &[(0, 1.0), (1, 1.0)]);
    add_bead(&mut p, at(0.55), &[(32, 1.0), (2, 1.0), (3, 1.0)]);
    add_bead(&mut p, at(0.6), &[(33, 1.0)]);
    p
}

#[test]
fn chain_of_rattlers_is_removed_in_two_sweeps() {
    let p = fcc_with_chain(Friction::None);
    let b = Backbone::identify(&p, Threshold::paper(Friction::None)).expect("valid");
    assert_eq!(b.rattlers, [32, 33, 34]);
    assert_eq!(b.sweeps, 2);
    assert_eq!(b.contacts.len(), 6 * 32, "only crystal contacts remain");
    assert!(b.valence[..32].iter().all(|&v| v == 12));
    assert!(b.valence[32..].iter().all(|&v| v == 0));
}

#[test]
fn frictional_chain_keeps_beads_with_two_contacts() {
    let p = fcc_with_chain(Friction::Coulomb(0.3));
    let b = Backbone::identify(&p, Threshold::paper(Friction::Coulomb(0.3))).expect("valid");
    assert_eq!(b.rattlers, [34]);
    assert_eq!(b.sweeps, 1);
    assert_eq!(&b.valence[32..], [3, 3, 0]);
    assert_eq!(b.contacts.len(), 6 * 32 + 5);
}

#[test]
fn bead_with_only_sub_tolerance_forces_is_a_rattler() {
    let tol = Threshold::PAPER_FORCE_TOLERANCE;
    for friction in [Friction::None, Friction::Coulomb(0.3), Friction::Infinite] {
        let mut p = fcc_at_contact(2, friction);
        let weak: Vec<(u32, f64)> = (0..6).map(|k| (k, 0.5 * tol)).collect();
        add_bead(&mut p, DVec3::splat(0.5), &weak);
        let b = Backbone::identify(&p, Threshold::paper(friction)).expect("valid");
        assert_eq!(b.rattlers, [32], "{friction:?}");
        assert_eq!(b.sweeps, 1);
    }
}

/// Four contacts of which one is below tolerance: three force-carrying
/// contacts make a frictionless rattler but a frictional backbone bead.
#[test]
fn contacts_below_tolerance_do_not_count() {
    let tol = Threshold::PAPER_FORCE_TOLERANCE;
    let mut p = fcc_at_contact(2, Friction::None);
    add_bead(
        &mut p,
        DVec3::splat(0.5),
        &[(0, 1.0), (1, 1.0), (2, 1.0), (3, 0.9 * tol)],
    );
    let frictionless = Backbone::identify(&p, Threshold::paper(Friction::None)).expect("valid");
    assert_eq!(frictionless.rattlers, [32]);
    let frictional =
        Backbone::identify(&p, Threshold::paper(Friction::Coulomb(0.3))).expect("valid");
    assert!(frictional.rattlers.is_empty());
    assert_eq!(frictional.valence[32], 3);
    // The tolerance is strict: N = tol does not carry force, just above does.
    let t = Threshold::new(4, 1.0).expect("valid");
    assert!(!t.carries_force(1.0) && t.carries_force(1.0 + 1e-12));
}

#[test]
fn threshold_rejects_nonsense() {
    assert!(Threshold::new(0, 1e-4).is_err());
    assert!(Threshold::new(4, -1.0).is_err());
    assert!(Threshold::new(4, f64::NAN).is_err());
    assert_eq!(Threshold::paper(Friction::Infinite).min_contacts(), 2);
    assert_eq!(Threshold::paper(Friction::None).min_contacts(), 4);
}

#[test]
fn bad_contacts_are_errors_naming_the_contact() {
    let t = Threshold::paper(Friction::None);
    let out = network(
        3,
        &[(0, 1, 1.0, DVec3::ZERO), (1, 3, 1.0, DVec3::ZERO)],
        Friction::None,
    );
    assert_eq!(
        Backbone::identify(&out, t),
        Err(StructureError::Packing(
            PackingError::ContactBeadOutOfRange {
                contact: 1,
                i: 1,
                j: 3,
                n: 3
            }
        ))
    );
    let nan = network(3, &[(0, 1, f64::NAN, DVec3::ZERO)], Friction::None);
    assert!(matches!(
        Backbone::identify(&nan, t),
        Err(StructureError::Packing(
            PackingError::NonFiniteNormalForce { contact: 0, .. }
        ))
    ));
    let own = network(3, &[(2, 2, 1.0, DVec3::ZERO)], Friction::None);
    assert!(matches!(
        Backbone::identify(&own, t),
        Err(StructureError::Packing(PackingError::ContactOrientation {
            contact: 0,
            ..
        }))
    ));
}
