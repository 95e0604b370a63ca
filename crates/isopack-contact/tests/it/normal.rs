//! Closed forms of Sec. II A (eqs. 1–5, A1), derivatives checked by finite
//! differences, and the clamp of the total normal force.

use crate::common::{law, material, some_orthogonal, KAPPA, NU};
use glam::DVec3;
use isopack_contact::{ContactHistory, ContactKinematics, HertzMindlin};
use isopack_core::{Friction, GlassSi, Material};
use proptest::prelude::*;

/// Deflections spanning the range met at κ from 1e3 to 2e5.
fn deflection() -> impl Strategy<Value = f64> {
    (-7.0..-2.0f64).prop_map(|e| 10f64.powf(e))
}

fn head_on(h: f64, rate: f64) -> ContactKinematics {
    ContactKinematics {
        normal: DVec3::X,
        overlap: h,
        overlap_rate: rate,
        slip: DVec3::ZERO,
        pivot_angle: 0.0,
    }
}

#[test]
fn hertz_force_matches_textbook_hertz_in_si_units() {
    // Two glass spheres of diameter a: F = (4/3) E* √R* δ^{3/2} with
    // E* = E / (2(1 − ν²)) and R* = a/4 (Johnson, Contact Mechanics §4.2),
    // reduced by a²P.
    let si = GlassSi::glass(1e3);
    let m = Material::from_si(&si, Friction::None, 0.0).expect("glass is valid");
    let law = HertzMindlin::new(&m);
    let e_star = si.young_pa / (2.0 * (1.0 - si.poisson * si.poisson));
    let r_star = si.diameter_m / 4.0;
    for delta_m in [1e-9f64, 3e-8, 1e-6] {
        let f_si = 4.0 / 3.0 * e_star * r_star.sqrt() * delta_m.powf(1.5);
        let reduced = f_si / (si.pressure_pa * si.diameter_m * si.diameter_m);
        let n = law.normal_force(delta_m / si.diameter_m);
        assert!(
            (n - reduced).abs() <= 1e-12 * reduced,
            "δ = {delta_m}: {n} vs {reduced}"
        );
    }
}

#[test]
fn no_force_and_no_stiffness_out_of_contact() {
    let law = law(Friction::Coulomb(0.3));
    for h in [0.0, -1e-3, -1.0] {
        assert_eq!(law.normal_force(h), 0.0);
        assert_eq!(law.normal_stiffness(h), 0.0);
        assert_eq!(law.elastic_energy(h, DVec3::X), 0.0);
    }
}

#[test]
fn separated_contact_carries_nothing_and_forgets_its_history() {
    let law = law(Friction::Coulomb(0.3));
    let mut history = ContactHistory {
        tangential: DVec3::Y * 1e-3,
        normal: DVec3::X,
        overlap: 1e-3,
    };
    let f = law.update(&head_on(-1e-6, -1.0), &mut history);
    assert_eq!((f.normal, f.elastic_normal), (0.0, 0.0));
    assert_eq!(f.tangential, DVec3::ZERO);
    assert_eq!(history, ContactHistory::new(DVec3::X));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Eq. 2 in its second form, K_N = (3^{1/3}/2) Ẽ^{2/3} a^{1/3} N^{1/3},
    /// and eq. 3 in its second form, K_T = (1 − ν)/(2 − ν) Ẽ √a h^{1/2}.
    #[test]
    fn stiffnesses_match_their_force_forms(h in deflection(), nu in -0.9..0.49f64) {
        let m = Material::from_kappa(KAPPA, nu, Friction::Infinite, 0.0).unwrap();
        let law = HertzMindlin::new(&m);
        let e = m.e_tilde();
        let kn = 3f64.cbrt() / 2.0 * e.powf(2.0 / 3.0) * law.normal_force(h).cbrt();
        prop_assert!((law.normal_stiffness(h) - kn).abs() <= 1e-12 * kn);
        let kt = (1.0 - nu) / (2.0 - nu) * e * h.sqrt();
        prop_assert!((law.tangential_stiffness(h) - kt).abs() <= 1e-12 * kt);
        let ratio = law.tangential_stiffness(h) / law.normal_stiffness(h);
        let expected = (2.0 - 2.0 * nu) / (2.0 - nu);
        prop_assert!((ratio - expected).abs() <= 1e-12);
    }

    /// N = dw/dh and K_N = dN/dh (force = −dw/d|r_ij|, h = a − |r_ij|), and
    /// T = ∂w/∂u_T at fixed h with T = K_T u_T, by central differences.
    #[test]
    fn forces_are_derivatives_of_the_energy(h in deflection(), u in 0.0..0.5f64) {
        let law = law(Friction::Infinite);
        let dh = 1e-4 * h;
        let fd_n = (law.elastic_energy(h + dh, DVec3::ZERO)
            - law.elastic_energy(h - dh, DVec3::ZERO)) / (2.0 * dh);
        let n = law.normal_force(h);
        prop_assert!((fd_n - n).abs() <= 1e-7 * n, "N {} vs dw/dh {}", n, fd_n);
        let fd_k = (law.normal_force(h + dh) - law.normal_force(h - dh)) / (2.0 * dh);
        let k = law.normal_stiffness(h);
        prop_assert!((fd_k - k).abs() <= 1e-7 * k, "K_N {} vs dN/dh {}", k, fd_k);

        let kt = law.tangential_stiffness(h);
        let ut = u * h;
        let du = 1e-4 * h;
        let w = |x: f64| law.elastic_energy(h, DVec3::Y * (kt * x));
        let fd_t = (w(ut + du) - w(ut - du)) / (2.0 * du);
        let t = kt * ut;
        prop_assert!((fd_t - t).abs() <= 1e-7 * t.max(kt * du) + 1e-9 * n,
            "T {} vs dw/du {}", t, fd_t);
    }

    /// w(h, 0) = ∫₀ʰ N dh by Simpson's rule in the variable s = h^{1/2},
    /// where the integrand 2 s N(s²) ∝ s⁴ is smooth (Simpson's error
    /// (2/3)/steps⁴ relative).
    #[test]
    fn normal_energy_is_the_integral_of_the_force(h in deflection()) {
        let law = law(Friction::None);
        let steps = 1024;
        let ds = h.sqrt() / steps as f64;
        let f = |k: usize| {
            let s = k as f64 * ds;
            2.0 * s * law.normal_force(s * s)
        };
        let mut sum = f(0) + f(steps);
        for k in 1..steps {
            sum += if k % 2 == 1 { 4.0 } else { 2.0 } * f(k);
        }
        let integral = sum * ds / 3.0;
        let w = law.elastic_energy(h, DVec3::ZERO);
        prop_assert!((w - integral).abs() <= 1e-11 * w, "w {} vs ∫N {}", w, integral);
    }

    #[test]
    fn overlap_for_force_inverts_hertz(h in deflection()) {
        let law = law(Friction::None);
        let back = law.overlap_for_force(law.normal_force(h));
        prop_assert!((back - h).abs() <= 1e-12 * h);
    }

    /// α = ζ × critical damping of a linear spring K_N joining two unit
    /// masses: critical = 2 √(K_N m*), m* = 1/2 (eq. 5).
    #[test]
    fn damping_is_a_fraction_of_critical(h in deflection(), zeta in 0.0..2.0f64) {
        let law = HertzMindlin::new(&material(Friction::None, zeta));
        let critical = 2.0 * (law.normal_stiffness(h) * 0.5).sqrt();
        let alpha = law.damping_coefficient(h);
        prop_assert!((alpha - zeta * critical).abs() <= 1e-12 * critical);
    }

    /// Total normal force N + α ḣ (eq. 4) while repulsive, elastic N alone
    /// reported apart.
    #[test]
    fn total_normal_force_adds_viscosity(h in deflection(), rate in -1.0..1.0f64) {
        let law = HertzMindlin::new(&material(Friction::Coulomb(0.3), 0.98));
        let mut history = ContactHistory::new(DVec3::X);
        let f = law.update(&head_on(h, rate), &mut history);
        let n = law.normal_force(h);
        prop_assert_eq!(f.elastic_normal, n);
        let total = n + law.damping_coefficient(h) * rate;
        if total >= 0.0 {
            prop_assert!((f.normal - total).abs() <= 1e-12 * n.max(total));
        } else {
            // Documented clamp: contacts never attract.
            prop_assert_eq!(f.normal, 0.0);
        }
    }
}

#[test]
fn attractive_total_normal_force_is_clamped_at_zero() {
    let law = HertzMindlin::new(&material(Friction::Coulomb(0.3), 0.98));
    let h = 1e-4;
    // ḣ such that α ḣ = −2 N: the unclamped total would be −N.
    let rate = -2.0 * law.normal_force(h) / law.damping_coefficient(h);
    let mut history = ContactHistory::new(DVec3::X);
    let f = law.update(&head_on(h, rate), &mut history);
    assert_eq!(f.normal, 0.0);
    assert!(f.elastic_normal > 0.0);
    assert_eq!(history.overlap, h, "the contact stays open while clamped");
}

/// Regression: the first version clamped the total normal force with
/// `f64::max(total, 0.0)` (and K_N with `h.max(0.0)`), which return 0 for a
/// NaN: a NaN deflection or rate gave a silent zero force instead of a NaN
/// the MD engine's finiteness check would report.
#[test]
fn nan_inputs_are_not_hidden_by_the_clamp() {
    let law = HertzMindlin::new(&material(Friction::Coulomb(0.3), 0.98));
    for k in [head_on(1e-4, f64::NAN), head_on(f64::NAN, 0.0)] {
        let mut history = ContactHistory::new(DVec3::X);
        let f = law.update(&k, &mut history);
        assert!(f.normal.is_nan(), "{k:?} gave {f:?}");
    }
}

#[test]
fn energy_counts_the_tangential_spring() {
    // w = (2/15) Ẽ h^{5/2} + T²/(2 K_T) with K_T = (1−ν)/(2−ν) Ẽ h^{1/2}.
    let law = law(Friction::Infinite);
    let e = KAPPA.powf(1.5);
    let h: f64 = 2e-3;
    let t = some_orthogonal(DVec3::X) * 0.7;
    let kt = (1.0 - NU) / (2.0 - NU) * e * h.sqrt();
    let expected = 2.0 / 15.0 * e * h.powf(2.5) + 0.49 / (2.0 * kt);
    let w = law.elastic_energy(h, t);
    assert!((w - expected).abs() <= 1e-12 * expected);
}
