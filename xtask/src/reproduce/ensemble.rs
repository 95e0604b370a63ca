//! The ensemble of samples every table and figure reads: states → the
//! cached pipeline → analysed samples, for one bead count. Used by
//! `reproduce-table-iv` and `reproduce`; a state built on another (B on
//! D, C on A) follows it in one chain, so shared steps are built once.

use std::path::Path;
use std::time::Instant;

use anyhow::Context;
use isopack_analysis::{analyse, Analysis, AnalysisParams, RunProvenance};
use isopack_cli::pipeline::PipelineArgs;
use isopack_core::Packing;
use isopack_prep::{Pipeline, Procedure, State, StepRecord};
use rayon::prelude::*;

use super::ReproduceArgs;
use isopack_cli::Progress;

/// How each state's procedure is made: the paper's, except for the C
/// route's two parameters, which the paper itself varies (Sec. IV B 3).
#[derive(Clone, Copy)]
pub struct Recipe {
    pub n: usize,
    pub max_time: f64,
    pub c_dilation: f64,
    pub c_collisions: f64,
}

impl Recipe {
    /// The recipe of `args` for samples of `n` beads.
    pub fn of(args: &ReproduceArgs, n: usize) -> Self {
        Recipe {
            n,
            max_time: args.run.max_time,
            c_dilation: args.c_dilation,
            c_collisions: args.c_collisions,
        }
    }

    pub fn procedure(&self, state: State) -> Result<Procedure, isopack_core::ParamError> {
        match state {
            State::C => Procedure::c(self.n, self.max_time, self.c_dilation, self.c_collisions),
            _ => Procedure::for_state(state, self.n, self.max_time),
        }
    }

    /// A note under the table when C is not the paper's C.
    pub fn c_note(&self, states: &[State]) -> Option<String> {
        let paper = Recipe {
            c_dilation: 1.005,
            c_collisions: 50.0,
            ..*self
        };
        let changed =
            self.c_dilation != paper.c_dilation || self.c_collisions != paper.c_collisions;
        (changed && states.contains(&State::C)).then(|| {
            format!(
                "\nC was built with λ = {} and {} collisions per bead (the paper's C: λ = 1.005, 50), so its Δ/SE compare a variant with the paper's C. The paper's checks of the route (Sec. IV B 3): λ = 1.01 gives Φ ≃ 0.633, z* ≃ 4.54; no mixing gives z* ≃ 5.5.\n",
                self.c_dilation, self.c_collisions
            )
        })
    }
}

/// One finished sample.
pub struct Sample {
    pub state: State,
    pub n: usize,
    pub index: usize,
    pub seed: u64,
    pub packing: Packing,
    pub records: Vec<StepRecord>,
    pub analysis: Analysis,
}

/// Samples of one bead count, sorted by (state, index), and the wall time
/// that building and analysing them took.
pub struct Ensemble {
    pub samples: Vec<Sample>,
    pub wall_seconds: f64,
}

impl Ensemble {
    /// The samples of `states`, in order.
    pub fn of(&self, states: &[State]) -> Vec<&Sample> {
        self.samples
            .iter()
            .filter(|s| states.contains(&s.state))
            .collect()
    }
}

/// Builds (or finds in `DIR/cache/`) `samples` samples of each of `states`
/// at `n` beads, analyses them with `params` and writes each sample's
/// dumps and metrics (`DIR/<state>-<k>.*`, and `DIR/n<n>/` for a bead count
/// other than the run's).
pub fn build(
    args: &ReproduceArgs,
    n: usize,
    samples: usize,
    states: &[State],
    params: &AnalysisParams,
    provenance: &RunProvenance,
) -> anyhow::Result<Ensemble> {
    let run = &args.run;
    let (pool, pipeline) = workers(run.threads, &run.out, &run.pipeline)?;
    let recipe = Recipe::of(args, n);
    // Refuse a bad C parameter before hours of A are spent.
    if states.contains(&State::C) {
        recipe.procedure(State::C)?;
    }
    // `--sample K` (a SLURM array task): only sample K's chains.
    let only_sample = run.slurm.sample(samples)?;
    let mut chains = job_chains(states, samples);
    chains.retain(|chain| only_sample.is_none_or(|k| chain[0].1 == k));
    let jobs: Vec<(State, usize)> = chains.iter().flatten().copied().collect();
    let bars = Progress::new(jobs.iter().map(|&(s, k)| format!("{s}-{k}")));
    let start = Instant::now();
    let finished: Vec<anyhow::Result<Sample>> = pool.install(|| {
        chains
            .par_iter()
            .flat_map_iter(|chain| {
                // In order: the state built on another finds it in the cache.
                chain.iter().map(|&(state, index)| {
                    let seed = run.seed + index as u64;
                    let job = Job { state, index, seed };
                    prepare_sample(&pipeline, &recipe, job, params, &bars)
                })
            })
            .collect()
    });
    bars.clear();
    let mut finished: Vec<Sample> = finished.into_iter().collect::<anyhow::Result<_>>()?;
    finished.sort_by_key(|s| (s.state, s.index));
    let wall_seconds = start.elapsed().as_secs_f64();
    let dir = sample_dir(&run.out, n, run.size().0);
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    for s in &finished {
        write_sample(&dir, s, provenance)?;
    }
    Ok(Ensemble {
        samples: finished,
        wall_seconds,
    })
}

/// Where samples of `n` beads are written: the output directory for the
/// run's n, `n<n>/` inside it for another.
fn sample_dir(out: &Path, n: usize, run_n: usize) -> std::path::PathBuf {
    if n == run_n {
        out.to_path_buf()
    } else {
        out.join(format!("n{n}"))
    }
}

/// The (state, sample) jobs in chains run one after the other: a state
/// built on another (B on D, C on A) follows it in the same chain when both
/// are asked for, so their shared steps are built once and never by two
/// threads at the same time. Chains of different samples run in parallel.
pub fn job_chains(states: &[State], samples: usize) -> Vec<Vec<(State, usize)>> {
    let mut chains = Vec::new();
    for k in 0..samples {
        for &state in states {
            let base = state.builds_on().filter(|b| states.contains(b));
            if states.iter().any(|s| s.builds_on() == Some(state)) {
                continue; // runs in the chain of the state built on it
            }
            chains.push(base.into_iter().chain([state]).map(|s| (s, k)).collect());
        }
    }
    chains
}

/// One (state, sample) to prepare.
struct Job {
    state: State,
    index: usize,
    seed: u64,
}

/// Prepares one sample through the cached pipeline and analyses it.
fn prepare_sample(
    pipeline: &Pipeline,
    recipe: &Recipe,
    job: Job,
    params: &AnalysisParams,
    bars: &Progress,
) -> anyhow::Result<Sample> {
    let Job { state, index, seed } = job;
    let procedure = recipe.procedure(state)?;
    let bar = bars
        .line(&format!("{state}-{index}"))
        .context("every job has a progress line")?;
    let (packing, records) = pipeline
        .run(&procedure, seed, &mut |event| bar.event(&event))
        .with_context(|| format!("state {state}, sample {index} (seed {seed})"))?;
    bar.finish();
    let analysis = analyse(&packing, params)
        .with_context(|| format!("analysis of state {state}, sample {index}"))?;
    Ok(Sample {
        state,
        n: recipe.n,
        index,
        seed,
        packing,
        records,
        analysis,
    })
}

/// Dumps of the final packing and its metrics as JSON.
fn write_sample(out: &Path, s: &Sample, provenance: &RunProvenance) -> anyhow::Result<()> {
    let stem = format!("{}-{}", s.state.file_stem(), s.index);
    let finished = Finished {
        packing: &s.packing,
        analysis: &s.analysis,
        records: &s.records,
    };
    write_sample_files(out, &stem, &finished, None, provenance)
}

/// The sample thread pool (`threads`, default the machine's cores) and the
/// pipeline on `out/cache` checkpointing as `checkpoint` says, `out`
/// created: what every reproduction sets up.
pub fn workers(
    threads: Option<usize>,
    out: &Path,
    pipeline_args: &PipelineArgs,
) -> anyhow::Result<(rayon::ThreadPool, Pipeline)> {
    let threads =
        threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |p| p.get()));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("building the sample thread pool")?;
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    Ok((pool, pipeline_args.apply(Pipeline::new(out.join("cache")))?))
}

/// A finished sample's packing, its analysis and how its steps ended.
pub struct Finished<'a> {
    pub packing: &'a Packing,
    pub analysis: &'a Analysis,
    pub records: &'a [StepRecord],
}

/// `DIR/<stem>.dump` and `.contacts.dump` (LAMMPS) and `DIR/<stem>.json`
/// (metrics, rigidity, steps, provenance, and `job` when given): every
/// reproduction's per-sample files.
pub fn write_sample_files(
    out: &Path,
    stem: &str,
    s: &Finished<'_>,
    job: Option<&str>,
    provenance: &RunProvenance,
) -> anyhow::Result<()> {
    isopack_io::write_lammps_dump(out.join(format!("{stem}.dump")), s.packing, 0)?;
    isopack_io::write_lammps_contacts(out.join(format!("{stem}.contacts.dump")), s.packing, 0)?;
    let mut json = serde_json::json!({
        "metrics": s.analysis.metrics,
        "rigidity": s.analysis.rigidity,
        "steps": s.records,
        "provenance": provenance,
    });
    if let Some(job) = job {
        json["job"] = job.into();
    }
    isopack_io::write_text(
        out.join(format!("{stem}.json")),
        &serde_json::to_string_pretty(&json)?,
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_job_runs_once_and_after_the_state_it_builds_on() {
        let states = [State::A, State::B, State::C, State::D, State::Z];
        let chains = job_chains(&states, 3);
        let mut jobs: Vec<(State, usize)> = chains.iter().flatten().copied().collect();
        for chain in &chains {
            for (pos, (state, k)) in chain.iter().enumerate() {
                if let Some(base) = state.builds_on() {
                    assert!(chain[..pos].contains(&(base, *k)), "{chain:?}");
                }
            }
        }
        jobs.sort();
        let mut expected: Vec<(State, usize)> = states
            .iter()
            .flat_map(|&s| (0..3).map(move |k| (s, k)))
            .collect();
        expected.sort();
        assert_eq!(jobs, expected);
        // B alone still builds (D's steps run inside its own procedure).
        assert_eq!(job_chains(&[State::B], 1), vec![vec![(State::B, 0)]]);
    }
}
