//! The preparation procedures of Agnolin & Roux (2007), Sec. III B 2 and
//! IV B, as chains of cached, resumable, reproducible steps.
//!
//! What it does: a [`Procedure`] is a list of [`Step`]s (melt an FCC crystal
//! into a gas with event-driven dynamics, compress with stress-controlled MD
//! to equilibrium, ...). Each step is a pure function of its parameters, the
//! sample seed and its input packing; [`Pipeline::run`] names each step's
//! output by a hash of that whole chain and keeps it in a cache directory as
//! a snapshot, so a pipeline that is stopped resumes from the last finished
//! step and a finished step is never redone.
//!
//! States implemented: the gas; A (µ = 0, κ = 39000, Sec. III B 2); D
//! (µ = 0.3, κ = 181000, I ≤ 1e-3, Sec. IV B). Adding B, C, A' or Z is a new
//! [`Step`] variant (lower µ, dilate and mix, LS compression) and a new
//! procedure constructor.
//!
//! What it does not: no analysis of the packings (isopack-structure), no
//! printing. Files are touched only through isopack-io, in the cache
//! directory. A step interrupted in the middle is redone from its start.

mod cache;
mod error;
mod procedure;
mod run;

pub use cache::{step_key, ENGINE_REVISION};
pub use error::PrepError;
pub use procedure::{Procedure, State, Step};
pub use run::{Event, Pipeline, StepOutcome, StepRecord};
