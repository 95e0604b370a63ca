//! A synthetic, seeded force network for benchmarks: a compressed FCC
//! crystal, slightly disordered, with contacts removed at random down to a
//! target coordination (the loose, low-z backbones of states C and D have
//! z* ≈ 4.5). It is not in equilibrium; it only has the size and sparsity of
//! a real backbone.

use glam::DVec3;
use isopack_contact::HertzMindlin;
use isopack_core::{fcc, Beads, ContactRecord, Material, Packing};

use crate::RigidityError;

/// Parameters of [`diluted_fcc`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DilutedFcc {
    /// FCC cells per edge: n = 4k³ beads (k = 10 gives 4000).
    pub k: usize,
    /// Coordination number z = 2Nc/n to dilute down to.
    pub target_z: f64,
    /// No contact is removed from a bead left with this many.
    pub min_contacts: usize,
    /// Random displacement amplitude of each centre, in a.
    pub jitter: f64,
    /// Seed of the generator (same seed, same network).
    pub seed: u64,
}

/// Builds the network: FCC at Φ = 1.01 Φ_fcc, centres jittered, every pair
/// closer than a = 1 a contact with its Hertz force from `material`, then
/// contacts dropped in seeded random order while both beads keep more than
/// `min_contacts` and z exceeds the target.
pub fn diluted_fcc(spec: &DilutedFcc, material: Material) -> Result<Packing, RigidityError> {
    let phi = std::f64::consts::PI / (3.0 * 2f64.sqrt()) * 1.01;
    let (cell, s) = fcc(spec.k, 1.0, phi).map_err(|e| RigidityError::Param {
        field: e.field,
        value: e.value,
        reason: e.reason,
    })?;
    let mut rng = SplitMix(spec.seed);
    let s: Vec<DVec3> = s
        .into_iter()
        .map(|si| {
            let kick = DVec3::new(rng.symmetric(), rng.symmetric(), rng.symmetric());
            cell.to_frac(cell.to_real(si) + spec.jitter * kick)
        })
        .collect();
    let n = s.len();
    let mut pairs = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            if cell.separation(s[i], s[j]).length() < 1.0 {
                pairs.push((i, j));
            }
        }
    }
    let mut count = vec![0usize; n];
    for &(i, j) in &pairs {
        count[i] += 1;
        count[j] += 1;
    }
    let mut order: Vec<usize> = (0..pairs.len()).collect();
    for k in (1..order.len()).rev() {
        order.swap(k, (rng.next() % (k as u64 + 1)) as usize);
    }
    let mut kept = vec![true; pairs.len()];
    let mut contacts = pairs.len();
    for k in order {
        if 2.0 * contacts as f64 <= spec.target_z * n as f64 {
            break;
        }
        let (i, j) = pairs[k];
        if count[i] > spec.min_contacts && count[j] > spec.min_contacts {
            kept[k] = false;
            count[i] -= 1;
            count[j] -= 1;
            contacts -= 1;
        }
    }
    let law = HertzMindlin::new(&material);
    let contacts = pairs
        .iter()
        .zip(&kept)
        .filter(|(_, &k)| k)
        .map(|(&(i, j), _)| {
            let branch = cell.separation(s[i], s[j]);
            ContactRecord {
                i: i as u32,
                j: j as u32,
                branch,
                normal_force: law.normal_force(1.0 - branch.length()),
                tangential: DVec3::ZERO,
            }
        })
        .collect();
    Ok(Packing {
        cell,
        beads: Beads::at_rest(s),
        contacts,
        material,
    })
}

/// SplitMix64: a tiny seeded generator, enough for a benchmark workload.
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [−1, 1).
    fn symmetric(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}
