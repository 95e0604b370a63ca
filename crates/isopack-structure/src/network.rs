//! Coordination and force statistics of the backbone (Tables II–VI).

use isopack_core::{ContactRecord, Packing};
use serde::Serialize;

use crate::{reduced_moment, Backbone, ContactMotifs, ForceSplit, StructureError, Threshold};

/// Number of x_i entries always reported (x_0 … x_12, Tables II and V).
const MIN_DISTRIBUTION_LEN: usize = 13;

/// Coordination and force statistics of a packing, on its backbone
/// (definition I of the paper: contacts with or between rattlers ignored).
///
/// Counts: only force-carrying contacts between backbone beads, `N_c`.
/// `z = 2N_c/n`, `z* = 2N_c/n* = z/(1 − x0)` (Sec. III E 3). Force moments
/// and mobilisation are over the same `N_c` contacts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NetworkMetrics {
    /// Number of beads n.
    pub n: usize,
    /// Number of backbone beads n*.
    pub n_backbone: usize,
    /// Contact records in the packing (any force).
    pub contacts: usize,
    /// Contacts with N above the tolerance, rattlers included.
    pub force_carrying_contacts: usize,
    /// N_c: force-carrying contacts between backbone beads.
    pub backbone_contacts: usize,
    /// The rattler rule used.
    pub threshold: Threshold,
    /// Removal sweeps that removed a bead.
    pub rattler_sweeps: usize,
    /// Solid fraction Φ.
    pub solid_fraction: f64,
    /// z = 2N_c/n.
    pub z: f64,
    /// z* = 2N_c/n*; `None` without backbone.
    pub z_star: Option<f64>,
    /// x0: rattler fraction.
    pub x0: f64,
    /// x2: fraction of beads with exactly 2 backbone contacts (divalent).
    pub x2: f64,
    /// x_i for i = 0, 1, …: fraction of all n beads with i backbone
    /// contacts (rattlers count as 0), at least 13 entries.
    pub contact_distribution: Vec<f64>,
    /// ⟨N⟩ over backbone contacts, in a²P.
    pub mean_normal_force: Option<f64>,
    /// Pressure from eq. 22, `zΦ⟨N⟩/(πa²)`, in P: ≈ 1 in an equilibrated
    /// packing (deflections neglected), a check of the contact list.
    pub pressure_eq22: Option<f64>,
    /// Z(2) = ⟨N²⟩/⟨N⟩² (eq. 30).
    pub z2: Option<f64>,
    /// Z(5/3), the moment of eq. 31.
    pub z5_3: Option<f64>,
    /// X1, M1, M2 over all backbone contacts (Tables III, IV, VI).
    pub forces: ForceSplit,
    /// The same split for contacts of beads of each valence c (a contact
    /// counts for both ends' valences; Table VI gives c = 2, 3), split at
    /// the global ⟨N⟩, for every c from 1 to the largest valence.
    pub by_valence: Vec<ValenceForces>,
    /// Backbone contacts joining two divalent beads (Sec. IV D 2: there
    /// can be none in equilibrium).
    pub divalent_pairs: usize,
    /// Triangles and tetrahedra of backbone contacts.
    pub motifs: ContactMotifs,
}

/// [`ForceSplit`] of the backbone contacts touching a bead of valence
/// `valence` (N(c), X1(c), M1(c), M2(c) of Table VI).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ValenceForces {
    /// Valence c: number of backbone contacts of the bead.
    pub valence: u32,
    /// Statistics of the contacts touching such beads.
    pub forces: ForceSplit,
}

impl NetworkMetrics {
    /// Identifies the backbone of `packing` with the paper's rule for its
    /// material's friction, then measures it.
    pub fn of_packing(packing: &Packing) -> Result<(Backbone, Self), StructureError> {
        let threshold = Threshold::paper(packing.material.friction());
        let backbone = Backbone::identify(packing, threshold)?;
        let metrics = NetworkMetrics::new(packing, &backbone)?;
        Ok((backbone, metrics))
    }

    /// Measures `packing` given its `backbone` (from
    /// [`Backbone::identify`] on the same packing).
    pub fn new(packing: &Packing, backbone: &Backbone) -> Result<Self, StructureError> {
        let foreign = backbone
            .contacts
            .iter()
            .any(|&c| c >= packing.contacts.len());
        if backbone.n() != packing.n() || foreign {
            return Err(StructureError::ForeignBackbone);
        }
        let n = packing.n();
        let nc = backbone.contacts.len();
        let normal: Vec<f64> = backbone
            .contacts
            .iter()
            .map(|&c| packing.contacts[c].normal_force)
            .collect();
        let per_bead = |count: f64, beads: usize| (beads > 0).then(|| count / beads as f64);
        let z = per_bead(2.0 * nc as f64, n).unwrap_or(0.0);
        let distribution = contact_distribution(&backbone.valence);
        let phi = packing.solid_fraction();
        let mean = per_bead(normal.iter().sum(), nc);
        let reference = mean.unwrap_or(0.0);
        let backbone_records = || backbone.contacts.iter().map(|&c| &packing.contacts[c]);
        Ok(NetworkMetrics {
            n,
            n_backbone: backbone.n_backbone(),
            contacts: packing.contacts.len(),
            force_carrying_contacts: packing
                .contacts
                .iter()
                .filter(|c| backbone.threshold.carries_force(c.normal_force))
                .count(),
            backbone_contacts: nc,
            threshold: backbone.threshold,
            rattler_sweeps: backbone.sweeps,
            solid_fraction: phi,
            z,
            z_star: per_bead(2.0 * nc as f64, backbone.n_backbone()),
            x0: backbone.rattler_fraction(),
            x2: distribution.get(2).copied().unwrap_or(0.0),
            contact_distribution: distribution,
            mean_normal_force: mean,
            pressure_eq22: mean.map(|m| z * phi * m / std::f64::consts::PI),
            z2: reduced_moment(&normal, 2.0),
            z5_3: reduced_moment(&normal, 5.0 / 3.0),
            forces: ForceSplit::new(backbone_records(), reference),
            by_valence: by_valence(packing, backbone, reference),
            divalent_pairs: backbone_records()
                .filter(|r| {
                    backbone.valence[r.i as usize] == 2 && backbone.valence[r.j as usize] == 2
                })
                .count(),
            motifs: ContactMotifs::new(packing, backbone),
        })
    }
}

/// x_i: fraction of beads with valence i.
pub(crate) fn contact_distribution(valence: &[u32]) -> Vec<f64> {
    let max = valence.iter().copied().max().unwrap_or(0) as usize;
    let mut counts = vec![0usize; (max + 1).max(MIN_DISTRIBUTION_LEN)];
    for &v in valence {
        counts[v as usize] += 1;
    }
    let n = valence.len().max(1) as f64;
    counts.into_iter().map(|k| k as f64 / n).collect()
}

fn by_valence(packing: &Packing, backbone: &Backbone, reference: f64) -> Vec<ValenceForces> {
    let max = backbone.valence.iter().copied().max().unwrap_or(0);
    let records: Vec<&ContactRecord> = backbone
        .contacts
        .iter()
        .map(|&c| &packing.contacts[c])
        .collect();
    (1..=max)
        .map(|valence| ValenceForces::of(&records, &backbone.valence, valence, reference))
        .collect()
}

impl ValenceForces {
    /// The [`ForceSplit`] (at `reference` = ⟨N⟩) of the `contacts` touching
    /// a bead of valence `valence`, the valence of bead b being
    /// `valences[b]` (a contact counts for both ends' valences).
    pub fn of(contacts: &[&ContactRecord], valences: &[u32], valence: u32, reference: f64) -> Self {
        let touching = contacts
            .iter()
            .copied()
            .filter(|r| valences[r.i as usize] == valence || valences[r.j as usize] == valence);
        ValenceForces {
            valence,
            forces: ForceSplit::new(touching, reference),
        }
    }
}
