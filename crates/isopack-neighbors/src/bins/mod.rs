use glam::DVec3;

use crate::NeighborError;

#[cfg(target_arch = "x86_64")]
mod avx512;
mod lanes;
mod packed;
mod search;

pub(crate) use search::SearchScratch;

/// Largest |s| accepted by the binning: far enough for beads that drifted
/// between builds, small enough that every image fits an `i8`.
const MAX_ABS_FRACTIONAL: f64 = 32.0;

/// Linked cells in fractional coordinates: a cell-sorted copy of the beads,
/// with cells at least `width` wide along each axis.
///
/// Cells are numbered x fastest. Each x-row of cells is stored with a ghost
/// cell at both ends (a copy of the last cell seen through the shift −1
/// before the row, of the first cell seen through +1 after it), so the
/// x-neighbours −1, 0, +1 of any cell are three cells adjacent in memory:
/// the search never splits a strip at a periodic boundary. Any number of
/// cells ≥ 1 per axis is handled: with one or two cells the offsets −1 and
/// +1 reach the same cell through different images, which the shifts keep
/// apart.
///
/// Positions are stored as columns (x, y, z and the ghost's x shift), padded
/// with a group of [`lanes::LANES`] entries: a strip starts at most at the
/// end of the sorted entries, so the search can always load a full group.
#[derive(Debug, Default, Clone)]
pub(crate) struct Bins {
    dims: [usize; 3],
    /// Start of each cell of the extended rows in the sorted columns:
    /// rows × (mx + 2) + 1 entries.
    start: Vec<u32>,
    /// Wrapped fractional position `p = s − ⌊s⌋ ∈ [0,1)³`, in cell order.
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
    /// Shift along x of a ghost copy (−1 or +1), 0 for the bead itself.
    shift_x: Vec<f64>,
    /// Input index and image offset of each sorted entry.
    entry: Vec<Entry>,
    /// Scratch: per real cell, its bead count, then the next free slot.
    fill: Vec<u32>,
    /// Scratch: real cell of each bead, in input order.
    cell_of: Vec<u32>,
    /// Scratch: the bead in each slot of a real cell.
    order: Vec<u32>,
}

/// What the pair list needs of a sorted entry besides its position: one
/// load per partner in the conversion of hits to pairs.
#[derive(Clone, Copy, Debug, Default)]
struct Entry {
    /// Input index of the bead.
    bead: u32,
    /// `⌊s⌋ − (shift_x, 0, 0)`, packed by [`packed::offset`]: what the
    /// entry adds to a pair's image ([`packed::ZERO_OFFSET`] for real
    /// copies when the caller wrapped).
    offset: u32,
}

impl Bins {
    /// Sorts the beads into cells at least `width` wide. At most
    /// `max(2n, 27)` cells are made, so huge dilute boxes stay cheap (and
    /// at most `u32::MAX`, so cell indices fit a `u32`).
    pub(crate) fn bin(
        &mut self,
        lengths: DVec3,
        width: f64,
        s: &[DVec3],
    ) -> Result<(), NeighborError> {
        let max_cells = (2 * s.len()).clamp(27, u32::MAX as usize);
        self.dims = grid_dims(lengths, width, max_cells);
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
            // cell < u32::MAX, see above.
            *cell_of = cell as u32;
        }
        let total = self.lay_out_rows();
        self.place_beads(s, total, all_wrapped);
        self.copy_ghosts();
        Ok(())
    }

    /// Fills `start` from the bead count of each cell (in `fill`), turns
    /// `fill` into the first slot of each real cell, and returns the number
    /// of sorted entries (beads and ghost copies).
    fn lay_out_rows(&mut self) -> usize {
        let mx = self.dims[0];
        self.start.clear();
        let mut total = 0u32;
        for row in self.fill.chunks_exact_mut(mx) {
            // Ghost of the last cell, the cells, ghost of the first cell.
            let ghosts = (row[mx - 1], row[0]);
            self.start.push(total);
            total += ghosts.0;
            for count in row.iter_mut() {
                self.start.push(total);
                (*count, total) = (total, total + *count);
            }
            self.start.push(total);
            total += ghosts.1;
        }
        self.start.push(total);
        total as usize
    }

    /// Writes every bead to the next free slot of its cell, in input order
    /// (so the beads of a cell are sorted by index); `all_wrapped` if every
    /// position is in [0,1)³ already. Only the bead index is
    /// scattered (`order`, small enough for the L1 cache); the columns are
    /// then written in slot order, gathering the positions.
    fn place_beads(&mut self, s: &[DVec3], total: usize, all_wrapped: bool) {
        let padded = total + lanes::LANES;
        // Every slot below `total` is written here or by `copy_ghosts`:
        // only the padding needs a value (never closer than the range).
        for column in [&mut self.x, &mut self.y, &mut self.z, &mut self.shift_x] {
            column.resize(padded, f64::NAN);
            column[total..].fill(f64::NAN);
        }
        self.entry.resize(padded, Entry::default());
        self.order.resize(total, 0);
        let (order, fill) = (&mut self.order[..], &mut self.fill[..]);
        for (b, &cell) in self.cell_of.iter().enumerate() {
            let slot = &mut fill[cell as usize];
            // b < n ≤ u32::MAX, checked by the caller.
            order[*slot as usize] = b as u32;
            *slot += 1;
        }
        // Plain slices, so the column pointers stay in registers.
        let (x, y, z) = (&mut self.x[..], &mut self.y[..], &mut self.z[..]);
        let (shift_x, entry) = (&mut self.shift_x[..], &mut self.entry[..]);
        let ext = self.dims[0] + 2;
        // The real cells of a row, between its two ghost cells.
        for row in self.start.windows(ext + 1).step_by(ext) {
            for slot in row[1] as usize..row[ext - 1] as usize {
                let b = order[slot];
                let si = s[b as usize];
                // `all_wrapped` is the same for every bead: the usual case
                // skips the test.
                let (p, offset) = if all_wrapped || is_wrapped(si) {
                    (si, packed::ZERO_OFFSET)
                } else {
                    let (p, floor) = wrap(si);
                    (p, packed::offset(floor))
                };
                (x[slot], y[slot], z[slot], shift_x[slot]) = (p.x, p.y, p.z, 0.0);
                entry[slot] = Entry { bead: b, offset };
            }
        }
    }

    /// Copies the last cell of each row before the row (shift −1) and the
    /// first after it (shift +1).
    fn copy_ghosts(&mut self) {
        let ext = self.dims[0] + 2;
        // Plain slices, made once: cells hold about two beads.
        let (x, y, z) = (&mut self.x[..], &mut self.y[..], &mut self.z[..]);
        let (entry, shift_x) = (&mut self.entry[..], &mut self.shift_x[..]);
        for row in self.start.windows(ext + 1).step_by(ext) {
            let (first, last) = (row[1]..row[2], row[ext - 2]..row[ext - 1]);
            for (from, to, shift) in [(last, row[0], -1i8), (first, row[ext - 1], 1)] {
                for (from, to) in (from.start as usize..from.end as usize).zip(to as usize..) {
                    (x[to], y[to], z[to]) = (x[from], y[from], z[from]);
                    shift_x[to] = f64::from(shift);
                    let Entry { bead, offset } = entry[from];
                    // The biased x byte stays within 7..=73: no carry.
                    let offset = offset.wrapping_add_signed(-i32::from(shift));
                    entry[to] = Entry { bead, offset };
                }
            }
        }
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
