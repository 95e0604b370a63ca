//! proptest strategies for valid packings (feature `proptest`), shared by
//! the property tests of core (the contract) and io (the round trip).

use proptest::prelude::*;

use crate::{Beads, Cell, ContactRecord, DVec3, Friction, Material, Packing};

/// A vector of three `values`.
pub fn vec3(values: BoxedStrategy<f64>) -> impl Strategy<Value = DVec3> {
    (values.clone(), values.clone(), values).prop_map(|(x, y, z)| DVec3::new(x, y, z))
}

/// A fractional position in `[0, 1)³`.
pub fn frac() -> impl Strategy<Value = DVec3> {
    (0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64).prop_map(|(x, y, z)| DVec3::new(x, y, z))
}

/// A packing that passes [`Packing::validate`]: 2 to 11 beads anywhere in a
/// rectangular cell, every bead column and contact force drawn from
/// `values`, up to 29 contacts on random pairs with their branches the
/// nearest-image separations, µ zero, finite or infinite.
pub fn packing(values: BoxedStrategy<f64>) -> impl Strategy<Value = Packing> {
    (2usize..12).prop_flat_map(move |n| {
        let v = || vec3(values.clone());
        (
            prop::collection::vec(frac(), n),
            prop::collection::vec((v(), v(), v(), v()), n),
            prop::collection::btree_set((0..n as u32, 0..n as u32), 0..30),
            prop::collection::vec((values.clone(), v()), 30),
            (0.5..20.0f64, 0.5..20.0f64, 0.5..20.0f64),
            prop_oneof![Just(0.0), 0.01..1.0f64, Just(f64::INFINITY)],
        )
            .prop_map(|(s, columns, pairs, forces, l, mu)| {
                let cell = Cell::new(DVec3::new(l.0, l.1, l.2)).expect("valid cell");
                let mut beads = Beads::at_rest(s);
                for (b, (v, w, f, t)) in columns.into_iter().enumerate() {
                    beads.vel[b] = v;
                    beads.omega[b] = w;
                    beads.force[b] = f;
                    beads.torque[b] = t;
                }
                let contacts = (pairs.into_iter().filter(|(i, j)| i < j))
                    .zip(forces)
                    .map(|((i, j), (normal_force, tangential))| ContactRecord {
                        i,
                        j,
                        branch: cell.separation(beads.s[i as usize], beads.s[j as usize]),
                        normal_force,
                        tangential,
                    })
                    .filter(|c| c.branch != DVec3::ZERO)
                    .collect();
                let friction = Friction::from_mu(mu).expect("valid mu");
                let material = Material::from_kappa(39000.0, 0.3, friction, 0.98).expect("valid");
                Packing {
                    cell,
                    beads,
                    contacts,
                    material,
                }
            })
    })
}
