//! The Hertz–Mindlin contact law of one contact (eqs. 1–5, App. A, B).

use glam::DVec3;
use isopack_core::{Friction, Material};
use serde::{Deserialize, Serialize};

use crate::lanes::{ForceLanes, HistoryLanes, KinematicsLanes};

/// Hertz–Mindlin law with Coulomb friction, Walton rescaling and normal
/// viscous damping, for equal beads (a = 1, m = 1). See the crate docs for the
/// order in which the slots are evaluated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzMindlin {
    /// Ẽ√a in units of P a² (a = 1): Ẽ = κ^{3/2}.
    e_tilde: f64,
    /// K_T / K_N = (2 − 2ν)/(2 − ν).
    tangential_ratio: f64,
    friction: Friction,
    zeta: f64,
}

/// What the caller measures of one contact over one step.
///
/// Convention: `normal` points from the centre of bead i to the centre of
/// bead j; the contact force returned is the force exerted by i on j.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactKinematics {
    /// Unit normal at the end of the step, from i to j.
    pub normal: DVec3,
    /// Normal deflection h = a − |r_ij| at the end of the step (> 0 in
    /// contact).
    pub overlap: f64,
    /// Rate of deflection ḣ (> 0 when approaching).
    pub overlap_rate: f64,
    /// Displacement of i's material contact point relative to j's over the
    /// step (its normal part is ignored). Friction drags j along with it.
    pub slip: DVec3,
    /// Rotation angle of the pair about the normal during the step,
    /// `½(ω_i + ω_j)·n Δt` (eq. B5), in radians.
    ///
    /// Rolling (n_old → n_new) then pivoting by this angle reproduces a
    /// rigid rotation of the pair exactly when the angle is the twist of that
    /// rotation about n; eq. B5 agrees with the twist to O(Δθ³) per step.
    pub pivot_angle: f64,
}

/// State a contact carries from step to step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactHistory {
    /// Elastic tangential force exerted by i on j.
    pub tangential: DVec3,
    /// Unit normal at the previous step.
    pub normal: DVec3,
    /// Deflection at the previous step (0 for a new contact).
    pub overlap: f64,
}

impl ContactHistory {
    /// History of a contact that has just formed with normal `normal`.
    pub fn new(normal: DVec3) -> Self {
        ContactHistory {
            tangential: DVec3::ZERO,
            normal,
            overlap: 0.0,
        }
    }
}

/// Forces of one contact, exerted by i on j: `normal·n + tangential`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactForce {
    /// Total normal force, elastic plus viscous, clamped at ≥ 0.
    pub normal: f64,
    /// Elastic (Hertz) normal force N.
    pub elastic_normal: f64,
    /// Tangential force T (elastic; no tangential viscosity).
    pub tangential: DVec3,
    /// True when the Coulomb limit was reached this step.
    pub sliding: bool,
}

impl HertzMindlin {
    /// The law for a material given in reduced units.
    pub fn new(material: &Material) -> Self {
        let nu = material.poisson();
        HertzMindlin {
            e_tilde: material.e_tilde(),
            tangential_ratio: (2.0 - 2.0 * nu) / (2.0 - nu),
            friction: material.friction(),
            zeta: material.zeta(),
        }
    }

    /// Friction slot of this law.
    pub fn friction(&self) -> Friction {
        self.friction
    }

    /// Hertz normal force N(h) = (Ẽ√a/3) h^{3/2} (eq. 1); 0 for h ≤ 0.
    pub fn normal_force(&self, h: f64) -> f64 {
        if h <= 0.0 {
            return 0.0;
        }
        force_from_stiffness(self.normal_stiffness(h), h)
    }

    /// Normal stiffness K_N(h) = dN/dh = (Ẽ√a/2) h^{1/2} (eq. 2).
    ///
    /// 0 for h ≤ 0; a NaN deflection gives NaN (`f64::max` would hide it).
    #[inline(always)]
    pub fn normal_stiffness(&self, h: f64) -> f64 {
        if h <= 0.0 {
            return 0.0;
        }
        0.5 * self.e_tilde * h.sqrt()
    }

    /// Tangential stiffness K_T(h) = (2 − 2ν)/(2 − ν) K_N(h) (eq. 3).
    pub fn tangential_stiffness(&self, h: f64) -> f64 {
        self.tangential_ratio * self.normal_stiffness(h)
    }

    /// Deflection at which the Hertz force equals `n`: h = (3N/Ẽ)^{2/3}.
    pub fn overlap_for_force(&self, n: f64) -> f64 {
        (3.0 * n.max(0.0) / self.e_tilde).powf(2.0 / 3.0)
    }

    /// Viscous coefficient α(h) = ζ √(2 m K_N(h)) (eq. 5), m = 1.
    pub fn damping_coefficient(&self, h: f64) -> f64 {
        self.damping_from_stiffness(self.normal_stiffness(h))
    }

    /// α = ζ √(2 m K_N) from K_N (m = 1).
    #[inline(always)]
    pub(crate) fn damping_from_stiffness(&self, normal_stiffness: f64) -> f64 {
        self.zeta * (2.0 * normal_stiffness).sqrt()
    }

    /// Recoverable elastic energy w = (2/15)Ẽ√a h^{5/2} + T²/(2K_T) (A1), in
    /// a³P; 0 for h ≤ 0.
    ///
    /// The normal part is ∫₀ʰ N dh, so N = dw/dh = −dw/d|r_ij| (the paper
    /// prints the prefactor as 2/5, inconsistent with its eq. 1); at fixed h
    /// and T = K_T u_T the tangential part is K_T u_T²/2, so T = ∂w/∂u_T.
    pub fn elastic_energy(&self, h: f64, tangential: DVec3) -> f64 {
        if h <= 0.0 {
            return 0.0;
        }
        let normal = 2.0 / 15.0 * self.e_tilde * h * h * h.sqrt();
        let t2 = tangential.length_squared();
        if t2 == 0.0 {
            normal
        } else {
            normal + t2 / (2.0 * self.tangential_stiffness(h))
        }
    }

    /// Advances one contact by one step: returns its forces and updates
    /// `history` (see the crate docs for the order of the slots): the lane
    /// code of [`HertzMindlin::update_lanes`] on a single lane.
    ///
    /// A contact with `overlap ≤ 0` carries no force and its tangential
    /// history is cleared.
    #[inline]
    pub fn update(&self, k: &ContactKinematics, history: &mut ContactHistory) -> ContactForce {
        let mut lanes = HistoryLanes::<1>::default();
        lanes.set(0, history);
        let mut kinematics = KinematicsLanes::<1>::default();
        kinematics.set(0, k);
        let mut out = ForceLanes::<1>::default();
        self.update_lanes(&kinematics, &mut lanes, &mut out);
        *history = lanes.get(0);
        out.get(0)
    }

    /// K_T / K_N.
    pub(crate) fn tangential_ratio(&self) -> f64 {
        self.tangential_ratio
    }
}

/// Hertz: N = (Ẽ√a/3) h^{3/2} = (2/3) K_N h, so N reuses K_N's square root.
#[inline(always)]
pub(crate) fn force_from_stiffness(normal_stiffness: f64, h: f64) -> f64 {
    2.0 / 3.0 * normal_stiffness * h
}

/// Pivot angles below this (in radians) take the sin/cos series.
pub(crate) const PIVOT_SERIES_LIMIT: f64 = 1e-3;
