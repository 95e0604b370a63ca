//! Newton's third law: the same contact seen from j (normal −n, slip −slip,
//! pivot −ψ, stored force −T) gives the opposite force, and the pair's
//! angular momentum balance closes with the force applied at the contact.

use crate::common::{law, pair_kinematics, tangential_part, unit_vector, vector, Bead, MU};
use glam::DVec3;
use isopack_contact::{ContactForce, ContactHistory, HertzMindlin};
use isopack_core::Friction;
use proptest::prelude::*;

fn force_vector(f: &ContactForce, n: DVec3) -> DVec3 {
    f.normal * n + f.tangential
}

fn bead() -> impl Strategy<Value = Bead> {
    (vector(1.0), vector(1.0)).prop_map(|(v, omega)| Bead {
        r: DVec3::ZERO,
        v,
        omega,
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn the_pair_exerts_opposite_forces(
        bi in bead(), bj in bead(), n_old in unit_vector(), tilt in vector(0.05),
        h in 1e-5..1e-2f64, t_dir in unit_vector(), t_frac in 0.0..1.5f64,
        zeta in 0.0..1.0f64, dt in 1e-4..1e-2f64, origin in vector(3.0),
    ) {
        let material = crate::common::material(Friction::Coulomb(MU), zeta);
        let law = HertzMindlin::new(&material);
        let n_new = (n_old + tilt).normalize();
        let (mut i, mut j) = (bi, bj);
        i.r = origin;
        j.r = origin + (1.0 - h) * n_new;
        let t_old = tangential_part(t_dir, n_old).normalize_or_zero()
            * (t_frac * MU * law.normal_force(h));
        let mut from_i = ContactHistory { tangential: t_old, normal: n_old, overlap: h * 1.1 };
        let mut from_j = ContactHistory { tangential: -t_old, normal: -n_old, overlap: h * 1.1 };

        let k_ij = pair_kinematics(&i, &j, dt);
        let k_ji = pair_kinematics(&j, &i, dt);
        let f_ij = law.update(&k_ij, &mut from_i);
        let f_ji = law.update(&k_ji, &mut from_j);
        let on_j = force_vector(&f_ij, k_ij.normal);
        let on_i = force_vector(&f_ji, k_ji.normal);
        let scale = on_j.length().max(1e-300);
        prop_assert!((on_j + on_i).length() <= 1e-12 * scale, "{:?} vs {:?}", on_j, on_i);
        prop_assert_eq!(f_ij.sliding, f_ji.sliding);
        prop_assert!((from_i.tangential + from_j.tangential).length() <= 1e-12 * scale);

        // Angular momentum: forces at the contact point c, torques about the
        // centres; the total moment about any origin vanishes.
        let c = 0.5 * (i.r + j.r);
        let torque_i = (c - i.r).cross(on_i);
        let torque_j = (c - j.r).cross(on_j);
        let moment = i.r.cross(on_i) + j.r.cross(on_j) + torque_i + torque_j;
        prop_assert!(moment.length() <= 1e-11 * scale * (1.0 + origin.length()));
    }
}

#[test]
fn frictionless_pair_forces_are_central() {
    let law = law(Friction::None);
    let i = Bead {
        r: DVec3::ZERO,
        v: DVec3::new(0.3, -0.2, 0.1),
        omega: DVec3::new(1.0, 2.0, 3.0),
    };
    let j = Bead {
        r: DVec3::new(0.6, 0.5, 0.61).normalize() * 0.999,
        v: DVec3::ZERO,
        omega: DVec3::ZERO,
    };
    let k = pair_kinematics(&i, &j, 1e-3);
    let f = law.update(&k, &mut ContactHistory::new(k.normal));
    let on_j = force_vector(&f, k.normal);
    assert!(on_j.cross(k.normal).length() <= 1e-15 * on_j.length());
    assert!(on_j.dot(k.normal) > 0.0, "repulsive");
}
