//! The MD engine: state, the velocity-Verlet step and the run loop.

mod checkpoint;
mod kick;
mod observables;
mod passes;
mod setup;

use std::sync::Arc;

use glam::DVec3;
use isopack_contact::HertzMindlin;
use isopack_core::{Cell, Material, Packing};
use rayon::ThreadPool;

use crate::contacts::{AllowedPairs, BeadView, ContactLoop};
use crate::equilibrium::{Equilibrium, Observation, RunOutcome, RunReport};
use crate::params::{CellControl, ExternalForce, MdParams};
use crate::stress::CellDynamics;
use crate::MdError;
pub use checkpoint::{Checkpoint, Paused, RunProgress};
use isopack_neighbors::VerletList;
use isopack_simd::Simd;
use kick::{Kicks, VelocityKick};
use passes::Passes;
use setup::{check_packing, derived, thread_pool, Derived};

/// The bead whose `speed` is largest, a NaN counting as the largest (the
/// first such bead); 0 for no beads (an engine has at least two). When a
/// kick finds a bead beyond its limit or not finite, this bead is one.
fn fastest(v: &[DVec3], speed: impl Fn(DVec3) -> f64) -> usize {
    let rank = |b: usize| {
        let s = speed(v[b]);
        if s.is_nan() {
            f64::INFINITY
        } else {
            s
        }
    };
    (1..v.len()).fold(0, |best, b| if rank(b) > rank(best) { b } else { best })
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
    /// Contact slots and histories; after each evaluation the total force
    /// (contacts + external) and torque on each bead.
    contacts: ContactLoop,
    /// Diagonal of Σ F_ij ⊗ r_ij of the last evaluation (total forces).
    virial: DVec3,
    step: u64,
    time: f64,
    /// Steps completed when an error stopped the engine mid-step (its state
    /// is then part of one step and part of the next): no further stepping.
    broken_at: Option<u64>,
    /// Pool of the step, when it runs on more than one thread: every pass
    /// of a step (kicks, drift, validity check, list build, contact loop)
    /// runs on it, the step as one job, so the calling thread hands over
    /// once per step, not once per pass.
    pool: Option<Arc<ThreadPool>>,
    /// The per-bead passes, cut into chunks on the pool.
    passes: Passes,
    /// Instruction level of the contact loop, the kicks and the list.
    simd: Simd,
}

impl Md {
    /// Builds the engine from a packing (diameter 1). Contact histories are
    /// restored from `packing.contacts` (their tangential forces and
    /// deflections), so a run can resume exactly where another stopped.
    /// Forces are evaluated at once, without advancing time (so a lower µ
    /// in `params` already caps the restored tangential forces). A
    /// `Packing` does not carry the cell rate L̇: a stress-controlled run
    /// resumed from one starts with the cell at rest. The kernels run at
    /// the level `ISOPACK_SIMD` forces, or the best the CPU has
    /// ([`Simd::from_env`]: an unknown or unsupported level is
    /// [`MdError::Simd`]).
    pub fn new(packing: Packing, params: MdParams) -> Result<Md, MdError> {
        let simd = Simd::from_env()?;
        params.validate()?;
        let n = check_packing(&packing)?;
        let Derived {
            mobility,
            dt,
            dynamics,
        } = derived(&params, n)?;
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
        let mut neighbors = VerletList::new(1.0, params.skin)
            .map_err(|source| MdError::Neighbors { step: 0, source })?;
        neighbors.set_parallel(params.threads > 1);
        let mut md = Md {
            law: HertzMindlin::new(&params.material),
            neighbors,
            passes: Passes::new(n, params.threads),
            contacts: ContactLoop::new(params.threads),
            pool: thread_pool(params.threads)?,
            simd,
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
            virial: DVec3::ZERO,
            step: 0,
            time: 0.0,
            broken_at: None,
        };
        md.contacts.stash_records(&contacts);
        (md.contacts).only_between(AllowedPairs::new(
            md.params.contacts_only_between.as_deref(),
        ));
        md.on_pool(|md| {
            md.relist()?;
            md.evaluate_forces(0.0)
        })?;
        md.cell_accel = md.cell_acceleration(md.volume_stress_kinetic());
        Ok(md)
    }

    /// Runs `f` on the engine's pool (as one job), or here on one thread.
    /// Inside, rayon's parallel iterators run on that pool.
    fn on_pool<R: Send>(&mut self, f: impl FnOnce(&mut Md) -> R + Send) -> R {
        match self.pool.clone() {
            None => f(self),
            Some(pool) => pool.install(|| f(self)),
        }
    }

    /// Advances by one time step (velocity Verlet, see the crate docs).
    ///
    /// After an error the engine is left in the middle of a step, and every
    /// later call is [`MdError::Broken`]: build a new engine from a good
    /// packing. [`Md::packing`] still shows the failed state, to inspect it.
    pub fn step(&mut self) -> Result<(), MdError> {
        self.advance_unbroken(1)
    }

    /// [`advance`](Self::advance) on the pool, refused once an error has
    /// stopped the engine mid-step, and marking the engine broken on error.
    fn advance_unbroken(&mut self, steps: u64) -> Result<(), MdError> {
        self.unbroken()?;
        let result = self.on_pool(|md| md.advance(steps));
        if result.is_err() {
            self.broken_at = Some(self.step);
        }
        result
    }

    /// [`MdError::Broken`] once an error has stopped the engine mid-step.
    fn unbroken(&self) -> Result<(), MdError> {
        match self.broken_at {
            Some(steps_done) => Err(MdError::Broken { steps_done }),
            None => Ok(()),
        }
    }

    /// Advances by `steps` time steps on the current thread (on the pool's
    /// workers when there is a pool). Between two steps nothing changes
    /// the forces or the cell lengths, so the last half-kick of one step and
    /// the first of the next are one pass over the beads ([`Kicks::Twice`]):
    /// the bits of stepping one step at a time, with one pass fewer.
    fn advance(&mut self, steps: u64) -> Result<(), MdError> {
        if steps == 0 {
            return Ok(());
        }
        let half = 0.5 * self.dt;
        self.kick_beads(half, Kicks::Once)?;
        for left in (0..steps).rev() {
            self.kick_cell(half);
            self.drift()?;
            if !self.neighbors.is_valid(&self.cell, &self.s) {
                self.rebuild_neighbors()?;
            }
            self.evaluate_forces(self.dt)?;
            let kicks = if left == 0 { Kicks::Once } else { Kicks::Twice };
            let kinetic = self.kick_beads(half, kicks)?;
            self.cell_accel = self.cell_acceleration(kinetic);
            self.kick_cell(half);
            self.step += 1;
            self.time += self.dt;
        }
        Ok(())
    }

    /// Steps until `criteria` hold or `max_time` (in τ, may be infinite)
    /// has elapsed, calling `observer` at every check (every
    /// `criteria.check_interval`, and once at the start; the last interval
    /// is cut short to end at `max_time`).
    pub fn run(
        &mut self,
        criteria: &Equilibrium,
        max_time: f64,
        observer: &mut dyn FnMut(&Observation),
    ) -> Result<RunReport, MdError> {
        self.run_checkpointed(criteria, max_time, None, observer, &mut |_| {})
    }

    /// [`run`](Self::run), which can be stopped and resumed: at every check,
    /// before its observation, `pause` sees the run [`Paused`] and may save
    /// its [`checkpoint`](Paused::checkpoint). Given the `progress` that
    /// [`Md::resume`] returns with the engine (and the same `criteria`),
    /// the run goes on from that check bit for bit as if it had never
    /// stopped, and its report counts time and steps from the original
    /// start. The limit only decides where a run stops, so `max_time` may
    /// differ from the first run's: any limit not reached before the
    /// checkpoint gives the run that limit gives from the start (a run
    /// stopped by its limit goes on under a later one from its last check
    /// before the limit, [`Paused::is_last_before_limit`]). Pausing costs
    /// nothing when `pause` saves nothing.
    pub fn run_checkpointed(
        &mut self,
        criteria: &Equilibrium,
        max_time: f64,
        progress: Option<RunProgress>,
        observer: &mut dyn FnMut(&Observation),
        pause: &mut dyn FnMut(&Paused<'_>),
    ) -> Result<RunReport, MdError> {
        criteria.validate(max_time)?;
        self.unbroken()?;
        let mut progress = progress.unwrap_or_else(|| RunProgress::starting(self));
        let start = progress.start();
        let steps_per_check = ((criteria.check_interval / self.dt).ceil() as u64).max(1);
        loop {
            let elapsed = self.time - start.1;
            let remaining = ((max_time - elapsed) / self.dt).ceil() as u64;
            // On the grid of whole intervals, with the limit within the next.
            let on_grid = (self.step - start.0).is_multiple_of(steps_per_check);
            let last_before_limit = on_grid && elapsed < max_time && remaining <= steps_per_check;
            pause(&Paused {
                md: self,
                progress: &progress,
                last_before_limit,
            });
            let obs = self.observe();
            observer(&obs);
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
                    quenches: progress.stall().quenches,
                });
            }
            if progress.stall().is_stalled(criteria, &obs) {
                self.zero_velocities();
            }
            let steps = steps_per_check.min(remaining.max(1));
            // One hand-over to the pool per check, not per step.
            self.advance_unbroken(steps)?;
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

    /// Runs the kernels (contact loop, kicks, neighbour list) at the level
    /// `simd` from now on: every level gives the same bits.
    pub fn set_simd(&mut self, simd: Simd) {
        self.simd = simd;
        self.neighbors.set_simd(simd);
    }

    /// The instruction level of the kernels.
    pub fn simd(&self) -> Simd {
        self.simd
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

    /// `ṡ += h F/(m L)`, `ω += h Γ/I` for mobile beads, once or twice
    /// (the end of this step and the start of the next); returns
    /// Σ m (L ṡ)² per axis after the first kick. Fails on a non-finite
    /// velocity or a displacement per step beyond half the skin, naming the
    /// fastest bead (a non-finite one first) and the step whose kick failed.
    fn kick_beads(&mut self, h: f64, kicks: Kicks) -> Result<DVec3, MdError> {
        let l = self.cell.lengths();
        let limit = 0.5 * self.params.skin / self.dt;
        let kick = VelocityKick {
            h,
            lengths: l,
            limit2: limit * limit,
            kicks,
        };
        let (force, torque) = (self.contacts.force(), self.contacts.torque());
        let (kinetic, within) =
            (self.passes).kick_velocities(self.simd, &kick, &mut self.sdot, &self.mobility, force);
        if !(within.first && within.second) {
            let step = self.step + u64::from(within.first);
            let b = fastest(&self.sdot, |v| (v * l).length_squared());
            return Err(self.speed_error(step, b, self.sdot[b] * l));
        }
        if self.law.friction().is_frictional() {
            let hi = h / MOMENT_OF_INERTIA;
            let (omega, mobility) = (&mut self.omega, &self.mobility);
            if !(self.passes).kick_spins(self.simd, hi, kicks, omega, mobility, torque) {
                let b = fastest(&self.omega, DVec3::length_squared);
                return Err(MdError::NonFinite {
                    step: self.step,
                    bead: b as u32,
                });
            }
        }
        Ok(kinetic)
    }

    fn speed_error(&self, step: u64, bead: usize, velocity: DVec3) -> MdError {
        if velocity.is_finite() {
            MdError::TooFast {
                step,
                bead: bead as u32,
                displacement: velocity.length() * self.dt,
                skin: self.params.skin,
            }
        } else {
            MdError::NonFinite {
                step,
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
        self.passes.drift(dt, &mut self.s, &self.sdot);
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
        self.contacts.stash();
        self.relist()
    }

    /// Wraps the positions, builds the list and lays the stashed histories
    /// onto it.
    fn relist(&mut self) -> Result<(), MdError> {
        self.passes.wrap(&mut self.s);
        self.neighbors
            .build(&self.cell, &self.s)
            .map_err(|source| MdError::Neighbors {
                step: self.step,
                source,
            })?;
        let (pairs, rows) = (self.neighbors.pairs(), self.neighbors.row_offsets());
        self.contacts.restore(pairs, rows);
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
        let pool = self.pool.as_deref();
        let totals = self.contacts.evaluate(self.simd, &self.law, &view, pool);
        let force = self.contacts.force_mut();
        for ExternalForce { bead, force: f } in &self.params.external_forces {
            force[*bead as usize] += *f;
        }
        self.virial = totals.virial;
        let overlap = totals.deepest;
        if overlap > self.params.max_overlap {
            let (i, j) = self.contacts.deepest_pair();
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
