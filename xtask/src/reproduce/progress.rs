//! One progress line per running sample: its stage, simulated time and
//! equilibrium residuals. On a terminal these are indicatif spinners;
//! otherwise (CI, `nohup`) a plain log line every 50 τ of simulated time.

use std::io::IsTerminal;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use isopack_prep::{Event, State};

/// Simulated time between two log lines when stderr is not a terminal, in τ.
const LOG_EVERY_TAU: f64 = 50.0;

/// The bars of all jobs, in job order.
pub struct Bars {
    multi: MultiProgress,
    bars: Vec<(State, usize, Bar)>,
}

/// The progress line of one sample.
pub struct Bar {
    label: String,
    n: usize,
    bar: Option<ProgressBar>,
    /// Last logged simulated time, as f64 bits (shared across threads).
    last_log: AtomicU64,
    /// Name of the running step.
    step: Mutex<&'static str>,
}

impl Bars {
    /// One line per (state, sample) job of `n` beads.
    pub fn new(jobs: &[(State, usize)], n: usize) -> Self {
        let multi = MultiProgress::new();
        let tty = std::io::stderr().is_terminal();
        let style = ProgressStyle::with_template("{spinner} {prefix:>5} [{elapsed_precise}] {msg}")
            .expect("static template is valid");
        let bars = jobs
            .iter()
            .map(|&(state, index)| {
                let label = format!("{state}-{index}");
                let bar = tty.then(|| {
                    let b = multi.add(ProgressBar::new_spinner());
                    b.set_style(style.clone());
                    b.set_prefix(label.clone());
                    b.set_message("waiting");
                    b
                });
                let line = Bar {
                    label,
                    n,
                    bar,
                    last_log: AtomicU64::new(f64::NEG_INFINITY.to_bits()),
                    step: Mutex::new(""),
                };
                (state, index, line)
            })
            .collect();
        Bars { multi, bars }
    }

    /// The line of job (state, index).
    pub fn get(&self, state: State, index: usize) -> &Bar {
        self.bars
            .iter()
            .find(|(s, k, _)| *s == state && *k == index)
            .map(|(_, _, b)| b)
            .expect("every job has a bar")
    }

    /// Removes the bars from the terminal.
    pub fn clear(&self) {
        let _ = self.multi.clear();
    }
}

impl Bar {
    /// Shows a pipeline event.
    pub fn event(&self, event: &Event<'_>) {
        match event {
            Event::StepStarted { name, cached, .. } => {
                let what = if *cached { "cached" } else { "running" };
                self.say(&format!("{name}: {what}"), true);
                if let Ok(mut step) = self.step.lock() {
                    *step = name;
                    // A new MD stage logs from its start.
                    self.last_log
                        .store(f64::NEG_INFINITY.to_bits(), Ordering::Relaxed);
                }
            }
            Event::CacheDiscarded { path, error, .. } => {
                eprintln!(
                    "[{}] warning: cache file {} not used, rebuilding: {error}",
                    self.label,
                    path.display()
                );
            }
            Event::Md(o) => {
                let step = self.step.lock().map_or("md", |s| *s);
                let msg = format!(
                    "{step} t = {:.1} τ  Φ = {:.4}  z = {:.2}  max F = {:.1e}  σ err = {:.1e}  Ek = {:.1e}  I = {:.1e}",
                    o.time,
                    o.solid_fraction,
                    2.0 * o.contacts as f64 / self.n.max(1) as f64,
                    o.state.max_force,
                    o.state.stress_error,
                    o.state.kinetic_energy_per_bead,
                    o.inertia_number
                );
                let last = f64::from_bits(self.last_log.load(Ordering::Relaxed));
                let log = o.time - last >= LOG_EVERY_TAU;
                if log {
                    self.last_log.store(o.time.to_bits(), Ordering::Relaxed);
                }
                self.say(&msg, log);
            }
            Event::StepFinished { record, .. } => {
                self.say(
                    &format!("{} finished: {}", record.step.name(), record.outcome),
                    true,
                );
            }
        }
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
