//! Symmetric neighbour lists built around per-bead shell centres, and the
//! cell grid of those centres used to rebuild one bead's list.
//!
//! Each bead owns a shell: a sphere of radius δ around the centre `c_i` where
//! its list was last built. Beads `i`, `j` are listed as neighbours of each
//! other when `|c_i − c_j| < reach`, `reach = σ₀ + 2δ` (a pair slightly
//! beyond may be listed too: the grid test runs in single precision, widened
//! so that round-off can only add pairs). While each bead stays inside its
//! (shrinking, see `predict::shell_exit_delay`) shell, unlisted beads cannot
//! touch, so collisions are predicted against the list only and the grid is
//! touched only when a bead leaves its shell (Smallenburg, Eur. Phys. J. E 45
//! (2022) 22). No cell-crossing events exist.
//!
//! Centres are wrapped into the cell; a bead's position is not wrapped
//! between two of its shell exits, so the image of each listed pair is fixed
//! while both keep their centres. Each entry stores it: `j << 5 | code`, the
//! code indexing the 27 lattice shifts `(s_x L_x, s_y L_y, s_z L_z)`,
//! `s ∈ {−1, 0, 1}`, to add to `r_j − r_i`. Predictions then need no
//! nearest-image branches.

use glam::{DVec3, Vec3};

use crate::periodic::PeriodicBox;
use crate::EdError;

/// Bits of a list entry holding the image code.
const CODE_BITS: u32 = 5;
/// Code of the zero shift, (1 + 3 + 9) for s = (0, 0, 0).
const NO_SHIFT: u32 = 13;
/// Initial list capacity per bead (about 17 neighbours at Φ = 0.64 with a
/// 1.5σ reach); it doubles when a bead overflows.
const LIST_STRIDE: usize = 32;
/// Entries collected by a stencil scan before they are linked.
const FOUND_BATCH: usize = 16;
/// Relative round-off allowance of the single-precision stencil test (f32
/// keeps about 6e-8 of the box edge per coordinate).
const F32_MARGIN: f64 = 1e-5;
/// Initial capacity of a grid cell (about 4 centres on average).
const CELL_STRIDE: usize = 16;

/// Shell centres, their grid and the neighbour lists.
#[derive(Debug, Clone)]
pub struct Neighbours {
    /// Squared reach of the stencil test in single precision, widened by
    /// `F32_MARGIN` times the longest box edge so that round-off can only
    /// list more pairs, never fewer.
    reach_sq: f32,
    /// The 27 image shifts by code, padded to 32 so a 5-bit code needs no
    /// bounds check.
    shifts: [DVec3; 32],
    centres: Vec<DVec3>,
    lists: Rows<u32>,
    grid: Grid,
    /// Scratch of `recentre`: the old list, and per bead its old image code
    /// + 1 (0: not listed), all zero between calls.
    old_list: Vec<u32>,
    old_code: Vec<u8>,
}

/// Cells of edge ≥ reach, each holding its beads' centres contiguously (a
/// scan reads memory in order instead of chasing links), in single
/// precision: 16 bytes per centre, so a cell's few centres share one cache
/// line.
#[derive(Debug, Clone)]
struct Grid {
    dims: [usize; 3],
    per_length: DVec3,
    cells: Rows<([f32; 3], u32)>,
    cell_of: Vec<u32>,
}

/// Rows of equal capacity in one allocation, each with its length; the
/// capacity doubles for all rows when one overflows (rare).
#[derive(Debug, Clone)]
struct Rows<T> {
    stride: usize,
    len: Vec<u32>,
    data: Vec<T>,
}

impl Neighbours {
    /// Lists for beads centred at `centres` (wrapped into the box) with the
    /// given reach. Needs at least three grid cells of edge ≥ `reach` along
    /// each axis, so that the 27 cells around any cell are distinct.
    pub fn build(pbox: &PeriodicBox, reach: f64, centres: &[DVec3]) -> Result<Self, EdError> {
        let l = pbox.lengths();
        let dims = [l.x, l.y, l.z].map(|li| (li / reach).floor() as usize);
        if let Some(axis) = dims.iter().position(|&d| d < 3) {
            return Err(EdError::CellTooSmall {
                axis,
                length: l[axis],
                needed: 3.0 * reach,
            });
        }
        let n = centres.len();
        let mut grid = Grid {
            dims,
            per_length: DVec3::new(dims[0] as f64, dims[1] as f64, dims[2] as f64) / l,
            cells: Rows::new(dims[0] * dims[1] * dims[2], CELL_STRIDE),
            cell_of: vec![0; n],
        };
        for (i, &c) in centres.iter().enumerate() {
            grid.insert(i, c);
        }
        let mut nb = Neighbours {
            reach_sq: (reach + F32_MARGIN * l.max_element()).powi(2) as f32,
            shifts: std::array::from_fn(|code| {
                let s = |k: usize| ((code / k) % 3) as f64 - 1.0;
                if code < 27 {
                    DVec3::new(s(1), s(3), s(9)) * l
                } else {
                    DVec3::ZERO
                }
            }),
            centres: centres.to_vec(),
            lists: Rows::new(n, LIST_STRIDE),
            grid,
            old_list: Vec::with_capacity(LIST_STRIDE),
            old_code: vec![0; n],
        };
        for i in 0..n {
            let before = nb.lists.row(i).len();
            nb.scan_stencil(pbox, i, |j| j > i);
            for k in before..nb.lists.row(i).len() {
                let e = nb.lists.row(i)[k];
                nb.lists.push((e >> CODE_BITS) as usize, reverse(i, e));
            }
        }
        Ok(nb)
    }

    /// Neighbour entries of bead `i`; decode them with [`Neighbours::entry`].
    #[inline]
    pub fn of(&self, i: usize) -> &[u32] {
        self.lists.row(i)
    }

    /// Bead index and the shift to add to `r_j − r_i` for one list entry.
    #[inline]
    pub fn entry(&self, e: u32) -> (usize, DVec3) {
        ((e >> CODE_BITS) as usize, self.shifts[(e & 31) as usize])
    }

    /// Shell centre of bead `i`.
    #[inline]
    pub fn centre(&self, i: usize) -> DVec3 {
        self.centres[i]
    }

    /// Moves bead `i`'s shell centre to `centre` (wrapped into the cell) and
    /// rebuilds its list (and its entry in the lists of old and new
    /// neighbours).
    ///
    /// The shell moves by less than its radius, so most neighbours stay, with
    /// the same image: only the pairs that appear, go or change image touch
    /// the other bead's list (each such touch is a cache miss and a scan).
    pub fn recentre(&mut self, pbox: &PeriodicBox, i: usize, centre: DVec3) {
        self.old_list.clear();
        self.old_list.extend_from_slice(self.lists.row(i));
        for &e in &self.old_list {
            self.old_code[(e >> CODE_BITS) as usize] = (e & 31) as u8 + 1;
        }
        self.lists.clear(i);
        self.grid.remove(i);
        self.centres[i] = centre;
        self.grid.insert(i, centre);
        self.scan_stencil(pbox, i, |j| j != i);
        self.update_reverse_entries(i);
    }

    /// After `i`'s list was rebuilt: adds or re-images `i` in the lists of
    /// its new or re-imaged neighbours, removes it from those of the old
    /// neighbours no longer listed, and clears `old_code`.
    fn update_reverse_entries(&mut self, i: usize) {
        let is_i = |r: &u32| r >> CODE_BITS == i as u32;
        for k in 0..self.lists.row(i).len() {
            let e = self.lists.row(i)[k];
            let j = (e >> CODE_BITS) as usize;
            let old = std::mem::take(&mut self.old_code[j]);
            if old == 0 {
                self.lists.push(j, reverse(i, e));
            } else if u32::from(old) != (e & 31) + 1 {
                self.lists.replace_first(j, is_i, reverse(i, e));
            }
        }
        for &e in &self.old_list {
            let j = (e >> CODE_BITS) as usize;
            if std::mem::take(&mut self.old_code[j]) != 0 {
                self.lists.remove_first(j, is_i);
            }
        }
    }

    /// Appends to `i`'s list every bead `j` of the 27 cells around it that
    /// passes `take` and whose centre lies within reach (not the reverse
    /// entries).
    ///
    /// The image of a cell's centres follows from the cell: a stencil cell
    /// that wraps around the box along an axis is shifted by ∓L there, so no
    /// centre needs a nearest-image test (a centre within reach, < L/3, is
    /// found with its nearest image).
    fn scan_stencil(&mut self, pbox: &PeriodicBox, i: usize, take: impl Fn(usize) -> bool) {
        let ci = self.centres[i];
        let home = self.grid.coords(ci);
        let ci = ci.as_vec3();
        let l = pbox.lengths().as_vec3();
        // Per axis: the three (cell coordinate, shift, image digit) around home.
        let axis = |a: usize| {
            let dims = self.grid.dims[a];
            [
                match home[a] {
                    0 => (dims - 1, -l[a], 0),
                    h => (h - 1, 0.0, 1),
                },
                (home[a], 0.0, 1),
                match home[a] + 1 {
                    h if h == dims => (0, l[a], 2),
                    h => (h, 0.0, 1),
                },
            ]
        };
        let (xs, ys, zs) = (axis(0), axis(1), axis(2));
        // Entries found are collected without a branch on the outcome
        // (about one centre in six is taken, at random): each is written
        // at `found`, which advances only if it is taken.
        let mut found = [0u32; FOUND_BATCH];
        let mut count = 0;
        for &(z, shift_z, digit_z) in &zs {
            for &(y, shift_y, digit_y) in &ys {
                for &(x, shift_x, digit_x) in &xs {
                    let cell = self.grid.index([x, y, z]);
                    let shift = Vec3::new(shift_x, shift_y, shift_z);
                    let code = digit_x + 3 * digit_y + 9 * digit_z;
                    for &(cj, j) in self.grid.cells.row(cell) {
                        let d = Vec3::from(cj) - ci + shift;
                        let near = (d.length_squared() < self.reach_sq) & take(j as usize);
                        found[count] = j << CODE_BITS | code;
                        count += usize::from(near);
                        if count == FOUND_BATCH {
                            self.lists.extend(i, &found);
                            count = 0;
                        }
                    }
                }
            }
        }
        self.lists.extend(i, &found[..count]);
    }
}

impl Grid {
    fn coords(&self, c: DVec3) -> [usize; 3] {
        let q = c * self.per_length;
        // Clamped: a wrapped coordinate may round to exactly L.
        let axis = |x: f64, d: usize| (x.max(0.0) as usize).min(d - 1);
        [
            axis(q.x, self.dims[0]),
            axis(q.y, self.dims[1]),
            axis(q.z, self.dims[2]),
        ]
    }

    fn index(&self, c: [usize; 3]) -> usize {
        c[0] + self.dims[0] * (c[1] + self.dims[1] * c[2])
    }

    fn insert(&mut self, i: usize, c: DVec3) {
        let cell = self.index(self.coords(c));
        self.cells.push(cell, (c.as_vec3().to_array(), i as u32));
        self.cell_of[i] = cell as u32;
    }

    fn remove(&mut self, i: usize) {
        self.cells
            .remove_first(self.cell_of[i] as usize, |&(_, b)| b == i as u32);
    }
}

/// The entry of bead `j`'s list for the pair of entry `e` of bead `i`'s list
/// (same pair, opposite shift).
fn reverse(i: usize, e: u32) -> u32 {
    (i as u32) << CODE_BITS | (2 * NO_SHIFT - (e & 31))
}

impl<T: Copy + Default> Rows<T> {
    fn new(rows: usize, stride: usize) -> Self {
        Rows {
            stride,
            len: vec![0; rows],
            data: vec![T::default(); rows * stride],
        }
    }

    #[inline]
    fn row(&self, r: usize) -> &[T] {
        let start = r * self.stride;
        &self.data[start..start + self.len[r] as usize]
    }

    fn extend(&mut self, r: usize, xs: &[T]) {
        for &x in xs {
            self.push(r, x);
        }
    }

    fn push(&mut self, r: usize, x: T) {
        if self.len[r] as usize == self.stride {
            self.grow();
        }
        self.data[r * self.stride + self.len[r] as usize] = x;
        self.len[r] += 1;
    }

    /// Replaces the first element of row `r` matching `pred`, if any, by `x`.
    fn replace_first(&mut self, r: usize, pred: impl Fn(&T) -> bool, x: T) {
        let start = r * self.stride;
        let row = &mut self.data[start..start + self.len[r] as usize];
        if let Some(y) = row.iter_mut().find(|y| pred(y)) {
            *y = x;
        }
    }

    /// Swap-removes the first element of row `r` matching `pred`, if any.
    fn remove_first(&mut self, r: usize, pred: impl Fn(&T) -> bool) {
        let start = r * self.stride;
        let len = self.len[r] as usize;
        let row = &mut self.data[start..start + len];
        if let Some(k) = row.iter().position(pred) {
            row[k] = row[len - 1];
            self.len[r] -= 1;
        }
    }

    fn clear(&mut self, r: usize) {
        self.len[r] = 0;
    }

    fn grow(&mut self) {
        let stride = 2 * self.stride;
        let mut data = vec![T::default(); self.len.len() * stride];
        for (r, &len) in self.len.iter().enumerate() {
            let len = len as usize;
            data[r * stride..r * stride + len]
                .copy_from_slice(&self.data[r * self.stride..r * self.stride + len]);
        }
        self.data = data;
        self.stride = stride;
    }
}

#[cfg(test)]
mod tests {
    use super::{Neighbours, CODE_BITS};
    use crate::periodic::PeriodicBox;
    use glam::DVec3;
    use proptest::prelude::*;

    /// Every pair within reach (nearest image, brute force) is listed both
    /// ways with the shift of its nearest image, and no entry lies beyond
    /// the reach by more than the single-precision margin.
    fn check_lists(nb: &Neighbours, pbox: &PeriodicBox, reach: f64) {
        let n = nb.centres.len();
        for i in 0..n {
            for j in 0..n {
                let raw = nb.centre(j) - nb.centre(i);
                let d = pbox.nearest_image(raw);
                let listed: Vec<DVec3> = nb
                    .of(i)
                    .iter()
                    .map(|&e| nb.entry(e))
                    .filter(|&(b, _)| b == j)
                    .map(|(_, shift)| shift)
                    .collect();
                if i != j && d.length() < reach {
                    assert_eq!(listed, vec![d - raw], "pair ({i}, {j}) at {}", d.length());
                } else {
                    assert!(listed.len() <= 1 && (i != j || listed.is_empty()));
                    assert!(listed
                        .iter()
                        .all(|&s| (raw + s).length() < reach * (1.0 + 1e-4)));
                }
            }
            assert!(nb.of(i).iter().all(|&e| nb
                .of((e >> CODE_BITS) as usize)
                .iter()
                .any(|&r| r >> CODE_BITS == i as u32)));
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(32))]

        /// Built lists and lists after random recentres (including across
        /// the box faces) match the brute-force neighbour pairs.
        #[test]
        fn lists_match_brute_force(
            centres in proptest::collection::vec((0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64), 2..120),
            moves in proptest::collection::vec((0usize..1000, -0.3..0.3f64, -0.3..0.3f64, -0.3..0.3f64), 0..40),
        ) {
            let l = DVec3::new(6.0, 5.0, 4.6);
            let pbox = PeriodicBox::new(l);
            let reach = 1.5;
            let centres: Vec<DVec3> =
                centres.iter().map(|&(x, y, z)| DVec3::new(x, y, z) * l).collect();
            let mut nb = Neighbours::build(&pbox, reach, &centres).unwrap();
            check_lists(&nb, &pbox, reach);
            for (b, dx, dy, dz) in moves {
                let i = b % centres.len();
                let moved = pbox.wrap(nb.centre(i) + DVec3::new(dx, dy, dz));
                nb.recentre(&pbox, i, moved);
            }
            check_lists(&nb, &pbox, reach);
        }
    }
}
