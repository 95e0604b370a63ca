//! isopack: preparation and analysis of model isotropic granular packings
//! (Agnolin & Roux 2007, *Internal states of model isotropic granular
//! packings I*).
//!
//! This facade re-exports the workspace's single-purpose crates under short
//! names, so a user script needs one dependency. It adds no code of its own;
//! the cross-crate test suites live in this package's `tests/`.
//!
//! - [`types`]: reduced units, `Material`, `Cell`, `Beads`, `Packing`, FCC.
//! - [`contact`]: the Hertz–Mindlin law (eqs. 1–5, App. A–B).
//! - [`neighbors`]: Verlet lists in a deforming periodic cell.
//! - [`md`]: stress-controlled molecular dynamics (eqs. 6–8, 23).
//! - [`ed`]: event-driven hard spheres: melting, mixing, LS compression.
//! - [`structure`]: rattlers, coordination, force moments, g(r), Q6.
//! - [`rigidity`]: rigidity and stiffness matrices, floppy modes, h and k.
//! - [`io`]: snapshots and LAMMPS dumps.
//! - [`prep`]: the paper's preparation procedures as cached steps.
//! - [`analysis`]: packing → backbone → metrics → rigidity, the paper's
//!   reference values, Table IV.
//! - [`simd`]: the instruction levels of the kernels (`ISOPACK_SIMD`).

pub use isopack_analysis as analysis;
pub use isopack_contact as contact;
pub use isopack_core as types;
pub use isopack_ed as ed;
pub use isopack_io as io;
pub use isopack_md as md;
pub use isopack_neighbors as neighbors;
pub use isopack_prep as prep;
pub use isopack_rigidity as rigidity;
pub use isopack_simd as simd;
pub use isopack_structure as structure;
