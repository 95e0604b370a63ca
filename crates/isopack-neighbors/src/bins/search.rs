//! The pair search over the linked cells: the half stencil of a home cell
//! as five strips of consecutive entries, cut into chunks of eight and
//! tested two chunks (16 f32 lanes) at a time against each home bead of the
//! cell; then the conversion of the kept candidates to pairs, with an f64
//! re-test of those the f32 test could not decide.

use std::ops::Range;

use glam::DVec3;

#[cfg(target_arch = "x86_64")]
use isopack_simd::{Avx2, Avx512};
use isopack_simd::{Portable, Simd};

use super::lanes::{Chunk, HitWriter, Hits, Probe, CHUNK, UNSURE};
use super::{packed, Bins, Entry};
use crate::NeighborPair;

/// The half stencil beyond the home row, as the (y, z) offsets of x-rows
/// of three cells (cx − 1 … cx + 1, adjacent in memory). With the home
/// cell and its +x neighbour (the forward strip) they are the 13 cell
/// offsets after (0, 0, 0) in (z, y, x) order: every unordered pair of
/// neighbouring cells once, and every entry of these strips lies after
/// the home cell's entries in memory.
const FULL_ROWS: [(isize, isize); 4] = [(-1, 1), (0, 1), (1, 1), (1, 0)];

/// Per-thread scratch and output of the pair search.
#[derive(Debug, Default, Clone)]
pub(crate) struct SearchScratch {
    /// Kept candidates, as sorted indices.
    hits: Hits,
    /// Pairs found, `i < j`, in search order; `i = j` marks a candidate
    /// the f64 test rejected.
    pub(crate) pairs: Vec<NeighborPair>,
    /// Indices of the hits flagged [`UNSURE`].
    unsure: Vec<u32>,
}

impl Bins {
    /// Number of cell layers along z, the unit of work of the search.
    pub(crate) fn z_layers(&self) -> usize {
        self.dims[2]
    }

    /// Replaces `scratch.pairs` by every pair closer than `range` (centre
    /// distance, real units, measured as [`NeighborPair`] says from the
    /// positions `s` that were binned) whose first-found member lies in the
    /// z-layers `layers`, each once, `i < j`, in search order. Over all
    /// layers this is every pair once. At the level `simd`: the search
    /// compiled for AVX-512 (with BMI2 and POPCNT) or AVX2 (with FMA and
    /// POPCNT), groups tested by intrinsics, or the portable code; the same
    /// pairs in the same order at every level.
    pub(crate) fn search(
        &self,
        simd: Simd,
        layers: Range<usize>,
        s: &[DVec3],
        lengths: DVec3,
        range: f64,
        scratch: &mut SearchScratch,
    ) {
        let hits = &mut scratch.hits;
        match simd {
            #[cfg(target_arch = "x86_64")]
            Simd::Avx512(token) => {
                let probe = Probe::new(self, lengths, range, token);
                // SAFETY: the probe carries an `Avx512` token, made only
                // where run-time detection found what the build needs.
                #[allow(unsafe_code, reason = "calling the AVX-512 build")]
                unsafe {
                    self.search_avx512(layers, &probe, hits);
                }
            }
            #[cfg(target_arch = "x86_64")]
            Simd::Avx2(token) => {
                let probe = Probe::new(self, lengths, range, token);
                // SAFETY: the probe carries an `Avx2` token, made only
                // where run-time detection found what the build needs.
                #[allow(unsafe_code, reason = "calling the AVX2 build")]
                unsafe {
                    self.search_avx2(layers, &probe, hits);
                }
            }
            _ => self.search_layers(layers, &Probe::new(self, lengths, range, Portable), hits),
        }
        self.convert(simd, scratch, s, lengths, range);
    }

    /// [`Bins::search_layers`] compiled for AVX-512, its groups tested by
    /// [`avx512::test_group`](super::avx512::test_group).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,bmi2,popcnt")]
    fn search_avx512(&self, layers: Range<usize>, probe: &Probe<Avx512>, hits: &mut Hits) {
        self.search_layers(layers, probe, hits);
    }

    /// [`Bins::search_layers`] compiled for AVX2 and FMA, its groups tested
    /// by [`avx2::test_group`](super::avx2::test_group).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma,popcnt")]
    fn search_avx2(&self, layers: Range<usize>, probe: &Probe<Avx2>, hits: &mut Hits) {
        self.search_layers(layers, probe, hits);
    }

    /// The kept candidates of the home cells of `layers`, in search order
    /// (cells x fastest, groups, home beads, lanes).
    #[inline(always)]
    fn search_layers<S: GroupTest>(&self, layers: Range<usize>, probe: &Probe<S>, hits: &mut Hits) {
        let (ext_x, layer) = self.strides();
        let rows = FULL_ROWS.map(|(oy, oz)| oz * layer as isize + oy * ext_x as isize);
        hits.len = 0;
        for cz in layers {
            for cy in 1..=self.dims[1] {
                let row = cz * layer + cy * ext_x;
                for cx in 1..=self.dims[0] {
                    self.search_cell(row + cx, &rows, probe, hits);
                }
            }
        }
    }

    /// The candidates of the home cell `home` (extended index): its
    /// forward strip (the home cell and the +x cell) and the four row
    /// strips centred at `home + rows[k]`, cut into chunks and paired into
    /// groups, each group loaded once for all home beads of the cell.
    #[inline(always)]
    fn search_cell<S: GroupTest>(
        &self,
        home: usize,
        rows: &[isize; 4],
        probe: &Probe<S>,
        hits: &mut Hits,
    ) {
        let homes = self.start[home]..self.start[home + 1];
        if homes.is_empty() {
            return;
        }
        let strip = |offset: isize| {
            let centre = home.wrapping_add_signed(offset);
            (self.start[centre - 1], self.start[centre + 2])
        };
        let strips = [
            (homes.start, self.start[home + 2]),
            strip(rows[0]),
            strip(rows[1]),
            strip(rows[2]),
            strip(rows[3]),
        ];
        // Each home bead keeps at most every entry of its strips.
        let candidates: usize = strips
            .iter()
            .map(|(start, end)| (end - start) as usize)
            .sum();
        let mut hits = hits.writer(homes.len() * candidates);
        let mut pending: Option<Chunk> = None;
        for (mut start, end) in strips {
            while start < end {
                let chunk = Chunk {
                    start,
                    len: (end - start).min(CHUNK as u32),
                };
                match pending.take() {
                    None => pending = Some(chunk),
                    Some(low) => S::test_group(probe, [low, chunk], homes.clone(), &mut hits),
                }
                start += CHUNK as u32;
            }
        }
        if let Some(low) = pending {
            let empty = Chunk { len: 0, ..low };
            S::test_group(probe, [low, empty], homes, &mut hits);
        }
    }

    /// The half-list entries of the kept candidates, in hit order (16 at a
    /// time by [`avx512::convert`](super::avx512::convert) at the AVX-512
    /// level, the rest by [`pair_of`]); then the candidates flagged
    /// [`UNSURE`] that the f64 test rejects are marked `i = j`.
    fn convert(
        &self,
        simd: Simd,
        scratch: &mut SearchScratch,
        s: &[DVec3],
        lengths: DVec3,
        range: f64,
    ) {
        let SearchScratch {
            hits,
            pairs,
            unsure,
        } = scratch;
        unsure.clear();
        let n = hits.len;
        let (partner, home) = (&hits.partner[..n], &hits.home[..n]);
        let entry = &self.entry[..];
        pairs.clear();
        pairs.reserve(n);
        let mut done = 0;
        #[cfg(target_arch = "x86_64")]
        if let Some(token) = simd.avx512() {
            // SAFETY: an `Avx512` token exists only where run-time
            // detection found AVX-512F.
            #[allow(unsafe_code, reason = "calling the AVX-512 conversion")]
            unsafe {
                done = super::avx512::convert(token, entry, partner, home, pairs, unsure);
            }
        }
        let rest = partner[done..].iter().zip(&home[done..]);
        pairs.extend(rest.map(|(&partner, &home)| pair_of(entry, partner, home)));
        let flagged = (done..n).filter(|&k| partner[k] & UNSURE != 0);
        unsure.extend(flagged.map(|k| k as u32));
        for &k in unsure.iter() {
            let pair = &mut pairs[k as usize];
            if !within_range(s, lengths, range, pair) {
                // A stand-in (no pair has i = j), dropped by the sort into
                // rows.
                pair.j = pair.i;
            }
        }
    }
}

/// The pair of a hit: the image is the home entry's offset minus the
/// partner's (see [`packed::image`]), negated if the pair is stored the
/// other way round (branch-free: which bead has the lower index is a coin
/// toss).
#[inline(always)]
fn pair_of(entry: &[Entry], partner: u32, home: u32) -> NeighborPair {
    let (a, b) = (entry[home as usize], entry[(partner & !UNSURE) as usize]);
    NeighborPair {
        i: a.bead.min(b.bead),
        j: a.bead.max(b.bead),
        image: packed::image(a.offset, b.offset, a.bead > b.bead),
    }
}

/// The group test of one instruction level: tests the group of chunks
/// `chunks` against each home entry of `homes` and appends the kept lanes.
trait GroupTest: Copy {
    fn test_group(probe: &Probe<Self>, chunks: [Chunk; 2], homes: Range<u32>, hits: &mut HitWriter);
}

impl GroupTest for Portable {
    #[inline(always)]
    fn test_group(
        probe: &Probe<Self>,
        chunks: [Chunk; 2],
        homes: Range<u32>,
        hits: &mut HitWriter,
    ) {
        let group = probe.group(chunks);
        for home in homes {
            let masks = probe.close_lanes(&group, home);
            hits.push_lanes(&group, masks, home);
        }
    }
}

#[cfg(target_arch = "x86_64")]
impl GroupTest for Avx512 {
    #[inline(always)]
    fn test_group(
        probe: &Probe<Self>,
        chunks: [Chunk; 2],
        homes: Range<u32>,
        hits: &mut HitWriter,
    ) {
        // SAFETY: the probe carries an `Avx512` token, made only where
        // run-time detection found AVX-512F, BMI2 and POPCNT.
        #[allow(unsafe_code, reason = "calling the AVX-512 group test")]
        unsafe {
            super::avx512::test_group(probe.simd, probe, chunks, homes, hits);
        }
    }
}

#[cfg(target_arch = "x86_64")]
impl GroupTest for Avx2 {
    #[inline(always)]
    fn test_group(
        probe: &Probe<Self>,
        chunks: [Chunk; 2],
        homes: Range<u32>,
        hits: &mut HitWriter,
    ) {
        // SAFETY: the probe carries an `Avx2` token, made only where
        // run-time detection found AVX2, FMA and POPCNT.
        #[allow(unsafe_code, reason = "calling the AVX2 group test")]
        unsafe {
            super::avx2::test_group(probe.simd, probe, chunks, homes, hits);
        }
    }
}

/// The f64 test of a pair the f32 test left undecided: its separation
/// `L·((s_j − s_i) + image)` computed as `Cell::separation` does (the
/// image is the nearest one), squared as `(x² + y²) + z²`, below `range²`.
#[cold]
fn within_range(s: &[DVec3], lengths: DVec3, range: f64, pair: &NeighborPair) -> bool {
    let d = s[pair.j as usize] - s[pair.i as usize] + pair.image_shift();
    (lengths * d).length_squared() < range * range
}

#[cfg(test)]
mod tests {
    use glam::DVec3;
    use isopack_core::Cell;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use isopack_simd::{Portable, Simd};

    use super::{Bins, Probe, SearchScratch};
    use crate::NeighborPair;

    /// The code paths of the search this CPU can run: the portable code,
    /// the AVX2 and the AVX-512 builds with their intrinsics, where
    /// available.
    fn paths() -> Vec<Simd> {
        Simd::each_available()
    }

    const PORTABLE: Simd = Simd::Portable(Portable);

    /// The pairs found by one code path, as sorted `(i, j, image)`.
    fn found(
        bins: &Bins,
        s: &[DVec3],
        lengths: DVec3,
        range: f64,
        path: Simd,
    ) -> Vec<(u32, u32, [i8; 3])> {
        let mut found: Vec<_> = in_search_order(bins, s, lengths, range, path)
            .iter()
            .map(|p| (p.i, p.j, p.image))
            .collect();
        found.sort_unstable();
        found
    }

    /// The pairs found by one code path, in the order it found them.
    fn in_search_order(
        bins: &Bins,
        s: &[DVec3],
        lengths: DVec3,
        range: f64,
        path: Simd,
    ) -> Vec<NeighborPair> {
        let mut scratch = SearchScratch::default();
        bins.search(path, 0..bins.z_layers(), s, lengths, range, &mut scratch);
        scratch.pairs.retain(|p| p.i != p.j);
        scratch.pairs
    }

    /// Every pair closer than `range` by minimum image, i < j, with the
    /// image of `j` seen from `i` in the coordinates `s` as given.
    fn brute_force(cell: &Cell, s: &[DVec3], range: f64) -> Vec<(u32, u32, [i8; 3])> {
        let mut expected = Vec::new();
        for i in 0..s.len() {
            for j in i + 1..s.len() {
                if cell.separation(s[i], s[j]).length_squared() < range * range {
                    let image = (-(s[j] - s[i]).round()).to_array().map(|x| x as i8);
                    expected.push((i as u32, j as u32, image));
                }
            }
        }
        expected
    }

    /// One or two cells along an axis (reachable only through the cell cap
    /// or wide cells): every pair within the range is found once, with the
    /// nearest image, as a brute-force scan finds it, on both code paths.
    #[test]
    fn one_and_two_cells_per_axis_match_brute_force() {
        let lengths = DVec3::new(2.5, 3.1, 5.0);
        let cell = Cell::new(lengths).expect("box");
        let s: Vec<DVec3> = (0..60u32)
            .map(|k| {
                let f = f64::from(k);
                DVec3::new(
                    (f * 0.618_034) % 1.0,
                    (f * 0.414_214) % 1.0,
                    (f * 0.732_051) % 1.0,
                )
            })
            .collect();
        let range = 1.2;
        let expected = brute_force(&cell, &s, range);
        assert!(expected.len() > 50, "the test needs pairs");
        for width in [5.0, 2.4] {
            let mut bins = Bins::default();
            bins.bin(lengths, width, &s).expect("in range");
            for path in paths() {
                let found = found(&bins, &s, lengths, range, path);
                assert_eq!(found, expected, "cell width {width}, {path}");
            }
        }
    }

    /// The portable code, its AVX2 build (the same source) and the
    /// AVX-512 build (its scan written with intrinsics) find the same pairs
    /// with the same images as a brute-force scan, in
    /// dense, elongated and dilute boxes, with coordinates on cell faces,
    /// exactly at the range, and left unwrapped.
    #[test]
    fn portable_and_vector_paths_match_brute_force() {
        let range = 1.1;
        for (k, (lengths, n)) in [
            (DVec3::splat(7.5), 400),
            (DVec3::new(2.3, 40.0, 2.5), 300),
            (DVec3::new(9.0, 3.3, 4.4), 40),
        ]
        .into_iter()
        .enumerate()
        {
            let cell = Cell::new(lengths).expect("box");
            let mut rng = ChaCha8Rng::seed_from_u64(k as u64);
            let mut s: Vec<DVec3> = (0..n)
                .map(|_| DVec3::new(rng.random(), rng.random(), rng.random()))
                .collect();
            // Beads on cell faces, a partner exactly at the range, and
            // coordinates a period or so away from [0, 1).
            let cells = (lengths / range).floor();
            s[0] = DVec3::ONE / cells;
            s[1] = s[0] + cell.to_frac(DVec3::new(range, 0.0, 0.0));
            s[2] = s[0] + cell.to_frac(DVec3::new(0.0, range * (1.0 - 1e-15), 0.0));
            for sk in s.iter_mut().skip(3).step_by(7) {
                *sk += DVec3::new(-1.0, 2.0, 0.0);
            }
            let expected = brute_force(&cell, &s, range);
            assert!(expected.len() > n / 4, "the test needs pairs");
            let mut bins = Bins::default();
            bins.bin(lengths, range, &s).expect("in range");
            for path in paths() {
                assert_eq!(
                    found(&bins, &s, lengths, range, path),
                    expected,
                    "box {k}, {path}"
                );
            }
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(48))]

        /// Random systems (solid fraction 0.05–0.7, boxes from the smallest
        /// admissible length to elongated ones, a few beads unwrapped by a
        /// period): every code path finds exactly the brute-force pairs,
        /// and all paths in the same order.
        #[test]
        fn every_path_matches_brute_force_on_random_systems(
            phi in 0.05f64..0.7,
            n in 2usize..300,
            short in [2.21f64..5.0, 2.21f64..5.0],
            seed in proptest::prelude::any::<u64>(),
        ) {
            let range = 1.1;
            let long = (n as f64 * std::f64::consts::PI / 6.0 / (phi * short[0] * short[1])).max(2.21);
            let lengths = DVec3::new(short[0], long, short[1]);
            let cell = Cell::new(lengths).expect("box");
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let s: Vec<DVec3> = (0..n)
                .map(|k| {
                    let p = DVec3::new(rng.random(), rng.random(), rng.random());
                    if k % 5 == 0 { p + DVec3::new(1.0, 0.0, -1.0) } else { p }
                })
                .collect();
            let mut bins = Bins::default();
            bins.bin(lengths, range, &s).expect("in range");
            let expected = brute_force(&cell, &s, range);
            let portable = in_search_order(&bins, &s, lengths, range, PORTABLE);
            for path in paths() {
                proptest::prop_assert_eq!(found(&bins, &s, lengths, range, path), expected.clone(), "{}", path);
                proptest::prop_assert_eq!(in_search_order(&bins, &s, lengths, range, path), portable.clone(), "{}", path);
            }
        }
    }

    /// Dense clumps (30 beads within half a diameter, several clumps per
    /// cell, one across a periodic corner): strips of many chunks, groups
    /// whose two chunks come from different strips, and a hit buffer that
    /// must grow; every code path finds every pair once, as brute force
    /// does, and all paths in the same order.
    #[test]
    fn dense_clumps_match_brute_force_on_every_path() {
        let (lengths, range) = (DVec3::new(6.0, 5.0, 7.0), 1.1);
        let cell = Cell::new(lengths).expect("box");
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let centres = [
            DVec3::new(0.2, 0.3, 0.4),
            DVec3::new(0.25, 0.35, 0.45),
            DVec3::new(0.7, 0.6, 0.1),
            DVec3::new(0.99, 0.99, 0.99),
        ];
        let mut s = Vec::new();
        for centre in centres {
            for _ in 0..30 {
                let jitter = DVec3::new(rng.random(), rng.random(), rng.random()) - 0.5;
                s.push(Cell::wrap(centre + cell.to_frac(jitter * 0.5)));
            }
        }
        let expected = brute_force(&cell, &s, range);
        assert!(
            expected.len() > 4 * 435,
            "the clumps must be complete graphs"
        );
        let mut bins = Bins::default();
        bins.bin(lengths, range, &s).expect("in range");
        let portable = in_search_order(&bins, &s, lengths, range, PORTABLE);
        for path in paths() {
            assert_eq!(found(&bins, &s, lengths, range, path), expected, "{path}");
            assert_eq!(
                in_search_order(&bins, &s, lengths, range, path),
                portable,
                "{path}"
            );
        }
    }

    /// The AVX-512 conversion of hits forms the pairs the scalar
    /// `pair_of` forms, images included (beads left unwrapped, so entry
    /// offsets vary), in the same order.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn vector_conversion_matches_the_scalar_one() {
        let Some(token) = isopack_simd::Avx512::try_new() else {
            eprintln!("skipped: the AVX-512 conversion, which this CPU lacks");
            return;
        };
        let (lengths, range) = (DVec3::new(8.0, 6.6, 9.9), 1.1);
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let s: Vec<DVec3> = (0..700)
            .map(|k| {
                let p = DVec3::new(rng.random(), rng.random(), rng.random());
                p + DVec3::new(f64::from(k % 5) - 2.0, f64::from(k % 3) - 1.0, 0.0)
            })
            .collect();
        let mut bins = Bins::default();
        bins.bin(lengths, range, &s).expect("in range");
        let mut scratch = SearchScratch::default();
        let probe = Probe::new(&bins, lengths, range, Portable);
        bins.search_layers(0..bins.z_layers(), &probe, &mut scratch.hits);
        let hits = &scratch.hits;
        let (partner, home) = (&hits.partner[..hits.len], &hits.home[..hits.len]);
        assert!(partner.len() > 1000, "the test needs hits");
        let scalar: Vec<_> = (partner.iter().zip(home))
            .map(|(&p, &h)| super::pair_of(&bins.entry, p, h))
            .collect();
        let (mut vector, mut unsure) = (Vec::with_capacity(partner.len()), Vec::new());
        // SAFETY: the token proves the CPU has AVX-512F.
        #[allow(unsafe_code, reason = "calling the AVX-512 conversion")]
        let done = unsafe {
            super::super::avx512::convert(
                token,
                &bins.entry,
                partner,
                home,
                &mut vector,
                &mut unsure,
            )
        };
        assert_eq!(done, partner.len() / 16 * 16);
        assert_eq!(vector, scalar[..done]);
        let flagged: Vec<u32> = (0..done as u32)
            .filter(|&k| partner[k as usize] & super::UNSURE != 0)
            .collect();
        assert_eq!(unsure, flagged);
    }

    /// The intrinsics scan of the AVX-512 build does what the portable
    /// scan does in the same order: the same pairs come out in the same
    /// sequence, not only as the same set.
    #[test]
    fn vector_paths_find_pairs_in_the_portable_order() {
        let (lengths, range) = (DVec3::new(8.0, 6.6, 9.9), 1.1);
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let s: Vec<DVec3> = (0..500)
            .map(|_| DVec3::new(rng.random(), rng.random(), rng.random()))
            .collect();
        let mut bins = Bins::default();
        bins.bin(lengths, range, &s).expect("in range");
        let portable = in_search_order(&bins, &s, lengths, range, PORTABLE);
        assert!(portable.len() > 500, "the test needs pairs");
        for path in paths() {
            assert_eq!(
                in_search_order(&bins, &s, lengths, range, path),
                portable,
                "{path}"
            );
        }
    }
}
