//! The CSR assembly: one stable counting sort of the found pairs by `i`.
//! Linear time and branch-free; within a row the pairs keep the order the
//! search found them in (deterministic: the same positions and box give
//! the same order).

use crate::NeighborPair;

/// `found` (the pairs of each slab, taken in slab order) sorted into rows
/// by `i` in `out`, with `rows` the `n + 1` row starts; `next` is scratch.
pub(crate) fn sort_into_rows<'a>(
    found: impl Iterator<Item = &'a [NeighborPair]> + Clone,
    n: usize,
    rows: &mut Vec<u32>,
    next: &mut Vec<u32>,
    out: &mut Vec<NeighborPair>,
) {
    rows.clear();
    rows.resize(n + 1, 0);
    // A plain slice, so its pointer stays in a register.
    let counts = &mut rows[..];
    for pair in found.clone().flatten() {
        counts[pair.i as usize] += 1;
    }
    let mut total = 0u32;
    for start in counts.iter_mut() {
        (*start, total) = (total, total + *start);
    }
    next.clear();
    next.extend_from_slice(rows);
    const BLANK: NeighborPair = NeighborPair {
        i: 0,
        j: 0,
        image: [0; 3],
    };
    out.resize(total as usize, BLANK);
    let (out, next) = (&mut out[..], &mut next[..]);
    for &pair in found.flatten() {
        let slot = &mut next[pair.i as usize];
        out[*slot as usize] = pair;
        *slot += 1;
    }
}
