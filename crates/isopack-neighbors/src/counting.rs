//! The CSR assembly: two stable counting sorts of the found pairs, by `j`
//! and then by `i` (LSD radix on the pair of indices). Linear time,
//! branch-free (sorting each short row on its own cost a mispredicted loop
//! exit per row), and the result does not depend on the order the pairs
//! were found in. The first sort moves 4-byte pair indices, not 12-byte
//! pairs: its scattered writes stay in the L1 cache, and only the second
//! one scatters whole pairs.

use crate::NeighborPair;

/// Run starts of the pairs by `i` (`rows`) and by `j` (`columns`), for
/// indices below `n`: `n + 1` entries each, the last one the total.
pub(crate) fn row_and_column_starts(
    pairs: &[NeighborPair],
    n: usize,
    rows: &mut Vec<u32>,
    columns: &mut Vec<u32>,
) {
    for starts in [&mut *rows, &mut *columns] {
        starts.clear();
        starts.resize(n + 1, 0);
    }
    // Plain slices, so their pointers stay in registers.
    let (rows, columns) = (&mut rows[..], &mut columns[..]);
    for pair in pairs {
        rows[pair.i as usize] += 1;
        columns[pair.j as usize] += 1;
    }
    counts_to_starts(rows);
    counts_to_starts(columns);
}

/// Turns per-bucket counts into run starts: afterwards `starts[b]` is the
/// first slot of bucket `b`, and the last entry (a spare count of zero)
/// the total.
fn counts_to_starts(starts: &mut [u32]) {
    let mut total = 0u32;
    for start in starts.iter_mut() {
        (*start, total) = (total, total + *start);
    }
}

/// The indices of `pairs` ordered by `j`, stable; `next` (the column
/// starts) is advanced to the column ends.
pub(crate) fn order_by_column(pairs: &[NeighborPair], next: &mut [u32], by_j: &mut Vec<u32>) {
    by_j.resize(pairs.len(), 0);
    let by_j = &mut by_j[..];
    for (k, pair) in pairs.iter().enumerate() {
        let slot = &mut next[pair.j as usize];
        // k < pairs.len() ≤ u32::MAX, checked by the caller.
        by_j[*slot as usize] = k as u32;
        *slot += 1;
    }
}

/// `pairs` in `(i, j)` order: taken in the order `by_j`, each placed at the
/// next free slot of its row; `next` (a copy of the row starts) is
/// advanced to the row ends.
pub(crate) fn place_in_rows(
    pairs: &[NeighborPair],
    by_j: &[u32],
    next: &mut [u32],
    out: &mut Vec<NeighborPair>,
) {
    const BLANK: NeighborPair = NeighborPair {
        i: 0,
        j: 0,
        image: [0; 3],
    };
    out.resize(pairs.len(), BLANK);
    let out = &mut out[..];
    for &k in by_j {
        let pair = pairs[k as usize];
        let slot = &mut next[pair.i as usize];
        out[*slot as usize] = pair;
        *slot += 1;
    }
}
