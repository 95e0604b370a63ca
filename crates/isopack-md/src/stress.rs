//! Stress control of the cell (eq. 7), the strain-rate cap (eq. 23) and the
//! average stress tensor (eq. 8).
//!
//! The cell lengths obey `M L̈_α = (Ω/L_α)(σ_αα − Σ_α)`, where
//! `Ω σ_αα = Σ_i m (L_α ṡ_i^α)² + Σ_{i<j} F_ij^α r_ij^α` (eq. 7): a length
//! grows when the stress along it exceeds the prescribed one. After every
//! update of L̇ each strain rate is clipped to `|L̇_α/L_α| ≤ I_max/τ`, τ =
//! √(m/(aP)) with P the mean prescribed stress. The kinetic term uses the
//! velocities relative to the affine motion, `L·ṡ`, as eq. 7 does; the same
//! velocities enter the kinetic part of eq. 8, so that a uniformly deforming
//! cell carries no kinetic stress.

use glam::{DMat3, DVec3};

use crate::contacts::Contact;
use crate::params::StressControl;

/// Stress control resolved for one packing: prescribed stresses, the cell
/// mass and the strain-rate cap in 1/τ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CellDynamics {
    pub stresses: DVec3,
    pub mass: f64,
    pub max_strain_rate: f64,
}

impl CellDynamics {
    pub fn new(control: &StressControl, n: usize) -> Self {
        let tau = 1.0 / control.pressure().sqrt();
        CellDynamics {
            stresses: control.stresses,
            mass: control.cell_mass.unwrap_or(n as f64),
            max_strain_rate: control
                .max_inertia_number
                .map_or(f64::INFINITY, |i_max| i_max / tau),
        }
    }

    /// L̈ from eq. 7, given the diagonal of Ωσ (kinetic + contact virial).
    pub fn acceleration(&self, lengths: DVec3, volume_stress: DVec3) -> DVec3 {
        let volume = lengths.element_product();
        (volume_stress - volume * self.stresses) / (self.mass * lengths)
    }

    /// Clips each strain rate to the cap of eq. 23.
    pub fn cap(&self, rate: DVec3, lengths: DVec3) -> DVec3 {
        let limit = self.max_strain_rate * lengths;
        rate.clamp(-limit, limit)
    }
}

/// Σ_{i<j} F_ij ⊗ r_ij (entry (α, β) = F^α r^β) over `contacts`, with the
/// normal force chosen by `normal_force`. The branch is `n (a − h)` from the
/// history, which holds the geometry of the last force evaluation.
pub(crate) fn contact_virial(
    contacts: impl Iterator<Item = Contact>,
    normal_force: impl Fn(&Contact) -> f64,
) -> DMat3 {
    let mut virial = DMat3::ZERO;
    for c in contacts {
        let h = &c.history;
        let force = h.normal * normal_force(&c) + h.tangential;
        let branch = h.normal * (1.0 - h.overlap);
        virial += outer(force, branch);
    }
    virial
}

/// Σ_i v_i ⊗ v_i (m = 1).
pub(crate) fn kinetic_tensor(velocities: impl Iterator<Item = DVec3>) -> DMat3 {
    velocities.fold(DMat3::ZERO, |acc, v| acc + outer(v, v))
}

/// Matrix with entry (α, β) = a^α b^β.
fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}
