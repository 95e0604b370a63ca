//! The error of the event-driven engine.

use isopack_core::ParamError;
use thiserror::Error;

/// What can go wrong when setting up or running the event-driven engine.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum EdError {
    /// A parameter (cell length, diameter, temperature, rate, Φ) is invalid.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// Fewer than two beads.
    #[error("event-driven dynamics needs at least 2 beads, got {n}")]
    TooFewBeads {
        /// Number of beads given.
        n: usize,
    },
    /// Position and velocity arrays differ in length.
    #[error("{positions} positions but {velocities} velocities")]
    LengthMismatch {
        /// Number of positions.
        positions: usize,
        /// Number of velocities.
        velocities: usize,
    },
    /// A position or velocity is NaN or infinite.
    #[error("bead {bead}: {field} is not finite")]
    NonFinite {
        /// Index of the bead.
        bead: usize,
        /// `position` or `velocity`.
        field: &'static str,
    },
    /// Two beads of the start configuration overlap.
    #[error("beads {i} and {j} overlap: centre distance {distance} < diameter {diameter}")]
    Overlap {
        /// First bead.
        i: usize,
        /// Second bead.
        j: usize,
        /// Nearest-image centre distance (a).
        distance: f64,
        /// Bead diameter σ (a).
        diameter: f64,
    },
    /// The cell is too small for the neighbour grid (three cells of one
    /// neighbour reach per axis): use more beads.
    #[error(
        "cell edge {axis} is {length}, below {needed} (three neighbour reaches); use more beads"
    )]
    CellTooSmall {
        /// Axis 0, 1 or 2.
        axis: usize,
        /// Edge length (a).
        length: f64,
        /// Smallest edge that works (a).
        needed: f64,
    },
    /// Melting needs an FCC start of n = 4k³ beads in a cubic cell.
    #[error(
        "{n} beads in a cell of lengths {lengths:?} is not an FCC crystal of 4k³ beads in a cube"
    )]
    NotFcc {
        /// Number of beads.
        n: usize,
        /// Cell edge lengths.
        lengths: [f64; 3],
    },
    /// The order parameter stayed above the gas level.
    #[error("crystal not melted after {collisions_per_bead} collisions per bead: order parameter √n·|ρ_k| = {order}")]
    NotMelted {
        /// Collisions per bead run.
        collisions_per_bead: f64,
        /// Last value of the scaled order parameter.
        order: f64,
    },
    /// No bead has any future event (all at rest without growth).
    #[error("no event left at time {time}: every bead is at rest")]
    NoEvents {
        /// Time of the last event.
        time: f64,
    },
}
