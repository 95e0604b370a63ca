//! The MD engine: state, the velocity-Verlet step and the run loop.

mod kick;
mod observables;

use observables::SpinFreedom;
mod setup;

use std::sync::Arc;

use glam::DVec3;
use isopack_contact::HertzMindlin;
use isopack_core::{Cell, Material, Packing, ParamError};
use rayon::ThreadPool;

use crate::contacts::ContactStore;
use crate::equilibrium::{Equilibrium, Observation, RunOutcome, RunReport};
use crate::forces::{evaluate_contacts, Accumulator, BeadView};
use crate::params::{CellControl, ExternalForce, MdParams};
use crate::stress::CellDynamics;
use crate::MdError;
use isopack_neighbors::VerletList;
use kick::{kick_spins, kick_velocities, VelocityKick};
use setup::{bead_index, check_packing, mobility, thread_pool};

/// Watches a run for kinetic energy that the dynamics no longer removes
/// ([`Equilibrium::stall_window`]).
#[derive(Debug, Default)]
struct Stall {
    /// Time and kinetic energy per bead when the current window opened.
    since: Option<(f64, f64)>,
    quenches: u32,
}

impl Stall {
    /// Whether to quench now: the window is over, the kinetic energy has
    /// not halved in it, and the forces are balanced at this check (they
    /// need not have been all along: the undamped motion itself can stir
    /// them). A window whose energy halved, or a quench, opens a new one.
    fn is_stalled(&mut self, criteria: &Equilibrium, obs: &Observation) -> bool {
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

/// Moment of inertia of a solid sphere of mass m = 1 and diameter a = 1:
/// (2/5) m (a/2)² = m a²/10.
const MOMENT_OF_INERTIA: f64 = 0.1;

/// Stress-controlled molecular dynamics of Hertz–Mindlin beads (see the
/// crate docs for the equations and the integrator).
#[derive(Debug, Clone)]
pub struct Md {
    params: MdParams,
    law: HertzMindlin,
    dt: f64,
    cell: Cell,
    /// L̇, in a/τ.
    cell_rate: DVec3,
    /// L̈ at the current time, in a/τ².
    cell_accel: DVec3,
    dynamics: Option<CellDynamics>,
    /// Fractional positions, wrapped only at list rebuilds.
    s: Vec<DVec3>,
    /// Fractional velocities ṡ, in 1/τ.
    sdot: Vec<DVec3>,
    omega: Vec<DVec3>,
    /// 0 for frozen beads, 1 for mobile ones (multiplies every kick).
    mobility: Vec<f64>,
    neighbors: VerletList,
    store: ContactStore,
    /// One accumulator per chunk; after each evaluation `acc[0]` holds the
    /// total force (contacts + external) and torque on each bead.
    acc: Vec<Accumulator>,
    /// Diagonal of Σ F_ij ⊗ r_ij of the last evaluation (total forces).
    virial: DVec3,
    step: u64,
    time: f64,
    /// Pool of the contact loop, when it runs on more than one thread.
    pool: Option<Arc<ThreadPool>>,
    /// Diagnostics scratch: elastic net force and moment per bead.
    scratch_force: Vec<DVec3>,
    scratch_torque: Vec<DVec3>,
    /// Diagnostics scratch: which part of each bead's spin its contacts
    /// resist.
    scratch_spin: Vec<SpinFreedom>,
}

impl Md {
    /// Builds the engine from a packing (diameter 1). Contact histories are
    /// restored from `packing.contacts` (their tangential forces and
    /// deflections), so a run can resume exactly where another stopped.
    /// Forces are evaluated at once, without advancing time (so a lower µ
    /// in `params` already caps the restored tangential forces). A
    /// `Packing` does not carry the cell rate L̇: a stress-controlled run
    /// resumed from one starts with the cell at rest.
    pub fn new(packing: Packing, params: MdParams) -> Result<Md, MdError> {
        params.validate()?;
        let n = check_packing(&packing)?;
        let mobility = mobility(&params, n)?;
        for f in &params.external_forces {
            if f.bead as usize >= n {
                return Err(bead_index("external_forces", f.bead, n));
            }
            if !f.force.is_finite() {
                return Err(MdError::Packing(format!(
                    "external force on bead {} is not finite",
                    f.bead
                )));
            }
        }
        let dt = params
            .time_step
            .resolve(&params.material, params.cell.reference_pressure())?;
        let dynamics = match &params.cell {
            CellControl::Fixed => None,
            CellControl::Stress(control) => Some(CellDynamics::new(control, n)),
        };
        let Packing {
            cell,
            beads,
            contacts,
            ..
        } = packing;
        let lengths = cell.lengths();
        let sdot = (beads.vel.iter().zip(&mobility))
            .map(|(v, m)| *v / lengths * *m)
            .collect();
        let omega = (beads.omega.iter().zip(&mobility))
            .map(|(w, m)| *w * *m)
            .collect();
        let mut md = Md {
            law: HertzMindlin::new(&params.material),
            neighbors: VerletList::new(1.0, params.skin)
                .map_err(|source| MdError::Neighbors { step: 0, source })?,
            acc: vec![Accumulator::default(); params.threads],
            pool: thread_pool(params.threads)?,
            params,
            dt,
            cell,
            cell_rate: DVec3::ZERO,
            cell_accel: DVec3::ZERO,
            dynamics,
            s: beads.s,
            sdot,
            omega,
            mobility,
            store: ContactStore::default(),
            virial: DVec3::ZERO,
            step: 0,
            time: 0.0,
            scratch_force: vec![DVec3::ZERO; n],
            scratch_torque: vec![DVec3::ZERO; n],
            scratch_spin: vec![SpinFreedom::Free; n],
        };
        md.store.stash_records(&contacts, 1.0);
        md.relist()?;
        md.evaluate_forces(0.0)?;
        md.cell_accel = md.cell_acceleration(md.volume_stress_kinetic());
        Ok(md)
    }

    /// Advances by one time step (velocity Verlet, see the crate docs).
    pub fn step(&mut self) -> Result<(), MdError> {
        let half = 0.5 * self.dt;
        self.kick_beads(half)?;
        self.kick_cell(half);
        self.drift()?;
        if !self.neighbors.is_valid(&self.cell, &self.s) {
            self.rebuild_neighbors()?;
        }
        self.evaluate_forces(self.dt)?;
        let kinetic = self.kick_beads(half)?;
        self.cell_accel = self.cell_acceleration(kinetic);
        self.kick_cell(half);
        self.step += 1;
        self.time += self.dt;
        Ok(())
    }

    /// Steps until `criteria` hold or `max_time` (in τ, may be infinite)
    /// has elapsed, calling `observer` at every check (every
    /// `criteria.check_interval`, and once at the start).
    pub fn run(
        &mut self,
        criteria: &Equilibrium,
        max_time: f64,
        observer: &mut dyn FnMut(&Observation),
    ) -> Result<RunReport, MdError> {
        criteria.validate()?;
        if max_time.is_nan() || max_time < 0.0 {
            return Err(ParamError {
                field: "max_time",
                value: max_time,
                reason: "must be >= 0 (infinity runs until equilibrium)",
            }
            .into());
        }
        let start = (self.step, self.time);
        let steps_per_check = ((criteria.check_interval / self.dt).ceil() as u64).max(1);
        let mut stall = Stall::default();
        loop {
            let obs = self.observe();
            observer(&obs);
            let elapsed = self.time - start.1;
            let outcome = if criteria.is_met(&obs.state) {
                Some(RunOutcome::Equilibrium)
            } else if elapsed >= max_time {
                Some(RunOutcome::TimeLimit)
            } else {
                None
            };
            if let Some(outcome) = outcome {
                return Ok(RunReport {
                    outcome,
                    duration: elapsed,
                    steps: self.step - start.0,
                    last: obs,
                    coordination: 2.0 * obs.contacts as f64 / self.n() as f64,
                    quenches: stall.quenches,
                });
            }
            if stall.is_stalled(criteria, &obs) {
                self.zero_velocities();
            }
            let remaining = ((max_time - elapsed) / self.dt).ceil() as u64;
            for _ in 0..steps_per_check.min(remaining.max(1)) {
                self.step()?;
            }
        }
    }

    /// Number of beads.
    pub fn n(&self) -> usize {
        self.s.len()
    }

    /// Time step, in τ.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Time since the engine was built, in τ.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps taken since the engine was built.
    pub fn steps(&self) -> u64 {
        self.step
    }

    /// Neighbour-list builds so far, the first at construction (rebuild
    /// statistics: steps per build measure how much of the skin a step uses).
    pub fn list_builds(&self) -> u64 {
        self.neighbors.build_count()
    }

    /// The cell.
    pub fn cell(&self) -> &Cell {
        &self.cell
    }

    /// Cell length rates L̇, in a/τ.
    pub fn cell_rate(&self) -> DVec3 {
        self.cell_rate
    }

    /// The parameters in force.
    pub fn params(&self) -> &MdParams {
        &self.params
    }

    /// Replaces the contact material mid-run (procedure B lowers µ). Stored
    /// tangential forces are kept and meet the new Coulomb limit at the next
    /// step. The time step is re-derived from the rule in the parameters.
    pub fn set_material(&mut self, material: Material) -> Result<(), MdError> {
        let dt = self
            .params
            .time_step
            .resolve(&material, self.params.cell.reference_pressure())?;
        self.params.material = material;
        self.law = HertzMindlin::new(&material);
        self.dt = dt;
        Ok(())
    }

    /// Replaces the cell control (prescribed stresses, M, I_max) mid-run; a
    /// fixed cell stops at once.
    pub fn set_cell_control(&mut self, control: CellControl) -> Result<(), MdError> {
        let mut params = self.params.clone();
        params.cell = control;
        params.validate()?;
        self.dynamics = match &control {
            CellControl::Fixed => None,
            CellControl::Stress(c) => Some(CellDynamics::new(c, self.n())),
        };
        self.params = params;
        if self.dynamics.is_none() {
            self.cell_rate = DVec3::ZERO;
        }
        self.cell_accel = self.cell_acceleration(self.volume_stress_kinetic());
        Ok(())
    }

    /// Sets every bead velocity, spin and the cell rate to zero.
    pub fn zero_velocities(&mut self) {
        self.sdot.fill(DVec3::ZERO);
        self.omega.fill(DVec3::ZERO);
        self.cell_rate = DVec3::ZERO;
    }

    /// `ṡ += h F/(m L)`, `ω += h Γ/I` for mobile beads; returns
    /// Σ m (L ṡ)² per axis after the kick. Fails on a non-finite velocity or
    /// a displacement per step beyond half the skin, naming the first such
    /// bead.
    fn kick_beads(&mut self, h: f64) -> Result<DVec3, MdError> {
        let l = self.cell.lengths();
        let limit = 0.5 * self.params.skin / self.dt;
        let kick = VelocityKick {
            h,
            lengths: l,
            limit2: limit * limit,
        };
        let acc = &self.acc[0];
        let (kinetic, within) = kick_velocities(&kick, &mut self.sdot, &self.mobility, &acc.force);
        if !within {
            let speeding = |v: &DVec3| {
                let within = (*v * l).length_squared() <= kick.limit2;
                !within
            };
            let b = self.sdot.iter().position(speeding).unwrap_or_default();
            return Err(self.speed_error(b, self.sdot[b] * l));
        }
        if self.law.friction().is_frictional() {
            let hi = h / MOMENT_OF_INERTIA;
            if !kick_spins(hi, &mut self.omega, &self.mobility, &acc.torque) {
                let b = self.omega.iter().position(|w| !w.is_finite());
                return Err(MdError::NonFinite {
                    step: self.step,
                    bead: b.unwrap_or_default() as u32,
                });
            }
        }
        Ok(kinetic)
    }

    fn speed_error(&self, bead: usize, velocity: DVec3) -> MdError {
        if velocity.is_finite() {
            MdError::TooFast {
                step: self.step,
                bead: bead as u32,
                displacement: velocity.length() * self.dt,
                skin: self.params.skin,
            }
        } else {
            MdError::NonFinite {
                step: self.step,
                bead: bead as u32,
            }
        }
    }

    /// `L̇ += h L̈`, then the strain-rate cap.
    fn kick_cell(&mut self, h: f64) {
        if let Some(d) = &self.dynamics {
            self.cell_rate = d.cap(self.cell_rate + h * self.cell_accel, self.cell.lengths());
        }
    }

    /// `s += dt ṡ`, `L += dt L̇`.
    fn drift(&mut self) -> Result<(), MdError> {
        let dt = self.dt;
        for (s, v) in self.s.iter_mut().zip(&self.sdot) {
            *s += dt * *v;
        }
        if self.dynamics.is_some() {
            let lengths = self.cell.lengths() + dt * self.cell_rate;
            let min = 2.0 * (1.0 + self.params.skin);
            if !lengths.is_finite() || lengths.min_element() <= min {
                return Err(MdError::Cell {
                    step: self.step,
                    lengths,
                    reason: format!("each length must exceed 2(a + skin) = {min} a"),
                });
            }
            self.cell = Cell::new(lengths).map_err(|e| MdError::Cell {
                step: self.step,
                lengths,
                reason: e.to_string(),
            })?;
        }
        Ok(())
    }

    /// Rebuilds the list, carrying the histories over.
    fn rebuild_neighbors(&mut self) -> Result<(), MdError> {
        self.store.stash();
        self.relist()
    }

    /// Wraps the positions, builds the list and lays the stashed histories
    /// onto it.
    fn relist(&mut self) -> Result<(), MdError> {
        for s in &mut self.s {
            *s = Cell::wrap(*s);
        }
        self.neighbors
            .build(&self.cell, &self.s)
            .map_err(|source| MdError::Neighbors {
                step: self.step,
                source,
            })?;
        let (pairs, rows) = (self.neighbors.pairs(), self.neighbors.row_offsets());
        self.store.restore(pairs, rows, self.acc.len());
        Ok(())
    }

    /// Contact forces at the current positions (relative motion accrued over
    /// `dt`), reduced into `acc[0]`, plus the external forces.
    fn evaluate_forces(&mut self, dt: f64) -> Result<(), MdError> {
        let view = BeadView {
            lengths: self.cell.lengths(),
            strain_rate: self.cell_rate / self.cell.lengths(),
            s: &self.s,
            sdot: &self.sdot,
            omega: &self.omega,
            dt,
        };
        let (law, store, acc) = (&self.law, &mut self.store, &mut self.acc);
        match &self.pool {
            None => evaluate_contacts(law, &view, store, acc),
            Some(pool) => pool.install(|| evaluate_contacts(law, &view, store, acc)),
        }
        let (first, rest) = self.acc.split_at_mut(1);
        let total = &mut first[0];
        for other in rest.iter() {
            for (f, g) in total.force.iter_mut().zip(&other.force) {
                *f += *g;
            }
            for (t, u) in total.torque.iter_mut().zip(&other.torque) {
                *t += *u;
            }
            total.virial += other.virial;
            total.deepest = total.deepest.max(other.deepest);
        }
        for ExternalForce { bead, force } in &self.params.external_forces {
            total.force[*bead as usize] += *force;
        }
        self.virial = total.virial;
        let overlap = total.deepest;
        if overlap > self.params.max_overlap {
            let (i, j) = self.store.deepest_pair();
            return Err(MdError::Overlap {
                step: self.step,
                i,
                j,
                overlap,
                limit: self.params.max_overlap,
            });
        }
        Ok(())
    }

    /// Σ m (L ṡ)² per axis.
    fn volume_stress_kinetic(&self) -> DVec3 {
        let l = self.cell.lengths();
        self.sdot.iter().map(|v| (*v * l) * (*v * l)).sum()
    }

    /// L̈ of eq. 7 from the kinetic term and the stored contact virial.
    fn cell_acceleration(&self, kinetic: DVec3) -> DVec3 {
        self.dynamics.map_or(DVec3::ZERO, |d| {
            d.acceleration(self.cell.lengths(), kinetic + self.virial)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::EquilibriumState;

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
