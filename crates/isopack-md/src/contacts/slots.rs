//! Contact state: one slot per pair that has touched since the last
//! neighbour-list build, stored as columns (one array per component) or, for
//! the histories, as blocks of [`LANES`] slots in the layout the contact law
//! reads; one set per chunk of the contact loop; carried over list rebuilds.
//!
//! Why slots: a pair keeps its slot while it stays listed, touching or not,
//! so the contact loop updates histories in place, a block at a time, and
//! no step moves them. A pair that separates simply evaluates as apart (the
//! law then leaves it a fresh history: no force, T = 0, h = 0); a pair that
//! touches for the first time gets the next free slot. At each list build
//! the slots are laid out afresh, in list order, for the touching pairs.

use glam::DVec3;
use isopack_contact::{ContactHistory, ForceLanes, HistoryLanes, LANES};
use isopack_core::ContactRecord;

use isopack_neighbors::NeighborPair;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// History of a pair that is not in contact.
pub(super) const NO_CONTACT: ContactHistory = ContactHistory {
    tangential: DVec3::ZERO,
    normal: DVec3::X,
    overlap: 0.0,
};

/// One component per slot.
type Column = Vec<f64>;

/// Pairs of beads as columns: beads i < j and the image of j seen from i.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub(super) struct PairColumns {
    pub(super) i: Vec<u32>,
    pub(super) j: Vec<u32>,
    /// In cell lengths, per axis.
    pub(super) image: [Vec<i8>; 3],
}

impl PairColumns {
    pub(super) fn len(&self) -> usize {
        self.i.len()
    }

    fn clear(&mut self) {
        self.i.clear();
        self.j.clear();
        self.image.iter_mut().for_each(Vec::clear);
    }

    fn reserve(&mut self, len: usize) {
        self.i.reserve(len);
        self.j.reserve(len);
        self.image.iter_mut().for_each(|c| c.reserve(len));
    }

    fn push(&mut self, i: u32, j: u32, image: [i8; 3]) {
        self.i.push(i);
        self.j.push(j);
        for (column, &n) in self.image.iter_mut().zip(&image) {
            column.push(n);
        }
    }

    /// Whether every column has the same length.
    fn is_rectangular(&self) -> bool {
        let len = self.len();
        self.j.len() == len && self.image.iter().all(|c| c.len() == len)
    }

    pub(super) fn image_of(&self, k: usize) -> [i8; 3] {
        [self.image[0][k], self.image[1][k], self.image[2][k]]
    }

    fn heap_bytes(&self) -> usize {
        (self.i.capacity() + self.j.capacity()) * size_of::<u32>()
            + self.image.iter().map(Vec::capacity).sum::<usize>()
    }
}

/// An image no pair has: a candidate given a slot gets it, so that it is
/// never found touching again (127 cell lengths away).
const FAR: i8 = i8::MAX;

/// The pairs of one chunk of the list and their contact slots.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub(super) struct Contacts {
    /// The listed pairs.
    pub(super) pairs: PairColumns,
    /// Slot of each listed pair; [`Self::unslotted`] for none.
    pub(super) slot: Vec<u32>,
    /// The pairs without a slot at the list build, which the geometry pass
    /// watches for new contacts (one that gets a slot gets the image
    /// [`FAR`]), and their indices in `pairs`.
    pub(super) candidates: PairColumns,
    candidate_pair: Vec<u32>,
    /// Scratch of the geometry pass: the candidates found touching (room
    /// for every candidate, and one more).
    pub(super) new: Vec<u32>,
    /// The pairs of the slots.
    pub(super) slots: PairColumns,
    /// Histories, slot s in lane s % LANES of block s / LANES (the lanes
    /// past the last slot are scratch).
    #[serde(with = "history_blocks")]
    pub(super) history: Vec<HistoryLanes<LANES>>,
    /// Elastic (Hertz) normal force N, in a²P.
    elastic_normal: Column,
    /// Total normal force (elastic + viscous, clamped ≥ 0), in a²P.
    total_normal: Column,
}

/// A touching contact as the observables read it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Contact {
    pub i: u32,
    pub j: u32,
    pub history: ContactHistory,
    pub elastic_normal: f64,
    pub total_normal: f64,
}

impl Contacts {
    /// Listed pairs in the chunk.
    pub(super) fn pairs(&self) -> usize {
        self.slot.len()
    }

    /// Slots in use.
    pub(super) fn len(&self) -> usize {
        self.slots.len()
    }

    /// The slot index meaning "none".
    pub(super) fn unslotted(&self) -> u32 {
        u32::MAX
    }

    /// Why the chunk cannot be the state of its list `pairs` over `n`
    /// beads, if it cannot.
    fn misfit(&self, pairs: &[NeighborPair], n: usize) -> Option<String> {
        let same = |k: usize, p: &NeighborPair| {
            (self.pairs.i[k], self.pairs.j[k], self.pairs.image_of(k)) == (p.i, p.j, p.image)
        };
        let slots = self.len();
        let rectangular = [&self.pairs, &self.slots, &self.candidates]
            .iter()
            .all(|c| c.is_rectangular());
        if !rectangular || self.pairs.len() != pairs.len() || self.slot.len() != pairs.len() {
            Some("columns of unequal lengths".into())
        } else if !pairs.iter().enumerate().all(|(k, p)| same(k, p)) {
            Some("pairs differ from the list's".into())
        } else if (self.slot.iter()).any(|&s| s != self.unslotted() && s as usize >= slots) {
            Some("a pair names a slot that does not exist".into())
        } else if slots > self.history.len() * LANES
            || [&self.elastic_normal, &self.total_normal].map(Vec::len) != [slots; 2]
            || (self.slots.i.iter().chain(&self.slots.j)).any(|&b| b as usize >= n)
        {
            Some("slot columns do not fit the slots".into())
        } else if self.candidates.len() != self.candidate_pair.len()
            || self.new.len() != self.candidates.len() + 1
            || self
                .candidate_pair
                .iter()
                .any(|&k| k as usize >= pairs.len())
        {
            Some("candidate columns do not fit the pairs".into())
        } else {
            None
        }
    }

    fn heap_bytes(&self) -> usize {
        let columns = [&self.elastic_normal, &self.total_normal];
        let indices = [&self.slot, &self.candidate_pair, &self.new];
        self.pairs.heap_bytes()
            + self.candidates.heap_bytes()
            + self.slots.heap_bytes()
            + columns.map(Vec::capacity).iter().sum::<usize>() * size_of::<f64>()
            + indices.map(Vec::capacity).iter().sum::<usize>() * size_of::<u32>()
            + self.history.capacity() * size_of::<HistoryLanes<LANES>>()
    }

    /// The listed pairs `pairs` and no slots; capacity for a slot per pair,
    /// so that no evaluation allocates.
    fn relisted(&mut self, pairs: &[NeighborPair]) {
        let len = pairs.len();
        self.pairs.clear();
        self.pairs.reserve(len);
        for p in pairs {
            self.pairs.push(p.i, p.j, p.image);
        }
        self.slot.clear();
        self.slot.resize(len, self.unslotted());
        self.slots.clear();
        self.slots.reserve(len);
        for c in [&mut self.elastic_normal, &mut self.total_normal] {
            c.clear();
            c.reserve(len);
        }
        self.history.clear();
        self.history.reserve(len.div_ceil(LANES));
    }

    /// Lists the pairs still without a slot, and allowed to touch, as the
    /// candidates (after the slots of a list build are opened).
    fn watch_the_rest(&mut self, allowed: &AllowedPairs) {
        self.candidates.clear();
        self.candidate_pair.clear();
        for k in 0..self.pairs() {
            let (i, j) = (self.pairs.i[k], self.pairs.j[k]);
            if self.slot[k] == self.unslotted() && allowed.may_touch(i, j) {
                self.candidates.push(i, j, self.pairs.image_of(k));
                self.candidate_pair.push(k as u32);
            }
        }
        self.new.clear();
        self.new.resize(self.candidates.len() + 1, 0);
    }

    /// Gives chunk pair `k` the next slot, with history `h`.
    fn open(&mut self, k: usize, h: &ContactHistory) {
        let s = self.len();
        self.slot[k] = s as u32;
        let image = self.pairs.image_of(k);
        self.slots.push(self.pairs.i[k], self.pairs.j[k], image);
        if s.is_multiple_of(LANES) {
            self.history.push(HistoryLanes::default());
        }
        self.history[s / LANES].set(s % LANES, h);
        self.elastic_normal.push(0.0);
        self.total_normal.push(0.0);
    }

    /// Gives candidate `c`, found touching, a slot with a fresh history,
    /// and takes it off the watch.
    pub(super) fn open_candidate(&mut self, c: usize) {
        let k = self.candidate_pair[c] as usize;
        // A NaN position makes a watched-off candidate "touch" again; the
        // next kick reports the NaN.
        if self.slot[k] == self.unslotted() {
            self.open(k, &NO_CONTACT);
        }
        for column in &mut self.candidates.image {
            column[c] = FAR;
        }
    }

    fn history(&self, s: usize) -> ContactHistory {
        self.history[s / LANES].get(s % LANES)
    }

    /// The pairs whose last evaluation found them touching, in list order
    /// (a NaN deflection, from a NaN position, is not touching).
    pub(super) fn touching(&self) -> impl Iterator<Item = Contact> + '_ {
        (self.slot.iter())
            .filter(|&&s| s != self.unslotted() && self.history(s as usize).overlap > 0.0)
            .map(|&s| {
                let s = s as usize;
                Contact {
                    i: self.slots.i[s],
                    j: self.slots.j[s],
                    history: self.history(s),
                    elastic_normal: self.elastic_normal[s],
                    total_normal: self.total_normal[s],
                }
            })
    }

    /// Stores the first `len` lanes of a batch's normal forces at slots
    /// `start ..`.
    #[inline(always)]
    pub(super) fn store_forces(&mut self, start: usize, len: usize, force: &ForceLanes<LANES>) {
        store_lanes(&mut self.elastic_normal, start, &force.elastic_normal, len);
        store_lanes(&mut self.total_normal, start, &force.normal, len);
    }
}

/// Loads `LANES` values of `column` from `start`, `pad` past its end.
#[inline(always)]
pub(super) fn load_lanes<T: Copy>(column: &[T], start: usize, pad: T) -> [T; LANES] {
    match column.get(start..start + LANES) {
        Some(full) => full.try_into().expect("LANES long"),
        None => {
            let mut lanes = [pad; LANES];
            let rest = &column[start..];
            lanes[..rest.len()].copy_from_slice(rest);
            lanes
        }
    }
}

/// Stores the first `len` of `lanes` into `column` from `start`.
#[inline(always)]
fn store_lanes(column: &mut [f64], start: usize, lanes: &[f64; LANES], len: usize) {
    if len == LANES {
        column[start..start + LANES].copy_from_slice(lanes);
    } else {
        column[start..start + len].copy_from_slice(&lanes[..len]);
    }
}

/// The pairs that may be in contact: all, or a set (App. E's runs with only
/// the pre-existing contacts).
#[derive(Debug, Clone, Default)]
pub(crate) struct AllowedPairs(Option<Vec<(u32, u32)>>);

impl AllowedPairs {
    /// `None`: every pair; `Some(pairs)`: those, each in either order.
    pub(crate) fn new(pairs: Option<&[(u32, u32)]>) -> Self {
        AllowedPairs(pairs.map(|pairs| {
            let mut sorted: Vec<(u32, u32)> =
                pairs.iter().map(|&(i, j)| (i.min(j), i.max(j))).collect();
            sorted.sort_unstable();
            sorted.dedup();
            sorted
        }))
    }

    /// Whether pair `i < j` may touch.
    fn may_touch(&self, i: u32, j: u32) -> bool {
        self.0
            .as_ref()
            .is_none_or(|set| set.binary_search(&(i, j)).is_ok())
    }
}

/// Contact data of the whole list: one [`Contacts`] per chunk of the contact
/// loop (consecutive runs of pairs), and the scratch of a rebuild.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub(super) struct ContactStore {
    pub(super) chunks: Vec<Contacts>,
    /// Histories of touching pairs, kept across a rebuild.
    #[serde(skip)]
    carry: Vec<(u32, u32, ContactHistory)>,
    /// The pairs that may get a slot (set from the parameters, not kept
    /// by a checkpoint).
    #[serde(skip)]
    pub(super) allowed: AllowedPairs,
}

impl ContactStore {
    /// Heap memory held, in bytes.
    pub(super) fn heap_bytes(&self) -> usize {
        self.chunks.iter().map(Contacts::heap_bytes).sum::<usize>()
            + self.carry.capacity() * size_of::<(u32, u32, ContactHistory)>()
    }

    /// The touching contacts, in list order.
    pub(super) fn touching(&self) -> impl Iterator<Item = Contact> + '_ {
        self.chunks.iter().flat_map(Contacts::touching)
    }

    /// The beads of the deepest contact (for the error that reports it).
    pub(super) fn deepest_pair(&self) -> (u32, u32) {
        let mut deepest = (0, 0, f64::NEG_INFINITY);
        for chunk in &self.chunks {
            for s in 0..chunk.len() {
                let h = chunk.history(s).overlap;
                if h > deepest.2 {
                    deepest = (chunk.slots.i[s], chunk.slots.j[s], h);
                }
            }
        }
        (deepest.0, deepest.1)
    }

    /// Why the store cannot be the state of the list `pairs` over `n`
    /// beads (a checkpoint whose parts disagree), if it cannot.
    pub(super) fn misfit(&self, pairs: &[NeighborPair], n: usize) -> Option<String> {
        let listed: usize = self.chunks.iter().map(Contacts::pairs).sum();
        if listed != pairs.len() {
            return Some(format!("{listed} contact pairs for {} listed", pairs.len()));
        }
        let mut start = 0;
        for (c, chunk) in self.chunks.iter().enumerate() {
            let own = &pairs[start..start + chunk.pairs()];
            start += own.len();
            if let Some(problem) = chunk.misfit(own, n) {
                return Some(format!("chunk {c}: {problem}"));
            }
        }
        None
    }

    /// Keeps the histories of the touching pairs before the list is rebuilt.
    pub(super) fn stash(&mut self) {
        self.carry.clear();
        for c in self.chunks.iter().flat_map(Contacts::touching) {
            self.carry.push((c.i, c.j, c.history));
        }
    }

    /// Keeps the histories given by contact records (a packing being
    /// resumed), in any order.
    pub(super) fn stash_records(&mut self, records: &[ContactRecord]) {
        self.carry.clear();
        for r in records {
            let overlap = r.overlap();
            if overlap > 0.0 {
                let history = ContactHistory {
                    tangential: r.tangential,
                    normal: r.normal(),
                    overlap,
                };
                self.carry.push((r.i, r.j, history));
            }
        }
    }

    /// Lays the stashed histories onto the new list `pairs` (CSR rows by
    /// `i` starting at `rows`, in no order within a row), cut into `chunks`
    /// chunks. Each stashed contact (i, j) is looked up in row i, a few
    /// pairs (the neighbours of one bead within the list's range): time
    /// linear in the number of contacts. Stashed pairs absent from the new
    /// list, or not allowed to touch, are dropped. The chunks are laid out
    /// and their candidates listed in parallel; the stashed histories are
    /// laid on one thread.
    pub(super) fn restore(&mut self, pairs: &[NeighborPair], rows: &[u32], chunks: usize) {
        let chunk_len = pairs.len().div_ceil(chunks).max(1);
        self.chunks.resize_with(chunks, Contacts::default);
        each_chunk(&mut self.chunks, |c, contacts| {
            let first = (c * chunk_len).min(pairs.len());
            contacts.relisted(&pairs[first..(first + chunk_len).min(pairs.len())]);
        });
        for (i, j, history) in &self.carry {
            if !self.allowed.may_touch(*i, *j) {
                continue;
            }
            let i = *i as usize;
            let Some(&[start, end]) = rows.get(i..i + 2) else {
                continue;
            };
            let row = &pairs[start as usize..end as usize];
            if let Some(offset) = row.iter().position(|p| p.j == *j) {
                let k = start as usize + offset;
                self.chunks[k / chunk_len].open(k % chunk_len, history);
            }
        }
        let allowed = &self.allowed;
        each_chunk(&mut self.chunks, |_, contacts| {
            contacts.watch_the_rest(allowed)
        });
        self.carry.clear();
    }
}

/// `f(c, chunk c)` for every chunk, on the current rayon pool when there
/// are several (one per thread of the contact loop).
fn each_chunk(chunks: &mut [Contacts], f: impl Fn(usize, &mut Contacts) + Sync) {
    match chunks {
        [only] => f(0, only),
        chunks => chunks
            .par_iter_mut()
            .enumerate()
            .for_each(|(c, contacts)| f(c, contacts)),
    }
}

/// Serde of the history blocks (for checkpoints): a block as its three
/// arrays, which serde knows at the concrete width [`LANES`].
mod history_blocks {
    use isopack_contact::{HistoryLanes, LANES};
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    type Block = ([[f64; LANES]; 3], [[f64; LANES]; 3], [f64; LANES]);

    pub(super) fn serialize<S: Serializer>(
        blocks: &[HistoryLanes<LANES>],
        serializer: S,
    ) -> Result<S::Ok, S::Error> {
        let blocks: Vec<Block> = blocks
            .iter()
            .map(|b| (b.tangential, b.normal, b.overlap))
            .collect();
        blocks.serialize(serializer)
    }

    pub(super) fn deserialize<'de, D: Deserializer<'de>>(
        deserializer: D,
    ) -> Result<Vec<HistoryLanes<LANES>>, D::Error> {
        let blocks = Vec::<Block>::deserialize(deserializer)?;
        Ok(blocks
            .into_iter()
            .map(|(tangential, normal, overlap)| HistoryLanes {
                tangential,
                normal,
                overlap,
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pair(i: u32, j: u32) -> NeighborPair {
        NeighborPair {
            i,
            j,
            image: [0; 3],
        }
    }

    /// CSR row starts of `pairs` (grouped by `i`) for beads `0..n`.
    fn rows(pairs: &[NeighborPair], n: usize) -> Vec<u32> {
        (0..=n)
            .map(|i| pairs.iter().filter(|p| (p.i as usize) < i).count() as u32)
            .collect()
    }

    fn touching(t: f64) -> ContactHistory {
        ContactHistory {
            tangential: DVec3::new(0.0, t, 0.0),
            normal: DVec3::X,
            overlap: 1e-4,
        }
    }

    impl Contacts {
        fn set_history(&mut self, s: usize, h: &ContactHistory) {
            self.history[s / LANES].set(s % LANES, h);
        }
    }

    fn tangentials(store: &ContactStore) -> Vec<(u32, u32, f64)> {
        store
            .touching()
            .map(|c| (c.i, c.j, c.history.tangential.y))
            .collect()
    }

    #[test]
    fn histories_follow_their_pair_across_a_rebuild() {
        let old = [pair(0, 1), pair(0, 5), pair(2, 3), pair(4, 7)];
        let mut store = ContactStore::default();
        store.stash_records(&[]);
        store.restore(&old, &rows(&old, 8), 2);
        // Slots opened out of list order, as contacts form.
        store.chunks[1].open(1, &touching(3.0));
        store.chunks[0].open(1, &touching(1.0));
        store.chunks[1].open(0, &touching(2.0));
        store.chunks[0].open(0, &NO_CONTACT);
        assert_eq!(tangentials(&store), [(0, 5, 1.0), (2, 3, 2.0), (4, 7, 3.0)]);
        store.stash();
        // (2, 3) left the list; (0, 5) and (4, 7) moved; new pairs appeared;
        // row 0 is not sorted by j.
        let new = [pair(0, 5), pair(0, 2), pair(1, 9), pair(4, 7), pair(6, 8)];
        store.restore(&new, &rows(&new, 10), 1);
        assert_eq!(tangentials(&store), [(0, 5, 1.0), (4, 7, 3.0)]);
        let none = u32::MAX;
        assert_eq!(store.chunks[0].slot, [0, none, none, 1, none]);
        assert_eq!(store.chunks[0].slots.j, [5, 7]);
    }

    #[test]
    fn candidates_are_the_pairs_without_a_slot_until_they_get_one() {
        let pairs = [pair(0, 1), pair(0, 2), pair(1, 2), pair(3, 4)];
        let mut store = ContactStore::default();
        store.stash_records(&[ContactRecord {
            i: 0,
            j: 2,
            branch: DVec3::new(0.99, 0.0, 0.0),
            normal_force: 1.0,
            tangential: DVec3::ZERO,
        }]);
        store.restore(&pairs, &rows(&pairs, 5), 1);
        let contacts = &mut store.chunks[0];
        assert_eq!(contacts.slot, [u32::MAX, 0, u32::MAX, u32::MAX]);
        assert_eq!(contacts.candidates.j, [1, 2, 4]);
        contacts.open_candidate(1);
        assert_eq!(contacts.slot, [u32::MAX, 0, 1, u32::MAX]);
        assert_eq!(contacts.slots.i, [0, 1]);
        assert_eq!(contacts.candidates.image[0], [0, FAR, 0]);
        // Found again (a NaN): no second slot.
        contacts.open_candidate(1);
        assert_eq!(contacts.len(), 2);
    }

    #[test]
    fn a_separated_slot_is_not_touching() {
        let pairs = [pair(0, 1), pair(0, 2)];
        let mut store = ContactStore::default();
        store.restore(&pairs, &rows(&pairs, 3), 1);
        let contacts = &mut store.chunks[0];
        contacts.open(1, &touching(1.0));
        contacts.open(0, &touching(2.0));
        contacts.set_history(1, &NO_CONTACT);
        assert_eq!(tangentials(&store), [(0, 2, 1.0)]);
    }
}
