//! The CSR assembly: one stable counting sort of the found pairs by `i`.
//! Linear time and branch-free; within a row the pairs keep the order the
//! search found them in (deterministic: the same positions and box give
//! the same order). The sort scatters 4-byte pair indices (their writes
//! stay in the L1 cache) and then gathers the 12-byte pairs in row order
//! with sequential writes: scattering the pairs themselves was slower.

use crate::NeighborPair;

/// `found` sorted into rows by `i` in `out`, with `rows` the `n + 1` row
/// starts; `by_row` is scratch. Entries with `i = j`, stand-ins for
/// candidates the search rejected after listing them, are dropped.
pub(crate) fn sort_into_rows(
    found: &[NeighborPair],
    n: usize,
    rows: &mut Vec<u32>,
    by_row: &mut Vec<u32>,
    out: &mut Vec<NeighborPair>,
) {
    rows.clear();
    rows.resize(n + 1, 0);
    // Plain slices, so their pointers stay in registers.
    let counts = &mut rows[..];
    for pair in found {
        counts[pair.i as usize] += u32::from(pair.i != pair.j);
    }
    // Each start is the end of the rows before; the placement below moves
    // it to the start of the next row, so one pass of shifts restores it.
    let mut total = 0u32;
    for count in counts.iter_mut() {
        total += *count;
        *count = total;
    }
    by_row.resize(total as usize, 0);
    let by_row = &mut by_row[..];
    for (k, pair) in found.iter().enumerate().rev() {
        if pair.i == pair.j {
            // Rare, so the branch predicts well.
            continue;
        }
        let end = &mut counts[pair.i as usize];
        *end -= 1;
        // k < found.len() ≤ u32::MAX, checked by the caller.
        by_row[*end as usize] = k as u32;
    }
    out.clear();
    out.extend(by_row.iter().map(|&k| found[k as usize]));
}
