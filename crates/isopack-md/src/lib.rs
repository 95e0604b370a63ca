//! Stress-controlled molecular dynamics of Hertz–Mindlin beads in a periodic
//! rectangular cell: the engine that assembles every packing of Agnolin &
//! Roux (2007).
//!
//! What it does: [`Md`] integrates equal beads (a = 1, m = 1, moment of
//! inertia m a²/10) with contacts evaluated by
//! [`isopack_contact::HertzMindlin::update_lanes`], in a cell whose lengths L_α
//! follow the stress-control equation of motion:
//!
//! - beads, eq. 6 without the Parrinello–Rahman L̇ term (as in the paper):
//!   `r_i = L·s_i`, `m s̈_i = L⁻¹ F_i`, `I ω̇_i = Γ_i`;
//! - cell, eq. 7: `M L̈_α = (1/L_α)[L_α² Σ_i m (ṡ_i^α)² + Σ_{i<j} F_ij^α r_ij^α]
//!   − (Ω/L_α) Σ_α`, M = n m by default, with each `|L̇_α/L_α|` clipped so
//!   that the inertia number of eq. 23 stays below I_max;
//! - stress, eq. 8 (kinetic + contact parts) as an observable
//!   ([`Md::stress`], [`Md::elastic_stress`]);
//! - contact relative velocities include the affine part `(L̇/L)·r_ij`, so
//!   viscous forces and tangential increments see the cell deformation;
//! - equilibrium criteria of Sec. III B 2 and IV B ([`Equilibrium`]), checked
//!   by [`Md::run`], which reports periodic [`Observation`]s.
//!
//! Integrator: velocity Verlet in fractional coordinates, for the beads and
//! the three lengths together (half kick with F(t) and L̈(t), drift of s and
//! L, forces at t + dt, half kick). Contact forces at t + dt use the
//! half-step velocities for the viscous force and the slip (the usual DEM
//! choice); L̈ uses the full-step kinetic term. It assumes forces smooth over
//! a step (dt a small fraction of the Hertz contact time, see [`TimeStep`]).
//! With ζ = 0, µ = 0 and a fixed cell it is symplectic: energy (kinetic +
//! eq. 24 elastic) is conserved up to O(dt²) fluctuations without drift, and
//! momentum to round-off (pair forces are applied as exact opposites).
//! Within a run, the closing half kick of one step and the opening half kick
//! of the next are one pass over the beads, with the bits of two.
//!
//! The contact loop: each pair of the Verlet list that touches gets a
//! contact slot, which it keeps until the next list build (touching or not:
//! a separated pair evaluates as apart and the law leaves it a fresh
//! history); histories sit in blocks of 16 slots that
//! `HertzMindlin::update_lanes` updates in place. Each step, a geometry pass
//! watches the pairs without a slot for new contacts, and the slots go
//! through the law 16 at a time. At the AVX-512 level the loop and the
//! kicks are recompiled with AVX-512, and the loads through bead indices
//! are explicit gathers; the portable and the AVX-512 builds give the same
//! bits (tests check it). This is the crate's only `unsafe`: every call of
//! an AVX-512 build takes an `isopack_simd::Avx512` token, which exists
//! only where run-time detection found the instructions.
//!
//! Histories are carried over list rebuilds in linear time (each contact
//! (i, j) looked up in row i of the new list); a history is forgotten when its pair separates, or
//! leaves the list. Frozen beads keep their fractional coordinates;
//! constant external forces can act on chosen beads (treatment II of
//! rattlers, Sec. III E 1). Beads relabelled in spatial order
//! (`isopack_neighbors::in_spatial_order`) make the contact loop's memory
//! accesses faster (about 5 %).
//!
//! The kernels run at an instruction level given by an `isopack_simd`
//! token ([`Md::set_simd`]; by default the level `ISOPACK_SIMD` forces or
//! the best detected): the AVX-512 level runs the builds above, the AVX2
//! and portable levels the portable build; every level gives the same bits.
//!
//! With `MdParams::threads` > 1 every pass of a step runs on the engine's
//! rayon pool, the step handed over as one job: kicks, drift and wrap over
//! fixed runs of beads, the list's validity check and pair search, the
//! contact loop (one chunk of pairs per thread, each with its own force
//! accumulator) and the reduction of the chunk forces over runs of beads.
//! Sums are taken over fixed chunks in chunk order, so a thread count
//! repeats its own bits; one thread runs the serial code.
//!
//! Checkpoints: [`Md::run_checkpointed`] shows its caller the run
//! [`Paused`] at every check, whose [`Checkpoint`] (serde) holds the whole
//! state: positions, velocities, spins, cell and cell rate, contact slots
//! in their order, the list's build positions, and where the run started
//! and its stall watch. [`Md::resume`] rebuilds the engine from it (the
//! list rebuilt from its build positions gives the same pairs in the same
//! order) and the run goes on bit for bit as if it had not stopped, on the
//! same thread count; a checkpoint whose parts disagree is an error.
//!
//! Errors ([`MdError`]) name the step and the bead or pair. One raised
//! while stepping leaves the engine part-way through a step, so the engine
//! then refuses to step or run again ([`MdError::Broken`]); its state can
//! still be read ([`Md::packing`]) to see what went wrong.
//!
//! Seeded packings for tests and benchmarks (`random_loose_packing`,
//! `compressed_random_packing`, `dense_frictional_workload`, and
//! `dense_frictional_workload_at` / `tiled_packing` for large n) are behind
//! the `workloads` feature, with the `rand` dependency they need.
//!
//! Example: two beads pressed together by opposite external forces F in a
//! fixed cell settle, damped, at the Hertz deflection of
//! `N = Ẽ h^{3/2} / 3` (a = 1) with N = F, i.e. h = (3F/Ẽ)^{2/3}:
//!
//! ```
//! use isopack_core::{Beads, Cell, DVec3, Friction, Material, Packing};
//! use isopack_md::{CellControl, Equilibrium, ExternalForce, Md, MdParams, RunOutcome};
//!
//! let material = Material::from_kappa(1000.0, 0.3, Friction::None, 0.98)?;
//! let cell = Cell::cubic(4.0)?;
//! let touching = [DVec3::new(1.5, 2.0, 2.0), DVec3::new(2.5, 2.0, 2.0)];
//! let s = touching.iter().map(|&r| cell.to_frac(r)).collect();
//! let packing = Packing { cell, beads: Beads::at_rest(s), contacts: Vec::new(), material };
//! let force = 0.5; // in a²P
//! let mut params = MdParams::new(material);
//! params.cell = CellControl::Fixed;
//! params.external_forces = vec![
//!     ExternalForce { bead: 0, force: DVec3::new(force, 0.0, 0.0) },
//!     ExternalForce { bead: 1, force: DVec3::new(-force, 0.0, 0.0) },
//! ];
//! let mut md = Md::new(packing, params)?;
//! let report = md.run(&Equilibrium::paper(), 100.0, &mut |_| {})?;
//! assert_eq!(report.outcome, RunOutcome::Equilibrium);
//!
//! let settled = md.packing();
//! let hertz = (3.0 * force / material.e_tilde()).powf(2.0 / 3.0);
//! assert_eq!(settled.contacts.len(), 1);
//! let h = settled.contacts[0].overlap();
//! assert!((h - hertz).abs() < 1e-3 * hertz, "h = {h}, Hertz {hertz}");
//! assert!((settled.contacts[0].normal_force - force).abs() < 1e-3 * force);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! What it does not: no contact law (isopack-contact), no neighbour search
//! (isopack-neighbors), no rattler analysis, no file access, no printing.

mod contacts;
mod engine;
mod equilibrium;
mod error;
mod params;
mod stress;
#[cfg(feature = "workloads")]
mod workload;

pub use engine::{Checkpoint, Md, Paused, RunProgress};
pub use equilibrium::{Equilibrium, EquilibriumState, Observation, RunOutcome, RunReport};
pub use error::MdError;
pub use params::{
    CellControl, ExternalForce, MdParams, StressControl, TimeStep, DEFAULT_TIME_STEP_FRACTION,
    STIFF_CONTACT_FORCE_RATIO,
};
#[cfg(feature = "workloads")]
pub use workload::{
    compressed_random_packing, dense_frictional_workload, dense_frictional_workload_at,
    random_loose_packing, tiled_packing,
};
