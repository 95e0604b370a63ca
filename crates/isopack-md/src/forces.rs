//! The contact loop: one pass over the Verlet pairs evaluates every contact
//! with [`HertzMindlin::update`] and accumulates bead forces, torques and the
//! contact virial of eqs. 7–8.

use glam::DVec3;
use isopack_contact::{ContactHistory, ContactKinematics, HertzMindlin};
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
    /// Scratch: the touching pairs of the last evaluation.
    touches: Vec<Touch>,
}

impl Accumulator {
    /// Makes room for `pairs` touching pairs, so that evaluations do not
    /// allocate until the list grows (called at each list build).
    pub fn reserve(&mut self, pairs: usize) {
        self.touches
            .reserve_exact(pairs.saturating_sub(self.touches.len()));
    }

    /// Heap memory held, in bytes.
    pub fn heap_bytes(&self) -> usize {
        (self.force.capacity() + self.torque.capacity()) * size_of::<DVec3>()
            + self.touches.capacity() * size_of::<Touch>()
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

/// A touching pair found by the geometry pass, with its kinematics.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Touch {
    /// Index of the pair in the chunk.
    k: u32,
    i: u32,
    j: u32,
    /// Half the centre distance: lever arm of T about each centre.
    lever: f64,
    kinematics: ContactKinematics,
}

/// The loop over one chunk, in two passes: geometry of every listed pair
/// (keeping the touching ones), then the contact law and the accumulation
/// over the touching pairs only. Separating the passes lets the processor
/// overlap the long, independent dependency chains of successive contacts.
/// `FRICTION = false` skips slip, spin and torques (µ = 0).
fn accumulate<const FRICTION: bool>(
    law: &HertzMindlin,
    view: &BeadView<'_>,
    chunk: PairChunk<'_>,
    acc: &mut Accumulator,
) {
    let PairChunk {
        pairs,
        history,
        elastic_normal,
        total_normal,
    } = chunk;
    find_touching::<FRICTION>(
        view,
        pairs,
        history,
        elastic_normal,
        total_normal,
        &mut acc.touches,
    );
    for t in &acc.touches {
        let (k, i, j) = (t.k as usize, t.i as usize, t.j as usize);
        let f = law.update(&t.kinematics, &mut history[k]);
        elastic_normal[k] = f.elastic_normal;
        total_normal[k] = f.normal;
        let normal = t.kinematics.normal;
        let on_j = normal * f.normal + f.tangential;
        acc.force[j] += on_j;
        acc.force[i] -= on_j;
        if FRICTION {
            // T acts at the contact point, d/2 from each centre.
            let torque = -t.lever * normal.cross(f.tangential);
            acc.torque[i] += torque;
            acc.torque[j] += torque;
        }
        acc.virial += on_j * (normal * (2.0 * t.lever));
        if t.kinematics.overlap > acc.deepest.2 {
            acc.deepest = (t.i, t.j, t.kinematics.overlap);
        }
    }
}

/// Geometry pass: the touching pairs with their kinematics into `touches`;
/// pairs that just separated lose their history.
fn find_touching<const FRICTION: bool>(
    view: &BeadView<'_>,
    pairs: &[NeighborPair],
    history: &mut [ContactHistory],
    elastic_normal: &mut [f64],
    total_normal: &mut [f64],
    touches: &mut Vec<Touch>,
) {
    touches.clear();
    let l = view.lengths;
    for (k, p) in pairs.iter().enumerate() {
        let (i, j) = (p.i as usize, p.j as usize);
        let r = l * (view.s[j] - view.s[i] + p.image_shift());
        let d2 = r.length_squared();
        if d2 >= 1.0 {
            if history[k].overlap > 0.0 {
                history[k] = NO_CONTACT;
                elastic_normal[k] = 0.0;
                total_normal[k] = 0.0;
            }
            continue;
        }
        let d = d2.sqrt();
        let normal = r / d;
        // Velocity of i relative to j, affine part of the cell motion included.
        let dv = l * (view.sdot[i] - view.sdot[j]) - view.strain_rate * r;
        let (slip, pivot_angle) = if FRICTION {
            let spin = view.omega[i] + view.omega[j];
            (
                (dv + 0.5 * d * spin.cross(normal)) * view.dt,
                0.5 * spin.dot(normal) * view.dt,
            )
        } else {
            (DVec3::ZERO, 0.0)
        };
        touches.push(Touch {
            k: k as u32,
            i: p.i,
            j: p.j,
            lever: 0.5 * d,
            kinematics: ContactKinematics {
                normal,
                overlap: 1.0 - d,
                overlap_rate: dv.dot(normal),
                slip,
                pivot_angle,
            },
        });
    }
}
