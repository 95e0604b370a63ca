//! The deforming-box rebuild criterion: whenever it accepts a state, no pair
//! within the cutoff is missing, and it is not needlessly conservative.

use isopack_core::{Cell, DVec3};
use isopack_neighbors::VerletList;
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::support::{brute_force, systems, System};

/// Asserts that every pair closer than the cutoff in the current state is
/// listed with the image that gives that separation.
fn assert_complete(list: &VerletList, cell: &Cell, s: &[DVec3]) {
    for want in brute_force(cell, s, list.cutoff()) {
        let row = list.row(want.i as usize);
        let found = row.iter().find(|p| p.j == want.j);
        let Some(found) = found else {
            panic!("pair ({}, {}) within the cutoff is missing", want.i, want.j);
        };
        let (i, j) = (want.i as usize, want.j as usize);
        let r = cell.to_real(s[j] - s[i] + found.image_shift());
        assert!(
            r.length() < list.cutoff() * (1.0 + 1e-12),
            "pair ({i}, {j}) listed with the wrong image: |r| = {}",
            r.length()
        );
    }
}

/// Adversarial moves: every bead takes part in at most one unlisted pair
/// just outside the list range, and both move straight towards each other
/// by up to `reach` each; other beads jitter randomly. Coordinates are not
/// re-wrapped.
fn approach_unlisted_pairs(
    list: &VerletList,
    cell: &Cell,
    s: &[DVec3],
    reach: f64,
    rng: &mut ChaCha8Rng,
) -> Vec<DVec3> {
    let range = list.cutoff() + list.skin();
    let mut moved = s.to_vec();
    let mut taken = vec![false; s.len()];
    for near in brute_force(cell, s, 1.5 * range) {
        let (i, j) = (near.i as usize, near.j as usize);
        let listed = list.row(i).iter().any(|p| p.j == near.j);
        if listed || taken[i] || taken[j] {
            continue;
        }
        taken[i] = true;
        taken[j] = true;
        let toward = cell.separation(s[i], s[j]).normalize();
        moved[i] += cell.to_frac(toward * reach * rng.random::<f64>());
        moved[j] -= cell.to_frac(toward * reach * rng.random::<f64>());
    }
    for (k, m) in moved.iter_mut().enumerate() {
        if !taken[k] {
            let dir = DVec3::new(rng.random(), rng.random(), rng.random()) - 0.5;
            *m += cell.to_frac(dir * reach);
        }
    }
    moved
}

/// Box lengths scaled independently per axis by factors in `1 ± strain`.
fn deformed(cell: &Cell, strain: f64, rng: &mut ChaCha8Rng) -> Cell {
    let factors = DVec3::from_array(std::array::from_fn(|_| {
        1.0 + strain * (2.0 * rng.random::<f64>() - 1.0)
    }));
    Cell::new(cell.lengths() * factors).expect("positive lengths")
}

fn built(sys: &System) -> VerletList {
    let mut list = VerletList::new(sys.cutoff, sys.skin).expect("valid parameters");
    list.build(&sys.cell, &sys.s).expect("box large enough");
    list
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Several rounds of adversarial moves and anisotropic box changes of
    /// sizes straddling the skin budget: every accepted state is complete.
    #[test]
    fn accepted_states_miss_no_pair(sys in systems(), seed in any::<u64>()) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let list = built(&sys);
        let mut accepted = 0;
        for round in 0..8 {
            let strain = sys.skin * 0.1 * f64::from(round % 4);
            let cell = deformed(&sys.cell, strain, &mut rng);
            let reach = 0.8 * sys.skin * rng.random::<f64>();
            let s = approach_unlisted_pairs(&list, &cell, &sys.s, reach, &mut rng);
            if list.is_valid(&cell, &s) {
                accepted += 1;
                assert_complete(&list, &cell, &s);
            }
        }
        // The generator is meant to straddle the budget, not to be rejected.
        prop_assume!(accepted > 0);
    }

    /// Accepted states along a trajectory of small steps (the MD use case):
    /// complete at every accepted step, and rebuilding when rejected restores
    /// validity.
    #[test]
    fn trajectory_with_rebuilds_stays_complete(sys in systems(), seed in any::<u64>()) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut list = built(&sys);
        let mut cell = sys.cell;
        let mut s = sys.s.clone();
        for _ in 0..12 {
            let next = deformed(&cell, 0.02 * sys.skin, &mut rng);
            // Keep the box admissible for rebuilds.
            if next.lengths().min_element() <= 2.0 * (sys.cutoff + sys.skin) {
                continue;
            }
            cell = next;
            s = approach_unlisted_pairs(&list, &cell, &s, 0.15 * sys.skin, &mut rng);
            if list.ensure_valid(&cell, &s).expect("box large enough") {
                prop_assert!(list.is_valid(&cell, &s));
            }
            assert_complete(&list, &cell, &s);
        }
    }
}

#[test]
fn fixed_box_accepts_moves_below_half_skin_and_rejects_above() {
    // Classic criterion at fixed box: two largest displacements summing to
    // less than the skin are accepted, more are rejected.
    let skin = 0.2;
    let cell = Cell::cubic(10.0).expect("cube");
    let s: Vec<DVec3> = (0..8)
        .map(|k| DVec3::new(0.1 * f64::from(k), 0.5, 0.5))
        .collect();
    let mut list = VerletList::new(1.0, skin).expect("valid");
    list.build(&cell, &s).expect("box large enough");
    let shift = |s: &[DVec3], k: usize, dx: f64| {
        let mut t = s.to_vec();
        t[k].x += dx / cell.lengths().x;
        t
    };
    let both = |a: f64, b: f64| shift(&shift(&s, 2, a), 5, -b);
    assert!(list.is_valid(&cell, &s));
    assert!(list.is_valid(&cell, &both(0.0999, 0.0999)));
    assert!(list.is_valid(&cell, &both(0.15, 0.0499)));
    assert!(!list.is_valid(&cell, &both(0.1001, 0.1001)));
    assert!(!list.is_valid(&cell, &both(0.2001, 0.0)));
    let margin = list.displacement_margin(&cell, &both(0.05, 0.05));
    assert!((margin - 0.1).abs() < 1e-9, "margin {margin}");
}

#[test]
fn compression_uses_up_the_skin() {
    // Pure affine compression by λ with no bead motion: valid while
    // λ·(cutoff + skin) ≥ cutoff, i.e. λ ≥ 1/1.1 here, and the tight case
    // is real: two beads just outside the list range end at 1.1·λ.
    let cell = Cell::cubic(10.0).expect("cube");
    let s = vec![
        DVec3::new(0.2, 0.5, 0.5),
        DVec3::new(0.2 + 0.110_001, 0.5, 0.5),
    ];
    let mut list = VerletList::new(1.0, 0.1).expect("valid");
    list.build(&cell, &s).expect("box large enough");
    assert!(list.pairs().is_empty(), "distance 1.10001 is not < 1.1");
    let squeezed = |lambda_x: f64| Cell::new(DVec3::new(10.0 * lambda_x, 12.0, 10.0)).expect("box");
    assert!(list.is_valid(&squeezed(1.0 / 1.1 + 1e-5), &s));
    assert!(!list.is_valid(&squeezed(1.0 / 1.1 - 1e-5), &s));
    // Expansion of one axis does not excuse compression of another.
    assert!(!list.is_valid(&Cell::new(DVec3::new(20.0, 20.0, 8.9)).expect("box"), &s));
}

#[test]
fn invalid_before_build_after_resize_and_for_nan() {
    let cell = Cell::cubic(5.0).expect("cube");
    let s = vec![DVec3::splat(0.1), DVec3::splat(0.6)];
    let mut list = VerletList::new(1.0, 0.1).expect("valid");
    assert!(!list.is_valid(&cell, &s));
    list.build(&cell, &s).expect("box large enough");
    assert!(list.is_valid(&cell, &s));
    assert!(!list.is_valid(&cell, &s[..1]));
    assert!(!list.is_valid(&cell, &[s[0], DVec3::NAN]));
    assert!(!list.is_valid(&cell, &[s[0], DVec3::INFINITY]));
    assert_eq!(list.build_count(), 1);
}
