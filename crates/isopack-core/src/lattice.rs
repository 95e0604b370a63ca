//! The FCC start of every procedure.

use glam::DVec3;

use crate::{Cell, ParamError};

/// Face-centred cubic crystal of `n = 4k³` beads of diameter `a` in a cubic
/// cell at solid fraction `phi` (the start of every procedure, Sec. III B 2).
///
/// Returns the cell and the fractional positions. The conventional cubic unit
/// cell has edge `L/k`; at Φ_fcc = π/(3√2) ≈ 0.7405 neighbours touch.
pub fn fcc(k: usize, a: f64, phi: f64) -> Result<(Cell, Vec<DVec3>), ParamError> {
    if k == 0 {
        return Err(ParamError {
            field: "k",
            value: 0.0,
            reason: "FCC needs at least one unit cell per edge (n = 4k³)",
        });
    }
    let n = 4 * k * k * k;
    let cell = Cell::cubic_for_solid_fraction(n, a, phi)?;
    let basis = [
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(0.5, 0.5, 0.0),
        DVec3::new(0.5, 0.0, 0.5),
        DVec3::new(0.0, 0.5, 0.5),
    ];
    let inv_k = 1.0 / k as f64;
    // Offset by a quarter unit cell so no bead sits on the cell boundary.
    let offset = DVec3::splat(0.25);
    let mut s = Vec::with_capacity(n);
    for x in 0..k {
        for y in 0..k {
            for z in 0..k {
                let corner = DVec3::new(x as f64, y as f64, z as f64);
                for b in basis {
                    s.push(Cell::wrap((corner + b + offset) * inv_k));
                }
            }
        }
    }
    Ok((cell, s))
}

/// `k` such that `n = 4k³`, if `n` is an FCC size.
pub fn fcc_edge_cells(n: usize) -> Option<usize> {
    let k = ((n as f64 / 4.0).cbrt()).round() as usize;
    (k > 0 && 4 * k * k * k == n).then_some(k)
}
