//! The pair correlation g(r) and the gap-dependent coordination z(h)
//! (Sec. III F 2, IV E 2).

use isopack_core::{Packing, ParamError};
use serde::Serialize;

use crate::pairs::{pairs_within, selection};
use crate::StructureError;

/// Radial histogram bins `[r_min, r_max)` in units of the bead diameter a,
/// split into `bins` equal intervals.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RadialBins {
    r_min: f64,
    r_max: f64,
    bins: usize,
}

impl RadialBins {
    /// `0 ≤ r_min < r_max`, `bins ≥ 1`; in a.
    pub fn new(r_min: f64, r_max: f64, bins: usize) -> Result<Self, StructureError> {
        ParamError::non_negative("r_min", r_min)?;
        ParamError::positive("r_max - r_min", r_max - r_min)?;
        ParamError::positive("bins", bins as f64)?;
        Ok(RadialBins { r_min, r_max, bins })
    }

    /// The paper's range, 1 ≤ r/a ≤ 2 (Figs. 3 and 5), in `bins` bins.
    pub fn paper(bins: usize) -> Result<Self, StructureError> {
        RadialBins::new(1.0, 2.0, bins)
    }

    fn width(&self) -> f64 {
        (self.r_max - self.r_min) / self.bins as f64
    }
}

/// Pair correlation function g(r) (Sec. III F 1, IV E 1).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PairCorrelation {
    /// Bin centres r/a.
    pub r: Vec<f64>,
    /// g at each bin: pair count over the ideal-gas count at the density of
    /// the selected beads.
    pub g: Vec<f64>,
    /// Number of selected beads.
    pub beads: usize,
}

/// g(r) of the selected beads (all: definition I; backbone only:
/// definition III): `g_k = count_k / [N_s(N_s − 1)/2 · V_k/Ω]` with `V_k` the
/// volume of shell k. `r_max` (in a) must not exceed half the smallest
/// cell length.
pub fn pair_correlation(
    packing: &Packing,
    bins: RadialBins,
    selected: Option<&[bool]>,
) -> Result<PairCorrelation, StructureError> {
    let selected = selection(packing.n(), selected)?;
    let pairs = pairs_within(packing, bins.r_max, &selected)?;
    let mut counts = vec![0usize; bins.bins];
    for p in &pairs {
        let r = p.branch.length();
        let k = ((r - bins.r_min) / bins.width()).floor();
        if k >= 0.0 && (k as usize) < bins.bins {
            counts[k as usize] += 1;
        }
    }
    let beads = selected.iter().filter(|&&s| s).count();
    let pair_density = 0.5 * beads as f64 * beads.saturating_sub(1) as f64 / packing.cell.volume();
    let shell = |k: usize| {
        let r0 = bins.r_min + k as f64 * bins.width();
        let r1 = r0 + bins.width();
        4.0 / 3.0 * std::f64::consts::PI * (r1.powi(3) - r0.powi(3))
    };
    let g = counts
        .iter()
        .enumerate()
        .map(|(k, &c)| {
            let ideal = pair_density * shell(k);
            if ideal > 0.0 {
                c as f64 / ideal
            } else {
                0.0
            }
        })
        .collect();
    let r = (0..bins.bins)
        .map(|k| bins.r_min + (k as f64 + 0.5) * bins.width())
        .collect();
    Ok(PairCorrelation { r, g, beads })
}

/// Gap-dependent coordination number z(h) (Sec. III F 2, IV E 2): twice the
/// number of pairs of selected beads with gap `|r_ij| − a ≤ h`, per selected
/// bead, for each `h` of `gaps` (in a; negative gaps count overlaps only).
/// All beads: z^I(h); backbone only: z^III(h).
pub fn gap_coordination(
    packing: &Packing,
    gaps: &[f64],
    selected: Option<&[bool]>,
) -> Result<Vec<f64>, StructureError> {
    for &h in gaps {
        ParamError::positive("1 + h", 1.0 + h)?;
    }
    let selected = selection(packing.n(), selected)?;
    let h_max = gaps.iter().copied().fold(0.0, f64::max);
    let pairs = pairs_within(packing, 1.0 + h_max, &selected)?;
    let mut pair_gaps: Vec<f64> = pairs.iter().map(|p| p.branch.length() - 1.0).collect();
    pair_gaps.sort_by(f64::total_cmp);
    let beads = selected.iter().filter(|&&s| s).count().max(1) as f64;
    Ok(gaps
        .iter()
        .map(|&h| 2.0 * pair_gaps.partition_point(|&g| g <= h) as f64 / beads)
        .collect())
}
