//! Criterion benchmark of one MD step on a dense frictional packing of
//! n = 4000 beads (κ = 39000, µ = 0.3, Φ ≈ 0.63), on 1 and 2 threads.

// criterion_group! generates undocumented items.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use isopack_md::{dense_frictional_workload, Md, MdParams};

fn md_step(c: &mut Criterion) {
    let n = 4000;
    let packing = dense_frictional_workload(n, 1).unwrap();
    let mut group = c.benchmark_group("md::step");
    group.throughput(Throughput::Elements(n as u64));
    for threads in [1, 2] {
        let mut params = MdParams::new(packing.material);
        params.threads = threads;
        let mut md = Md::new(packing.clone(), params).unwrap();
        group.bench_function(BenchmarkId::new(format!("n={n}"), threads), |b| {
            b.iter(|| md.step().unwrap())
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = md_step
}
criterion_main!(benches);
