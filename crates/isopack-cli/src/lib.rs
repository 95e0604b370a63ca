//! The library half of isopack-cli: what the `isopack` binary and `cargo
//! xtask reproduce…` share, so both show a running preparation the same
//! way and both run on SLURM the same way.
//!
//! What it does: [`Progress`] keeps one [`Line`] per sample and turns
//! isopack-prep's pipeline [`Event`](isopack_prep::Event)s into words and
//! units (step k of K, simulated time τ, Φ, z, largest net force, stress
//! error, kinetic energy, inertia number I of eq. 23) with an estimate of
//! the wall time left; indicatif bars on a terminal, plain lines otherwise.
//! The estimate follows the distance to the equilibrium criteria of
//! Sec. III B 2 and IV B (`eta.rs` says what it assumes). [`slurm`]
//! turns a command over independent samples into an sbatch job array
//! (one task per sample, `--sample K`) and a collect job after it: the
//! scripts in `DIR/slurm/` (issue 18). [`pipeline`] holds the options
//! of how each sample's pipeline runs (checkpoints, MD threads).
//!
//! What it does not: no subcommand (those live in the binary, `main.rs`),
//! no files but the SLURM scripts and the binary copy they run, nothing
//! printed but the progress on standard error (`slurm::submit` returns its
//! message for the command to print).

mod eta;
pub mod pipeline;
mod progress;
pub mod slurm;

pub use progress::{Line, Progress};
