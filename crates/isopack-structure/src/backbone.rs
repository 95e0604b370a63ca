//! The force-carrying backbone and its rattlers (Sec. III E 1).

use isopack_core::Packing;
use serde::Serialize;

use crate::{StructureError, Threshold};

/// The force-carrying backbone of a packing and its rattlers
/// (Sec. III E 1).
///
/// It is the largest set of beads in which every bead has at least
/// `threshold.min_contacts()` force-carrying contacts with other beads of
/// the set — the k-core of the force-carrying contact graph. The paper's
/// iterated sweeps reach exactly this set, whatever the order of removal.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Backbone {
    /// `in_backbone[b]` is false for rattlers.
    pub in_backbone: Vec<bool>,
    /// Rattler beads, increasing.
    pub rattlers: Vec<u32>,
    /// Indices into `packing.contacts` of the force-carrying contacts
    /// between backbone beads, increasing.
    pub contacts: Vec<usize>,
    /// Number of backbone contacts of each bead (0 for rattlers): the
    /// "number of contacts" of definition I of Tables II and V.
    pub valence: Vec<u32>,
    /// Number of removal sweeps that removed at least one bead (the paper
    /// needed one, at most two).
    pub sweeps: usize,
    /// The rule used.
    pub threshold: Threshold,
}

impl Backbone {
    /// Identifies rattlers by repeated removal: a sweep removes every bead
    /// with fewer than `min_contacts` force-carrying contacts with beads not
    /// yet removed (which includes beads whose forces are all below the
    /// tolerance); the next sweep looks only at neighbours of removed beads.
    /// Runs in O(n + contacts), after checking the packing's contract
    /// ([`Packing::validate`]).
    pub fn identify(packing: &Packing, threshold: Threshold) -> Result<Self, StructureError> {
        packing.validate()?;
        let n = packing.n();
        let graph = ForceGraph::new(packing, threshold);
        let mut valence: Vec<u32> = (0..n).map(|b| graph.degree(b) as u32).collect();
        let mut in_backbone = vec![true; n];
        let min = threshold.min_contacts() as u32;
        let mut frontier: Vec<usize> = (0..n).filter(|&b| valence[b] < min).collect();
        let mut sweeps = 0;
        while !frontier.is_empty() {
            sweeps += 1;
            for &b in &frontier {
                in_backbone[b] = false;
            }
            let mut next = Vec::new();
            for &b in &frontier {
                for &(other, _) in graph.neighbours(b) {
                    if in_backbone[other] {
                        valence[other] -= 1;
                        // Exactly when it drops below the minimum, so once.
                        if valence[other] == min - 1 {
                            next.push(other);
                        }
                    }
                }
            }
            frontier = next;
        }
        for (v, &kept) in valence.iter_mut().zip(&in_backbone) {
            if !kept {
                *v = 0;
            }
        }
        let rattlers = (0..n as u32)
            .filter(|&b| !in_backbone[b as usize])
            .collect();
        let contacts = graph
            .contacts
            .iter()
            .copied()
            .filter(|&c| {
                let r = &packing.contacts[c];
                in_backbone[r.i as usize] && in_backbone[r.j as usize]
            })
            .collect();
        Ok(Backbone {
            in_backbone,
            rattlers,
            contacts,
            valence,
            sweeps,
            threshold,
        })
    }

    /// Number of beads n.
    pub fn n(&self) -> usize {
        self.in_backbone.len()
    }

    /// Number of backbone beads n* = n(1 − x0).
    pub fn n_backbone(&self) -> usize {
        self.n() - self.rattlers.len()
    }

    /// Rattler fraction x0 (0 for an empty packing).
    pub fn rattler_fraction(&self) -> f64 {
        if self.n() == 0 {
            0.0
        } else {
            self.rattlers.len() as f64 / self.n() as f64
        }
    }
}

/// Force-carrying contacts as an adjacency list in compressed rows: the
/// neighbours of bead b are `entries[offsets[b]..offsets[b + 1]]`, each
/// `(other bead, contact index)`.
struct ForceGraph {
    offsets: Vec<usize>,
    entries: Vec<(usize, usize)>,
    contacts: Vec<usize>,
}

impl ForceGraph {
    fn new(packing: &Packing, threshold: Threshold) -> Self {
        let n = packing.n();
        let contacts: Vec<usize> = (0..packing.contacts.len())
            .filter(|&c| threshold.carries_force(packing.contacts[c].normal_force))
            .collect();
        let mut offsets = vec![0; n + 1];
        for &c in &contacts {
            let r = &packing.contacts[c];
            offsets[r.i as usize + 1] += 1;
            offsets[r.j as usize + 1] += 1;
        }
        for b in 0..n {
            offsets[b + 1] += offsets[b];
        }
        let mut fill = offsets.clone();
        let mut entries = vec![(0, 0); offsets[n]];
        for &c in &contacts {
            let r = &packing.contacts[c];
            let (i, j) = (r.i as usize, r.j as usize);
            entries[fill[i]] = (j, c);
            fill[i] += 1;
            entries[fill[j]] = (i, c);
            fill[j] += 1;
        }
        ForceGraph {
            offsets,
            entries,
            contacts,
        }
    }

    fn degree(&self, b: usize) -> usize {
        self.offsets[b + 1] - self.offsets[b]
    }

    fn neighbours(&self, b: usize) -> &[(usize, usize)] {
        &self.entries[self.offsets[b]..self.offsets[b + 1]]
    }
}
