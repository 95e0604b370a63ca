//! `isopack prepare`: one of the paper's states (`--state D --n 4000`) or a
//! procedure file, for one or more seeds, through isopack-prep's cached
//! pipeline; each final packing is written as a snapshot
//! `OUT/<procedure>-<seed>.isnap` with its provenance. With `--slurm`, one
//! SLURM array task per seed into the shared `OUT/cache`, then a collect
//! job that writes every snapshot (`isopack_cli::slurm`).

use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

use anyhow::{bail, Context};
use clap::Args;
use isopack_analysis::RunProvenance;
use isopack_cli::pipeline::PipelineArgs;
use isopack_cli::slurm::{self, SlurmArgs};
use isopack_cli::Progress;
use isopack_core::Packing;
use isopack_io::{read_snapshot, write_snapshot, Provenance, Snapshot};
use isopack_prep::{Pipeline, Procedure, State, StepRecord, ENGINE_REVISION};
use rayon::prelude::*;
use serde_json::json;

use crate::output;
use crate::procedure_file::{read_procedure, set_beads, to_toml};

/// Options of `isopack prepare`.
#[derive(Args, Debug)]
pub struct PrepareArgs {
    /// A procedure file (TOML, see examples/procedures/); or give --state.
    #[arg(required_unless_present = "state", conflicts_with = "state")]
    pub procedure: Option<PathBuf>,
    /// One of the paper's states with a built-in procedure (A, D, ...).
    #[arg(long)]
    pub state: Option<String>,
    /// Beads per sample, n = 4k³ (32, 108, 256, 500, ..., 4000) [default: 4000 with --state,
    /// the file's otherwise].
    #[arg(long)]
    pub n: Option<usize>,
    /// Seed of the first sample; sample k uses seed + k.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Number of samples (seeds).
    #[arg(long, default_value_t = 1)]
    pub samples: usize,
    /// The seeds, FIRST..LAST with both ends included (`1..8`: eight
    /// samples, seeds 1 to 8); instead of --seed and --samples.
    #[arg(long, value_name = "FIRST..LAST", conflicts_with_all = ["seed", "samples"])]
    pub seeds: Option<String>,
    /// Samples run at once, one thread each [default: the machine's cores].
    #[arg(long)]
    pub threads: Option<usize>,
    /// Output directory: the snapshots, and the step cache in OUT/cache/.
    #[arg(long, required_unless_present = "print_procedure")]
    pub out: Option<PathBuf>,
    /// Time limit of each MD stage of a --state procedure, in τ.
    #[arg(long, default_value_t = 4000.0, allow_negative_numbers = true)]
    pub max_time: f64,
    /// Ignore (and replace) the cached steps of these samples, and their
    /// checkpoints.
    #[arg(long)]
    pub fresh: bool,
    /// Print the procedure as TOML (a procedure file) and stop.
    #[arg(long)]
    pub print_procedure: bool,
    #[command(flatten)]
    pub pipeline: PipelineArgs,
    #[command(flatten, next_help_heading = "SLURM")]
    pub slurm: SlurmArgs,
}

impl PrepareArgs {
    /// The seeds of every sample: `--seeds`, or `--seed` and `--samples`.
    fn all_seeds(&self) -> anyhow::Result<Vec<u64>> {
        let (first, count) = match &self.seeds {
            Some(range) => seed_range(range)?,
            None => (self.seed, self.samples as u64),
        };
        if count == 0 {
            bail!("--samples must be at least 1");
        }
        if first.checked_add(count - 1).is_none() {
            bail!(
                "--seed {first}: the last sample's seed (seed + {}) overflows u64",
                count - 1
            );
        }
        Ok((0..count).map(|k| first + k).collect())
    }
}

/// `FIRST..LAST` (both included) as the first seed and the count.
fn seed_range(text: &str) -> anyhow::Result<(u64, u64)> {
    let bad = || anyhow::anyhow!("--seeds {text}: expected FIRST..LAST, e.g. 1..8 (seeds 1 to 8)");
    let (first, last) = text.split_once("..").ok_or_else(bad)?;
    let parse = |s: &str| s.trim().parse::<u64>().map_err(|_| bad());
    let (first, last) = (parse(first)?, parse(last)?);
    if last < first {
        bail!("--seeds {text}: the last seed is below the first");
    }
    let count = (last - first).checked_add(1).ok_or_else(bad)?;
    Ok((first, count))
}

/// Runs `isopack prepare`.
pub fn run(args: &PrepareArgs) -> anyhow::Result<()> {
    let procedure = procedure(args)?;
    if args.print_procedure {
        let origin = match &args.state {
            Some(s) => format!("the paper's state {s}"),
            None => "a procedure file".into(),
        };
        return output::line(to_toml(&procedure, &origin)?.trim_end());
    }
    let Some(out) = &args.out else {
        bail!("--out DIR is required");
    };
    let mut seeds = args.all_seeds()?;
    std::fs::create_dir_all(out).with_context(|| format!("cannot create `{}`", out.display()))?;
    let pipeline = args.pipeline.apply(Pipeline::new(out.join("cache")))?;
    args.slurm.check_md_threads(args.pipeline.md_threads)?;
    if let Some(k) = args.slurm.sample(seeds.len())? {
        seeds = vec![seeds[k]];
    }
    for &seed in &seeds {
        prune_cache(&pipeline, &procedure, seed, args.fresh)?;
    }
    if args.slurm.submits() {
        // `--fresh` has emptied every sample's cache here, once: the jobs
        // must not repeat it (the collect job would rebuild every step).
        let array = slurm::Array {
            out,
            samples: seeds.len(),
            collects: "every snapshot",
            done_here: &["--fresh"],
        };
        return output::line(&slurm::submit(&args.slurm, &array)?);
    }
    let threads = args
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |p| p.get()));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.clamp(1, seeds.len()))
        .build()?;
    let label = |seed: u64| format!("{}-{seed}", procedure.name);
    let progress = Progress::new(seeds.iter().map(|&s| label(s)));
    let results: Vec<anyhow::Result<String>> = pool.install(|| {
        seeds
            .par_iter()
            .map(|&seed| {
                let line = progress.line(&label(seed)).context("no progress line")?;
                let (packing, records) = pipeline
                    .run(&procedure, seed, &mut |e| line.event(&e))
                    .with_context(|| format!("procedure {}, seed {seed}", procedure.name))?;
                line.finish();
                finish(out, &procedure, seed, packing, &records)
            })
            .collect()
    });
    progress.clear();
    for r in results {
        output::line(&r?)?;
    }
    Ok(())
}

fn procedure(args: &PrepareArgs) -> anyhow::Result<Procedure> {
    match (&args.procedure, &args.state) {
        (Some(path), _) => {
            let mut p = read_procedure(path)?;
            if let Some(n) = args.n {
                if !set_beads(&mut p, n) {
                    bail!(
                        "--n: procedure `{}` has no gas step to set the bead count of",
                        p.name
                    );
                }
                p.validate().context("--n")?;
            }
            Ok(p)
        }
        (None, Some(state)) => {
            let state: State = state.parse().map_err(anyhow::Error::msg)?;
            let p = Procedure::for_state(state, args.n.unwrap_or(4000), args.max_time)?;
            p.validate().context("--n or --max-time")?;
            Ok(p)
        }
        (None, None) => bail!("give a procedure file or --state"),
    }
}

/// Before a run: with `fresh`, removes this sample's cached steps; without,
/// removes (with a warning) each cached step that does not read back, so
/// the pipeline rebuilds it instead of failing.
fn prune_cache(
    pipeline: &Pipeline,
    procedure: &Procedure,
    seed: u64,
    fresh: bool,
) -> anyhow::Result<()> {
    let mut parent = None;
    for step in &procedure.steps {
        let key = pipeline.key(parent, seed, step)?;
        parent = Some(key);
        let checkpoint = pipeline.checkpoint_path(step, key);
        if fresh && checkpoint.exists() {
            remove(&checkpoint)?;
        }
        let path = pipeline.snapshot_path(step, key);
        if !path.exists() {
            continue;
        }
        let stale = if fresh {
            true
        } else if let Err(e) = read_snapshot(&path) {
            output::warn(&format!("{e}: rebuilding this step"));
            true
        } else {
            false
        };
        if stale {
            remove(&path)?;
        }
    }
    Ok(())
}

fn remove(path: &Path) -> anyhow::Result<()> {
    std::fs::remove_file(path).with_context(|| format!("cannot remove `{}`", path.display()))
}

/// The source tree's git revision, `-dirty` with uncommitted changes, when
/// git can tell (not for an installed binary).
fn git_revision() -> Option<String> {
    let run = RunProvenance::capture(Vec::new(), ENGINE_REVISION);
    let dirty = if run.git_dirty == Some(true) {
        "-dirty"
    } else {
        ""
    };
    run.git_revision.map(|r| format!("{r}{dirty}"))
}

/// A procedure name as a file name: `A'` → `Ap`, other characters that
/// are not letters, digits, `-` or `_` → `_`.
fn file_stem(name: &str) -> String {
    name.chars()
        .map(|c| match c {
            '\'' => 'p',
            c if c.is_ascii_alphanumeric() || c == '-' || c == '_' => c,
            _ => '_',
        })
        .collect()
}

/// Writes the final snapshot and says what was made.
fn finish(
    out: &Path,
    procedure: &Procedure,
    seed: u64,
    packing: Packing,
    records: &[StepRecord],
) -> anyhow::Result<String> {
    let last = records.last().context("the procedure has no step")?;
    let parameters = json!({ "procedure": procedure, "steps": records });
    let mut provenance = Provenance::new(&procedure.name, last.step.name(), seed, &parameters)?;
    provenance.parent = Some(last.key.clone());
    provenance.created_unix_s = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .ok()
        .map(|d| d.as_secs());
    provenance.git_revision = git_revision();
    let path = out.join(format!("{}-{seed}.isnap", file_stem(&procedure.name)));
    let summary = format!(
        "{}-{seed}: n = {}, Φ = {:.4}, {} contacts; {}: {} → {}",
        procedure.name,
        packing.n(),
        packing.solid_fraction(),
        packing.contacts.len(),
        last.step.name(),
        last.outcome,
        path.display()
    );
    write_snapshot(
        &path,
        &Snapshot {
            packing,
            provenance,
        },
    )?;
    Ok(summary)
}

#[cfg(test)]
mod tests {
    use super::file_stem;

    #[test]
    fn procedure_names_become_safe_file_stems() {
        assert_eq!(file_stem("A'"), "Ap");
        assert_eq!(file_stem("D-µ0.1"), "D-_0_1");
        assert_eq!(file_stem("../x"), "___x");
    }
}
