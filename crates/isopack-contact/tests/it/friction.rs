//! Tangential slots: µ = 0 and µ = ∞, the Coulomb cone, Walton rescaling
//! (App. A) and transport keeping T in the tangent plane (App. B).

use crate::common::{law, material, tangential_part, tilted, unit_vector, vector, MU};
use glam::DVec3;
use isopack_contact::{ContactHistory, ContactKinematics, HertzMindlin};
use isopack_core::Friction;
use proptest::prelude::*;

/// A contact as stored after some earlier step, with a tangential force of
/// up to `t_scale` µN(h_old) (beyond the cone when `t_scale` > 1).
#[derive(Debug, Clone)]
pub struct Case {
    pub history: ContactHistory,
    pub kinematics: ContactKinematics,
}

pub fn case(t_scale: f64, max_slip: f64) -> impl Strategy<Value = Case> {
    (
        unit_vector(),
        unit_vector(),
        0.0..0.1f64,
        -5.0..-2.0f64,
        0.5..1.5f64,
        vector(1.0),
        0.0..t_scale,
        (vector(max_slip), -0.1..0.1f64, -1.0..1.0f64),
    )
        .prop_map(
            move |(n_old, hint, tilt, log_h, h_ratio, t_dir, t_frac, (slip, pivot, rate))| {
                let h_old = 10f64.powf(log_h);
                let law = law(Friction::Coulomb(MU));
                let t = tangential_part(t_dir, n_old).normalize_or_zero()
                    * (t_frac * MU * law.normal_force(h_old));
                let n_new = tilted(n_old, hint, tilt);
                Case {
                    history: ContactHistory {
                        tangential: t,
                        normal: n_old,
                        overlap: h_old,
                    },
                    kinematics: ContactKinematics {
                        normal: n_new,
                        overlap: h_old * h_ratio,
                        overlap_rate: rate,
                        slip: slip * h_old,
                        pivot_angle: pivot,
                    },
                }
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// ‖T‖ ≤ µN with the elastic N only, even when the viscous force
    /// (here ζ = 0.98, any ḣ) makes the total normal force larger or smaller.
    #[test]
    fn coulomb_cone_is_never_exceeded(c in case(2.0, 1.0)) {
        let law = HertzMindlin::new(&material(Friction::Coulomb(MU), 0.98));
        let mut history = c.history;
        let f = law.update(&c.kinematics, &mut history);
        let limit = MU * f.elastic_normal;
        let t = f.tangential.length();
        prop_assert!(t <= limit * (1.0 + 4.0 * f64::EPSILON), "|T| {} > µN {}", t, limit);
        prop_assert_eq!(history.tangential, f.tangential);
        if f.sliding {
            prop_assert!((t - limit).abs() <= 1e-12 * limit, "sliding off the cone");
        }
    }

    #[test]
    fn frictionless_contacts_carry_no_tangential_force(c in case(2.0, 1.0)) {
        let law = law(Friction::None);
        let mut history = c.history;
        let f = law.update(&c.kinematics, &mut history);
        prop_assert_eq!(f.tangential, DVec3::ZERO);
        prop_assert_eq!(history.tangential, DVec3::ZERO);
        prop_assert!(!f.sliding);
    }

    /// µ = ∞ never slides: the elastic increment K_T du_T is kept whole,
    /// however large (here up to 100 h, far beyond any finite cone).
    #[test]
    fn infinite_friction_never_slides(c in case(50.0, 100.0)) {
        let law = law(Friction::Infinite);
        let n = c.history.normal;
        let mut k = c.kinematics;
        k.normal = n;
        k.pivot_angle = 0.0;
        let mut history = c.history;
        let f = law.update(&k, &mut history);
        prop_assert!(!f.sliding);
        let walton = (k.overlap / c.history.overlap).sqrt().min(1.0);
        let expected = c.history.tangential * walton
            + law.tangential_stiffness(k.overlap) * tangential_part(k.slip, n);
        prop_assert!((f.tangential - expected).length() <= 1e-12 * expected.length().max(1e-300));
    }

    /// Walton (App. A): with no slip and no motion of the normal, T is scaled
    /// by K_T(h_new)/K_T(h_old) = (h_new/h_old)^{1/2} when the contact
    /// unloads, and left alone when it loads: never scaled up.
    #[test]
    fn walton_rescales_down_never_up(c in case(1.0, 1.0)) {
        let law = law(Friction::Infinite);
        let mut k = c.kinematics;
        k.slip = DVec3::ZERO;
        k.normal = c.history.normal;
        k.pivot_angle = 0.0;
        let mut history = c.history;
        let f = law.update(&k, &mut history);
        let t_old = c.history.tangential;
        let t_new = f.tangential;
        prop_assert!(t_new.length() <= t_old.length() * (1.0 + 4.0 * f64::EPSILON));
        let h_old = c.history.overlap;
        let h_new = k.overlap;
        let expected = if h_new < h_old {
            law.tangential_stiffness(h_new) / law.tangential_stiffness(h_old)
        } else {
            1.0
        };
        prop_assert!((t_new - t_old * expected).length() <= 1e-12 * t_old.length().max(1e-300));
    }

    /// Transport (rolling + pivoting) keeps T orthogonal to the new normal
    /// and keeps its magnitude when nothing else acts.
    #[test]
    fn transport_keeps_t_tangent_to_the_new_normal(c in case(1.0, 1.0)) {
        let law = law(Friction::Infinite);
        let mut k = c.kinematics;
        k.slip = DVec3::ZERO;
        k.overlap = c.history.overlap;
        let mut history = c.history;
        let f = law.update(&k, &mut history);
        let t = f.tangential;
        prop_assert!(t.dot(k.normal).abs() <= 1e-14 * t.length().max(1e-300));
        let t_old = c.history.tangential.length();
        prop_assert!((t.length() - t_old).abs() <= 1e-14 * t_old);
        prop_assert_eq!(history.normal, k.normal);
    }

    /// With slip too, T stays tangent (the slip's normal part is ignored),
    /// up to the round-off of the sum T_old + K_T du_T before the Coulomb
    /// projection (which only shortens T).
    #[test]
    fn slip_increment_stays_tangent(c in case(2.0, 1.0)) {
        let law = law(Friction::Coulomb(MU));
        let mut history = c.history;
        let f = law.update(&c.kinematics, &mut history);
        let k = &c.kinematics;
        let round_off = 8.0 * f64::EPSILON
            * (c.history.tangential.length() + law.tangential_stiffness(k.overlap) * k.slip.length());
        prop_assert!(f.tangential.dot(k.normal).abs() <= round_off);
    }
}

#[test]
fn sticking_then_sliding_follows_the_cone_closed_form() {
    // Constant h, slip in steps of δ along x: T = K_T k δ until µN, then µN.
    let law = law(Friction::Coulomb(MU));
    let h = 1e-3;
    let kt = law.tangential_stiffness(h);
    let limit = MU * law.normal_force(h);
    let delta = limit / kt / 10.5;
    let mut history = ContactHistory {
        tangential: DVec3::ZERO,
        normal: DVec3::Z,
        overlap: h,
    };
    for step in 1..=20 {
        let k = ContactKinematics {
            normal: DVec3::Z,
            overlap: h,
            overlap_rate: 0.0,
            slip: DVec3::X * delta,
            pivot_angle: 0.0,
        };
        let f = law.update(&k, &mut history);
        let expected = (kt * delta * step as f64).min(limit);
        assert!(
            (f.tangential.x - expected).abs() <= 1e-12 * limit,
            "step {step}"
        );
        assert_eq!(f.sliding, step > 10, "step {step}");
    }
}
