//! What `isopack prepare` shows while it runs: on a terminal one indicatif
//! line per sample (step, simulated time τ, Φ, z, largest net force, stress
//! error, kinetic energy); off a terminal a plain line per step and every
//! 50 τ of simulated time. Words and units, never Rust's `Debug`.

use std::io::IsTerminal;
use std::sync::Mutex;

use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use isopack_prep::Event;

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
    bar: Option<ProgressBar>,
    last_log: Mutex<f64>,
}

impl Progress {
    /// Progress on standard error; bars only when it is a terminal.
    pub fn new() -> Self {
        Progress {
            multi: MultiProgress::new(),
            tty: std::io::stderr().is_terminal(),
        }
    }

    /// The line of sample `label` of `n` beads.
    pub fn line(&self, label: String, n: usize) -> Line {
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
        Line {
            label,
            n,
            bar,
            last_log: Mutex::new(f64::NEG_INFINITY),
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
            Event::StepStarted { name, cached, .. } => {
                let what = if *cached {
                    "read from the cache"
                } else {
                    "running"
                };
                self.say(&format!("{name}: {what}"), true);
            }
            Event::Md(o) => {
                let msg = format!(
                    "compress: t = {:.1} τ, Φ = {:.4}, z = {:.2}, max net force = {:.1e} a²P, stress error = {:.1e}, kinetic energy = {:.1e} Pa³ per bead, I = {:.1e}",
                    o.time,
                    o.solid_fraction,
                    2.0 * o.contacts as f64 / self.n.max(1) as f64,
                    o.state.max_force,
                    o.state.stress_error,
                    o.state.kinetic_energy_per_bead,
                    o.inertia_number
                );
                let log = {
                    let mut last = self.last_log.lock().unwrap_or_else(|e| e.into_inner());
                    let due = o.time - *last >= LOG_EVERY_TAU;
                    if due {
                        *last = o.time;
                    }
                    due
                };
                self.say(&msg, log);
            }
            Event::StepFinished { record, .. } => {
                let text = format!("{}: {}", record.step.name(), record.outcome);
                self.say(&text, true);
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
