//! `MdParams::contacts_only_between` (App. E's runs with only the
//! pre-existing contacts): a pair outside the set never touches, however
//! the beads move, while the same run with every pair allowed does create
//! contacts; pairs in the set collide as usual.

use std::collections::BTreeSet;

use isopack_core::{DVec3, Friction};
use isopack_md::{CellControl, Md, MdParams};

use crate::common::{dense_frictional, glass, head_on, stir};

/// Two beads approaching head-on at relative speed 1 in a fixed cell; the
/// number of steps in which they touch over a time that would see them
/// collide and part.
fn steps_touching(allowed: Option<Vec<(u32, u32)>>) -> (usize, DVec3) {
    let material = glass(Friction::Coulomb(0.3), 0.0);
    let packing = head_on(material, 1.0);
    let mut params = MdParams::new(material);
    params.cell = CellControl::Fixed;
    params.contacts_only_between = allowed;
    let mut md = Md::new(packing, params).unwrap();
    let mut touching = 0;
    while md.time() < 2.0 {
        md.step().unwrap();
        touching += md.contact_count();
    }
    (touching, md.packing().beads.vel[0])
}

#[test]
fn a_pair_outside_the_set_passes_through_and_one_inside_collides() {
    let (none, v) = steps_touching(Some(Vec::new()));
    assert_eq!(none, 0);
    assert_eq!(v, DVec3::new(0.5, 0.0, 0.0), "no force acted");
    // Either order names the pair.
    let (some, v) = steps_touching(Some(vec![(1, 0)]));
    assert!(some > 0);
    assert!(v.x < 0.0, "bounced back: {v}");
}

/// The contacts of the packing now, as pairs.
fn pairs(md: &Md) -> BTreeSet<(u32, u32)> {
    md.packing().contacts.iter().map(|c| (c.i, c.j)).collect()
}

#[test]
fn a_stirred_packing_keeps_to_its_initial_contacts() {
    let mut start = dense_frictional().clone();
    stir(&mut start, 0.05, 0.05, 3);
    let initial: BTreeSet<(u32, u32)> = start.contacts.iter().map(|c| (c.i, c.j)).collect();
    let run = |allowed: Option<Vec<(u32, u32)>>| {
        let mut params = MdParams::new(start.material);
        params.cell = CellControl::Fixed;
        params.contacts_only_between = allowed;
        let mut md = Md::new(start.clone(), params).unwrap();
        let mut seen = BTreeSet::new();
        for _ in 0..200 {
            for _ in 0..20 {
                md.step().unwrap();
            }
            seen.extend(pairs(&md));
        }
        (seen, md.list_builds())
    };
    let (free, _) = run(None);
    assert!(
        free.difference(&initial).count() > 10,
        "the stirring must create contacts for the test to mean anything"
    );
    let (kept, builds) = run(Some(initial.iter().copied().collect()));
    assert!(builds > 1, "the list was rebuilt");
    let new: Vec<_> = kept.difference(&initial).collect();
    assert!(new.is_empty(), "new contacts {new:?}");
}
