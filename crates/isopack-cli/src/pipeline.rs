//! How each sample's pipeline runs, the options `isopack prepare` and every
//! `cargo xtask reproduce…` command share: how often a running MD stage
//! saves a checkpoint (`--checkpoint-every`), and on how many threads it
//! runs (`--md-threads`).

use std::time::Duration;

use anyhow::bail;
use clap::Args;
use isopack_prep::{Pipeline, CHECKPOINT_EVERY};

/// Most MD threads per sample accepted.
const MAX_MD_THREADS: usize = 1024;

/// The pipeline options of a command that prepares packings.
#[derive(Args, Debug, Clone)]
pub struct PipelineArgs {
    /// Wall time between two checkpoints of a running MD stage, in
    /// seconds: a run stopped (killed, timed out, preempted) and started
    /// again goes on from the last one, with the same bits as a run that
    /// never stopped. 0: at every check.
    #[arg(long, value_name = "SECONDS", default_value_t = CHECKPOINT_EVERY.as_secs_f64(),
          allow_negative_numbers = true)]
    pub checkpoint_every: f64,
    /// Threads of each sample's MD stages (besides --threads, the samples
    /// run at once): for one large packing. Results differ from one
    /// thread's at round-off, repeatably for a count, which enters the
    /// cache keys of the MD steps.
    #[arg(
        long,
        value_name = "K",
        default_value_t = 1,
        allow_negative_numbers = true
    )]
    pub md_threads: usize,
}

impl PipelineArgs {
    /// `pipeline` run as these options say; a value out of range is an
    /// error naming the option.
    pub fn apply(&self, pipeline: Pipeline) -> anyhow::Result<Pipeline> {
        let seconds = self.checkpoint_every;
        if !(seconds.is_finite() && seconds >= 0.0) {
            bail!("--checkpoint-every {seconds}: must be finite and ≥ 0 (seconds)");
        }
        if !(1..=MAX_MD_THREADS).contains(&self.md_threads) {
            bail!(
                "--md-threads {}: must be between 1 and {MAX_MD_THREADS}",
                self.md_threads
            );
        }
        Ok(pipeline
            .checkpoint_every(Duration::from_secs_f64(seconds))
            .md_threads(self.md_threads))
    }
}
