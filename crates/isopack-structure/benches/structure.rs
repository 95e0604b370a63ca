//! Structure metrics on an FCC packing of 4000 beads (the paper's size).

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion};
use isopack_core::{fcc, Beads, ContactRecord, Friction, Material, Packing};
use isopack_structure::{
    bond_order, gap_coordination, pair_correlation, BondOrderParams, NetworkMetrics, RadialBins,
};

/// FCC at contact with its 24000 nearest-neighbour contacts, brute force.
fn fcc_packing(k: usize) -> Packing {
    let phi_touch = std::f64::consts::PI / (3.0 * 2f64.sqrt());
    let (cell, s) = fcc(k, 1.0, phi_touch * (1.0 + 1e-9)).expect("valid FCC");
    let n = s.len();
    let mut contacts = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            let branch = cell.separation(s[i], s[j]);
            if branch.length() < 1.0 + 1e-6 {
                contacts.push(ContactRecord {
                    i: i as u32,
                    j: j as u32,
                    branch,
                    normal_force: 1.0,
                    tangential: Default::default(),
                });
            }
        }
    }
    let material = Material::from_kappa(39000.0, 0.3, Friction::None, 0.98).expect("valid");
    Packing {
        cell,
        beads: Beads::at_rest(s),
        contacts,
        material,
    }
}

fn bench(c: &mut Criterion) {
    let packing = fcc_packing(10);
    c.bench_function("structure::network_metrics/n=4000", |b| {
        b.iter(|| NetworkMetrics::of_packing(&packing).expect("valid packing"))
    });
    let bins = RadialBins::paper(200).expect("valid bins");
    c.bench_function("structure::pair_correlation/n=4000", |b| {
        b.iter(|| pair_correlation(&packing, bins, None).expect("valid packing"))
    });
    let gaps: Vec<f64> = (0..60)
        .map(|k| 1e-6 * 10f64.powf(k as f64 / 10.0))
        .collect();
    c.bench_function("structure::gap_coordination/n=4000", |b| {
        b.iter(|| gap_coordination(&packing, &gaps, None).expect("valid packing"))
    });
    c.bench_function("structure::bond_order/n=4000", |b| {
        b.iter(|| bond_order(&packing, BondOrderParams::paper(1.4)).expect("valid packing"))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
