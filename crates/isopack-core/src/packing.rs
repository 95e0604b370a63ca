//! Bead arrays, contact records and the packing they make up.

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::{Cell, Material};

/// Bead state shared by the engines, as a structure of arrays (one `Vec` per
/// field, indexed by bead) so hot loops touch only the columns they use.
///
/// Units: lengths in a, velocities in a/τ, forces in a²P, torques in a³P.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Beads {
    /// Fractional positions `s_i ∈ [0,1)³` in the cell; `r_i = L·s_i`.
    pub s: Vec<DVec3>,
    /// Velocity relative to the affine cell motion, `L·ṡ_i` (the real
    /// velocity is `L·ṡ_i + L̇·s_i`, eq. 6).
    pub vel: Vec<DVec3>,
    /// Angular velocities ω_i.
    pub omega: Vec<DVec3>,
    /// Total force on each bead (contacts plus external).
    pub force: Vec<DVec3>,
    /// Total torque on each bead about its centre.
    pub torque: Vec<DVec3>,
}

impl Beads {
    /// Beads at rest at fractional positions `s` (wrapped into the cell).
    pub fn at_rest(s: Vec<DVec3>) -> Self {
        let n = s.len();
        Beads {
            s: s.into_iter().map(Cell::wrap).collect(),
            vel: vec![DVec3::ZERO; n],
            omega: vec![DVec3::ZERO; n],
            force: vec![DVec3::ZERO; n],
            torque: vec![DVec3::ZERO; n],
        }
    }

    /// Number of beads.
    pub fn len(&self) -> usize {
        self.s.len()
    }

    /// True when there are no beads.
    pub fn is_empty(&self) -> bool {
        self.s.is_empty()
    }

    /// True when every column has the same length as `s`.
    pub fn is_consistent(&self) -> bool {
        let n = self.s.len();
        self.vel.len() == n
            && self.omega.len() == n
            && self.force.len() == n
            && self.torque.len() == n
    }
}

/// One contact of a packing, as the force-carrying network sees it.
///
/// Convention: `branch` points from the centre of bead `i` to the centre of
/// the nearest image of bead `j`; the unit normal is `n = branch/|branch|`
/// and the contact force exerted by `i` on `j` is `normal_force·n +
/// tangential` (on `i`: its opposite). Normal force is repulsive when
/// positive, in units of a²P.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactRecord {
    /// First bead (i < j).
    pub i: u32,
    /// Second bead.
    pub j: u32,
    /// Centre-to-centre vector from i to j (nearest image), in a.
    pub branch: DVec3,
    /// Elastic normal force N (Hertz part only, no viscous part).
    pub normal_force: f64,
    /// Tangential force T exerted by i on j, orthogonal to the normal.
    pub tangential: DVec3,
}

impl ContactRecord {
    /// Unit normal from i to j.
    pub fn normal(&self) -> DVec3 {
        self.branch.normalize()
    }

    /// Normal deflection h = 1 − |branch|, in bead diameters (the unit of
    /// length, see [`Packing`]).
    pub fn overlap(&self) -> f64 {
        1.0 - self.branch.length()
    }
}

/// A packing: cell, equal beads, their state and the contacts with their
/// forces. This is what the engines produce, what metrics and rigidity
/// analysis read and what snapshots store.
///
/// **The bead diameter is the unit of length** (a = 1, with m = 1 and
/// P = 1 the reduced units of the whole workspace), so a packing has no
/// diameter field: every length in it — cell edges, branch vectors,
/// deflections — is in bead diameters. A field that could only ever hold 1
/// would be one more thing to check and one more way to disagree (the MD
/// engine had to refuse any other value); a packing of beads of another
/// size is this one with its lengths rescaled. Snapshots of format 1 stored
/// the diameter; `isopack-io` reads them and refuses any value but 1.
///
/// The fields are public for the engines that build packings; the contract
/// every reader may rely on is [`Packing::validate`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Packing {
    /// The periodic cell.
    pub cell: Cell,
    /// Bead state.
    pub beads: Beads,
    /// Contacts with their forces, sorted by (i, j).
    pub contacts: Vec<ContactRecord>,
    /// Contact material the packing was made with.
    pub material: Material,
}

impl Packing {
    /// Number of beads.
    pub fn n(&self) -> usize {
        self.beads.len()
    }

    /// Solid fraction Φ of the n beads of diameter 1.
    pub fn solid_fraction(&self) -> f64 {
        self.cell.solid_fraction(self.n(), 1.0)
    }
}
