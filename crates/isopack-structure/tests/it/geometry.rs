//! g(r) and z(h) against crystal shells and the ideal gas.

use isopack_core::{fcc, Cell, DVec3, Friction, Packing};
use isopack_structure::{gap_coordination, pair_correlation, RadialBins, StructureError};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::common::{fcc_at_contact, free_beads, random_gas};

/// FCC neighbour shells at contact: (r/a, number of neighbours).
const FCC_SHELLS: [(f64, f64); 4] = [
    (1.0, 12.0),
    (std::f64::consts::SQRT_2, 6.0),
    (1.732_050_807_568_877_2, 24.0),
    (2.0, 12.0),
];

/// Neighbours per bead in `[r0, r1)` recovered from g: ρ' Σ_k g_k V_k with
/// ρ' = (n − 1)/Ω, the inverse of g's normalisation.
fn neighbours_from_g(p: &Packing, r0: f64, r1: f64) -> f64 {
    let bins = RadialBins::new(r0, r1, 10).expect("valid");
    let g = pair_correlation(p, bins, None).expect("valid");
    let width = (r1 - r0) / 10.0;
    let density = (p.n() - 1) as f64 / p.cell.volume();
    g.r.iter()
        .zip(&g.g)
        .map(|(&r, &gk)| {
            let (a, b) = (r - 0.5 * width, r + 0.5 * width);
            gk * density * 4.0 / 3.0 * std::f64::consts::PI * (b.powi(3) - a.powi(3))
        })
        .sum()
}

#[test]
fn fcc_shells_integrate_to_their_coordination() {
    let p = fcc_at_contact(3, Friction::None);
    for (r, count) in FCC_SHELLS {
        let found = neighbours_from_g(&p, r - 0.01, r + 0.01);
        assert!(
            (found - count).abs() < 1e-9,
            "shell r = {r}: {found} neighbours"
        );
    }
    assert!(
        neighbours_from_g(&p, 1.02, 1.40).abs() < 1e-12,
        "no pair between shells"
    );
}

#[test]
fn fcc_gap_coordination_steps_at_shells() {
    let p = fcc_at_contact(3, Friction::None);
    // Neighbours sit at r = a up to rounding: probe just above h = 0.
    let gaps = [1e-9, 0.2, 0.5, 0.8, 0.99];
    let z = gap_coordination(&p, &gaps, None).expect("valid");
    assert_eq!(z, [12.0, 12.0, 18.0, 42.0, 42.0]);
}

fn ideal_gas(n: usize, l: f64, seed: u64) -> Packing {
    random_gas(n, DVec3::splat(l), seed)
}

/// Uncorrelated points: g = 1 within Poisson noise in every bin, and the
/// grid search finds the same pairs as the all-pairs fallback.
#[test]
fn ideal_gas_has_flat_g() {
    let p = ideal_gas(3000, 12.0, 7);
    let bins = RadialBins::new(0.5, 2.5, 8).expect("valid");
    let g = pair_correlation(&p, bins, None).expect("valid");
    let pair_density = 0.5 * 3000.0 * 2999.0 / p.cell.volume();
    for (&r, &gk) in g.r.iter().zip(&g.g) {
        let (a, b) = (r - 0.125, r + 0.125);
        let ideal = pair_density * 4.0 / 3.0 * std::f64::consts::PI * (b.powi(3) - a.powi(3));
        let sigma = ideal.sqrt() / ideal;
        assert!((gk - 1.0).abs() < 5.0 * sigma, "g({r}) = {gk}, σ = {sigma}");
    }
    // z(h) of the ideal gas: ρ' (4π/3)(a + h)³.
    let z = gap_coordination(&p, &[1.0], None).expect("valid")[0];
    let expected = 2999.0 / p.cell.volume() * 4.0 / 3.0 * std::f64::consts::PI * 8.0;
    assert!(
        (z - expected).abs() < 5.0 * (expected / 3000.0).sqrt() * 2.0,
        "{z} vs {expected}"
    );
}

/// A cell too small for the grid (fewer than 3 grid cells) uses all pairs:
/// same answer as the grid on a cell large enough.
#[test]
fn small_cells_fall_back_to_all_pairs() {
    let (cell, s) = fcc(2, 1.0, crate::common::PHI_FCC).expect("valid");
    let p = free_beads(cell, s);
    // L = 2√2 a: grid of 2 cells at reach 1.2 → all-pairs fallback.
    assert_eq!(gap_coordination(&p, &[0.2], None).expect("valid"), [12.0]);
}

#[test]
fn selection_restricts_and_normalises_by_selected_beads() {
    let p = fcc_at_contact(3, Friction::None);
    let mut keep = vec![true; p.n()];
    keep[0] = false;
    let z = gap_coordination(&p, &[0.1], Some(&keep)).expect("valid")[0];
    let expected = (12.0 * 108.0 - 24.0) / 107.0;
    assert!((z - expected).abs() < 1e-12, "{z} vs {expected}");
    assert_eq!(
        gap_coordination(&p, &[0.1], Some(&keep[1..])),
        Err(StructureError::SelectionLength { len: 107, n: 108 })
    );
}

#[test]
fn distances_beyond_half_cell_are_refused() {
    let p = fcc_at_contact(2, Friction::None);
    let err = pair_correlation(&p, RadialBins::paper(10).expect("valid"), None);
    assert!(
        matches!(err, Err(StructureError::BeyondHalfCell { .. })),
        "{err:?}"
    );
    assert!(RadialBins::new(2.0, 1.0, 10).is_err());
    assert!(RadialBins::new(1.0, 2.0, 0).is_err());
}

/// The grid search finds exactly the pairs a brute-force loop finds, for
/// random gases in random (non-cubic) cells.
#[test]
fn grid_search_matches_brute_force() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for trial in 0..20 {
        let lengths = DVec3::new(
            rng.random_range(5.0..9.0),
            rng.random_range(5.0..9.0),
            rng.random_range(5.0..9.0),
        );
        let n = rng.random_range(50..400);
        let s: Vec<DVec3> = (0..n)
            .map(|_| DVec3::new(rng.random(), rng.random(), rng.random()))
            .collect();
        let cell = Cell::new(lengths).expect("valid");
        let h = rng.random_range(0.0..1.4);
        let brute = (0..n)
            .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
            .filter(|&(i, j)| cell.separation(s[i], s[j]).length() <= 1.0 + h)
            .count();
        let p = free_beads(cell, s);
        let z = gap_coordination(&p, &[h], None).expect("valid")[0];
        assert_eq!(z, 2.0 * brute as f64 / n as f64, "trial {trial}");
    }
}

/// A reach far below the spacing must not allocate a cell per 0.01 a.
#[test]
fn tiny_reach_in_a_large_cell_is_cheap() {
    let p = ideal_gas(100, 1000.0, 3);
    let z = gap_coordination(&p, &[-0.99], None).expect("valid");
    assert_eq!(z, [0.0]);
}
