//! Per-pair contact state, stored in flat arrays parallel to the Verlet list,
//! and carried over neighbour-list rebuilds.

use glam::DVec3;
use isopack_contact::ContactHistory;
use isopack_core::ContactRecord;

use isopack_neighbors::NeighborPair;

/// History of a pair that is not in contact.
pub(crate) const NO_CONTACT: ContactHistory = ContactHistory {
    tangential: DVec3::ZERO,
    normal: DVec3::X,
    overlap: 0.0,
};

/// Contact data, one entry per listed pair (same order as the pair list).
#[derive(Debug, Clone, Default)]
pub(crate) struct ContactStore {
    /// Tangential force, normal and deflection at the last force evaluation.
    pub history: Vec<ContactHistory>,
    /// Elastic (Hertz) normal force N at the last force evaluation, in a²P.
    pub elastic_normal: Vec<f64>,
    /// Total normal force (elastic + viscous, clamped ≥ 0), in a²P.
    pub total_normal: Vec<f64>,
    /// Scratch: histories of touching pairs, sorted by (i, j), kept across a
    /// rebuild.
    carry: Vec<(u32, u32, ContactHistory)>,
}

impl ContactStore {
    /// Heap memory held, in bytes.
    pub fn heap_bytes(&self) -> usize {
        self.history.capacity() * size_of::<ContactHistory>()
            + (self.elastic_normal.capacity() + self.total_normal.capacity()) * size_of::<f64>()
            + self.carry.capacity() * size_of::<(u32, u32, ContactHistory)>()
    }

    /// Keeps the histories of the touching pairs of `pairs` before the list
    /// is rebuilt.
    pub fn stash(&mut self, pairs: &[NeighborPair]) {
        self.carry.clear();
        for (p, h) in pairs.iter().zip(&self.history) {
            if h.overlap > 0.0 {
                self.carry.push((p.i, p.j, *h));
            }
        }
    }

    /// Keeps the histories given by contact records (a packing being
    /// resumed); `records` must be sorted by (i, j).
    pub fn stash_records(&mut self, records: &[ContactRecord], diameter: f64) {
        self.carry.clear();
        for r in records {
            let overlap = r.overlap(diameter);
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

    /// Lays out fresh arrays for the new list `pairs` and merges the stashed
    /// histories into them, in linear time (both are sorted by (i, j)).
    /// Stashed pairs absent from the new list are dropped.
    pub fn restore(&mut self, pairs: &[NeighborPair]) {
        let len = pairs.len();
        self.history.clear();
        self.history.resize(len, NO_CONTACT);
        self.elastic_normal.clear();
        self.elastic_normal.resize(len, 0.0);
        self.total_normal.clear();
        self.total_normal.resize(len, 0.0);
        let mut k = 0;
        for &(i, j, history) in &self.carry {
            while k < len && (pairs[k].i, pairs[k].j) < (i, j) {
                k += 1;
            }
            if k < len && (pairs[k].i, pairs[k].j) == (i, j) {
                self.history[k] = history;
            }
        }
        self.carry.clear();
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

    fn touching(t: f64) -> ContactHistory {
        ContactHistory {
            tangential: DVec3::new(0.0, t, 0.0),
            normal: DVec3::X,
            overlap: 1e-4,
        }
    }

    #[test]
    fn histories_follow_their_pair_across_a_rebuild() {
        let old = [pair(0, 1), pair(0, 5), pair(2, 3), pair(4, 7)];
        let mut store = ContactStore::default();
        store.restore(&old);
        store.history[1] = touching(1.0);
        store.history[2] = touching(2.0);
        store.history[3] = touching(3.0);
        store.stash(&old);
        // (2, 3) left the list; (0, 5) and (4, 7) moved; new pairs appeared.
        let new = [pair(0, 2), pair(0, 5), pair(1, 9), pair(4, 7), pair(6, 8)];
        store.restore(&new);
        let t: Vec<f64> = store.history.iter().map(|h| h.tangential.y).collect();
        assert_eq!(t, [0.0, 1.0, 0.0, 3.0, 0.0]);
        assert_eq!(store.elastic_normal.len(), new.len());
    }
}
