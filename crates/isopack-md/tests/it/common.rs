//! Shared builders for the integration tests: random starts, compressed
//! packings, and brute-force references.

use std::sync::OnceLock;

use isopack_core::{Beads, Cell, DVec3, Friction, Material, Packing};
use isopack_md::{compressed_random_packing, random_loose_packing};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Glass at 10 kPa: κ = 39000, ν = 0.3.
pub fn glass(friction: Friction, zeta: f64) -> Material {
    Material::from_kappa(39000.0, 0.3, friction, zeta).unwrap()
}

/// Two free beads in a fixed 5 a cube, 0.02 a apart, approaching head-on
/// along x at relative speed `v`.
pub fn head_on(material: Material, v: f64) -> Packing {
    let cell = Cell::cubic(5.0).unwrap();
    let s = vec![
        DVec3::new(0.3, 0.5, 0.5),
        DVec3::new(0.3 + 1.02 / 5.0, 0.5, 0.5),
    ];
    let mut beads = Beads::at_rest(s);
    beads.vel[0] = DVec3::new(0.5 * v, 0.0, 0.0);
    beads.vel[1] = DVec3::new(-0.5 * v, 0.0, 0.0);
    Packing {
        cell,
        beads,
        contacts: Vec::new(),
        material,
    }
}

/// `n` non-overlapping beads at rest at solid fraction `phi`.
pub fn random_gas(n: usize, phi: f64, seed: u64, material: Material) -> Packing {
    random_loose_packing(n, phi, seed, material).unwrap()
}

/// Random velocities (uniform in [-v, v]³, zero total momentum) and spins.
pub fn stir(packing: &mut Packing, v: f64, spin: f64, seed: u64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut uniform = |a: f64| {
        DVec3::new(
            rng.random_range(-a..a),
            rng.random_range(-a..a),
            rng.random_range(-a..a),
        )
    };
    let n = packing.n() as f64;
    for b in 0..packing.n() {
        packing.beads.vel[b] = uniform(v);
        packing.beads.omega[b] = if spin > 0.0 {
            uniform(spin)
        } else {
            DVec3::ZERO
        };
    }
    let mean = packing.beads.vel.iter().copied().sum::<DVec3>() / n;
    packing.beads.vel.iter_mut().for_each(|u| *u -= mean);
}

/// A dense random packing of `n` beads: a dilute gas compressed under P = 1
/// (κ = 39000, ζ = 0.98) for `time` τ, not necessarily equilibrated.
pub fn compressed(n: usize, seed: u64, friction: Friction, time: f64) -> Packing {
    compressed_random_packing(n, seed, glass(friction, 0.98), time).unwrap()
}

/// A frictional dense packing of 128 beads, built once per test binary.
pub fn dense_frictional() -> &'static Packing {
    static PACKING: OnceLock<Packing> = OnceLock::new();
    PACKING.get_or_init(|| compressed(128, 7, Friction::Coulomb(0.3), 20.0))
}

/// A frictionless dense packing of 128 beads, built once per test binary.
pub fn dense_frictionless() -> &'static Packing {
    static PACKING: OnceLock<Packing> = OnceLock::new();
    PACKING.get_or_init(|| compressed(128, 11, Friction::None, 20.0))
}

/// Every pair (i < j) closer than `reach`, by brute force over all pairs and
/// their nearest image: (i, j, r_ij).
pub fn brute_force_pairs(packing: &Packing, reach: f64) -> Vec<(usize, usize, DVec3)> {
    let s = &packing.beads.s;
    let mut pairs = Vec::new();
    for i in 0..s.len() {
        for j in i + 1..s.len() {
            let r = packing.cell.separation(s[i], s[j]);
            if r.length() < reach {
                pairs.push((i, j, r));
            }
        }
    }
    pairs
}
