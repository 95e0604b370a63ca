//! Spatial reordering: a permutation, the same set of pairs after it, and
//! better locality than the input order.

use isopack_core::{Cell, DVec3};
use isopack_neighbors::{invert_permutation, permute, spatial_order, VerletList};
use proptest::prelude::*;

use crate::support::systems;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn reordering_keeps_the_same_pairs(sys in systems()) {
        let perm = spatial_order(&sys.cell, &sys.s);
        let inverse = invert_permutation(&perm).expect("a permutation");
        let reordered = permute(&perm, &sys.s).expect("indices in range");
        let mut before = VerletList::new(sys.cutoff, sys.skin).expect("valid");
        before.build(&sys.cell, &sys.s).expect("box large enough");
        let mut after = VerletList::new(sys.cutoff, sys.skin).expect("valid");
        after.build(&sys.cell, &reordered).expect("box large enough");
        // Map the reordered pairs back to old indices.
        let mut mapped: Vec<_> = after.pairs().iter().map(|p| {
            let (i, j) = (perm[p.i as usize], perm[p.j as usize]);
            if i < j { (i, j, p.image) } else { (j, i, p.image.map(|x| -x)) }
        }).collect();
        mapped.sort_unstable();
        let mut original: Vec<_> = before.pairs().iter().map(|p| (p.i, p.j, p.image)).collect();
        original.sort_unstable();
        prop_assert_eq!(mapped, original);
        for (new, &old) in perm.iter().enumerate() {
            prop_assert_eq!(inverse[old as usize] as usize, new);
        }
    }
}

#[test]
fn spatial_order_shortens_index_distance_of_neighbours() {
    // Beads on a shuffled lattice: after ordering, neighbours are much closer
    // in index than before (the point of the reordering).
    let cell = Cell::cubic(16.0).expect("cube");
    let mut s: Vec<DVec3> = (0..4096u32)
        .map(|k| DVec3::new((k % 16).into(), (k / 16 % 16).into(), (k / 256).into()) / 16.0)
        .collect();
    // Deterministic shuffle (multiplicative hash permutation of 0..4096,
    // modulo 2³² as the hash is meant: an odd factor permutes the residues).
    s = (0..4096u32)
        .map(|k| s[(k.wrapping_mul(2_654_435_761) % 4096) as usize])
        .collect();
    let spread = |s: &[DVec3]| {
        let mut list = VerletList::new(1.0, 0.1).expect("valid");
        list.build(&cell, s).expect("box large enough");
        list.pairs()
            .iter()
            .map(|p| f64::from(p.j - p.i))
            .sum::<f64>()
            / list.pairs().len() as f64
    };
    let ordered = permute(&spatial_order(&cell, &s), &s).expect("in range");
    assert!(
        spread(&ordered) < 0.2 * spread(&s),
        "{} vs {}",
        spread(&ordered),
        spread(&s)
    );
}

#[test]
fn permutation_helpers_reject_non_permutations() {
    assert_eq!(invert_permutation(&[0, 0]), None);
    assert_eq!(invert_permutation(&[0, 2]), None);
    assert_eq!(permute(&[0, 3], &[1.0, 2.0]), None);
    assert_eq!(invert_permutation(&[2, 0, 1]), Some(vec![1, 2, 0]));
}

#[test]
fn spatial_order_survives_non_finite_and_unwrapped_input() {
    let cell = Cell::cubic(4.0).expect("cube");
    let s = [
        DVec3::NAN,
        DVec3::splat(1.5),
        DVec3::splat(-0.25),
        DVec3::INFINITY,
    ];
    let perm = spatial_order(&cell, &s);
    assert!(invert_permutation(&perm).is_some());
}
