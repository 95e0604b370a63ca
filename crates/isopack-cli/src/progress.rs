//! What a preparation shows while it runs, for `isopack prepare` and
//! `cargo xtask reproduce-table-iv`: on a terminal one indicatif line per
//! sample (step k of K, simulated time τ, Φ, z, largest net force, stress
//! error, kinetic energy, I and an ETA, see `eta.rs`); off a terminal
//! a plain line per step and every 50 τ of simulated time. Words and units,
//! never Rust's `Debug`.

use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::Instant;

use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use isopack_md::{Equilibrium, Observation};
use isopack_prep::{Event, Step};

use crate::eta::{estimate, log_distance, Eta, Trend};

/// Simulated time between two plain lines, in τ.
const LOG_EVERY_TAU: f64 = 50.0;

/// The progress lines of all samples, shown from the start in the order
/// given ("waiting" until their first event).
pub struct Progress {
    multi: MultiProgress,
    lines: Vec<Line>,
}

/// The line of one sample.
pub struct Line {
    label: String,
    bar: Option<ProgressBar>,
    stage: Mutex<Stage>,
}

/// The running step of a sample.
#[derive(Default)]
struct Stage {
    /// "compress (step 2 of 4)".
    name: String,
    /// Beads of the sample (from its gas step).
    n: usize,
    /// Time limit of an MD step, in τ.
    limit: Option<f64>,
    /// Simulated time and wall clock of the step's first observation.
    first: Option<(f64, Instant)>,
    trend: Trend,
    last_log: Option<f64>,
}

impl Progress {
    /// One line per label, on standard error; bars only when it is a
    /// terminal.
    pub fn new(labels: impl IntoIterator<Item = String>) -> Self {
        let multi = MultiProgress::new();
        let tty = std::io::stderr().is_terminal();
        let style = ProgressStyle::with_template("{spinner} {prefix} [{elapsed_precise}] {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_spinner());
        let lines = labels
            .into_iter()
            .map(|label| {
                let bar = tty.then(|| {
                    let b = multi.add(ProgressBar::new_spinner());
                    b.set_style(style.clone());
                    b.set_prefix(label.clone());
                    b.set_message("waiting");
                    b
                });
                Line {
                    label,
                    bar,
                    stage: Mutex::new(Stage::default()),
                }
            })
            .collect();
        Progress { multi, lines }
    }

    /// The line labelled `label`, if [`Progress::new`] was given it.
    pub fn line(&self, label: &str) -> Option<&Line> {
        self.lines.iter().find(|l| l.label == label)
    }

    /// Removes the bars from the terminal.
    pub fn clear(&self) {
        let _ = self.multi.clear();
    }
}

impl Line {
    /// Shows a pipeline event.
    pub fn event(&self, event: &Event<'_>) {
        let Ok(mut stage) = self.stage.lock() else {
            return;
        };
        match event {
            Event::StepStarted {
                index,
                steps,
                step,
                cached,
            } => {
                stage.start(*index, *steps, step);
                let what = if *cached {
                    "read from the cache".to_string()
                } else {
                    format!("running; {}", Eta::Unknown)
                };
                self.say(&format!("{}: {what}", stage.name), true);
            }
            Event::CacheDiscarded { path, error, .. } => {
                // Always said, on a terminal too: a rebuilt step costs time.
                self.warn(&format!(
                    "warning: cache file {} not used, rebuilding: {error}",
                    path.display()
                ));
            }
            Event::Resumed { path, time, .. } => {
                self.warn(&format!(
                    "{}: resumed at t = {time:.1} τ from {}",
                    stage.name,
                    path.display()
                ));
            }
            Event::Checkpointed {
                path,
                error: Some(error),
                ..
            } => {
                self.warn(&format!(
                    "warning: checkpoint {} not written, going on: {error}",
                    path.display()
                ));
            }
            Event::Checkpointed { error: None, .. } => {}
            Event::Md(o) => {
                let (msg, log) = stage.observe(o);
                self.say(&msg, log);
            }
            Event::StepFinished { record, .. } => {
                self.say(&format!("{}: {}", stage.name, record.outcome), true);
            }
        }
    }

    /// Marks the sample done.
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_with_message("done");
        }
    }

    /// Says `text`, labelled, on a terminal too (above the bars).
    fn warn(&self, text: &str) {
        let text = format!("[{}] {text}", self.label);
        match &self.bar {
            Some(b) => b.println(text),
            None => eprintln!("{text}"),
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

impl Stage {
    /// A new step: its name and limit; the sample's bead count from its gas.
    fn start(&mut self, index: usize, steps: usize, step: &Step) {
        if let Step::Gas { n, .. } = step {
            self.n = *n;
        }
        *self = Stage {
            name: format!("{} (step {} of {steps})", step.name(), index + 1),
            n: self.n,
            limit: match step {
                Step::Compress { max_time, .. } => Some(*max_time),
                _ => None,
            },
            ..Stage::default()
        };
    }

    /// The line for an MD observation, and whether a plain log shows it.
    fn observe(&mut self, o: &Observation) -> (String, bool) {
        // The pipeline's compressions stop at the paper's criteria.
        let distance = log_distance(&o.state, &Equilibrium::paper());
        self.trend.push(o.time, distance);
        let &mut (t0, wall0) = self.first.get_or_insert((o.time, Instant::now()));
        let eta = match self.limit {
            Some(limit) => estimate(&self.trend, o.time, limit, o.time - t0, wall0.elapsed()),
            None => Eta::Unknown,
        };
        let msg = format!(
            "{}: t = {:.1} τ, Φ = {:.4}, z = {:.2}, max net force = {:.1e} a²P, stress error = {:.1e}, kinetic energy = {:.1e} Pa³ per bead, I = {:.1e}; {eta}",
            self.name,
            o.time,
            o.solid_fraction,
            2.0 * o.contacts as f64 / self.n.max(1) as f64,
            o.state.max_force,
            o.state.stress_error,
            o.state.kinetic_energy_per_bead,
            o.inertia_number,
        );
        let log = self.last_log.is_none_or(|t| o.time - t >= LOG_EVERY_TAU);
        if log {
            self.last_log = Some(o.time);
        }
        (msg, log)
    }
}
