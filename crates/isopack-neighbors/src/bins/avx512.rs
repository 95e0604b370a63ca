//! The group test of the search compiled for AVX-512, written with
//! intrinsics: the two chunks of a group are loaded once into 16-lane
//! registers for all home beads of a cell, the squared distance is two
//! fused multiply-adds, the kept lanes are packed by `vpcompressd` and
//! counted by `popcnt`. It keeps the same lanes as the portable
//! [`Probe::close_lanes`](super::lanes::Probe) up to the last bit of a
//! squared distance (the fused rounding), a difference the thresholds
//! cover: after the conversion's f64 re-test the pairs are the same, in
//! the same order.

use std::arch::x86_64::{
    __m512, _bzhi_u32, _mm256_castps_pd, _mm256_loadu_ps, _mm512_add_epi32, _mm512_castpd256_pd512,
    _mm512_castpd_ps, _mm512_cmp_ps_mask, _mm512_fmadd_ps, _mm512_insertf64x4,
    _mm512_mask_blend_epi32, _mm512_mask_cmp_ps_mask, _mm512_mask_cmpgt_epu32_mask,
    _mm512_mask_or_epi32, _mm512_mul_ps, _mm512_set1_epi32, _mm512_set1_ps, _mm512_setr_epi32,
    _mm512_sub_ps, _CMP_LT_OQ, _CMP_NLT_UQ,
};
use std::ops::Range;

use super::lanes::{Chunk, HitWriter, Probe, CHUNK, UNSURE};

/// Appends the partners in the chunks `low` and `high` of each home entry
/// of `homes` to `hits`: the lanes after the home entry (this drops the
/// home cell's entries up to the home bead; every other strip lies after
/// the home cell) closer than the `keep` threshold, flagged [`UNSURE`] at
/// or beyond `sure`. `AVX512` is the probe's marker, true here.
///
/// # Safety
///
/// The CPU must support AVX-512F, BMI2 and POPCNT.
#[target_feature(enable = "avx512f,bmi2,popcnt")]
#[inline]
#[allow(unsafe_code)]
pub(super) unsafe fn test_group<const AVX512: bool>(
    probe: &Probe<AVX512>,
    [low, high]: [Chunk; 2],
    homes: Range<u32>,
    hits: &mut HitWriter,
) {
    let [x, y, z] = probe.columns;
    // The columns (of one common length) hold a chunk of padding past the
    // last entry, where a chunk starts at most: this one check covers the
    // loads of the group.
    assert!(low.start.max(high.start) as usize + CHUNK <= x.len());
    let load = |column: &[f32]| -> __m512 {
        // SAFETY: both chunks lie within the column, asserted above.
        unsafe {
            let low = _mm256_loadu_ps(column.as_ptr().add(low.start as usize));
            let high = _mm256_loadu_ps(column.as_ptr().add(high.start as usize));
            let both = _mm512_insertf64x4::<1>(
                _mm512_castpd256_pd512(_mm256_castps_pd(low)),
                _mm256_castps_pd(high),
            );
            _mm512_castpd_ps(both)
        }
    };
    let group = [load(x), load(y), load(z)];
    let lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 0, 1, 2, 3, 4, 5, 6, 7);
    let starts = _mm512_mask_blend_epi32(
        0xff00,
        _mm512_set1_epi32(low.start as i32),
        _mm512_set1_epi32(high.start as i32),
    );
    let partners = _mm512_add_epi32(starts, lane);
    let valid = (_bzhi_u32(0xff, low.len) | _bzhi_u32(0xff, high.len) << CHUNK) as u16;
    let keep = _mm512_set1_ps(probe.limits.keep);
    let sure = _mm512_set1_ps(probe.limits.sure);
    let unsure_bit = _mm512_set1_epi32(UNSURE as i32);
    for home in homes {
        let h = home as usize;
        let d = |a: usize, column: &[f32]| _mm512_sub_ps(group[a], _mm512_set1_ps(column[h]));
        let (dx, dy, dz) = (d(0, x), d(1, y), d(2, z));
        let d2 = _mm512_fmadd_ps(dz, dz, _mm512_fmadd_ps(dy, dy, _mm512_mul_ps(dx, dx)));
        let index = _mm512_set1_epi32(home as i32);
        let after = _mm512_mask_cmpgt_epu32_mask(valid, partners, index);
        let kept = _mm512_mask_cmp_ps_mask::<_CMP_LT_OQ>(after, d2, keep);
        let unsure = _mm512_cmp_ps_mask::<_CMP_NLT_UQ>(d2, sure) & kept;
        let tagged = _mm512_mask_or_epi32(partners, unsure, partners, unsure_bit);
        // SAFETY: the CPU has AVX-512F and POPCNT (this function's
        // contract).
        unsafe { hits.push_compressed(tagged, kept, index) };
    }
}
