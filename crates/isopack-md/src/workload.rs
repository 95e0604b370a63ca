//! Reproducible packings for tests and benchmarks (the `workloads`
//! feature): random loose starts, compressed dense packings, the benchmark
//! workload. Not part of the production API.

use glam::DVec3;
use isopack_core::{Beads, Cell, Friction, Material, Packing};
use isopack_neighbors::in_spatial_order;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::{Equilibrium, Md, MdError, MdParams};

/// `n` beads at rest, placed by random sequential addition (no overlap) in
/// a cube at solid fraction `phi`, seeded by `seed` (ChaCha8). `phi` must be
/// loose (≲ 0.35) for the placement to finish quickly; not a gas state of
/// the paper (that comes from event-driven melting of a crystal).
pub fn random_loose_packing(
    n: usize,
    phi: f64,
    seed: u64,
    material: Material,
) -> Result<Packing, MdError> {
    let cell = Cell::cubic_for_solid_fraction(n, 1.0, phi)?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut s: Vec<DVec3> = Vec::with_capacity(n);
    while s.len() < n {
        let candidate = DVec3::new(rng.random(), rng.random(), rng.random());
        if s.iter()
            .all(|other| cell.separation(*other, candidate).length_squared() > 1.0)
        {
            s.push(candidate);
        }
    }
    Ok(in_spatial_order(Packing {
        cell,
        diameter: 1.0,
        beads: Beads::at_rest(s),
        contacts: Vec::new(),
        material,
    }))
}

/// A dense packing: [`random_loose_packing`] at Φ = 0.3, compressed with the
/// default parameters for `material` (isotropic P = 1, M = n m, no cap) for
/// `time` τ. Φ passes 0.6 after about 10 τ at n = 4000; the result is
/// dense and moving, not equilibrated.
pub fn compressed_random_packing(
    n: usize,
    seed: u64,
    material: Material,
    time: f64,
) -> Result<Packing, MdError> {
    let gas = random_loose_packing(n, 0.3, seed, material)?;
    let mut md = Md::new(gas, MdParams::new(material))?;
    let criteria = Equilibrium {
        check_interval: time,
        ..Equilibrium::paper()
    };
    md.run(&criteria, time, &mut |_| {})?;
    Ok(md.packing())
}

/// The benchmark workload (`cargo xtask bench md` and the criterion bench):
/// glass at κ = 39000 (ν = 0.3, ζ = 0.98), `n` beads compressed without
/// friction from Φ = 0.3 for 20 τ (Φ ≈ 0.63, 5–6 contacts per bead; with
/// µ = 0.3 from the start it would jam near Φ ≈ 0.59 with 4), returned with
/// the material switched to µ = 0.3 so the runs that follow are frictional.
pub fn dense_frictional_workload(n: usize, seed: u64) -> Result<Packing, MdError> {
    let frictional = Material::from_kappa(39000.0, 0.3, Friction::Coulomb(0.3), 0.98)?;
    let mut packing =
        compressed_random_packing(n, seed, frictional.with_friction(Friction::None), 20.0)?;
    packing.material = frictional;
    Ok(packing)
}
