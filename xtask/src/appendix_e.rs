//! Appendix E and Fig. 12 (issue 16): the stability tests of divalent
//! mechanisms in D at 1 kPa and 10 kPa (D compressed quasi-statically,
//! Table III's row "QS from 1 kPa").
//!
//! Each pressure's samples come through the one cached pipeline; in each,
//! the divalent backbone beads are ranked by their contact force ‖F_ij‖,
//! and the tests take the largest, one sample after the other (the first
//! of each sample, then the second, …) up to [`TESTS_PER_PRESSURE`]. Each
//! test runs [`isopack_prep::run_mechanism`] twice, with every pair
//! allowed to touch and with only the pre-existing contacts. A test's
//! result is cached in `DIR/appendix-e/` under its packing's cache key and
//! its parameters, so a stopped run resumes; after every finished test the
//! counts (`DIR/appendix-e.json`, `.md`) and Fig. 12 are rewritten from
//! what is done, each marked with its number of tests.

mod report;
#[cfg(test)]
mod tests;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use anyhow::Context;
use isopack_cli::pipeline::PipelineArgs;
use isopack_core::Packing;
use isopack_md::MdParams;
use isopack_prep::{
    free_rolling, run_mechanism, ContactSet, Mechanism, MechanismRun, MechanismTest, Procedure,
    State,
};
use isopack_structure::{Backbone, Threshold};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::run::RunArgs;

/// Tests per pressure by default (the paper: 10).
pub const TESTS_PER_PRESSURE: usize = 10;
/// Duration of a test by default, in turns 2π/ω0. The paper's stable
/// beads "turn several times"; at n = 4000 one pre-existing network of ten
/// at 1 kPa broke only after 1.4 turns (docs/RESULTS.md), so one turn is
/// too short to call a test stable.
pub const TURNS: f64 = 3.0;

/// Options of `cargo xtask appendix-e` (what `reproduce --figure 12` runs
/// with the defaults), for a shorter or smaller set of tests.
#[derive(clap::Args, Debug)]
pub struct AppendixEArgs {
    /// Mechanisms tested per pressure (each with both contact sets).
    #[arg(long, default_value_t = TESTS_PER_PRESSURE, allow_negative_numbers = true)]
    tests: usize,
    /// Longest duration of a test, in turns 2π/ω0.
    #[arg(long, default_value_t = TURNS, allow_negative_numbers = true)]
    turns: f64,
    /// The run options (`--samples` per pressure; `--threads`: tests run
    /// at once). The tests run on this machine: the SLURM options are
    /// refused.
    #[command(flatten)]
    run: RunArgs,
}

/// `cargo xtask appendix-e`: the tests, counts and Fig. 12.
pub fn run(args: AppendixEArgs) -> anyhow::Result<()> {
    args.run.check()?;
    if args.run.slurm.submits() || args.run.only_sample()?.is_some() {
        anyhow::bail!(
            "appendix-e runs its tests on this machine: --slurm and --sample do not apply"
        );
    }
    if args.tests == 0 {
        anyhow::bail!("--tests must be at least 1");
    }
    if !(args.turns.is_finite() && args.turns > 0.0) {
        anyhow::bail!("--turns {}: a positive, finite number of turns", args.turns);
    }
    let (n, samples) = args.run.size();
    let md = write(&Options {
        out: &args.run.out,
        n,
        samples,
        seed: args.run.seed,
        max_time: args.run.max_time,
        threads: args.run.threads,
        pipeline: &args.run.pipeline,
        tests: args.tests,
        turns: args.turns,
    })?;
    crate::stdout::line(format_args!("{md}"))
}
/// Observations per turn (the points of Fig. 12).
pub const POINTS_PER_TURN: usize = 200;

/// What the tests need of the reproduction's options.
pub struct Options<'a> {
    /// Output directory (its `cache/` is the pipeline's).
    pub out: &'a Path,
    /// Beads per sample.
    pub n: usize,
    /// Samples per pressure.
    pub samples: usize,
    /// Seed of the first sample.
    pub seed: u64,
    /// Time limit of each MD compression, in τ (part of the steps' keys).
    pub max_time: f64,
    /// Tests run at once; default the machine's cores.
    pub threads: Option<usize>,
    /// How often the compressions checkpoint.
    pub pipeline: &'a PipelineArgs,
    /// Mechanisms tested per pressure.
    pub tests: usize,
    /// Longest duration of a test, in turns 2π/ω0.
    pub turns: f64,
}

/// A pressure of the tests: D at 1 kPa, or D compressed to 10 kPa.
struct Level {
    /// "1 kPa".
    label: &'static str,
    /// File-name part: "1kpa".
    stem: &'static str,
    procedure: Procedure,
}

fn levels(n: usize, max_time: f64) -> anyhow::Result<Vec<Level>> {
    Ok(vec![
        Level {
            label: "1 kPa",
            stem: "1kpa",
            procedure: Procedure::for_state(State::D, n, max_time)?,
        },
        Level {
            label: "10 kPa",
            stem: "10kpa",
            procedure: Procedure::d_quasistatic(n, max_time, 1e4)?,
        },
    ])
}

/// One finished sample of a level, ready for tests.
struct Prepared {
    level: usize,
    index: usize,
    packing: Packing,
    /// Cache key of its last step (names the packing in test caches).
    key: String,
    /// Its last compression's MD parameters.
    params: MdParams,
}

/// One test: a mechanism of a sample, run with one contact set.
#[derive(Clone)]
struct Job {
    /// Index into the prepared samples.
    sample: usize,
    /// Rank of the mechanism among its level's tests (0 = first chosen).
    rank: usize,
    test: MechanismTest,
}

/// A finished test.
#[derive(Clone)]
pub(crate) struct Done {
    level: usize,
    sample_index: usize,
    rank: usize,
    run: MechanismRun,
    /// Wall time of the run (0 when read from the cache), in s.
    seconds: f64,
}

/// What a test's cache file holds.
#[derive(Serialize, Deserialize)]
struct Cached {
    packing_key: String,
    run: MechanismRun,
}

/// Runs every test not yet cached and writes `DIR/appendix-e.json`,
/// `DIR/appendix-e.md` and `DIR/figure-12.*`; returns the Markdown.
pub fn write(options: &Options<'_>) -> anyhow::Result<String> {
    let (pool, pipeline) =
        crate::reproduce::workers(options.threads, options.out, options.pipeline)?;
    let levels = levels(options.n, options.max_time)?;
    let wanted: Vec<(usize, usize)> = (0..levels.len())
        .flat_map(|l| (0..options.samples).map(move |k| (l, k)))
        .collect();
    let prepared: Vec<Prepared> = pool.install(|| {
        wanted
            .par_iter()
            .map(|&(level, index)| {
                let seed = options.seed + index as u64;
                let procedure = &levels[level].procedure;
                let (packing, records) = pipeline
                    .run(procedure, seed, &mut |_| {})
                    .with_context(|| format!("{}, sample {index} (seed {seed})", procedure.name))?;
                let last = records.last().context("a procedure has steps")?;
                let params = (last.step.md_params(packing.n()))
                    .context("D's procedures end with a compression")?;
                Ok(Prepared {
                    level,
                    index,
                    key: last.key.clone(),
                    packing,
                    params,
                })
            })
            .collect::<anyhow::Result<_>>()
    })?;
    let jobs = jobs(&prepared, levels.len(), options.tests, options.turns)?;
    let dir = options.out.join("appendix-e");
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    let done: Mutex<Vec<Done>> = Mutex::new(Vec::new());
    let next = AtomicUsize::new(0);
    let threads = pool.current_num_threads().max(1);
    let context = report::Context {
        out: options.out,
        levels: levels.iter().map(|l| l.label).collect(),
        n: options.n,
        samples: options.samples,
        planned: jobs.len(),
        tests: options.tests,
        turns: options.turns,
    };
    let markdown = Mutex::new(String::new());
    std::thread::scope(|scope| -> anyhow::Result<()> {
        let workers: Vec<_> = (0..threads)
            .map(|_| {
                scope.spawn(|| -> anyhow::Result<()> {
                    while let Some(job) = jobs.get(next.fetch_add(1, Ordering::Relaxed)) {
                        let sample = &prepared[job.sample];
                        let finished = run_cached(&dir, &levels[sample.level], sample, job)?;
                        crate::stdout::line(format_args!("{}", report::line(&context, &finished)))?;
                        let mut all = done.lock().expect("no worker panicked");
                        all.push(finished);
                        *markdown.lock().expect("no worker panicked") =
                            report::write(&context, &all)?;
                    }
                    Ok(())
                })
            })
            .collect();
        for w in workers {
            w.join().expect("a test worker panicked")?;
        }
        Ok(())
    })?;
    let text = markdown.into_inner().expect("no worker panicked");
    Ok(text)
}

/// The tests of every level: the chosen mechanisms, each with every pair
/// allowed and with only the pre-existing contacts, in the order they run
/// (rank by rank, alternating the levels, so a stopped run has counts of
/// both).
fn jobs(
    prepared: &[Prepared],
    levels: usize,
    tests: usize,
    turns: f64,
) -> anyhow::Result<Vec<Job>> {
    let mut per_level: Vec<Vec<(usize, Mechanism)>> = Vec::new();
    for level in 0..levels {
        let of_level: Vec<usize> = (0..prepared.len())
            .filter(|&s| prepared[s].level == level)
            .collect();
        let ranked = of_level
            .iter()
            .map(|&s| divalent_by_force(&prepared[s].packing).map(|m| (s, m)))
            .collect::<anyhow::Result<Vec<_>>>()?;
        per_level.push(round_robin(ranked, tests));
    }
    let mut jobs = Vec::new();
    for rank in 0..tests {
        for chosen in &per_level {
            let Some(&(sample, mechanism)) = chosen.get(rank) else {
                continue;
            };
            for contacts in [ContactSet::PreExisting, ContactSet::All] {
                let test = MechanismTest {
                    mechanism,
                    contacts,
                    turns,
                    points_per_turn: POINTS_PER_TURN,
                };
                jobs.push(Job { sample, rank, test });
            }
        }
    }
    Ok(jobs)
}

/// The divalent backbone beads of `packing` (the paper's rattler rule)
/// with their two partners, largest contact force first.
fn divalent_by_force(packing: &Packing) -> anyhow::Result<Vec<Mechanism>> {
    let threshold = Threshold::paper(packing.material.friction());
    let backbone = Backbone::identify(packing, threshold)?;
    let mut partners: Vec<Vec<u32>> = vec![Vec::new(); packing.n()];
    for &c in &backbone.contacts {
        let contact = &packing.contacts[c];
        partners[contact.i as usize].push(contact.j);
        partners[contact.j as usize].push(contact.i);
    }
    let mut ranked: Vec<(f64, Mechanism)> = Vec::new();
    for (bead, with) in partners.iter().enumerate() {
        if backbone.valence[bead] == 2 {
            let mechanism = Mechanism {
                bead: bead as u32,
                partners: [with[0], with[1]],
            };
            // Normals too close to parallel have no mechanism of E1–E2.
            if let Ok((_, force)) = free_rolling(packing, &mechanism) {
                ranked.push((force, mechanism));
            }
        }
    }
    ranked.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.bead.cmp(&b.1.bead)));
    Ok(ranked.into_iter().map(|(_, m)| m).collect())
}

/// Up to `count` (sample, mechanism) pairs: each sample's first, then each
/// one's second, and so on.
fn round_robin(ranked: Vec<(usize, Vec<Mechanism>)>, count: usize) -> Vec<(usize, Mechanism)> {
    let deepest = ranked.iter().map(|(_, m)| m.len()).max().unwrap_or(0);
    (0..deepest)
        .flat_map(|r| (ranked.iter()).filter_map(move |(s, m)| m.get(r).map(|&mech| (*s, mech))))
        .take(count)
        .collect()
}

/// The cache file of a test.
fn cache_path(dir: &Path, level: &Level, sample: &Prepared, test: &MechanismTest) -> PathBuf {
    let variant = match test.contacts {
        ContactSet::All => "all",
        ContactSet::PreExisting => "pre-existing",
    };
    dir.join(format!(
        "{}-{}-bead{}-{variant}.json",
        level.stem, sample.index, test.mechanism.bead
    ))
}

/// The test's result from its cache file when that records the same
/// packing and test, otherwise run (and cached).
fn run_cached(dir: &Path, level: &Level, sample: &Prepared, job: &Job) -> anyhow::Result<Done> {
    let path = cache_path(dir, level, sample, &job.test);
    let done = |run: MechanismRun, seconds: f64| Done {
        level: sample.level,
        sample_index: sample.index,
        rank: job.rank,
        run,
        seconds,
    };
    let cached = std::fs::read_to_string(&path)
        .ok()
        .and_then(|text| serde_json::from_str::<Cached>(&text).ok())
        .filter(|c| c.packing_key == sample.key && c.run.test == job.test);
    if let Some(c) = cached {
        return Ok(done(c.run, 0.0));
    }
    let start = Instant::now();
    let run =
        run_mechanism(&sample.packing, &job.test, sample.params.clone()).with_context(|| {
            format!(
                "App. E test of bead {} in {} sample {}",
                job.test.mechanism.bead, level.label, sample.index
            )
        })?;
    let record = Cached {
        packing_key: sample.key.clone(),
        run,
    };
    isopack_io::write_text(&path, &serde_json::to_string(&record)?)?;
    Ok(done(record.run, start.elapsed().as_secs_f64()))
}
