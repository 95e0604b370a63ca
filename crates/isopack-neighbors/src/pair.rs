//! A listed pair: its beads and the periodic image of j seen from i.

use glam::DVec3;

/// One neighbour pair of the half list, `i < j`.
///
/// The separation from bead `i` to the listed image of bead `j` is
/// `r_ij = cell.to_real(s[j] - s[i] + image)`, with `s` exactly as passed to
/// [`VerletList::build`](crate::VerletList::build) (or as moved since, without
/// re-wrapping), so the force loop needs no minimum-image rounding.
/// Computing `s[j] - s[i] + pair.image_shift()` in that order reproduces the
/// build's own arithmetic bit for bit: the list holds the pairs for which
/// `|L·((s_j − s_i) + image)|²`, so computed and squared as `(x² + y²) + z²`,
/// is below `(cutoff + skin)²`. Laid out as C does (`i`, `j`, `image`, one
/// byte of padding: 12 bytes), so the build can write pairs as words.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(C)]
pub struct NeighborPair {
    /// Lower bead index.
    pub i: u32,
    /// Higher bead index.
    pub j: u32,
    /// Periodic image of `j` seen from `i`, in cell lengths along each axis.
    pub image: [i8; 3],
}

impl NeighborPair {
    /// The image as a fractional shift vector (each component an integer).
    pub fn image_shift(&self) -> DVec3 {
        DVec3::new(
            f64::from(self.image[0]),
            f64::from(self.image[1]),
            f64::from(self.image[2]),
        )
    }
}
