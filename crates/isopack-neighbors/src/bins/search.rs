//! The pair search over the linked cells: a half stencil walked as x-row
//! strips, with a branch-free distance scan.

use glam::DVec3;

use super::Bins;
use crate::NeighborPair;

/// The half stencil as strips along x. With cells numbered x fastest, the 13
/// offsets `o > 0` in (z, y, x) lexicographic order are the whole x-rows
/// `(oy, oz)` below (3 cells each, contiguous in the sorted arrays unless
/// they wrap) and the single cell `+x` of the home row; with the home cell
/// they visit every unordered pair of neighbouring cells once.
const FULL_ROWS: [(i8, i8); 4] = [(-1, 1), (0, 1), (1, 1), (1, 0)];

/// Home tail (+x merged when it does not wrap), +x when it wraps, and
/// 4 full rows × at most 3 wrapped pieces.
const MAX_STRIPS: usize = 14;

/// Per-thread scratch and output of the pair search.
#[derive(Debug, Default, Clone)]
pub(crate) struct SearchScratch {
    /// Kept candidates of one home cell.
    hits: Vec<Hit>,
    /// Pairs found, `i < j`, in search order.
    pub(crate) pairs: Vec<NeighborPair>,
}

impl Bins {
    /// Number of cell layers along z, the unit of work of the search.
    pub(crate) fn z_layers(&self) -> usize {
        self.dims[2]
    }

    /// Sets up the search after a binning (the x-neighbour runs of each
    /// column of cells).
    pub(crate) fn prepare_search(&mut self) {
        let mx = self.dims[0];
        self.x_pieces.clear();
        self.x_pieces.extend((0..mx).map(|cx| XPieces::new(cx, mx)));
    }

    /// Replaces `scratch.pairs` by every pair closer than `range` (centre
    /// distance, real units) whose first member lies in the z-layers
    /// `layers`, each once, `i < j`, in no particular order. Over all
    /// layers this is every pair once. Needs [`Bins::prepare_search`].
    pub(crate) fn search(
        &self,
        layers: std::ops::Range<usize>,
        lengths: DVec3,
        range: f64,
        scratch: &mut SearchScratch,
    ) {
        let [mx, my, mz] = self.dims;
        let range2 = range * range;
        let mut strips = [Strip::EMPTY; MAX_STRIPS];
        scratch.pairs.clear();
        for cz in layers {
            for cy in 0..my {
                let rows = FULL_ROWS.map(|(oy, oz)| {
                    let (ny, wy) = step(cy, oy, my);
                    let (nz, wz) = step(cz, oz, mz);
                    ((nz * my + ny) * mx, [wy, wz])
                });
                let home_row = (cz * my + cy) * mx;
                for (cx, pieces) in self.x_pieces.iter().enumerate() {
                    let (count, home_end) = self.strips(home_row, cx, &rows, pieces, &mut strips);
                    let strips = &strips[..count];
                    self.search_home_cell(strips, home_end, lengths, range2, scratch);
                }
            }
        }
    }

    /// The strips of home cell `cx` of `home_row`: `strips[0]` is the home
    /// cell (extended by its +x neighbour when that does not wrap), then the
    /// rest of the half stencil, empty strips left out. Returns the count
    /// (0 if the home cell is empty) and the end of the home cell's run.
    fn strips(
        &self,
        home_row: usize,
        cx: usize,
        rows: &[(usize, [i8; 2]); 4],
        pieces: &XPieces,
        strips: &mut [Strip; MAX_STRIPS],
    ) -> (usize, usize) {
        let mx = self.dims[0];
        let home = home_row + cx;
        let plus_x_inside = cx + 1 < mx;
        let end_cell = home + 1 + usize::from(plus_x_inside);
        let (start, home_end) = (self.cell_start[home], self.cell_start[home + 1]);
        if start == home_end {
            return (0, 0);
        }
        strips[0] = Strip::new(start, self.cell_start[end_cell], [0; 3]);
        let mut count = 1;
        if !plus_x_inside {
            count = self.push(home_row, (0, 0, 1), [0, 0], strips, count);
        }
        for &(row, wyz) in rows {
            for &piece in &pieces.pieces[..pieces.count] {
                count = self.push(row, piece, wyz, strips, count);
            }
        }
        (count, home_end as usize)
    }

    /// Appends cells `lo..=hi` of `row` seen through shift `(wx, wy, wz)`,
    /// if any bead is in them.
    fn push(
        &self,
        row: usize,
        (lo, hi, wx): (usize, usize, i8),
        [wy, wz]: [i8; 2],
        strips: &mut [Strip; MAX_STRIPS],
        count: usize,
    ) -> usize {
        let (start, end) = (self.cell_start[row + lo], self.cell_start[row + hi + 1]);
        if start == end {
            return count;
        }
        strips[count] = Strip::new(start, end, [wx, wy, wz]);
        count + 1
    }

    /// All pairs with a bead of the home cell as first member. Each
    /// home × strip block is scanned as one flat loop and the kept pairs of
    /// all blocks are converted in one pass: with about two beads per cell,
    /// loop exits, not distances, are what costs.
    fn search_home_cell(
        &self,
        strips: &[Strip],
        home_end: usize,
        lengths: DVec3,
        range2: f64,
        scratch: &mut SearchScratch,
    ) {
        let SearchScratch { hits, pairs: out } = scratch;
        let Some(&first) = strips.first() else {
            return;
        };
        let home = Strip {
            end: home_end as u32,
            ..first
        };
        let blocks = home.len() * strips.iter().map(Strip::len).sum::<usize>();
        if hits.len() < blocks {
            hits.resize(blocks, Hit::default());
        }
        // Strip 0 is the home cell itself (and the +x cell after it): keep
        // b > a only, so each home pair is listed once.
        let mut kept = self.scan::<true>(&home, &first, 0, lengths, range2, hits, 0);
        for (id, strip) in strips.iter().enumerate().skip(1) {
            kept = self.scan::<false>(&home, strip, id, lengths, range2, hits, kept);
        }
        for hit in &hits[..kept] {
            let strip = &strips[usize::from(hit.strip)];
            out.push(self.pair(hit.a as usize, hit.b as usize, strip.cells));
        }
    }

    /// Appends to `hits[kept..]` every (a, b), `a` in `home`, `b` in
    /// `strip`, whose image is closer than the range, and returns the new
    /// count. Branch-free: each candidate is written and kept by advancing
    /// the count, and `(a, b)` steps through the block with a conditional
    /// move. Adding a zero shift is exact (x + 0 = x), so one loop serves all
    /// strips. `UPPER` keeps only b > a. With one cell along an axis a bead
    /// may meet its own image, at distance ≥ min L > range: not kept.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn scan<const UPPER: bool>(
        &self,
        home: &Strip,
        strip: &Strip,
        id: usize,
        lengths: DVec3,
        range2: f64,
        hits: &mut [Hit],
        mut kept: usize,
    ) -> usize {
        let (first, last) = (strip.start as usize, strip.end as usize - 1);
        let (mut a, mut b) = (home.start as usize, first);
        // At most MAX_STRIPS strips.
        let strip_id = id as u8;
        for _ in 0..home.len() * strip.len() {
            // Same operation order as Cell::separation: (s_j − s_i) − round(…).
            let d = self.pos[b] - self.pos[a] + strip.shift;
            let close = (lengths * d).length_squared() < range2;
            // Sorted indices < n ≤ u32::MAX (checked by the caller).
            hits[kept] = Hit {
                a: a as u32,
                b: b as u32,
                strip: strip_id,
            };
            kept += usize::from(close && (!UPPER || b > a));
            let row_done = b == last;
            a += usize::from(row_done);
            b = if row_done { first } else { b + 1 };
        }
        kept
    }

    /// The half-list entry for sorted beads `a`, `b` with cell shift `w`:
    /// in input coordinates `s = p + ⌊s⌋` the image is `w + ⌊s_a⌋ − ⌊s_b⌋`,
    /// negated if the pair is stored the other way round. Branch-free: which
    /// bead has the lower index is a coin toss, a branch on it mispredicts
    /// half the time.
    fn pair(&self, a: usize, b: usize, w: [i8; 3]) -> NeighborPair {
        let (fa, fb) = (self.floor[a], self.floor[b]);
        let (i, j) = (self.bead[a], self.bead[b]);
        let sign = if i < j { 1 } else { -1 };
        NeighborPair {
            i: i.min(j),
            j: i.max(j),
            image: std::array::from_fn(|k| sign * (w[k] + fa[k] - fb[k])),
        }
    }
}

/// A candidate pair of sorted beads and the strip it was seen through.
#[derive(Clone, Copy, Debug, Default)]
struct Hit {
    a: u32,
    b: u32,
    strip: u8,
}

/// A run of sorted beads (one cell or adjacent cells of an x-row) seen
/// through one image shift, in cells and as a fractional vector.
#[derive(Clone, Copy)]
struct Strip {
    start: u32,
    end: u32,
    cells: [i8; 3],
    shift: DVec3,
}

impl Strip {
    const EMPTY: Strip = Strip {
        start: 0,
        end: 0,
        cells: [0; 3],
        shift: DVec3::ZERO,
    };

    fn len(&self) -> usize {
        (self.end - self.start) as usize
    }

    fn new(start: u32, end: u32, cells: [i8; 3]) -> Self {
        let shift = DVec3::new(cells[0].into(), cells[1].into(), cells[2].into());
        Strip {
            start,
            end,
            cells,
            shift,
        }
    }
}

/// The x-neighbours −1, 0, +1 of cell `cx` as runs of cells adjacent in
/// memory with one shift each: one run inside the row, two at its ends,
/// three when the row has a single cell.
#[derive(Clone, Copy, Debug)]
pub(super) struct XPieces {
    pieces: [(usize, usize, i8); 3],
    count: usize,
}

impl XPieces {
    fn new(cx: usize, mx: usize) -> Self {
        let mut runs = XPieces {
            pieces: [(0, 0, 0); 3],
            count: 0,
        };
        for ox in -1..=1 {
            let (nx, wx) = step(cx, ox, mx);
            match runs.count.checked_sub(1).map(|k| &mut runs.pieces[k]) {
                Some((_, hi, w)) if *w == wx && nx == *hi + 1 => *hi = nx,
                _ => {
                    runs.pieces[runs.count] = (nx, nx, wx);
                    runs.count += 1;
                }
            }
        }
        runs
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

    use super::Bins;

    /// One or two cells along an axis (reachable only through the cell cap
    /// or wide cells): every pair within the range is found once, with the
    /// nearest image, as a brute-force scan finds it.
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
        for width in [5.0, 2.4] {
            let mut bins = Bins::default();
            bins.bin(lengths, width, &s).expect("in range");
            bins.prepare_search();
            let mut scratch = super::SearchScratch::default();
            bins.search(0..bins.z_layers(), lengths, range, &mut scratch);
            let mut found = scratch.pairs;
            found.sort_unstable_by_key(|p| (p.i, p.j));
            let mut expected = Vec::new();
            for i in 0..s.len() {
                for j in i + 1..s.len() {
                    if cell.separation(s[i], s[j]).length_squared() < range * range {
                        let image = (-(s[j] - s[i]).round()).to_array().map(|x| x as i8);
                        expected.push((i as u32, j as u32, image));
                    }
                }
            }
            assert!(expected.len() > 50, "the test needs pairs");
            let found: Vec<_> = found.iter().map(|p| (p.i, p.j, p.image)).collect();
            assert_eq!(found, expected, "cell width {width}");
        }
    }
}
