//! Tests of the `isopack` binary, run as a user runs it: every subcommand,
//! and bad input with the message each gets (never a panic).

mod analyse;
mod bad_input;
mod common;
mod export;
mod info;
mod prepare;
mod procedure_edges;
mod python;
mod slurm;
mod slurm_jobs;
