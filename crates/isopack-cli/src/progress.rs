//! What `isopack prepare` shows while it runs: on a terminal one indicatif
//! line per sample (step k of K, simulated time τ, Φ, z, largest net force,
//! stress error, kinetic energy, and the most wall time left before the
//! step's time limit); off a terminal a plain line per step and every 50 τ
//! of simulated time. Words and units, never Rust's `Debug`.

use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use isopack_prep::{Event, Procedure, Step};

/// Simulated time between two plain lines, in τ.
const LOG_EVERY_TAU: f64 = 50.0;

/// The progress lines of all samples.
pub struct Progress {
    multi: MultiProgress,
    tty: bool,
}

/// The line of one sample.
pub struct Line {
    label: String,
    n: usize,
    /// Time limit of each step, in τ (MD stages only).
    limits: Vec<Option<f64>>,
    bar: Option<ProgressBar>,
    stage: Mutex<Stage>,
}

/// The running step of a sample.
struct Stage {
    index: usize,
    name: &'static str,
    started: Instant,
    /// Simulated time of the step's first observation, in τ.
    first_time: Option<f64>,
    last_log: f64,
}

impl Progress {
    /// Progress on standard error; bars only when it is a terminal.
    pub fn new() -> Self {
        Progress {
            multi: MultiProgress::new(),
            tty: std::io::stderr().is_terminal(),
        }
    }

    /// The line of sample `label` running `procedure` on `n` beads.
    pub fn line(&self, label: String, n: usize, procedure: &Procedure) -> Line {
        let bar = self.tty.then(|| {
            let b = self.multi.add(ProgressBar::new_spinner());
            let style =
                ProgressStyle::with_template("{spinner} {prefix} [{elapsed_precise}] {msg}")
                    .unwrap_or_else(|_| ProgressStyle::default_spinner());
            b.set_style(style);
            b.set_prefix(label.clone());
            b.set_message("waiting");
            b
        });
        let limits = procedure
            .steps
            .iter()
            .map(|s| match s {
                Step::Compress { max_time, .. } => Some(*max_time),
                _ => None,
            })
            .collect();
        Line {
            label,
            n,
            limits,
            bar,
            stage: Mutex::new(Stage {
                index: 0,
                name: "",
                started: Instant::now(),
                first_time: None,
                last_log: f64::NEG_INFINITY,
            }),
        }
    }

    /// Removes the bars from the terminal.
    pub fn clear(&self) {
        let _ = self.multi.clear();
    }
}

impl Line {
    /// Shows a pipeline event.
    pub fn event(&self, event: &Event<'_>) {
        match event {
            Event::StepStarted {
                index,
                name,
                cached,
            } => {
                if let Ok(mut stage) = self.stage.lock() {
                    *stage = Stage {
                        index: *index,
                        name,
                        started: Instant::now(),
                        first_time: None,
                        last_log: f64::NEG_INFINITY,
                    };
                }
                let what = if *cached {
                    "read from the cache"
                } else {
                    "running"
                };
                self.say(&format!("{}: {what}", self.step_name(*index, name)), true);
            }
            Event::CacheDiscarded { path, error, .. } => {
                // Always said, on a terminal too: a rebuilt step costs time.
                eprintln!(
                    "warning: cache file {} not used, rebuilding: {error}",
                    path.display()
                );
            }
            Event::Md(o) => {
                let Ok(mut stage) = self.stage.lock() else {
                    return;
                };
                let first = *stage.first_time.get_or_insert(o.time);
                let left = self
                    .limits
                    .get(stage.index)
                    .copied()
                    .flatten()
                    .and_then(|limit| {
                        wall_time_left(limit, o.time - first, stage.started.elapsed())
                    });
                let msg = format!(
                    "{}: t = {:.1} τ, Φ = {:.4}, z = {:.2}, max net force = {:.1e} a²P, stress error = {:.1e}, kinetic energy = {:.1e} Pa³ per bead, I = {:.1e}{}",
                    self.step_name(stage.index, stage.name),
                    o.time,
                    o.solid_fraction,
                    2.0 * o.contacts as f64 / self.n.max(1) as f64,
                    o.state.max_force,
                    o.state.stress_error,
                    o.state.kinetic_energy_per_bead,
                    o.inertia_number,
                    left.map_or(String::new(), |l| format!("; {l}"))
                );
                let log = o.time - stage.last_log >= LOG_EVERY_TAU;
                if log {
                    stage.last_log = o.time;
                }
                drop(stage);
                self.say(&msg, log);
            }
            Event::StepFinished { index, record } => {
                let name = self.step_name(*index, record.step.name());
                self.say(&format!("{name}: {}", record.outcome), true);
            }
        }
    }

    /// `compress (step 2 of 4)`.
    fn step_name(&self, index: usize, name: &str) -> String {
        format!("{name} (step {} of {})", index + 1, self.limits.len())
    }

    /// Marks the sample done.
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_with_message("done");
        }
    }

    fn say(&self, msg: &str, log: bool) {
        match &self.bar {
            Some(b) => b.set_message(msg.to_string()),
            None if log => eprintln!("[{}] {msg}", self.label),
            None => {}
        }
    }
}

/// The most wall time left before a step's time limit `limit` (τ), at the
/// pace so far (`simulated` τ in `wall`), in words; `None` before any pace
/// is known. The step may end sooner, at equilibrium.
fn wall_time_left(limit: f64, simulated: f64, wall: Duration) -> Option<String> {
    if simulated <= 0.0 || wall.is_zero() {
        return None;
    }
    let seconds = (limit - simulated).max(0.0) * wall.as_secs_f64() / simulated;
    let rounded = Duration::from_secs(seconds.round() as u64);
    Some(format!(
        "at most {} left (time limit {limit} τ)",
        humantime::format_duration(rounded)
    ))
}

#[cfg(test)]
mod tests {
    use std::time::Duration;

    use super::wall_time_left;

    #[test]
    fn time_left_is_the_rest_of_the_limit_at_the_pace_so_far() {
        // 100 τ of 4000 in 10 s: 3900 τ at 10 τ/s = 390 s.
        let left = wall_time_left(4000.0, 100.0, Duration::from_secs(10));
        assert_eq!(
            left.as_deref(),
            Some("at most 6m 30s left (time limit 4000 τ)")
        );
        assert_eq!(wall_time_left(4000.0, 0.0, Duration::from_secs(1)), None);
        assert_eq!(wall_time_left(4000.0, 5.0, Duration::ZERO), None);
        let past = wall_time_left(10.0, 20.0, Duration::from_secs(3));
        assert_eq!(past.as_deref(), Some("at most 0s left (time limit 10 τ)"));
    }
}
