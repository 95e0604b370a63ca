//! Shared types of isopack.
//!
//! What it does: defines the reduced units (bead diameter `a = 1`, bead mass
//! `m = 1`, pressure `P = 1`, hence time unit `τ = √(m/(aP)) = 1`), the
//! validated material and contact parameters (κ of eq. 21, ν, µ, ζ), the
//! periodic rectangular [`Cell`] (`r = L·s`, minimum image, volume, solid
//! fraction), the structure-of-arrays bead state [`Beads`] shared by the
//! engines, and the [`ContactRecord`]/[`Packing`] that metrics, rigidity
//! analysis and snapshots all read, with the one contract they all rely on:
//! [`Packing::validate`] and its [`PackingError`] (finite values, positions
//! in the cell, contacts sorted with `i < j < n`, branch vectors equal to
//! the nearest-image separations of Sec. II B). Lengths are in bead
//! diameters: a packing has no diameter field (see [`Packing`]).
//!
//! What it does not: no force law (that is `isopack-contact`), no dynamics, no
//! file access.
//!
//! Paper: Agnolin & Roux (2007), Sec. II A (material, eq. 21 for κ) and
//! Sec. II B (the cell and the `r_i = L·s_i` coordinates).

#[cfg(feature = "proptest")]
pub mod arbitrary;
mod cell;
mod error;
mod lattice;
mod material;
mod packing;
mod validate;

pub use cell::Cell;
pub use error::ParamError;
pub use lattice::{fcc, fcc_edge_cells};
pub use material::{Friction, GlassSi, Material};
pub use packing::{Beads, ContactRecord, Packing};
pub use validate::{PackingError, BRANCH_TOLERANCE};

/// Re-export of the vector type used throughout isopack (f64 components).
pub use glam::DVec3;
