//! Linked cells in fractional coordinates with ghost layers, binned into
//! cell-ordered f32 columns for the pair search.

use std::ops::Range;

use glam::DVec3;

use crate::NeighborError;

#[cfg(target_arch = "x86_64")]
mod avx2;
#[cfg(target_arch = "x86_64")]
mod avx512;
mod lanes;
mod packed;
mod search;

pub(crate) use search::SearchScratch;

use lanes::{CHUNK, UNSURE};

/// Largest |s| accepted by the binning: far enough for beads that drifted
/// between builds, small enough that every image fits an `i8`.
const MAX_ABS_FRACTIONAL: f64 = 32.0;

/// Largest box length, in units of the range, that the f32 test resolves:
/// there its error bound reaches about half the range.
pub(crate) const MAX_LENGTH_IN_RANGES: f64 = (1u32 << 20) as f64;

/// Linked cells in fractional coordinates: a cell-sorted copy of the beads,
/// with cells at least `width` wide along each axis, and ghost cells.
///
/// The real cells `(cx, cy, cz)` sit in an extended grid of
/// `(mx + 2) × (my + 2) × (mz + 1)` cells numbered x fastest, whose border
/// cells (x = −1 and mx, y = −1 and my, z = mz) are ghost copies of the
/// real cells they are periodic images of, each entry shifted by its
/// image: every cell of a home cell's half stencil is then an ordinary
/// cell of the grid, its x-rows of three cells adjacent in memory, and the
/// search needs no shifts. Any number of cells ≥ 1 per axis is handled: with
/// one or two cells the offsets −1 and +1 reach the same real cell as
/// different ghost copies.
///
/// Coordinates are stored in real units as f32 columns (x, y, z) for the
/// 16-lane test, padded by a chunk of NaN: a chunk starts before the end
/// of the entries, so the search can always load a full chunk.
#[derive(Debug, Default, Clone)]
pub(crate) struct Bins {
    /// Real cells per axis.
    dims: [usize; 3],
    /// Start of each cell of the extended grid in the sorted columns: one
    /// entry per cell and the total.
    start: Vec<u32>,
    /// `L·(p + g)` in f32, `p = s − ⌊s⌋ ∈ [0,1)³`, `g` the ghost shift.
    x: Vec<f32>,
    y: Vec<f32>,
    z: Vec<f32>,
    /// Input index and image offset of each sorted entry.
    entry: Vec<Entry>,
    /// Scratch: per real cell, its bead count, then the next free slot.
    fill: Vec<u32>,
    /// Scratch: first slot of each real cell in `order`, and the total.
    first: Vec<u32>,
    /// Scratch: real cell of each bead, in input order.
    cell_of: Vec<u32>,
    /// Scratch: the beads of each real cell, by increasing index.
    order: Vec<u32>,
}

/// What the pair list needs of a sorted entry besides its position: one
/// load per partner in the conversion of hits to pairs (one 64-bit gather
/// lane in the AVX-512 conversion: `bead` in the low half).
#[derive(Clone, Copy, Debug, Default)]
#[repr(C)]
struct Entry {
    /// Input index of the bead.
    bead: u32,
    /// `⌊s⌋ − g`, packed by [`packed::offset`]: what the entry adds to a
    /// pair's image.
    offset: u32,
}

impl Bins {
    /// Sorts the beads into cells at least `width` wide and lays out the
    /// extended grid. At most `max(2n, 27)` real cells are made, so huge
    /// dilute boxes stay cheap (and at most `u32::MAX`, so cell indices fit
    /// a `u32`).
    pub(crate) fn bin(
        &mut self,
        lengths: DVec3,
        width: f64,
        s: &[DVec3],
    ) -> Result<(), NeighborError> {
        let max_cells = (2 * s.len()).clamp(27, u32::MAX as usize);
        self.dims = grid_dims(lengths, width, max_cells);
        let all_wrapped = self.count(s)?;
        self.sort_by_cell();
        let total = self.lay_out_grid();
        // Sorted indices, with the [`UNSURE`] flag above them, and a group
        // of lanes past the last entry must fit a `u32`.
        if total + 2 * CHUNK > UNSURE as usize {
            return Err(NeighborError::TooManyBeads { count: s.len() });
        }
        self.place_entries(lengths, s, total, all_wrapped);
        Ok(())
    }

    /// Cells between consecutive x-rows and z-layers of the extended grid.
    fn strides(&self) -> (usize, usize) {
        let ext_x = self.dims[0] + 2;
        (ext_x, ext_x * (self.dims[1] + 2))
    }

    /// The real cell of each bead (`cell_of`) and the bead count of each
    /// cell (`fill`); whether every position is in [0,1)³ already.
    fn count(&mut self, s: &[DVec3]) -> Result<bool, NeighborError> {
        let cells = self.dims.iter().product();
        self.fill.clear();
        self.fill.resize(cells, 0);
        self.cell_of.resize(s.len(), 0);
        let scale = DVec3::from_array(self.dims.map(|m| m as f64));
        let (dims, fill) = (self.dims, &mut self.fill[..]);
        let mut all_wrapped = true;
        for (bead, (&si, cell_of)) in s.iter().zip(&mut self.cell_of).enumerate() {
            let p = if is_wrapped(si) {
                si
            } else {
                check_range(bead, si)?;
                all_wrapped = false;
                wrap(si).0
            };
            let cell = cell_index(dims, p * scale);
            fill[cell] += 1;
            // cell < u32::MAX, see `bin`.
            *cell_of = cell as u32;
        }
        Ok(all_wrapped)
    }

    /// The beads of each real cell in `order`, by increasing index (a
    /// counting sort on `cell_of`), from `first[c]` on.
    fn sort_by_cell(&mut self) {
        self.first.clear();
        let mut total = 0u32;
        for count in self.fill.iter_mut() {
            self.first.push(total);
            (*count, total) = (total, total + *count);
        }
        self.first.push(total);
        self.order.resize(total as usize, 0);
        let (order, fill) = (&mut self.order[..], &mut self.fill[..]);
        for (b, &cell) in self.cell_of.iter().enumerate() {
            let slot = &mut fill[cell as usize];
            // b < n ≤ u32::MAX, checked by the caller.
            order[*slot as usize] = b as u32;
            *slot += 1;
        }
    }

    /// Fills `start` for the extended grid from the real cells' counts and
    /// returns the number of sorted entries (beads and ghost copies).
    fn lay_out_grid(&mut self) -> usize {
        self.start.clear();
        let (start, first) = (&mut self.start, &self.first[..]);
        let mut total = 0u32;
        for_each_extended_cell(self.dims, |real, _| {
            start.push(total);
            total += first[real + 1] - first[real];
        });
        start.push(total);
        total as usize
    }

    /// Writes the entries of every extended cell, each a copy of its real
    /// cell's beads (in index order) seen through the cell's shift;
    /// `all_wrapped` if every position is in [0,1)³ already. The x-rows
    /// of real cells, with their two x-ghost cells, are written from `s`;
    /// the y-ghost rows of each layer and then the z-ghost layer are
    /// contiguous runs of entries already written, copied with one
    /// coordinate shifted by a box length (in f32: two more roundings,
    /// which the f32 test's bound counts).
    fn place_entries(&mut self, lengths: DVec3, s: &[DVec3], total: usize, all_wrapped: bool) {
        for column in [&mut self.x, &mut self.y, &mut self.z] {
            // Every slot below `total` is written below: only the padding
            // needs a value (NaN is never closer than the range).
            column.resize(total + CHUNK, f32::NAN);
            column[total..].fill(f32::NAN);
        }
        self.entry.resize(total, Entry::default());
        let [mx, my, mz] = self.dims;
        let (ext_x, layer) = self.strides();
        for cz in 0..mz {
            for cy in 0..my {
                self.place_row(
                    lengths,
                    s,
                    cz * layer + (cy + 1) * ext_x,
                    (cz * my + cy) * mx,
                    all_wrapped,
                );
            }
            // Row −1 is row my − 1 seen through −L_y, row my is row 0
            // through +L_y.
            let row = |ey: usize| cz * layer + ey * ext_x;
            self.copy_block(lengths, row(my)..row(my) + ext_x, row(0), 1, -1);
            self.copy_block(lengths, row(1)..row(1) + ext_x, row(my + 1), 1, 1);
        }
        // Layer mz is layer 0 through +L_z.
        self.copy_block(lengths, 0..layer, mz * layer, 2, 1);
    }

    /// Writes the real cells of the x-row whose ghost cell −1 is extended
    /// cell `row` and whose first real cell is `first_real`, and its two
    /// ghost cells, from the positions `s`.
    fn place_row(
        &mut self,
        lengths: DVec3,
        s: &[DVec3],
        row: usize,
        first_real: usize,
        all_wrapped: bool,
    ) {
        let mx = self.dims[0];
        let beads = |real: usize| self.first[real] as usize..self.first[real + 1] as usize;
        let (first, last) = (beads(first_real).start, beads(first_real + mx - 1));
        let slot = |cell: usize| self.start[cell] as usize;
        // Ghost −1 (the last real cell through −L_x), the real cells, ghost
        // +1 (the first real cell through +L_x).
        let runs = [
            (last.clone(), slot(row), -1),
            (first..last.end, slot(row + 1), 0),
            (beads(first_real), slot(row + mx + 1), 1),
        ];
        for (beads, to, gx) in runs {
            self.place_beads(lengths, s, beads, to, [gx, 0, 0], all_wrapped);
        }
    }

    /// Writes the beads `order[beads]` from slot `to` on, seen through the
    /// shift `shift`.
    #[inline(always)]
    fn place_beads(
        &mut self,
        lengths: DVec3,
        s: &[DVec3],
        beads: Range<usize>,
        to: usize,
        shift: [i8; 3],
        all_wrapped: bool,
    ) {
        let g = DVec3::from_array(shift.map(f64::from));
        let ghost_offset = packed::ghost_offset(shift);
        let order = &self.order[beads];
        // Plain slices of one length, so one bounds check serves a bead.
        let end = to + order.len();
        let (x, y, z) = (
            &mut self.x[to..end],
            &mut self.y[to..end],
            &mut self.z[to..end],
        );
        let entry = &mut self.entry[to..end];
        for (k, &b) in order.iter().enumerate() {
            let si = s[b as usize];
            // `all_wrapped` is the same for every bead: the usual case skips
            // the test.
            let (p, offset) = if all_wrapped || is_wrapped(si) {
                (si, ghost_offset)
            } else {
                let (p, floor) = wrap(si);
                let [gx, gy, gz] = shift;
                let offset = [floor[0] - gx, floor[1] - gy, floor[2] - gz, 0];
                (p, packed::offset(offset))
            };
            let r = lengths * (p + g);
            (x[k], y[k], z[k]) = (r.x as f32, r.y as f32, r.z as f32);
            entry[k] = Entry { bead: b, offset };
        }
    }

    /// Copies the entries of the extended cells `cells` to those from cell
    /// `to` on (the same real cells), seen through a further shift `g`
    /// along `axis`.
    fn copy_block(&mut self, lengths: DVec3, cells: Range<usize>, to: usize, axis: usize, g: i8) {
        let from = self.start[cells.start] as usize..self.start[cells.end] as usize;
        let to = self.start[to] as usize;
        for column in [&mut self.x, &mut self.y, &mut self.z] {
            column.copy_within(from.clone(), to);
        }
        self.entry.copy_within(from.clone(), to);
        let length = lengths[axis] as f32 * f32::from(g);
        let column = match axis {
            0 => &mut self.x,
            1 => &mut self.y,
            _ => &mut self.z,
        };
        for c in &mut column[to..to + from.len()] {
            *c += length;
        }
        let mut shift = [0i8; 3];
        shift[axis] = g;
        let (plus, minus) = (packed::ghost_offset(shift), packed::ghost_offset([0; 3]));
        for e in &mut self.entry[to..to + from.len()] {
            // Each byte stays within 7..=73: modulo 2³² this is the
            // bytewise sum.
            e.offset = e.offset.wrapping_add(plus).wrapping_sub(minus);
        }
    }
}

/// Calls `visit(real, shift)` for each cell of the extended grid in memory
/// order (x fastest): the real cell it copies and the image shift of the
/// copy. (Loops, not an iterator: an iterator kept the shift in its state
/// on the stack, and reloading it stalled every cell.)
#[inline(always)]
fn for_each_extended_cell([mx, my, mz]: [usize; 3], mut visit: impl FnMut(usize, [i8; 3])) {
    for ez in 0..=mz as isize {
        let (rz, gz) = periodic(ez, mz);
        for ey in -1..=my as isize {
            let (ry, gy) = periodic(ey, my);
            for ex in -1..=mx as isize {
                let (rx, gx) = periodic(ex, mx);
                visit((rz * my + ry) * mx + rx, [gx, gy, gz]);
            }
        }
    }
}

/// Cell `c ∈ [−1, m]` along an axis of `m` cells as a real cell and the
/// image shift (−1, 0, +1) of the copy.
fn periodic(c: isize, m: usize) -> (usize, i8) {
    if c < 0 {
        ((c + m as isize) as usize, -1)
    } else if c as usize >= m {
        (c as usize - m, 1)
    } else {
        (c as usize, 0)
    }
}

/// The cell of a bead at `p · dims` (`p ∈ [0,1)³`, so each component is
/// ≥ 0 and truncates to the cell along that axis).
#[inline]
fn cell_index([mx, my, mz]: [usize; 3], scaled: DVec3) -> usize {
    // `as u32` is cheaper than `as usize` on x86-64; the grid has fewer
    // than u32::MAX cells.
    let axis = |x: f64, m: usize| (x as u32 as usize).min(m - 1);
    (axis(scaled.z, mz) * my + axis(scaled.y, my)) * mx + axis(scaled.x, mx)
}

/// Cells per axis: as many as fit with width ≥ `width`, then halved along the
/// longest-count axis until at most `max_cells` remain (fewer, wider cells
/// stay correct).
fn grid_dims(lengths: DVec3, width: f64, max_cells: usize) -> [usize; 3] {
    // `as usize` saturates, so absurd boxes cannot overflow here.
    let mut dims = (lengths / width)
        .to_array()
        .map(|m| (m.floor() as usize).max(1));
    while dims.iter().map(|&m| m as f64).product::<f64>() > max_cells as f64 {
        let widest = (0..3).max_by_key(|&k| dims[k]).unwrap_or(0);
        dims[widest] = (dims[widest] / 2).max(1);
    }
    dims
}

/// Whether `s` lies in [0,1)³ already (the usual case): the bit patterns of
/// non-negative floats are ordered like the floats, and those of negative
/// numbers (sign bit set) and NaN lie above that of 1.0.
#[inline(always)]
fn is_wrapped(s: DVec3) -> bool {
    s.x.to_bits().max(s.y.to_bits()).max(s.z.to_bits()) < 1f64.to_bits()
}

/// The error naming the bead and axis if a coordinate of `s` is not finite
/// or out of range.
#[cold]
fn check_range(bead: usize, s: DVec3) -> Result<(), NeighborError> {
    for (axis, x) in s.to_array().into_iter().enumerate() {
        if !x.is_finite() || x.abs() > MAX_ABS_FRACTIONAL {
            return Err(NeighborError::PositionOutOfRange {
                bead,
                axis: axis + 1,
                value: x,
            });
        }
    }
    Ok(())
}

/// `s = p + ⌊s⌋` with `p ∈ [0,1)³`, the floor padded to four entries;
/// `s` is finite and within range.
#[cold]
fn wrap(s: DVec3) -> (DVec3, [i8; 4]) {
    let mut p = [0.0; 3];
    let mut floor = [0i8; 4];
    for (axis, x) in s.to_array().into_iter().enumerate() {
        (p[axis], floor[axis]) = if (0.0..1.0).contains(&x) {
            // `floor` is a library call on baseline x86-64.
            (x, 0)
        } else {
            let f = x.floor();
            let w = x - f;
            // A tiny negative x gives x − ⌊x⌋ == 1.0 in floating point.
            if w >= 1.0 {
                (0.0, f as i8 + 1)
            } else {
                (w, f as i8)
            }
        };
    }
    (DVec3::from_array(p), floor)
}
