//! The contact loop: one pass over the Verlet pairs evaluates every contact
//! with [`HertzMindlin::update`] and accumulates bead forces, torques and the
//! contact virial of eqs. 7–8.

use glam::DVec3;
use isopack_contact::{
    lane, set_lane, ContactHistory, ForceLanes, HertzMindlin, HistoryLanes, KinematicsLanes, LANES,
};
use rayon::prelude::*;

use crate::contacts::{ContactStore, NO_CONTACT};
use isopack_neighbors::NeighborPair;

/// Read-only bead and cell state seen by the contact loop.
pub(crate) struct BeadView<'a> {
    /// Cell lengths L, in a.
    pub lengths: DVec3,
    /// Strain rates L̇_α/L_α, in 1/τ.
    pub strain_rate: DVec3,
    /// Fractional positions (as passed to the last list build, drifted since).
    pub s: &'a [DVec3],
    /// Fractional velocities ṡ.
    pub sdot: &'a [DVec3],
    /// Angular velocities ω.
    pub omega: &'a [DVec3],
    /// Time over which the relative motion accrues (the step; 0 when forces
    /// are only evaluated, not advanced).
    pub dt: f64,
}

/// Forces and torques accumulated by one chunk of pairs.
#[derive(Debug, Clone, Default)]
pub(crate) struct Accumulator {
    pub force: Vec<DVec3>,
    pub torque: Vec<DVec3>,
    /// Diagonal of Σ F_ij ⊗ r_ij (total contact forces), in a³P.
    pub virial: DVec3,
    /// Deepest contact seen: (i, j, h).
    pub deepest: (u32, u32, f64),
    /// Indices in the chunk of the touching pairs, ascending: those of this
    /// evaluation, then those of the previous one (to forget separations).
    touching: TouchList,
    was_touching: TouchList,
    /// The list was rebuilt since the last evaluation: `was_touching` must
    /// be read off the restored histories.
    relisted: bool,
}

impl Accumulator {
    /// Sizes the buffers for a new list of `pairs` pairs (called at each
    /// list build), so that evaluations do not allocate.
    pub fn relisted(&mut self, pairs: usize) {
        self.touching.relisted(pairs);
        self.was_touching.relisted(pairs);
        self.relisted = true;
    }

    /// Heap memory held, in bytes.
    pub fn heap_bytes(&self) -> usize {
        (self.force.capacity() + self.torque.capacity()) * size_of::<DVec3>()
            + (self.touching.slots.capacity() + self.was_touching.slots.capacity())
                * size_of::<u32>()
    }

    fn reset(&mut self, n: usize) {
        self.force.clear();
        self.force.resize(n, DVec3::ZERO);
        self.torque.clear();
        self.torque.resize(n, DVec3::ZERO);
        self.virial = DVec3::ZERO;
        self.deepest = (0, 0, 0.0);
    }
}

/// The pairs of one chunk and their contact data.
struct PairChunk<'a> {
    pairs: &'a [NeighborPair],
    history: &'a mut [ContactHistory],
    elastic_normal: &'a mut [f64],
    total_normal: &'a mut [f64],
}

/// Evaluates all contacts into `acc` (one per chunk, at least one), splitting
/// the pairs into `acc.len()` contiguous chunks run on the current rayon
/// pool.
/// Chunk outputs are kept apart so the result does not depend on scheduling.
pub(crate) fn evaluate_contacts(
    law: &HertzMindlin,
    view: &BeadView<'_>,
    pairs: &[NeighborPair],
    store: &mut ContactStore,
    acc: &mut [Accumulator],
) {
    let n = view.s.len();
    let chunk_len = pairs.len().div_ceil(acc.len()).max(1);
    let frictional = law.friction().is_frictional();
    acc.iter_mut().for_each(|a| a.reset(n));
    let run = |chunk: PairChunk<'_>, acc: &mut Accumulator| {
        if frictional {
            accumulate::<true>(law, view, chunk, acc);
        } else {
            accumulate::<false>(law, view, chunk, acc);
        }
    };
    if acc.len() == 1 {
        let chunk = PairChunk {
            pairs,
            history: &mut store.history,
            elastic_normal: &mut store.elastic_normal,
            total_normal: &mut store.total_normal,
        };
        run(chunk, &mut acc[0]);
    } else {
        (
            pairs.par_chunks(chunk_len),
            store.history.par_chunks_mut(chunk_len),
            store.elastic_normal.par_chunks_mut(chunk_len),
            store.total_normal.par_chunks_mut(chunk_len),
            acc.par_iter_mut(),
        )
            .into_par_iter()
            .for_each(|(pairs, history, elastic_normal, total_normal, acc)| {
                let chunk = PairChunk {
                    pairs,
                    history,
                    elastic_normal,
                    total_normal,
                };
                run(chunk, acc);
            });
    }
}

/// The loop over one chunk: the geometry of every listed pair gives the
/// touching ones; their histories are forgotten when they separate; then
/// the touching pairs go through the contact law [`LANES`] at a time, as
/// structures of arrays the compiler vectorises (AVX-512 where the processor
/// has it, chosen at run time; the same bits either way, see
/// `isopack_contact::update_lanes`). `FRICTION = false` skips slip, spin
/// and torques (µ = 0).
#[allow(
    unsafe_code,
    reason = "calling the AVX-512 build needs the run-time check"
)]
fn accumulate<const FRICTION: bool>(
    law: &HertzMindlin,
    view: &BeadView<'_>,
    chunk: PairChunk<'_>,
    acc: &mut Accumulator,
) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx512f") {
        // SAFETY: the processor has AVX-512F, checked just above.
        unsafe { accumulate_avx512::<FRICTION>(law, view, chunk, acc) };
        return;
    }
    accumulate_portable::<FRICTION>(law, view, chunk, acc);
}

/// [`accumulate_portable`] compiled for AVX-512F: everything it calls is
/// `#[inline(always)]`, so all of it is. (A generic dispatcher taking the
/// loop as a closure or a trait object was tried: the compiler then left the
/// lane loops scalar, and the step took twice as long.)
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn accumulate_avx512<const FRICTION: bool>(
    law: &HertzMindlin,
    view: &BeadView<'_>,
    chunk: PairChunk<'_>,
    acc: &mut Accumulator,
) {
    accumulate_portable::<FRICTION>(law, view, chunk, acc);
}

#[inline(always)]
fn accumulate_portable<const FRICTION: bool>(
    law: &HertzMindlin,
    view: &BeadView<'_>,
    chunk: PairChunk<'_>,
    acc: &mut Accumulator,
) {
    let mut chunk = chunk;
    if std::mem::take(&mut acc.relisted) {
        acc.was_touching.read_off(chunk.history);
    }
    acc.touching.find(view, chunk.pairs);
    for_each_separated(acc.was_touching.as_slice(), acc.touching.as_slice(), |k| {
        chunk.history[k] = NO_CONTACT;
        chunk.elastic_normal[k] = 0.0;
        chunk.total_normal[k] = 0.0;
    });
    let mut batch = Batch::default();
    let touching = std::mem::take(&mut acc.touching);
    for ks in touching.as_slice().chunks(LANES) {
        batch.gather::<FRICTION>(view, chunk.pairs, chunk.history, ks);
        batch.evaluate::<FRICTION>(law, view);
        batch.scatter::<FRICTION>(ks, &mut chunk, acc);
    }
    // The lists trade places: this evaluation's is the next one's `was`.
    acc.touching = std::mem::replace(&mut acc.was_touching, touching);
}

/// Separation vector r_ij = L (s_j − s_i + image), in a.
#[inline(always)]
fn separation(view: &BeadView<'_>, p: &NeighborPair) -> DVec3 {
    view.lengths * (view.s[p.j as usize] - view.s[p.i as usize] + p.image_shift())
}

/// Indices in a chunk of the touching pairs, ascending. The slots are sized
/// at each list build so that the geometry pass can write without checks of
/// its own and without allocating.
#[derive(Debug, Clone, Default)]
struct TouchList {
    slots: Vec<u32>,
    len: usize,
}

impl TouchList {
    fn relisted(&mut self, pairs: usize) {
        self.slots.clear();
        self.slots.resize(pairs + 1, 0);
        self.len = 0;
    }

    fn as_slice(&self) -> &[u32] {
        &self.slots[..self.len]
    }

    /// Geometry pass: the touching pairs (|r_ij| < a), by a branch-free
    /// compaction (whether a listed pair touches is a coin toss the branch
    /// predictor loses). A NaN separation counts as touching, so that the
    /// NaN reaches the forces and the next kick reports it.
    #[inline(always)]
    fn find(&mut self, view: &BeadView<'_>, pairs: &[NeighborPair]) {
        let mut len = 0;
        for (k, p) in pairs.iter().enumerate() {
            self.slots[len] = k as u32;
            let apart = separation(view, p).length_squared() >= 1.0;
            len += usize::from(!apart);
        }
        self.len = len;
    }

    /// Rebuilds the list from restored histories (after a list build).
    fn read_off(&mut self, history: &[ContactHistory]) {
        self.len = 0;
        for (k, h) in history.iter().enumerate() {
            self.slots[self.len] = k as u32;
            self.len += usize::from(h.overlap > 0.0);
        }
    }
}

/// Calls `forget` on each pair touching at the previous evaluation (`was`)
/// and not now (`now`); both ascending.
#[inline(always)]
fn for_each_separated(was: &[u32], now: &[u32], mut forget: impl FnMut(usize)) {
    let mut now = now.iter().peekable();
    for &k in was {
        while now.next_if(|&&m| m < k).is_some() {}
        if now.peek() != Some(&&k) {
            forget(k as usize);
        }
    }
}

/// Up to [`LANES`] touching pairs on their way through the law, as
/// structures of arrays.
#[derive(Debug, Default)]
struct Batch {
    i: [u32; LANES],
    j: [u32; LANES],
    /// r_ij, in a.
    r: [[f64; LANES]; 3],
    /// L (ṡ_i − ṡ_j), in a/τ.
    bead_velocity: [[f64; LANES]; 3],
    /// ω_i + ω_j, in 1/τ.
    spin: [[f64; LANES]; 3],
    kinematics: KinematicsLanes<LANES>,
    history: HistoryLanes<LANES>,
    force: ForceLanes<LANES>,
    /// Force exerted by i on j, in a²P.
    on_j: [[f64; LANES]; 3],
    /// Torque of T on each bead, in a³P.
    torque: [[f64; LANES]; 3],
    /// Diagonal of F_ij ⊗ r_ij, in a³P.
    virial: [[f64; LANES]; 3],
}

impl Batch {
    /// Loads the pairs `ks` of the chunk; unused lanes get two beads apart
    /// (no force).
    #[inline(always)]
    fn gather<const FRICTION: bool>(
        &mut self,
        view: &BeadView<'_>,
        pairs: &[NeighborPair],
        history: &[ContactHistory],
        ks: &[u32],
    ) {
        for (l, &k) in ks.iter().enumerate() {
            let p = &pairs[k as usize];
            let (i, j) = (p.i as usize, p.j as usize);
            (self.i[l], self.j[l]) = (p.i, p.j);
            set_lane(&mut self.r, l, separation(view, p));
            let velocity = view.lengths * (view.sdot[i] - view.sdot[j]);
            set_lane(&mut self.bead_velocity, l, velocity);
            if FRICTION {
                set_lane(&mut self.spin, l, view.omega[i] + view.omega[j]);
            }
            self.history.set(l, &history[k as usize]);
        }
        for l in ks.len()..LANES {
            set_lane(&mut self.r, l, DVec3::new(2.0, 0.0, 0.0));
        }
    }

    /// Kinematics, the law, and what each contact gives its beads.
    #[inline(always)]
    fn evaluate<const FRICTION: bool>(&mut self, law: &HertzMindlin, view: &BeadView<'_>) {
        let k = &mut self.kinematics;
        for l in 0..LANES {
            let r = lane(&self.r, l);
            let d = r.length();
            let normal = r * (1.0 / d);
            // Velocity of i relative to j, affine part of the cell motion
            // included.
            let dv = lane(&self.bead_velocity, l) - view.strain_rate * r;
            set_lane(&mut k.normal, l, normal);
            k.overlap[l] = 1.0 - d;
            k.overlap_rate[l] = dv.dot(normal);
            if FRICTION {
                let spin = lane(&self.spin, l);
                set_lane(
                    &mut k.slip,
                    l,
                    (dv + 0.5 * d * spin.cross(normal)) * view.dt,
                );
                k.pivot_angle[l] = 0.5 * spin.dot(normal) * view.dt;
            }
        }
        law.update_lanes(&self.kinematics, &mut self.history, &mut self.force);
        for l in 0..LANES {
            let normal = lane(&self.kinematics.normal, l);
            let tangential = lane(&self.force.tangential, l);
            let on_j = normal * self.force.normal[l] + tangential;
            set_lane(&mut self.on_j, l, on_j);
            let d = 1.0 - self.kinematics.overlap[l];
            if FRICTION {
                // T acts at the contact point, d/2 from each centre.
                set_lane(&mut self.torque, l, -0.5 * d * normal.cross(tangential));
            }
            set_lane(&mut self.virial, l, on_j * (normal * d));
        }
    }

    /// Stores the histories and normal forces of the pairs `ks` and adds
    /// their forces, torques and virial, in the order of `ks`.
    #[inline(always)]
    fn scatter<const FRICTION: bool>(
        &self,
        ks: &[u32],
        chunk: &mut PairChunk<'_>,
        acc: &mut Accumulator,
    ) {
        for (l, &k) in ks.iter().enumerate() {
            let k = k as usize;
            let (i, j) = (self.i[l] as usize, self.j[l] as usize);
            chunk.history[k] = self.history.get(l);
            chunk.elastic_normal[k] = self.force.elastic_normal[l];
            chunk.total_normal[k] = self.force.normal[l];
            let on_j = lane(&self.on_j, l);
            acc.force[j] += on_j;
            acc.force[i] -= on_j;
            if FRICTION {
                let torque = lane(&self.torque, l);
                acc.torque[i] += torque;
                acc.torque[j] += torque;
            }
            acc.virial += lane(&self.virial, l);
            let overlap = self.kinematics.overlap[l];
            if overlap > acc.deepest.2 {
                acc.deepest = (self.i[l], self.j[l], overlap);
            }
        }
    }
}

#[cfg(all(test, target_arch = "x86_64"))]
mod tests {
    use super::*;
    use isopack_core::{Cell, Friction, Material};
    use isopack_neighbors::VerletList;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random_vectors(rng: &mut ChaCha8Rng, n: usize, scale: f64) -> Vec<DVec3> {
        let mut component = || scale * rng.random_range(-1.0..1.0);
        (0..n)
            .map(|_| DVec3::new(component(), component(), component()))
            .collect()
    }

    /// Runs `steps` evaluations of one chunk with `accumulate_with`, the
    /// histories carried from one to the next, and returns everything the
    /// loop writes, formatted bit for bit.
    fn evaluations(
        accumulate_with: fn(&HertzMindlin, &BeadView<'_>, PairChunk<'_>, &mut Accumulator),
    ) -> Vec<String> {
        let n = 300;
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let cell = Cell::cubic_for_solid_fraction(n, 1.0, 0.66).expect("cell");
        let s: Vec<DVec3> = random_vectors(&mut rng, n, 0.5)
            .into_iter()
            .map(|v| v + DVec3::splat(0.5))
            .collect();
        let sdot = random_vectors(&mut rng, n, 0.1);
        let omega = random_vectors(&mut rng, n, 3.0);
        let material =
            Material::from_kappa(1000.0, 0.3, Friction::Coulomb(0.3), 0.98).expect("material");
        let law = HertzMindlin::new(&material);
        let mut list = VerletList::new(1.0, 0.1).expect("list");
        list.build(&cell, &s).expect("build");
        let mut store = ContactStore::default();
        store.restore(list.pairs());
        let mut acc = Accumulator::default();
        acc.relisted(list.pairs().len());
        let mut out = Vec::new();
        for step in 0..3 {
            let view = BeadView {
                lengths: cell.lengths(),
                strain_rate: DVec3::new(1e-3, -2e-3, 0.0),
                s: &s,
                sdot: &sdot,
                omega: &omega,
                dt: 1e-2 * f64::from(step),
            };
            acc.reset(n);
            let chunk = PairChunk {
                pairs: list.pairs(),
                history: &mut store.history,
                elastic_normal: &mut store.elastic_normal,
                total_normal: &mut store.total_normal,
            };
            accumulate_with(&law, &view, chunk, &mut acc);
            out.push(format!(
                "{:?} {:?} {:?} {:?} {:?}",
                acc.force, acc.torque, acc.virial, acc.deepest, store.history
            ));
        }
        out
    }

    /// The AVX-512 build of the contact loop gives the same bits as the
    /// portable one (IEEE operations, no fused multiply-add).
    #[test]
    fn avx512_and_portable_loops_agree_bit_for_bit() {
        if !std::arch::is_x86_feature_detected!("avx512f") {
            eprintln!("no AVX-512 on this processor: nothing to compare");
            return;
        }
        let portable = evaluations(accumulate_portable::<true>);
        let avx512 = evaluations(|law, view, chunk, acc| {
            // SAFETY: AVX-512F was detected above.
            #[allow(unsafe_code, reason = "the AVX-512 build needs the run-time check")]
            unsafe {
                accumulate_avx512::<true>(law, view, chunk, acc);
            }
        });
        assert!(portable[0].contains("overlap: 0.0"), "some pairs are apart");
        assert_eq!(portable, avx512);
    }
}
