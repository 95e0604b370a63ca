//! Equilibrium criteria of Sec. III B 2 (and IV B for moments), the periodic
//! observations of a run and its final report.

use glam::DVec3;
use isopack_core::ParamError;
use serde::{Deserialize, Serialize};

/// When a run counts as equilibrated (Sec. III B 2, IV B). All values in
/// reduced units (a = 1, m = 1, P = 1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Equilibrium {
    /// Largest accepted net force on a mobile bead (elastic contact forces
    /// plus external ones), in a²P.
    pub max_force: f64,
    /// Largest accepted net moment on a mobile bead, in a³P (frictional runs
    /// only: frictionless contacts exert no moment).
    pub max_moment: f64,
    /// Largest accepted `|σ^el_αα − Σ_α|/Σ_α` over α (stress-controlled runs
    /// only), with σ^el the elastic contact part of eq. 8.
    pub stress_tolerance: f64,
    /// Largest accepted kinetic energy per bead (translation relative to the
    /// affine motion, plus the part of each spin that the bead's contacts
    /// can act on: a contact-free rattler's spin, or a spin about the line
    /// of a bead's only contact, is undamped and acts on nothing), in Pa³.
    pub max_kinetic_energy_per_bead: f64,
    /// Interval between two checks, in τ; every check is also an
    /// [`Observation`].
    pub check_interval: f64,
    /// The paper's remedy for motion nothing damps (Sec. III B 2: "on
    /// setting all velocities to zero, it is observed that the sample does
    /// not regain kinetic energy"): when the kinetic energy has not halved
    /// over this many τ and the force, moment and stress criteria hold at a
    /// check, every velocity is set to zero (a quench, counted in
    /// [`RunReport::quenches`]) and the run goes on. The model has no
    /// tangential viscosity, so a spin about a nearly straight force chain,
    /// for one, is held by a tangential spring that only stores energy.
    /// Infinite: never.
    #[serde(default = "no_quench")]
    pub stall_window: f64,
}

fn no_quench() -> f64 {
    f64::INFINITY
}

impl Equilibrium {
    /// The paper's criteria: forces and moments below 1e-4, stresses within
    /// 1e-4 relative, kinetic energy per bead below 1e-8; checked every τ/2;
    /// a stalled kinetic energy is quenched after 25 τ.
    pub fn paper() -> Self {
        Equilibrium {
            max_force: 1e-4,
            max_moment: 1e-4,
            stress_tolerance: 1e-4,
            max_kinetic_energy_per_bead: 1e-8,
            check_interval: 0.5,
            stall_window: 25.0,
        }
    }

    /// Checks every field: the four thresholds must be > 0 and not NaN (+∞
    /// disables a criterion), `check_interval` finite and > 0,
    /// `stall_window` > 0 (+∞: never quench).
    pub fn validate(&self) -> Result<(), ParamError> {
        let thresholds = [
            ("max_force", self.max_force),
            ("max_moment", self.max_moment),
            ("stress_tolerance", self.stress_tolerance),
            (
                "max_kinetic_energy_per_bead",
                self.max_kinetic_energy_per_bead,
            ),
            ("stall_window", self.stall_window),
        ];
        for (field, value) in thresholds {
            if value.is_nan() || value <= 0.0 {
                return Err(ParamError {
                    field,
                    value,
                    reason: "must be > 0 (infinity disables the criterion)",
                });
            }
        }
        ParamError::positive("check_interval", self.check_interval)?;
        Ok(())
    }

    /// True when `state` satisfies every criterion.
    pub fn is_met(&self, state: &EquilibriumState) -> bool {
        self.is_balanced(state) && state.kinetic_energy_per_bead < self.max_kinetic_energy_per_bead
    }

    /// True when the force, moment and stress criteria hold.
    pub fn is_balanced(&self, state: &EquilibriumState) -> bool {
        state.max_force < self.max_force
            && state.max_moment < self.max_moment
            && state.stress_error < self.stress_tolerance
    }
}

/// Current values of the quantities the equilibrium criteria bound.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EquilibriumState {
    /// Largest net force (elastic + external) on a mobile bead, in a²P.
    pub max_force: f64,
    /// Largest net elastic moment on a mobile bead, in a³P.
    pub max_moment: f64,
    /// `max_α |σ^el_αα − Σ_α|/Σ_α` (0 for a fixed cell).
    pub stress_error: f64,
    /// Kinetic energy per bead, in Pa³.
    pub kinetic_energy_per_bead: f64,
}

/// One periodic observation of a run, for progress bars and time series.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Observation {
    /// Steps taken since the engine was built.
    pub step: u64,
    /// Time since the engine was built, in τ.
    pub time: f64,
    /// Solid fraction Φ.
    pub solid_fraction: f64,
    /// Cell lengths, in a.
    pub lengths: DVec3,
    /// Elastic pressure tr σ^el / 3, in P.
    pub pressure_elastic: f64,
    /// Kinetic pressure tr σ^kin / 3, in P.
    pub pressure_kinetic: f64,
    /// Number of contacts (pairs with positive deflection).
    pub contacts: usize,
    /// Largest `|L̇_α/L_α| τ` (eq. 23).
    pub inertia_number: f64,
    /// The criteria values.
    pub state: EquilibriumState,
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum RunOutcome {
    /// Every equilibrium criterion was met.
    Equilibrium,
    /// The time limit was reached first.
    TimeLimit,
}

/// What a run returns.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RunReport {
    /// Equilibrium reached, or time limit.
    pub outcome: RunOutcome,
    /// Duration of this run, in τ.
    pub duration: f64,
    /// Steps taken by this run.
    pub steps: u64,
    /// Final observation (criteria values, Φ, pressures, contacts).
    pub last: Observation,
    /// Coordination number z = 2 N_c / n over all beads (force-carrying
    /// contacts).
    pub coordination: f64,
    /// Times the velocities were set to zero (see
    /// [`Equilibrium::stall_window`]).
    #[serde(default)]
    pub quenches: u32,
}
