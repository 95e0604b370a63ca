//! Shared helpers: seeded starts and a brute-force minimum distance.

use isopack_core::Cell;
use isopack_ed::{EdState, HardSpheres, Thermal};

/// A seeded FCC start of 4k³ beads at `phi`, kT = 1.
pub fn fcc_start(k: usize, phi: f64, seed: u64) -> HardSpheres {
    HardSpheres::fcc(
        k,
        phi,
        Thermal {
            temperature: 1.0,
            seed,
        },
    )
    .expect("valid FCC start")
}

/// Smallest nearest-image centre distance over all pairs, O(n²).
pub fn min_pair_distance(state: &EdState) -> f64 {
    let cell: Cell = state.cell;
    let s = &state.positions;
    let mut best = f64::INFINITY;
    for i in 0..s.len() {
        for j in i + 1..s.len() {
            best = best.min(cell.separation(s[i], s[j]).length());
        }
    }
    best
}
