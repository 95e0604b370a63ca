//! The force distribution P(f) (Figs. 2, 11) and power-law fits (eq. 32).

use isopack_core::{Packing, ParamError};
use serde::Serialize;

use crate::{Backbone, StructureError};

/// Probability density of normalised normal forces f = N/⟨N⟩ on the
/// backbone contacts (Figs. 2 and 11).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ForceDistribution {
    /// Bin centres f.
    pub f: Vec<f64>,
    /// P(f): fraction of contacts in the bin over the bin width.
    pub pdf: Vec<f64>,
    /// Fraction of contacts with f at or above the last bin.
    pub beyond: f64,
}

/// P(f) on `0 ≤ f < f_max` in `bins` bins, over the force-carrying
/// contacts of `backbone` (an empty backbone gives zeros).
pub fn force_distribution(
    packing: &Packing,
    backbone: &Backbone,
    f_max: f64,
    bins: usize,
) -> Result<ForceDistribution, StructureError> {
    ParamError::positive("f_max", f_max)?;
    ParamError::positive("bins", bins as f64)?;
    if backbone
        .contacts
        .iter()
        .any(|&c| c >= packing.contacts.len())
    {
        return Err(StructureError::ForeignBackbone);
    }
    let forces: Vec<f64> = backbone
        .contacts
        .iter()
        .map(|&c| packing.contacts[c].normal_force)
        .collect();
    let count = forces.len().max(1) as f64;
    let mean = forces.iter().sum::<f64>() / count;
    let width = f_max / bins as f64;
    let mut hist = vec![0usize; bins];
    let mut beyond = 0usize;
    for n in &forces {
        let k = (n / mean / width) as usize;
        match hist.get_mut(k) {
            Some(h) => *h += 1,
            None => beyond += 1,
        }
    }
    Ok(ForceDistribution {
        f: (0..bins).map(|k| (k as f64 + 0.5) * width).collect(),
        pdf: hist.iter().map(|&h| h as f64 / count / width).collect(),
        beyond: beyond as f64 / count,
    })
}

/// `z(h) = B + A h^β` (eq. 32) fitted with B given.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PowerLaw {
    /// Offset B (given, not fitted), e.g. z* or z.
    pub offset: f64,
    /// Prefactor A (paper: 11 for z^III of state A).
    pub prefactor: f64,
    /// Exponent β (paper: 0.6 for A; 0.35–0.6 for B, C, D).
    pub exponent: f64,
}

/// Least-squares line through `ln(z − offset)` against `ln h`, over the
/// points with `h > 0` and `z > offset`; `None` with fewer than two such
/// points or a degenerate set of gaps.
pub fn fit_power_law(gaps: &[f64], z: &[f64], offset: f64) -> Option<PowerLaw> {
    let points: Vec<(f64, f64)> = gaps
        .iter()
        .zip(z)
        .filter(|&(&h, &zh)| h > 0.0 && zh > offset)
        .map(|(&h, &zh)| (h.ln(), (zh - offset).ln()))
        .collect();
    let k = points.len() as f64;
    if points.len() < 2 {
        return None;
    }
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(sx, sy), &(x, y)| (sx + x, sy + y));
    let (mx, my) = (sx / k, sy / k);
    let (sxx, sxy) = points.iter().fold((0.0, 0.0), |(a, b), &(x, y)| {
        (a + (x - mx) * (x - mx), b + (x - mx) * (y - my))
    });
    if sxx <= 0.0 {
        return None;
    }
    let exponent = sxy / sxx;
    Some(PowerLaw {
        offset,
        prefactor: (my - exponent * mx).exp(),
        exponent,
    })
}
