//! z(h) against a direct count (issue 16): `gap_coordination` equals twice
//! the number of pairs of selected beads within gap h, per selected bead,
//! counted over every pair and every periodic image (27 images of each
//! bead, none assumed nearest), on random gases in random rectangular
//! cells and on perturbed FCC crystals, with random bead selections.

use isopack_core::{fcc, Cell, DVec3, Packing};
use isopack_structure::gap_coordination;
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::common::{free_beads, random_gas, PHI_FCC};

/// Pairs (i < j, both selected) and their images closer than `1 + h`
/// (centre distance, in a), by brute force over the 27 images
/// `s_j + m`, m ∈ {−1, 0, 1}³, of every bead; a bead and its own images are
/// never within reach because the reach is below half the cell.
fn direct_count(packing: &Packing, h: f64, selected: &[bool]) -> usize {
    let lengths = packing.cell.lengths();
    let real = |s: DVec3| s * lengths;
    let images: Vec<DVec3> = (-1..=1)
        .flat_map(|x| (-1..=1).flat_map(move |y| (-1..=1).map(move |z| (x, y, z))))
        .map(|(x, y, z)| DVec3::new(x as f64, y as f64, z as f64))
        .collect();
    let s = &packing.beads.s;
    let chosen: Vec<usize> = (0..s.len()).filter(|&b| selected[b]).collect();
    let mut count = 0;
    // Positions lie in [0, 1)³ (a valid packing's): the 27 images of bead
    // j hold every image within half a cell of bead i.
    for (k, &i) in chosen.iter().enumerate() {
        for &j in &chosen[k + 1..] {
            count += images
                .iter()
                .filter(|&&m| real(s[j] + m - s[i]).length() <= 1.0 + h)
                .count();
        }
    }
    count
}

/// z(h) of the direct count: 2 · pairs / selected beads.
fn direct_z(packing: &Packing, h: f64, selected: &[bool]) -> f64 {
    let beads = selected.iter().filter(|&&b| b).count().max(1);
    2.0 * direct_count(packing, h, selected) as f64 / beads as f64
}

/// FCC of 4k³ beads at contact, each bead moved by up to `shake` a in each
/// direction (seeded), wrapped back into the cell.
fn shaken_fcc(k: usize, shake: f64, seed: u64) -> Packing {
    let (cell, s) = fcc(k, 1.0, PHI_FCC).expect("valid FCC");
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let lengths = cell.lengths();
    let s = s
        .into_iter()
        .map(|s| {
            let kick = DVec3::new(
                rng.random_range(-shake..=shake),
                rng.random_range(-shake..=shake),
                rng.random_range(-shake..=shake),
            );
            Cell::wrap(s + kick / lengths)
        })
        .collect();
    free_beads(cell, s)
}

/// A selection of about `fraction` of the beads (all when 1), seeded.
fn selection(n: usize, fraction: f64, seed: u64) -> Vec<bool> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5e1e_c7ed);
    (0..n).map(|_| rng.random::<f64>() < fraction).collect()
}

fn assert_matches(packing: &Packing, gaps: &[f64], selected: &[bool]) {
    let z = gap_coordination(packing, gaps, Some(selected)).expect("valid");
    for (&h, &z) in gaps.iter().zip(&z) {
        let want = direct_z(packing, h, selected);
        assert!(
            (z - want).abs() < 1e-12,
            "z({h}) = {z}, the direct count {want}"
        );
    }
}

/// The unperturbed crystal: 12, 18, 42 and 54 neighbours within the first
/// four shells (1, √2, √3, 2 in a), by the direct count too.
#[test]
fn the_direct_count_of_fcc_gives_its_shells() {
    let p = shaken_fcc(3, 0.0, 0);
    let all = vec![true; p.n()];
    let gaps = [1e-9, 0.5, 0.8, 1.0 + 1e-9];
    for (h, want) in gaps.iter().zip([12.0, 18.0, 42.0, 54.0]) {
        assert_eq!(direct_z(&p, *h, &all), want, "h = {h}");
    }
    assert_matches(&p, &gaps, &all);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Random gases, random (non-cubic) cells, random gaps (negative ones
    /// count overlaps) and selections.
    #[test]
    fn z_of_a_random_gas_is_the_direct_count(
        n in 2usize..160,
        lengths in (5.0f64..9.0, 5.0f64..9.0, 5.0f64..9.0),
        gaps in prop::collection::vec(-0.9f64..1.4, 1..5),
        fraction in prop_oneof![Just(1.0), 0.2f64..1.0],
        seed in any::<u64>(),
    ) {
        let lengths = DVec3::new(lengths.0, lengths.1, lengths.2);
        let p = random_gas(n, lengths, seed);
        assert_matches(&p, &gaps, &selection(n, fraction, seed));
    }

    /// Crystals shaken by up to 0.05 a, gaps across the first shell.
    #[test]
    fn z_of_a_shaken_crystal_is_the_direct_count(
        k in 2usize..4,
        shake in 0.0f64..0.05,
        gaps in prop::collection::vec(-0.05f64..0.4, 1..5),
        fraction in prop_oneof![Just(1.0), 0.3f64..1.0],
        seed in any::<u64>(),
    ) {
        // k = 2: half the cell is √2 a, so gaps up to 0.4 a (and the
        // all-pairs path: too few grid cells).
        let p = shaken_fcc(k, shake, seed);
        assert_matches(&p, &gaps, &selection(p.n(), fraction, seed));
    }
}
