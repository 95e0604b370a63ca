//! On-CPU time from Linux's schedstat, so that benchmarks on a shared
//! machine count only the time the scheduler actually gave them.

use anyhow::Context;

/// On-CPU time of the calling thread, in seconds.
pub fn thread_seconds() -> anyhow::Result<f64> {
    Ok(schedstat_ns("/proc/thread-self/schedstat")? as f64 * 1e-9)
}

/// On-CPU time of each thread of this process, by thread id, in seconds.
pub fn per_thread_seconds() -> anyhow::Result<std::collections::BTreeMap<String, f64>> {
    let mut times = std::collections::BTreeMap::new();
    let tasks =
        std::fs::read_dir("/proc/self/task").context("reading /proc/self/task (Linux only)")?;
    for task in tasks {
        let task = task?;
        // A thread may end between the listing and the read.
        if let Ok(t) = schedstat_ns(task.path().join("schedstat")) {
            let id = task.file_name().to_string_lossy().into_owned();
            times.insert(id, t as f64 * 1e-9);
        }
    }
    Ok(times)
}

/// First field of a schedstat file: nanoseconds spent on a CPU.
fn schedstat_ns(path: impl AsRef<std::path::Path>) -> anyhow::Result<u64> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("reading {} (Linux only)", path.display()))?;
    text.split_whitespace()
        .next()
        .context("empty schedstat")?
        .parse()
        .with_context(|| format!("parsing {}", path.display()))
}

/// Runs `op` `repeats` times on this thread; returns the mean on-CPU time
/// per call and the fastest wall time of one call, both in seconds.
pub fn time_repeated(
    repeats: usize,
    mut op: impl FnMut() -> anyhow::Result<()>,
) -> anyhow::Result<(f64, f64)> {
    let mut wall_min = f64::INFINITY;
    let cpu_start = thread_seconds()?;
    for _ in 0..repeats {
        let start = std::time::Instant::now();
        op()?;
        wall_min = wall_min.min(start.elapsed().as_secs_f64());
    }
    let cpu = (thread_seconds()? - cpu_start) / repeats.max(1) as f64;
    Ok((cpu, wall_min))
}
