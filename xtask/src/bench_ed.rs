//! `cargo xtask bench ed [--n N]`: collisions per CPU-second of the
//! event-driven engine at constant volume, n = 4000 (or N = 4k³),
//! Φ = 0.45 (melted from FCC) and Φ = 0.60 (from FCC), one thread.
//!
//! The timed run is 500 collisions per bead at n = 4000 (10⁶ collisions),
//! scaled as 1/n (at least 2 per bead) so every size times about 10⁶
//! collisions; `peak_rss_mib` is the process's peak resident set over one Φ
//! (engine, calendar and melting; `VmHWM`).
//!
//! CPU time is the calling thread's on-CPU time from
//! `/proc/thread-self/schedstat` (nanoseconds, Linux), so other processes on
//! the machine do not count; wall time is printed beside it.

use std::time::Instant;

use anyhow::Context;
use isopack_ed::{HardSpheres, MeltParams, Thermal};

const SEED: u64 = 2007;
/// Collisions per bead run before timing, after melting or from the crystal.
const EQUILIBRATION: f64 = 20.0;
/// Collisions per bead timed at n = 4000 (10⁶ collisions).
const TIMED: f64 = 500.0;
/// Fewest collisions per bead timed at large n.
const TIMED_MIN: f64 = 2.0;
/// Timed repetitions; the fastest is reported.
const REPEATS: usize = 3;

/// Runs the benchmark on `n = 4k³` beads and prints one JSON object per
/// line.
pub fn run(n: usize) -> anyhow::Result<()> {
    let k = crate::bench_size::fcc_edge("ed", n)?;
    let timed = (TIMED * crate::bench_size::DEFAULT_N as f64 / n as f64).max(TIMED_MIN);
    for phi in [0.45, 0.60] {
        crate::peak_memory::reset()?;
        let thermal = Thermal {
            temperature: 1.0,
            seed: SEED,
        };
        let mut hs = HardSpheres::fcc(k, phi, thermal)?;
        if phi < 0.5 {
            hs.melt(&MeltParams::default())?;
        }
        hs.run_collisions_per_bead(EQUILIBRATION)?;
        let mut best: Option<(f64, f64, u64)> = None;
        for _ in 0..REPEATS {
            let (cpu0, wall0) = (crate::cpu_time::thread_seconds()?, Instant::now());
            let report = hs.run_collisions_per_bead(timed)?;
            let cpu = crate::cpu_time::thread_seconds()? - cpu0;
            let wall = wall0.elapsed().as_secs_f64();
            if best.is_none_or(|(c, _, _)| cpu < c) {
                best = Some((cpu, wall, report.collisions));
            }
        }
        let (cpu, wall, collisions) = best.context("no repetition ran")?;
        let peak_mib = crate::peak_memory::peak_bytes()? as f64 / (1u64 << 20) as f64;
        crate::stdout::line(format_args!(
            "{{\"collisions\":{collisions},\"collisions_per_s\":{:.4e},\"cpu_s\":{cpu:.4},\"n\":{},\"name\":\"ed.collisions\",\"peak_rss_mib\":{peak_mib:.1},\"phi\":{phi},\"seed\":{SEED},\"wall_s\":{wall:.4}}}",
            collisions as f64 / cpu,
            hs.len(),
        ))?;
    }
    Ok(())
}
