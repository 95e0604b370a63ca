//! The law evaluated on `W` contacts at once, stored as structures of arrays
//! (one `[f64; W]` per component), with no data-dependent branch inside the
//! lane loop: every slot is computed for every lane and the outcome chosen by
//! selection. The compiler turns the lane loop into SIMD instructions; the
//! operations are the IEEE ones of the scalar law (no fused multiply-add),
//! so a lane gives the same bits whatever the vector width.
//!
//! [`HertzMindlin::update`] is this code with `W = 1`.

use glam::DVec3;

use crate::law::{force_from_stiffness, HertzMindlin, PIVOT_SERIES_LIMIT};
use crate::{ContactForce, ContactHistory, ContactKinematics};

/// Lanes per batch in the MD contact loop: two AVX-512 registers of f64
/// (measured faster than 8 or 32 lanes: enough independent divisions and
/// square roots in flight to hide their latency).
pub const LANES: usize = 16;

/// What the caller measures of `W` contacts over one step; lane `l` of each
/// field is [`ContactKinematics`](crate::ContactKinematics) of contact `l`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KinematicsLanes<const W: usize> {
    /// Unit normal (x, y, z) at the end of the step, from i to j.
    pub normal: [[f64; W]; 3],
    /// Deflection h = a − |r_ij|, in a.
    pub overlap: [f64; W],
    /// ḣ, in a/τ.
    pub overlap_rate: [f64; W],
    /// Displacement of i's contact point relative to j's over the step, in a.
    pub slip: [[f64; W]; 3],
    /// Pivot angle ½(ω_i + ω_j)·n Δt, in radians.
    pub pivot_angle: [f64; W],
}

/// History of `W` contacts; lane `l` is [`ContactHistory`](crate::ContactHistory)
/// of contact `l`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HistoryLanes<const W: usize> {
    /// Elastic tangential force exerted by i on j, in a²P.
    pub tangential: [[f64; W]; 3],
    /// Unit normal at the previous step.
    pub normal: [[f64; W]; 3],
    /// Deflection at the previous step (0 for a new contact), in a.
    pub overlap: [f64; W],
}

/// Forces of `W` contacts, exerted by i on j; lane `l` is
/// [`ContactForce`](crate::ContactForce) of contact `l`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceLanes<const W: usize> {
    /// Total normal force, elastic plus viscous, clamped at ≥ 0, in a²P.
    pub normal: [f64; W],
    /// Elastic (Hertz) normal force N, in a²P.
    pub elastic_normal: [f64; W],
    /// Tangential force T, in a²P.
    pub tangential: [[f64; W]; 3],
    /// True when the Coulomb limit was reached this step.
    pub sliding: [bool; W],
}

impl<const W: usize> Default for KinematicsLanes<W> {
    fn default() -> Self {
        KinematicsLanes {
            normal: [[1.0; W], [0.0; W], [0.0; W]],
            overlap: [0.0; W],
            overlap_rate: [0.0; W],
            slip: [[0.0; W]; 3],
            pivot_angle: [0.0; W],
        }
    }
}

impl<const W: usize> Default for HistoryLanes<W> {
    fn default() -> Self {
        HistoryLanes {
            tangential: [[0.0; W]; 3],
            normal: [[1.0; W], [0.0; W], [0.0; W]],
            overlap: [0.0; W],
        }
    }
}

impl<const W: usize> Default for ForceLanes<W> {
    fn default() -> Self {
        ForceLanes {
            normal: [0.0; W],
            elastic_normal: [0.0; W],
            tangential: [[0.0; W]; 3],
            sliding: [false; W],
        }
    }
}

impl<const W: usize> KinematicsLanes<W> {
    /// Stores one contact's kinematics into lane `l`.
    #[inline(always)]
    pub fn set(&mut self, l: usize, k: &ContactKinematics) {
        set_lane(&mut self.normal, l, k.normal);
        self.overlap[l] = k.overlap;
        self.overlap_rate[l] = k.overlap_rate;
        set_lane(&mut self.slip, l, k.slip);
        self.pivot_angle[l] = k.pivot_angle;
    }
}

impl<const W: usize> HistoryLanes<W> {
    /// Stores one contact's history into lane `l`.
    #[inline(always)]
    pub fn set(&mut self, l: usize, h: &ContactHistory) {
        set_lane(&mut self.tangential, l, h.tangential);
        set_lane(&mut self.normal, l, h.normal);
        self.overlap[l] = h.overlap;
    }

    /// The history in lane `l`.
    #[inline(always)]
    pub fn get(&self, l: usize) -> ContactHistory {
        ContactHistory {
            tangential: lane(&self.tangential, l),
            normal: lane(&self.normal, l),
            overlap: self.overlap[l],
        }
    }
}

impl<const W: usize> ForceLanes<W> {
    /// The forces in lane `l`.
    #[inline(always)]
    pub fn get(&self, l: usize) -> ContactForce {
        ContactForce {
            normal: self.normal[l],
            elastic_normal: self.elastic_normal[l],
            tangential: lane(&self.tangential, l),
            sliding: self.sliding[l],
        }
    }
}

/// Lane `l` of a `[[f64; W]; 3]` as a vector.
#[inline(always)]
pub fn lane<const W: usize>(v: &[[f64; W]; 3], l: usize) -> DVec3 {
    DVec3::new(v[0][l], v[1][l], v[2][l])
}

/// Stores `x` into lane `l` of a `[[f64; W]; 3]`.
#[inline(always)]
pub fn set_lane<const W: usize>(v: &mut [[f64; W]; 3], l: usize, x: DVec3) {
    v[0][l] = x.x;
    v[1][l] = x.y;
    v[2][l] = x.z;
}

/// Branch-free choice, so the lane loop stays a straight line of SIMD code.
#[inline(always)]
fn select(condition: bool, yes: f64, no: f64) -> f64 {
    if condition {
        yes
    } else {
        no
    }
}

#[inline(always)]
fn select_vec(condition: bool, yes: DVec3, no: DVec3) -> DVec3 {
    DVec3::new(
        select(condition, yes.x, no.x),
        select(condition, yes.y, no.y),
        select(condition, yes.z, no.z),
    )
}

impl HertzMindlin {
    /// Advances `W` contacts by one step: fills `out` and updates `history`,
    /// lane by lane exactly as [`HertzMindlin::update`] does for one contact
    /// (see the crate docs for the order of the slots). Lanes with
    /// `overlap ≤ 0` carry no force and get a fresh history.
    #[inline(always)]
    pub fn update_lanes<const W: usize>(
        &self,
        k: &KinematicsLanes<W>,
        history: &mut HistoryLanes<W>,
        out: &mut ForceLanes<W>,
    ) {
        let (sin, cos) = pivot_sin_cos(&k.pivot_angle);
        if self.friction().is_frictional() {
            for l in 0..W {
                self.update_lane::<W, true>(k, history, out, (sin[l], cos[l]), l);
            }
        } else {
            for l in 0..W {
                self.update_lane::<W, false>(k, history, out, (sin[l], cos[l]), l);
            }
        }
    }

    /// Slots 1–6 for lane `l`, branch-free.
    #[inline(always)]
    fn update_lane<const W: usize, const FRICTION: bool>(
        &self,
        k: &KinematicsLanes<W>,
        history: &mut HistoryLanes<W>,
        out: &mut ForceLanes<W>,
        pivot: (f64, f64),
        l: usize,
    ) {
        let h = k.overlap[l];
        // A NaN deflection counts as touching, so the NaN reaches the forces.
        let touching = h > 0.0 || h.is_nan();
        let normal = lane(&k.normal, l);
        // One square root serves N, K_N, K_T (eqs. 1–3); α needs h^{1/4}.
        let normal_stiffness = self.normal_stiffness(h);
        let elastic_normal = force_from_stiffness(normal_stiffness, h);
        let (tangential, sliding) = if FRICTION {
            let t = self.tangential_lane(k, history, elastic_normal, normal_stiffness, pivot, l);
            (select_vec(touching, t.0, DVec3::ZERO), touching & t.1)
        } else {
            (DVec3::ZERO, false)
        };
        let viscous = self.damping_from_stiffness(normal_stiffness) * k.overlap_rate[l];
        let total = elastic_normal + viscous;
        // Contacts never attract; a NaN passes (`f64::max` would hide it).
        out.normal[l] = select(touching, select(total < 0.0, 0.0, total), 0.0);
        out.elastic_normal[l] = select(touching, elastic_normal, 0.0);
        set_lane(&mut out.tangential, l, tangential);
        out.sliding[l] = sliding;
        set_lane(&mut history.tangential, l, tangential);
        set_lane(&mut history.normal, l, normal);
        history.overlap[l] = select(touching, h, 0.0);
    }

    /// Slots 2–5 for lane `l`: transport, Walton rescaling, increment,
    /// Coulomb. Returns T and whether it slid.
    #[inline(always)]
    fn tangential_lane<const W: usize>(
        &self,
        k: &KinematicsLanes<W>,
        history: &HistoryLanes<W>,
        elastic_normal: f64,
        normal_stiffness: f64,
        (sin, cos): (f64, f64),
        l: usize,
    ) -> (DVec3, bool) {
        let normal = lane(&k.normal, l);
        let (h, h_old) = (k.overlap[l], history.overlap[l]);
        let t = transport(
            lane(&history.tangential, l),
            lane(&history.normal, l),
            normal,
            (sin, cos),
        );
        // Walton: K_T ∝ h^{1/2}, so T scales by (h_new/h_old)^{1/2} < 1 when
        // the contact unloads, and never up.
        let unloading = h < h_old;
        let t = t * select(unloading, (h / select(unloading, h_old, 1.0)).sqrt(), 1.0);
        let slip = lane(&k.slip, l);
        let slip_t = slip - slip.dot(normal) * normal;
        let t = t + (self.tangential_ratio() * normal_stiffness) * slip_t;
        let limit = self.friction().mu() * elastic_normal;
        let mag2 = t.length_squared();
        // µ = ∞: the limit is infinite and never reached.
        let sliding = mag2 > limit * limit;
        let scale = limit / select(sliding, mag2, 1.0).sqrt();
        (t * select(sliding, scale, 1.0), sliding)
    }
}

/// Carries a tangential vector `t` along with the contact: the minimal
/// rotation taking `n_old` to `n_new` (rolling, B4), then a rotation by the
/// pivot angle about `n_new` (pivoting, B5), given by its sine and cosine.
///
/// The rolling is the product of two reflections,
/// `R v = v + 2(a·v) b − ((a+b)·v)/(1 + a·b) (a+b)` with `a = n_old`,
/// `b = n_new`: exact for any `v`, and it keeps ‖t‖ to round-off. At
/// `a·b → −1` the normal flipped, which no physical step does: `t` is kept.
/// The round-off normal component left by the rolling is removed.
#[inline(always)]
fn transport(t: DVec3, n_old: DVec3, n_new: DVec3, (sin, cos): (f64, f64)) -> DVec3 {
    let sum = n_old + n_new;
    let c = n_old.dot(n_new);
    let turnable = c > -1.0 + 1e-12;
    let along = sum.dot(t) / select(turnable, 1.0 + c, 1.0);
    let rolled = t + (2.0 * n_old.dot(t)) * n_new - along * sum;
    let rolled = select_vec(turnable, rolled, t);
    let rolled = rolled - rolled.dot(n_new) * n_new;
    // Rodrigues about n_new for a vector already orthogonal to it.
    rolled * cos + n_new.cross(rolled) * sin
}

/// sin and cos of each pivot angle. Per-step pivots are tiny; below
/// [`PIVOT_SERIES_LIMIT`] the series to x⁵ and x⁴ is exact in f64 (next
/// terms < 1e-21 relative) and vectorises; larger angles (rare) take the
/// library call.
#[inline(always)]
fn pivot_sin_cos<const W: usize>(angle: &[f64; W]) -> ([f64; W], [f64; W]) {
    let mut sin = [0.0; W];
    let mut cos = [0.0; W];
    for l in 0..W {
        let (x, x2) = (angle[l], angle[l] * angle[l]);
        // Multiplications by the reciprocals: the correction terms they
        // round are below 1e-6 of the result, far under its last bit.
        sin[l] = x * (1.0 - x2 * (1.0 / 6.0) * (1.0 - x2 * (1.0 / 20.0)));
        cos[l] = 1.0 - x2 * 0.5 * (1.0 - x2 * (1.0 / 12.0));
    }
    // A fold, not `any`: no early exit, so one vector compare serves.
    if angle
        .iter()
        .fold(false, |large, x| large | (x.abs() >= PIVOT_SERIES_LIMIT))
    {
        library_sin_cos(angle, &mut sin, &mut cos);
    }
    (sin, cos)
}

/// The rare lanes beyond the series range, out of line so that the library
/// calls do not break up the vector code around them.
#[cold]
#[inline(never)]
fn library_sin_cos<const W: usize>(angle: &[f64; W], sin: &mut [f64; W], cos: &mut [f64; W]) {
    for l in 0..W {
        if angle[l].abs() >= PIVOT_SERIES_LIMIT {
            (sin[l], cos[l]) = angle[l].sin_cos();
        }
    }
}
