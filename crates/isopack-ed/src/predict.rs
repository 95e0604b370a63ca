//! Exact event prediction for spheres of common diameter σ(t) = σ + g t, and
//! the collision rule.
//!
//! Overlap safety (the convention of Donev, Torquato & Stillinger, J. Comput.
//! Phys. 202 (2005) 737): a pair whose squared gap `|r|² − σ²` is not positive
//! (touching, or overlapping by round-off) collides *now* if it approaches and
//! never if it recedes. The smallest positive root is taken in the form
//! `c / (−b + √(b² − a c))`, which has no cancellation for approaching pairs.

use glam::DVec3;

/// Delay τ ≥ 0 until two spheres at separation `dr` (i → j) with relative
/// velocity `dv = v_j − v_i` touch, when the contact distance is `sigma` now
/// and grows at rate `growth` (dσ/dt). `None` if they never touch.
///
/// Solves `|dr + dv τ|² = (σ + g τ)²`, i.e. `a τ² + 2 b τ + c = 0` with
/// `a = dv² − g²`, `b = dr·dv − σ g`, `c = dr² − σ²`.
#[inline]
pub fn pair_collision_delay(dr: DVec3, dv: DVec3, sigma: f64, growth: f64) -> Option<f64> {
    let delay = pair_delay(dr, dv, sigma, growth);
    (delay < f64::INFINITY).then_some(delay)
}

/// [`pair_collision_delay`] as a plain number, `+∞` for never.
///
/// Written without data-dependent branches: every pair pays the square
/// root and the division, and the result is selected. A loop over a
/// neighbour list then vectorises (see `pairs`), and no branch waits for the
/// square root (half the pairs recede, at random, so such a branch would
/// mispredict often).
#[inline]
pub(crate) fn pair_delay(dr: DVec3, dv: DVec3, sigma: f64, growth: f64) -> f64 {
    let b = dr.dot(dv) - sigma * growth;
    let a = dv.length_squared() - growth * growth;
    let c = dr.length_squared() - sigma * sigma;
    let disc = b * b - a * c;
    // q > 0 whenever the pair meets (b < 0, or a < 0 with c > 0).
    let q = disc.max(0.0).sqrt() - b;
    let approaching = b < 0.0;
    let meets = (approaching | (a < 0.0)) & (disc >= 0.0);
    let apart = c > 0.0;
    let touching = if approaching { 0.0 } else { f64::INFINITY };
    let separate = if meets { c / q } else { f64::INFINITY };
    if apart {
        separate
    } else {
        touching
    }
}

/// Delay τ ≥ 0 until a bead at offset `d` from its shell centre, moving at
/// `v`, leaves a shell of radius `budget` that shrinks at `growth / 2` (half
/// the diameter growth rate: its neighbours' shells shrink too). Returns
/// `f64::INFINITY` for a bead at rest with no growth.
///
/// Solves `|d + v τ| = budget − g τ / 2` for its smallest root with the right
/// side non-negative; the time at which the shell has shrunk to zero bounds it.
#[inline]
pub fn shell_exit_delay(d: DVec3, v: DVec3, budget: f64, growth: f64) -> f64 {
    if budget <= 0.0 {
        return 0.0;
    }
    let half_g = 0.5 * growth;
    let a = v.length_squared() - half_g * half_g;
    let b = d.dot(v) + budget * half_g;
    let c = d.length_squared() - budget * budget;
    if c >= 0.0 {
        return 0.0;
    }
    let collapse = if growth > 0.0 {
        budget / half_g
    } else {
        f64::INFINITY
    };
    // With c < 0 a root exists before the collapse whenever the bead moves or
    // the shell shrinks; `b ≥ 0` covers every sign of `a` in one stable form.
    let disc = (b * b - a * c).max(0.0);
    let root = if b >= 0.0 {
        -c / (b + disc.sqrt())
    } else if a > 0.0 {
        (disc.sqrt() - b) / a
    } else {
        collapse
    };
    root.min(collapse)
}

/// Velocity change of bead j (bead i gets the opposite) when i and j touch
/// along the unit normal `n` (i → j) with relative velocity `dv = v_j − v_i`,
/// while diameters grow at rate `growth`.
///
/// Elastic in the frame of the growing surfaces: the relative normal velocity
/// `v_n = dv·n` becomes `2g − v_n` (Lubachevsky–Stillinger), so the pair
/// separates even though the contact distance grows. Equal masses: the
/// momentum change `Δp = (g − v_n) n` per unit mass. Returns the magnitude
/// `g − v_n`, which is never negative (a receding pair is left alone).
#[inline]
pub fn collision_impulse(n: DVec3, dv: DVec3, growth: f64) -> f64 {
    (growth - dv.dot(n)).max(0.0)
}
