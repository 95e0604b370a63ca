//! Bit-compatibility with engine revision 7: a list build on a seeded dense
//! system must list exactly the pairs, images and order it listed before
//! the SIMD tokens (the hash below was computed on main at d191ebf), at
//! every instruction level this CPU has, serial and parallel.

use isopack_core::{Cell, DVec3};
use isopack_neighbors::{NeighborPair, VerletList};
use isopack_simd::{Level, Simd};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// FNV-1a over the pairs' fields, in list order.
pub fn fingerprint(pairs: &[NeighborPair]) -> u64 {
    let mut hash = 0xcbf2_9ce4_8422_2325_u64;
    for p in pairs {
        let image = p.image.map(|k| k as u8);
        let bytes = (p.i.to_le_bytes().into_iter())
            .chain(p.j.to_le_bytes())
            .chain(image);
        for byte in bytes {
            hash = (hash ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3);
        }
    }
    hash
}

/// 3000 random beads at Φ = 0.6 (overlaps allowed), some a period away.
pub fn revision_7_system() -> (Cell, Vec<DVec3>) {
    let n = 3000;
    let cell = Cell::cubic_for_solid_fraction(n, 1.0, 0.6).expect("cell");
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let s = (0..n)
        .map(|k| {
            let p = DVec3::new(rng.random(), rng.random(), rng.random());
            if k % 7 == 0 {
                p + DVec3::new(1.0, -1.0, 0.0)
            } else {
                p
            }
        })
        .collect();
    (cell, s)
}

/// Every level this CPU has; each one it lacks is named as skipped.
fn levels() -> Vec<Simd> {
    Level::missing().for_each(|l| eprintln!("skipped: level {l}, which this CPU lacks"));
    Simd::each_available()
}

#[test]
fn a_list_build_gives_the_bits_of_engine_revision_7_at_every_level() {
    let (cell, s) = revision_7_system();
    for simd in levels() {
        for parallel in [false, true] {
            let mut list = VerletList::new(1.0, 0.1).expect("list");
            list.set_simd(simd);
            list.set_parallel(parallel);
            list.build(&cell, &s).expect("build");
            assert_eq!(list.simd(), simd);
            let hash = fingerprint(list.pairs());
            assert_eq!(hash, 0xc7a8_96b2_d113_6eec, "{simd}, parallel {parallel}");
        }
    }
}
