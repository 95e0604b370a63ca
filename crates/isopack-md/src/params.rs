//! Parameters of an MD run: material, cell control (stress or fixed), time
//! step rule, skin, frozen beads, external forces, threads.

use glam::DVec3;
use isopack_contact::HertzMindlin;
use isopack_core::{Material, ParamError};
use serde::{Deserialize, Serialize};

/// How the time step is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum TimeStep {
    /// `dt = fraction · √(m/K_N(h*))`, where `h*` is the deflection of a
    /// contact carrying [`STIFF_CONTACT_FORCE_RATIO`] times the mean force
    /// `⟨N⟩ = πa²P/(zΦ)` (eq. 22 with z = 6, Φ = 0.64) at the current κ.
    /// With the default fraction 0.1 this gives dt ≈ 4.7e-4 τ at κ = 39000
    /// and ≈ 2.2e-4 τ at κ = 181000.
    ContactTimeFraction(f64),
    /// A fixed step, in τ.
    Fixed(f64),
}

/// Ratio of the force of the stiffest expected contact to the mean force ⟨N⟩,
/// used by [`TimeStep::ContactTimeFraction`].
pub const STIFF_CONTACT_FORCE_RATIO: f64 = 5.0;

/// Default fraction of `√(m/K_N(h*))` taken as time step.
pub const DEFAULT_TIME_STEP_FRACTION: f64 = 0.1;

impl TimeStep {
    /// The step in τ for `material` under reference pressure `pressure` (in P).
    pub fn resolve(self, material: &Material, pressure: f64) -> Result<f64, ParamError> {
        match self {
            TimeStep::Fixed(dt) => ParamError::positive("dt", dt),
            TimeStep::ContactTimeFraction(fraction) => {
                ParamError::positive("time_step_fraction", fraction)?;
                ParamError::positive("pressure", pressure)?;
                let law = HertzMindlin::new(material);
                let mean_force = std::f64::consts::PI * pressure / (6.0 * 0.64);
                let h = law.overlap_for_force(STIFF_CONTACT_FORCE_RATIO * mean_force);
                Ok(fraction / law.normal_stiffness(h).sqrt())
            }
        }
    }
}

/// Stress control of the cell lengths (eq. 7) with the strain-rate cap of
/// eq. 23.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StressControl {
    /// Prescribed principal stresses Σ_α, compressive positive, in P.
    pub stresses: DVec3,
    /// Generalised mass M of each cell length, in m; `None` means n·m.
    pub cell_mass: Option<f64>,
    /// Cap on the inertia number `I = |L̇_α/L_α| τ` of each length (eq. 23),
    /// with τ = √(m/(aP)) and P the mean of Σ_α; `None` means no cap.
    pub max_inertia_number: Option<f64>,
}

impl StressControl {
    /// Isotropic pressure `p` (in P), M = n·m, no strain-rate cap.
    pub fn isotropic(p: f64) -> Self {
        StressControl {
            stresses: DVec3::splat(p),
            cell_mass: None,
            max_inertia_number: None,
        }
    }

    /// Mean prescribed stress (Σ1 + Σ2 + Σ3)/3.
    pub fn pressure(&self) -> f64 {
        self.stresses.element_sum() / 3.0
    }

    pub(crate) fn validate(&self) -> Result<(), ParamError> {
        ParamError::positive("stresses.x", self.stresses.x)?;
        ParamError::positive("stresses.y", self.stresses.y)?;
        ParamError::positive("stresses.z", self.stresses.z)?;
        if let Some(mass) = self.cell_mass {
            ParamError::positive("cell_mass", mass)?;
        }
        if let Some(i_max) = self.max_inertia_number {
            if i_max.is_nan() || i_max <= 0.0 {
                return Err(ParamError {
                    field: "max_inertia_number",
                    value: i_max,
                    reason: "must be > 0 (use None for no cap)",
                });
            }
        }
        Ok(())
    }
}

/// What the cell lengths do.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum CellControl {
    /// Lengths stay as given (constant volume, no stress control).
    Fixed,
    /// Lengths follow eq. 7 towards the prescribed stresses.
    Stress(StressControl),
}

impl CellControl {
    /// Reference pressure of the run: mean prescribed stress, or 1 (the
    /// pressure unit) for a fixed cell.
    pub fn reference_pressure(&self) -> f64 {
        match self {
            CellControl::Fixed => 1.0,
            CellControl::Stress(control) => control.pressure(),
        }
    }
}

/// A constant external force on one bead, in a²P (treatment II of rattlers,
/// Sec. III E 1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ExternalForce {
    /// Bead index.
    pub bead: u32,
    /// Force, in a²P.
    pub force: DVec3,
}

/// Parameters of a molecular-dynamics run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MdParams {
    /// Contact material (κ, ν, µ, ζ).
    pub material: Material,
    /// Time-step rule.
    pub time_step: TimeStep,
    /// Cell control: fixed, or stress-controlled (eq. 7).
    pub cell: CellControl,
    /// Verlet skin, in a: pairs closer than `a + skin` are listed.
    pub skin: f64,
    /// Largest deflection accepted, in a; beyond it the run stops with
    /// [`crate::MdError::Overlap`] (the packing is exploding or dt is too large).
    pub max_overlap: f64,
    /// Frozen beads (`true`: the bead keeps its fractional position, and does
    /// not rotate). Empty means none; otherwise one entry per bead.
    pub frozen: Vec<bool>,
    /// Constant external forces on chosen beads.
    pub external_forces: Vec<ExternalForce>,
    /// `Some(pairs)`: only these bead pairs (i, j) may be in contact, in any
    /// order; every other pair passes through (App. E's runs with only the
    /// pre-existing contacts). `None`: every pair that touches.
    #[serde(default)]
    pub contacts_only_between: Option<Vec<(u32, u32)>>,
    /// Threads of the step (the engine owns its rayon pool when > 1, and
    /// runs every pass of a step on it: kicks, drift, list check and build,
    /// contact loop). Each thread sums the forces of its own share of the
    /// pairs and the kinetic energy of its own run of beads, at boundaries
    /// fixed by n and the thread count, so results are bitwise reproducible
    /// for a given number of threads, and differ at round-off level between
    /// thread counts. Two threads pay from a few 10⁴ beads on (see
    /// docs/PERFORMANCE.md); the reproduction runs one sample per core.
    pub threads: usize,
}

impl MdParams {
    /// Defaults: dt = 0.1 √(m/K_N(h*)), isotropic pressure 1 with M = n·m and
    /// no strain-rate cap, skin 0.1 a, overlap limit 0.05 a, nothing frozen,
    /// no external force, every pair may touch, one thread.
    pub fn new(material: Material) -> Self {
        MdParams {
            material,
            time_step: TimeStep::ContactTimeFraction(DEFAULT_TIME_STEP_FRACTION),
            cell: CellControl::Stress(StressControl::isotropic(1.0)),
            skin: 0.1,
            max_overlap: 0.05,
            frozen: Vec::new(),
            external_forces: Vec::new(),
            contacts_only_between: None,
            threads: 1,
        }
    }

    pub(crate) fn validate(&self) -> Result<(), ParamError> {
        ParamError::positive("skin", self.skin)?;
        ParamError::positive("max_overlap", self.max_overlap)?;
        if self.threads == 0 {
            return Err(ParamError {
                field: "threads",
                value: 0.0,
                reason: "at least one thread",
            });
        }
        if let CellControl::Stress(control) = &self.cell {
            control.validate()?;
        }
        self.time_step
            .resolve(&self.material, self.cell.reference_pressure())
            .map(|_| ())
    }
}
