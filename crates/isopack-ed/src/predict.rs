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
    pair_collision_within(dr, dv, sigma, growth, f64::INFINITY)
}

/// [`pair_collision_delay`] if it is below `horizon`, else `None`.
///
/// Written to run without data-dependent branches until the final select:
/// the conditions are combined with non-short-circuit `&`/`|`, and `τ <
/// horizon` is tested as `c < horizon·q` (q > 0) so that the division is
/// done only for a hit. A neighbour loop over such pairs is then bound by
/// arithmetic, not by mispredicted branches (half the pairs recede, at
/// random).
#[inline]
pub(crate) fn pair_collision_within(
    dr: DVec3,
    dv: DVec3,
    sigma: f64,
    growth: f64,
    horizon: f64,
) -> Option<f64> {
    let b = dr.dot(dv) - sigma * growth;
    let a = dv.length_squared() - growth * growth;
    let c = dr.length_squared() - sigma * sigma;
    let disc = b * b - a * c;
    // q > 0 whenever the pair meets (b < 0, or a < 0 with c > 0).
    let q = disc.max(0.0).sqrt() - b;
    let approaching = b < 0.0;
    let meets = (approaching | (a < 0.0)) & (disc >= 0.0);
    let apart = c > 0.0;
    if apart & meets & (c < horizon * q) {
        Some(c / q)
    } else if !apart & approaching {
        Some(0.0)
    } else {
        None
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
