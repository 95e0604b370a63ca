//! `cargo xtask bench neighbors [--n N]`: time of a full Verlet-list build
//! and of the validity check, n = 4000 (or N) uniformly random beads (seeded
//! SplitMix64) in a cube at Φ = 0.45 and Φ = 0.64, cutoff 1, skin 0.1, one
//! thread (and the build once more with the parallel search on rayon's
//! global pool, and once on the same beads renumbered in spatial order, as
//! the MD engine numbers them: at large n the random numbering's cache
//! misses dominate).
//!
//! `us` is the mean on-CPU time of the calling thread per operation over
//! many repetitions (`/proc/thread-self/schedstat`, Linux), so time the
//! scheduler gives to other processes on this shared machine does not
//! count; `wall_us_min` is the fastest single wall-clock repetition;
//! `ns_per_bead` is `us` over n (flat in n for a linear cost). The
//! repetitions shrink as 1/n (at least 3 builds), so every size runs about
//! as long; `peak_rss_mib` is the process's peak resident set over one Φ
//! (positions, list and binning; `VmHWM`).

use anyhow::Context;
use isopack_core::{Cell, DVec3};
use isopack_neighbors::VerletList;

use crate::bench_size::scaled_repeats;

const SEED: u64 = 2007;
const SKIN: f64 = 0.1;
/// Timed repetitions of a build and of a validity check: each batch lasts
/// well over a scheduler tick, at which the on-CPU clock advances. These
/// are the counts at n = 4000; other sizes scale them as 1/n.
const BUILD_REPEATS: usize = 400;
const CHECK_REPEATS: usize = 40_000;

/// Runs the benchmark on `n` beads and prints one JSON object per line.
pub fn run(n: usize) -> anyhow::Result<()> {
    let n = crate::bench_size::checked("neighbors", n)?;
    let build_repeats = scaled_repeats(BUILD_REPEATS, n, 3);
    let check_repeats = scaled_repeats(CHECK_REPEATS, n, 30);
    for phi in [0.45, 0.64] {
        crate::peak_memory::reset()?;
        let cell = Cell::cubic_for_solid_fraction(n, 1.0, phi)?;
        let s = uniform_positions(n, SEED);
        let mut list = VerletList::new(1.0, SKIN)?;
        list.build(&cell, &s)?;
        // With the parallel search the calling thread's on-CPU time means
        // little: read `wall_us_min` for that line.
        for (name, parallel) in [
            ("neighbors.build", false),
            ("neighbors.build_parallel", true),
        ] {
            list.set_parallel(parallel);
            let timing = time_us(build_repeats, || list.build(&cell, &s).context("build"))?;
            print_line(name, phi, build_repeats, timing, (n, list.pairs().len()))?;
        }
        // The same beads numbered in spatial order, as the MD engine's are.
        let sorted = spatially_ordered(&cell, &s);
        list.set_parallel(false);
        let timing = time_us(build_repeats, || {
            list.build(&cell, &sorted).context("build")
        })?;
        let name = "neighbors.build_spatial_order";
        print_line(name, phi, build_repeats, timing, (n, list.pairs().len()))?;
        list.build(&cell, &s)?;
        let moved: Vec<DVec3> = s.iter().map(|&si| si + DVec3::splat(1e-4)).collect();
        let timing = time_us(check_repeats, || {
            std::hint::black_box(list.is_valid(&cell, &moved));
            Ok(())
        })?;
        let name = "neighbors.is_valid";
        print_line(name, phi, check_repeats, timing, (n, list.pairs().len()))?;
    }
    Ok(())
}

/// One JSON line; `n` is the number of beads.
fn print_line(
    name: &str,
    phi: f64,
    repeats: usize,
    (cpu, wall_min): (f64, f64),
    (n, pairs): (usize, usize),
) -> anyhow::Result<()> {
    let peak_mib = crate::peak_memory::peak_bytes()? as f64 / (1u64 << 20) as f64;
    crate::stdout::line(format_args!(
        "{{\"n\":{n},\"name\":\"{name}\",\"ns_per_bead\":{:.2},\"pairs\":{pairs},\"peak_rss_mib\":{peak_mib:.1},\"phi\":{phi},\"repeats\":{repeats},\"seed\":{SEED},\"skin\":{SKIN},\"us\":{cpu:.2},\"wall_us_min\":{wall_min:.2}}}",
        cpu * 1e3 / n as f64,
    ))
}

/// Mean on-CPU time and fastest wall time of `op`, in microseconds.
fn time_us(repeats: usize, op: impl FnMut() -> anyhow::Result<()>) -> anyhow::Result<(f64, f64)> {
    let (cpu, wall) = crate::cpu_time::time_repeated(repeats, op)?;
    Ok((cpu * 1e6, wall * 1e6))
}

/// `s` renumbered bin by bin (bins of 1 a + skin, z fastest), so beads
/// near in space are near in memory.
fn spatially_ordered(cell: &Cell, s: &[DVec3]) -> Vec<DVec3> {
    let bins = (cell.lengths() / (1.0 + SKIN)).floor().max(DVec3::ONE);
    let key = |si: &DVec3| {
        let b = (*si * bins).floor().min(bins - 1.0);
        (b.x * bins.y + b.y) * bins.z + b.z
    };
    let mut sorted = s.to_vec();
    sorted.sort_by(|a, b| key(a).total_cmp(&key(b)));
    sorted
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
