//! Event prediction and the collision rule against closed forms.

use glam::DVec3;
use isopack_core::Cell;
use isopack_ed::{collision_impulse, pair_collision_delay, shell_exit_delay, HardSpheres};
use proptest::prelude::*;

/// Head-on pair: gap closes at the relative speed, velocities are exchanged.
#[test]
fn two_body_collision_matches_closed_form() {
    let cell = Cell::cubic(20.0).unwrap();
    // Centres 3 apart along x, offset by b = 0.6 along y, approaching at 2.
    let s = [DVec3::new(0.3, 0.5, 0.5), DVec3::new(0.45, 0.53, 0.5)];
    let v = [DVec3::new(1.0, 0.0, 0.0), DVec3::new(-1.0, 0.0, 0.0)];
    let mut hs = HardSpheres::new(cell, &s, &v, 1.0).unwrap();
    let report = hs.run_collisions_per_bead(1.0).unwrap();
    assert_eq!(report.collisions, 1);
    // Contact when the x gap is √(σ² − b²) = 0.8: t = (3 − 0.8) / 2.
    let t_exact = (3.0 - (1.0f64 - 0.36).sqrt()) / 2.0;
    assert!((hs.time() - t_exact).abs() < 1e-14, "t = {}", hs.time());
    // Normal at contact n = (0.8, 0.6, 0); v_n = dv·n = −1.6; Δv_j = 1.6 n.
    let n = DVec3::new(0.8, 0.6, 0.0);
    let st = hs.state();
    let vi = v[0] - 1.6 * n;
    let vj = v[1] + 1.6 * n;
    assert!((st.velocities[0] - vi).length() < 1e-14);
    assert!((st.velocities[1] - vj).length() < 1e-14);
    let d = cell.separation(st.positions[0], st.positions[1]).length();
    assert!((d - 1.0).abs() < 1e-13, "contact distance {d}");
}

/// With growth g the contact distance is σ + g t and v_n → 2g − v_n.
#[test]
fn growing_pair_contact_time_and_ls_rule() {
    let (dr, dv, sigma, g) = (
        DVec3::new(2.0, 0.0, 0.0),
        DVec3::new(-1.0, 0.0, 0.0),
        1.0,
        0.5,
    );
    // 2 − t = 1 + 0.5 t  →  t = 2/3.
    let t = pair_collision_delay(dr, dv, sigma, g).unwrap();
    assert!((t - 2.0 / 3.0).abs() < 1e-15);
    let q = collision_impulse(DVec3::X, dv, g);
    // v_n = −1: outgoing 2g − v_n = 2, so q = g − v_n = 1.5.
    assert!((q - 1.5).abs() < 1e-15);
    assert!((dv.x + 2.0 * q - 2.0).abs() < 1e-15);
}

#[test]
fn receding_or_missing_pairs_never_collide() {
    let dr = DVec3::new(2.0, 0.0, 0.0);
    assert_eq!(pair_collision_delay(dr, DVec3::X, 1.0, 0.0), None);
    // Impact parameter 1.5 > σ: passes by.
    let dr = DVec3::new(3.0, 1.5, 0.0);
    assert_eq!(pair_collision_delay(dr, -DVec3::X, 1.0, 0.0), None);
    // Touching and approaching: now. Touching and receding: never.
    let dr = DVec3::new(1.0 - 1e-15, 0.0, 0.0);
    assert_eq!(pair_collision_delay(dr, -DVec3::X, 1.0, 0.0), Some(0.0));
    assert_eq!(pair_collision_delay(dr, DVec3::X, 1.0, 0.0), None);
}

fn vec3(range: f64) -> impl Strategy<Value = DVec3> {
    (-range..range, -range..range, -range..range).prop_map(|(x, y, z)| DVec3::new(x, y, z))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// At the predicted delay the distance equals σ + gτ; before it the pair
    /// is apart (sampled), so the root is the first one.
    #[test]
    fn pair_delay_is_the_first_contact(dr in vec3(3.0), dv in vec3(2.0), g in 0.0..0.5f64) {
        let sigma = 1.0;
        prop_assume!(dr.length() > sigma * 1.01);
        if let Some(t) = pair_collision_delay(dr, dv, sigma, g) {
            let d = (dr + dv * t).length();
            prop_assert!((d - (sigma + g * t)).abs() < 1e-9 * (1.0 + t));
            for k in 1..50 {
                let u = t * k as f64 / 50.0;
                prop_assert!((dr + dv * u).length() > sigma + g * u - 1e-12);
            }
        } else {
            for k in 0..200 {
                let u = 0.05 * k as f64;
                prop_assert!((dr + dv * u).length() >= sigma + g * u - 1e-12);
            }
        }
    }

    /// The shell exit is where |d + vτ| meets the shrinking radius, and the
    /// bead is inside before.
    #[test]
    fn shell_exit_is_the_first_crossing(d in vec3(0.1), v in vec3(2.0), g in 0.0..1.0f64) {
        let budget = 0.25;
        let t = shell_exit_delay(d, v, budget, g);
        prop_assert!(t.is_finite() && t >= 0.0);
        let radius = |u: f64| budget - 0.5 * g * u;
        prop_assert!((d + v * t).length() >= radius(t) - 1e-9);
        for k in 0..50 {
            let u = t * k as f64 / 50.0;
            prop_assert!((d + v * u).length() <= radius(u) + 1e-12);
        }
    }

    /// Elastic rule: momentum and (at g = 0) energy of the pair unchanged.
    #[test]
    fn collision_rule_conserves(n in vec3(1.0), vi in vec3(2.0), vj in vec3(2.0)) {
        prop_assume!(n.length() > 0.1);
        let n = n.normalize();
        let q = collision_impulse(n, vj - vi, 0.0);
        let (vi2, vj2) = (vi - q * n, vj + q * n);
        prop_assert!(((vi2 + vj2) - (vi + vj)).length() < 1e-12);
        let e = |a: DVec3, b: DVec3| a.length_squared() + b.length_squared();
        prop_assert!((e(vi2, vj2) - e(vi, vj)).abs() < 1e-12 * (1.0 + e(vi, vj)));
        prop_assert!((vj2 - vi2).dot(n) >= -1e-12);
    }
}
