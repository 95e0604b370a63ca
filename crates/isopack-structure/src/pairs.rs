//! Pairs of beads within a distance, through a cell grid.

use isopack_core::{DVec3, Packing};

use crate::StructureError;

/// A pair of beads `i < j` and the nearest-image vector from i to j.
pub(crate) struct Pair {
    pub i: u32,
    pub j: u32,
    pub branch: DVec3,
}

/// Selected beads: all, or those with `mask[b]`; checks the mask length.
pub(crate) fn selection(n: usize, mask: Option<&[bool]>) -> Result<Vec<bool>, StructureError> {
    match mask {
        None => Ok(vec![true; n]),
        Some(m) if m.len() == n => Ok(m.to_vec()),
        Some(m) => Err(StructureError::SelectionLength { len: m.len(), n }),
    }
}

/// Every pair of selected beads of a valid packing whose centres are at
/// most `reach` apart (real units, a), sorted by (i, j). `reach` must not exceed half the smallest
/// cell length, where the nearest image stops being unique.
///
/// Beads are binned in a grid of cells at least `reach` wide, so only the 27
/// cells around a bead are searched: O(n) for a fixed density. Small cells
/// (fewer than 3 grid cells along an axis) fall back to all pairs.
pub(crate) fn pairs_within(
    packing: &Packing,
    reach: f64,
    selected: &[bool],
) -> Result<Vec<Pair>, StructureError> {
    let lengths = packing.cell.lengths();
    let limit = 0.5 * lengths.min_element();
    if reach.is_nan() || reach > limit {
        return Err(StructureError::BeyondHalfCell {
            distance: reach,
            limit,
        });
    }
    packing.validate()?;
    let grid = Grid::new(packing, reach, selected);
    let mut pairs = Vec::new();
    let mut consider = |i: usize, j: usize| {
        let branch = packing
            .cell
            .separation(packing.beads.s[i], packing.beads.s[j]);
        if branch.length() <= reach {
            let (i, j) = (i.min(j) as u32, i.max(j) as u32);
            pairs.push(Pair { i, j, branch });
        }
    };
    match grid {
        Some(grid) => grid.for_each_candidate(&mut consider),
        None => {
            let chosen: Vec<usize> = (0..selected.len()).filter(|&b| selected[b]).collect();
            for (k, &i) in chosen.iter().enumerate() {
                for &j in &chosen[k + 1..] {
                    consider(i, j);
                }
            }
        }
    }
    pairs.sort_by_key(|p| (p.i, p.j));
    Ok(pairs)
}

/// Selected beads binned by cell, in compressed rows.
struct Grid {
    dims: [usize; 3],
    offsets: Vec<usize>,
    beads: Vec<usize>,
}

impl Grid {
    fn new(packing: &Packing, reach: f64, selected: &[bool]) -> Option<Grid> {
        let l = packing.cell.lengths().to_array();
        // Cells may be wider than `reach` (still correct): cap their number
        // near 8 per selected bead so a tiny reach cannot ask for 10¹² cells.
        let chosen = selected.iter().filter(|&&s| s).count();
        let cap = 2 * (chosen as f64).cbrt().ceil() as usize + 3;
        let dims = l.map(|la| ((la / reach).floor() as usize).min(cap));
        if dims.iter().any(|&d| d < 3) {
            return None;
        }
        let cell_of = |s: DVec3| {
            let c = [s.x, s.y, s.z];
            let k = |a: usize| ((c[a] * dims[a] as f64) as usize).min(dims[a] - 1);
            (k(0) * dims[1] + k(1)) * dims[2] + k(2)
        };
        let total = dims.iter().product::<usize>();
        let mut offsets = vec![0; total + 1];
        let chosen: Vec<usize> = (0..selected.len()).filter(|&b| selected[b]).collect();
        let cells: Vec<usize> = chosen
            .iter()
            .map(|&b| cell_of(packing.beads.s[b]))
            .collect();
        for &c in &cells {
            offsets[c + 1] += 1;
        }
        for c in 0..total {
            offsets[c + 1] += offsets[c];
        }
        let mut fill = offsets.clone();
        let mut beads = vec![0; chosen.len()];
        for (&b, &c) in chosen.iter().zip(&cells) {
            beads[fill[c]] = b;
            fill[c] += 1;
        }
        Some(Grid {
            dims,
            offsets,
            beads,
        })
    }

    fn members(&self, c: usize) -> &[usize] {
        &self.beads[self.offsets[c]..self.offsets[c + 1]]
    }

    /// Calls `f(i, j)` once for every pair of beads in neighbouring cells
    /// (27 distinct cells, since every dimension has at least 3).
    fn for_each_candidate(&self, f: &mut impl FnMut(usize, usize)) {
        let [nx, ny, nz] = self.dims;
        let wrap = |k: usize, d: isize, n: usize| (k as isize + d).rem_euclid(n as isize) as usize;
        for x in 0..nx {
            for y in 0..ny {
                for z in 0..nz {
                    let here = (x * ny + y) * nz + z;
                    for dx in -1..=1 {
                        for dy in -1..=1 {
                            for dz in -1..=1 {
                                let there =
                                    (wrap(x, dx, nx) * ny + wrap(y, dy, ny)) * nz + wrap(z, dz, nz);
                                for &i in self.members(here) {
                                    for &j in self.members(there) {
                                        if i < j {
                                            f(i, j);
                                        }
                                    }
                                }
                            }
                        }
                    }
                }
            }
        }
    }
}
