//! The stated stiffnesses that remove the mechanisms the check must not
//! count: the 3 global translations (Sec. II C 2, k0 = 3) and the free
//! rolling of each divalent bead about the line through its two contact
//! points (Fig. 10, App. E).

use glam::DVec3;

use crate::network::{ContactModel, Network};
use crate::RigidityError;

/// Stiffnesses and tolerances of the floppy-mode check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CheckParams {
    /// Spring holding the translation of one bead (the anchor), as a
    /// multiple of the mean contact K_N. Used only when no bead is fixed.
    pub anchor_stiffness: f64,
    /// Spring along each divalent bead's rolling mode (unit-normalised over
    /// its 6 degrees of freedom), as a multiple of the mean K_N. Frictional
    /// model only.
    pub rolling_stiffness: f64,
    /// A Cholesky pivot `L_kk²` below `pivot_tolerance · A_kk` counts as a
    /// floppy mode (round-off turns exact zeros into tiny positive pivots).
    /// No regularisation is ever applied.
    pub pivot_tolerance: f64,
    /// Threads for faer's numeric factorisation (1 = sequential).
    pub threads: usize,
}

impl Default for CheckParams {
    fn default() -> Self {
        CheckParams {
            anchor_stiffness: 1.0,
            rolling_stiffness: 1.0,
            pivot_tolerance: 1e-10,
            threads: 1,
        }
    }
}

impl CheckParams {
    pub(crate) fn validate(&self) -> Result<(), RigidityError> {
        let positive = |field, value: f64| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(RigidityError::Param {
                    field,
                    value,
                    reason: "must be finite and > 0",
                })
            }
        };
        positive("anchor_stiffness", self.anchor_stiffness)?;
        positive("rolling_stiffness", self.rolling_stiffness)?;
        if !(self.pivot_tolerance >= 0.0 && self.pivot_tolerance < 1.0) {
            return Err(RigidityError::Param {
                field: "pivot_tolerance",
                value: self.pivot_tolerance,
                reason: "must lie in [0, 1)",
            });
        }
        if self.threads == 0 {
            return Err(RigidityError::Param {
                field: "threads",
                value: 0.0,
                reason: "must be at least 1",
            });
        }
        Ok(())
    }
}

/// A rank-one spring `k m⊗m` on the degrees of freedom of one free bead.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct BeadSpring {
    /// Free-bead index.
    pub(crate) bead: usize,
    /// Unit vector over the bead's d degrees of freedom (first d entries).
    pub(crate) mode: [f64; 6],
    /// Stiffness, in aP.
    pub(crate) stiffness: f64,
}

/// All springs the check adds, with the mechanisms they remove.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Impedances {
    pub(crate) springs: Vec<BeadSpring>,
    /// Free-bead index of the anchored bead.
    pub(crate) anchor: Option<usize>,
    /// Free-bead indices of the divalent beads whose rolling is impeded.
    pub(crate) divalent: Vec<usize>,
}

impl Impedances {
    pub(crate) fn new(net: &Network, params: &CheckParams) -> Self {
        let scale = net.mean_normal_stiffness();
        let counts = net.contact_counts();
        let mut springs = Vec::new();
        let anchor = (!net.has_fixed_beads() && !counts.is_empty())
            .then(|| counts.iter().position(|&z| z >= 3).unwrap_or(0));
        if let Some(bead) = anchor {
            for axis in 0..3 {
                let mut mode = [0.0; 6];
                mode[axis] = 1.0;
                springs.push(BeadSpring {
                    bead,
                    mode,
                    stiffness: params.anchor_stiffness * scale,
                });
            }
        }
        let mut divalent = Vec::new();
        if net.model == ContactModel::Frictional {
            for (bead, points) in contact_points(net).iter().enumerate() {
                if let [p1, p2] = points[..] {
                    springs.push(BeadSpring {
                        bead,
                        mode: rolling_mode(p1, p2),
                        stiffness: params.rolling_stiffness * scale,
                    });
                    divalent.push(bead);
                }
            }
        }
        Impedances {
            springs,
            anchor,
            divalent,
        }
    }
}

/// Contact points of each free bead relative to its centre.
fn contact_points(net: &Network) -> Vec<Vec<DVec3>> {
    let mut points = vec![Vec::new(); net.free.len()];
    for c in &net.contacts {
        let arm = c.lever() * c.normal;
        if let Some(i) = c.i {
            points[i].push(arm);
        }
        if let Some(j) = c.j {
            points[j].push(-arm);
        }
    }
    points
}

/// Unit rolling mode of a bead touching at `p1`, `p2` (relative to its
/// centre): rotation about the axis through both contact points, so neither
/// material contact point moves (eqs. E1–E2). Returns (ũ, Δθ) normalised.
fn rolling_mode(p1: DVec3, p2: DVec3) -> [f64; 6] {
    let axis = (p2 - p1).try_normalize().unwrap_or_else(|| p1.normalize());
    let translation = -axis.cross(p1);
    let norm = (1.0 + translation.length_squared()).sqrt();
    let u = translation / norm;
    let t = axis / norm;
    [u.x, u.y, u.z, t.x, t.y, t.z]
}
