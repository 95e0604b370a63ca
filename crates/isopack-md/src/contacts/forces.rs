//! The contact loop: the pairs without a slot are watched for new contacts,
//! then every contact slot goes through [`HertzMindlin::update_lanes`], 16
//! at a time, and the loop accumulates bead forces, torques and the contact
//! virial of eqs. 7–8.

use glam::DVec3;
use isopack_contact::{
    lane, set_lane, ForceLanes, HertzMindlin, HistoryLanes, KinematicsLanes, LANES,
};
use isopack_neighbors::NeighborPair;
#[cfg(target_arch = "x86_64")]
use isopack_simd::Avx512;
use isopack_simd::{prefetch, Portable, Simd};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

#[cfg(target_arch = "x86_64")]
use super::simd;
use super::slots::{load_lanes, ContactStore, Contacts, PairColumns};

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

/// Forces and torques accumulated by one chunk of pairs, over the beads
/// from the chunk's first one on: `force[b - first]` is bead b's, where
/// `first` = n − `force.len()`. The pairs of a chunk are rows of the list
/// from some bead i on, and every pair has j > i, so no bead before the
/// first row's gets a force; the first chunk's accumulator, which ends up
/// holding the totals, covers every bead. (On two threads this halves the
/// second chunk's reset and reduction.)
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub(crate) struct Accumulator {
    pub force: Vec<DVec3>,
    pub torque: Vec<DVec3>,
    /// Diagonal of Σ F_ij ⊗ r_ij (total contact forces), in a³P.
    pub virial: DVec3,
    /// Deepest deflection h seen, in a (NaN deflections are left to the
    /// kick, which reports the NaN velocity they cause).
    pub deepest: f64,
}

impl Accumulator {
    /// Heap memory held, in bytes.
    pub fn heap_bytes(&self) -> usize {
        (self.force.capacity() + self.torque.capacity()) * size_of::<DVec3>()
    }

    /// The first bead covered, of `n`.
    fn first(&self, n: usize) -> usize {
        n - self.force.len()
    }

    /// Zero forces for the beads `first..n`.
    fn reset(&mut self, n: usize, first: usize) {
        let len = n - first.min(n);
        self.force.clear();
        self.force.resize(len, DVec3::ZERO);
        self.torque.clear();
        self.torque.resize(len, DVec3::ZERO);
        self.virial = DVec3::ZERO;
        self.deepest = 0.0;
    }

    /// Whether this can be the accumulator of a chunk over `n` beads (the
    /// first chunk's: covering all of them).
    pub fn fits(&self, n: usize, covers_all: bool) -> bool {
        let len = self.force.len();
        self.torque.len() == len && (len == n || (!covers_all && len < n))
    }
}

/// Evaluates all contacts into `acc` (one per chunk of the store, at least
/// one), the chunks run on the current rayon pool, at the level `simd`.
/// Chunk outputs are kept apart so the result does not depend on scheduling.
/// Each chunk clears its own accumulator, on its own thread.
pub(crate) fn evaluate_contacts(
    simd: Simd,
    law: &HertzMindlin,
    view: &BeadView<'_>,
    store: &mut ContactStore,
    acc: &mut [Accumulator],
) {
    let n = view.s.len();
    let frictional = law.friction().is_frictional();
    let run = |c: usize, contacts: &mut Contacts, acc: &mut Accumulator| {
        let first = match c {
            0 => 0,
            _ => contacts.pairs.i.first().map_or(n, |&i| i as usize),
        };
        acc.reset(n, first);
        if n == 0 {
            return;
        }
        if frictional {
            accumulate::<true>(simd, law, view, contacts, acc);
        } else {
            accumulate::<false>(simd, law, view, contacts, acc);
        }
    };
    if acc.len() == 1 {
        run(0, &mut store.chunks[0], &mut acc[0]);
    } else {
        (store.chunks.par_iter_mut(), acc.par_iter_mut())
            .into_par_iter()
            .enumerate()
            .for_each(|(c, (contacts, acc))| run(c, contacts, acc));
    }
}

/// Adds the forces, torques and virials of the other accumulators into the
/// first, in accumulator order (bead by bead the additions of summing them
/// one after the other, less the zeros of beads an accumulator does not
/// cover), and keeps the deepest deflection. The beads are cut into one
/// run per accumulator, on the current rayon pool.
pub(crate) fn reduce_chunks(acc: &mut [Accumulator]) {
    let Some((total, rest)) = acc.split_first_mut() else {
        return;
    };
    if rest.is_empty() {
        return;
    }
    let rest = &*rest;
    let n = total.force.len();
    let len = n.div_ceil(rest.len() + 1).max(1);
    (total.force.par_chunks_mut(len))
        .zip(total.torque.par_chunks_mut(len))
        .enumerate()
        .for_each(|(k, (force, torque))| {
            for other in rest {
                // This run's beads from the other's first one on.
                let first = other.first(n);
                let from = (k * len).max(first);
                let skip = from - k * len;
                if skip < force.len() {
                    add_from(&mut force[skip..], &other.force[from - first..]);
                    add_from(&mut torque[skip..], &other.torque[from - first..]);
                }
            }
        });
    for other in rest {
        total.virial += other.virial;
        total.deepest = total.deepest.max(other.deepest);
    }
}

/// `total[b] += other[b]` for every b of `total`.
fn add_from(total: &mut [DVec3], other: &[DVec3]) {
    for (t, o) in total.iter_mut().zip(other) {
        *t += *o;
    }
}

/// The loop over one chunk: the geometry of every listed pair gives the
/// separations and the pairs touching for the first time since the list
/// build, which get slots; then the slots go through the contact law
/// [`LANES`] at a time, as structures of arrays the compiler vectorises
/// (recompiled for AVX-512 at that level; the same bits either way, see
/// `isopack_contact::update_lanes`). `FRICTION = false` skips slip, spin
/// and torques (µ = 0). The AVX2 level runs the portable build.
fn accumulate<const FRICTION: bool>(
    simd: Simd,
    law: &HertzMindlin,
    view: &BeadView<'_>,
    contacts: &mut Contacts,
    acc: &mut Accumulator,
) {
    #[cfg(target_arch = "x86_64")]
    if let Some(token) = simd.avx512() {
        // SAFETY: an `Avx512` token exists only where run-time detection
        // found AVX-512F.
        #[allow(unsafe_code, reason = "calling the AVX-512 build")]
        unsafe {
            accumulate_avx512::<FRICTION>(token, law, view, contacts, acc);
        }
        return;
    }
    accumulate_on::<FRICTION, _>(Portable, law, view, contacts, acc);
}

/// [`accumulate_on`] compiled for AVX-512F, with the gathers of [`simd`]:
/// everything it calls is inlined, so all of it is compiled so. (A generic
/// dispatcher taking the loop as a closure or a trait object was tried: the
/// compiler then left the lane loops scalar, and the step took twice as
/// long.)
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn accumulate_avx512<const FRICTION: bool>(
    token: Avx512,
    law: &HertzMindlin,
    view: &BeadView<'_>,
    contacts: &mut Contacts,
    acc: &mut Accumulator,
) {
    accumulate_on::<FRICTION, _>(token, law, view, contacts, acc);
}

/// The loop over one chunk, with the loads through bead indices of the
/// level `S`.
#[inline(always)]
fn accumulate_on<const FRICTION: bool, S: Gathers>(
    simd: S,
    law: &HertzMindlin,
    view: &BeadView<'_>,
    contacts: &mut Contacts,
    acc: &mut Accumulator,
) {
    let new = simd.find(view, contacts);
    for m in 0..new {
        let c = contacts.new[m] as usize;
        contacts.open_candidate(c);
    }
    let mut batch = Batch::default();
    let mut sums = LaneSums::default();
    let first = acc.first(view.s.len());
    let ahead = view.s.len() >= PREFETCH_FROM;
    for (block, start) in (0..contacts.len()).step_by(LANES).enumerate() {
        if ahead {
            prefetch_partners(view, acc, first, &contacts.slots.j, start + AHEAD);
        }
        batch.gather::<FRICTION, S>(simd, view, contacts, start);
        batch.evaluate::<FRICTION>(law, view, &mut contacts.history[block]);
        batch.scatter::<FRICTION>(contacts, start, acc, first);
        sums.add(&batch);
    }
    sums.reduce_into(acc);
}

/// Slots ahead of the current batch whose partner beads' lines are
/// requested ([`prefetch_partners`]).
const AHEAD: usize = 2 * LANES;
/// Beads from which the contact loop requests its partners' lines ahead.
/// The hot bead arrays (position, velocity, spin, force, torque: 120 B a
/// bead) outgrow a core's 1 MiB L2 near 9000 beads; well below that every
/// line is already near and the requests only cost instructions. Placed
/// between the sizes measured (docs/PERFORMANCE.md, "Requesting the
/// partners' lines ahead"): up to 1.2× slower at 4000 beads, no loss at
/// 32 000, 1.3–1.7× faster at 256 000.
const PREFETCH_FROM: usize = 16_000;

/// Requests the lines of the j beads of the slots `from .. from + LANES`
/// (positions, velocities, spins and their accumulator entries) before
/// their batch needs them. The i beads come in order, which the hardware
/// prefetcher follows; the j beads are near them in the beads' spatial
/// order, but not in the same lines, and at large n not in L2. Changes no
/// result.
#[inline(always)]
fn prefetch_partners(view: &BeadView<'_>, acc: &Accumulator, first: usize, j: &[u32], from: usize) {
    for &j in j.iter().skip(from).take(LANES) {
        let j = j as usize;
        prefetch(&view.s[j]);
        prefetch(&view.sdot[j]);
        prefetch(&view.omega[j]);
        prefetch(&acc.force[j - first]);
        prefetch(&acc.torque[j - first]);
    }
}

/// The loads of the contact loop through pair and bead indices, at one
/// instruction level: portable, or explicit AVX-512 gathers ([`simd`]);
/// the same bits either way.
trait Gathers: Copy {
    /// Geometry pass: the candidates (`contacts.candidates`) that touch
    /// (|r_ij| < a), in `contacts.new`, ascending; returns how many.
    /// `view.s` must not be empty.
    fn find(self, view: &BeadView<'_>, contacts: &mut Contacts) -> usize;

    /// The separations of the batch's pairs, and the velocities and spins
    /// of their beads.
    fn load<const FRICTION: bool>(self, batch: &mut Batch, view: &BeadView<'_>);
}

impl Gathers for Portable {
    #[inline(always)]
    fn find(self, view: &BeadView<'_>, contacts: &mut Contacts) -> usize {
        find_from(view, contacts, 0, 0)
    }

    #[inline(always)]
    fn load<const FRICTION: bool>(self, batch: &mut Batch, view: &BeadView<'_>) {
        batch.load::<FRICTION>(view);
    }
}

#[cfg(target_arch = "x86_64")]
impl Gathers for Avx512 {
    /// Eight candidates at a time ([`simd::find_avx512`]).
    #[inline(always)]
    fn find(self, view: &BeadView<'_>, contacts: &mut Contacts) -> usize {
        // SAFETY: an `Avx512` token exists only where run-time detection
        // found AVX-512F.
        #[allow(unsafe_code, reason = "calling the AVX-512 geometry pass")]
        unsafe {
            simd::find_avx512(self, view, contacts)
        }
    }

    #[inline(always)]
    fn load<const FRICTION: bool>(self, batch: &mut Batch, view: &BeadView<'_>) {
        // SAFETY: as in `find`; the bead indices are in range.
        #[allow(unsafe_code, reason = "calling the AVX-512 gathers")]
        unsafe {
            simd::gather_avx512::<FRICTION>(self, batch, view);
        }
    }
}

/// Per-lane running sums of the virial and per-lane deepest deflections,
/// reduced once per evaluation: summing lane by lane into one total would
/// chain every addition on the previous one. Lanes past the end of the
/// slots carry no force and no deflection, so they add nothing.
#[derive(Debug)]
struct LaneSums {
    virial: [[f64; LANES]; 3],
    /// Deepest deflection seen in each lane.
    deepest: [f64; LANES],
}

impl Default for LaneSums {
    fn default() -> Self {
        LaneSums {
            virial: [[0.0; LANES]; 3],
            deepest: [0.0; LANES],
        }
    }
}

impl LaneSums {
    #[inline(always)]
    fn add(&mut self, batch: &Batch) {
        for c in 0..3 {
            for l in 0..LANES {
                self.virial[c][l] += batch.virial[c][l];
            }
        }
        for l in 0..LANES {
            self.deepest[l] = self.deepest[l].max(batch.kinematics.overlap[l]);
        }
    }

    /// Adds the lanes in lane order.
    fn reduce_into(&self, acc: &mut Accumulator) {
        for l in 0..LANES {
            acc.virial += lane(&self.virial, l);
            let shallower = self.deepest[l] <= acc.deepest;
            acc.deepest = if shallower {
                acc.deepest
            } else {
                self.deepest[l]
            };
        }
    }
}

/// Separation r_ij = L (s_j − s_i + image) of pair `k` of `pairs`, in a,
/// in the order of the list build's own arithmetic
/// ([`NeighborPair::image_shift`]).
#[inline(always)]
fn separation(view: &BeadView<'_>, pairs: &PairColumns, k: usize) -> DVec3 {
    pair_separation(view, pairs.i[k], pairs.j[k], pairs.image_of(k))
}

#[inline(always)]
fn pair_separation(view: &BeadView<'_>, i: u32, j: u32, image: [i8; 3]) -> DVec3 {
    let shift = NeighborPair { i, j, image }.image_shift();
    view.lengths * (view.s[j as usize] - view.s[i as usize] + shift)
}

/// Whether a separation is a contact. A NaN separation counts as touching,
/// so that the NaN reaches the forces and the next kick reports it.
#[inline(always)]
fn touches(r: DVec3) -> bool {
    let apart = r.length_squared() >= 1.0;
    !apart
}

/// [`Gathers::find`] one candidate at a time, from candidate `first`, with `new`
/// found before it; branch-free (whether a pair touches is a coin toss the
/// branch predictor loses).
#[inline(always)]
pub(super) fn find_from(
    view: &BeadView<'_>,
    contacts: &mut Contacts,
    first: usize,
    mut new: usize,
) -> usize {
    for c in first..contacts.candidates.len() {
        let r = separation(view, &contacts.candidates, c);
        contacts.new[new] = c as u32;
        new += usize::from(touches(r));
    }
    new
}

/// Up to [`LANES`] contacts on their way through the law, as structures of
/// arrays.
#[derive(Debug, Default)]
pub(super) struct Batch {
    pub(super) i: [u32; LANES],
    pub(super) j: [u32; LANES],
    /// Image of j seen from i.
    pub(super) image: [[i8; LANES]; 3],
    /// r_ij, in a.
    pub(super) r: [[f64; LANES]; 3],
    /// L (ṡ_i − ṡ_j), in a/τ.
    pub(super) bead_velocity: [[f64; LANES]; 3],
    /// ω_i + ω_j, in 1/τ.
    pub(super) spin: [[f64; LANES]; 3],
    kinematics: KinematicsLanes<LANES>,
    force: ForceLanes<LANES>,
    /// Force exerted by i on j, in a²P.
    on_j: [[f64; LANES]; 3],
    /// Torque of T on each bead, in a³P.
    torque: [[f64; LANES]; 3],
    /// Diagonal of F_ij ⊗ r_ij, in a³P.
    virial: [[f64; LANES]; 3],
}

impl Batch {
    /// Loads the slots `start ..` of the chunk; lanes past the end get two
    /// beads apart (no force). The loads through bead indices are those of
    /// the level `S` (r_ij computed as in [`separation`] at every level).
    #[inline(always)]
    fn gather<const FRICTION: bool, S: Gathers>(
        &mut self,
        simd: S,
        view: &BeadView<'_>,
        contacts: &Contacts,
        start: usize,
    ) {
        let slots = &contacts.slots;
        self.i = load_lanes(&slots.i, start, 0);
        self.j = load_lanes(&slots.j, start, 0);
        for (lanes, column) in self.image.iter_mut().zip(&slots.image) {
            *lanes = load_lanes(column, start, 0);
        }
        simd.load::<FRICTION>(self, view);
        for l in (contacts.len() - start).min(LANES)..LANES {
            set_lane(&mut self.r, l, DVec3::new(2.0, 0.0, 0.0));
        }
    }

    /// The separations of the lanes' pairs, and the velocities and spins of
    /// their beads, one lane at a time.
    #[inline(always)]
    fn load<const FRICTION: bool>(&mut self, view: &BeadView<'_>) {
        for l in 0..LANES {
            let image = [self.image[0][l], self.image[1][l], self.image[2][l]];
            let r = pair_separation(view, self.i[l], self.j[l], image);
            set_lane(&mut self.r, l, r);
            let (i, j) = (self.i[l] as usize, self.j[l] as usize);
            let velocity = view.lengths * (view.sdot[i] - view.sdot[j]);
            set_lane(&mut self.bead_velocity, l, velocity);
            if FRICTION {
                set_lane(&mut self.spin, l, view.omega[i] + view.omega[j]);
            }
        }
    }

    /// Kinematics, the law, and what each contact gives its beads.
    #[inline(always)]
    fn evaluate<const FRICTION: bool>(
        &mut self,
        law: &HertzMindlin,
        view: &BeadView<'_>,
        history: &mut HistoryLanes<LANES>,
    ) {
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
        law.update_lanes(&self.kinematics, history, &mut self.force);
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

    /// Stores the histories and normal forces of the contacts `start ..`
    /// and adds their forces and torques to the beads, in slot order, into
    /// `acc` covering the beads from `first` on.
    #[inline(always)]
    fn scatter<const FRICTION: bool>(
        &self,
        contacts: &mut Contacts,
        start: usize,
        acc: &mut Accumulator,
        first: usize,
    ) {
        let len = (contacts.len() - start).min(LANES);
        contacts.store_forces(start, len, &self.force);
        for l in 0..len {
            let (i, j) = (self.i[l] as usize - first, self.j[l] as usize - first);
            let on_j = lane(&self.on_j, l);
            acc.force[j] += on_j;
            acc.force[i] -= on_j;
            if FRICTION {
                let torque = lane(&self.torque, l);
                acc.torque[i] += torque;
                acc.torque[j] += torque;
            }
        }
    }
}

#[cfg(test)]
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

    /// Runs three evaluations of one chunk at the level `simd`, the
    /// histories carried from one to the next, and returns everything the
    /// loop writes, formatted bit for bit.
    fn evaluations(simd: Simd) -> Vec<String> {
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
        store.restore(list.pairs(), list.row_offsets(), 1);
        let mut acc = Accumulator::default();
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
            acc.reset(n, 0);
            accumulate::<true>(simd, &law, &view, &mut store.chunks[0], &mut acc);
            out.push(format!(
                "{:?} {:?} {:?} {:?} {:?}",
                acc.force,
                acc.torque,
                acc.virial,
                acc.deepest,
                store.touching().collect::<Vec<_>>()
            ));
        }
        out
    }

    /// Every level of the contact loop this CPU has (the AVX-512 build
    /// with its gathers, where available) gives the same bits as the
    /// portable one (IEEE operations, no fused multiply-add).
    #[test]
    fn every_level_of_the_loop_gives_the_portable_bits() {
        let portable = evaluations(Simd::Portable(Portable));
        assert!(
            portable[2].contains("ContactHistory"),
            "contacts are recorded"
        );
        for simd in Simd::each_available() {
            assert_eq!(evaluations(simd), portable, "{simd}");
        }
    }
}
