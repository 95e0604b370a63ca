//! Shared helpers: materials, a bead pair turned into the caller's
//! kinematics, and proptest strategies for geometries and motions.

use glam::{DQuat, DVec3};
use isopack_contact::{ContactKinematics, HertzMindlin};
use isopack_core::{Friction, Material};
use proptest::prelude::*;

/// Stiffness level used by most tests: typical deflections h ~ 1e-3.
pub const KAPPA: f64 = 1000.0;
/// Glass Poisson ratio (paper, Sec. II A).
pub const NU: f64 = 0.3;
/// Paper's friction coefficient.
pub const MU: f64 = 0.3;

/// Material with κ = [`KAPPA`], ν = [`NU`].
pub fn material(friction: Friction, zeta: f64) -> Material {
    Material::from_kappa(KAPPA, NU, friction, zeta).expect("test material is valid")
}

/// Law with κ = [`KAPPA`], ν = [`NU`], no damping.
pub fn law(friction: Friction) -> HertzMindlin {
    HertzMindlin::new(&material(friction, 0.0))
}

/// Position, velocity and spin of a bead of diameter 1.
#[derive(Debug, Clone, Copy)]
pub struct Bead {
    pub r: DVec3,
    pub v: DVec3,
    pub omega: DVec3,
}

/// Kinematics of the contact i–j over a step `dt`, computed the way an MD
/// caller does: normal from i to j, h = 1 − |r_ij|, slip of i's contact
/// point relative to j's, pivot ½(ω_i + ω_j)·n Δt (eq. B5).
pub fn pair_kinematics(i: &Bead, j: &Bead, dt: f64) -> ContactKinematics {
    let d = j.r - i.r;
    let dist = d.length();
    let n = d / dist;
    let rel_v = j.v - i.v;
    let arm = 0.5 * dist * n;
    let slip = (i.v + i.omega.cross(arm) - j.v - j.omega.cross(-arm)) * dt;
    ContactKinematics {
        normal: n,
        overlap: 1.0 - dist,
        overlap_rate: -rel_v.dot(n),
        slip,
        pivot_angle: 0.5 * (i.omega + j.omega).dot(n) * dt,
    }
}

/// Component of `v` orthogonal to the unit vector `n`.
pub fn tangential_part(v: DVec3, n: DVec3) -> DVec3 {
    v - v.dot(n) * n
}

/// Any unit vector orthogonal to the unit vector `n`.
pub fn some_orthogonal(n: DVec3) -> DVec3 {
    n.any_orthonormal_vector()
}

/// Unit vectors, uniform enough for property tests.
pub fn unit_vector() -> impl Strategy<Value = DVec3> {
    prop::array::uniform3(-1.0..1.0f64)
        .prop_map(DVec3::from_array)
        .prop_filter("not too short", |v| v.length() > 0.1)
        .prop_map(|v| v.normalize())
}

/// Vectors with components in (−scale, scale).
pub fn vector(scale: f64) -> impl Strategy<Value = DVec3> {
    prop::array::uniform3(-scale..scale).prop_map(DVec3::from_array)
}

/// `n` turned by an angle in [0, max_angle] about a random axis ⟂ `n`.
pub fn tilted(n: DVec3, axis_hint: DVec3, angle: f64) -> DVec3 {
    let axis = tangential_part(axis_hint, n);
    let axis = if axis.length() > 1e-6 {
        axis.normalize()
    } else {
        some_orthogonal(n)
    };
    DQuat::from_axis_angle(axis, angle) * n
}
