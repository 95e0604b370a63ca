//! The pair search over the linked cells: a half stencil of x-row strips,
//! each home bead tested against a strip a group of lanes at a time.

use glam::DVec3;

use super::lanes::{lane_limit, HitWriter, Hits, Home, Probe, Tag, LANES};
use super::{packed, Bins};
use crate::NeighborPair;

/// The half stencil as strips along x. With cells numbered x fastest, the 13
/// offsets `o > 0` in (z, y, x) lexicographic order are the whole x-rows
/// `(oy, oz)` below (3 cells each, adjacent in memory thanks to the ghost
/// cells) and the single cell `+x` of the home row; with the home cell they
/// visit every unordered pair of neighbouring cells once.
const FULL_ROWS: [(i8, i8); 4] = [(-1, 1), (0, 1), (1, 1), (1, 0)];

/// Per-thread scratch and output of the pair search.
#[derive(Debug, Default, Clone)]
pub(crate) struct SearchScratch {
    /// Kept candidates, as sorted indices.
    hits: Hits,
    /// Pairs found, `i < j`, in search order.
    pub(crate) pairs: Vec<NeighborPair>,
}

/// A run of sorted entries seen through one shift along y and z (the shift
/// along x is each entry's own, non-zero for ghost copies).
#[derive(Clone, Copy)]
pub(super) struct Strip {
    pub(super) start: u32,
    pub(super) end: u32,
    pub(super) shift_yz: [f64; 2],
    /// The shift in cells (x, y, z, pad), packed.
    pub(super) cells: u32,
    /// Whether any entry is seen through a non-zero shift: `shift_yz`, or
    /// a ghost copy's shift along x (`ghosts`).
    shifted: bool,
}

impl Strip {
    fn new(start: u32, end: u32, [wy, wz]: [i8; 2], ghosts: bool) -> Self {
        Strip {
            start,
            end,
            shift_yz: [wy.into(), wz.into()],
            cells: packed::cells([0, wy, wz, 0]),
            shifted: ghosts || wy != 0 || wz != 0,
        }
    }
}

impl Bins {
    /// Number of cell layers along z, the unit of work of the search.
    pub(crate) fn z_layers(&self) -> usize {
        self.dims[2]
    }

    /// Replaces `scratch.pairs` by every pair closer than `range` (centre
    /// distance, real units) whose first member lies in the z-layers
    /// `layers`, each once, `i < j`, in no particular order. Over all
    /// layers this is every pair once. Runs the search compiled for
    /// AVX-512 (with BMI2 and POPCNT; strips scanned by intrinsics) or
    /// AVX2 if the CPU has it (checked at run time; the same bits as the
    /// portable code).
    pub(crate) fn search(
        &self,
        layers: std::ops::Range<usize>,
        lengths: DVec3,
        range: f64,
        scratch: &mut SearchScratch,
    ) {
        let probe = Probe::new(self, lengths, range);
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx512f")
            && std::arch::is_x86_feature_detected!("bmi2")
            && std::arch::is_x86_feature_detected!("popcnt")
        {
            // SAFETY: the CPU has AVX-512F, BMI2 and POPCNT, checked just
            // above.
            #[allow(unsafe_code)]
            unsafe {
                self.search_avx512(layers, &probe, scratch);
            }
            return;
        }
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2, checked just above.
            #[allow(unsafe_code)]
            unsafe {
                self.search_avx2(layers, &probe, scratch);
            }
            return;
        }
        self.search_layers(layers, &probe, scratch);
    }

    /// [`Bins::search_layers`] compiled for AVX-512, its strips scanned by
    /// [`avx512::scan`](super::avx512::scan); the same bits.
    ///
    /// # Safety
    ///
    /// The CPU must support AVX-512F, BMI2 and POPCNT.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,bmi2,popcnt")]
    #[allow(unsafe_code)]
    unsafe fn search_avx512(
        &self,
        layers: std::ops::Range<usize>,
        probe: &Probe<false>,
        scratch: &mut SearchScratch,
    ) {
        self.search_layers(layers, &probe.for_avx512(), scratch);
    }

    /// [`Bins::search_layers`] compiled for AVX2: the same operations in
    /// the same order on four lanes at a time instead of two, so the same
    /// bits (Rust never fuses a multiply and an add by itself).
    ///
    /// # Safety
    ///
    /// The CPU must support AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    #[allow(unsafe_code)]
    unsafe fn search_avx2(
        &self,
        layers: std::ops::Range<usize>,
        probe: &Probe<false>,
        scratch: &mut SearchScratch,
    ) {
        self.search_layers(layers, probe, scratch);
    }

    /// The search over the home cells of `layers`, then the conversion of
    /// the kept candidates to pairs.
    #[inline(always)]
    fn search_layers<const AVX512: bool>(
        &self,
        layers: std::ops::Range<usize>,
        probe: &Probe<AVX512>,
        scratch: &mut SearchScratch,
    ) {
        let [mx, my, mz] = self.dims;
        let ext = mx + 2;
        scratch.hits.len = 0;
        // The strips' shifts, made once per row of cells, not per cell.
        let forward = Strip::new(0, 0, [0, 0], false);
        for cz in layers {
            for cy in 0..my {
                let rows = FULL_ROWS.map(|(oy, oz)| {
                    let (ny, wy) = step(cy, oy, my);
                    let (nz, wz) = step(cz, oz, mz);
                    ((nz * my + ny) * ext, Strip::new(0, 0, [wy, wz], false))
                });
                let home_row = (cz * my + cy) * ext;
                for cx in 1..=mx {
                    let neighbours = (&forward, &rows);
                    self.search_cell(home_row, cx, neighbours, probe, &mut scratch.hits);
                }
            }
        }
        self.convert(&scratch.hits, &mut scratch.pairs);
    }

    /// All pairs with a bead of cell `cx` (extended index) of the row
    /// starting at `home_row` as first member; `neighbours` are the forward
    /// strip and the four neighbour rows of the half stencil (row starts,
    /// strips with their shifts but no extent yet).
    #[inline(always)]
    fn search_cell<const AVX512: bool>(
        &self,
        home_row: usize,
        cx: usize,
        (forward, rows): (&Strip, &[(usize, Strip); 4]),
        probe: &Probe<AVX512>,
        hits: &mut Hits,
    ) {
        let home = home_row + cx;
        let (first, last) = (self.start[home], self.start[home + 1]);
        if first == last {
            return;
        }
        // Cells cx − 1, cx, cx + 1 of each row; the ghost cells are the
        // first and the last of a row. Written out: `rows.map` is not
        // inlined here.
        let ghosts = cx == 1 || cx == self.dims[0];
        let strip = |&(row, strip): &(usize, Strip)| Strip {
            start: self.start[row + cx - 1],
            end: self.start[row + cx + 2],
            shifted: strip.shifted || ghosts,
            ..strip
        };
        let strips = [
            strip(&rows[0]),
            strip(&rows[1]),
            strip(&rows[2]),
            strip(&rows[3]),
        ];
        let forward = Strip {
            start: first,
            end: self.start[home + 2],
            shifted: cx == self.dims[0],
            ..*forward
        };
        // Each home bead keeps at most every bead of its strips.
        let per_bead: u32 = std::iter::once(&forward)
            .chain(&strips)
            .map(|s| s.end - s.start)
            .sum();
        let mut hits = hits.writer(((last - first) * per_bead) as usize);
        // Home beads two at a time share the loads of the strips.
        let mut a = first;
        while a + 2 <= last {
            let homes = [Home::new(self, a), Home::new(self, a + 1)];
            self.search_homes(&homes, &forward, &strips, probe, &mut hits);
            a += 2;
        }
        if a < last {
            let homes = [Home::new(self, a)];
            self.search_homes(&homes, &forward, &strips, probe, &mut hits);
        }
    }

    /// All pairs with one of the home beads `homes` as first member, the
    /// groups of each strip loaded once for all of them: the forward strip
    /// (the home cell, then the +x cell: partners after the home bead only,
    /// so each pair is listed once), then the rows.
    #[inline(always)]
    fn search_homes<const K: usize, const AVX512: bool>(
        &self,
        homes: &[Home; K],
        forward: &Strip,
        strips: &[Strip; 4],
        probe: &Probe<AVX512>,
        hits: &mut HitWriter,
    ) {
        // Which strips are shifted follows the loop over cells, so the
        // branches predict well.
        if forward.shifted {
            self.scan::<K, true, true, AVX512>(homes, forward, probe, hits);
        } else {
            self.scan::<K, true, false, AVX512>(homes, forward, probe, hits);
        }
        for strip in strips {
            if strip.shifted {
                self.scan::<K, false, true, AVX512>(homes, strip, probe, hits);
            } else {
                self.scan::<K, false, false, AVX512>(homes, strip, probe, hits);
            }
        }
    }

    /// Appends the partners of each of `homes` in `strip` to `hits`
    /// (`FORWARD`: only partners after the home bead; `SHIFTED`: the strip
    /// is seen through a non-zero shift, see [`Strip`]). At least one group
    /// of lanes is tested, so a short or empty strip costs no mispredicted
    /// loop exit. With one cell along an axis a bead may meet its own
    /// image, at distance ≥ min L > range: not kept. The search compiled
    /// for AVX-512 runs the same loop written with intrinsics
    /// ([`avx512::scan`](super::avx512::scan)).
    #[inline(always)]
    fn scan<const K: usize, const FORWARD: bool, const SHIFTED: bool, const AVX512: bool>(
        &self,
        homes: &[Home; K],
        strip: &Strip,
        probe: &Probe<AVX512>,
        hits: &mut HitWriter,
    ) {
        #[cfg(target_arch = "x86_64")]
        if AVX512 {
            // SAFETY: a `Probe<true>` is made only by the search compiled
            // for AVX-512, which runs after checking that the CPU has
            // AVX-512F, BMI2 and POPCNT.
            #[allow(unsafe_code)]
            unsafe {
                super::avx512::scan::<FORWARD, SHIFTED, K, AVX512>(probe, homes, strip, hits);
            }
            return;
        }
        let mut first = strip.start;
        loop {
            let limit = lane_limit(strip.end.saturating_sub(first) as usize);
            let group = probe.group::<SHIFTED>(first as usize);
            for home in homes {
                let mut mask = probe.close_lanes::<SHIFTED>(home, &group, strip.shift_yz) & limit;
                if FORWARD {
                    // Lanes up to the home bead's own.
                    let skip = (home.index + 1).saturating_sub(first).min(LANES as u32);
                    mask &= usize::MAX << skip;
                }
                let tag = Tag::new(home.bead, packed::from_home(strip.cells, home.offset));
                hits.push_lanes(first, mask, tag);
            }
            first += LANES as u32;
            if first >= strip.end {
                break;
            }
        }
    }

    /// The half-list entries of the kept candidates: in input coordinates
    /// `s = p + ⌊s⌋` the image is the strip shift plus the ghost's x shift
    /// plus `⌊s_a⌋ − ⌊s_b⌋` (the entries' offsets; the home bead's part is
    /// in the tag), negated if the pair is stored the other way round. Branch-free: which bead has the lower
    /// index is a coin toss, a branch on it mispredicts half the time.
    fn convert(&self, hits: &Hits, pairs: &mut Vec<NeighborPair>) {
        let n = hits.len;
        let (partner, tag) = (&hits.partner[..n], &hits.tag[..n]);
        let entry = &self.entry[..];
        pairs.clear();
        pairs.extend(partner.iter().zip(tag).map(|(&partner, tag)| {
            let ((i, from_home), to) = (tag.get(), entry[partner as usize]);
            let j = to.bead;
            NeighborPair {
                i: i.min(j),
                j: i.max(j),
                image: packed::image(from_home, to.offset, i > j),
            }
        }));
    }
}

/// Neighbour of cell `c` at `offset` along an axis of `m` cells, and the
/// image shift (−1, 0, +1) that brings it next to `c`.
fn step(c: usize, offset: i8, m: usize) -> (usize, i8) {
    let n = c as isize + offset as isize;
    if n < 0 {
        ((n + m as isize) as usize, -1)
    } else if n as usize >= m {
        (n as usize - m, 1)
    } else {
        (n as usize, 0)
    }
}

#[cfg(test)]
mod tests {
    use glam::DVec3;
    use isopack_core::Cell;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::{Bins, Probe, SearchScratch};
    use crate::NeighborPair;

    /// The code paths of the search this CPU can run: the portable code,
    /// the same compiled for AVX2, and the AVX-512 build with its
    /// intrinsics scan, where available.
    fn paths() -> Vec<&'static str> {
        let mut paths = vec!["portable"];
        #[cfg(target_arch = "x86_64")]
        for (path, present) in [
            ("avx2", std::arch::is_x86_feature_detected!("avx2")),
            (
                "avx512",
                std::arch::is_x86_feature_detected!("avx512f")
                    && std::arch::is_x86_feature_detected!("bmi2")
                    && std::arch::is_x86_feature_detected!("popcnt"),
            ),
        ] {
            if present {
                paths.push(path);
            }
        }
        paths
    }

    /// The pairs found by one code path, as sorted `(i, j, image)`.
    fn found(bins: &Bins, lengths: DVec3, range: f64, path: &str) -> Vec<(u32, u32, [i8; 3])> {
        let mut found: Vec<_> = in_search_order(bins, lengths, range, path)
            .iter()
            .map(|p| (p.i, p.j, p.image))
            .collect();
        found.sort_unstable();
        found
    }

    /// The pairs found by one code path, in the order it found them.
    fn in_search_order(bins: &Bins, lengths: DVec3, range: f64, path: &str) -> Vec<NeighborPair> {
        let mut scratch = SearchScratch::default();
        let probe = Probe::new(bins, lengths, range);
        let layers = 0..bins.z_layers();
        match path {
            // SAFETY (both): `paths` lists a path only if the CPU has it.
            #[cfg(target_arch = "x86_64")]
            #[allow(unsafe_code)]
            "avx2" => unsafe { bins.search_avx2(layers, &probe, &mut scratch) },
            #[cfg(target_arch = "x86_64")]
            #[allow(unsafe_code)]
            "avx512" => unsafe { bins.search_avx512(layers, &probe, &mut scratch) },
            _ => bins.search_layers(layers, &probe, &mut scratch),
        }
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
                let found = found(&bins, lengths, range, path);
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
                    found(&bins, lengths, range, path),
                    expected,
                    "box {k}, {path}"
                );
            }
        }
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
        let portable = in_search_order(&bins, lengths, range, "portable");
        assert!(portable.len() > 500, "the test needs pairs");
        for path in paths() {
            assert_eq!(
                in_search_order(&bins, lengths, range, path),
                portable,
                "{path}"
            );
        }
    }
}
