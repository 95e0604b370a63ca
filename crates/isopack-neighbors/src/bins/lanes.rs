//! The f32 distance test of one home bead against a group of [`LANES`]
//! entries (two chunks of up to [`CHUNK`] consecutive entries), the bound
//! that makes it exact, and the compaction of the kept lanes: fixed-size
//! loops without data-dependent branches, which the compiler turns into
//! vector instructions.

use glam::DVec3;

use super::Bins;

/// Lanes tested at once: sixteen f32, one 512-bit register.
pub(super) const LANES: usize = 16;

/// Consecutive entries per chunk, two chunks to a group. Strips hold about
/// five entries at Φ = 0.64: a chunk covers nine strips in ten.
pub(super) const CHUNK: usize = 8;

/// Set on a kept partner whose f32 squared distance lies within the error
/// bound of the range: the conversion re-tests it in f64. Sorted indices
/// stay below it (see [`Bins::bin`]).
pub(super) const UNSURE: u32 = 1 << 31;

/// For each mask of a chunk, the lanes of its set bits in increasing order.
pub(super) static KEPT_LANES: [[u32; CHUNK]; 1 << CHUNK] = kept_lanes();

const fn kept_lanes() -> [[u32; CHUNK]; 1 << CHUNK] {
    let mut table = [[0; CHUNK]; 1 << CHUNK];
    let mut mask = 0;
    while mask < 1 << CHUNK {
        let (mut lane, mut kept) = (0, 0);
        while lane < CHUNK {
            if mask >> lane & 1 == 1 {
                table[mask][kept] = lane as u32;
                kept += 1;
            }
            lane += 1;
        }
        mask += 1;
    }
    table
}

/// Consecutive sorted entries `start..start + len`, `len ≤ CHUNK`, tested
/// in one half of a group.
#[derive(Clone, Copy, Debug)]
pub(super) struct Chunk {
    pub(super) start: u32,
    pub(super) len: u32,
}

/// Squared-distance thresholds of the f32 test (real units²), from the
/// error bound below: every pair closer than the range (as the conversion
/// measures it in f64) has an f32 `d² < keep`, and every pair with f32
/// `d² < sure` is closer than the range. Kept pairs at `d² ≥ sure` are
/// re-tested in f64.
///
/// The bound, per axis of length L: a stored coordinate is `L·(p + g)`,
/// `p ∈ [0,1)`, `g ∈ {−1,0,1}`, so within 2L of 0: a real bead's computed
/// in f64 and rounded once to f32 (relative error u = 2⁻²⁴, at most uL),
/// a ghost copy's at most 4uL (an x-ghost rounded once from up to 2L; a
/// y- or z-ghost a copy plus ±L in f32, uL + uL + 2uL, one axis shifted
/// per copy); their difference is rounded once more. For a candidate
/// within the range `r`, its f32 difference is thus within
/// `δ_α ≈ u·(5L + r)` of the f64 separation
/// (itself within 1e-12·L of the exact one, from |s| ≤ 32). The vector
/// error `δ = |δ_α|` moves the distance by at most δ; the f32 sum of
/// squares adds at most 3u relative (counted 8u here).
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Thresholds {
    pub(super) keep: f32,
    pub(super) sure: f32,
}

impl Thresholds {
    pub(super) fn new(lengths: DVec3, range: f64) -> Self {
        const U: f64 = 1.0 / (1u64 << 24) as f64;
        let axis = |l: f64| 1.01 * U * (6.0 * l + range + 1.0) + 1e-12 * l;
        let delta = DVec3::from_array(lengths.to_array().map(axis)).length();
        let keep = (range + delta).powi(2) * (1.0 + 8.0 * U);
        let sure = (range - delta).max(0.0).powi(2) * (1.0 - 8.0 * U);
        Thresholds {
            keep: f32_at_least(keep),
            sure: f32_at_most(sure),
        }
    }
}

/// The smallest f32 not below `x` (finite, ≥ 0).
fn f32_at_least(x: f64) -> f32 {
    let f = x as f32;
    if f64::from(f) < x {
        f.next_up()
    } else {
        f
    }
}

/// The largest f32 not above `x` (finite, ≥ 0).
fn f32_at_most(x: f64) -> f32 {
    let f = x as f32;
    if f64::from(f) > x {
        f.next_down()
    } else {
        f
    }
}

/// Kept candidates of a search, in search order, as two columns of sorted
/// indices.
#[derive(Debug, Default, Clone)]
pub(super) struct Hits {
    /// The partner, with [`UNSURE`] set if it needs the f64 test.
    pub(super) partner: Vec<u32>,
    /// The home bead it was found from.
    pub(super) home: Vec<u32>,
    pub(super) len: usize,
}

impl Hits {
    /// A writer that may append up to `more` candidates (kept or not) plus
    /// one group of lanes: the columns grow first if needed, so the writer
    /// never checks capacity (and keeps its state in registers).
    #[inline]
    pub(super) fn writer(&mut self, more: usize) -> HitWriter<'_> {
        let end = self.len + more + LANES;
        if end > self.partner.len() {
            let size = (2 * end).max(1024);
            self.partner.resize(size, 0);
            self.home.resize(size, 0);
        }
        // One common length, so one bounds check serves both stores.
        let room = self.partner.len().min(self.home.len());
        HitWriter {
            written: self.len,
            partner: &mut self.partner[..room],
            home: &mut self.home[..room],
            len: &mut self.len,
        }
    }
}

/// Appends to [`Hits`] within the room reserved by [`Hits::writer`];
/// the count is stored back when dropped.
pub(super) struct HitWriter<'a> {
    partner: &'a mut [u32],
    home: &'a mut [u32],
    len: &'a mut usize,
    written: usize,
}

impl HitWriter<'_> {
    /// Appends the kept lanes of each chunk of `group` found from `home`
    /// (`masks`: per chunk, the kept lanes and those among them to flag
    /// [`UNSURE`]). Branch-free but for the rare flags: each chunk's lanes
    /// are all written, the count advances by the number kept.
    #[inline(always)]
    pub(super) fn push_lanes(&mut self, group: &Group, masks: [(u8, u8); 2], home: u32) {
        for (chunk, (keep, unsure)) in group.chunks.iter().zip(masks) {
            let at = self.written;
            let lanes = &KEPT_LANES[usize::from(keep)];
            *slots(self.partner, at) = lanes.map(|lane| chunk.start + lane);
            *slots(self.home, at) = [home; CHUNK];
            if unsure != 0 {
                self.flag(at, lanes, keep, unsure);
            }
            self.written += keep.count_ones() as usize;
        }
    }

    /// Flags [`UNSURE`] the kept lanes `lanes[..]` of `keep` written from
    /// slot `at` that are set in `unsure`.
    #[cold]
    fn flag(&mut self, at: usize, lanes: &[u32; CHUNK], keep: u8, unsure: u8) {
        let kept = lanes.iter().take(keep.count_ones() as usize);
        for (slot, &lane) in self.partner[at..].iter_mut().zip(kept) {
            if unsure >> lane & 1 == 1 {
                *slot |= UNSURE;
            }
        }
    }

    /// [`push_lanes`](Self::push_lanes) for the AVX-512 test: `partners`
    /// holds each lane's sorted index with [`UNSURE`] already set, `home`
    /// the home index in every lane; the kept lanes are packed by
    /// `vpcompressd` (in lane order, like the table).
    ///
    /// Called only from the intrinsics test of that level (a safe
    /// `#[target_feature]` function: the compiler checks that its callers
    /// have the instructions).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,popcnt")]
    #[inline]
    #[allow(
        unsafe_code,
        reason = "unaligned vector stores into the reserved slots"
    )]
    pub(super) fn push_compressed(
        &mut self,
        partners: std::arch::x86_64::__m512i,
        keep: u16,
        home: std::arch::x86_64::__m512i,
    ) {
        use std::arch::x86_64::{_mm512_maskz_compress_epi32, _mm512_storeu_si512};
        let at = self.written;
        let kept = _mm512_maskz_compress_epi32(keep, partners);
        let (partner, homes) = (
            slots::<LANES>(self.partner, at),
            slots::<LANES>(self.home, at),
        );
        // SAFETY: `slots` gives sixteen `u32` (64 bytes) of each column,
        // written unaligned.
        unsafe {
            _mm512_storeu_si512(partner.as_mut_ptr().cast(), kept);
            _mm512_storeu_si512(homes.as_mut_ptr().cast(), home);
        }
        self.written += keep.count_ones() as usize;
    }
}

impl HitWriter<'_> {
    /// [`push_lanes`](Self::push_lanes) of one chunk for the AVX2 test:
    /// `kept` holds the `count` kept lanes' sorted indices (with [`UNSURE`]
    /// set where needed) first, in lane order, `home` the home index in
    /// every lane.
    ///
    /// Called only from the intrinsics test of that level (a safe
    /// `#[target_feature]` function: the compiler checks that its callers
    /// have the instructions).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    #[inline]
    #[allow(
        unsafe_code,
        reason = "unaligned vector stores into the reserved slots"
    )]
    pub(super) fn push_permuted(
        &mut self,
        kept: std::arch::x86_64::__m256i,
        count: u32,
        home: std::arch::x86_64::__m256i,
    ) {
        use std::arch::x86_64::_mm256_storeu_si256;
        let at = self.written;
        let (partner, homes) = (
            slots::<CHUNK>(self.partner, at),
            slots::<CHUNK>(self.home, at),
        );
        // SAFETY: `slots` gives eight `u32` (32 bytes) of each column,
        // written unaligned.
        unsafe {
            _mm256_storeu_si256(partner.as_mut_ptr().cast(), kept);
            _mm256_storeu_si256(homes.as_mut_ptr().cast(), home);
        }
        self.written += count as usize;
    }
}

impl Drop for HitWriter<'_> {
    fn drop(&mut self) {
        *self.len = self.written;
    }
}

/// The `K ≤ LANES` slots of `column` from `first` on (the writer reserved
/// them).
#[inline(always)]
fn slots<const K: usize>(column: &mut [u32], first: usize) -> &mut [u32; K] {
    let Some(slots) = column[first..].first_chunk_mut() else {
        unreachable!("the writer reserved a group of lanes past its count");
    };
    slots
}

/// What the distance test needs: the coordinate columns, cut to one
/// common length so that one bounds check serves all loads of a group,
/// the thresholds, and the token of the instruction level whose group test
/// runs (`GroupTest` in the search): a probe for an intrinsics test
/// carries the proof that the CPU has those instructions.
#[derive(Clone, Copy)]
pub(super) struct Probe<'a, S> {
    pub(super) columns: [&'a [f32]; 3],
    pub(super) limits: Thresholds,
    pub(super) simd: S,
}

impl<'a, S> Probe<'a, S> {
    /// The probe of a search over `bins` for pairs closer than `range` in
    /// a box of `lengths`, testing at the level of `simd`.
    pub(super) fn new(bins: &'a Bins, lengths: DVec3, range: f64, simd: S) -> Self {
        let columns = [&bins.x, &bins.y, &bins.z];
        let len = columns.iter().map(|c| c.len()).min().unwrap_or(0);
        Probe {
            columns: columns.map(|c| &c[..len]),
            limits: Thresholds::new(lengths, range),
            simd,
        }
    }
}

/// A group of two chunks' coordinates, for the portable test.
pub(super) struct Group {
    p: [[[f32; CHUNK]; 3]; 2],
    chunks: [Chunk; 2],
}

impl<S> Probe<'_, S> {
    /// The group of the chunks `chunks`.
    #[inline(always)]
    pub(super) fn group(&self, chunks: [Chunk; 2]) -> Group {
        let mut p = [[[0.0; CHUNK]; 3]; 2];
        for (p, chunk) in p.iter_mut().zip(chunks) {
            let start = chunk.start as usize;
            for (p, column) in p.iter_mut().zip(self.columns) {
                // The columns hold a chunk of padding past the last entry.
                p.copy_from_slice(&column[start..start + CHUNK]);
            }
        }
        Group { p, chunks }
    }

    /// Per chunk of `group`, the lanes kept for the home entry `home`
    /// (entries after it with f32 `d² < keep`) and, among them, those with
    /// `d² ≥ sure`.
    #[inline(always)]
    pub(super) fn close_lanes(&self, group: &Group, home: u32) -> [(u8, u8); 2] {
        let h = home as usize;
        let [x, y, z] = self.columns;
        let home_p = [x[h], y[h], z[h]];
        let [low, high] = group.chunks;
        [
            self.chunk_lanes(&group.p[0], low, home_p, home),
            self.chunk_lanes(&group.p[1], high, home_p, home),
        ]
    }

    /// [`close_lanes`](Self::close_lanes) of one chunk, squared as
    /// `(x² + y²) + z²` without fused multiply-adds (loops over fixed
    /// arrays, which the compiler vectorises). Only the home cell's own
    /// chunks can hold entries up to the home entry (every other strip lies
    /// after the home cell): skipping them is one shift.
    #[inline(always)]
    fn chunk_lanes(
        &self,
        p: &[[f32; CHUNK]; 3],
        chunk: Chunk,
        home_p: [f32; 3],
        home: u32,
    ) -> (u8, u8) {
        let mut d2 = [0.0f32; CHUNK];
        for (p, home) in p.iter().zip(home_p) {
            for (d2, &c) in d2.iter_mut().zip(p) {
                let d = c - home;
                // 0 + x² is x² exactly: the sum is (x² + y²) + z².
                *d2 += d * d;
            }
        }
        let (mut keep, mut unsure) = (0u8, 0u8);
        for (k, &d2) in d2.iter().enumerate() {
            keep |= u8::from(d2 < self.limits.keep) << k;
            unsure |= u8::from(d2 >= self.limits.sure) << k;
        }
        let skip = (home + 1).saturating_sub(chunk.start).min(CHUNK as u32);
        let lanes = ((1u16 << chunk.len.min(CHUNK as u32)) - 1) & (0xff << skip);
        keep &= lanes as u8;
        (keep, unsure & keep)
    }
}
