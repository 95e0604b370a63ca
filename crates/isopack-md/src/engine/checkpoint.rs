//! Checkpoints: the whole state of a run at one of its checks, to stop it
//! and resume it later, bit for bit as if it had not stopped.
//!
//! Why not a `Packing`: it does not carry the cell rate, the order of the
//! list's pairs and contact slots (the order in which forces are summed),
//! nor where the run started and its stall watch, and rebuilding an engine
//! from it re-evaluates the forces. A checkpoint keeps all of these; the
//! list itself is rebuilt from the positions of its last build, which
//! gives the same pairs in the same order.

use glam::DVec3;
use isopack_contact::HertzMindlin;
use isopack_core::Cell;
use isopack_neighbors::{ListOrigin, VerletList};
use isopack_simd::Simd;
use serde::{Deserialize, Serialize};

use super::passes::Passes;
use super::setup::{derived, thread_pool, Derived};
use super::Md;
use crate::contacts::{AllowedPairs, ContactLoop};
use crate::equilibrium::Stall;
use crate::params::MdParams;
use crate::MdError;

/// Where a run stands besides the engine: when it started and its stall
/// watch ([`Equilibrium::stall_window`](crate::Equilibrium::stall_window)).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunProgress {
    start_step: u64,
    start_time: f64,
    stall: Stall,
}

impl RunProgress {
    /// A run starting now on `md`.
    pub(super) fn starting(md: &Md) -> Self {
        RunProgress {
            start_step: md.step,
            start_time: md.time,
            stall: Stall::default(),
        }
    }

    pub(super) fn start(&self) -> (u64, f64) {
        (self.start_step, self.start_time)
    }

    pub(super) fn stall(&mut self) -> &mut Stall {
        &mut self.stall
    }
}

/// A run paused at one of its checks, before the check's observation:
/// what [`Md::run_checkpointed`] shows its caller, who may save
/// [`checkpoint`](Self::checkpoint).
#[derive(Debug, Clone, Copy)]
pub struct Paused<'a> {
    pub(super) md: &'a Md,
    pub(super) progress: &'a RunProgress,
    /// The run's time limit falls within the interval after this check.
    pub(super) last_before_limit: bool,
}

impl Paused<'_> {
    /// Time since the engine was built, in τ.
    pub fn time(&self) -> f64 {
        self.md.time
    }

    /// Whether this is the run's last check before its time limit: the
    /// limit falls within the next check interval, which the run cuts
    /// short to end there. Up to this check the run has advanced by whole
    /// intervals, as a run given any later limit does, so such a run
    /// passes through this same check in this same state: its checkpoint
    /// lets it go on from here, bit for bit as if it had been started with
    /// the later limit.
    pub fn is_last_before_limit(&self) -> bool {
        self.last_before_limit
    }

    /// The state to resume the run from ([`Md::resume`]).
    pub fn checkpoint(&self) -> Checkpoint {
        let md = self.md;
        Checkpoint {
            params: md.params.clone(),
            cell: md.cell,
            cell_rate: md.cell_rate,
            cell_accel: md.cell_accel,
            s: md.s.clone(),
            sdot: md.sdot.clone(),
            omega: md.omega.clone(),
            list: md.neighbors.origin(),
            contacts: md.contacts.clone(),
            virial: md.virial,
            step: md.step,
            time: md.time,
            run: self.progress.clone(),
        }
    }
}

/// The whole state of a run at a check (serde; the caller chooses the
/// file format). Made by [`Paused::checkpoint`], used by [`Md::resume`].
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Checkpoint {
    params: MdParams,
    cell: Cell,
    cell_rate: DVec3,
    cell_accel: DVec3,
    s: Vec<DVec3>,
    sdot: Vec<DVec3>,
    omega: Vec<DVec3>,
    list: Option<ListOrigin>,
    contacts: ContactLoop,
    virial: DVec3,
    step: u64,
    time: f64,
    run: RunProgress,
}

impl Checkpoint {
    /// The parameters of the run.
    pub fn params(&self) -> &MdParams {
        &self.params
    }

    /// Number of beads.
    pub fn n(&self) -> usize {
        self.s.len()
    }

    /// Time since the engine was built, in τ.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Time the run has lasted at this checkpoint, in τ: what its time
    /// limit is compared with.
    pub fn elapsed(&self) -> f64 {
        self.time - self.run.start().1
    }

    /// Why the parts of the checkpoint disagree, if they do (bead counts,
    /// the list and the contact slots), before any of it is used.
    fn misfit(&self, list: &VerletList) -> Option<String> {
        let n = self.s.len();
        if n < 2 {
            return Some(format!("{n} beads: need at least 2"));
        }
        if self.sdot.len() != n || self.omega.len() != n {
            return Some(format!("velocities or spins not given for {n} beads"));
        }
        let finite = |v: &[DVec3]| v.iter().all(|x| x.is_finite());
        let state = [self.cell_rate, self.cell_accel, self.virial];
        let all_finite = finite(&self.s)
            && finite(&self.sdot)
            && finite(&self.omega)
            && finite(&state)
            && self.time.is_finite();
        if !all_finite {
            return Some("a position, velocity, spin or cell rate is not finite".into());
        }
        (self.contacts).misfit(list.pairs(), n, self.params.threads)
    }
}

impl Md {
    /// The engine of a run stopped at `checkpoint`, and the run's progress
    /// for [`Md::run_checkpointed`]: the run then goes on bit for bit as
    /// if it had not stopped (same thread count and instruction-level
    /// family; every level gives the same bits). A checkpoint whose parts
    /// disagree is [`MdError::Checkpoint`], its parameters are checked as
    /// [`Md::new`] checks them.
    pub fn resume(checkpoint: Checkpoint) -> Result<(Md, RunProgress), MdError> {
        let simd = Simd::from_env()?;
        let params = checkpoint.params.clone();
        params.validate()?;
        let n = checkpoint.n();
        let origin = (checkpoint.list.as_ref())
            .ok_or_else(|| MdError::Checkpoint("the neighbour list was never built".into()))?;
        if origin.reference.len() != n {
            return Err(MdError::Checkpoint(format!(
                "the list was built for {} beads, not {n}",
                origin.reference.len()
            )));
        }
        let mut neighbors = VerletList::new(1.0, params.skin)
            .map_err(|source| MdError::Neighbors { step: 0, source })?;
        neighbors.set_parallel(params.threads > 1);
        neighbors
            .rebuild_from(origin)
            .map_err(|source| MdError::Neighbors {
                step: checkpoint.step,
                source,
            })?;
        if let Some(problem) = checkpoint.misfit(&neighbors) {
            return Err(MdError::Checkpoint(problem));
        }
        let Derived {
            mobility,
            dt,
            dynamics,
        } = derived(&params, n)?;
        let Checkpoint {
            cell,
            cell_rate,
            cell_accel,
            s,
            sdot,
            omega,
            mut contacts,
            virial,
            step,
            time,
            run,
            ..
        } = checkpoint;
        contacts.only_between(AllowedPairs::new(params.contacts_only_between.as_deref()));
        let md = Md {
            law: HertzMindlin::new(&params.material),
            neighbors,
            passes: Passes::new(n, params.threads),
            contacts,
            pool: thread_pool(params.threads)?,
            simd,
            params,
            dt,
            cell,
            cell_rate,
            cell_accel,
            dynamics,
            s,
            sdot,
            omega,
            mobility,
            virial,
            step,
            time,
            broken_at: None,
        };
        Ok((md, run))
    }
}
