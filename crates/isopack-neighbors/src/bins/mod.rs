use glam::DVec3;

use crate::counting::counting_sort;
use crate::NeighborError;

mod search;

pub(crate) use search::SearchScratch;

/// Largest |s| accepted by the binning: far enough for beads that drifted
/// between builds, small enough that every image fits an `i8`.
const MAX_ABS_FRACTIONAL: f64 = 32.0;

/// Linked cells in fractional coordinates: the beads sorted by cell, with
/// cells at least `width` wide along each axis.
///
/// Cells are re-dimensioned at every binning from the current box lengths.
/// Any number of cells ≥ 1 per axis is handled: with one or two cells the
/// stencil offsets −1 and +1 reach the same cell through different images,
/// which the image shift keeps apart.
#[derive(Debug, Default, Clone)]
pub(crate) struct Bins {
    dims: [usize; 3],
    /// Run start of each cell in the sorted arrays (cells + 1 entries).
    cell_start: Vec<u32>,
    /// Wrapped fractional position `p = s − ⌊s⌋ ∈ [0,1)³`, in cell order.
    pos: Vec<DVec3>,
    /// Input index of each sorted bead.
    bead: Vec<u32>,
    /// `⌊s⌋` of each sorted bead (all zero when the caller wrapped).
    floor: Vec<[i8; 3]>,
    /// Scratch: cell of each bead, in input order.
    cell_of: Vec<usize>,
    /// Scratch: wrapped position and floor of each bead, in input order.
    wrapped: Vec<(DVec3, [i8; 3])>,
    /// Scratch of the pair search: x-neighbour runs of each cell column.
    x_pieces: Vec<search::XPieces>,
}

impl Bins {
    /// Sorts the beads into cells at least `width` wide. At most
    /// `max(2n, 27)` cells are made, so huge dilute boxes stay cheap.
    pub(crate) fn bin(
        &mut self,
        lengths: DVec3,
        width: f64,
        s: &[DVec3],
    ) -> Result<(), NeighborError> {
        self.dims = grid_dims(lengths, width, (2 * s.len()).max(27));
        self.cell_of.clear();
        self.wrapped.clear();
        for (bead, &si) in s.iter().enumerate() {
            let (p, floor) = wrap_checked(bead, si)?;
            self.cell_of.push(self.cell_index(p));
            self.wrapped.push((p, floor));
        }
        let n = s.len();
        self.pos.resize(n, DVec3::ZERO);
        self.bead.resize(n, 0);
        self.floor.resize(n, [0; 3]);
        let cells = self.dims.iter().product();
        let (pos, bead, floor, wrapped) = (
            &mut self.pos,
            &mut self.bead,
            &mut self.floor,
            &self.wrapped,
        );
        counting_sort(
            self.cell_of.iter().copied().enumerate(),
            |&(_, cell)| cell,
            cells,
            &mut self.cell_start,
            |(b, _), slot| {
                pos[slot] = wrapped[b].0;
                floor[slot] = wrapped[b].1;
                // b < n ≤ u32::MAX, checked by the caller.
                bead[slot] = b as u32;
            },
        );
        Ok(())
    }

    fn cell_index(&self, p: DVec3) -> usize {
        let [mx, my, mz] = self.dims;
        let axis = |x: f64, m: usize| ((x * m as f64) as usize).min(m - 1);
        (axis(p.z, mz) * my + axis(p.y, my)) * mx + axis(p.x, mx)
    }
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

/// `s = p + ⌊s⌋` with `p ∈ [0,1)³`, or the error naming the bead and axis.
fn wrap_checked(bead: usize, s: DVec3) -> Result<(DVec3, [i8; 3]), NeighborError> {
    let mut p = [0.0; 3];
    let mut floor = [0i8; 3];
    for (axis, x) in s.to_array().into_iter().enumerate() {
        if !x.is_finite() || x.abs() > MAX_ABS_FRACTIONAL {
            return Err(NeighborError::PositionOutOfRange {
                bead,
                axis: axis + 1,
                value: x,
            });
        }
        (p[axis], floor[axis]) = if (0.0..1.0).contains(&x) {
            // The usual case, and `floor` is a library call on baseline x86-64.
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
    Ok((DVec3::from_array(p), floor))
}
