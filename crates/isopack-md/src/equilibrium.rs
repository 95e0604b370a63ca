//! Equilibrium criteria of Sec. III B 2 (and IV B for moments), the policy
//! of a run towards them (validation of the criteria, the stall quench),
//! the periodic observations of a run and its final report.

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

    /// Checks the criteria and a run's `max_time` (in τ): the four
    /// thresholds and the stall window > 0 and not NaN (+∞ disables a
    /// criterion, or never quenches), a finite positive check interval, and
    /// `max_time ≥ 0` (infinity runs until equilibrium).
    pub fn validate(&self, max_time: f64) -> Result<(), ParamError> {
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
        if max_time.is_nan() || max_time < 0.0 {
            return Err(ParamError {
                field: "max_time",
                value: max_time,
                reason: "must be >= 0 (infinity runs until equilibrium)",
            });
        }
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

/// Watches a run for kinetic energy that the dynamics no longer removes
/// ([`Equilibrium::stall_window`]).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub(crate) struct Stall {
    /// Time and kinetic energy per bead when the current window opened.
    since: Option<(f64, f64)>,
    pub quenches: u32,
}

impl Stall {
    /// Whether to quench now: the window is over, the kinetic energy has
    /// not halved in it, and the forces are balanced at this check (they
    /// need not have been all along: the undamped motion itself can stir
    /// them). A window whose energy halved, or a quench, opens a new one.
    pub fn is_stalled(&mut self, criteria: &Equilibrium, obs: &Observation) -> bool {
        let energy = obs.state.kinetic_energy_per_bead;
        let (t0, e0) = *self.since.get_or_insert((obs.time, energy));
        if obs.time - t0 < criteria.stall_window {
            return false;
        }
        let halved = energy <= 0.5 * e0;
        if halved {
            self.since = Some((obs.time, energy));
            return false;
        }
        if !criteria.is_balanced(&obs.state) {
            return false;
        }
        self.since = Some((obs.time, 0.0));
        self.quenches += 1;
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(time: f64, max_force: f64, energy: f64) -> Observation {
        Observation {
            step: 0,
            time,
            solid_fraction: 0.6,
            lengths: DVec3::ONE,
            pressure_elastic: 1.0,
            pressure_kinetic: 0.0,
            contacts: 0,
            inertia_number: 0.0,
            state: EquilibriumState {
                max_force,
                max_moment: 0.0,
                stress_error: 0.0,
                kinetic_energy_per_bead: energy,
            },
        }
    }

    /// A kinetic energy that stays put is quenched at the first balanced
    /// check after the window, even if some checks in between were not
    /// balanced; one that halves within each window never is.
    #[test]
    fn only_a_stalled_energy_is_quenched() {
        let criteria = Equilibrium {
            stall_window: 10.0,
            ..Equilibrium::paper()
        };
        let mut stall = Stall::default();
        let quenched: Vec<f64> = (0..40)
            .map(f64::from)
            .filter(|&t| {
                let force = if (t as u32).is_multiple_of(3) {
                    1e-3
                } else {
                    1e-5
                };
                stall.is_stalled(&criteria, &check(t, force, 2e-7))
            })
            .collect();
        // Checks at multiples of 3 are unbalanced. The window from 0 ends
        // at 10 (balanced); after a quench, any energy counts as stalled:
        // the next windows end at 20 (balanced) and at 30 (unbalanced, so
        // the quench waits for 31).
        assert_eq!(quenched, [10.0, 20.0, 31.0]);
        assert_eq!(stall.quenches, 3);
        let mut decaying = Stall::default();
        for k in 0..100 {
            let t = f64::from(k);
            let energy = 1e-6 * (-t / 5.0).exp();
            assert!(
                !decaying.is_stalled(&criteria, &check(t, 1e-5, energy)),
                "t = {t}"
            );
        }
    }
}
