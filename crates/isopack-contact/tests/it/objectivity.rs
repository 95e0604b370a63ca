//! Objectivity of the tangential force (App. B): when the pair moves as one
//! rigid body, T turns with it and keeps its magnitude.
//!
//! The law is given the rolling of the normal (n_old → n_new) and a pivot
//! angle ψ about n_new. A rigid rotation R is exactly the minimal arc
//! n_old → n_new followed by a twist about n_new of angle
//! ψ* = 2 atan2(sin(φ/2) ê·n, cos(φ/2)) (swing–twist decomposition of the
//! rotation by φ about ê). The caller's eq. B5 gives ψ = φ ê·n instead,
//! which differs by φ³ c(1 − c²)/12 + O(φ⁵), c = ê·n: a third-order error
//! per step that vanishes as the step shrinks.

use crate::common::{law, pair_kinematics, tangential_part, tilted, unit_vector, vector, Bead};
use glam::{DQuat, DVec3};
use isopack_contact::{ContactHistory, ContactKinematics, HertzMindlin};
use isopack_core::Friction;
use proptest::prelude::*;

/// The pair after a rigid motion: rotation `rot` about `pivot_point`, then
/// translation `shift`.
struct RigidMotion {
    rot: DQuat,
    pivot_point: DVec3,
    shift: DVec3,
}

impl RigidMotion {
    fn apply(&self, r: DVec3) -> DVec3 {
        self.rot * (r - self.pivot_point) + self.pivot_point + self.shift
    }
}

/// Kinematics of a pair (i at `r_i`, j at `r_i + d n_old`) moved by `motion`,
/// with the contact-point slip measured from the displaced points and the
/// pivot angle supplied by the caller.
fn moved_pair(
    r_i: DVec3,
    n_old: DVec3,
    h: f64,
    motion: &RigidMotion,
    pivot: f64,
) -> ContactKinematics {
    let d = 1.0 - h;
    let r_j = r_i + d * n_old;
    let (ri2, rj2) = (motion.apply(r_i), motion.apply(r_j));
    let c_i = r_i + 0.5 * d * n_old;
    let c_j = r_j - 0.5 * d * n_old;
    let slip = (motion.apply(c_i) - c_i) - (motion.apply(c_j) - c_j);
    let sep = rj2 - ri2;
    ContactKinematics {
        normal: sep.normalize(),
        overlap: 1.0 - sep.length(),
        overlap_rate: 0.0,
        slip,
        pivot_angle: pivot,
    }
}

fn stored(t: DVec3, n: DVec3, h: f64) -> ContactHistory {
    ContactHistory {
        tangential: t,
        normal: n,
        overlap: h,
    }
}

fn exact_twist(axis: DVec3, angle: f64, n: DVec3) -> f64 {
    2.0 * ((0.5 * angle).sin() * axis.dot(n)).atan2((0.5 * angle).cos())
}

fn frictional() -> HertzMindlin {
    law(Friction::Infinite)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// Rolling by any arc then pivoting by any ψ: T_new = R T_old exactly.
    #[test]
    fn rolling_then_pivoting_rotates_t_exactly(
        n_old in unit_vector(), hint in unit_vector(), tilt in 0.0..0.1f64,
        psi in prop_oneof![-0.1..0.1f64, -2e-3..2e-3f64], t_dir in unit_vector(),
        t_mag in 1e-6..1e-1f64,
    ) {
        let h = 1e-3;
        let n_new = tilted(n_old, hint, tilt);
        let t_old = tangential_part(t_dir, n_old).normalize_or_zero() * t_mag;
        let rot = DQuat::from_axis_angle(n_new, psi) * DQuat::from_rotation_arc(n_old, n_new);
        let k = ContactKinematics {
            normal: n_new, overlap: h, overlap_rate: 0.0, slip: DVec3::ZERO, pivot_angle: psi,
        };
        let mut history = stored(t_old, n_old, h);
        let f = frictional().update(&k, &mut history);
        let expected = rot * t_old;
        prop_assert!((f.tangential - expected).length() <= 1e-12 * t_mag,
            "{:?} vs {:?}", f.tangential, expected);
        prop_assert!((f.tangential.length() - t_mag).abs() <= 1e-14 * t_mag);
    }

    /// A rigid rotation (random axis, angle ≤ 0.1 rad, random centre) plus a
    /// translation of the whole pair: zero slip, same h, ‖T‖ kept; T = R T_old
    /// to round-off with the exact twist angle, and within the closed-form
    /// third-order error with the caller's ψ = ω·n Δt.
    #[test]
    fn rigid_motion_of_the_pair_rotates_t(
        r_i in vector(5.0), n_old in unit_vector(), axis in unit_vector(),
        angle in -0.1..0.1f64, centre in vector(5.0), shift in vector(1.0),
        t_dir in unit_vector(), h in 1e-5..1e-2f64,
    ) {
        let motion = RigidMotion {
            rot: DQuat::from_axis_angle(axis, angle), pivot_point: centre, shift,
        };
        let t_mag = 0.1 * frictional().normal_force(h);
        let t_old = tangential_part(t_dir, n_old).normalize_or_zero() * t_mag;
        let expected = motion.rot * t_old;

        let mut exact = moved_pair(r_i, n_old, h, &motion, exact_twist(axis, angle, n_old));
        prop_assert!(exact.slip.length() <= 1e-14 * (1.0 + r_i.length() + centre.length()));
        prop_assert!((exact.overlap - h).abs() <= 1e-13);
        // A rigid motion keeps h; the round-off of 1 − |r_ij| (1e-16) would
        // otherwise trigger Walton's rescaling at the 1e-11 level.
        exact.overlap = h;
        let mut history = stored(t_old, n_old, h);
        let f = frictional().update(&exact, &mut history);
        // The measured slip is zero up to the round-off of the positions;
        // K_T times it is the part of T that round-off may add.
        let noise = frictional().tangential_stiffness(h) * exact.slip.length();
        prop_assert!((f.tangential - expected).length() <= 1e-10 * t_mag + noise);
        prop_assert!((f.tangential.length() - t_mag).abs() <= 1e-12 * t_mag + noise);

        let c = axis.dot(n_old);
        let mut b5 = moved_pair(r_i, n_old, h, &motion, angle * c);
        b5.overlap = h;
        let mut history = stored(t_old, n_old, h);
        let f = frictional().update(&b5, &mut history);
        let twist_error = (angle * c - exact_twist(axis, angle, n_old)).abs();
        let bound = angle.abs().powi(3) * c.abs() * (1.0 - c * c) / 12.0 * 1.01;
        prop_assert!(twist_error <= bound + 1e-15);
        prop_assert!((f.tangential - expected).length() <= (bound + 1e-10) * t_mag + noise);
        prop_assert!((f.tangential.length() - t_mag).abs() <= 1e-12 * t_mag + noise);
    }
}

/// A pair spun by 1 rad as one body about a tilted axis, in M steps with the
/// caller's B5 pivot: the final T converges to R T_old as M⁻² (total error
/// M × (φ/M)³), with ‖T‖ kept at every M.
#[test]
fn stepped_rigid_rotation_converges_to_the_rigid_result() {
    let law = frictional();
    let axis = DVec3::new(1.0, 1.0, 0.3).normalize();
    let omega = axis; // 1 rad per unit time
    let h = 1e-3;
    let n0 = DVec3::X;
    let t_old = DVec3::new(0.0, 0.6, 0.8) * 1e-3;
    let expected = DQuat::from_axis_angle(axis, 1.0) * t_old;
    let errors: Vec<f64> = [8usize, 32]
        .iter()
        .map(|&steps| {
            let dt = 1.0 / steps as f64;
            let mut history = stored(t_old, n0, h);
            let (mut i, mut j) = (
                Bead {
                    r: DVec3::ZERO,
                    v: DVec3::ZERO,
                    omega,
                },
                Bead {
                    r: (1.0 - h) * n0,
                    v: DVec3::ZERO,
                    omega,
                },
            );
            let step_rot = DQuat::from_axis_angle(axis, dt);
            let mut t = DVec3::ZERO;
            for _ in 0..steps {
                i.r = step_rot * i.r;
                j.r = step_rot * j.r;
                // Rigid rotation about the origin: v = ω × r, slip is zero.
                i.v = omega.cross(i.r);
                j.v = omega.cross(j.r);
                let k = pair_kinematics(&i, &j, dt);
                assert!(k.slip.length() <= 1e-15);
                t = law.update(&k, &mut history).tangential;
                assert!((t.length() - t_old.length()).abs() <= 1e-15);
            }
            (t - expected).length() / t_old.length()
        })
        .collect();
    assert!(errors[0] < 1e-3, "coarse error {}", errors[0]);
    let ratio = errors[0] / errors[1];
    assert!(
        (12.0..20.0).contains(&ratio),
        "errors {errors:?}: not second order"
    );
}
