//! Energy balance of App. A: along any loading path the stored elastic
//! energy w (eq. A1) never exceeds the work done on the contact, thanks to
//! Walton's rescaling; without it a closed cycle creates energy.

use crate::common::{law, MU};
use glam::DVec3;
use isopack_contact::{ContactHistory, ContactKinematics, HertzMindlin};
use isopack_core::Friction;
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const H_MIN: f64 = 5e-4;
const H_MAX: f64 = 1e-3;

/// A step of the path: new deflection and tangential displacement of i's
/// contact point relative to j's (in the plane ⟂ z).
fn step(h: f64, du: DVec3) -> ContactKinematics {
    ContactKinematics {
        normal: DVec3::Z,
        overlap: h,
        overlap_rate: 0.0,
        slip: du,
        pivot_angle: 0.0,
    }
}

/// Work and energy bookkeeping along a path, with the trapezoid rule
/// W += N̄ Δh + T̄·Δu over the forces the law returns.
struct Ledger<'a> {
    law: &'a HertzMindlin,
    h: f64,
    n: f64,
    t: DVec3,
    work: f64,
}

impl<'a> Ledger<'a> {
    fn start(law: &'a HertzMindlin, h: f64) -> Self {
        Ledger {
            law,
            h,
            n: law.normal_force(h),
            t: DVec3::ZERO,
            work: 0.0,
        }
    }

    fn record(&mut self, h: f64, du: DVec3, t: DVec3) {
        let n = self.law.normal_force(h);
        self.work += 0.5 * (self.n + n) * (h - self.h) + 0.5 * (self.t + t).dot(du);
        (self.h, self.n, self.t) = (h, n, t);
    }

    fn energy(&self) -> f64 {
        self.law.elastic_energy(self.h, self.t)
    }
}

/// Random walk in (h, u_T) with persistent segments, so that the path loads,
/// unloads, sticks, slides and reverses. Increments are small enough that
/// K_T |Δu| ≤ µN/2 everywhere (a "small step" in the sense of the bounds).
fn walk(seed: u64, law: &HertzMindlin, steps: usize) -> Vec<(f64, DVec3)> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let du_max = MU * law.normal_force(H_MIN) / (2.0 * law.tangential_stiffness(H_MAX));
    let dh_max = 2e-2 * (H_MAX - H_MIN);
    let mut h = 0.5 * (H_MIN + H_MAX);
    let (mut dir, mut drift, mut left) = (DVec3::X, 0.0, 0usize);
    let mut path = Vec::with_capacity(steps);
    for _ in 0..steps {
        if left == 0 {
            let a: f64 = rng.random_range(0.0..std::f64::consts::TAU);
            dir = DVec3::new(a.cos(), a.sin(), 0.0);
            drift = rng.random_range(-1.0..1.0);
            left = rng.random_range(5..60);
        }
        left -= 1;
        let noise = DVec3::new(
            rng.random_range(-0.3..0.3),
            rng.random_range(-0.3..0.3),
            0.0,
        );
        let du = (dir * rng.random_range(0.0..0.7) + noise) * du_max;
        let dh = (drift + rng.random_range(-0.5..0.5)) * dh_max;
        h = (h + dh).clamp(H_MIN, H_MAX);
        path.push((h, du));
    }
    path
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// w(final) − w(start) ≤ W + tolerance at every step. The tolerance is a
    /// bound on the quadrature errors, not a fudge: the trapezoid error of
    /// ∫N dh, |Δh|³ max|N''|/12 with N'' = Ẽ/(4√h), and the O(Δh Δu²) term by
    /// which the Walton-scaled and unscaled midpoints differ,
    /// (|Δh|/h) K_T |Δu|²/8.
    #[test]
    fn stored_energy_never_exceeds_work(seed in any::<u64>(), mu_index in 0..3usize) {
        let friction = [Friction::Coulomb(MU), Friction::Coulomb(0.05), Friction::Infinite][mu_index];
        let law = law(friction);
        let e_tilde = 3.0 * law.normal_force(1.0);
        let kt_max = law.tangential_stiffness(H_MAX);
        let path = walk(seed, &law, 400);
        let mut ledger = Ledger::start(&law, 0.5 * (H_MIN + H_MAX));
        let w0 = ledger.energy();
        let mut history = ContactHistory { tangential: DVec3::ZERO, normal: DVec3::Z, overlap: ledger.h };
        let (mut tol, mut slid, mut unloaded) = (0.0, 0usize, 0usize);
        for (step_index, &(h, du)) in path.iter().enumerate() {
            let dh = (h - ledger.h).abs();
            unloaded += usize::from(h < ledger.h);
            let f = law.update(&step(h, du), &mut history);
            slid += usize::from(f.sliding);
            ledger.record(h, du, f.tangential);
            tol += e_tilde * dh.powi(3) / (48.0 * H_MIN.sqrt())
                + dh / H_MIN * kt_max * du.length_squared() / 8.0;
            let excess = ledger.energy() - w0 - ledger.work;
            prop_assert!(excess <= tol + 1e-12 * w0,
                "step {}: energy exceeds work by {} (tolerance {})", step_index, excess, tol);
        }
        prop_assert!(unloaded > 0);
        if friction != Friction::Infinite {
            prop_assert!(slid > 0, "path never reached the Coulomb limit");
        }
    }
}

/// Closed cycle at µ = ∞ (App. A's example, made into a cycle):
/// A: displace u_T by u₁ at h₁; B: unload to h₂ at fixed u_T;
/// C: bring u_T back to 0 at h₂; D: reload to h₁ at u_T = 0.
/// With Walton, B scales T = K₁u₁ down to K₂u₁, C brings it to 0 and the
/// cycle dissipates (K₁ − K₂)u₁²/2. Without it (computed here), T keeps K₁u₁
/// in B, C leaves (K₁ − K₂)u₁, and the cycle *creates*
/// (K₁ − K₂)u₁²/2 + (K₁ − K₂)²u₁²/(2K₁) of energy.
#[test]
fn walton_makes_the_closed_cycle_dissipative() {
    let law = law(Friction::Infinite);
    let (h1, h2, u1, legs) = (H_MAX, H_MIN, 1e-5, 100);
    let (k1, k2) = (law.tangential_stiffness(h1), law.tangential_stiffness(h2));
    let mut path = Vec::new();
    let du = DVec3::X * (u1 / legs as f64);
    let lerp = |a: f64, b: f64, s: usize| a + (b - a) * s as f64 / legs as f64;
    path.extend((1..=legs).map(|_| (h1, du)));
    path.extend((1..=legs).map(|s| (lerp(h1, h2, s), DVec3::ZERO)));
    path.extend((1..=legs).map(|_| (h2, -du)));
    path.extend((1..=legs).map(|s| (lerp(h2, h1, s), DVec3::ZERO)));

    let mut walton = Ledger::start(&law, h1);
    let mut unscaled = Ledger::start(&law, h1);
    let w0 = walton.energy();
    let mut history = ContactHistory {
        tangential: DVec3::ZERO,
        normal: DVec3::Z,
        overlap: h1,
    };
    let mut t_unscaled = DVec3::ZERO;
    for &(h, du) in &path {
        let f = law.update(&step(h, du), &mut history);
        walton.record(h, du, f.tangential);
        t_unscaled += law.tangential_stiffness(h) * du;
        unscaled.record(h, du, t_unscaled);
    }
    let scale = k1 * u1 * u1;
    let dissipated = walton.work - (walton.energy() - w0);
    let expected = 0.5 * (k1 - k2) * u1 * u1;
    assert!(
        (dissipated - expected).abs() <= 1e-9 * scale,
        "{dissipated} vs {expected}"
    );
    assert!(walton.t.length() <= 1e-12 * k1 * u1, "T should return to 0");

    let created = (unscaled.energy() - w0) - unscaled.work;
    let expected_created = expected + (k1 - k2).powi(2) * u1 * u1 / (2.0 * k1);
    assert!(
        (created - expected_created).abs() <= 1e-9 * scale,
        "{created} vs {expected_created}"
    );
    assert!(created > 0.1 * scale, "the unscaled law creates energy");
}
