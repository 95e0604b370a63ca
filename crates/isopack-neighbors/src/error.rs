//! Errors of the neighbour list, each naming the field, axis or bead.

use isopack_simd::SimdError;
use thiserror::Error;

/// Why a neighbour list could not be made. Each variant names the offending
/// field, axis or bead.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum NeighborError {
    /// `cutoff` or `skin` is not finite and strictly positive.
    #[error("invalid neighbour-list parameter `{field}` = {value}: must be finite and > 0")]
    InvalidParameter {
        /// `"cutoff"`, `"skin"` or `"origin lengths"`.
        field: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// A box edge is too short for each pair to have a single image within
    /// `cutoff + skin`.
    #[error(
        "box length L{axis} = {length} is too small: it must exceed 2·(cutoff + skin) = {minimum}"
    )]
    BoxTooSmall {
        /// Axis 1, 2 or 3 (the paper's numbering).
        axis: usize,
        /// The edge length, in bead diameters.
        length: f64,
        /// The smallest admissible length (exclusive), 2·(cutoff + skin).
        minimum: f64,
    },
    /// A box edge is so long that the f32 pair search cannot resolve
    /// distances near the range (its error bound would exceed about half
    /// the range): more than 2²⁰·(cutoff + skin).
    #[error(
        "box length L{axis} = {length} is too large: the pair search resolves boxes up to 2^20·(cutoff + skin) = {maximum}"
    )]
    BoxTooLarge {
        /// Axis 1, 2 or 3.
        axis: usize,
        /// The edge length, in bead diameters.
        length: f64,
        /// The largest admissible length.
        maximum: f64,
    },
    /// A fractional coordinate is NaN, infinite, or so far outside the
    /// cell (|s| > 32) that it cannot be a bead that was wrapped recently.
    #[error("bead {bead}: fractional coordinate s{axis} = {value} is not finite or lies outside [-32, 32]")]
    PositionOutOfRange {
        /// Index of the bead in the slice passed to `build`.
        bead: usize,
        /// Axis 1, 2 or 3.
        axis: usize,
        /// The rejected coordinate.
        value: f64,
    },
    /// More beads than a `u32` pair index can address, or so many that
    /// the beads and their ghost copies exceed 2³¹ entries.
    #[error("{count} beads exceed the neighbour list's index range (u32 bead indices, 2^31 entries with ghost copies)")]
    TooManyBeads {
        /// Number of beads passed.
        count: usize,
    },
    /// More listed pairs than a `u32` CSR offset can address.
    #[error("{count} neighbour pairs exceed the CSR limit of u32::MAX")]
    TooManyPairs {
        /// Number of pairs found.
        count: usize,
    },
    /// `ISOPACK_SIMD` asks for a level that is unknown or that this CPU
    /// lacks.
    #[error(transparent)]
    Simd(#[from] SimdError),
}
