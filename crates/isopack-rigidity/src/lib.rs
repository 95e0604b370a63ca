//! Rigidity analysis of granular contact networks (Agnolin & Roux 2007,
//! Sec. II C, III E 1, IV D 2–3, App. B, App. E).
//!
//! What it does: from an equilibrated [`isopack_core::Packing`], a
//! [`Selection`] of its beads (free, fixed, or excluded rattlers) and
//! contacts, and the [`isopack_contact::HertzMindlin`] stiffnesses, it builds
//! a [`Network`] and from it
//! - the rigidity matrix G, sparse, 3Nc × (6n + 3) (eqs. 9–11), or the
//!   frictionless Nc × (3n + 3) variant (eq. 20): [`rigidity_matrix`];
//! - the contact stiffness K (eqs. 12–13): [`contact_stiffness`];
//! - the constitutive stiffness K(1) = GᵀKG (eq. 18), assembled directly
//!   into a block pattern: [`constitutive_stiffness`]; the geometric
//!   stiffness K(2) (App. B): [`geometric_stiffness`];
//! - Gᵀf and the equilibrium residual of eqs. 15–16:
//!   [`internal_forces`], [`equilibrium_residual`];
//! - the floppy-mode check: K(1) with the 3 global translations and each
//!   divalent bead's rolling (Fig. 10) impeded by stated springs, factored
//!   by faer's sparse Cholesky without regularisation, the symbolic
//!   factorisation reused between calls: [`RigidityChecker`];
//! - the degrees of indeterminacy k, h (eq. 19/20) and eqs. 34–35:
//!   [`RigidityReport::mechanisms`], [`Indeterminacy`]; dense SVD
//!   references for small systems: [`dense_rank`], [`floppy_modes`];
//! - a seeded synthetic backbone of any size for benchmarks:
//!   `diluted_fcc`, behind the `workloads` feature (not production API).
//!
//! Conventions: n_ij points from i to the nearest image of j; δu is the
//! displacement of i's contact point relative to j's, in global xyz
//! components; f holds N n + T, the force exerted by i on j. The contact
//! point sits at half the centre distance from each centre (the paper's
//! R n_ij up to h/2), which makes rigid rotations exact mechanisms.
//!
//! What it does not: no rattler detection (take a mask from
//! `isopack-structure`), no dynamics, no I/O. K is the elastic (13) form:
//! sliding contacts' non-diagonal blocks (paper III) are not modelled.

mod assemble;
mod blocks;
mod check;
mod counts;
mod dense;
mod equilibrium;
mod error;
mod impede;
mod network;
#[cfg(feature = "workloads")]
mod workload;

pub use assemble::{
    constitutive_stiffness, contact_stiffness, geometric_stiffness, internal_forces,
    rigidity_matrix, SparseMatrix,
};
pub use check::{RigidityChecker, RigidityReport, Verdict};
pub use counts::Indeterminacy;
pub use dense::{dense_rank, floppy_modes, DenseRank, DEFAULT_RANK_TOLERANCE, DENSE_LIMIT};
pub use equilibrium::{equilibrium_residual, EquilibriumResidual};
pub use error::RigidityError;
pub use impede::CheckParams;
pub use network::{BeadRole, CellDofs, ContactModel, Dof, Network, Selection};
#[cfg(feature = "workloads")]
pub use workload::{diluted_fcc, DilutedFcc};
