//! `cargo xtask bench neighbors`: time of a full Verlet-list build and of the
//! validity check, n = 4000 uniformly random beads (seeded SplitMix64) in a
//! cube at Φ = 0.45 and Φ = 0.64, cutoff 1, skin 0.1, one thread.
//!
//! Each figure is the fastest of many repetitions (one build is shorter than
//! a scheduler time slice, so the minimum is the run nobody interrupted on
//! this shared machine); the median is printed beside it.

use std::time::Instant;

use anyhow::Context;
use isopack_core::{Cell, DVec3};
use isopack_neighbors::VerletList;

const N: usize = 4000;
const SEED: u64 = 2007;
const SKIN: f64 = 0.1;
/// Timed repetitions of each operation.
const REPEATS: usize = 400;

/// Runs the benchmark and prints one JSON object per line.
pub fn run() -> anyhow::Result<()> {
    for phi in [0.45, 0.64] {
        let cell = Cell::cubic_for_solid_fraction(N, 1.0, phi)?;
        let s = uniform_positions(N, SEED);
        let mut list = VerletList::new(1.0, SKIN)?;
        list.build(&cell, &s)?;
        let (best, median) = time_us(|| list.build(&cell, &s).context("build"))?;
        print_line("neighbors.build", phi, best, median, list.pairs().len());
        let moved: Vec<DVec3> = s.iter().map(|&si| si + DVec3::splat(1e-4)).collect();
        let (best, median) = time_us(|| {
            std::hint::black_box(list.is_valid(&cell, &moved));
            Ok(())
        })?;
        print_line("neighbors.is_valid", phi, best, median, list.pairs().len());
    }
    Ok(())
}

fn print_line(name: &str, phi: f64, us: f64, median: f64, pairs: usize) {
    println!(
        "{{\"n\":{N},\"name\":\"{name}\",\"pairs\":{pairs},\"phi\":{phi},\"repeats\":{REPEATS},\"seed\":{SEED},\"skin\":{SKIN},\"us\":{us:.2},\"us_median\":{median:.2}}}"
    );
}

/// Fastest and median wall time of `op`, in microseconds.
fn time_us(mut op: impl FnMut() -> anyhow::Result<()>) -> anyhow::Result<(f64, f64)> {
    let mut times = Vec::with_capacity(REPEATS);
    for _ in 0..REPEATS {
        let start = Instant::now();
        op()?;
        times.push(start.elapsed().as_secs_f64() * 1e6);
    }
    times.sort_by(f64::total_cmp);
    Ok((times[0], times[REPEATS / 2]))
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
