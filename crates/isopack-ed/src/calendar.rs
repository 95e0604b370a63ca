//! Event calendar holding exactly one event time per bead: Paul's bucketed
//! queue (G. Paul, J. Comput. Phys. 221 (2007) 615), O(1) per operation.
//!
//! Time is cut into buckets of width Δ from an origin. Events of the current
//! bucket sit in a small indexed binary heap; events of the next `M − 1`
//! buckets sit unsorted in one doubly linked list per bucket; later events
//! (and events at +∞) sit in an unsorted overflow list, redistributed each
//! time the window has moved by `M` buckets. Δ is chosen at each
//! [`Calendar::rebuild`] so that a bucket holds about two events.
//!
//! Ties are broken by bead index, so the order of events is a function of
//! the times only (determinism).

/// End of a list.
const NONE: u32 = u32::MAX;
/// Location of a bead held in the heap of the current bucket.
const IN_HEAP: u32 = u32::MAX;
/// Location of a bead held in the overflow list.
const IN_OVERFLOW: u32 = u32::MAX - 1;
/// Buckets per bead in the window (a power of two times n, rounded up).
const BUCKETS_PER_BEAD: usize = 4;
/// Target number of events per bucket.
const EVENTS_PER_BUCKET: f64 = 2.0;

/// One pending event time per bead, ordered.
#[derive(Debug, Clone)]
pub struct Calendar {
    /// Per bead, together: an update touches one cache line per bead.
    entries: Vec<Entry>,
    /// Head of each bucket list (`M` of them).
    heads: Vec<u32>,
    overflow: u32,
    /// Events in the bucket lists (not the heap, not the overflow).
    in_lists: usize,
    /// Heap of `(time, bead)` of the current bucket.
    heap: Vec<(f64, u32)>,
    origin: f64,
    inv_width: f64,
    /// Absolute number of the current bucket.
    current: u64,
    /// Bucket at which the overflow list is next redistributed.
    redistribute_at: u64,
}

/// A bead's event time and where it is held.
#[derive(Debug, Clone, Copy)]
struct Entry {
    time: f64,
    /// `IN_HEAP`, `IN_OVERFLOW` or the bucket slot holding the bead.
    location: u32,
    /// Neighbours in its bucket or overflow list.
    next: u32,
    prev: u32,
    /// Position in `heap` while in the heap.
    slot: u32,
}

impl Calendar {
    /// A calendar for `n` beads, every event at `+∞`.
    pub fn new(n: usize) -> Self {
        let mut c = Calendar {
            entries: vec![
                Entry {
                    time: f64::INFINITY,
                    location: IN_OVERFLOW,
                    next: NONE,
                    prev: NONE,
                    slot: 0,
                };
                n
            ],
            heads: vec![NONE; (BUCKETS_PER_BEAD * n).next_power_of_two()],
            overflow: NONE,
            in_lists: 0,
            heap: Vec::with_capacity(n),
            origin: 0.0,
            inv_width: 1.0,
            current: 0,
            redistribute_at: 0,
        };
        c.rebuild(&vec![f64::INFINITY; n], 0.0);
        c
    }

    /// Replaces every event time by `times` (bead order) with the window
    /// starting at `now`, and re-chooses the bucket width from them.
    pub fn rebuild(&mut self, times: &[f64], now: f64) {
        let (sum, count) = times
            .iter()
            .filter(|t| t.is_finite())
            .fold((0.0, 0usize), |(s, c), t| (s + (t - now), c + 1));
        let mean_delay = sum / count.max(1) as f64;
        let width = EVENTS_PER_BUCKET * mean_delay / times.len() as f64;
        self.inv_width = if width > 0.0 { 1.0 / width } else { 1.0 };
        self.origin = now;
        self.current = 0;
        self.redistribute_at = self.heads.len() as u64;
        self.heads.iter_mut().for_each(|h| *h = NONE);
        self.overflow = NONE;
        self.in_lists = 0;
        self.heap.clear();
        for (bead, &t) in times.iter().enumerate() {
            self.insert(bead, t);
        }
    }

    /// Bead with the earliest event and its time; `+∞` if no bead has a
    /// finite event (`None` only for zero beads).
    pub fn first(&mut self) -> Option<(usize, f64)> {
        loop {
            if let Some(&(t, b)) = self.heap.first() {
                return Some((b as usize, t));
            }
            if self.in_lists == 0 {
                if !self.jump_to_overflow() {
                    return (self.overflow != NONE)
                        .then_some((self.overflow as usize, f64::INFINITY));
                }
                continue;
            }
            self.current += 1;
            if self.current >= self.redistribute_at {
                self.redistribute();
            }
            self.load_current_bucket();
        }
    }

    /// Schedules bead `bead`'s single event at `t`, replacing its previous one.
    #[inline]
    pub fn set(&mut self, bead: usize, t: f64) {
        self.remove(bead);
        self.insert(bead, t);
    }

    #[inline]
    fn bucket_of(&self, t: f64) -> u64 {
        // Saturates at u64::MAX for +∞ and huge delays.
        ((t - self.origin) * self.inv_width).max(0.0) as u64
    }

    #[inline]
    fn insert(&mut self, bead: usize, t: f64) {
        self.entries[bead].time = t;
        let k = self.bucket_of(t);
        if k <= self.current {
            self.heap_push(bead, t);
        } else if k < self.current + self.heads.len() as u64 {
            let s = (k as usize) & (self.heads.len() - 1);
            let h = self.heads[s];
            self.link(bead, h, s as u32);
            self.heads[s] = bead as u32;
            self.in_lists += 1;
        } else {
            let h = self.overflow;
            self.link(bead, h, IN_OVERFLOW);
            self.overflow = bead as u32;
        }
    }

    #[inline]
    fn link(&mut self, bead: usize, head: u32, location: u32) {
        self.entries[bead].next = head;
        self.entries[bead].prev = NONE;
        if head != NONE {
            self.entries[head as usize].prev = bead as u32;
        }
        self.entries[bead].location = location;
    }

    #[inline]
    fn remove(&mut self, bead: usize) {
        let loc = self.entries[bead].location;
        if loc == IN_HEAP {
            self.heap_remove(bead);
            return;
        }
        let (p, nx) = (self.entries[bead].prev, self.entries[bead].next);
        if p != NONE {
            self.entries[p as usize].next = nx;
        } else if loc == IN_OVERFLOW {
            self.overflow = nx;
        } else {
            self.heads[loc as usize] = nx;
        }
        if nx != NONE {
            self.entries[nx as usize].prev = p;
        }
        if loc != IN_OVERFLOW {
            self.in_lists -= 1;
        }
    }

    fn load_current_bucket(&mut self) {
        let s = (self.current as usize) & (self.heads.len() - 1);
        let mut b = std::mem::replace(&mut self.heads[s], NONE);
        while b != NONE {
            let nx = self.entries[b as usize].next;
            self.in_lists -= 1;
            self.heap_push(b as usize, self.entries[b as usize].time);
            b = nx;
        }
    }

    /// Moves every overflow event now inside the window to its bucket.
    fn redistribute(&mut self) {
        self.redistribute_at = self.current + self.heads.len() as u64;
        let mut b = std::mem::replace(&mut self.overflow, NONE);
        while b != NONE {
            let nx = self.entries[b as usize].next;
            self.insert(b as usize, self.entries[b as usize].time);
            b = nx;
        }
    }

    /// With the heap and the lists empty, moves the window to the earliest
    /// finite overflow event; false if there is none.
    fn jump_to_overflow(&mut self) -> bool {
        let mut earliest = f64::INFINITY;
        let mut b = self.overflow;
        while b != NONE {
            earliest = earliest.min(self.entries[b as usize].time);
            b = self.entries[b as usize].next;
        }
        if earliest == f64::INFINITY {
            return false;
        }
        self.current = self.bucket_of(earliest);
        self.redistribute();
        true
    }

    #[inline]
    fn before(a: (f64, u32), b: (f64, u32)) -> bool {
        a.0 < b.0 || (a.0 == b.0 && a.1 < b.1)
    }

    fn heap_push(&mut self, bead: usize, t: f64) {
        self.entries[bead].location = IN_HEAP;
        self.heap.push((t, bead as u32));
        self.sift_up(self.heap.len() - 1);
    }

    fn heap_remove(&mut self, bead: usize) {
        let at = self.entries[bead].slot as usize;
        let last = self.heap.len() - 1;
        self.heap.swap(at, last);
        self.heap.pop();
        if at < last {
            self.entries[self.heap[at].1 as usize].slot = at as u32;
            self.sift_up(at);
            self.sift_down(at);
        }
    }

    fn sift_up(&mut self, mut at: usize) {
        let entry = self.heap[at];
        while at > 0 {
            let parent = (at - 1) / 2;
            let p = self.heap[parent];
            if !Calendar::before(entry, p) {
                break;
            }
            self.heap[at] = p;
            self.entries[p.1 as usize].slot = at as u32;
            at = parent;
        }
        self.heap[at] = entry;
        self.entries[entry.1 as usize].slot = at as u32;
    }

    fn sift_down(&mut self, mut at: usize) {
        let entry = self.heap[at];
        let n = self.heap.len();
        loop {
            let left = 2 * at + 1;
            if left >= n {
                break;
            }
            let right = left + 1;
            let child = if right < n && Calendar::before(self.heap[right], self.heap[left]) {
                right
            } else {
                left
            };
            let c = self.heap[child];
            if !Calendar::before(c, entry) {
                break;
            }
            self.heap[at] = c;
            self.entries[c.1 as usize].slot = at as u32;
            at = child;
        }
        self.heap[at] = entry;
        self.entries[entry.1 as usize].slot = at as u32;
    }
}

#[cfg(test)]
mod tests {
    use super::Calendar;
    use proptest::prelude::*;

    /// Earliest `(time, bead)` by brute force, ties by bead.
    fn brute_first(times: &[f64]) -> (usize, f64) {
        let mut best = (0, times[0]);
        for (b, &t) in times.iter().enumerate() {
            if t < best.1 {
                best = (b, t);
            }
        }
        best
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Processing events as the engine does (pop the first, reschedule
        /// it and a random other bead later, sometimes at +∞ or far ahead)
        /// gives the same order as a brute-force minimum.
        #[test]
        fn matches_brute_force(
            n in 2usize..40,
            steps in proptest::collection::vec((0.0..1.0f64, 0usize..1000, 0u8..10), 1..300),
        ) {
            let mut times: Vec<f64> = (0..n).map(|b| 0.1 * b as f64 / n as f64).collect();
            let mut cal = Calendar::new(n);
            cal.rebuild(&times, 0.0);
            for (u, other, kind) in steps {
                let (b, t) = cal.first().unwrap();
                let expected = brute_first(&times);
                if expected.1 == f64::INFINITY {
                    // No finite event left: any bead at +∞ will do.
                    prop_assert_eq!(t, f64::INFINITY);
                    break;
                }
                prop_assert_eq!((b, t), expected);
                let later = match kind {
                    0 => f64::INFINITY,
                    1 => t + 1e3 * u,
                    _ => t + 0.05 * u,
                };
                times[b] = later;
                cal.set(b, later);
                let o = other % n;
                let t_other = t + 0.2 * u;
                times[o] = t_other;
                cal.set(o, t_other);
            }
        }
    }
}
