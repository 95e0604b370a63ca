//! A hard-sphere configuration at one time, and its rescaling to unit
//! diameter for MD.

use glam::DVec3;
use isopack_core::Cell;

use crate::EdError;

/// A hard-sphere configuration synchronised to one time, as the stages after
/// event-driven dynamics read it.
#[derive(Debug, Clone, PartialEq)]
pub struct EdState {
    /// The periodic cell (lengths in the units of `diameter`).
    pub cell: Cell,
    /// Fractional positions `s ∈ [0,1)³` (`r = L·s`).
    pub positions: Vec<DVec3>,
    /// Velocities (length per time unit).
    pub velocities: Vec<DVec3>,
    /// Common bead diameter σ.
    pub diameter: f64,
    /// Time of the state.
    pub time: f64,
}

impl EdState {
    /// The same configuration in units of the bead diameter (a = σ = 1): the
    /// cell and the velocities are divided by σ, fractional positions and
    /// time are unchanged, so the MD stage can start from it directly.
    pub fn rescaled_to_unit_diameter(&self) -> Result<EdState, EdError> {
        let inv = 1.0 / self.diameter;
        Ok(EdState {
            cell: Cell::new(self.cell.lengths() * inv)?,
            positions: self.positions.clone(),
            velocities: self.velocities.iter().map(|&v| v * inv).collect(),
            diameter: 1.0,
            time: self.time,
        })
    }

    /// Solid fraction Φ = n π σ³ / (6 V).
    pub fn solid_fraction(&self) -> f64 {
        self.cell
            .solid_fraction(self.positions.len(), self.diameter)
    }
}
