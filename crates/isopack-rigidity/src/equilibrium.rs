//! Equilibrium residual F_ext − Gᵀf (eq. 15) for the network's own contact
//! forces, with no external force or moment on the beads and the prescribed
//! diagonal stresses ΩΣ_α as the strain loads (eqs. 14, 16).

use glam::DVec3;

use crate::assemble::internal_forces;
use crate::network::{CellDofs, ContactModel, Network};

/// Residual of eq. 15, per free bead and for the cell.
#[derive(Debug, Clone, PartialEq)]
pub struct EquilibriumResidual {
    /// Net contact force on each free bead (−(Gᵀf) rows), in a²P, in
    /// free-bead order.
    pub force: Vec<DVec3>,
    /// Net contact moment on each free bead, in a³P (zero in the
    /// frictionless model).
    pub torque: Vec<DVec3>,
    /// Σ_contacts F^α r^α (eq. 16), in a³P.
    pub virial: DVec3,
    /// Prescribed loads ΩΣ_α, in a³P.
    pub prescribed: DVec3,
    /// Packing index of each free bead.
    pub beads: Vec<u32>,
}

impl EquilibriumResidual {
    /// Largest net force, with the packing index of its bead.
    pub fn max_force(&self) -> Option<(u32, f64)> {
        largest(&self.force, &self.beads)
    }

    /// Largest net moment, with the packing index of its bead.
    pub fn max_torque(&self) -> Option<(u32, f64)> {
        largest(&self.torque, &self.beads)
    }

    /// Largest relative stress error |virial_α/(ΩΣ_α) − 1|.
    pub fn stress_error(&self) -> f64 {
        (0..3)
            .map(|a| (self.virial[a] / self.prescribed[a] - 1.0).abs())
            .fold(0.0, f64::max)
    }
}

/// Computes F_ext − Gᵀf with F_ext = (0, 0, Ω·`stress`), `stress` the
/// prescribed diagonal Cauchy stress (compression positive, in P). With a
/// fixed cell the virial is still reported.
pub fn equilibrium_residual(net: &Network, stress: DVec3) -> EquilibriumResidual {
    let d = net.model.dofs_per_bead();
    let gtf = internal_forces(net);
    let beads = net.free.len();
    let vec3 = |k: usize| DVec3::new(gtf[k], gtf[k + 1], gtf[k + 2]);
    let force = (0..beads).map(|b| -vec3(b * d)).collect();
    let torque = (0..beads)
        .map(|b| match net.model {
            ContactModel::Frictional => -vec3(b * d + 3),
            ContactModel::Frictionless => DVec3::ZERO,
        })
        .collect();
    let virial = match net.cell {
        CellDofs::Strained => vec3(beads * d),
        CellDofs::Fixed => net_virial(net),
    };
    EquilibriumResidual {
        force,
        torque,
        virial,
        prescribed: net.volume * stress,
        beads: net.free.clone(),
    }
}

/// Σ F^α r^α summed directly over contacts (eq. 16).
fn net_virial(net: &Network) -> DVec3 {
    net.contacts
        .iter()
        .map(|c| (c.normal_force * c.normal + c.tangential) * c.branch)
        .sum()
}

fn largest(v: &[DVec3], beads: &[u32]) -> Option<(u32, f64)> {
    v.iter()
        .zip(beads)
        .map(|(f, &b)| (b, f.length()))
        .max_by(|a, b| a.1.total_cmp(&b.1))
}
