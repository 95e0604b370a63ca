/// Stable counting sort by a small integer key, shared by the binning (key =
/// cell) and the CSR assembly (keys = bead indices of a pair).
///
/// `items` is visited twice (count, then place), so it must yield the same
/// sequence both times. After the call `starts` holds `buckets + 1` run
/// starts, and `put(item, slot)` has been called once per item, in input
/// order, with slots increasing within each bucket.
pub(crate) fn counting_sort<T, I>(
    items: I,
    key: impl Fn(&T) -> usize,
    buckets: usize,
    starts: &mut Vec<u32>,
    mut put: impl FnMut(T, usize),
) where
    I: Iterator<Item = T> + Clone,
{
    starts.clear();
    starts.resize(buckets + 1, 0);
    for item in items.clone() {
        starts[key(&item)] += 1;
    }
    // Exclusive prefix sum: starts[b] becomes the first slot of bucket b.
    let mut total = 0u32;
    for start in starts.iter_mut() {
        let count = *start;
        *start = total;
        total += count;
    }
    // Placing advances starts[b] to the end of bucket b = start of b + 1.
    for item in items {
        let bucket = key(&item);
        let slot = starts[bucket];
        starts[bucket] += 1;
        put(item, slot as usize);
    }
    starts.copy_within(0..buckets, 1);
    starts[0] = 0;
}
