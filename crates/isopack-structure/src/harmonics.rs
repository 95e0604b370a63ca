//! Orthonormal spherical harmonics Y_lm for m = 0..=l.

use std::f64::consts::PI;

use isopack_core::DVec3;

/// A complex number as (real, imaginary).
pub(crate) type Complex = (f64, f64);

/// Highest order l supported (fixed-size scratch, no allocation per bond).
pub(crate) const MAX_L: usize = 12;

/// Writes `Y_lm(n)` for m = 0..=l into `out[..=l]`, orthonormal on the unit
/// sphere with the Condon–Shortley phase; `Y_{l,−m} = (−1)^m conj(Y_lm)`.
/// `n` must be non-zero (it is normalised here).
///
/// Uses the fully normalised associated Legendre recurrences, stable for
/// all θ: `P̄_m^m = −√((2m+1)/(2m)) sinθ P̄_{m−1}^{m−1}`,
/// `P̄_{m+1}^m = √(2m+3) cosθ P̄_m^m`,
/// `P̄_l^m = a_lm (cosθ P̄_{l−1}^m − b_lm P̄_{l−2}^m)`.
pub(crate) fn spherical_harmonics(l: usize, n: DVec3, out: &mut [Complex; MAX_L + 1]) {
    let u = n.normalize();
    let x = u.z;
    let sin_theta = u.x.hypot(u.y);
    let phi = u.y.atan2(u.x);
    let mut diagonal = (4.0 * PI).sqrt().recip();
    for (m, slot) in out.iter_mut().enumerate().take(l + 1) {
        if m > 0 {
            let mf = m as f64;
            diagonal *= -((2.0 * mf + 1.0) / (2.0 * mf)).sqrt() * sin_theta;
        }
        let p = legendre_column(l, m, x, diagonal);
        let (s, c) = (m as f64 * phi).sin_cos();
        *slot = (p * c, p * s);
    }
}

/// `P̄_l^m(x)` from `P̄_m^m(x) = diagonal`, by recurrence in l.
fn legendre_column(l: usize, m: usize, x: f64, diagonal: f64) -> f64 {
    if l == m {
        return diagonal;
    }
    let mf = m as f64;
    let mut before = diagonal;
    let mut current = x * (2.0 * mf + 3.0).sqrt() * diagonal;
    for k in m + 2..=l {
        let kf = k as f64;
        let a = ((4.0 * kf * kf - 1.0) / (kf * kf - mf * mf)).sqrt();
        let prev = kf - 1.0;
        let b = ((prev * prev - mf * mf) / (4.0 * prev * prev - 1.0)).sqrt();
        let next = a * (x * current - b * before);
        before = current;
        current = next;
    }
    current
}

/// `Σ_{m=−l}^{l} |q_m|²` from the m ≥ 0 half of a set with the symmetry of
/// harmonics of a real function (`q_{−m} = (−1)^m conj(q_m)`).
pub(crate) fn norm_squared(q: &[Complex]) -> f64 {
    let mut sum = q[0].0 * q[0].0 + q[0].1 * q[0].1;
    for &(re, im) in &q[1..] {
        sum += 2.0 * (re * re + im * im);
    }
    sum
}

/// `Σ_{m=−l}^{l} q_m(i) conj(q_m(j))` (real for such sets), from the m ≥ 0
/// halves.
pub(crate) fn inner_product(qi: &[Complex], qj: &[Complex]) -> f64 {
    let mut sum = qi[0].0 * qj[0].0 + qi[0].1 * qj[0].1;
    for (&(ar, ai), &(br, bi)) in qi[1..].iter().zip(&qj[1..]) {
        sum += 2.0 * (ar * br + ai * bi);
    }
    sum
}
