//! Contact forces do not depend on bead numbering nor on a periodic shift
//! of all beads (property test).

use isopack_core::{Cell, ContactRecord, DVec3, Friction, Packing};
use isopack_md::{CellControl, Md, MdParams, StressControl};
use isopack_neighbors::{in_spatial_order, spatial_order};
use proptest::prelude::*;
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::common::{dense_frictional, glass, stir};

/// Bead `k` of the result is bead `perm[k]` of `packing`; every position is
/// shifted by `shift` (fractional) and re-wrapped. Contacts follow, with
/// branch and T reversed when the pair's order flips.
fn renumber(packing: &Packing, perm: &[usize], shift: DVec3) -> Packing {
    let mut inverse = vec![0; perm.len()];
    for (k, &old) in perm.iter().enumerate() {
        inverse[old] = k;
    }
    let mut out = packing.clone();
    let b = &packing.beads;
    out.beads.s = perm.iter().map(|&o| Cell::wrap(b.s[o] + shift)).collect();
    out.beads.vel = perm.iter().map(|&o| b.vel[o]).collect();
    out.beads.omega = perm.iter().map(|&o| b.omega[o]).collect();
    out.contacts = packing
        .contacts
        .iter()
        .map(|c| {
            let (i, j) = (inverse[c.i as usize] as u32, inverse[c.j as usize] as u32);
            if i < j {
                ContactRecord { i, j, ..*c }
            } else {
                ContactRecord {
                    i: j,
                    j: i,
                    branch: -c.branch,
                    normal_force: c.normal_force,
                    tangential: -c.tangential,
                }
            }
        })
        .collect();
    out.contacts.sort_by_key(|c| (c.i, c.j));
    out
}

fn advance(packing: Packing, steps: usize) -> Packing {
    let material = glass(Friction::Coulomb(0.3), 0.98);
    let mut params = MdParams::new(material);
    params.cell = CellControl::Stress(StressControl::isotropic(1.0));
    let mut md = Md::new(packing, params).unwrap();
    for _ in 0..steps {
        md.step().unwrap();
    }
    md.packing()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(8))]

    #[test]
    fn forces_ignore_numbering_and_periodic_shift(
        seed in any::<u64>(),
        sx in 0.0f64..1.0, sy in 0.0f64..1.0, sz in 0.0f64..1.0,
    ) {
        let mut start = dense_frictional().clone();
        stir(&mut start, 0.02, 0.05, seed);
        let mut perm: Vec<usize> = (0..start.n()).collect();
        perm.shuffle(&mut ChaCha8Rng::seed_from_u64(seed));
        let shift = DVec3::new(sx, sy, sz);

        let a = advance(start.clone(), 20);
        let b = advance(renumber(&start, &perm, shift), 20);
        let scale = a.beads.force.iter().map(|f| f.length()).fold(0.0, f64::max);
        for (k, &old) in perm.iter().enumerate() {
            let (fa, fb) = (a.beads.force[old], b.beads.force[k]);
            prop_assert!((fa - fb).length() < 1e-8 * scale, "bead {old}: {fa} vs {fb}");
            let (ta, tb) = (a.beads.torque[old], b.beads.torque[k]);
            prop_assert!((ta - tb).length() < 1e-8 * scale, "bead {old}: {ta} vs {tb}");
        }
        let back = renumber(&b, &invert(&perm), DVec3::ZERO);
        prop_assert_eq!(a.contacts.len(), back.contacts.len());
        for (ca, cb) in a.contacts.iter().zip(&back.contacts) {
            prop_assert_eq!((ca.i, ca.j), (cb.i, cb.j));
            prop_assert!((ca.normal_force - cb.normal_force).abs() < 1e-8 * scale);
            prop_assert!((ca.tangential - cb.tangential).length() < 1e-8 * scale);
        }
    }
}

fn invert(perm: &[usize]) -> Vec<usize> {
    let mut inverse = vec![0; perm.len()];
    for (k, &old) in perm.iter().enumerate() {
        inverse[old] = k;
    }
    inverse
}

/// `in_spatial_order` is the relabelling by `spatial_order`, contacts
/// included, and it brings contact partners close in index.
#[test]
fn spatial_order_relabels_beads_and_contacts() {
    let mut start = dense_frictional().clone();
    let mut perm: Vec<usize> = (0..start.n()).collect();
    perm.shuffle(&mut ChaCha8Rng::seed_from_u64(5));
    start = renumber(&start, &perm, DVec3::ZERO);
    let sorted = in_spatial_order(start.clone());
    let order: Vec<usize> = (spatial_order(&start.cell, &start.beads.s).iter())
        .map(|&k| k as usize)
        .collect();
    let expected = renumber(&start, &order, DVec3::ZERO);
    assert_eq!(sorted.beads.s, expected.beads.s);
    assert_eq!(sorted.beads.vel, expected.beads.vel);
    assert_eq!(sorted.beads.omega, expected.beads.omega);
    assert_eq!(sorted.contacts, expected.contacts);
    let spread = |p: &Packing| {
        let gaps = p.contacts.iter().map(|c| f64::from(c.j - c.i));
        gaps.sum::<f64>() / p.contacts.len() as f64
    };
    assert!(
        spread(&sorted) < 0.7 * spread(&start),
        "mean index gap of contacts: {} sorted, {} shuffled",
        spread(&sorted),
        spread(&start)
    );
}
