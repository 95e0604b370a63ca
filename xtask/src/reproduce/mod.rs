//! `cargo xtask reproduce-table-iv`: prepares the paper's states with
//! isopack-prep, measures them with isopack-structure and prints Table IV
//! beside the paper's values.

mod limits;
mod progress;
mod rigidity;
mod table;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context};
use clap::Args;
use isopack_core::Packing;
use isopack_prep::{Pipeline, Procedure, State, StepOutcome, StepRecord};
use isopack_structure::NetworkMetrics;
use rayon::prelude::*;

use progress::Bars;
use rigidity::RigiditySummary;
use table::{Column, RunInfo, StateResult};

/// Options of `reproduce-table-iv`.
#[derive(Args, Debug)]
pub struct ReproduceArgs {
    /// Beads per sample (n = 4k³). The default fits a 2-core machine in
    /// about ten minutes.
    #[arg(long, default_value_t = 4000, allow_negative_numbers = true)]
    n: usize,
    /// Samples per state.
    #[arg(long, default_value_t = 2, allow_negative_numbers = true)]
    samples: usize,
    /// The paper's size: n = 4000, 5 samples (overrides --n and --samples).
    #[arg(long)]
    full: bool,
    /// States to build, comma-separated (implemented: A, D).
    #[arg(long, value_delimiter = ',', default_value = "A,D")]
    states: Vec<String>,
    /// Output directory (tables, dumps, and the step cache in `cache/`).
    #[arg(long, default_value = "target/reproduce")]
    out: PathBuf,
    /// Seed of the first sample; sample k uses seed + k.
    #[arg(long, default_value_t = 1, allow_negative_numbers = true)]
    seed: u64,
    /// Samples run at once (one thread each); default: the machine's cores.
    #[arg(long, allow_negative_numbers = true)]
    threads: Option<usize>,
    /// Time limit of each MD compression, in τ.
    #[arg(long, default_value_t = 4000.0, allow_negative_numbers = true)]
    max_time: f64,
}

/// One finished sample.
struct Sample {
    state: State,
    index: usize,
    packing: Packing,
    records: Vec<StepRecord>,
    metrics: NetworkMetrics,
    rigidity: RigiditySummary,
}

/// Runs the task.
pub fn run(args: ReproduceArgs) -> anyhow::Result<()> {
    let (n, samples) = if args.full {
        (4000, 5)
    } else {
        (args.n, args.samples)
    };
    limits::check(&args, n, samples)?;
    let states = parse_states(&args.states)?;
    let threads = args
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |p| p.get()));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("building the sample thread pool")?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let pipeline = Pipeline::new(args.out.join("cache"));

    let jobs: Vec<(State, usize)> = states
        .iter()
        .flat_map(|&s| (0..samples).map(move |k| (s, k)))
        .collect();
    let bars = Bars::new(&jobs, n);
    let start = Instant::now();
    let finished: Vec<anyhow::Result<Sample>> = pool.install(|| {
        jobs.par_iter()
            .map(|&(state, index)| {
                let procedure = Procedure::for_state(state, n, args.max_time)?;
                let seed = args.seed + index as u64;
                let bar = bars.get(state, index);
                let (packing, records) = pipeline
                    .run(&procedure, seed, &mut |event| bar.event(&event))
                    .with_context(|| format!("state {state}, sample {index} (seed {seed})"))?;
                bar.finish();
                let (backbone, metrics) = NetworkMetrics::of_packing(&packing)
                    .with_context(|| format!("metrics of state {state}, sample {index}"))?;
                let rigidity = rigidity::check(&packing, &backbone)
                    .with_context(|| format!("rigidity of state {state}, sample {index}"))?;
                Ok(Sample {
                    state,
                    index,
                    packing,
                    records,
                    metrics,
                    rigidity,
                })
            })
            .collect()
    });
    bars.clear();
    let finished: Vec<Sample> = finished.into_iter().collect::<anyhow::Result<_>>()?;
    let wall = start.elapsed().as_secs_f64();

    for s in &finished {
        write_sample(&args.out, s)?;
    }
    let info = RunInfo {
        n,
        samples,
        wall_seconds: wall,
        kappas: states
            .iter()
            .map(|s| (s.to_string(), s.material().kappa()))
            .collect(),
    };
    let results = collect(&finished);
    let mut md = table::markdown(&info, &results);
    md.push_str(&sample_lines(&finished));
    let json = table::json(&info, &results);
    isopack_io::write_text(args.out.join("table-iv.md"), &md)?;
    isopack_io::write_text(
        args.out.join("table-iv.json"),
        &serde_json::to_string_pretty(&json)?,
    )?;
    crate::stdout::line(format_args!("{md}"))?;
    let written = args.out.join("table-iv.md");
    crate::stdout::line(format_args!("written: {}", written.display()))?;
    Ok(())
}

fn parse_states(names: &[String]) -> anyhow::Result<Vec<State>> {
    let mut states: Vec<State> = names
        .iter()
        .map(|s| {
            s.parse::<State>()
                .map_err(|e| anyhow::anyhow!("--states: {e}"))
        })
        .collect::<anyhow::Result<_>>()?;
    states.sort();
    states.dedup();
    if states.is_empty() {
        bail!("--states is empty (implemented: A, D)");
    }
    Ok(states)
}

/// Per-state columns of Table IV from the samples' metrics. Columns a
/// metric could not give (no backbone contact, say) stay absent.
fn collect(samples: &[Sample]) -> BTreeMap<String, StateResult> {
    let mut out: BTreeMap<String, StateResult> = BTreeMap::new();
    for s in samples {
        let m = &s.metrics;
        let entry = out.entry(s.state.to_string()).or_default();
        let mut push = |col: Column, v: Option<f64>| {
            if let Some(v) = v {
                entry.values.entry(col).or_default().push(v);
            }
        };
        push(Column::Phi, Some(m.solid_fraction));
        push(Column::ZStar, m.z_star);
        push(Column::X0, Some(m.x0));
        push(Column::X2, Some(m.x2));
        push(Column::Z2, m.z2);
        push(Column::M1, m.forces.m1);
        push(Column::M2, m.forces.m2);
    }
    out
}

/// One line per sample: how its MD stage ended and what the rigidity check
/// says, so a sample stopped by the time limit or with a floppy backbone is
/// never silently counted.
fn sample_lines(samples: &[Sample]) -> String {
    let mut out = String::from("\n| sample | MD outcome | τ | steps | max force | stress error | Ek per bead | backbone | k | h | h/N*_f | z0 |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
    for s in samples {
        for r in &s.records {
            if let StepOutcome::Md {
                equilibrium,
                duration,
                steps,
                max_force,
                stress_error,
                kinetic_energy_per_bead,
                quenches,
            } = r.outcome
            {
                let verdict = match (equilibrium, quenches) {
                    (true, 0) => "equilibrium".to_string(),
                    (true, q) => format!("equilibrium ({q} quench)"),
                    (false, _) => "TIME LIMIT (not equilibrated)".to_string(),
                };
                let r = &s.rigidity;
                let rigid = match (r.rigid, r.failing_bead) {
                    (true, _) => "rigid".to_string(),
                    (false, Some(b)) => format!("FLOPPY (bead {b})"),
                    (false, None) => "FLOPPY".to_string(),
                };
                let opt = |v: Option<usize>| v.map_or("—".into(), |v| v.to_string());
                let optf = |v: Option<f64>| v.map_or("—".into(), |v| format!("{v:.3}"));
                out.push_str(&format!(
                    "| {}-{} | {verdict} | {duration:.1} | {steps} | {max_force:.2e} | {stress_error:.2e} | {kinetic_energy_per_bead:.2e} | {rigid} | {} | {} | {} | {} |\n",
                    s.state, s.index, opt(r.k), opt(r.h), optf(r.h_per_dof), optf(r.z0)
                ));
            }
        }
    }
    out
}

/// Dumps of the final packing and its metrics as JSON.
fn write_sample(out: &Path, s: &Sample) -> anyhow::Result<()> {
    let stem = format!("{}-{}", s.state, s.index);
    isopack_io::write_lammps_dump(out.join(format!("{stem}.dump")), &s.packing, 0)?;
    isopack_io::write_lammps_contacts(out.join(format!("{stem}.contacts.dump")), &s.packing, 0)?;
    let json =
        serde_json::json!({"metrics": s.metrics, "rigidity": s.rigidity, "steps": s.records});
    isopack_io::write_text(
        out.join(format!("{stem}.json")),
        &serde_json::to_string_pretty(&json)?,
    )?;
    Ok(())
}
