//! The strip scan of the search compiled for AVX-512, written with
//! intrinsics: the same operations in the same order as the portable lane
//! loops of [`lanes`](super::lanes), so the same bits and the same hits in
//! the same order. LLVM's build of the portable loops spends about half of
//! its instructions on lane limits, table look-ups and reloads of spilled
//! values; here the lane limit is one `bzhi`, the compaction one
//! `vpcompressd`, the count one `popcnt`, and each home bead's coordinates
//! and tag stay in registers across the groups of a strip.

use std::arch::x86_64::{
    __m512d, __m512i, _bzhi_u32, _mm512_add_epi32, _mm512_add_pd, _mm512_loadu_pd,
    _mm512_mask_cmp_pd_mask, _mm512_mul_pd, _mm512_set1_epi32, _mm512_set1_epi64, _mm512_set1_pd,
    _mm512_setr_epi32, _mm512_setzero_pd, _mm512_sub_pd, _CMP_LT_OQ,
};

use super::lanes::{HitWriter, Home, Probe, Tag, LANES};
use super::packed;
use super::search::Strip;

/// A home bead's position and tag, broadcast to all lanes.
struct HomeLanes {
    p: [__m512d; 3],
    tag: __m512i,
    /// Its sorted index: in the forward strip, lanes up to it are not
    /// partners.
    index: u32,
}

/// Appends the partners of each of `homes` in `strip` to `hits`, as the
/// portable [`Bins::scan`](super::Bins) does (`FORWARD`: only partners
/// after the home bead; `SHIFTED`: the strip is seen through a non-zero
/// shift). `AVX512` is the probe's marker, true here.
///
/// # Safety
///
/// The CPU must support AVX-512F, BMI2 and POPCNT.
#[target_feature(enable = "avx512f,bmi2,popcnt")]
#[inline]
#[allow(unsafe_code)]
pub(super) unsafe fn scan<
    const FORWARD: bool,
    const SHIFTED: bool,
    const K: usize,
    const AVX512: bool,
>(
    probe: &Probe<AVX512>,
    homes: &[Home; K],
    strip: &Strip,
    hits: &mut HitWriter,
) {
    let [x, y, z, shift_x] = probe.columns;
    // A group starts at most at max(start, end − 1) ≤ the number of sorted
    // entries, and the columns (of one common length) hold a group of
    // padding past them: this one check covers every load below.
    assert!(strip.start.max(strip.end) as usize + LANES <= x.len());
    let lengths = probe.lengths.map(|l| _mm512_set1_pd(l));
    let range2 = _mm512_set1_pd(probe.range2);
    let shift_yz = strip.shift_yz.map(|w| _mm512_set1_pd(w));
    let homes: [HomeLanes; K] = std::array::from_fn(|h| {
        let home = &homes[h];
        let tag = Tag::new(home.bead, packed::from_home(strip.cells, home.offset));
        HomeLanes {
            p: home.p.map(|c| _mm512_set1_pd(c)),
            tag: _mm512_set1_epi64(tag.bits() as i64),
            index: home.index,
        }
    });
    let lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 0, 0, 0, 0, 0, 0, 0, 0);
    let mut first = strip.start;
    loop {
        // Lanes past the strip's end belong to other cells.
        let limit = _bzhi_u32(0xff, strip.end.saturating_sub(first));
        let at = first as usize;
        // SAFETY: `at + LANES` ≤ the length of every column, asserted above.
        let load = |column: &[f64]| unsafe { _mm512_loadu_pd(column.as_ptr().add(at)) };
        let group = [load(x), load(y), load(z)];
        let ghost_x = if SHIFTED {
            load(shift_x)
        } else {
            _mm512_setzero_pd()
        };
        let shifts = [ghost_x, shift_yz[0], shift_yz[1]];
        let partners = _mm512_add_epi32(_mm512_set1_epi32(first as i32), lane);
        for home in &homes {
            // |L·((p_b − p_a) + shift)|², squared as (x² + y²) + z²: the
            // operations of `Probe::close_lanes`, in its order.
            let axis = |a: usize| {
                let d = _mm512_sub_pd(group[a], home.p[a]);
                let d = if SHIFTED {
                    _mm512_add_pd(d, shifts[a])
                } else {
                    d
                };
                let d = _mm512_mul_pd(lengths[a], d);
                _mm512_mul_pd(d, d)
            };
            let d2 = _mm512_add_pd(_mm512_add_pd(axis(0), axis(1)), axis(2));
            let mut allowed = limit;
            if FORWARD {
                // Lanes up to the home bead's own.
                let skip = (home.index + 1).saturating_sub(first).min(LANES as u32);
                allowed &= 0xff << skip;
            }
            let close = _mm512_mask_cmp_pd_mask::<_CMP_LT_OQ>(allowed as u8, d2, range2);
            hits.push_compressed(partners, close, home.tag);
        }
        first += LANES as u32;
        if first >= strip.end {
            break;
        }
    }
}
