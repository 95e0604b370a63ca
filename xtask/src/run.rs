//! The run options every reproduce command shares (`reproduce-table-iv`,
//! `reproduce`, `reproduce-table-iii`): bead count, samples, seeds,
//! threads, output folder, time limit and the SLURM options, one struct
//! flattened into each so that all have the same options with the same
//! help; and their checks before any work, each bad value an error naming
//! the option, never a clamp, an overflow or an allocation the machine
//! cannot make.

use std::path::PathBuf;

use anyhow::bail;
use clap::Args;
use isopack_analysis::RunProvenance;
use isopack_cli::pipeline::PipelineArgs;
use isopack_cli::slurm::{self, SlurmArgs};
use isopack_core::fcc_edge_cells;
use isopack_prep::ENGINE_REVISION;

/// Largest FCC edge k accepted (n = 4k³ ≤ 4·10⁶ beads: a few GB).
const MAX_EDGE_CELLS: usize = 100;
/// Most samples per state accepted.
const MAX_SAMPLES: usize = 10_000;
/// Most sample threads accepted.
const MAX_THREADS: usize = 1024;

/// Options of every reproduce command. `reproduce-table-iii` changes only
/// the default of `--n` (and its help).
#[derive(Args, Debug, Clone)]
pub struct RunArgs {
    /// Beads per sample (n = 4k³). The default fits a 2-core machine in
    /// about ten minutes.
    #[arg(long, default_value_t = 4000, allow_negative_numbers = true)]
    pub n: usize,
    /// Samples per state (Table III: per row).
    #[arg(long, default_value_t = 2, allow_negative_numbers = true)]
    pub samples: usize,
    /// The paper's size: n = 4000, 5 samples (overrides --n and --samples).
    #[arg(long)]
    pub full: bool,
    /// Output directory (tables, dumps, and the step cache in `cache/`,
    /// shared by every reproduce command given the same directory).
    #[arg(long, default_value = "target/reproduce")]
    pub out: PathBuf,
    /// Seed of the first sample; sample k uses seed + k.
    #[arg(long, default_value_t = 1, allow_negative_numbers = true)]
    pub seed: u64,
    /// Samples run at once (one thread each); default: the machine's cores.
    #[arg(long, allow_negative_numbers = true)]
    pub threads: Option<usize>,
    /// Time limit of each MD compression, in τ.
    #[arg(long, default_value_t = 4000.0, allow_negative_numbers = true)]
    pub max_time: f64,
    #[command(flatten)]
    pub pipeline: PipelineArgs,
    #[command(flatten, next_help_heading = "SLURM")]
    pub slurm: Box<SlurmArgs>,
}

impl RunArgs {
    /// Beads per sample and samples per state (`--full`: 4000 and 5).
    pub fn size(&self) -> (usize, usize) {
        if self.full {
            (4000, 5)
        } else {
            (self.n, self.samples)
        }
    }

    /// The run's provenance: its seeds and the engine revision.
    pub fn provenance(&self) -> RunProvenance {
        let (_, samples) = self.size();
        let seeds: Vec<u64> = (0..samples).map(|k| self.seed + k as u64).collect();
        RunProvenance::capture(seeds, ENGINE_REVISION)
    }

    /// `--sample K`, checked against the run's samples: the one sample an
    /// array task builds (then no table is written).
    pub fn only_sample(&self) -> anyhow::Result<Option<usize>> {
        self.slurm.sample(self.size().1)
    }

    /// With `--slurm` or `--slurm-dry-run`: writes (and submits) the job
    /// array and its collect job, which writes `collects`, prints what was
    /// done and returns true; otherwise false.
    pub fn submitted(&self, collects: &str) -> anyhow::Result<bool> {
        if !self.slurm.submits() {
            return Ok(false);
        }
        self.slurm.check_md_threads(self.pipeline.md_threads)?;
        let array = slurm::Array {
            out: &self.out,
            samples: self.size().1,
            collects,
            done_here: &[],
        };
        let message = slurm::submit(&self.slurm, &array)?;
        crate::stdout::line(format_args!("{message}"))?;
        Ok(true)
    }

    /// Checks `--n`, `--samples`, `--threads`, `--seed` and `--max-time`
    /// (with `n` and `samples` as `--full` sets them).
    pub fn check(&self) -> anyhow::Result<()> {
        let (n, samples) = self.size();
        match fcc_edge_cells(n) {
            None => bail!(
                "--n {n}: the FCC start needs n = 4k³ (108, 256, 500, 864, 1372, 2048, 2916, 4000, ...)"
            ),
            Some(k) if k > MAX_EDGE_CELLS => {
                bail!(
                    "--n {n}: at most 4·{MAX_EDGE_CELLS}³ = {} beads",
                    4 * MAX_EDGE_CELLS.pow(3)
                )
            }
            Some(_) => {}
        }
        if samples == 0 || samples > MAX_SAMPLES {
            bail!("--samples {samples}: must be between 1 and {MAX_SAMPLES}");
        }
        if let Some(t) = self.threads {
            if t == 0 || t > MAX_THREADS {
                bail!("--threads {t}: must be between 1 and {MAX_THREADS}");
            }
        }
        if self.seed.checked_add(samples as u64 - 1).is_none() {
            bail!(
                "--seed {}: the last sample's seed (seed + {}) overflows u64",
                self.seed,
                samples - 1
            );
        }
        if !(self.max_time.is_finite() && self.max_time > 0.0) {
            bail!(
                "--max-time {}: must be finite and > 0 (in τ)",
                self.max_time
            );
        }
        Ok(())
    }
}
