//! The FCC order parameter that tells when the crystal has melted.

use glam::DVec3;

/// Miller indices of the seven independent shortest reciprocal vectors of the
/// FCC lattice in its conventional cubic cell: four {111} and three {200}
/// (a vector and its opposite give the same modulus).
const FCC_RECIPROCAL: [[f64; 3]; 7] = [
    [1.0, 1.0, 1.0],
    [1.0, 1.0, -1.0],
    [1.0, -1.0, 1.0],
    [-1.0, 1.0, 1.0],
    [2.0, 0.0, 0.0],
    [0.0, 2.0, 0.0],
    [0.0, 0.0, 2.0],
];

/// FCC translational order parameter of fractional positions `s` in a cell
/// holding `cells_per_edge` conventional unit cells along each axis:
/// `max_k |(1/n) Σ_j exp(i k·r_j)|` over the seven shortest independent
/// reciprocal vectors, Miller indices m ∈ {111} (four) and {200} (three),
/// `k·r = 2π · cells_per_edge · (m·s)`.
///
/// It is 1 for the perfect crystal (any origin) and of order `n^{-1/2}` in a
/// gas: for uncorrelated positions `n |ρ_k|²` is exponentially distributed
/// with mean 1.
pub fn fcc_order_parameter(s: &[DVec3], cells_per_edge: usize) -> f64 {
    let scale = std::f64::consts::TAU * cells_per_edge as f64;
    let n = s.len().max(1) as f64;
    FCC_RECIPROCAL
        .iter()
        .map(|&m| {
            let m = DVec3::from_array(m) * scale;
            let (re, im) = s.iter().fold((0.0, 0.0), |(re, im), &x| {
                let (sin, cos) = m.dot(x).sin_cos();
                (re + cos, im + sin)
            });
            (re * re + im * im).sqrt() / n
        })
        .fold(0.0, f64::max)
}
