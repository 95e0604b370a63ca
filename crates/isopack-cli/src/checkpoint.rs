//! `--checkpoint-every`: how often a running MD stage saves its state, the
//! option `isopack prepare` and every `cargo xtask reproduce…` command share.

use std::time::Duration;

use anyhow::bail;
use clap::Args;
use isopack_prep::{Pipeline, CHECKPOINT_EVERY};

/// The checkpoint option of a command that runs pipelines.
#[derive(Args, Debug, Clone)]
pub struct CheckpointArgs {
    /// Wall time between two checkpoints of a running MD stage, in
    /// seconds: a run stopped (killed, timed out, preempted) and started
    /// again goes on from the last one, with the same bits as a run that
    /// never stopped. 0: at every check.
    #[arg(long, value_name = "SECONDS", default_value_t = CHECKPOINT_EVERY.as_secs_f64(),
          allow_negative_numbers = true)]
    pub checkpoint_every: f64,
}

impl CheckpointArgs {
    /// `pipeline` with this interval; a negative or non-finite one is an
    /// error naming the option.
    pub fn apply(&self, pipeline: Pipeline) -> anyhow::Result<Pipeline> {
        let seconds = self.checkpoint_every;
        if !(seconds.is_finite() && seconds >= 0.0) {
            bail!("--checkpoint-every {seconds}: must be finite and ≥ 0 (seconds)");
        }
        Ok(pipeline.checkpoint_every(Duration::from_secs_f64(seconds)))
    }
}
