//! The Verlet half list: builds, the rebuild criterion in a deforming box,
//! and the two largest displacements it rests on.

use glam::DVec3;
use isopack_core::Cell;
use isopack_simd::Simd;
use serde::{Deserialize, Serialize};

use rayon::prelude::*;

use crate::bins::{Bins, SearchScratch, MAX_LENGTH_IN_RANGES};
use crate::counting::sort_into_rows;
use crate::{NeighborError, NeighborPair};

/// Relative floating-point allowance of the validity criterion, times
/// (cutoff + skin + largest box length): covers the rounding of positions of
/// order L and of the distances the build compared.
const ROUNDING_ALLOWANCE: f64 = 1e-12;

/// What rebuilds a list as it was ([`VerletList::origin`]): the positions
/// (fractional, as passed to the build) and box lengths of its last build,
/// and the number of builds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ListOrigin {
    /// Fractional positions at the last build.
    pub reference: Vec<DVec3>,
    /// Box lengths at the last build, in bead diameters.
    pub lengths: DVec3,
    /// Builds since the list was created.
    pub builds: u64,
}

/// A Verlet half list with skin δ in a periodic rectangular box whose lengths
/// may change between builds.
///
/// [`build`](Self::build) lists every pair whose centre distance is below
/// `cutoff + skin`, once, with `i < j`, in CSR rows by `i` (see
/// [`row_offsets`](Self::row_offsets); within a row in search order, the
/// same for the same positions and box), and with the periodic image of
/// each pair so the force loop needs no re-wrapping.
///
/// # Rebuild criterion (deforming box)
///
/// Let `s⁰, L⁰` be the positions and lengths at the last build and `s, L` the
/// current ones, `u_i = s_i − s⁰_i` (no re-wrapping in between) and
/// `d_i = |L·u_i|`. For any pair and any integer image `n`, with
/// `Δs = s_j − s_i`, the current and build-time separations
/// `r = L·(Δs + n)` and `r⁰ = L⁰·(Δs⁰ + n)` satisfy exactly
///
/// `r = Λ·r⁰ + L·u_j − L·u_i`, with `Λ = diag(L_α / L⁰_α)`,
///
/// hence `|r| ≥ λ_min·|r⁰| − d_i − d_j`, `λ_min = min_α L_α / L⁰_α`.
/// Every pair-and-image that is *not* listed had `|r⁰| ≥ cutoff + skin`:
/// either the pair is absent, so even its nearest image was that far, or it
/// is another image of a listed pair, at least `L⁰_α / 2 > cutoff + skin`
/// away since the build requires `L⁰_α > 2·(cutoff + skin)`. So no unlisted
/// pair-and-image can be closer than `cutoff` while
///
/// `d₁ + d₂ ≤ λ_min·(cutoff + skin) − cutoff`,
///
/// `d₁ ≥ d₂` being the two largest displacements (two distinct beads). At
/// fixed box this is the classic `max d ≤ skin/2`; a compression by a factor
/// `λ_min < 1` uses up `(1 − λ_min)·(cutoff + skin)` of the skin; an
/// expansion is credited. A rounding allowance of
/// 1e-12·(cutoff + skin + max L) is subtracted from the right-hand side.
/// This also shows that the listed image is the only one within `cutoff`.
#[derive(Debug, Clone)]
pub struct VerletList {
    cutoff: f64,
    skin: f64,
    pairs: Vec<NeighborPair>,
    row_offsets: Vec<u32>,
    /// Positions and lengths at the last successful build.
    reference: Vec<DVec3>,
    reference_lengths: DVec3,
    built: bool,
    builds: u64,
    bins: Bins,
    /// Search buffers and found pairs of each slab of z-layers.
    slabs: Vec<SearchScratch>,
    parallel: bool,
    /// Scratch of the sort: the pairs of all slabs in one run (when there
    /// are several) and the pair indices in row order.
    joined: Vec<NeighborPair>,
    by_row: Vec<u32>,
    /// The instruction level of the search and of the validity check.
    simd: Simd,
}

impl VerletList {
    /// An empty list (never valid until built). `cutoff`: interaction range
    /// in bead diameters (1 for touching beads of diameter a = 1); `skin` δ:
    /// extra range, in bead diameters. Both must be finite and > 0. The
    /// kernels run at the level `ISOPACK_SIMD` forces, or the best the CPU
    /// has ([`Simd::from_env`]; an unknown or unsupported level is an
    /// error).
    pub fn new(cutoff: f64, skin: f64) -> Result<Self, NeighborError> {
        for (field, value) in [("cutoff", cutoff), ("skin", skin)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(NeighborError::InvalidParameter { field, value });
            }
        }
        Ok(VerletList {
            cutoff,
            skin,
            pairs: Vec::new(),
            row_offsets: vec![0],
            reference: Vec::new(),
            reference_lengths: DVec3::ONE,
            built: false,
            builds: 0,
            bins: Bins::default(),
            slabs: Vec::new(),
            parallel: false,
            joined: Vec::new(),
            by_row: Vec::new(),
            simd: Simd::from_env()?,
        })
    }

    /// Full rebuild from fractional positions `s` (normally wrapped into
    /// `[0,1)³`; coordinates within [-32, 32] are accepted and their images
    /// accounted for). Errors if any box length is not within
    /// (2, 2²⁰]·(cutoff + skin), a coordinate is not finite or out of
    /// range, or there are more beads than the indices address. After an error the list is invalid until rebuilt.
    /// The serial search does not allocate once its buffers have grown to
    /// the system size.
    pub fn build(&mut self, cell: &Cell, s: &[DVec3]) -> Result<(), NeighborError> {
        self.built = false;
        if u32::try_from(s.len()).is_err() {
            return Err(NeighborError::TooManyBeads { count: s.len() });
        }
        let range = self.range();
        let lengths = cell.lengths();
        let (minimum, maximum) = (2.0 * range, MAX_LENGTH_IN_RANGES * range);
        for (axis, length) in lengths.to_array().into_iter().enumerate() {
            let axis = axis + 1;
            if length <= minimum {
                return Err(NeighborError::BoxTooSmall {
                    axis,
                    length,
                    minimum,
                });
            }
            if length > maximum {
                return Err(NeighborError::BoxTooLarge {
                    axis,
                    length,
                    maximum,
                });
            }
        }
        self.bins.bin(lengths, range, s)?;
        self.search(s, lengths, range);
        let found: usize = self.slabs.iter().map(|slab| slab.pairs.len()).sum();
        if u32::try_from(found).is_err() {
            return Err(NeighborError::TooManyPairs { count: found });
        }
        self.sort_into_rows(s.len());
        self.reference.clear();
        self.reference.extend_from_slice(s);
        self.reference_lengths = lengths;
        self.built = true;
        self.builds += 1;
        Ok(())
    }

    /// The pair search, over slabs of z-layers on the rayon pool when
    /// [`set_parallel`](Self::set_parallel) asked for it. Each slab keeps
    /// its own buffers across builds.
    fn search(&mut self, s: &[DVec3], lengths: DVec3, range: f64) {
        let layers = self.bins.z_layers();
        let slabs = if self.parallel {
            (2 * rayon::current_num_threads()).min(layers)
        } else {
            1
        };
        if self.slabs.len() != slabs {
            self.slabs.resize_with(slabs, SearchScratch::default);
        }
        let (bins, simd) = (&self.bins, self.simd);
        let slab_layers = |k: usize| k * layers / slabs..(k + 1) * layers / slabs;
        if slabs == 1 {
            bins.search(simd, 0..layers, s, lengths, range, &mut self.slabs[0]);
        } else {
            self.slabs
                .par_iter_mut()
                .enumerate()
                .for_each(|(k, slab)| bins.search(simd, slab_layers(k), s, lengths, range, slab));
        }
    }

    /// The pairs of all slabs sorted into CSR rows (see
    /// [`counting`](crate::counting)).
    fn sort_into_rows(&mut self, n: usize) {
        let found: &[NeighborPair] = match self.slabs.as_slice() {
            [slab] => &slab.pairs,
            slabs => {
                self.joined.clear();
                for slab in slabs {
                    self.joined.extend_from_slice(&slab.pairs);
                }
                &self.joined
            }
        };
        sort_into_rows(
            found,
            n,
            &mut self.row_offsets,
            &mut self.by_row,
            &mut self.pairs,
        );
    }

    /// Runs the pair search of later builds, and the validity check, in
    /// parallel on the current rayon pool (`true`) or on the calling thread
    /// (`false`, the default). The list and the validity answers are the
    /// same either way, bit for bit.
    pub fn set_parallel(&mut self, parallel: bool) {
        self.parallel = parallel;
    }

    /// Runs the kernels at the level `simd` from now on (every level gives
    /// the same list, bit for bit, and the same validity answers).
    pub fn set_simd(&mut self, simd: Simd) {
        self.simd = simd;
    }

    /// The instruction level of the kernels.
    pub fn simd(&self) -> Simd {
        self.simd
    }

    /// True while no pair closer than `cutoff` can be missing from the list
    /// (the criterion in the type's doc). O(n), no allocation. `s` are the
    /// current positions, moved from those of the last build without
    /// re-wrapping; false if never built, if the bead count changed, or if
    /// any displacement is not finite.
    pub fn is_valid(&self, cell: &Cell, s: &[DVec3]) -> bool {
        self.displacement_margin(cell, s) >= 0.0
    }

    /// How much the sum of the two largest displacements since the last
    /// build may still grow (bead diameters) before the list must be
    /// rebuilt; negative (possibly −∞) when it is invalid now. Same cost as
    /// [`is_valid`](Self::is_valid).
    pub fn displacement_margin(&self, cell: &Cell, s: &[DVec3]) -> f64 {
        if !self.built || s.len() != self.reference.len() {
            return f64::NEG_INFINITY;
        }
        let lengths = cell.lengths();
        let (largest, second) = if self.parallel {
            two_largest_in_parallel(self.simd, lengths, s, &self.reference)
        } else {
            two_largest_displacements(self.simd, lengths, s, &self.reference)
        };
        let stretch = (lengths / self.reference_lengths).min_element();
        let allowance = ROUNDING_ALLOWANCE * (self.range() + lengths.max_element());
        let margin = stretch * self.range() - self.cutoff - allowance - (largest + second);
        if margin.is_nan() {
            f64::NEG_INFINITY
        } else {
            margin
        }
    }

    /// Rebuilds if the list is not valid for `s`; returns whether it did.
    pub fn ensure_valid(&mut self, cell: &Cell, s: &[DVec3]) -> Result<bool, NeighborError> {
        if self.is_valid(cell, s) {
            return Ok(false);
        }
        self.build(cell, s)?;
        Ok(true)
    }

    /// All pairs closer than `cutoff + skin` at the last build, each once,
    /// `i < j`, in rows of increasing `i` (within a row in search order,
    /// not by `j`). Empty before the first build.
    pub fn pairs(&self) -> &[NeighborPair] {
        &self.pairs
    }

    /// CSR row starts: bead `i`'s pairs are
    /// `pairs()[row_offsets()[i]..row_offsets()[i + 1]]` (n + 1 entries).
    pub fn row_offsets(&self) -> &[u32] {
        &self.row_offsets
    }

    /// The pairs of bead `i` with partners `j > i`. Empty if `i` is out of
    /// range.
    pub fn row(&self, i: usize) -> &[NeighborPair] {
        match self.row_offsets.get(i..i + 2) {
            Some(&[start, end]) => &self.pairs[start as usize..end as usize],
            _ => &[],
        }
    }

    /// Interaction range (bead diameters).
    pub fn cutoff(&self) -> f64 {
        self.cutoff
    }

    /// Skin δ (bead diameters).
    pub fn skin(&self) -> f64 {
        self.skin
    }

    /// The positions and box lengths of the last build and the build
    /// count: with [`rebuild_from`](Self::rebuild_from), what a checkpoint
    /// keeps of the list. `None` before the first build.
    pub fn origin(&self) -> Option<ListOrigin> {
        self.built.then(|| ListOrigin {
            reference: self.reference.clone(),
            lengths: self.reference_lengths,
            builds: self.builds,
        })
    }

    /// Rebuilds the list exactly as it was when `origin` was taken: the
    /// build is a function of positions and box (rows in search order), so
    /// the same pairs come back in the same order, and the build count is
    /// restored. Errors as [`build`](Self::build) does.
    pub fn rebuild_from(&mut self, origin: &ListOrigin) -> Result<(), NeighborError> {
        let cell = Cell::new(origin.lengths).map_err(|_| NeighborError::InvalidParameter {
            field: "origin lengths",
            value: origin.lengths.min_element(),
        })?;
        self.build(&cell, &origin.reference)?;
        self.builds = origin.builds;
        Ok(())
    }

    /// Number of successful builds since creation (for rebuild statistics).
    pub fn build_count(&self) -> u64 {
        self.builds
    }

    fn range(&self) -> f64 {
        self.cutoff + self.skin
    }
}

/// The two largest `|L·(s_i − s⁰_i)|` (real units), largest first; NaN if any
/// displacement is NaN. At the AVX-512 level the same code compiled for it;
/// the same result either way.
fn two_largest_displacements(
    simd: Simd,
    lengths: DVec3,
    s: &[DVec3],
    reference: &[DVec3],
) -> (f64, f64) {
    #[cfg(target_arch = "x86_64")]
    if let Some(token) = simd.avx512() {
        // SAFETY: an `Avx512` token exists only where run-time detection
        // found AVX-512F.
        #[allow(unsafe_code, reason = "calling the AVX-512 build")]
        return unsafe { two_largest_avx512(token, lengths, s, reference) };
    }
    two_largest(lengths, s, reference)
}

/// [`two_largest_displacements`] over one run of beads per thread of the
/// current rayon pool, merged: the same two values (a maximum does not
/// depend on the order it is taken in).
fn two_largest_in_parallel(
    simd: Simd,
    lengths: DVec3,
    s: &[DVec3],
    reference: &[DVec3],
) -> (f64, f64) {
    let n = s.len().min(reference.len());
    let len = n
        .div_ceil(rayon::current_num_threads())
        .next_multiple_of(GROUP)
        .max(GROUP);
    (s[..n].par_chunks(len))
        .zip(reference[..n].par_chunks(len))
        .map(|(s, reference)| two_largest_displacements(simd, lengths, s, reference))
        .reduce(|| (0.0, 0.0), merge_top_two)
}

/// The two largest of two pairs (largest first in each), NaN if either
/// holds a NaN.
fn merge_top_two(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    if a.0.is_nan() || b.0.is_nan() {
        return (f64::NAN, f64::NAN);
    }
    (a.0.max(b.0), a.0.min(b.0).max(a.1.max(b.1)))
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn two_largest_avx512(
    _: isopack_simd::Avx512,
    lengths: DVec3,
    s: &[DVec3],
    reference: &[DVec3],
) -> (f64, f64) {
    two_largest(lengths, s, reference)
}

/// Beads per group of [`two_largest`]: one lane each.
const GROUP: usize = 8;

/// [`two_largest_displacements`], branch-free: each lane keeps the two
/// largest squared displacements of its beads (`second ← max(second,
/// min(first, d²))`, `first ← max(first, d²)`), and the lanes are merged at
/// the end; a NaN is flagged on the side (`max` and `min` would drop it).
#[inline(always)]
fn two_largest(lengths: DVec3, s: &[DVec3], reference: &[DVec3]) -> (f64, f64) {
    let mut lanes = TopTwo::default();
    let n = s.len().min(reference.len());
    let full = n - n % GROUP;
    let (now, then): (&[f64], &[f64]) = (
        bytemuck::cast_slice(&s[..full]),
        bytemuck::cast_slice(&reference[..full]),
    );
    for (now, then) in now
        .chunks_exact(3 * GROUP)
        .zip(then.chunks_exact(3 * GROUP))
    {
        lanes.add_group(lengths, now, then);
    }
    lanes.add(lengths, &s[full..n], &reference[full..n]);
    if lanes.nan {
        return (f64::NAN, f64::NAN);
    }
    let (mut largest, mut next) = (0.0f64, 0.0f64);
    for d2 in lanes.first.into_iter().chain(lanes.second) {
        next = next.max(largest.min(d2));
        largest = largest.max(d2);
    }
    (largest.sqrt(), next.sqrt())
}

/// Per lane, the two largest squared displacements seen, and whether one
/// was NaN.
#[derive(Default)]
struct TopTwo {
    first: [f64; GROUP],
    second: [f64; GROUP],
    nan: bool,
}

impl TopTwo {
    /// A full group of beads, as flat coordinates (x, y, z of each bead):
    /// component-wise differences and squares over the whole group, then
    /// per bead `(x² + y²) + z²`, as [`add`](Self::add) sums it. (Reading
    /// the group flat keeps the vector layout in the source: built bead by
    /// bead, the compiler's choice of registers changed from build to
    /// build, by up to 2.4× in time.)
    #[inline(always)]
    fn add_group(&mut self, lengths: DVec3, now: &[f64], then: &[f64]) {
        let (Some(now), Some(then)) = (
            now.first_chunk::<{ 3 * GROUP }>(),
            then.first_chunk::<{ 3 * GROUP }>(),
        ) else {
            unreachable!("chunks of 3 × GROUP coordinates");
        };
        let l = lengths.to_array();
        let mut square = [0.0; 3 * GROUP];
        for (k, square) in square.iter_mut().enumerate() {
            let d = l[k % 3] * (now[k] - then[k]);
            *square = d * d;
        }
        let d2: [f64; GROUP] =
            std::array::from_fn(|b| square[3 * b] + square[3 * b + 1] + square[3 * b + 2]);
        self.update(d2);
    }

    /// Bead l of the last, shorter group goes to lane l.
    #[inline(always)]
    fn add(&mut self, lengths: DVec3, now: &[DVec3], then: &[DVec3]) {
        let mut d2 = [0.0; GROUP];
        for (d2, (now, then)) in d2.iter_mut().zip(now.iter().zip(then)) {
            *d2 = (lengths * (*now - *then)).length_squared();
        }
        self.update(d2);
    }

    /// Lane l takes the squared displacement `d2[l]` (zero adds nothing).
    #[inline(always)]
    fn update(&mut self, d2: [f64; GROUP]) {
        for (l, d2) in d2.into_iter().enumerate() {
            self.nan |= d2.is_nan();
            self.second[l] = self.second[l].max(self.first[l].min(d2));
            self.first[l] = self.first[l].max(d2);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn levels() -> Vec<Simd> {
        Simd::each_available()
    }

    /// Against a sort, for lengths around a multiple of the group (the
    /// remainder path), with ties; every level this CPU has agrees, on one
    /// thread and on a pool of three (runs of beads merged); a NaN makes
    /// each NaN.
    #[test]
    fn two_largest_displacements_match_a_sort() {
        let lengths = DVec3::new(3.0, 4.0, 5.0);
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(3)
            .build()
            .expect("pool");
        for n in [1, 2, 7, 8, 9, 23, 64, 100] {
            let reference: Vec<DVec3> = (0..n).map(|b| DVec3::splat(b as f64 * 0.01)).collect();
            let s: Vec<DVec3> = (reference.iter().enumerate())
                .map(|(b, r)| *r + DVec3::new(((b * 7) % 5) as f64, 0.5, -((b % 3) as f64)) * 1e-3)
                .collect();
            let mut d: Vec<f64> = (s.iter().zip(&reference))
                .map(|(now, then)| (lengths * (*now - *then)).length())
                .collect();
            d.sort_by(|a, b| b.total_cmp(a));
            let expected = (d[0], d.get(1).copied().unwrap_or(0.0));
            assert_eq!(two_largest(lengths, &s, &reference), expected, "n = {n}");
            for simd in levels() {
                let found = two_largest_displacements(simd, lengths, &s, &reference);
                assert_eq!(found, expected, "{simd}");
                let parallel =
                    pool.install(|| two_largest_in_parallel(simd, lengths, &s, &reference));
                assert_eq!(parallel, expected, "{simd}, parallel, n = {n}");
            }
        }
        let mut s = vec![DVec3::ZERO; 41];
        s[39].y = f64::NAN;
        for simd in levels() {
            let (a, b) = two_largest_displacements(simd, lengths, &s, &[DVec3::ZERO; 41]);
            assert!(a.is_nan() && b.is_nan());
            let (a, b) =
                pool.install(|| two_largest_in_parallel(simd, lengths, &s, &[DVec3::ZERO; 41]));
            assert!(a.is_nan() && b.is_nan(), "parallel");
        }
    }
}
