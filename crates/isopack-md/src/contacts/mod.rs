//! The contact loop and its state, with one owner: [`ContactLoop`] holds the
//! contact slots and histories of every chunk of the Verlet list
//! ([`slots`]), the per-chunk force accumulators, and evaluates them
//! ([`forces`], with the AVX-512 gathers of [`simd`]). The engine sees only
//! this type: the forces, torques and virial it returns, and the touching
//! contacts.
//!
//! Why slots: a pair keeps its slot while it stays listed, touching or not,
//! so the loop updates histories in place, a block of 16 at a time, and no
//! step moves them (details in [`slots`]).

mod forces;
#[cfg(target_arch = "x86_64")]
mod simd;
mod slots;

use glam::DVec3;
use isopack_contact::HertzMindlin;
use isopack_core::ContactRecord;
use isopack_neighbors::NeighborPair;
use isopack_simd::Simd;
use rayon::ThreadPool;
use serde::{Deserialize, Serialize};

pub(crate) use forces::BeadView;
use forces::{evaluate_contacts, reduce_chunks, Accumulator};
pub(crate) use slots::AllowedPairs;
pub(crate) use slots::Contact;
use slots::ContactStore;

/// What one evaluation gives the engine besides forces and torques.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Totals {
    /// Diagonal of Σ F_ij ⊗ r_ij (total contact forces), in a³P.
    pub virial: DVec3,
    /// Deepest deflection h seen, in a.
    pub deepest: f64,
}

/// Contact slots, histories and force accumulators of the whole list, cut
/// into chunks (one per thread of the contact loop).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct ContactLoop {
    store: ContactStore,
    /// One accumulator per chunk; after each evaluation the first holds the
    /// total force and torque on each bead.
    acc: Vec<Accumulator>,
}

impl ContactLoop {
    /// No contacts yet, in `chunks` chunks (at least one).
    pub fn new(chunks: usize) -> Self {
        ContactLoop {
            store: ContactStore::default(),
            acc: vec![Accumulator::default(); chunks.max(1)],
        }
    }

    /// Only `allowed` pairs get contact slots from the next
    /// [`restore`](Self::restore) on.
    pub fn only_between(&mut self, allowed: AllowedPairs) {
        self.store.allowed = allowed;
    }

    /// Keeps the histories given by contact records (a packing being
    /// resumed, beads of diameter 1) for the next [`restore`](Self::restore).
    pub fn stash_records(&mut self, records: &[ContactRecord]) {
        self.store.stash_records(records);
    }

    /// Keeps the histories of the touching pairs before the list is rebuilt.
    pub fn stash(&mut self) {
        self.store.stash();
    }

    /// Lays the stashed histories onto the new list `pairs` (CSR rows
    /// starting at `rows`).
    pub fn restore(&mut self, pairs: &[NeighborPair], rows: &[u32]) {
        self.store.restore(pairs, rows, self.acc.len());
    }

    /// Evaluates every contact at the level `simd`, on `pool` when given,
    /// and reduces the chunks (in chunk order, over runs of beads on the
    /// pool) into the bead forces and torques.
    pub fn evaluate(
        &mut self,
        simd: Simd,
        law: &HertzMindlin,
        view: &BeadView<'_>,
        pool: Option<&ThreadPool>,
    ) -> Totals {
        let (store, acc) = (&mut self.store, &mut self.acc);
        let mut evaluate = || {
            evaluate_contacts(simd, law, view, store, acc);
            reduce_chunks(acc);
        };
        match pool {
            None => evaluate(),
            Some(pool) => pool.install(evaluate),
        }
        Totals {
            virial: self.acc[0].virial,
            deepest: self.acc[0].deepest,
        }
    }

    /// Total force on each bead at the last evaluation, in a²P.
    pub fn force(&self) -> &[DVec3] {
        &self.acc[0].force
    }

    /// The forces, for the engine to add external ones.
    pub fn force_mut(&mut self) -> &mut [DVec3] {
        &mut self.acc[0].force
    }

    /// Total torque on each bead at the last evaluation, in a³P.
    pub fn torque(&self) -> &[DVec3] {
        &self.acc[0].torque
    }

    /// The touching contacts, in list order.
    pub fn touching(&self) -> impl Iterator<Item = Contact> + '_ {
        self.store.touching()
    }

    /// The beads of the deepest contact (for the error that reports it).
    pub fn deepest_pair(&self) -> (u32, u32) {
        self.store.deepest_pair()
    }

    /// Why this cannot be the contact state of the list `pairs` over `n`
    /// beads in `chunks` chunks (a checkpoint whose parts disagree), if it
    /// cannot.
    pub fn misfit(&self, pairs: &[NeighborPair], n: usize, chunks: usize) -> Option<String> {
        if self.acc.len() != chunks.max(1) || self.store.chunks.len() != self.acc.len() {
            return Some(format!("not cut into {chunks} chunks"));
        }
        if (self.acc.iter().enumerate()).any(|(c, a)| !a.fits(n, c == 0)) {
            return Some(format!("forces not given for {n} beads"));
        }
        self.store.misfit(pairs, n)
    }

    /// Heap memory held, in bytes.
    pub fn heap_bytes(&self) -> usize {
        self.store.heap_bytes() + self.acc.iter().map(Accumulator::heap_bytes).sum::<usize>()
    }
}
