//! The size of a benchmark's workload (`cargo xtask bench … --n N`).

use anyhow::Context;

/// Beads of every benchmark when `--n` is not given: the paper's size, so
/// that the headline figures stay comparable.
pub const DEFAULT_N: usize = 4000;

/// Most beads a benchmark takes: ≈ 0.4–5 kB per bead (ED, neighbours,
/// rigidity without its factor) make 10⁷ beads 4–50 GB already.
pub const MAX_N: usize = 10_000_000;

/// `n` itself if a benchmark can run it (2 ≤ n ≤ [`MAX_N`]), else an error
/// naming `--n`.
pub fn checked(bench: &str, n: usize) -> anyhow::Result<usize> {
    anyhow::ensure!(
        (2..=MAX_N).contains(&n),
        "bench {bench} --n {n}: the benchmarks take 2 to {MAX_N} beads"
    );
    Ok(n)
}

/// The FCC edge `k` of a benchmark size `n = 4k³`, or an error naming the
/// nearest sizes that are.
pub fn fcc_edge(bench: &str, n: usize) -> anyhow::Result<usize> {
    let n = checked(bench, n)?;
    isopack_core::fcc_edge_cells(n).with_context(|| {
        let k = ((n as f64 / 4.0).cbrt().floor() as usize).max(1);
        format!(
            "bench {bench} --n {n}: the workload is an FCC crystal, so n must be 4k³; \
             nearest: {} (k = {k}) or {} (k = {})",
            4 * k * k * k,
            4 * (k + 1).pow(3),
            k + 1
        )
    })
}

/// Repetitions at size `n` of an operation repeated `at_default` times at
/// [`DEFAULT_N`]: the same total work (at least `min`), so a large-n run
/// lasts about as long as the default one.
pub fn scaled_repeats(at_default: usize, n: usize, min: usize) -> usize {
    (at_default * DEFAULT_N / n.max(1)).max(min)
}
