//! The pipeline: runs a procedure step by step, each result cached under
//! its key, every finished step read back instead of redone, and a long MD
//! step checkpointed as it runs, so that a stopped run resumes within it
//! (and one stopped by its time limit goes on under a later limit).

use std::path::{Path, PathBuf};
use std::time::Duration;

use isopack_core::Packing;
use isopack_io::{read_snapshot, write_snapshot, Provenance, Snapshot};
use isopack_md::Observation;
use serde::{Deserialize, Serialize};

use crate::steps::{run_step, StepRun, LIMIT, PARTIAL};
use crate::{step_key, PrepError, Procedure, Step, StepOutcome};

/// Wall time between two checkpoints of an MD step, by default.
pub const CHECKPOINT_EVERY: Duration = Duration::from_secs(300);

/// Runs procedures and keeps every finished step's packing in `cache_dir`,
/// and the checkpoints of the MD step in progress beside them.
#[derive(Debug, Clone)]
pub struct Pipeline {
    cache_dir: PathBuf,
    checkpoint_every: Duration,
    md_threads: usize,
}

/// Progress of a pipeline, for progress bars and logs.
#[derive(Debug)]
pub enum Event<'a> {
    /// Step `index` of `steps` starts; `cached` when its result is read
    /// from the cache.
    StepStarted {
        /// Index in the procedure.
        index: usize,
        /// Number of steps of the procedure.
        steps: usize,
        /// The step and its parameters.
        step: &'a Step,
        /// True when the result is already in the cache.
        cached: bool,
    },
    /// The cache file of step `index`, or its checkpoint, exists but cannot
    /// be used (damaged, unreadable, or recording another step): it is
    /// ignored and the step is run again (from its start), and the new
    /// result replaces it.
    CacheDiscarded {
        /// Index in the procedure.
        index: usize,
        /// The cache file.
        path: &'a Path,
        /// Why it was not used.
        error: &'a PrepError,
    },
    /// A periodic observation of an MD stage.
    Md(&'a Observation),
    /// Step `index` goes on from its checkpoint at `path`, taken at `time`
    /// (τ) into the step.
    Resumed {
        /// Index in the procedure.
        index: usize,
        /// The checkpoint.
        path: &'a Path,
        /// MD time of the checkpoint, in τ.
        time: f64,
    },
    /// Step `index` saved its state at `time` (τ) to `path`; `error` when
    /// it could not (the step goes on, and tries again later).
    Checkpointed {
        /// Index in the procedure.
        index: usize,
        /// The checkpoint.
        path: &'a Path,
        /// MD time of the checkpoint, in τ.
        time: f64,
        /// Why the checkpoint could not be written, if it could not.
        error: Option<&'a PrepError>,
    },
    /// Step `index` has finished and its result is stored.
    StepFinished {
        /// Index in the procedure.
        index: usize,
        /// How it ended.
        record: &'a StepRecord,
    },
}

/// A finished step: what ran, with which seed, under which key, and how it
/// ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StepRecord {
    /// The step's parameters.
    pub step: Step,
    /// Cache key (hex) of the step's output.
    pub key: String,
    /// How it ended.
    pub outcome: StepOutcome,
}

impl Pipeline {
    /// A pipeline caching into `cache_dir` (created on first write), with
    /// a checkpoint of each MD step every [`CHECKPOINT_EVERY`].
    pub fn new(cache_dir: impl Into<PathBuf>) -> Self {
        Pipeline {
            cache_dir: cache_dir.into(),
            checkpoint_every: CHECKPOINT_EVERY,
            md_threads: 1,
        }
    }

    /// Runs each MD step on `threads` threads (isopack-md's own pool: for
    /// one large packing; 0 counts as 1). Results then differ from one
    /// thread's at round-off (bitwise repeatable for a thread count), so a
    /// count above 1 enters the key of each MD step and of every step
    /// after it.
    pub fn md_threads(mut self, threads: usize) -> Self {
        self.md_threads = threads.max(1);
        self
    }

    /// The cache key of `step` after the step keyed `parent` (`None` for
    /// the first) for the sample `seed`: [`step_key`], and for an MD step
    /// run on more than one thread, the thread count.
    pub fn key(&self, parent: Option<u64>, seed: u64, step: &Step) -> Result<u64, PrepError> {
        let key = step_key(parent, seed, step)?;
        Ok(match step {
            Step::Compress { .. } if self.md_threads > 1 => {
                step_key(Some(key), seed, &("md_threads", self.md_threads))?
            }
            _ => key,
        })
    }

    /// Checkpoints each MD step after every `every` of wall time (at the
    /// step's next check; zero: at every check). When a checkpoint is taken
    /// does not change the results: a resumed step gives the bits of one
    /// that never stopped.
    pub fn checkpoint_every(mut self, every: Duration) -> Self {
        self.checkpoint_every = every;
        self
    }

    /// The cache directory.
    pub fn cache_dir(&self) -> &Path {
        &self.cache_dir
    }

    /// The cache file of `step`'s output under its key.
    pub fn snapshot_path(&self, step: &Step, key: u64) -> PathBuf {
        (self.cache_dir).join(format!("{}-{key:016x}.snap", step.name()))
    }

    /// The checkpoint of `step` in progress under its key.
    pub fn checkpoint_path(&self, step: &Step, key: u64) -> PathBuf {
        (self.cache_dir).join(format!("{}-{key:016x}.{PARTIAL}", step.name()))
    }

    /// The limit checkpoint of a compression `step` after the step keyed
    /// `parent`, for the sample `seed`: its run's last check before the
    /// time limit (at most one check interval before it), kept under the
    /// key of the step with its limit left out, so that the same step with
    /// a later limit (a longer `max_time`) goes on from there instead of
    /// from its start, with the bits of a run given the later limit from
    /// the start. `None` for the steps without a limit.
    pub fn limit_checkpoint_path(
        &self,
        parent: Option<u64>,
        seed: u64,
        step: &Step,
    ) -> Result<Option<PathBuf>, PrepError> {
        let Some(unlimited) = step.without_time_limit() else {
            return Ok(None);
        };
        let key = self.key(parent, seed, &unlimited)?;
        Ok(Some(
            self.cache_dir
                .join(format!("{}-{key:016x}.{LIMIT}", step.name())),
        ))
    }

    /// Runs `procedure` for the sample with `seed`, reusing every step already
    /// in the cache, and returns the final packing with one record per step.
    /// The procedure is checked first ([`Procedure::validate`]): a bad
    /// parameter costs no work.
    pub fn run(
        &self,
        procedure: &Procedure,
        seed: u64,
        events: &mut dyn FnMut(Event<'_>),
    ) -> Result<(Packing, Vec<StepRecord>), PrepError> {
        procedure.validate()?;
        std::fs::create_dir_all(&self.cache_dir).map_err(|source| {
            let path = self.cache_dir.clone();
            cache_error(
                &path,
                isopack_io::IoError::File {
                    op: "create directory",
                    path: path.clone(),
                    source,
                },
            )
        })?;
        let mut parent: Option<u64> = None;
        let mut packing: Option<Packing> = None;
        let mut records = Vec::with_capacity(procedure.steps.len());
        for (index, step) in procedure.steps.iter().enumerate() {
            check_shape(procedure, index, step, packing.is_some())?;
            let key = self.key(parent, seed, step)?;
            let path = self.snapshot_path(step, key);
            let key_hex = format!("{key:016x}");
            let step_run = StepRun {
                index,
                checkpoint: self.checkpoint_path(step, key),
                limit_checkpoint: self.limit_checkpoint_path(parent, seed, step)?,
                every: self.checkpoint_every,
                md_threads: self.md_threads,
            };
            let cached = path
                .exists()
                .then(|| read_cached(&path, &key_hex))
                .and_then(|read| {
                    read.map_err(|error| {
                        events(Event::CacheDiscarded {
                            index,
                            path: &path,
                            error: &error,
                        })
                    })
                    .ok()
                });
            events(Event::StepStarted {
                index,
                steps: procedure.steps.len(),
                step,
                cached: cached.is_some(),
            });
            let (out, record) = if let Some(found) = cached {
                found
            } else {
                let (out, outcome) = run_step(step, seed, packing.take(), &step_run, events)?;
                let record = StepRecord {
                    step: step.clone(),
                    key: key_hex,
                    outcome,
                };
                let mut provenance = Provenance::new(&procedure.name, step.name(), seed, &record)
                    .map_err(|source| {
                    cache_error(
                        &path,
                        isopack_io::IoError::Snapshot {
                            path: path.clone(),
                            source,
                        },
                    )
                })?;
                provenance.parent = parent.map(|p| format!("{p:016x}"));
                let snapshot = Snapshot {
                    packing: out,
                    provenance,
                };
                write_snapshot(&path, &snapshot).map_err(|e| cache_error(&path, e))?;
                (snapshot.packing, record)
            };
            // The stored step supersedes its checkpoint, also one that a run
            // stopped between storing and removing left behind; one whose
            // removal fails is never read again.
            let _ = std::fs::remove_file(&step_run.checkpoint);
            events(Event::StepFinished {
                index,
                record: &record,
            });
            records.push(record);
            packing = Some(out);
            parent = Some(key);
        }
        let packing = packing.ok_or(PrepError::Malformed {
            procedure: procedure.name.clone(),
            index: 0,
            step: String::new(),
            problem: "procedure has no step",
        })?;
        Ok((packing, records))
    }
}

fn check_shape(
    procedure: &Procedure,
    index: usize,
    step: &Step,
    has_input: bool,
) -> Result<(), PrepError> {
    let problem = match (step.needs_input(), has_input) {
        (true, false) => "needs an input packing but comes first",
        (false, true) => "starts from scratch but is not first",
        _ => return Ok(()),
    };
    Err(PrepError::Malformed {
        procedure: procedure.name.clone(),
        index,
        step: step.name().to_string(),
        problem,
    })
}

fn cache_error(path: &Path, source: isopack_io::IoError) -> PrepError {
    PrepError::Cache {
        path: path.to_path_buf(),
        source: Box::new(source),
    }
}

/// The cached output of the step with key `key` (hex), refused when the
/// file is damaged or records another key (a file copied or renamed by
/// hand). The key, not the step read back, is compared: the step's JSON
/// record need not give back its floats bit for bit.
fn read_cached(path: &Path, key: &str) -> Result<(Packing, StepRecord), PrepError> {
    let snapshot = read_snapshot(path).map_err(|e| cache_error(path, e))?;
    let record: StepRecord = serde_json::from_str(&snapshot.provenance.parameters)?;
    if record.key != key {
        return Err(PrepError::CacheRecord {
            path: path.to_path_buf(),
            key: record.key,
        });
    }
    Ok((snapshot.packing, record))
}
