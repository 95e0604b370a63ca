//! The per-bead passes of a step (kicks, drift, wrap) on one thread or cut
//! into fixed chunks on the engine's rayon pool.
//!
//! Chunk boundaries depend only on the number of beads and of threads, and
//! the kinetic sums of the chunks are added in chunk order, so a run on
//! `t` threads repeats its own bits; one thread is one chunk, the serial
//! code itself (its bits are those of the engine before the passes were
//! cut). Chunks are whole groups of the kick ([`GROUP`] beads), so each
//! chunk's kick vectorises as the serial one does.

use glam::DVec3;
use isopack_core::Cell;
use isopack_simd::Simd;
use rayon::prelude::*;

use super::kick::{kick_spins, kick_velocities, Kicks, VelocityKick, Within, GROUP};

/// How the per-bead passes run.
#[derive(Debug, Clone)]
pub(super) struct Passes {
    /// Beads per chunk; `None` on the calling thread.
    chunk: Option<usize>,
    /// Each chunk's kinetic sum and speed checks, in chunk order.
    partial: Vec<(DVec3, Within)>,
}

impl Passes {
    /// Passes over `n` beads on `threads` threads (the caller runs them on
    /// its pool when `threads` > 1).
    pub fn new(n: usize, threads: usize) -> Self {
        if threads <= 1 {
            return Passes {
                chunk: None,
                partial: Vec::new(),
            };
        }
        let chunk = n.div_ceil(threads).next_multiple_of(GROUP);
        Passes {
            chunk: Some(chunk),
            partial: vec![(DVec3::ZERO, Within::ALL); n.div_ceil(chunk)],
        }
    }

    /// [`kick_velocities`] over all beads: Σ (L ṡ)² per axis after the
    /// first half-kick, and whether every bead stayed within the limit.
    pub fn kick_velocities(
        &mut self,
        simd: Simd,
        kick: &VelocityKick,
        sdot: &mut [DVec3],
        mobility: &[f64],
        force: &[DVec3],
    ) -> (DVec3, Within) {
        let Some(len) = self.chunk else {
            return kick_velocities(simd, kick, sdot, mobility, force);
        };
        (self.partial.par_iter_mut())
            .zip(sdot.par_chunks_mut(len))
            .zip(mobility.par_chunks(len).zip(force.par_chunks(len)))
            .for_each(|((partial, v), (m, f))| *partial = kick_velocities(simd, kick, v, m, f));
        let (first, rest) = self.partial.split_first().expect("at least one chunk");
        rest.iter().fold(*first, |(kinetic, within), (k, w)| {
            (kinetic + *k, within.and(*w))
        })
    }

    /// [`kick_spins`] over all beads: whether every spin is finite.
    pub fn kick_spins(
        &self,
        simd: Simd,
        hi: f64,
        kicks: Kicks,
        omega: &mut [DVec3],
        mobility: &[f64],
        torque: &[DVec3],
    ) -> bool {
        let Some(len) = self.chunk else {
            return kick_spins(simd, hi, kicks, omega, mobility, torque);
        };
        // Every chunk is kicked (no early exit), as on one thread.
        (omega.par_chunks_mut(len))
            .zip(mobility.par_chunks(len).zip(torque.par_chunks(len)))
            .map(|(w, (m, t))| kick_spins(simd, hi, kicks, w, m, t))
            .reduce(|| true, |a, b| a & b)
    }

    /// `s += dt ṡ` for every bead.
    pub fn drift(&self, dt: f64, s: &mut [DVec3], sdot: &[DVec3]) {
        let drift = |s: &mut [DVec3], sdot: &[DVec3]| {
            for (s, v) in s.iter_mut().zip(sdot) {
                *s += dt * *v;
            }
        };
        match self.chunk {
            None => drift(s, sdot),
            Some(len) => (s.par_chunks_mut(len))
                .zip(sdot.par_chunks(len))
                .for_each(|(s, v)| drift(s, v)),
        }
    }

    /// Wraps every position into the cell.
    pub fn wrap(&self, s: &mut [DVec3]) {
        let wrap = |s: &mut [DVec3]| s.iter_mut().for_each(|s| *s = Cell::wrap(*s));
        match self.chunk {
            None => wrap(s),
            Some(len) => s.par_chunks_mut(len).for_each(wrap),
        }
    }

    /// Heap memory held, in bytes.
    pub fn heap_bytes(&self) -> usize {
        self.partial.capacity() * size_of::<(DVec3, Within)>()
    }
}
