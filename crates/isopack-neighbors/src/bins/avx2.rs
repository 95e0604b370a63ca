//! The group test of the search compiled for AVX2 and FMA, written with
//! intrinsics: each chunk of a group is one 8-lane register, loaded once
//! for all home beads of a cell; the squared distance is two fused
//! multiply-adds, the kept lanes are found by `vmovmskps` and packed by
//! `vpermd` through the lane table of [`lanes`](super::lanes). It keeps
//! the same lanes as the portable [`Probe::close_lanes`](super::lanes::Probe)
//! up to the last bit of a squared distance (the fused rounding), which
//! the thresholds cover: after the conversion's f64 re-test the pairs are
//! the same, in the same order.

use std::arch::x86_64::{
    __m256, __m256i, _mm256_add_epi32, _mm256_and_ps, _mm256_castps_si256, _mm256_castsi256_ps,
    _mm256_cmp_ps, _mm256_cmpgt_epi32, _mm256_fmadd_ps, _mm256_loadu_ps, _mm256_loadu_si256,
    _mm256_movemask_ps, _mm256_mul_ps, _mm256_or_si256, _mm256_permutevar8x32_epi32,
    _mm256_set1_epi32, _mm256_set1_ps, _mm256_setr_epi32, _mm256_sub_ps, _CMP_LT_OQ, _CMP_NLT_UQ,
};
use std::ops::Range;

use isopack_simd::Avx2;

use super::lanes::{Chunk, HitWriter, Probe, CHUNK, KEPT_LANES, UNSURE};

/// One chunk in registers: coordinates, sorted indices and the lanes that
/// hold an entry.
struct Lanes {
    p: [__m256; 3],
    index: __m256i,
    valid: i32,
}

/// Appends the partners in the chunks `low` and `high` of each home entry
/// of `homes` to `hits`, as [`avx512::test_group`](super::avx512) does:
/// the lanes after the home entry closer than the `keep` threshold,
/// flagged [`UNSURE`] at or beyond `sure`, the low chunk's first.
/// Calling it needs the [`Avx2`] token (the probe's).
#[target_feature(enable = "avx2,fma,popcnt")]
#[inline]
#[allow(
    unsafe_code,
    reason = "unaligned loads of the chunks and of the lane table"
)]
pub(super) fn test_group(
    _: Avx2,
    probe: &Probe<Avx2>,
    chunks: [Chunk; 2],
    homes: Range<u32>,
    hits: &mut HitWriter,
) {
    let [x, y, z] = probe.columns;
    // The columns (of one common length) hold a chunk of padding past the
    // last entry, where a chunk starts at most: this one check covers the
    // loads of the group.
    assert!(chunks[0].start.max(chunks[1].start) as usize + CHUNK <= x.len());
    let lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    let chunk = |c: Chunk| {
        // SAFETY: the chunk lies within the columns, asserted above.
        let load =
            |column: &[f32]| unsafe { _mm256_loadu_ps(column.as_ptr().add(c.start as usize)) };
        Lanes {
            p: [load(x), load(y), load(z)],
            index: _mm256_add_epi32(_mm256_set1_epi32(c.start as i32), lane),
            valid: (1 << c.len.min(CHUNK as u32)) - 1,
        }
    };
    let group = [chunk(chunks[0]), chunk(chunks[1])];
    let keep = _mm256_set1_ps(probe.limits.keep);
    let sure = _mm256_set1_ps(probe.limits.sure);
    let unsure_bit = _mm256_castsi256_ps(_mm256_set1_epi32(UNSURE as i32));
    for home in homes {
        let h = home as usize;
        let p = [x[h], y[h], z[h]].map(|c| _mm256_set1_ps(c));
        // Sorted indices stay below 2³¹: a signed comparison is exact.
        let index = _mm256_set1_epi32(home as i32);
        for chunk in &group {
            let d = |a: usize| _mm256_sub_ps(chunk.p[a], p[a]);
            let (dx, dy, dz) = (d(0), d(1), d(2));
            let d2 = _mm256_fmadd_ps(dz, dz, _mm256_fmadd_ps(dy, dy, _mm256_mul_ps(dx, dx)));
            let after = _mm256_castsi256_ps(_mm256_cmpgt_epi32(chunk.index, index));
            let close = _mm256_and_ps(_mm256_cmp_ps::<_CMP_LT_OQ>(d2, keep), after);
            let kept = _mm256_movemask_ps(close) & chunk.valid;
            let far = _mm256_and_ps(_mm256_cmp_ps::<_CMP_NLT_UQ>(d2, sure), unsure_bit);
            let tagged = _mm256_or_si256(chunk.index, _mm256_castps_si256(far));
            // SAFETY: a row of the table is eight `u32`.
            let order = unsafe { _mm256_loadu_si256(KEPT_LANES[kept as usize].as_ptr().cast()) };
            let packed = _mm256_permutevar8x32_epi32(tagged, order);
            hits.push_permuted(packed, kept.count_ones(), index);
        }
    }
}
