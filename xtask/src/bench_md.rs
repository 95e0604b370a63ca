//! `cargo xtask bench md`: time per particle-step of the stress-controlled
//! MD engine on a dense frictional packing, n = 4000 (κ = 39000, µ = 0.3,
//! ζ = 0.98, P = 1), on 1 and 2 threads.
//!
//! The packing is `isopack_md::dense_frictional_workload` (a random loose
//! start compressed without friction for 20 τ, Φ ≈ 0.63), built once; the
//! timed runs use µ = 0.3. Each timing runs
//! `STEPS` steps after `WARMUP` steps, `REPEATS` times; the fastest wall
//! time is reported as `ns_per_particle_step`, with the CPU time of all the
//! process's threads over the same run (from `/proc/self/task/*/schedstat`,
//! Linux) beside it, since the machine is shared.

use std::time::Instant;

use anyhow::Context;
use isopack_md::{dense_frictional_workload, Md, MdParams};

const N: usize = 4000;
const SEED: u64 = 1;
const WARMUP: usize = 200;
const STEPS: usize = 2000;
const REPEATS: usize = 3;

/// Runs the benchmark and prints one JSON object per line.
pub fn run() -> anyhow::Result<()> {
    let packing = dense_frictional_workload(N, SEED)?;
    let material = packing.material;
    let phi = packing.solid_fraction();
    let z = 2.0 * packing.contacts.len() as f64 / N as f64;
    for threads in [1, 2] {
        let mut params = MdParams::new(material);
        params.threads = threads;
        let mut md = Md::new(packing.clone(), params)?;
        for _ in 0..WARMUP {
            md.step()?;
        }
        let mut best: Option<(f64, f64)> = None;
        for _ in 0..REPEATS {
            let (cpu0, wall0) = (crate::cpu_time::process_seconds()?, Instant::now());
            for _ in 0..STEPS {
                md.step()?;
            }
            let wall = wall0.elapsed().as_secs_f64();
            let cpu = crate::cpu_time::process_seconds()? - cpu0;
            if best.is_none_or(|(w, _)| wall < w) {
                best = Some((wall, cpu));
            }
        }
        let (wall, cpu) = best.context("no repetition ran")?;
        let per = 1e9 / (STEPS * N) as f64;
        crate::stdout::line(format_args!(
            "{{\"contacts_per_bead\":{z:.3},\"cpu_ns_per_particle_step\":{:.1},\"dt\":{:.4e},\"heap_bytes_per_bead\":{:.0},\"n\":{N},\"name\":\"md.step\",\"ns_per_particle_step\":{:.1},\"phi\":{phi:.4},\"seed\":{SEED},\"steps\":{STEPS},\"threads\":{threads}}}",
            cpu * per,
            md.dt(),
            md.heap_bytes() as f64 / N as f64,
            wall * per,
        ))?;
    }
    Ok(())
}
