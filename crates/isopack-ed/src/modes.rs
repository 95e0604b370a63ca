//! The three procedures of the paper built on the event loop: constant-volume
//! runs (C samples' mixing, Sec. IV B 3), melting an FCC crystal (Sec. III B 2)
//! and Lubachevsky–Stillinger compression (A' samples, Sec. III B 2–3).

use isopack_core::{fcc, fcc_edge_cells, ParamError};

use crate::engine::{Limits, Stop};
use crate::measure::PressureMeter;
use crate::{fcc_order_parameter, EdError, HardSpheres, RunReport, Thermal};

/// Solid fraction of the FCC crystal at contact, π/(3√2): no LS target may
/// exceed it.
const PHI_MAX: f64 = 0.740_480_489_693_061;

/// Most collisions one request may ask for, 2⁶², leaving headroom in the
/// u64 collision counters.
const MAX_COLLISIONS: f64 = 4.611_686_018_427_388e18;

/// How [`HardSpheres::melt`] decides that the crystal has melted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeltParams {
    /// Collisions per bead between two measurements of the order parameter.
    pub check_every: f64,
    /// Gas level of `√n · ψ`, ψ the FCC order parameter: for a gas `n ψ_k²`
    /// is exponential with mean 1 for each k, so 3 is exceeded by one of the
    /// seven k with probability 7e⁻⁹ ≈ 9e−4.
    pub gas_level: f64,
    /// Consecutive measurements below the gas level required.
    pub confirmations: u32,
    /// Give up (error) after this many collisions per bead.
    pub max_collisions_per_bead: f64,
}

impl Default for MeltParams {
    fn default() -> Self {
        MeltParams {
            check_every: 1.0,
            gas_level: 3.0,
            confirmations: 3,
            max_collisions_per_bead: 1000.0,
        }
    }
}

/// Outcome of [`HardSpheres::melt`].
#[derive(Debug, Clone, PartialEq)]
pub struct MeltReport {
    /// The melting run, with its pressure.
    pub run: RunReport,
    /// `√n · ψ` at every measurement, the first at the start.
    pub order_history: Vec<f64>,
}

/// Lubachevsky–Stillinger compression parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct LsParams {
    /// Growth rate γ of the diameter in units of the r.m.s. speed:
    /// dσ/dt = γ·√(2E/n), E the kinetic energy at the start, held by
    /// rescaling (paper: 1e-2).
    pub growth_rate: f64,
    /// Stop when Φ reaches this (A': 0.61).
    pub target_solid_fraction: f64,
    /// Ascending Φ values; collisions per bead are reported between
    /// consecutive ones (paper: 0.49, 0.58, 0.61).
    pub phi_breaks: Vec<f64>,
    /// Velocities are scaled back to the start kinetic energy E whenever it
    /// exceeds (1 + tolerance)·E.
    pub kinetic_energy_tolerance: f64,
    /// Stop as jammed when PV/(n kT) over a pressure window exceeds this.
    pub jamming_reduced_pressure: f64,
    /// Length of a pressure window in collisions per bead.
    pub pressure_window: f64,
}

impl Default for LsParams {
    /// The paper's A' compression: γ = 1e-2 from the gas to Φ = 0.61.
    fn default() -> Self {
        LsParams {
            growth_rate: 1e-2,
            target_solid_fraction: 0.61,
            phi_breaks: vec![0.49, 0.58, 0.61],
            kinetic_energy_tolerance: 0.05,
            jamming_reduced_pressure: 1e6,
            pressure_window: 1.0,
        }
    }
}

/// Collisions per bead while Φ grew from `from` to `to`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhiInterval {
    /// Φ at the start of the interval.
    pub from: f64,
    /// Φ at its end (below the break if the run stopped inside it).
    pub to: f64,
    /// Collisions per bead, `2 N_coll / n`, in the interval.
    pub collisions_per_bead: f64,
}

/// Outcome of [`HardSpheres::ls_compress`].
#[derive(Debug, Clone, PartialEq)]
pub struct LsReport {
    /// The whole compression: collisions, duration, final Φ, pressure.
    pub run: RunReport,
    /// Collisions per bead between consecutive `phi_breaks` reached.
    pub intervals: Vec<PhiInterval>,
    /// PV/(n kT) over the last completed pressure window.
    pub last_window_reduced_pressure: f64,
    /// True if the run stopped on the jamming pressure, before the target Φ.
    pub jammed: bool,
    /// Number of velocity rescalings.
    pub rescalings: u64,
}

impl HardSpheres {
    /// An FCC crystal of n = 4k³ beads of diameter 1 at solid fraction `phi`
    /// in a cubic cell, with seeded Maxwell–Boltzmann velocities.
    pub fn fcc(k: usize, phi: f64, thermal: Thermal) -> Result<Self, EdError> {
        let (cell, s) = fcc(k, 1.0, phi)?;
        HardSpheres::with_maxwell_velocities(cell, &s, 1.0, thermal)
    }

    /// Runs at constant volume (no growth) for `per_bead` more collisions per
    /// bead on average (C samples: 50).
    pub fn run_collisions_per_bead(&mut self, per_bead: f64) -> Result<RunReport, EdError> {
        ParamError::non_negative("collisions_per_bead", per_bead)?;
        let count = self.collisions_for("collisions_per_bead", per_bead)?;
        let meter = PressureMeter::start(self);
        self.run(&Limits {
            until_time: f64::INFINITY,
            max_collisions: self.collisions() + count,
            max_kinetic_energy: f64::INFINITY,
        })?;
        Ok(meter.finish(self))
    }

    /// Runs at constant volume for a time `duration`; ends synchronised.
    pub fn run_for(&mut self, duration: f64) -> Result<RunReport, EdError> {
        ParamError::non_negative("duration", duration)?;
        let meter = PressureMeter::start(self);
        self.run(&Limits {
            until_time: self.time() + duration,
            max_collisions: u64::MAX,
            max_kinetic_energy: f64::INFINITY,
        })?;
        Ok(meter.finish(self))
    }

    /// Runs at constant volume until an FCC crystal has melted: the FCC
    /// order parameter ψ (see [`fcc_order_parameter`]) stays below
    /// `gas_level / √n` for `confirmations` consecutive checks.
    ///
    /// Needs n = 4k³ beads in a cubic cell (the lattice of [`HardSpheres::fcc`]).
    pub fn melt(&mut self, params: &MeltParams) -> Result<MeltReport, EdError> {
        ParamError::positive("check_every", params.check_every)?;
        ParamError::positive("gas_level", params.gas_level)?;
        ParamError::non_negative("max_collisions_per_bead", params.max_collisions_per_bead)?;
        let n = self.len();
        let l = self.cell().lengths();
        let k = fcc_edge_cells(n)
            .filter(|_| l.x == l.y && l.y == l.z)
            .ok_or(EdError::NotFcc {
                n,
                lengths: l.to_array(),
            })?;
        let chunk = self.collisions_for("check_every", params.check_every)?;
        let meter = PressureMeter::start(self);
        let root_n = (n as f64).sqrt();
        let mut order_history = Vec::new();
        let mut below = 0;
        loop {
            let order = root_n * fcc_order_parameter(&self.state().positions, k);
            order_history.push(order);
            below = if order < params.gas_level {
                below + 1
            } else {
                0
            };
            if below >= params.confirmations {
                break;
            }
            let done = 2.0 * meter.collisions(self) as f64 / n as f64;
            if done >= params.max_collisions_per_bead {
                return Err(EdError::NotMelted {
                    collisions_per_bead: done,
                    order,
                });
            }
            self.run(&Limits {
                until_time: f64::INFINITY,
                max_collisions: self.collisions() + chunk,
                max_kinetic_energy: f64::INFINITY,
            })?;
        }
        Ok(MeltReport {
            run: meter.finish(self),
            order_history,
        })
    }

    /// Lubachevsky–Stillinger compression: diameters grow at
    /// `growth_rate × v_rms` with the LS collision rule, velocities are
    /// rescaled to the start kinetic energy whenever it has grown by the
    /// tolerance, until Φ reaches the target or the pressure says jammed.
    /// Growth stops at the end; diameters stay equal (σ = [`HardSpheres::diameter`]).
    pub fn ls_compress(&mut self, params: &LsParams) -> Result<LsReport, EdError> {
        let phi0 = self.solid_fraction();
        validate_ls(params, phi0)?;
        let window = self.collisions_for("pressure_window", params.pressure_window)?;
        let n = self.len() as f64;
        let kinetic0 = self.running_kinetic_energy();
        let growth = params.growth_rate * (2.0 * kinetic0 / n).sqrt();
        self.set_growth_rate(growth)?;
        let time_at = |hs: &HardSpheres, phi: f64| {
            hs.time() + (hs.diameter() * ((phi / hs.solid_fraction()).cbrt() - 1.0)) / growth
        };
        let t_target = time_at(self, params.target_solid_fraction);
        let t_breaks: Vec<f64> = params
            .phi_breaks
            .iter()
            .map(|&p| time_at(self, p))
            .collect();
        let mut crossed: Vec<u64> = Vec::with_capacity(t_breaks.len());
        let max_kinetic = kinetic0 * (1.0 + params.kinetic_energy_tolerance);
        let meter = PressureMeter::start(self);
        let mut pressure = PressureMeter::start(self);
        let (mut last_z, mut jammed, mut rescalings) = (f64::NAN, false, 0);
        loop {
            while crossed.len() < t_breaks.len() && t_breaks[crossed.len()] <= self.time() {
                crossed.push(self.collisions());
            }
            let next_break = t_breaks
                .get(crossed.len())
                .copied()
                .unwrap_or(f64::INFINITY);
            if self.time() >= t_target {
                break;
            }
            let stop = self.run(&Limits {
                until_time: t_target.min(next_break),
                max_collisions: self.collisions() - pressure.collisions(self) + window,
                max_kinetic_energy: max_kinetic,
            })?;
            match stop {
                Stop::Time => {}
                Stop::KineticEnergy => {
                    pressure.mark(self);
                    self.scale_velocities((kinetic0 / self.running_kinetic_energy()).sqrt());
                    pressure.mark(self);
                    rescalings += 1;
                }
                Stop::Collisions => {
                    pressure.mark(self);
                    last_z = pressure.reduced_pressure();
                    pressure = PressureMeter::start(self);
                    if last_z > params.jamming_reduced_pressure {
                        jammed = true;
                        break;
                    }
                }
            }
        }
        self.set_growth_rate(0.0)?;
        let intervals = phi_intervals(self, &params.phi_breaks, &crossed, phi0);
        Ok(LsReport {
            run: meter.finish(self),
            intervals,
            last_window_reduced_pressure: last_z,
            jammed,
            rescalings,
        })
    }

    /// Number of collisions that makes `per_bead` (finite, >= 0) collisions
    /// per bead. More than 2⁶² is refused as `field`: the count would
    /// saturate the u64 counters (and the run would never end).
    fn collisions_for(&self, field: &'static str, per_bead: f64) -> Result<u64, ParamError> {
        let count = (0.5 * per_bead * self.len() as f64).round();
        if count < MAX_COLLISIONS {
            Ok(count as u64)
        } else {
            Err(ParamError {
                field,
                value: per_bead,
                reason: "asks for more than 2^62 collisions",
            })
        }
    }
}

fn validate_ls(params: &LsParams, phi0: f64) -> Result<(), EdError> {
    ParamError::positive("growth_rate", params.growth_rate)?;
    ParamError::positive("kinetic_energy_tolerance", params.kinetic_energy_tolerance)?;
    ParamError::positive("pressure_window", params.pressure_window)?;
    ParamError::positive("jamming_reduced_pressure", params.jamming_reduced_pressure)?;
    let target = params.target_solid_fraction;
    if !(target > phi0 && target < PHI_MAX) {
        return Err(ParamError {
            field: "target_solid_fraction",
            value: target,
            reason: "must lie above the start solid fraction and below π/(3√2)",
        }
        .into());
    }
    let ascending = params.phi_breaks.windows(2).all(|w| w[0] < w[1]);
    if let Some(&bad) = params.phi_breaks.iter().find(|p| !p.is_finite()) {
        return Err(ParamError {
            field: "phi_breaks",
            value: bad,
            reason: "must be finite",
        }
        .into());
    }
    if !ascending {
        return Err(ParamError {
            field: "phi_breaks",
            value: f64::NAN,
            reason: "must be strictly ascending",
        }
        .into());
    }
    Ok(())
}

/// Collisions per bead between consecutive breaks from the collision counts
/// at which the breaks were crossed; the last interval reached may be cut
/// short by the end of the run.
fn phi_intervals(hs: &HardSpheres, breaks: &[f64], crossed: &[u64], phi0: f64) -> Vec<PhiInterval> {
    let n = hs.len() as f64;
    (0..breaks.len().saturating_sub(1))
        .filter(|&k| k < crossed.len())
        .map(|k| {
            let (end, to) = match crossed.get(k + 1) {
                Some(&c) => (c, breaks[k + 1]),
                None => (hs.collisions(), hs.solid_fraction()),
            };
            PhiInterval {
                from: breaks[k].max(phi0),
                to,
                collisions_per_bead: 2.0 * (end - crossed[k]) as f64 / n,
            }
        })
        .collect()
}
