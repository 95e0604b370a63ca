//! Stress and equilibrium residuals of a packing from its contact forces:
//! the elastic part of eq. 8, σ = (1/Ω) Σ_c f_c ⊗ r_c (f_c = N n + T the
//! force exerted by i on j, r_c the branch vector from i to j), and the net
//! contact force and moment on each bead (Sec. III B 2's criteria).

use isopack_core::{DVec3, Packing};
use serde::Serialize;

/// Stress and residuals, in reduced units (stress in P, forces in a²P,
/// moments in a³P).
#[derive(Debug, Clone, Serialize)]
pub struct Mechanics {
    /// Elastic stress tensor σ^el (eq. 8 without the kinetic part), rows x,
    /// y, z, compression positive, in P.
    pub stress: [[f64; 3]; 3],
    /// tr σ^el / 3, in P (1 at the paper's equilibrium).
    pub pressure: f64,
    /// max_α |σ_αα − 1|: the relative error on each prescribed stress
    /// component (paper: below 1e-4 at equilibrium).
    pub stress_error: f64,
    /// Largest net contact force on a bead that is not a rattler, in a²P
    /// (paper: below 1e-4).
    pub max_force: f64,
    /// Packing index of that bead.
    pub max_force_bead: Option<usize>,
    /// Largest net contact moment about a bead centre (not a rattler), in
    /// a³P.
    pub max_moment: f64,
}

impl Mechanics {
    /// Computes the stress over all contacts and the residuals over the beads
    /// where `in_backbone` is true.
    pub fn of(packing: &Packing, in_backbone: &[bool]) -> Self {
        let n = packing.n();
        let mut force = vec![DVec3::ZERO; n];
        let mut moment = vec![DVec3::ZERO; n];
        let mut sum = [DVec3::ZERO; 3];
        for c in &packing.contacts {
            let f = c.normal_force * c.normal() + c.tangential;
            let (i, j) = (c.i as usize, c.j as usize);
            force[j] += f;
            force[i] -= f;
            // Both ends push at the contact point, half a branch from each.
            let arm = 0.5 * c.branch;
            moment[i] += arm.cross(-f);
            moment[j] += (-arm).cross(f);
            for (row, s) in sum.iter_mut().enumerate() {
                *s += f[row] * c.branch;
            }
        }
        let volume = packing.cell.volume();
        let stress = sum.map(|row| (row / volume).to_array());
        let pressure = (stress[0][0] + stress[1][1] + stress[2][2]) / 3.0;
        let stress_error = (0..3)
            .map(|a| (stress[a][a] - 1.0).abs())
            .fold(0.0, f64::max);
        let largest = |v: &[DVec3]| {
            v.iter()
                .enumerate()
                .filter(|(b, _)| in_backbone.get(*b).copied().unwrap_or(true))
                .map(|(b, x)| (b, x.length()))
                .fold(None, |best: Option<(usize, f64)>, (b, x)| match best {
                    Some((_, y)) if y >= x => best,
                    _ => Some((b, x)),
                })
        };
        let worst = largest(&force);
        Mechanics {
            stress,
            pressure,
            stress_error,
            max_force: worst.map_or(0.0, |(_, x)| x),
            max_force_bead: worst.map(|(b, _)| b),
            max_moment: largest(&moment).map_or(0.0, |(_, x)| x),
        }
    }
}

#[cfg(test)]
mod tests {
    use isopack_core::{Beads, Cell, ContactRecord, DVec3, Friction, Material, Packing};

    use super::Mechanics;

    /// Two beads 0.999 a apart along x in a 2 x 2 x 2 box, one contact
    /// with N = 2 and T = 0.1 along y: σ = f ⊗ r / Ω by hand, each bead's
    /// net force is the contact force, the moment that of T.
    #[test]
    fn one_contact_gives_its_stress_and_residuals() {
        let cell = Cell::new(DVec3::new(2.0, 2.0, 2.0)).unwrap();
        let s = vec![DVec3::new(0.25, 0.5, 0.5), DVec3::new(0.7495, 0.5, 0.5)];
        let branch = cell.separation(s[0], s[1]);
        let contacts = vec![ContactRecord {
            i: 0,
            j: 1,
            branch,
            normal_force: 2.0,
            tangential: DVec3::new(0.0, 0.1, 0.0),
        }];
        let material = Material::from_kappa(39000.0, 0.3, Friction::Coulomb(0.3), 0.98).unwrap();
        let p = Packing {
            cell,
            beads: Beads::at_rest(s),
            contacts,
            material,
        };
        let m = Mechanics::of(&p, &[true, true]);
        let l = branch.x;
        assert!((l - 0.999).abs() < 1e-12);
        // f = (2, 0.1, 0) on bead 1; σ_ab = f_a r_b / Ω, Ω = 8.
        assert!((m.stress[0][0] - 2.0 * l / 8.0).abs() < 1e-15);
        assert!((m.stress[1][0] - 0.1 * l / 8.0).abs() < 1e-15);
        assert_eq!(m.stress[0][1], 0.0);
        assert!((m.pressure - 2.0 * l / 24.0).abs() < 1e-15);
        assert!((m.max_force - (4.0f64 + 0.01).sqrt()).abs() < 1e-15);
        // Moment of T about each centre: |arm × T| = (l/2) 0.1.
        assert!((m.max_moment - 0.05 * l).abs() < 1e-15);
        // A rattler's residual does not count.
        let m = Mechanics::of(&p, &[false, false]);
        assert_eq!((m.max_force, m.max_force_bead), (0.0, None));
    }
}
