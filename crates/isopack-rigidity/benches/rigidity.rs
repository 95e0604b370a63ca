//! Criterion benchmarks of the rigidity crate on the synthetic diluted-FCC
//! backbone (n = 4000 beads, z ≈ 4.6, frictional): assembling K(1), and the
//! full check (assembly, reused symbolic factorisation, numeric Cholesky).

use criterion::{criterion_main, Criterion};
use isopack_contact::HertzMindlin;
use isopack_core::{Friction, Material};
use isopack_rigidity::{
    constitutive_stiffness, diluted_fcc, ContactModel, DilutedFcc, Network, RigidityChecker,
    Selection,
};

fn backbone() -> Network {
    let material = Material::from_kappa(181000.0, 0.3, Friction::Coulomb(0.3), 0.98).unwrap();
    let spec = DilutedFcc {
        k: 10,
        target_z: 4.6,
        min_contacts: 4,
        jitter: 1e-3,
        seed: 1,
    };
    let packing = diluted_fcc(&spec, material).unwrap();
    let law = HertzMindlin::new(&material);
    Network::new(
        &packing,
        &law,
        &Selection::whole(packing.n(), ContactModel::Frictional),
    )
    .unwrap()
}

fn rigidity(c: &mut Criterion) {
    let net = backbone();
    c.bench_function("rigidity::assemble_k1/n=4000", |b| {
        b.iter(|| constitutive_stiffness(&net))
    });
    let mut checker = RigidityChecker::default();
    checker.check(&net).unwrap();
    c.bench_function("rigidity::check_reused_symbolic/n=4000", |b| {
        b.iter(|| checker.check(&net).unwrap())
    });
}

// `criterion_group!` expands to an undocumented `pub fn`.
#[allow(missing_docs)]
mod group {
    criterion::criterion_group! {
        name = benches;
        config = criterion::Criterion::default().sample_size(10);
        targets = super::rigidity
    }
}
criterion_main!(group::benches);
