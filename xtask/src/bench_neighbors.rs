//! `cargo xtask bench neighbors`: time of a full Verlet-list build and of the
//! validity check, n = 4000 uniformly random beads (seeded SplitMix64) in a
//! cube at Φ = 0.45 and Φ = 0.64, cutoff 1, skin 0.1, one thread (and the
//! build once more with the parallel search on rayon's global pool).
//!
//! `us` is the mean on-CPU time of the calling thread per operation over
//! many repetitions (`/proc/thread-self/schedstat`, Linux), so time the
//! scheduler gives to other processes on this shared machine does not
//! count; `wall_us_min` is the fastest single wall-clock repetition.

use anyhow::Context;
use isopack_core::{Cell, DVec3};
use isopack_neighbors::VerletList;

const N: usize = 4000;
const SEED: u64 = 2007;
const SKIN: f64 = 0.1;
/// Timed repetitions of a build and of a validity check: each batch lasts
/// well over a scheduler tick, at which the on-CPU clock advances.
const BUILD_REPEATS: usize = 400;
const CHECK_REPEATS: usize = 40_000;

/// Runs the benchmark and prints one JSON object per line.
pub fn run() -> anyhow::Result<()> {
    for phi in [0.45, 0.64] {
        let cell = Cell::cubic_for_solid_fraction(N, 1.0, phi)?;
        let s = uniform_positions(N, SEED);
        let mut list = VerletList::new(1.0, SKIN)?;
        list.build(&cell, &s)?;
        // With the parallel search the calling thread's on-CPU time means
        // little: read `wall_us_min` for that line.
        for (name, parallel) in [
            ("neighbors.build", false),
            ("neighbors.build_parallel", true),
        ] {
            list.set_parallel(parallel);
            let timing = time_us(BUILD_REPEATS, || list.build(&cell, &s).context("build"))?;
            print_line(name, phi, BUILD_REPEATS, timing, list.pairs().len())?;
        }
        let moved: Vec<DVec3> = s.iter().map(|&si| si + DVec3::splat(1e-4)).collect();
        let timing = time_us(CHECK_REPEATS, || {
            std::hint::black_box(list.is_valid(&cell, &moved));
            Ok(())
        })?;
        let name = "neighbors.is_valid";
        print_line(name, phi, CHECK_REPEATS, timing, list.pairs().len())?;
    }
    Ok(())
}

fn print_line(
    name: &str,
    phi: f64,
    repeats: usize,
    (cpu, wall_min): (f64, f64),
    pairs: usize,
) -> anyhow::Result<()> {
    crate::stdout::line(format_args!(
        "{{\"n\":{N},\"name\":\"{name}\",\"pairs\":{pairs},\"phi\":{phi},\"repeats\":{repeats},\"seed\":{SEED},\"skin\":{SKIN},\"us\":{cpu:.2},\"wall_us_min\":{wall_min:.2}}}"
    ))
}

/// Mean on-CPU time and fastest wall time of `op`, in microseconds.
fn time_us(repeats: usize, op: impl FnMut() -> anyhow::Result<()>) -> anyhow::Result<(f64, f64)> {
    let (cpu, wall) = crate::cpu_time::time_repeated(repeats, op)?;
    Ok((cpu * 1e6, wall * 1e6))
}

/// `n` positions uniform in the unit cube from SplitMix64 (Steele et al.
/// 2014), so the input is fixed without a dependency on `rand`.
fn uniform_positions(n: usize, seed: u64) -> Vec<DVec3> {
    let mut state = seed;
    let mut unit = move || {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        // The top 53 bits as a float in [0, 1).
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n).map(|_| DVec3::new(unit(), unit(), unit())).collect()
}
