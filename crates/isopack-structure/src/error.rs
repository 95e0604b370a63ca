use isopack_core::ParamError;
use thiserror::Error;

/// Why a structure metric cannot be computed: names the contact or the
/// parameter at fault.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StructureError {
    /// A contact refers to a bead that does not exist, or to itself.
    #[error("contact {contact}: beads ({i}, {j}) must be distinct and < n = {n}")]
    ContactIndex {
        /// Contact index (0-based).
        contact: usize,
        /// First bead.
        i: u32,
        /// Second bead.
        j: u32,
        /// Number of beads.
        n: usize,
    },
    /// A contact force is NaN or infinite.
    #[error("contact {contact}: normal or tangential force is not finite")]
    NonFiniteForce {
        /// Contact index (0-based).
        contact: usize,
    },
    /// A bead position is NaN or infinite.
    #[error("bead {bead}: position is not finite")]
    NonFinitePosition {
        /// Bead index (0-based).
        bead: usize,
    },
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
