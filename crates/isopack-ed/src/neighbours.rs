//! Symmetric neighbour lists built around per-bead shell centres, and the
//! cell grid of those centres used to rebuild one bead's list.
//!
//! Each bead owns a shell: a sphere of radius δ around the centre `c_i` where
//! its list was last built. Beads `i`, `j` are listed as neighbours of each
//! other when `|c_i − c_j| < reach`, `reach = σ₀ + 2δ`. While each bead stays
//! inside its (shrinking, see `predict::shell_exit_delay`) shell, unlisted
//! beads cannot touch, so collisions are predicted against the list only and
//! the grid is touched only when a bead leaves its shell (Smallenburg, Eur.
//! Phys. J. E 45 (2022) 22). No cell-crossing events exist.
//!
//! Centres are wrapped into the cell; a bead's position is not wrapped
//! between two of its shell exits, so the image of each listed pair is fixed
//! while both keep their centres. Each entry stores it: `j << 5 | code`, the
//! code indexing the 27 lattice shifts `(s_x L_x, s_y L_y, s_z L_z)`,
//! `s ∈ {−1, 0, 1}`, to add to `r_j − r_i`. Predictions then need no
//! nearest-image branches.

use glam::DVec3;

use crate::periodic::PeriodicBox;
use crate::EdError;

/// Bits of a list entry holding the image code.
const CODE_BITS: u32 = 5;
/// Code of the zero shift, (1 + 3 + 9) for s = (0, 0, 0).
const NO_SHIFT: u32 = 13;
/// Initial list capacity per bead (about 17 neighbours at Φ = 0.64 with a
/// 1.5σ reach); it doubles when a bead overflows.
const LIST_STRIDE: usize = 32;
/// Initial capacity of a grid cell (about 4 centres on average).
const CELL_STRIDE: usize = 16;

/// Shell centres, their grid and the neighbour lists.
#[derive(Debug, Clone)]
pub struct Neighbours {
    reach_sq: f64,
    /// The 27 image shifts by code, padded to 32 so a 5-bit code needs no
    /// bounds check.
    shifts: [DVec3; 32],
    centres: Vec<DVec3>,
    lists: Rows<u32>,
    grid: Grid,
}

/// Cells of edge ≥ reach, each holding its beads' centres contiguously (a
/// scan reads memory in order instead of chasing links).
#[derive(Debug, Clone)]
struct Grid {
    dims: [usize; 3],
    per_length: DVec3,
    cells: Rows<(DVec3, u32)>,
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
            reach_sq: reach * reach,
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
        };
        for i in 0..n {
            nb.link_stencil(pbox, i, |j| j > i);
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
    pub fn recentre(&mut self, pbox: &PeriodicBox, i: usize, centre: DVec3) {
        for k in 0..self.lists.row(i).len() {
            let j = (self.lists.row(i)[k] >> CODE_BITS) as usize;
            self.lists.remove_first(j, |&e| e >> CODE_BITS == i as u32);
        }
        self.lists.clear(i);
        self.grid.remove(i);
        self.centres[i] = centre;
        self.grid.insert(i, centre);
        self.link_stencil(pbox, i, |j| j != i);
    }

    /// Links `i` with every bead `j` of the 27 cells around it that passes
    /// `take` and whose centre lies within reach.
    fn link_stencil(&mut self, pbox: &PeriodicBox, i: usize, take: impl Fn(usize) -> bool) {
        let ci = self.centres[i];
        let home = self.grid.coords(ci);
        let dims = self.grid.dims;
        for dz in [dims[2] - 1, 0, 1] {
            for dy in [dims[1] - 1, 0, 1] {
                for dx in [dims[0] - 1, 0, 1] {
                    let cell = self.grid.index([
                        (home[0] + dx) % dims[0],
                        (home[1] + dy) % dims[1],
                        (home[2] + dz) % dims[2],
                    ]);
                    for &(cj, j) in self.grid.cells.row(cell) {
                        let raw = cj - ci;
                        let d = pbox.nearest_image(raw);
                        if d.length_squared() < self.reach_sq && take(j as usize) {
                            let code = image_code(d - raw, pbox.lengths());
                            self.lists.push(i, j << CODE_BITS | code);
                            self.lists
                                .push(j as usize, (i as u32) << CODE_BITS | (2 * NO_SHIFT - code));
                        }
                    }
                }
            }
        }
    }
}

/// Code of a shift that is a sum of −L, 0 or +L per axis.
fn image_code(shift: DVec3, l: DVec3) -> u32 {
    let digit = |s: f64, l: f64| {
        if s > 0.5 * l {
            2
        } else if s < -0.5 * l {
            0
        } else {
            1
        }
    };
    digit(shift.x, l.x) + 3 * digit(shift.y, l.y) + 9 * digit(shift.z, l.z)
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
        self.cells.push(cell, (c, i as u32));
        self.cell_of[i] = cell as u32;
    }

    fn remove(&mut self, i: usize) {
        self.cells
            .remove_first(self.cell_of[i] as usize, |&(_, b)| b == i as u32);
    }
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

    fn push(&mut self, r: usize, x: T) {
        if self.len[r] as usize == self.stride {
            self.grow();
        }
        self.data[r * self.stride + self.len[r] as usize] = x;
        self.len[r] += 1;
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
