//! Criterion benchmarks of the neighbour list: a full build at n = 4000 for
//! Φ = 0.45 and Φ = 0.64 (skin 0.1a), and the validity check.

use criterion::{criterion_main, Criterion};
use isopack_core::{Cell, DVec3};
use isopack_neighbors::VerletList;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const N: usize = 4000;
const SKIN: f64 = 0.1;

/// n uniformly random beads in the cube of solid fraction `phi` (seeded).
fn random_beads(phi: f64, seed: u64) -> (Cell, Vec<DVec3>) {
    let cell = Cell::cubic_for_solid_fraction(N, 1.0, phi).expect("valid cube");
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let s = (0..N)
        .map(|_| DVec3::new(rng.random(), rng.random(), rng.random()))
        .collect();
    (cell, s)
}

fn build(c: &mut Criterion) {
    for phi in [0.45, 0.64] {
        let (cell, s) = random_beads(phi, 7);
        let mut list = VerletList::new(1.0, SKIN).expect("valid parameters");
        list.build(&cell, &s).expect("box large enough");
        for (name, parallel) in [("build", false), ("build_parallel", true)] {
            list.set_parallel(parallel);
            c.bench_function(&format!("neighbors::{name}/n={N}/phi={phi}"), |b| {
                b.iter(|| list.build(&cell, &s).expect("box large enough"))
            });
        }
    }
}

fn validity(c: &mut Criterion) {
    let (cell, s) = random_beads(0.64, 7);
    let mut list = VerletList::new(1.0, SKIN).expect("valid parameters");
    list.build(&cell, &s).expect("box large enough");
    let moved: Vec<DVec3> = s.iter().map(|&si| si + DVec3::splat(1e-4)).collect();
    c.bench_function(&format!("neighbors::is_valid/n={N}/phi=0.64"), |b| {
        b.iter(|| list.is_valid(&cell, std::hint::black_box(&moved)))
    });
}

// In a private module: the macro's generated `pub fn` then needs no doc.
mod group {
    use super::{build, validity};
    criterion::criterion_group!(benches, build, validity);
}
criterion_main!(group::benches);
