//! Faults of a whole reproduction, end to end through the `xtask` binary:
//! SIGKILL at random moments (`kill`), a full or read-only file system
//! (`disk`, needs root for `mount -t tmpfs`; skipped with a message
//! otherwise), two processes sharing one output folder (`shared`), thread
//! counts and SIMD levels (`determinism`), bad option values (`options`),
//! and SLURM array tasks cancelled and resubmitted (`slurm`, needs
//! `sbatch`; skipped with a message otherwise). Every run is compared with one uninterrupted reference run:
//! same files, same bytes, except the wall-clock lines.
//!
//! The size is `ISOPACK_FAULTS_N` beads (default 108) with a time limit of
//! `ISOPACK_FAULTS_MAX_TIME` τ (default 20) per compression; the recorded
//! long run of docs/RELIABILITY.md sets them to 4000 and 40.

mod common;
mod determinism;
mod disk;
mod kill;
mod options;
mod shared;
mod slurm;
// The SLURM test tools, shared with isopack-cli's test of `prepare --slurm`.
#[path = "../../../crates/isopack-cli/tests/it/slurm_jobs.rs"]
mod slurm_jobs;
