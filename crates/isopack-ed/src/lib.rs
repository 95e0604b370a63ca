//! Event-driven dynamics of elastic hard spheres (issue 7).
//!
//! What it does: advances n equal hard spheres in a periodic rectangular
//! cell from collision to collision, exactly (no time step, no overlap), for
//! the three hard-sphere stages of Agnolin & Roux (2007):
//! - melting an FCC crystal at Φ = 0.45 into a granular gas (Sec. III B 2),
//!   [`HardSpheres::melt`], judged by the FCC order parameter
//!   [`fcc_order_parameter`];
//! - the constant-volume "mixing" of the C samples, 50 collisions per bead
//!   (Sec. IV B 3), [`HardSpheres::run_collisions_per_bead`];
//! - Lubachevsky–Stillinger compression of the A' samples from Φ = 0.45 to
//!   0.61 (Sec. III B 2–3), [`HardSpheres::ls_compress`], with diameters
//!   growing linearly in time and the LS rule `v_n → 2g − v_n`.
//!
//! Observables: collisions, Φ, pressure from the collisional virial
//! ([`RunReport`]). [`HardSpheres::state`] gives the configuration at one
//! time, and [`EdState::rescaled_to_unit_diameter`] the input of the MD
//! stage (a = 1).
//!
//! How: delayed per-bead states (each bead carries its own time), one
//! scheduled event per bead in Paul's bucketed calendar (a heap for the
//! current bucket, unsorted lists for the near window, an overflow list),
//! invalidation by per-bead collision counters (an invalidated event is
//! replaced by the runner-up of the same prediction when that one is still
//! valid), a neighbour list's collision delays computed as columns in one
//! vectorised loop, neighbour lists around
//! per-bead shell centres (reach 1.5σ) rebuilt only when a bead leaves its
//! shell, so no cell-crossing events (Smallenburg, Eur. Phys. J. E 45 (2022)
//! 22). Prediction is overlap-safe: a touching or slightly overlapping pair
//! collides at once if it approaches, never if it recedes (Donev, Torquato &
//! Stillinger, J. Comput. Phys. 202 (2005) 737).
//!
//! ```
//! use isopack_ed::{HardSpheres, Thermal};
//!
//! // 32 hard spheres from FCC at Φ = 0.45, kT = 1: elastic collisions
//! // conserve the kinetic energy and the (zero) total momentum.
//! let mut gas = HardSpheres::fcc(2, 0.45, Thermal { temperature: 1.0, seed: 7 }).unwrap();
//! let energy = gas.kinetic_energy();
//! let report = gas.run_collisions_per_bead(20.0).unwrap();
//! assert!(report.collisions >= 320);
//! assert!((gas.kinetic_energy() - energy).abs() < 1e-10 * energy);
//! assert!(gas.momentum().length() < 1e-10);
//! ```
//!
//! What it does not: no soft contacts, friction or rotation (that is
//! `isopack-md`), no polydispersity, no deforming cell, no file access.
//! Bead mass is 1; lengths are in the units of the cell given.

mod calendar;
mod engine;
mod error;
mod measure;
mod modes;
mod neighbours;
mod order;
mod pairs;
mod periodic;
mod predict;
mod state;
mod velocities;

pub use engine::HardSpheres;
pub use error::EdError;
pub use measure::RunReport;
pub use modes::{LsParams, LsReport, MeltParams, MeltReport, PhiInterval};
pub use order::fcc_order_parameter;
pub use predict::{collision_impulse, pair_collision_delay, shell_exit_delay};
pub use state::EdState;
pub use velocities::{maxwell_boltzmann, Thermal};
