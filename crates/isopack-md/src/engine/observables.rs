//! What can be read off the engine: the packing, observations for the
//! equilibrium criteria, stresses (eq. 8), energies, momentum, memory.

use glam::{DMat3, DVec3};
use isopack_core::{Beads, Cell, ContactRecord, Packing};

use super::{Md, MOMENT_OF_INERTIA};
use crate::equilibrium::{EquilibriumState, Observation};
use crate::params::ExternalForce;
use crate::stress::{contact_virial, kinetic_tensor};

impl Md {
    /// The current packing: positions wrapped into the cell, velocities
    /// `L·ṡ`, total forces and torques on the beads, and the touching
    /// contacts sorted by (i, j) with their elastic N and tangential T.
    pub fn packing(&self) -> Packing {
        let lengths = self.cell.lengths();
        let mut contacts: Vec<ContactRecord> = (self.contacts.touching())
            .map(|c| ContactRecord {
                i: c.i,
                j: c.j,
                branch: c.history.normal * (1.0 - c.history.overlap),
                normal_force: c.elastic_normal,
                tangential: c.history.tangential,
            })
            .collect();
        // The list keeps each row in search order; packings are sorted.
        contacts.sort_unstable_by_key(|c| (c.i, c.j));
        Packing {
            cell: self.cell,
            beads: Beads {
                s: self.s.iter().map(|s| Cell::wrap(*s)).collect(),
                vel: self.sdot.iter().map(|v| *v * lengths).collect(),
                omega: self.omega.clone(),
                force: self.contacts.force().to_vec(),
                torque: self.contacts.torque().to_vec(),
            },
            contacts,
            material: self.params.material,
        }
    }

    /// The current observation (criteria values, Φ, pressures, contacts,
    /// I). Allocates its per-bead scratch (an observation is taken once per
    /// check, not per step).
    pub fn observe(&self) -> Observation {
        let elastic = self.elastic_stress();
        let kinetic = self.kinetic_stress();
        let stress_error = self.dynamics.map_or(0.0, |d| {
            let diag = DVec3::new(elastic.x_axis.x, elastic.y_axis.y, elastic.z_axis.z);
            ((diag - d.stresses).abs() / d.stresses).max_element()
        });
        let loads = self.unbalanced_loads();
        let tau = 1.0 / self.params.cell.reference_pressure().sqrt();
        let kinetic_energy = self.equilibrium_kinetic_energy(&loads.spin);
        Observation {
            step: self.step,
            time: self.time,
            solid_fraction: self.cell.solid_fraction(self.n(), 1.0),
            lengths: self.cell.lengths(),
            pressure_elastic: trace(&elastic) / 3.0,
            pressure_kinetic: trace(&kinetic) / 3.0,
            contacts: self.contact_count(),
            inertia_number: (self.cell_rate / self.cell.lengths()).abs().max_element() * tau,
            state: EquilibriumState {
                max_force: loads.max_force,
                max_moment: loads.max_moment,
                stress_error,
                kinetic_energy_per_bead: kinetic_energy / self.n() as f64,
            },
        }
    }

    /// Average stress tensor of eq. 8, entry (α, β) = σ_αβ, in P: kinetic
    /// part (velocities relative to the affine motion) plus contact part
    /// with the total (elastic + viscous) contact forces.
    pub fn stress(&self) -> DMat3 {
        let virial = contact_virial(self.contacts.touching(), |c| c.total_normal);
        virial / self.cell.volume() + self.kinetic_stress()
    }

    /// Elastic contact part of eq. 8 (Hertz N and elastic T only), in P.
    pub fn elastic_stress(&self) -> DMat3 {
        let virial = contact_virial(self.contacts.touching(), |c| c.elastic_normal);
        virial / self.cell.volume()
    }

    /// Kinetic part of eq. 8, `Σ m (L ṡ) ⊗ (L ṡ) / Ω`, in P.
    pub fn kinetic_stress(&self) -> DMat3 {
        let l = self.cell.lengths();
        kinetic_tensor(self.sdot.iter().map(|v| *v * l)) / self.cell.volume()
    }

    /// Kinetic energy of translation (relative to the affine motion) and
    /// rotation, in Pa³.
    pub fn kinetic_energy(&self) -> f64 {
        let l = self.cell.lengths();
        let translation: f64 = self.sdot.iter().map(|v| (*v * l).length_squared()).sum();
        let rotation: f64 = self.omega.iter().map(|w| w.length_squared()).sum();
        0.5 * translation + 0.5 * MOMENT_OF_INERTIA * rotation
    }

    /// Kinetic energy the equilibrium criterion bounds: translation of every
    /// bead, and the part of each spin that its contacts can act on. Nothing
    /// in the model resists a rotation that moves no contact point (no
    /// rolling or pivoting resistance, no tangential viscosity): the spin of
    /// a bead without contacts, and for a bead whose contact normals are all
    /// parallel (one contact, or two opposite) the spin about that line,
    /// persist forever and act on nothing. They are left out; otherwise the
    /// paper's 1e-8 criterion could never be met by a frictional packing
    /// whose rattlers keep such a spin from the compression. `spin`: each
    /// bead's [`SpinFreedom`].
    fn equilibrium_kinetic_energy(&self, spin: &[SpinFreedom]) -> f64 {
        let l = self.cell.lengths();
        let translation: f64 = self.sdot.iter().map(|v| (*v * l).length_squared()).sum();
        let rotation: f64 = (self.omega.iter().zip(spin))
            .map(|(w, freedom)| freedom.held_spin_squared(*w))
            .sum();
        0.5 * translation + 0.5 * MOMENT_OF_INERTIA * rotation
    }

    /// Elastic energy of the contacts, `Σ (2/15)Ẽ√a h^{5/2} + T²/(2K_T)`
    /// (eq. 24 and A1), in Pa³ (the PΩ term of eq. 24 is not included).
    pub fn elastic_energy(&self) -> f64 {
        (self.contacts.touching())
            .map(|c| (self.law).elastic_energy(c.history.overlap, c.history.tangential))
            .sum()
    }

    /// Total linear momentum `Σ m L ṡ`, in m a/τ.
    pub fn momentum(&self) -> DVec3 {
        let l = self.cell.lengths();
        self.sdot.iter().map(|v| *v * l).sum()
    }

    /// Heap memory held by the engine, in bytes: bead columns, contact
    /// arrays, scratch buffers, and the neighbour list's pairs, rows and
    /// reference positions (its binning grid, O(n) words, is not counted).
    pub fn heap_bytes(&self) -> usize {
        let vectors = self.s.capacity() + self.sdot.capacity() + self.omega.capacity();
        // The list keeps its pairs twice (search order and CSR order) and
        // the positions of its last build.
        let list = 2 * size_of_val(self.neighbors.pairs())
            + size_of_val(self.neighbors.row_offsets())
            + self.n() * size_of::<DVec3>();
        vectors * size_of::<DVec3>()
            + self.mobility.capacity() * size_of::<f64>()
            + self.contacts.heap_bytes()
            + self.passes.heap_bytes()
            + list
    }

    /// Largest net elastic force (with external forces) and moment on a
    /// mobile bead, and which part of each bead's spin its contacts resist.
    fn unbalanced_loads(&self) -> UnbalancedLoads {
        let n = self.n();
        let (mut force, mut torque) = (vec![DVec3::ZERO; n], vec![DVec3::ZERO; n]);
        let mut spin = vec![SpinFreedom::Free; n];
        for ExternalForce { bead, force: f } in &self.params.external_forces {
            force[*bead as usize] += *f;
        }
        for c in self.contacts.touching() {
            let (h, n) = (&c.history, c.elastic_normal);
            let on_j = h.normal * n + h.tangential;
            let moment = -0.5 * (1.0 - h.overlap) * h.normal.cross(h.tangential);
            let (i, j) = (c.i as usize, c.j as usize);
            force[j] += on_j;
            force[i] -= on_j;
            torque[i] += moment;
            torque[j] += moment;
            spin[i].touch(h.normal);
            spin[j].touch(h.normal);
        }
        let largest = |v: &[DVec3]| {
            (v.iter().zip(&self.mobility))
                .map(|(x, m)| if *m > 0.0 { x.length() } else { 0.0 })
                .fold(0.0, f64::max)
        };
        UnbalancedLoads {
            max_force: largest(&force),
            max_moment: largest(&torque),
            spin,
        }
    }

    /// Number of touching pairs (positive deflection).
    pub fn contact_count(&self) -> usize {
        self.contacts.touching().count()
    }
}

/// What [`Md::unbalanced_loads`] finds.
struct UnbalancedLoads {
    /// Largest net force on a mobile bead, in a²P.
    max_force: f64,
    /// Largest net moment on a mobile bead, in a³P.
    max_moment: f64,
    spin: Vec<SpinFreedom>,
}

fn trace(m: &DMat3) -> f64 {
    m.x_axis.x + m.y_axis.y + m.z_axis.z
}

/// Which part of a bead's spin its contacts can act on (a contact's torque
/// is perpendicular to its normal).
#[derive(Debug, Clone, Copy, PartialEq)]
enum SpinFreedom {
    /// No contact: nothing acts on the spin.
    Free,
    /// All contact normals parallel to this unit vector: the spin about it
    /// is free.
    Axis(DVec3),
    /// Contacts in at least two directions: every spin is resisted.
    Held,
}

impl SpinFreedom {
    /// Adds a contact of unit normal `n`.
    fn touch(&mut self, n: DVec3) {
        *self = match *self {
            SpinFreedom::Free => SpinFreedom::Axis(n),
            // Parallel to within 1e-6 rad.
            SpinFreedom::Axis(a) if a.cross(n).length_squared() < 1e-12 => SpinFreedom::Axis(a),
            _ => SpinFreedom::Held,
        }
    }

    /// |ω|² without its free part.
    fn held_spin_squared(&self, w: DVec3) -> f64 {
        match *self {
            SpinFreedom::Free => 0.0,
            SpinFreedom::Axis(a) => (w - w.dot(a) * a).length_squared(),
            SpinFreedom::Held => w.length_squared(),
        }
    }
}
