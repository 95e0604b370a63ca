//! The group test of the search and the conversion of hits to pairs,
//! compiled for AVX-512 and written with intrinsics. The group test: the two chunks of a group are loaded once into 16-lane
//! registers for all home beads of a cell, the squared distance is two
//! fused multiply-adds, the kept lanes are packed by `vpcompressd` and
//! counted by `popcnt`. It keeps the same lanes as the portable
//! [`Probe::close_lanes`](super::lanes::Probe) up to the last bit of a
//! squared distance (the fused rounding), a difference the thresholds
//! cover: after the conversion's f64 re-test the pairs are the same, in
//! the same order. The conversion: 16 hits at a time, their entries
//! gathered, the pairs formed lane-wise and interleaved into 12-byte
//! records by permutes; the same pairs as the scalar `pair_of`.

use std::arch::x86_64::{
    __m512, _bzhi_u32, _mm256_castps_pd, _mm256_loadu_ps, _mm512_add_epi32, _mm512_castpd256_pd512,
    _mm512_castpd_ps, _mm512_cmp_ps_mask, _mm512_fmadd_ps, _mm512_insertf64x4,
    _mm512_mask_blend_epi32, _mm512_mask_cmp_ps_mask, _mm512_mask_cmpgt_epu32_mask,
    _mm512_mask_or_epi32, _mm512_mul_ps, _mm512_set1_epi32, _mm512_set1_ps, _mm512_setr_epi32,
    _mm512_sub_ps, _CMP_LT_OQ, _CMP_NLT_UQ,
};
use std::arch::x86_64::{
    __m512i, _mm512_and_si512, _mm512_castsi512_si256, _mm512_cmpgt_epu32_mask,
    _mm512_extracti64x4_epi64, _mm512_i32gather_epi64, _mm512_loadu_si512, _mm512_max_epu32,
    _mm512_min_epu32, _mm512_permutex2var_epi32, _mm512_storeu_si512, _mm512_sub_epi32,
    _mm512_test_epi32_mask, _mm512_xor_si512,
};
use std::ops::Range;

use isopack_simd::Avx512;

use super::lanes::{Chunk, HitWriter, Probe, CHUNK, UNSURE};
use super::Entry;
use crate::NeighborPair;

/// Appends the partners in the chunks `low` and `high` of each home entry
/// of `homes` to `hits`: the lanes after the home entry (this drops the
/// home cell's entries up to the home bead; every other strip lies after
/// the home cell) closer than the `keep` threshold, flagged [`UNSURE`] at
/// or beyond `sure`. Calling it needs the [`Avx512`] token (the probe's).
#[target_feature(enable = "avx512f,bmi2,popcnt")]
#[inline]
#[allow(unsafe_code, reason = "unaligned loads of the two chunks")]
pub(super) fn test_group(
    _: Avx512,
    probe: &Probe<Avx512>,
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
        hits.push_compressed(tagged, kept, index);
    }
}

/// Hits converted per step.
const BLOCK: usize = 16;

/// `permutex2var` indices: the even (bead) and odd (offset) 32-bit halves
/// of two registers of eight entries each.
const BEADS: [i32; 16] = [0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30];
const OFFSETS: [i32; 16] = [1, 3, 5, 7, 9, 11, 13, 15, 17, 19, 21, 23, 25, 27, 29, 31];

/// `permutex2var` indices interleaving 16 pairs into three registers of
/// words `(i, j, image)`: word `w` of register `r` is field `(16r + w) % 3`
/// of pair `(16r + w) / 3`. `INTERLEAVE[r][0]` takes `i` (index q) or `j`
/// (16 + q), `INTERLEAVE[r][1]` then puts the image (16 + q) in the third
/// words and keeps the rest (w).
const INTERLEAVE: [[[i32; 16]; 2]; 3] = interleave();

const fn interleave() -> [[[i32; 16]; 2]; 3] {
    let mut table = [[[0; 16]; 2]; 3];
    let mut r = 0;
    while r < 3 {
        let mut w = 0;
        while w < 16 {
            let (q, field) = (((16 * r + w) / 3) as i32, (16 * r + w) % 3);
            table[r][0][w] = match field {
                0 => q,
                _ => 16 + q,
            };
            table[r][1][w] = if field == 2 { 16 + q } else { w as i32 };
            w += 1;
        }
        r += 1;
    }
    table
}

/// Appends to `pairs` the pairs of the first `16·⌊n/16⌋` hits
/// (`partner[k]`, `home[k]`, sorted indices into `entries`), as
/// [`pair_of`](super::search) forms them, and to `unsure` the indices of
/// those flagged [`UNSURE`]; returns how many hits it converted. `pairs`
/// must have room for them (the caller reserved `n`). Calling it needs the
/// [`Avx512`] token.
#[target_feature(enable = "avx512f")]
#[allow(
    unsafe_code,
    reason = "gathers of entries, unaligned loads and stores into reserved capacity"
)]
pub(super) fn convert(
    _: Avx512,
    entries: &[Entry],
    partner: &[u32],
    home: &[u32],
    pairs: &mut Vec<NeighborPair>,
    unsure: &mut Vec<u32>,
) -> usize {
    let blocks = partner.len().min(home.len()) / BLOCK;
    if blocks == 0 || entries.is_empty() {
        return 0;
    }
    let spare = pairs.spare_capacity_mut();
    assert!(spare.len() >= blocks * BLOCK);
    let out = spare.as_mut_ptr().cast::<u32>();
    let table = entries.as_ptr().cast::<i64>();
    // SAFETY: a table row is sixteen `i32` (64 bytes), loaded unaligned.
    let load = |v: &[i32; 16]| unsafe { _mm512_loadu_si512(v.as_ptr().cast()) };
    let (beads, offsets) = (load(&BEADS), load(&OFFSETS));
    let interleave = INTERLEAVE.map(|r| r.map(|v| load(&v)));
    let index = _mm512_set1_epi32(!UNSURE as i32);
    let last = _mm512_set1_epi32(entries.len() as i32 - 1);
    let (bias, ones) = (
        _mm512_set1_epi32(0x8080_8080_u32 as i32),
        _mm512_set1_epi32(0x0101_0101),
    );
    let entry_of = |k: __m512i| {
        // Clamped, so every gather stays within `entries` whatever the
        // hits hold.
        let k = _mm512_min_epu32(k, last);
        // SAFETY: lanes index `entries` (clamped above), 8-byte records
        // (`Entry` is `repr(C)`, two `u32`).
        let (low, high) = unsafe {
            (
                _mm512_i32gather_epi64::<8>(_mm512_castsi512_si256(k), table),
                _mm512_i32gather_epi64::<8>(_mm512_extracti64x4_epi64::<1>(k), table),
            )
        };
        (
            _mm512_permutex2var_epi32(low, beads, high),
            _mm512_permutex2var_epi32(low, offsets, high),
        )
    };
    for block in 0..blocks {
        let at = block * BLOCK;
        // SAFETY: `at + 16 ≤ blocks · 16 ≤` the length of both columns.
        let (p, h) = unsafe {
            (
                _mm512_loadu_si512(partner.as_ptr().add(at).cast()),
                _mm512_loadu_si512(home.as_ptr().add(at).cast()),
            )
        };
        let flagged = _mm512_test_epi32_mask(p, _mm512_set1_epi32(UNSURE as i32));
        if flagged != 0 {
            // Rare: a hit at the range within the f32 error.
            (0..BLOCK as u32)
                .filter(|lane| flagged >> lane & 1 == 1)
                .for_each(|lane| unsure.push(at as u32 + lane));
        }
        let (bead_a, from) = entry_of(h);
        let (bead_b, to) = entry_of(_mm512_and_si512(p, index));
        let (i, j) = (
            _mm512_min_epu32(bead_a, bead_b),
            _mm512_max_epu32(bead_a, bead_b),
        );
        // `packed::image`, lane-wise.
        let v = _mm512_sub_epi32(_mm512_add_epi32(from, bias), to);
        let negated = _mm512_add_epi32(_mm512_xor_si512(v, _mm512_set1_epi32(-1)), ones);
        let flip = _mm512_cmpgt_epu32_mask(bead_a, bead_b);
        let image = _mm512_xor_si512(_mm512_mask_blend_epi32(flip, v, negated), bias);
        for (r, [ij, with_image]) in interleave.iter().enumerate() {
            let words =
                _mm512_permutex2var_epi32(_mm512_permutex2var_epi32(i, *ij, j), *with_image, image);
            // SAFETY: block `block` of the spare capacity holds 16 pairs of
            // three words (`NeighborPair` is `repr(C)`: i, j, then the image
            // bytes and one padding byte, which the image word's top byte,
            // zero, fills).
            unsafe { _mm512_storeu_si512(out.add(3 * at + 16 * r).cast(), words) };
        }
    }
    // SAFETY: the first `blocks · 16` spare pairs were written in full just
    // above.
    unsafe { pairs.set_len(pairs.len() + blocks * BLOCK) };
    blocks * BLOCK
}
