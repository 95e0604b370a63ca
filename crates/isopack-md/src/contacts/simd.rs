//! The loads of the contact loop that go through pair and bead indices, as
//! explicit AVX-512 gathers: the compiler does not vectorise them by itself.
//! The arithmetic is the IEEE operations of the portable code, in the same
//! order, so the results have the same bits.

use std::arch::x86_64::{
    __m128i, __m256i, __m512d, _mm256_add_epi32, _mm256_cvtepi8_epi32, _mm256_loadu_si256,
    _mm256_min_epu32, _mm256_set1_epi32, _mm256_setr_epi32, _mm512_add_pd, _mm512_castsi256_si512,
    _mm512_cmp_pd_mask, _mm512_cvtepi32_pd, _mm512_i32gather_pd, _mm512_mask_compressstoreu_epi32,
    _mm512_mul_pd, _mm512_set1_pd, _mm512_setzero_pd, _mm512_storeu_pd, _mm512_sub_pd,
    _mm_loadl_epi64, _CMP_NGE_UQ,
};

use isopack_simd::Avx512;

use isopack_contact::LANES;

use super::forces::{find_from, Batch, BeadView};
use super::slots::Contacts;

/// Pairs per group: one 512-bit register of f64.
const GROUP: usize = 8;

/// [`Gathers::find`](super::forces) eight candidates at a time, the rest one at a
/// time. The same IEEE operations in the same order as [`find_from`], so
/// the same bits. Calling it needs the [`Avx512`] token.
#[target_feature(enable = "avx512f")]
#[allow(
    unsafe_code,
    reason = "gathers through bead indices and unaligned column loads"
)]
pub(super) fn find_avx512(_: Avx512, view: &BeadView<'_>, contacts: &mut Contacts) -> usize {
    let pairs = &contacts.candidates;
    let groups = pairs.len() / GROUP;
    let lane_offsets = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    let mut new = 0;
    for g in 0..groups {
        let k = g * GROUP;
        // SAFETY: k + GROUP ≤ the length of every candidate column.
        let (i, j, image) = unsafe {
            (
                _mm256_loadu_si256(pairs.i.as_ptr().add(k).cast::<__m256i>()),
                _mm256_loadu_si256(pairs.j.as_ptr().add(k).cast::<__m256i>()),
                pairs.image.each_ref().map(|c| c.as_ptr().add(k)),
            )
        };
        // SAFETY: the images are 8 readable bytes each, as above.
        let r = unsafe { separations(view, i, j, image) };
        let d2 = _mm512_add_pd(
            _mm512_add_pd(_mm512_mul_pd(r[0], r[0]), _mm512_mul_pd(r[1], r[1])),
            _mm512_mul_pd(r[2], r[2]),
        );
        let found = _mm512_cmp_pd_mask::<_CMP_NGE_UQ>(d2, _mm512_set1_pd(1.0));
        let ks = _mm256_add_epi32(_mm256_set1_epi32(k as i32), lane_offsets);
        // SAFETY: `new` ≤ k, and `contacts.new` has room for every
        // candidate.
        unsafe {
            let out = contacts.new.as_mut_ptr().add(new).cast::<i32>();
            _mm512_mask_compressstoreu_epi32(out, u16::from(found), _mm512_castsi256_si512(ks));
        }
        new += found.count_ones() as usize;
    }
    find_from(view, contacts, groups * GROUP, new)
}

/// r_ij = L (s_j − s_i + image) of eight pairs, as [`super::separation`].
///
/// # Safety
/// Each `image` pointer must have 8 readable bytes.
#[inline]
#[target_feature(enable = "avx512f")]
#[allow(unsafe_code, reason = "gathers through bead indices")]
unsafe fn separations(
    view: &BeadView<'_>,
    i: __m256i,
    j: __m256i,
    image: [*const i8; 3],
) -> [__m512d; 3] {
    let s = view.s.as_ptr().cast::<f64>();
    // Every index is clamped to the last bead, so each gather stays inside
    // `view.s` (not empty: the caller has beads).
    let last = _mm256_set1_epi32(view.s.len() as i32 - 1);
    let (oi, oj) = (vector_offsets(i, last), vector_offsets(j, last));
    let mut r = [_mm512_setzero_pd(); 3];
    for (c, r) in r.iter_mut().enumerate() {
        // SAFETY: 3·b + c < 3·len(s) for every clamped bead b; the caller
        // vouches for the images.
        let (si, sj, image) = unsafe {
            (
                _mm512_i32gather_pd::<8>(oi, s.add(c)),
                _mm512_i32gather_pd::<8>(oj, s.add(c)),
                image_lanes(image[c]),
            )
        };
        let l = _mm512_set1_pd(view.lengths[c]);
        *r = _mm512_mul_pd(l, _mm512_add_pd(_mm512_sub_pd(sj, si), image));
    }
    r
}

/// Offsets in f64 of the beads `b` (clamped to `last`) in a `[DVec3]`.
#[inline]
#[target_feature(enable = "avx512f")]
fn vector_offsets(b: __m256i, last: __m256i) -> __m256i {
    let b = _mm256_min_epu32(b, last);
    _mm256_add_epi32(_mm256_add_epi32(b, b), b)
}

/// [`Batch::load`] eight lanes at a time: r_ij of the lanes' pairs, and
/// L (ṡ_i − ṡ_j) and ω_i + ω_j of their beads. Calling it needs the
/// [`Avx512`] token; bead indices out of range are clamped to the last
/// bead.
#[inline]
#[target_feature(enable = "avx512f")]
#[allow(unsafe_code, reason = "gathers through bead indices")]
pub(super) fn gather_avx512<const FRICTION: bool>(
    _: Avx512,
    batch: &mut Batch,
    view: &BeadView<'_>,
) {
    let last = _mm256_set1_epi32(view.s.len() as i32 - 1);
    let (sdot, omega) = (
        view.sdot.as_ptr().cast::<f64>(),
        view.omega.as_ptr().cast::<f64>(),
    );
    for g in (0..LANES).step_by(GROUP) {
        let load = |lanes: &[u32; LANES]| {
            // SAFETY: g + GROUP ≤ LANES.
            unsafe { _mm256_loadu_si256(lanes.as_ptr().add(g).cast::<__m256i>()) }
        };
        let (i, j) = (load(&batch.i), load(&batch.j));
        let image = batch.image.each_ref().map(|c| c[g..].as_ptr());
        // SAFETY: g + GROUP ≤ LANES, so each run of image lanes has 8 bytes.
        let r = unsafe { separations(view, i, j, image) };
        for (c, r) in r.iter().enumerate() {
            // SAFETY: g + GROUP ≤ LANES.
            unsafe { _mm512_storeu_pd(batch.r[c].as_mut_ptr().add(g), *r) };
        }
        let (oi, oj) = (vector_offsets(i, last), vector_offsets(j, last));
        for c in 0..3 {
            // SAFETY: clamped bead offsets 3·b + c are below 3·len(s);
            // g + GROUP ≤ LANES for the stores.
            unsafe {
                let (vi, vj) = (
                    _mm512_i32gather_pd::<8>(oi, sdot.add(c)),
                    _mm512_i32gather_pd::<8>(oj, sdot.add(c)),
                );
                let l = _mm512_set1_pd(view.lengths[c]);
                let velocity = _mm512_mul_pd(l, _mm512_sub_pd(vi, vj));
                _mm512_storeu_pd(batch.bead_velocity[c].as_mut_ptr().add(g), velocity);
                if FRICTION {
                    let (wi, wj) = (
                        _mm512_i32gather_pd::<8>(oi, omega.add(c)),
                        _mm512_i32gather_pd::<8>(oj, omega.add(c)),
                    );
                    _mm512_storeu_pd(batch.spin[c].as_mut_ptr().add(g), _mm512_add_pd(wi, wj));
                }
            }
        }
    }
}

/// Eight images (i8, exact in f64) from `image` on.
///
/// # Safety
/// `image .. image + 8` must be readable.
#[inline]
#[target_feature(enable = "avx512f")]
#[allow(unsafe_code, reason = "an unaligned 8-byte load")]
unsafe fn image_lanes(image: *const i8) -> __m512d {
    // SAFETY: the caller guarantees 8 readable bytes.
    let bytes = unsafe { _mm_loadl_epi64(image.cast::<__m128i>()) };
    _mm512_cvtepi32_pd(_mm256_cvtepi8_epi32(bytes))
}
