//! What each kind of step does to its input: the engines called with the
//! step's parameters.

use std::cell::{Cell, RefCell};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use isopack_core::{fcc_edge_cells, Beads, Friction, Material, Packing, ParamError};
use isopack_ed::{EdError, EdState, HardSpheres, LsParams, MeltParams, Thermal};
use isopack_io::{read_checkpoint, write_checkpoint};
use isopack_md::{
    CellControl, Checkpoint, Equilibrium, Md, MdParams, RunOutcome, RunProgress, StressControl,
};
use isopack_neighbors::in_spatial_order;
use serde::{Deserialize, Serialize};

use crate::outcome::{Collisions, LsInterval};
use crate::variants::check_melt_factor;
use crate::{
    dilate, in_pressure_units, lower_friction, Event, PrepError, Quench, Step, StepOutcome,
};

/// Hard spheres have no energy scale: kT = 1 only sets the time unit.
const TEMPERATURE: f64 = 1.0;
/// Diameter given to the gas's beads when they grow by LS: a pair that had
/// just collided in the melt may sit at 1 − ε (round-off of the rescaling
/// to a = 1), which the engine would refuse as an overlap; 1e-9 a less
/// leaves the growth itself unchanged (it runs to the target Φ).
const LS_START_DIAMETER: f64 = 1.0 - 1e-9;
/// Salts of the sample seed for the Maxwell velocities of the LS and mixing
/// stages, so that they do not repeat the gas's velocities.
const LS_SEED_SALT: u64 = 0x4c53_5f67_726f_7774;
const MIX_SEED_SALT: u64 = 0x4d49_585f_7374_6167;

/// How the pipeline runs a step: its index, and for an MD step its
/// checkpoint file, how often it saves it and the engine's threads.
pub(crate) struct StepRun {
    /// Index of the step in its procedure.
    pub index: usize,
    /// Checkpoint file of an MD step.
    pub checkpoint: PathBuf,
    /// A compression's checkpoint at its run's last check before the time
    /// limit, named after the step with its limit left out: a run of the
    /// same step with a later limit goes on from it.
    pub limit_checkpoint: Option<PathBuf>,
    /// Wall time between two checkpoints.
    pub every: Duration,
    /// Threads of the MD engine.
    pub md_threads: usize,
}

/// The checkpoint of a compression: the engine's and what the step itself
/// has gathered so far.
#[derive(Serialize, Deserialize)]
struct CompressCheckpoint {
    md: Checkpoint,
    /// Largest elastic pressure seen at the checks so far.
    peak_pressure: f64,
}

/// Runs `step` on `input` (checked beforehand to be present exactly when the
/// step needs one); an MD step runs and checkpoints as `step_run` says.
pub(crate) fn run_step(
    step: &Step,
    seed: u64,
    input: Option<Packing>,
    step_run: &StepRun,
    events: &mut dyn FnMut(Event<'_>),
) -> Result<(Packing, StepOutcome), PrepError> {
    match (step, input) {
        (
            Step::Gas {
                n,
                phi,
                material,
                melt_factor,
            },
            None,
        ) => melt(*n, *phi, *material, melt_factor.unwrap_or(1.0), seed),
        (
            Step::Compress {
                material,
                max_inertia_number,
                max_time,
                cell_mass_per_bead,
                quench,
            },
            Some(input),
        ) => {
            let dynamics = Dynamics {
                max_inertia_number: *max_inertia_number,
                max_time: *max_time,
                cell_mass_per_bead: *cell_mass_per_bead,
                quench: *quench,
            };
            compress(input, *material, &dynamics, step_run, events)
        }
        (
            Step::LsCompress {
                growth_rate,
                target_solid_fraction,
            },
            Some(input),
        ) => ls_compress(input, *growth_rate, *target_solid_fraction, seed),
        (Step::LowerFriction { friction }, Some(input)) => lower(input, *friction),
        (
            Step::Mix {
                dilation,
                collisions_per_bead,
            },
            Some(input),
        ) => mix(input, *dilation, *collisions_per_bead, seed),
        // check_shape has ruled the other combinations out.
        _ => unreachable!("step shape checked before running"),
    }
}

fn ed_error(step: &'static str) -> impl Fn(EdError) -> PrepError {
    move |source| PrepError::Ed {
        step: step.into(),
        source,
    }
}

/// A hard-sphere state as a packing at rest in units of its diameter, its
/// beads relabelled in spatial order (which speeds up the MD).
fn at_rest(state: &EdState, material: Material, step: &'static str) -> Result<Packing, PrepError> {
    let state = state.rescaled_to_unit_diameter().map_err(ed_error(step))?;
    Ok(in_spatial_order(Packing {
        cell: state.cell,
        beads: Beads::at_rest(state.positions),
        contacts: Vec::new(),
        material,
    }))
}

/// FCC → event-driven melting (continued to `melt_factor` times its
/// collisions) → velocities zeroed (Sec. III B 2).
fn melt(
    n: usize,
    phi: f64,
    material: Material,
    melt_factor: f64,
    seed: u64,
) -> Result<(Packing, StepOutcome), PrepError> {
    check_melt_factor(melt_factor)?;
    let k = fcc_edge_cells(n).ok_or(ParamError {
        field: "n",
        value: n as f64,
        reason: "the FCC start needs n = 4k³",
    })?;
    let thermal = Thermal {
        temperature: TEMPERATURE,
        seed,
    };
    let mut gas = HardSpheres::fcc(k, phi, thermal).map_err(ed_error("gas"))?;
    let report = gas.melt(&MeltParams::default()).map_err(ed_error("gas"))?;
    let mut collisions_per_bead = report.run.collisions_per_bead;
    if melt_factor > 1.0 {
        let more = (melt_factor - 1.0) * collisions_per_bead;
        collisions_per_bead += (gas.run_collisions_per_bead(more))
            .map_err(ed_error("gas"))?
            .collisions_per_bead;
    }
    let packing = at_rest(&gas.state(), material, "gas")?;
    let outcome = StepOutcome::Gas {
        collisions_per_bead,
        order_parameter: report.order_history.last().copied().unwrap_or(f64::NAN),
    };
    Ok((packing, outcome))
}

/// The dynamical parameters of a compression step.
struct Dynamics {
    max_inertia_number: Option<f64>,
    max_time: f64,
    cell_mass_per_bead: Option<f64>,
    quench: Option<Quench>,
}

impl Dynamics {
    /// The paper's criteria with this step's velocity resets.
    fn equilibrium(&self) -> Equilibrium {
        let paper = Equilibrium::paper();
        let stall_window = match self.quench {
            None => paper.stall_window,
            Some(Quench::Never) => f64::INFINITY,
            Some(Quench::AfterStall { window }) => window,
        };
        Equilibrium {
            stall_window,
            ..paper
        }
    }
}

/// The MD parameters of a compression of `n` beads: `material`, isotropic
/// stress P = 1 (its own pressure unit) with the step's I cap and cell
/// mass per bead (M = n·m when `None`), the engine's other defaults.
pub(crate) fn compress_params(
    material: Material,
    n: usize,
    max_inertia_number: Option<f64>,
    cell_mass_per_bead: Option<f64>,
) -> MdParams {
    let mut params = MdParams::new(material);
    params.cell = CellControl::Stress(StressControl {
        max_inertia_number,
        cell_mass: cell_mass_per_bead.map(|m| m * n as f64),
        ..StressControl::isotropic(1.0)
    });
    params
}

/// Stress-controlled MD at P = 1, in the units of `material`'s pressure,
/// from rest until equilibrium or `max_time`; records the largest elastic
/// pressure seen at the checks (an overshoot of P while the packing jams).
/// Goes on from the checkpoint of `step_run` when there is a usable one, and
/// saves one there every `step_run.every`.
fn compress(
    input: Packing,
    material: Material,
    dynamics: &Dynamics,
    step_run: &StepRun,
    events: &mut dyn FnMut(Event<'_>),
) -> Result<(Packing, StepOutcome), PrepError> {
    let md_error = |source| PrepError::Md {
        step: "compress".into(),
        source,
    };
    let params = MdParams {
        threads: step_run.md_threads,
        ..compress_params(
            material,
            input.n(),
            dynamics.max_inertia_number,
            dynamics.cell_mass_per_bead,
        )
    };
    let n = input.n();
    let (index, own_path) = (step_run.index, step_run.checkpoint.as_path());
    let own = checkpoint_at(own_path, index, &params, n, events).map(|state| (own_path, state));
    let limit = (step_run.limit_checkpoint.as_deref())
        .and_then(|path| checkpoint_at(path, index, &params, n, events).map(|state| (path, state)));
    // A limit checkpoint as far as this run's limit or beyond holds more
    // work than this run will do: it is neither used nor replaced.
    let before_limit =
        |(_, state): &(&Path, CompressCheckpoint)| state.md.elapsed() < dynamics.max_time;
    let keeps_later = limit.as_ref().is_some_and(|found| !before_limit(found));
    let from = (own.into_iter().chain(limit.filter(before_limit)))
        .find_map(|(path, state)| resumed(path, index, state, events));
    let (mut md, progress, peak) = match from {
        Some((md, progress, peak)) => (md, Some(progress), peak),
        None => {
            let mut md = Md::new(in_pressure_units(&input, material), params).map_err(md_error)?;
            md.zero_velocities();
            (md, None, f64::NEG_INFINITY)
        }
    };
    let peak_pressure = Cell::new(peak);
    let events = RefCell::new(events);
    let mut saved = Instant::now();
    let report = md
        .run_checkpointed(
            &dynamics.equilibrium(),
            dynamics.max_time,
            progress,
            &mut |obs| {
                peak_pressure.set(peak_pressure.get().max(obs.pressure_elastic));
                (events.borrow_mut())(Event::Md(obs))
            },
            &mut |paused| {
                let save = |path: &Path| {
                    let state = CompressCheckpoint {
                        md: paused.checkpoint(),
                        peak_pressure: peak_pressure.get(),
                    };
                    let error = write_checkpoint(path, &state)
                        .err()
                        .map(|e| PrepError::Cache {
                            path: path.to_path_buf(),
                            source: Box::new(e),
                        });
                    (events.borrow_mut())(Event::Checkpointed {
                        index: step_run.index,
                        path,
                        time: paused.time(),
                        error: error.as_ref(),
                    });
                };
                if paused.is_last_before_limit() && !keeps_later {
                    if let Some(path) = &step_run.limit_checkpoint {
                        save(path);
                    }
                }
                if saved.elapsed() >= step_run.every {
                    save(&step_run.checkpoint);
                    saved = Instant::now();
                }
            },
        )
        .map_err(md_error)?;
    let state = report.last.state;
    let peak_pressure = peak_pressure.get();
    let outcome = StepOutcome::Md {
        equilibrium: report.outcome == RunOutcome::Equilibrium,
        duration: report.duration,
        steps: report.steps,
        max_force: state.max_force,
        stress_error: state.stress_error,
        kinetic_energy_per_bead: state.kinetic_energy_per_bead,
        quenches: report.quenches,
        peak_pressure: peak_pressure.is_finite().then_some(peak_pressure),
    };
    Ok((md.packing(), outcome))
}

/// The compression checkpoint at `path`, read and checked (header,
/// checksum, decoding); an error names the file.
fn read_compress_checkpoint(path: &Path) -> Result<CompressCheckpoint, PrepError> {
    read_checkpoint(path).map_err(|e| PrepError::Cache {
        path: path.to_path_buf(),
        source: Box::new(e),
    })
}

/// Extension of a running compression's checkpoint.
pub(crate) const PARTIAL: &str = "partial";
/// Extension of the checkpoint a compression keeps at its last check
/// before its time limit.
pub(crate) const LIMIT: &str = "limit";

/// Whether `path` is named as a compression's checkpoint (`.partial` or
/// `.limit`), which [`checkpoint_packing`] reads.
pub fn is_checkpoint_file(path: &Path) -> bool {
    path.extension().is_some_and(|e| e == PARTIAL || e == LIMIT)
}

/// The packing of a compression in progress, from its checkpoint at
/// `path`, and the MD time of the checkpoint, in τ: read and checked whole
/// (header, checksum, the engine's parts), so that a running preparation
/// can be looked at (`isopack info`, `analyse`, `export`).
pub fn checkpoint_packing(path: &Path) -> Result<(f64, Packing), PrepError> {
    let state = read_compress_checkpoint(path)?;
    let time = state.md.time();
    let (md, _) = Md::resume(state.md).map_err(|source| PrepError::Md {
        step: "compress".into(),
        source,
    })?;
    Ok((time, md.packing()))
}

/// The compression checkpoint at `path` (step `index`), if there is one
/// and it belongs to this compression (`params`, `n` beads); one that does
/// not, or cannot be read, is reported as discarded.
fn checkpoint_at(
    path: &Path,
    index: usize,
    params: &MdParams,
    n: usize,
    events: &mut dyn FnMut(Event<'_>),
) -> Option<CompressCheckpoint> {
    if !path.exists() {
        return None;
    }
    let read = read_compress_checkpoint(path).and_then(|state| {
        if state.md.params() != params || state.md.n() != n {
            return Err(stale(
                path,
                format!("its MD parameters or bead count ({}) differ", state.md.n()),
            ));
        }
        Ok(state)
    });
    discarded_unless_ok(read, path, index, events)
}

/// The engine, run progress and peak pressure of the compression
/// checkpointed at `path` (step `index`), reported as resumed; a
/// checkpoint the engine refuses is reported as discarded.
fn resumed(
    path: &Path,
    index: usize,
    state: CompressCheckpoint,
    events: &mut dyn FnMut(Event<'_>),
) -> Option<(Md, RunProgress, f64)> {
    let time = state.md.elapsed();
    let resumed = Md::resume(state.md).map_err(|e| stale(path, e.to_string()));
    let (md, progress) = discarded_unless_ok(resumed, path, index, events)?;
    events(Event::Resumed { index, path, time });
    Some((md, progress, state.peak_pressure))
}

fn stale(path: &Path, problem: String) -> PrepError {
    PrepError::StaleCheckpoint {
        path: path.to_path_buf(),
        problem,
    }
}

/// `result`'s value, or `None` with its error reported as the checkpoint
/// at `path` discarded.
fn discarded_unless_ok<T>(
    result: Result<T, PrepError>,
    path: &Path,
    index: usize,
    events: &mut dyn FnMut(Event<'_>),
) -> Option<T> {
    result
        .map_err(|error| {
            events(Event::CacheDiscarded {
                index,
                path,
                error: &error,
            })
        })
        .ok()
}

/// Maxwell velocities → LS growth to `target` → rescaled to a = 1, at rest
/// (A', Sec. III B 2).
fn ls_compress(
    input: Packing,
    growth_rate: f64,
    target: f64,
    seed: u64,
) -> Result<(Packing, StepOutcome), PrepError> {
    let error = ed_error("ls-compress");
    let thermal = Thermal {
        temperature: TEMPERATURE,
        seed: seed ^ LS_SEED_SALT,
    };
    let s = &input.beads.s;
    let mut hs = HardSpheres::with_maxwell_velocities(input.cell, s, LS_START_DIAMETER, thermal)
        .map_err(&error)?;
    let params = LsParams {
        growth_rate,
        target_solid_fraction: target,
        ..LsParams::default()
    };
    let report = hs.ls_compress(&params).map_err(&error)?;
    let packing = at_rest(&hs.state(), input.material, "ls-compress")?;
    let intervals = report
        .intervals
        .iter()
        .map(|i| LsInterval {
            from: i.from,
            to: i.to,
            collisions: Collisions::from_per_bead(i.collisions_per_bead),
        })
        .collect();
    let outcome = StepOutcome::Ls {
        solid_fraction: packing.solid_fraction(),
        jammed: report.jammed,
        collisions: Collisions::from_per_bead(report.run.collisions_per_bead),
        intervals,
        rescalings: report.rescalings,
    };
    Ok((packing, outcome))
}

/// µ lowered, tangential forces projected onto the new cone (B).
fn lower(mut input: Packing, friction: Friction) -> Result<(Packing, StepOutcome), PrepError> {
    let projected = lower_friction(&mut input, friction)?;
    let outcome = StepOutcome::FrictionLowered {
        friction,
        contacts: input.contacts.len(),
        projected,
    };
    Ok((input, outcome))
}

/// Dilation by λ → Maxwell velocities → constant-volume collisions →
/// velocities zeroed (C, Sec. IV B 3).
fn mix(
    input: Packing,
    dilation: f64,
    collisions_per_bead: f64,
    seed: u64,
) -> Result<(Packing, StepOutcome), PrepError> {
    let max_input_overlap = (input.contacts.iter())
        .map(|c| c.overlap())
        .fold(0.0, f64::max);
    let dilated = dilate(&input, dilation)?;
    let thermal = Thermal {
        temperature: TEMPERATURE,
        seed: seed ^ MIX_SEED_SALT,
    };
    let s = &dilated.beads.s;
    let mut hs = match HardSpheres::with_maxwell_velocities(dilated.cell, s, 1.0, thermal) {
        Err(EdError::Overlap { i, j, distance, .. }) => {
            return Err(PrepError::StillOverlapping {
                dilation,
                i,
                j,
                distance,
            })
        }
        other => other.map_err(ed_error("mix"))?,
    };
    let report = hs
        .run_collisions_per_bead(collisions_per_bead)
        .map_err(ed_error("mix"))?;
    let packing = at_rest(&hs.state(), input.material, "mix")?;
    let outcome = StepOutcome::Mix {
        dilation,
        max_input_overlap,
        solid_fraction: packing.solid_fraction(),
        collisions: Collisions::from_per_bead(report.collisions_per_bead),
        reduced_pressure: report.reduced_pressure,
    };
    Ok((packing, outcome))
}
