//! Property tests of the packing transformations between stages: C's
//! dilation (Sec. IV B 3) and B's lowered friction (Sec. IV B 2).

use isopack_core::{Beads, Cell, ContactRecord, DVec3, Friction, Material, Packing, ParamError};
use isopack_prep::{dilate, lower_friction, Procedure};
use proptest::prelude::*;

fn material(mu: f64) -> Material {
    Material::from_kappa(39000.0, 0.3, Friction::from_mu(mu).unwrap(), 0.98).unwrap()
}

fn packing(lengths: DVec3, s: Vec<DVec3>, contacts: Vec<ContactRecord>, mu: f64) -> Packing {
    Packing {
        cell: Cell::new(lengths).unwrap(),
        diameter: 1.0,
        beads: Beads::at_rest(s),
        contacts,
        material: material(mu),
    }
}

fn vec3() -> impl Strategy<Value = DVec3> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64).prop_map(|(x, y, z)| DVec3::new(x, y, z))
}

fn frac() -> impl Strategy<Value = DVec3> {
    (0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64).prop_map(|(x, y, z)| DVec3::new(x, y, z))
}

/// A contact along a random normal with a tangential force orthogonal to it
/// of a random size relative to µ_old N.
fn contact() -> impl Strategy<Value = ContactRecord> {
    (vec3(), vec3(), 0.0..2.0f64, 0.0..3.0f64).prop_filter_map(
        "normal and tangent not degenerate",
        |(n, t, normal_force, scale)| {
            let n = n.try_normalize()?;
            let t = (t - n * t.dot(n)).try_normalize()?;
            Some(ContactRecord {
                i: 0,
                j: 1,
                branch: n * 0.999,
                normal_force,
                tangential: t * (scale * 0.3 * normal_force),
            })
        },
    )
}

proptest! {
    #[test]
    fn dilation_keeps_fractions_and_scales_every_distance(
        lengths in (5.0..12.0f64, 5.0..12.0f64, 5.0..12.0f64),
        s in prop::collection::vec(frac(), 2..40),
        lambda in 1.0..1.1f64,
    ) {
        let lengths = DVec3::new(lengths.0, lengths.1, lengths.2);
        let before = packing(lengths, s, Vec::new(), 0.3);
        let after = dilate(&before, lambda).unwrap();
        prop_assert_eq!(&after.beads.s, &before.beads.s);
        prop_assert_eq!(after.cell.lengths(), lengths * lambda);
        prop_assert_eq!(after.n(), before.n());
        prop_assert!(after.contacts.is_empty());
        prop_assert!(after.beads.vel.iter().all(|v| *v == DVec3::ZERO));
        for (i, &si) in before.beads.s.iter().enumerate() {
            for &sj in &before.beads.s[i + 1..] {
                let d0 = before.cell.separation(si, sj).length();
                let d1 = after.cell.separation(si, sj).length();
                prop_assert!((d1 - lambda * d0).abs() <= 4.0 * f64::EPSILON * d1, "{} vs {}", d1, lambda * d0);
            }
        }
        let phi = before.solid_fraction() / lambda.powi(3);
        prop_assert!((after.solid_fraction() - phi).abs() <= 1e-14 * phi);
    }

    #[test]
    fn lowered_friction_leaves_no_force_outside_the_cone(
        contacts in prop::collection::vec(contact(), 1..30),
        mu in prop_oneof![Just(0.0), 0.001..0.3f64],
    ) {
        let mut p = packing(DVec3::splat(6.0), vec![DVec3::ZERO, DVec3::splat(0.1)], contacts, 0.3);
        let before = p.clone();
        let projected = lower_friction(&mut p, Friction::from_mu(mu).unwrap()).unwrap();
        prop_assert_eq!(p.material.friction().mu(), mu);
        prop_assert_eq!(p.material.kappa(), before.material.kappa());
        let mut count = 0;
        for (c, c0) in p.contacts.iter().zip(&before.contacts) {
            let (t, t0) = (c.tangential.length(), c0.tangential.length());
            let limit = mu * c.normal_force;
            prop_assert!(t <= limit * (1.0 + 1e-12), "‖T‖ = {} > µN = {}", t, limit);
            if t0 > limit {
                count += 1;
                // Projected onto the cone: on its surface, same direction.
                prop_assert!((t - limit).abs() <= 1e-12 * limit.max(f64::MIN_POSITIVE));
                if t > 0.0 {
                    prop_assert!(c.tangential.normalize().dot(c0.tangential.normalize()) > 1.0 - 1e-12);
                }
            } else {
                prop_assert_eq!(c.tangential, c0.tangential);
            }
            prop_assert_eq!((c.i, c.j, c.branch, c.normal_force), (c0.i, c0.j, c0.branch, c0.normal_force));
        }
        prop_assert_eq!(projected, count);
    }
}

#[test]
fn bad_dilation_and_raised_friction_are_refused() {
    let p = packing(DVec3::splat(6.0), vec![DVec3::ZERO; 2], Vec::new(), 0.3);
    for lambda in [0.99, f64::NAN, f64::INFINITY] {
        let e: ParamError = dilate(&p, lambda).unwrap_err();
        assert_eq!(e.field, "dilation");
    }
    let mut p = p;
    let e = lower_friction(&mut p, Friction::Coulomb(0.5)).unwrap_err();
    assert_eq!(e.field, "friction");
    assert!(e.to_string().contains("must not exceed"), "{e}");
    let e = lower_friction(&mut p, Friction::Infinite).unwrap_err();
    assert_eq!(e.field, "friction");
    assert_eq!(
        p.material.friction().mu(),
        0.3,
        "a refused change changes nothing"
    );
}

#[test]
fn a_bad_c_route_is_refused_before_anything_runs() {
    for (lambda, ncoll, field) in [
        (0.99, 50.0, "dilation"),
        (f64::NAN, 50.0, "dilation"),
        (1.01, -1.0, "collisions_per_bead"),
        (1.01, f64::INFINITY, "collisions_per_bead"),
    ] {
        let e = Procedure::c(108, 5.0, lambda, ncoll).unwrap_err();
        assert_eq!(e.field, field, "λ = {lambda}, ncoll = {ncoll}");
    }
    // The paper's own checks of the route are accepted (Sec. IV B 3).
    assert!(Procedure::c(108, 5.0, 1.01, 0.0).is_ok());
}
