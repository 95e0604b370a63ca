//! Seeded Maxwell–Boltzmann velocities with zero total momentum.

use glam::DVec3;
use isopack_core::ParamError;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

/// Thermal start: temperature and the seed of the velocity draw.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Thermal {
    /// kT per bead in m·(length/time)² (bead mass m = 1); the r.m.s. speed is
    /// `√(3kT)`.
    pub temperature: f64,
    /// Seed of the ChaCha8 generator: same seed, same velocities, bit for bit.
    pub seed: u64,
}

/// `n` velocities drawn from the Maxwell–Boltzmann distribution at
/// temperature `kT` (m = 1), shifted to zero total momentum and scaled so the
/// kinetic energy is exactly `(3/2) n kT`.
pub fn maxwell_boltzmann(n: usize, thermal: Thermal) -> Result<Vec<DVec3>, ParamError> {
    let kt = ParamError::positive("temperature", thermal.temperature)?;
    let mut rng = ChaCha8Rng::seed_from_u64(thermal.seed);
    let mut v: Vec<DVec3> = (0..n)
        .map(|_| {
            let mut c = || rng.sample::<f64, _>(StandardNormal);
            DVec3::new(c(), c(), c())
        })
        .collect();
    let mean = v.iter().copied().sum::<DVec3>() / n as f64;
    v.iter_mut().for_each(|x| *x -= mean);
    let sum_sq: f64 = v.iter().map(|x| x.length_squared()).sum();
    if sum_sq > 0.0 {
        let scale = (3.0 * n as f64 * kt / sum_sq).sqrt();
        v.iter_mut().for_each(|x| *x *= scale);
    }
    Ok(v)
}
