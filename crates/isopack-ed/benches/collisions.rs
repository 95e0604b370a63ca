//! Criterion benchmark of the constant-volume event loop: `ed::collisions`
//! for n = 4000 melted from FCC at Φ = 0.45, and from FCC at Φ = 0.60, timed
//! per 10⁴ collisions.
// `criterion_group!` generates an undocumented public function.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use isopack_ed::{HardSpheres, MeltParams, Thermal};

fn collisions(c: &mut Criterion) {
    let mut group = c.benchmark_group("ed::collisions");
    let batch = 10_000u64;
    group.throughput(Throughput::Elements(batch));
    for phi in [0.45, 0.60] {
        let thermal = Thermal {
            temperature: 1.0,
            seed: 7,
        };
        let mut hs = HardSpheres::fcc(10, phi, thermal).expect("valid FCC start");
        if phi < 0.5 {
            hs.melt(&MeltParams::default()).expect("melts at Φ = 0.45");
        } else {
            hs.run_collisions_per_bead(20.0).expect("runs");
        }
        let per_bead = 2.0 * batch as f64 / hs.len() as f64;
        group.bench_function(format!("phi={phi}/n=4000"), |b| {
            b.iter(|| hs.run_collisions_per_bead(per_bead).expect("runs"))
        });
    }
    group.finish();
}

criterion_group!(benches, collisions);
criterion_main!(benches);
