//! Invalid parameters are errors naming the field, never panics; any
//! accepted material gives a law with finite forces.

use glam::DVec3;
use isopack_contact::{ContactHistory, ContactKinematics, HertzMindlin};
use isopack_core::{Friction, Material};
use proptest::prelude::*;

fn field_of(kappa: f64, nu: f64, friction: Friction, zeta: f64) -> &'static str {
    Material::from_kappa(kappa, nu, friction, zeta)
        .expect_err("should be rejected")
        .field
}

#[test]
fn each_bad_parameter_is_named() {
    let ok = (1e4, 0.3, Friction::Coulomb(0.3), 0.98);
    for kappa in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert_eq!(field_of(kappa, ok.1, ok.2, ok.3), "kappa");
    }
    for nu in [0.5, -1.0, 0.7, f64::NAN] {
        assert_eq!(field_of(ok.0, nu, ok.2, ok.3), "nu");
    }
    for mu in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        assert_eq!(field_of(ok.0, ok.1, Friction::Coulomb(mu), ok.3), "mu");
    }
    for zeta in [-0.1, f64::NAN, f64::INFINITY] {
        assert_eq!(field_of(ok.0, ok.1, ok.2, zeta), "zeta");
    }
    for mu in [-1.0, f64::NAN, f64::NEG_INFINITY] {
        assert_eq!(Friction::from_mu(mu).expect_err("negative µ").field, "mu");
    }
}

/// f64 values of every class: NaN, ±∞, ±0, negatives, and the physically
/// sensible magnitudes. (Subnormal or huge κ pass `Material` validation but
/// make Ẽ = κ^{3/2} underflow or overflow: not covered here.)
fn any_value(sensible: std::ops::Range<f64>) -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-0.0),
        -1e3..0.0f64,
        sensible,
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn accepted_materials_give_finite_forces(
        kappa in any_value(1.0..1e7),
        nu in any_value(-1.0..0.5),
        mu in any_value(1e-3..10.0),
        zeta in any_value(0.0..5.0),
    ) {
        let Ok(friction) = Friction::from_mu(mu) else { return Ok(()); };
        let Ok(m) = Material::from_kappa(kappa, nu, friction, zeta) else { return Ok(()); };
        let law = HertzMindlin::new(&m);
        let h = 1.0 / kappa;
        let k = ContactKinematics {
            normal: DVec3::Z,
            overlap: h,
            overlap_rate: -0.1,
            slip: DVec3::X * h,
            pivot_angle: 0.01,
        };
        let mut history = ContactHistory { tangential: DVec3::Y * 1e-3, normal: DVec3::Z, overlap: 2.0 * h };
        let f = law.update(&k, &mut history);
        prop_assert!(f.normal.is_finite() && f.elastic_normal.is_finite());
        prop_assert!(f.tangential.is_finite());
        prop_assert!(law.elastic_energy(h, f.tangential).is_finite());
    }
}
