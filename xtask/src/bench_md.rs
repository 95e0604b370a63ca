//! `cargo xtask bench md`: time per particle-step of the stress-controlled
//! MD engine on a dense frictional packing (κ = 39000, µ = 0.3, ζ = 0.98,
//! P = 1), by default n = 4000 on 1 and 2 threads.
//!
//! The packing is `isopack_md::dense_frictional_workload_at` (a random
//! loose start compressed without friction for 20 τ, Φ ≈ 0.63; above 8000
//! beads that packing tiled k × k × k), built once; the timed runs use
//! µ = 0.3. For each thread count, in turn, `--steps` steps after `WARMUP`
//! steps, `--repeats` times; the fastest wall time is reported as
//! `ns_per_particle_step`, with the CPU time of all the process's threads
//! over the same run (from `/proc/self/task/*/schedstat`, Linux) beside
//! it, since the machine is shared. The thread counts are run in rounds
//! (1, 2, 1, 2, …), so that a load change on the machine hits both; the
//! last line gives the speedup of the last count over the first, from the
//! fastest walls, and the same ratio of the on-CPU time of the busiest
//! thread: on a loaded machine the walls measure the scheduler, while the
//! busiest thread bounds the wall a quiet machine would give (if the work
//! is balanced and no thread waits long for another).

use std::collections::BTreeMap;
use std::time::Instant;

use anyhow::Context;
use isopack_md::{dense_frictional_workload_at, Md, MdParams};

const SEED: u64 = 1;
const WARMUP: usize = 200;

/// The options of `cargo xtask bench md`.
#[derive(clap::Args, Debug)]
pub struct BenchMdArgs {
    /// Beads of the workload (md above 8000: k³ copies of at most 8000
    /// beads; ed and rigidity: n = 4k³).
    #[arg(long, default_value_t = crate::bench_size::DEFAULT_N)]
    pub n: usize,
    /// md: thread counts to time, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "1,2")]
    threads: Vec<usize>,
    /// md: timed steps per repetition.
    #[arg(long, default_value_t = 2000)]
    steps: usize,
    /// md: repetitions per thread count (the fastest is reported).
    #[arg(long, default_value_t = 3)]
    repeats: usize,
}

/// One engine being timed, and the fastest of its repetitions so far.
struct Timed {
    threads: usize,
    md: Md,
    /// Fastest wall, the on-CPU time of that repetition and that of its
    /// busiest thread, in s.
    best: Option<(f64, f64, f64)>,
    /// List builds before the timed steps.
    builds: u64,
}

/// On-CPU time of all threads since `start` (per-thread times), and that
/// of the busiest thread, in s.
fn on_cpu_since(start: &BTreeMap<String, f64>) -> anyhow::Result<(f64, f64)> {
    let now = crate::cpu_time::per_thread_seconds()?;
    let spent = now
        .iter()
        .map(|(id, t)| t - start.get(id).copied().unwrap_or(0.0));
    Ok(spent.fold((0.0, 0.0), |(total, most), t| {
        (total + t, f64::max(most, t))
    }))
}

/// Runs the benchmark and prints one JSON object per line.
pub fn run(args: &BenchMdArgs) -> anyhow::Result<()> {
    anyhow::ensure!(
        args.steps > 0 && args.repeats > 0,
        "--steps and --repeats must be > 0"
    );
    let n = crate::bench_size::checked("md", args.n)?;
    let start = Instant::now();
    let packing = dense_frictional_workload_at(n, SEED)?;
    let setup = start.elapsed().as_secs_f64();
    let material = packing.material;
    let phi = packing.solid_fraction();
    let z = 2.0 * packing.contacts.len() as f64 / n as f64;
    let mut timed = Vec::new();
    for &threads in &args.threads {
        let mut params = MdParams::new(material);
        params.threads = threads;
        let mut md = Md::new(packing.clone(), params)?;
        for _ in 0..WARMUP {
            md.step()?;
        }
        let builds = md.list_builds();
        timed.push(Timed {
            threads,
            md,
            best: None,
            builds,
        });
    }
    drop(packing);
    // For a profiler to attach to the timed part only.
    eprintln!(
        "bench md: workload ready after {setup:.1} s, timing (pid {})",
        std::process::id()
    );
    for _ in 0..args.repeats {
        for t in &mut timed {
            let (cpu0, wall0) = (crate::cpu_time::per_thread_seconds()?, Instant::now());
            for _ in 0..args.steps {
                t.md.step()?;
            }
            let wall = wall0.elapsed().as_secs_f64();
            let cpu = on_cpu_since(&cpu0)?;
            if t.best.is_none_or(|(w, ..)| wall < w) {
                t.best = Some((wall, cpu.0, cpu.1));
            }
        }
    }
    let per = 1e9 / (args.steps * n) as f64;
    let mut walls = Vec::new();
    for t in &timed {
        let (wall, cpu, busiest) = t.best.context("no repetition ran")?;
        walls.push((wall, busiest));
        let builds = t.md.list_builds() - t.builds;
        crate::stdout::line(format_args!(
            "{{\"busiest_thread_cpu_ns_per_particle_step\":{:.1},\"contacts_per_bead\":{z:.3},\"cpu_ns_per_particle_step\":{:.1},\"dt\":{:.4e},\"heap_bytes_per_bead\":{:.0},\"n\":{n},\"name\":\"md.step\",\"ns_per_particle_step\":{:.1},\"phi\":{phi:.4},\"repeats\":{},\"seed\":{SEED},\"setup_s\":{setup:.1},\"steps\":{},\"timed_list_builds\":{builds},\"threads\":{}}}",
            busiest * per,
            cpu * per,
            t.md.dt(),
            t.md.heap_bytes() as f64 / n as f64,
            wall * per,
            args.repeats,
            args.steps,
            t.threads,
        ))?;
    }
    if let (Some(first), Some(last), true) = (walls.first(), walls.last(), walls.len() > 1) {
        crate::stdout::line(format_args!(
            "{{\"busiest_thread_speedup\":{:.3},\"n\":{n},\"name\":\"md.speedup\",\"speedup\":{:.3},\"threads\":[{},{}]}}",
            first.1 / last.1,
            first.0 / last.0,
            args.threads[0],
            args.threads[args.threads.len() - 1],
        ))?;
    }
    let first = timed.first_mut().context("no thread count")?;
    let step_s = walls[0].0 / args.steps as f64;
    checkpoint_cost(&mut first.md, step_s)
}

/// Times one checkpoint of `md` (state copied, encoded, written and
/// synced to a temporary file, as the pipeline writes it) and prints its
/// size and wall time, also in steps of `step_s` seconds.
fn checkpoint_cost(md: &mut Md, step_s: f64) -> anyhow::Result<()> {
    let path = std::env::temp_dir().join(format!("isopack-bench-{}.partial", std::process::id()));
    let mut cost = None;
    let criteria = isopack_md::Equilibrium::paper();
    md.run_checkpointed(&criteria, md.dt(), None, &mut |_| {}, &mut |paused| {
        if cost.is_none() {
            let start = Instant::now();
            let written = isopack_io::write_checkpoint(&path, &paused.checkpoint());
            cost = Some(written.map(|()| start.elapsed().as_secs_f64()));
        }
    })?;
    let seconds = cost.context("the run paused at its first check")??;
    let bytes = std::fs::metadata(&path)?.len();
    std::fs::remove_file(&path)?;
    let n = md.n();
    crate::stdout::line(format_args!(
        "{{\"bytes_per_bead\":{:.0},\"n\":{n},\"name\":\"md.checkpoint\",\"seconds\":{seconds:.4},\"steps_equivalent\":{:.0}}}",
        bytes as f64 / n as f64,
        seconds / step_s,
    ))?;
    Ok(())
}
