//! Cost of one `HertzMindlin::update` for frictional contacts (µ = 0.3,
//! ζ = 0.98): a seeded batch mixing sticking, sliding, loading and
//! unloading contacts with small rotations of the normal, as in an MD step.

use criterion::{black_box, criterion_main, Criterion, Throughput};
use glam::{DQuat, DVec3};
use isopack_contact::{ContactHistory, ContactKinematics, HertzMindlin};
use isopack_core::{Friction, Material};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const BATCH: usize = 1024;

fn unit(rng: &mut ChaCha8Rng) -> DVec3 {
    loop {
        let v = DVec3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        if v.length() > 0.1 {
            return v.normalize();
        }
    }
}

/// Contacts at κ = 39000 (paper's state A/C level): h ~ 1/κ, tangential
/// forces up to the cone, slips of either size so about half slide.
fn batch(law: &HertzMindlin, seed: u64) -> Vec<(ContactKinematics, ContactHistory)> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..BATCH)
        .map(|_| {
            let n_old = unit(&mut rng);
            let h_old = rng.random_range(0.2..2.0) / 39000.0;
            let t_dir = unit(&mut rng);
            let t = (t_dir - t_dir.dot(n_old) * n_old).normalize()
                * rng.random_range(0.0..0.3 * law.normal_force(h_old));
            let n_new = DQuat::from_axis_angle(unit(&mut rng), 1e-4) * n_old;
            let slip_scale = if rng.random_bool(0.5) { 1e-3 } else { 1e-1 };
            let kinematics = ContactKinematics {
                normal: n_new,
                overlap: h_old * rng.random_range(0.9..1.1),
                overlap_rate: rng.random_range(-1e-3..1e-3),
                slip: unit(&mut rng) * (slip_scale * h_old),
                pivot_angle: rng.random_range(-1e-4..1e-4),
            };
            let history = ContactHistory {
                tangential: t,
                normal: n_old,
                overlap: h_old,
            };
            (kinematics, history)
        })
        .collect()
}

fn bench_update(c: &mut Criterion) {
    let mut group = c.benchmark_group("contact::update");
    group.throughput(Throughput::Elements(BATCH as u64));
    for (name, friction) in [
        ("coulomb", Friction::Coulomb(0.3)),
        ("frictionless", Friction::None),
    ] {
        let material = Material::from_kappa(39000.0, 0.3, friction, 0.98).expect("valid");
        let law = HertzMindlin::new(&material);
        let contacts = batch(&law, 42);
        group.bench_function(format!("{name}/n={BATCH}"), |b| {
            b.iter(|| {
                let mut sum = DVec3::ZERO;
                for (k, h0) in &contacts {
                    let mut history = *h0;
                    let f = law.update(black_box(k), &mut history);
                    sum += f.normal * k.normal + f.tangential;
                }
                black_box(sum)
            })
        });
    }
    group.finish();
}

// `criterion_group!` expands to an undocumented `pub fn`.
#[allow(missing_docs)]
mod group {
    criterion::criterion_group!(benches, super::bench_update);
}
criterion_main!(group::benches);
