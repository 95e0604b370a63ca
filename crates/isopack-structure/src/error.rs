//! The error of the structure metrics.

use isopack_core::{PackingError, ParamError};
use thiserror::Error;

/// Why a structure metric cannot be computed: names the contact or the
/// parameter at fault.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StructureError {
    /// The packing breaks its contract ([`Packing::validate`](isopack_core::Packing::validate)).
    #[error("invalid packing: {0}")]
    Packing(#[from] PackingError),
    /// A selection mask does not have one entry per bead.
    #[error("bead selection has {len} entries for {n} beads")]
    SelectionLength {
        /// Mask length.
        len: usize,
        /// Number of beads.
        n: usize,
    },
    /// The backbone was identified on another packing (other bead count or
    /// contact list).
    #[error("the backbone does not belong to this packing (bead or contact count differs)")]
    ForeignBackbone,
    /// A distance exceeds half the smallest cell length, where the nearest
    /// image is no longer unique.
    #[error("distance {distance} a exceeds half the smallest cell length ({limit} a)")]
    BeyondHalfCell {
        /// Requested distance, in a.
        distance: f64,
        /// Half the smallest cell length, in a.
        limit: f64,
    },
    /// A parameter is out of range.
    #[error(transparent)]
    Param(#[from] ParamError),
}
