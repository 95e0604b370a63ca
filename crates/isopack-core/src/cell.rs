//! The periodic rectangular cell (Sec. II B).

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::ParamError;

/// Periodic rectangular simulation cell with edge lengths `L = (L1, L2, L3)`
/// along the coordinate axes (paper Sec. II B).
///
/// Beads are located by fractional coordinates `s ∈ [0,1)³`, with real
/// position `r = L·s` (L is the diagonal matrix of the lengths). Lengths are
/// in units of the bead diameter a.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Cell {
    lengths: DVec3,
}

impl Cell {
    /// A cell with the given edge lengths; each must be finite and > 0.
    pub fn new(lengths: DVec3) -> Result<Self, ParamError> {
        ParamError::positive("L1", lengths.x)?;
        ParamError::positive("L2", lengths.y)?;
        ParamError::positive("L3", lengths.z)?;
        Ok(Cell { lengths })
    }

    /// A cube of edge `l`.
    pub fn cubic(l: f64) -> Result<Self, ParamError> {
        Cell::new(DVec3::splat(l))
    }

    /// The cube holding `n` beads of diameter `a` at solid fraction `phi`.
    pub fn cubic_for_solid_fraction(n: usize, a: f64, phi: f64) -> Result<Self, ParamError> {
        if !(phi > 0.0 && phi < 1.0) {
            return Err(ParamError {
                field: "phi",
                value: phi,
                reason: "solid fraction must lie in (0, 1)",
            });
        }
        ParamError::positive("a", a)?;
        let volume = n as f64 * bead_volume(a) / phi;
        Cell::cubic(volume.cbrt())
    }

    /// Edge lengths (L1, L2, L3).
    pub fn lengths(&self) -> DVec3 {
        self.lengths
    }

    /// Replaces the edge lengths (the stress-controlled cell moves them).
    pub fn set_lengths(&mut self, lengths: DVec3) -> Result<(), ParamError> {
        *self = Cell::new(lengths)?;
        Ok(())
    }

    /// Volume Ω = L1 L2 L3.
    pub fn volume(&self) -> f64 {
        self.lengths.x * self.lengths.y * self.lengths.z
    }

    /// Solid fraction Φ of `n` spheres of diameter `a` in this cell.
    pub fn solid_fraction(&self, n: usize, a: f64) -> f64 {
        n as f64 * bead_volume(a) / self.volume()
    }

    /// Real position `r = L·s`.
    pub fn to_real(&self, s: DVec3) -> DVec3 {
        self.lengths * s
    }

    /// Fractional position `s = L⁻¹·r` (not wrapped).
    pub fn to_frac(&self, r: DVec3) -> DVec3 {
        r / self.lengths
    }

    /// Wraps fractional coordinates into `[0, 1)³`.
    pub fn wrap(s: DVec3) -> DVec3 {
        DVec3::new(wrap_unit(s.x), wrap_unit(s.y), wrap_unit(s.z))
    }

    /// Fractional separation reduced to its nearest image, each component in
    /// `[-1/2, 1/2]`.
    pub fn nearest_image_frac(ds: DVec3) -> DVec3 {
        ds - ds.round()
    }

    /// Real vector from bead `i` (at `s_i`) to the nearest image of bead `j`
    /// (at `s_j`): `r_ij = L·(s_j − s_i − round(s_j − s_i))`.
    ///
    /// Nearest image in fractional coordinates equals the real nearest image
    /// for a rectangular cell, because L is diagonal.
    pub fn separation(&self, s_i: DVec3, s_j: DVec3) -> DVec3 {
        self.to_real(Cell::nearest_image_frac(s_j - s_i))
    }
}

/// Volume of a sphere of diameter `a`: πa³/6.
fn bead_volume(a: f64) -> f64 {
    std::f64::consts::PI * a * a * a / 6.0
}

fn wrap_unit(x: f64) -> f64 {
    let w = x - x.floor();
    // x slightly below 0 gives x - floor(x) == 1.0 in floating point.
    if w >= 1.0 {
        0.0
    } else {
        w
    }
}
