//! Measurements over an event-driven run: the collisional pressure and
//! the run report.

use crate::HardSpheres;

/// Pressure from the collisional virial, accumulated over segments of a run
/// between which the kinetic energy may be reset (LS velocity rescaling):
/// `PV/(n kT) = 1 + ΣW / Σ(2Ē Δt)`, with Ē the mean kinetic energy of a
/// segment (the two-end average; exact at constant volume, where it is
/// constant).
#[derive(Debug, Clone, Copy)]
pub(crate) struct PressureMeter {
    t_start: f64,
    collisions_start: u64,
    t_mark: f64,
    virial_mark: f64,
    kinetic_mark: f64,
    sum_virial: f64,
    sum_energy_time: f64,
}

/// What a stretch of dynamics did and the pressure it measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunReport {
    /// Pair collisions in the run.
    pub collisions: u64,
    /// Collisions per bead in the run, `2 N_coll / n`.
    pub collisions_per_bead: f64,
    /// Duration of the run (time units of the velocities).
    pub duration: f64,
    /// Solid fraction Φ at the end.
    pub solid_fraction: f64,
    /// Compressibility factor PV/(n kT) from the collisional virial
    /// (1 when no time elapsed).
    pub reduced_pressure: f64,
    /// Pressure P = n kT Z / V (m = 1; units of mass·length⁻¹·time⁻²).
    pub pressure: f64,
}

impl PressureMeter {
    /// Starts measuring from the current state of `hs`.
    pub fn start(hs: &HardSpheres) -> Self {
        PressureMeter {
            t_start: hs.time(),
            collisions_start: hs.collisions(),
            t_mark: hs.time(),
            virial_mark: hs.collisional_virial(),
            kinetic_mark: hs.running_kinetic_energy(),
            sum_virial: 0.0,
            sum_energy_time: 0.0,
        }
    }

    /// Closes the current segment at the present state of `hs` and opens the
    /// next one; call it before and after any change of kinetic energy that
    /// is not a collision.
    pub fn mark(&mut self, hs: &HardSpheres) {
        let kinetic = hs.running_kinetic_energy();
        self.sum_virial += hs.collisional_virial() - self.virial_mark;
        self.sum_energy_time += (self.kinetic_mark + kinetic) * (hs.time() - self.t_mark);
        self.t_mark = hs.time();
        self.virial_mark = hs.collisional_virial();
        self.kinetic_mark = kinetic;
    }

    /// PV/(n kT) over the segments closed so far (1 if no time elapsed).
    pub fn reduced_pressure(&self) -> f64 {
        if self.sum_energy_time > 0.0 {
            1.0 + self.sum_virial / self.sum_energy_time
        } else {
            1.0
        }
    }

    /// Collisions since the start.
    pub fn collisions(&self, hs: &HardSpheres) -> u64 {
        hs.collisions() - self.collisions_start
    }

    /// Closes the last segment and reports the whole measurement.
    pub fn finish(mut self, hs: &HardSpheres) -> RunReport {
        self.mark(hs);
        let duration = hs.time() - self.t_start;
        let collisions = self.collisions(hs);
        let z = self.reduced_pressure();
        // n kT = (2/3) Ē with Ē the time-averaged kinetic energy.
        let n_kt = if duration > 0.0 {
            self.sum_energy_time / (3.0 * duration)
        } else {
            2.0 * hs.running_kinetic_energy() / 3.0
        };
        RunReport {
            collisions,
            collisions_per_bead: 2.0 * collisions as f64 / hs.len() as f64,
            duration,
            solid_fraction: hs.solid_fraction(),
            reduced_pressure: z,
            pressure: n_kt * z / hs.cell().volume(),
        }
    }
}
