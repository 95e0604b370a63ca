//! The packing contract: random valid packings pass `Packing::validate`,
//! and each single corruption is rejected with the variant that names it
//! (the bead or contact, the field).

use isopack_core::{
    arbitrary, Beads, Cell, ContactRecord, DVec3, Friction, Material, Packing, PackingError,
    ParamError, BRANCH_TOLERANCE,
};
use proptest::prelude::*;

/// A valid packing with bead values and forces within ±1e3.
fn packing() -> impl Strategy<Value = Packing> {
    arbitrary::packing((-1e3..1e3f64).boxed())
}

/// One corruption of a valid packing, and the error it must give.
#[derive(Debug, Clone, Copy)]
enum Corruption {
    NanColumn(usize, usize),
    PositionOutside(usize),
    ShortColumn(usize),
    SelfContact(usize),
    BeadOutOfRange(usize),
    Duplicate(usize),
    Swapped(usize),
    NanBranch(usize),
    InfiniteTangential(usize),
    NanNormalForce(usize),
    BranchOff(usize),
    ZeroBranch(usize),
    CellLength,
    Poisson,
}

const COLUMNS: [&str; 5] = ["s", "vel", "omega", "force", "torque"];

fn column(beads: &mut Beads, k: usize) -> &mut Vec<DVec3> {
    match k {
        0 => &mut beads.s,
        1 => &mut beads.vel,
        2 => &mut beads.omega,
        3 => &mut beads.force,
        _ => &mut beads.torque,
    }
}

/// A packing that serde bypassed the constructors for: the JSON of `p`
/// with one number replaced.
fn with_json(p: &Packing, edit: impl FnOnce(&mut serde_json::Value)) -> Packing {
    let mut value = serde_json::to_value(p).expect("serialisable");
    edit(&mut value);
    serde_json::from_value(value).expect("still a packing")
}

/// Applies `corruption` (indices taken modulo the sizes) and checks the
/// error. Returns false when the packing is too small for it.
fn corrupt_and_check(mut p: Packing, corruption: Corruption) -> Result<bool, TestCaseError> {
    let n = p.n();
    let nc = p.contacts.len();
    let err = |p: &Packing| {
        p.validate()
            .expect_err("a corrupted packing must be rejected")
    };
    match corruption {
        Corruption::NanColumn(k, b) => {
            let (k, b) = (k % 5, b % n);
            column(&mut p.beads, k)[b].y = f64::NAN;
            let e = err(&p);
            prop_assert!(
                matches!(e, PackingError::NonFiniteBead { bead, column, .. } if bead == b && column == COLUMNS[k]),
                "{e}"
            );
        }
        Corruption::PositionOutside(b) => {
            let b = b % n;
            p.beads.s[b].z = 1.0;
            let e = err(&p);
            prop_assert!(
                matches!(e, PackingError::OutsideCell { bead, .. } if bead == b),
                "{e}"
            );
        }
        Corruption::ShortColumn(k) => {
            let k = 1 + k % 4;
            column(&mut p.beads, k).pop();
            let e = err(&p);
            prop_assert!(
                matches!(e, PackingError::ColumnLength { column, len, n: m } if column == COLUMNS[k] && len == n - 1 && m == n),
                "{e}"
            );
        }
        Corruption::SelfContact(c) if nc > 0 => {
            let c = c % nc;
            p.contacts[c].j = p.contacts[c].i;
            let e = err(&p);
            prop_assert!(
                matches!(e, PackingError::ContactOrientation { contact, .. } if contact == c),
                "{e}"
            );
        }
        Corruption::BeadOutOfRange(c) if nc > 0 => {
            let c = c % nc;
            p.contacts[c].j = n as u32;
            let e = err(&p);
            prop_assert!(
                matches!(e, PackingError::ContactBeadOutOfRange { contact, j, .. } if contact == c && j as usize == n),
                "{e}"
            );
        }
        Corruption::Duplicate(c) if nc > 0 => {
            let c = c % nc;
            p.contacts.insert(c + 1, p.contacts[c]);
            let e = err(&p);
            prop_assert!(
                matches!(e, PackingError::DuplicateContact { contact, .. } if contact == c + 1),
                "{e}"
            );
        }
        Corruption::Swapped(c) if nc > 1 => {
            let c = c % (nc - 1);
            p.contacts.swap(c, c + 1);
            let e = err(&p);
            prop_assert!(
                matches!(e, PackingError::ContactsUnsorted { contact, .. } if contact == c + 1),
                "{e}"
            );
        }
        Corruption::NanBranch(c) if nc > 0 => {
            let c = c % nc;
            p.contacts[c].branch.x = f64::NAN;
            let e = err(&p);
            prop_assert!(
                matches!(e, PackingError::NonFiniteContact { contact, field: "branch", .. } if contact == c),
                "{e}"
            );
        }
        Corruption::InfiniteTangential(c) if nc > 0 => {
            let c = c % nc;
            p.contacts[c].tangential.z = f64::NEG_INFINITY;
            let e = err(&p);
            prop_assert!(
                matches!(e, PackingError::NonFiniteContact { contact, field: "tangential", .. } if contact == c),
                "{e}"
            );
        }
        Corruption::NanNormalForce(c) if nc > 0 => {
            let c = c % nc;
            p.contacts[c].normal_force = f64::NAN;
            let e = err(&p);
            prop_assert!(
                matches!(e, PackingError::NonFiniteNormalForce { contact, .. } if contact == c),
                "{e}"
            );
        }
        Corruption::BranchOff(c) if nc > 0 => {
            let c = c % nc;
            p.contacts[c].branch.x += 10.0 * BRANCH_TOLERANCE;
            let e = err(&p);
            prop_assert!(
                matches!(e, PackingError::BranchMismatch { contact, .. } if contact == c),
                "{e}"
            );
        }
        Corruption::ZeroBranch(c) if nc > 0 => {
            let c = c % nc;
            p.contacts[c].branch = DVec3::ZERO;
            let e = err(&p);
            prop_assert!(
                matches!(e, PackingError::ZeroBranch { contact, .. } if contact == c),
                "{e}"
            );
        }
        Corruption::CellLength => {
            let p = with_json(&p, |v| v["cell"]["lengths"][1] = (-2.0).into());
            let e = err(&p);
            prop_assert!(
                matches!(e, PackingError::Parameter(ParamError { field: "L2", value, .. }) if value == -2.0),
                "{e}"
            );
        }
        Corruption::Poisson => {
            let p = with_json(&p, |v| v["material"]["poisson"] = 0.7.into());
            let e = err(&p);
            prop_assert!(
                matches!(e, PackingError::Parameter(ParamError { field: "nu", .. })),
                "{e}"
            );
        }
        _ => return Ok(false),
    }
    Ok(true)
}

fn corruption() -> impl Strategy<Value = Corruption> {
    let k = 0usize..1000;
    prop_oneof![
        (k.clone(), k.clone()).prop_map(|(a, b)| Corruption::NanColumn(a, b)),
        k.clone().prop_map(Corruption::PositionOutside),
        k.clone().prop_map(Corruption::ShortColumn),
        k.clone().prop_map(Corruption::SelfContact),
        k.clone().prop_map(Corruption::BeadOutOfRange),
        k.clone().prop_map(Corruption::Duplicate),
        k.clone().prop_map(Corruption::Swapped),
        k.clone().prop_map(Corruption::NanBranch),
        k.clone().prop_map(Corruption::InfiniteTangential),
        k.clone().prop_map(Corruption::NanNormalForce),
        k.clone().prop_map(Corruption::BranchOff),
        k.prop_map(Corruption::ZeroBranch),
        Just(Corruption::CellLength),
        Just(Corruption::Poisson),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn valid_packings_pass(p in packing()) {
        prop_assert_eq!(p.validate(), Ok(()));
    }

    #[test]
    fn each_corruption_is_named(p in packing(), c in corruption()) {
        corrupt_and_check(p, c)?;
    }

    /// Relabelling a contact's beads the other way round (branch and T
    /// negated) keeps the geometry but breaks the i < j convention.
    #[test]
    fn reversed_contact_breaks_orientation(p in packing(), c in 0usize..1000) {
        prop_assume!(!p.contacts.is_empty());
        let c = c % p.contacts.len();
        let mut q = p;
        let r = q.contacts[c];
        q.contacts[c] = ContactRecord { i: r.j, j: r.i, branch: -r.branch, tangential: -r.tangential, ..r };
        let e = q.validate().expect_err("i > j");
        prop_assert!(matches!(e, PackingError::ContactOrientation { contact, .. } if contact == c), "{e}");
    }
}

/// A branch through another image than the nearest one is another contact
/// geometry: rejected, while the nearest image passes.
#[test]
fn branch_must_be_the_nearest_image() {
    let cell = Cell::cubic(4.0).expect("cell");
    let s = vec![DVec3::new(0.05, 0.5, 0.5), DVec3::new(0.95, 0.5, 0.5)];
    let material = Material::from_kappa(39000.0, 0.3, Friction::None, 0.98).expect("valid");
    let contact = |branch| ContactRecord {
        i: 0,
        j: 1,
        branch,
        normal_force: 0.0,
        tangential: DVec3::ZERO,
    };
    let mut p = Packing {
        cell,
        beads: Beads::at_rest(s),
        contacts: vec![contact(DVec3::new(-0.4, 0.0, 0.0))],
        material,
    };
    // 0.95 − 0.05 − 1 = −0.1 cell lengths: −0.4 a through the boundary.
    assert!((cell.separation(p.beads.s[0], p.beads.s[1]).x + 0.4).abs() < 1e-15);
    assert_eq!(p.validate(), Ok(()));
    p.contacts[0] = contact(DVec3::new(3.6, 0.0, 0.0));
    assert!(matches!(
        p.validate(),
        Err(PackingError::BranchMismatch { contact: 0, .. })
    ));
    assert_eq!(p.validate_records(), Ok(()));
}
