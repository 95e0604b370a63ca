//! Errors of the MD engine, each naming the field, bead, pair or step.

use glam::DVec3;
use isopack_core::ParamError;
use thiserror::Error;

use isopack_neighbors::NeighborError;
use isopack_simd::SimdError;

/// Why an MD engine could not be built or a step could not be taken.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MdError {
    /// A parameter is out of range.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// The packing is not usable as given.
    #[error("invalid packing: {0}")]
    Packing(String),
    /// A checkpoint that cannot resume a run (its parts disagree).
    #[error("unusable checkpoint: {0}")]
    Checkpoint(String),
    /// A bead index given in the parameters does not exist.
    #[error("`{field}` names bead {bead}, but the packing has {n} beads")]
    BeadIndex {
        /// Parameter field.
        field: &'static str,
        /// The bead index given.
        bead: u32,
        /// Number of beads.
        n: usize,
    },
    /// Two beads overlap by more than `MdParams::max_overlap`: the packing is
    /// exploding or the time step is too large.
    #[error("step {step}: beads {i} and {j} overlap by {overlap:.3e} a, more than {limit} a (time step too large?)")]
    Overlap {
        /// Step at which it was detected.
        step: u64,
        /// First bead.
        i: u32,
        /// Second bead.
        j: u32,
        /// Deflection, in a.
        overlap: f64,
        /// The limit, in a.
        limit: f64,
    },
    /// A bead moved further in one step than the Verlet skin allows.
    #[error("step {step}: bead {bead} moved {displacement:.3e} a in one step, more than half the skin {skin} a (time step too large?)")]
    TooFast {
        /// Step at which it was detected.
        step: u64,
        /// Bead index.
        bead: u32,
        /// Displacement over the step, in a.
        displacement: f64,
        /// The Verlet skin, in a.
        skin: f64,
    },
    /// A bead's velocity or angular velocity became NaN or infinite.
    #[error("step {step}: bead {bead} has a non-finite velocity or spin")]
    NonFinite {
        /// Step at which it was detected.
        step: u64,
        /// Bead index.
        bead: u32,
    },
    /// The cell became too small for the neighbour search, or non-finite.
    #[error("step {step}: cell lengths {lengths} are no longer usable: {reason}")]
    Cell {
        /// Step at which it was detected.
        step: u64,
        /// Lengths, in a.
        lengths: DVec3,
        /// What is wrong with them.
        reason: String,
    },
    /// The thread pool of the contact loop could not be created.
    #[error("cannot start {threads} threads: {reason}")]
    Threads {
        /// Threads asked for.
        threads: usize,
        /// The pool builder's message.
        reason: String,
    },
    /// The neighbour list could not be built.
    #[error("step {step}: neighbour list: {source}")]
    Neighbors {
        /// Step at which it was detected.
        step: u64,
        /// The neighbour-list error.
        source: NeighborError,
    },
    /// An earlier error stopped the engine in the middle of a step; it
    /// cannot go on.
    #[error("after {steps_done} steps an error stopped this engine in the middle of a step; build a new one from a good packing")]
    Broken {
        /// Steps the engine had completed when the earlier error came (that
        /// error names the step it was detected in, which may be the next).
        steps_done: u64,
    },
    /// `ISOPACK_SIMD` asks for a level that is unknown or that this CPU
    /// lacks.
    #[error(transparent)]
    Simd(#[from] SimdError),
}
