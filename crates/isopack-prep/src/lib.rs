//! The preparation procedures of Agnolin & Roux (2007), Sec. III B 2, IV B
//! and IV D 6, as chains of cached, resumable, reproducible steps.
//!
//! What it does: a [`Procedure`] is a list of [`Step`]s (melt an FCC crystal
//! into a gas with event-driven dynamics, grow it by Lubachevsky–Stillinger,
//! lower µ, dilate and mix, compress with stress-controlled MD to
//! equilibrium). Each step is a pure function of its parameters, the sample
//! seed and its input packing; [`Pipeline::run`] names each step's output by
//! a hash of that whole chain and keeps it in a cache directory as a
//! snapshot, so a pipeline that is stopped resumes from the last finished
//! step and a finished step is never redone. A compression also saves a
//! checkpoint of its run beside them every few minutes
//! ([`Pipeline::checkpoint_every`]), so a step stopped in the middle goes
//! on from its last checkpoint, with the bits of a run that never stopped;
//! one stopped by its time limit keeps its last check before the limit
//! ([`Pipeline::limit_checkpoint_path`]), so the same step given a later
//! limit goes on from there instead of from its start.
//! [`Pipeline::md_threads`] runs the MD steps on several threads (for one
//! large packing); the count then enters their keys ([`Pipeline::key`]).
//!
//! States ([`State`]), with κ of eq. 21 and the inertia-number cap of
//! eq. 23:
//! - A: gas → MD, µ = 0, 10 kPa (κ ≃ 39000), no cap (Sec. III B 2);
//! - A': gas → LS growth from Φ = 0.45 to 0.61 at 1e-2 of the r.m.s.
//!   velocity → MD as A (Sec. III B 2);
//! - B: D's packing → µ lowered to 0.02, tangential forces projected onto
//!   the new cone ([`lower_friction`]) → MD at 1 kPa, I ≤ 1e-4 (Sec. IV B 2);
//! - C: A's packing → coordinates × 1.005 ([`dilate`]) → 50 elastic
//!   collisions per bead at constant volume → MD, µ = 0.3, 10 kPa, no cap
//!   (Sec. IV B 3);
//! - D: gas → MD, µ = 0.3, 1 kPa (κ ≃ 181000), I ≤ 1e-3 (Sec. IV B);
//! - Z: gas → MD as D with µ = ∞ (Sec. IV D 6).
//!
//! Every MD stage runs to the equilibrium criteria of Sec. III B 2 / IV B.
//! B and C start with D's and A's steps, so their cache keys chain from the
//! same entries and a run building both builds D (or A) once.
//!
//! Example: the procedure of state D, and B beginning with D's own steps
//! (so building both builds D's once):
//!
//! ```
//! use isopack_prep::{Procedure, State, Step};
//!
//! let d = Procedure::for_state(State::D, 4000, 4000.0)?;
//! let [Step::Gas { n, phi, .. }, Step::Compress { material, max_inertia_number, .. }] = &d.steps[..] else {
//!     panic!("D is gas → compress: {:?}", d.steps);
//! };
//! assert_eq!((*n, *phi), (4000, 0.45));
//! // Glass at 1 kPa (eq. 21): κ ≃ 181000; µ = 0.3; I ≤ 1e-3 (eq. 23).
//! assert!((material.kappa() - 180_871.9).abs() < 0.1);
//! assert_eq!(material.friction().mu(), 0.3);
//! assert_eq!(*max_inertia_number, Some(1e-3));
//! d.validate()?;
//!
//! let b = Procedure::for_state(State::B, 4000, 4000.0)?;
//! assert_eq!(b.steps[..2], d.steps[..]);
//! assert!(matches!(b.steps[2], Step::LowerFriction { .. }));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! What it does not: no analysis of the packings (isopack-structure), no
//! printing. Files are touched only through isopack-io, in the cache
//! directory. The event-driven steps (melting, LS growth, mixing) are not
//! checkpointed: interrupted, they are redone from their start.

mod cache;
mod error;
mod mechanism;
mod outcome;
mod procedure;
mod run;
mod state;
mod steps;
mod transform;
mod validate;
mod variants;

pub use cache::{step_key, ENGINE_REVISION};
pub use error::PrepError;
pub use mechanism::{
    free_rolling, run_mechanism, ContactSet, FreeRolling, Mechanism, MechanismRun, MechanismTest,
    TrajectoryPoint, Verdict, CENTRIFUGAL_RATIO, RELEASE_RATIO,
};
pub use outcome::{Collisions, LsInterval, StepOutcome};
pub use procedure::{Procedure, Quench, Step};
pub use run::{Event, Pipeline, StepRecord, CHECKPOINT_EVERY};
pub use state::State;
pub use steps::{checkpoint_packing, is_checkpoint_file};
pub use transform::{dilate, in_pressure_units, lower_friction};
pub use variants::DVariant;
