//! Shared helpers: seeded random boxes and beads, and the brute-force
//! reference list.

use isopack_core::{Cell, DVec3};
use isopack_neighbors::NeighborPair;
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Volume of a bead of diameter 1.
pub const BEAD_VOLUME: f64 = std::f64::consts::PI / 6.0;

/// Every pair closer than `range` by the minimum-image convention of
/// `Cell::separation`, i < j, in (i, j) order, with its nearest image.
pub fn brute_force(cell: &Cell, s: &[DVec3], range: f64) -> Vec<NeighborPair> {
    let mut pairs = Vec::new();
    for i in 0..s.len() {
        for j in i + 1..s.len() {
            if cell.separation(s[i], s[j]).length_squared() < range * range {
                let image = (-(s[j] - s[i]).round()).to_array().map(|x| x as i8);
                pairs.push(NeighborPair {
                    i: i as u32,
                    j: j as u32,
                    image,
                });
            }
        }
    }
    pairs
}

/// The pairs of a list sorted by `(i, j)`: the list keeps its rows in
/// search order, the reference is sorted.
pub fn sorted(pairs: &[NeighborPair]) -> Vec<NeighborPair> {
    let mut pairs = pairs.to_vec();
    pairs.sort_unstable_by_key(|p| (p.i, p.j));
    pairs
}

/// A random test system: box, fractional positions, cutoff and skin.
#[derive(Debug, Clone)]
pub struct System {
    /// The periodic box.
    pub cell: Cell,
    /// Fractional positions in [0,1)³.
    pub s: Vec<DVec3>,
    /// Interaction range.
    pub cutoff: f64,
    /// Verlet skin.
    pub skin: f64,
}

/// Random systems: solid fraction 0.05–0.74, 2–400 beads, cutoff 0.5–1.5,
/// skin 0.01–0.6, two short box edges within a few diameters of the smallest
/// admissible 2·(cutoff + skin) and the third set by Φ (so very elongated
/// boxes occur), axes permuted. A fifth of the coordinates are snapped onto
/// cell faces or the box face s = 0.
pub fn systems() -> impl Strategy<Value = System> {
    (
        0.05f64..0.74,
        2usize..400,
        0.5f64..1.5,
        0.01f64..0.6,
        [0.0001f64..4.0, 0.0001f64..4.0],
        0usize..3,
        any::<u64>(),
    )
        .prop_map(|(phi, n, cutoff, skin, extra, long_axis, seed)| {
            let min_length = 2.0 * (cutoff + skin);
            let short = extra.map(|e| min_length + e);
            let long =
                (n as f64 * BEAD_VOLUME / (phi * short[0] * short[1])).max(min_length * 1.0001);
            let mut lengths = [short[0], short[1], short[1]];
            lengths[long_axis] = long;
            lengths[(long_axis + 1) % 3] = short[0];
            let cell = Cell::new(DVec3::from_array(lengths)).expect("positive lengths");
            let s = random_positions(&cell, n, cutoff + skin, seed);
            System {
                cell,
                s,
                cutoff,
                skin,
            }
        })
}

/// `n` seeded uniform positions; each coordinate has a 1-in-5 chance of being
/// snapped onto a face of the cells the list will use (width ≥ `range`) or
/// onto 0.
pub fn random_positions(cell: &Cell, n: usize, range: f64, seed: u64) -> Vec<DVec3> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let cells = (cell.lengths() / range).floor().to_array();
    (0..n)
        .map(|_| {
            DVec3::from_array(std::array::from_fn(|axis| {
                if rng.random_bool(0.2) {
                    let m = cells[axis].max(1.0);
                    f64::from(rng.random_range(0..m as u32)) / m
                } else {
                    rng.random::<f64>()
                }
            }))
        })
        .collect()
}
