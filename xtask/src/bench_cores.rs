//! `cargo xtask bench cores`: what a second thread can give on this
//! machine at all, the ceiling of `bench md --threads 2` (issue 18).
//!
//! Two kernels, each run by one thread and then by two at once, wall time:
//! - **compute**: independent chains of fused multiply-adds on registers,
//!   no memory traffic. Two threads give 2× when the two CPUs are two
//!   cores, about 1.1–1.3× when they are the two hyperthreads of one core
//!   (a VM's `lscpu` cannot tell: it shows what the hypervisor reports).
//! - **stream**: the triad a = b + s·c over arrays of 64 MiB each (twice
//!   the 32 MiB L3 of the development VM), the access pattern of a
//!   memory-bound MD step at large n. Two threads give what the memory
//!   system adds for a second core.
//! - **stream in L3**: the same over arrays of 4 MiB each (12 MiB in all:
//!   beyond each core's L2, within the shared L3), the regime of the MD
//!   step at n ≈ 4000–32000.
//!
//! The speedup is the two threads' throughput over one thread's, same
//! work per thread for compute, same total arrays (split in halves) for
//! stream. The size is fixed: `--n` does not apply.

use std::hint::black_box;
use std::sync::Barrier;
use std::time::Instant;

/// FMA iterations per thread of the compute kernel (about 1 s).
const COMPUTE_ITERATIONS: u64 = 400_000_000;
/// Independent accumulators (enough to fill the FMA pipelines).
const CHAINS: usize = 8;
/// The stream cases: (name, f64 values per array, passes of the triad),
/// each case about 12 GiB of traffic.
const STREAMS: [(&str, usize, usize); 2] = [
    ("cores.stream", 8 << 20, 60),
    ("cores.stream_l3", 1 << 19, 1280),
];
/// Timed repetitions; the fastest is reported.
const REPEATS: usize = 5;

/// Runs both kernels and prints one JSON object per line.
pub fn run() -> anyhow::Result<()> {
    let one = best(|| compute_wall(1));
    let two = best(|| compute_wall(2));
    // Same work per thread: two threads do twice the work.
    print("cores.compute", one, two, 2.0 * one / two)?;
    for (name, len, passes) in STREAMS {
        let one = best(|| stream_wall(1, len, passes));
        let two = best(|| stream_wall(2, len, passes));
        print(name, one, two, one / two)?;
        let gib = 3.0 * (len * 8 * passes) as f64 / f64::from(1u32 << 30);
        crate::stdout::line(format_args!(
            "{{\"name\":\"{name}.bandwidth\",\"one_thread_gib_s\":{:.2},\"two_threads_gib_s\":{:.2}}}",
            gib / one,
            gib / two
        ))?;
    }
    Ok(())
}

fn print(name: &str, one: f64, two: f64, speedup: f64) -> anyhow::Result<()> {
    crate::stdout::line(format_args!(
        "{{\"name\":\"{name}\",\"one_thread_wall_s\":{one:.4},\"two_threads_wall_s\":{two:.4},\"speedup\":{speedup:.3}}}"
    ))
}

/// The fastest of [`REPEATS`] runs of `timed`, in s.
fn best(timed: impl Fn() -> f64) -> f64 {
    (0..REPEATS).map(|_| timed()).fold(f64::INFINITY, f64::min)
}

/// Wall time of `threads` threads each running the compute kernel.
fn compute_wall(threads: usize) -> f64 {
    together(vec![(); threads], |()| {
        let mut acc = [1.0f64; CHAINS];
        let (m, c) = (black_box(0.999_999_9), black_box(1e-7));
        for _ in 0..COMPUTE_ITERATIONS / CHAINS as u64 {
            for a in &mut acc {
                *a = a.mul_add(m, c);
            }
        }
        black_box(acc);
    })
}

/// Wall time of `passes` triads over three arrays of `len` values, split
/// among `threads`.
fn stream_wall(threads: usize, len: usize, passes: usize) -> f64 {
    // Every array written before timing, so no page is first touched in
    // the timed passes.
    let b = vec![1.0f64; len];
    let c = vec![2.0f64; len];
    let mut a = vec![0.5f64; len];
    let chunk = len / threads;
    let parts: Vec<_> = a
        .chunks_mut(chunk)
        .zip(b.chunks(chunk).zip(c.chunks(chunk)))
        .collect();
    together(parts, |(a, (b, c))| {
        let s = black_box(3.0);
        for _ in 0..passes {
            for ((a, b), c) in a.iter_mut().zip(b).zip(c) {
                *a = b + s * c;
            }
            black_box(&mut *a);
        }
    })
}

/// Runs `work` on each of `items`, one thread each, started together; the
/// wall time from the start to the last one's end, in s.
fn together<T: Send>(items: Vec<T>, work: impl Fn(T) + Sync) -> f64 {
    let start = Barrier::new(items.len() + 1);
    std::thread::scope(|scope| {
        let handles: Vec<_> = items
            .into_iter()
            .map(|item| {
                let (start, work) = (&start, &work);
                scope.spawn(move || {
                    start.wait();
                    work(item);
                })
            })
            .collect();
        start.wait();
        let t0 = Instant::now();
        for h in handles {
            h.join().expect("a benchmark thread panicked");
        }
        t0.elapsed().as_secs_f64()
    })
}
