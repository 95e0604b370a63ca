//! A synthetic, seeded force network for benchmarks: a compressed FCC
//! crystal, slightly disordered, with contacts removed at random down to a
//! target coordination (the loose, low-z backbones of states C and D have
//! z* ≈ 4.5). It is not in equilibrium; it only has the size and sparsity of
//! a real backbone.

use glam::DVec3;
use isopack_contact::HertzMindlin;
use isopack_core::{fcc, Beads, Cell, ContactRecord, Material, Packing};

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
    let pairs = touching_pairs(&cell, &s);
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

/// Every pair `(i, j)`, i < j, closer than a = 1, in lexicographic order
/// (the order the seeded dilution shuffles). A grid of bins at least 1 a
/// wide makes this O(n) for the large-n benchmarks; cells under 3 bins a
/// side, where the 27 neighbouring bins would repeat, take every pair.
fn touching_pairs(cell: &Cell, s: &[DVec3]) -> Vec<(usize, usize)> {
    let lengths = cell.lengths();
    let bins = [lengths.x, lengths.y, lengths.z].map(|l| l.floor() as usize);
    if bins.iter().any(|&m| m < 3) {
        return all_touching_pairs(cell, s);
    }
    let bin_of = |si: DVec3| {
        let axis = |f: f64, m: usize| ((f * m as f64) as usize).min(m - 1);
        [
            axis(si.x, bins[0]),
            axis(si.y, bins[1]),
            axis(si.z, bins[2]),
        ]
    };
    let flat = |[x, y, z]: [usize; 3]| (x * bins[1] + y) * bins[2] + z;
    // Beads by bin, counting-sorted (CSR): start[b]..start[b + 1].
    let mut start = vec![0usize; bins.iter().product::<usize>() + 1];
    for &si in s {
        start[flat(bin_of(si)) + 1] += 1;
    }
    for b in 1..start.len() {
        start[b] += start[b - 1];
    }
    let mut fill = start.clone();
    let mut members = vec![0usize; s.len()];
    for (i, &si) in s.iter().enumerate() {
        let b = flat(bin_of(si));
        members[fill[b]] = i;
        fill[b] += 1;
    }
    let mut pairs = Vec::new();
    let mut partners = Vec::new();
    for (i, &si) in s.iter().enumerate() {
        let home = bin_of(si);
        partners.clear();
        for offset in 0..27 {
            let shift = [offset / 9, offset / 3 % 3, offset % 3];
            let b = flat(std::array::from_fn(|a| {
                (home[a] + bins[a] + shift[a] - 1) % bins[a]
            }));
            partners.extend(
                members[start[b]..start[b + 1]]
                    .iter()
                    .copied()
                    .filter(|&j| j > i && cell.separation(si, s[j]).length() < 1.0),
            );
        }
        partners.sort_unstable();
        pairs.extend(partners.iter().map(|&j| (i, j)));
    }
    pairs
}

/// Every pair closer than a = 1 by the O(n²) double loop.
fn all_touching_pairs(cell: &Cell, s: &[DVec3]) -> Vec<(usize, usize)> {
    let n = s.len();
    let mut pairs = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            if cell.separation(s[i], s[j]).length() < 1.0 {
                pairs.push((i, j));
            }
        }
    }
    pairs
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The binned search finds exactly the double loop's pairs, in its
    /// order, on jittered crystals of 4–7 bins a side (at Φ = 0.8 the 12
    /// nearest neighbours sit at 0.975 a, second ones at 1.38 a, so a
    /// jitter of ±0.005 a per axis leaves exactly 6n pairs) and on a gas.
    #[test]
    fn binned_pairs_equal_the_double_loop() {
        for k in [3, 4, 5] {
            let (cell, s) = fcc(k, 1.0, 0.8).unwrap();
            let mut rng = SplitMix(k as u64);
            let s: Vec<DVec3> = s
                .into_iter()
                .map(|si| {
                    cell.to_frac(
                        cell.to_real(si)
                            + 0.005 * DVec3::new(rng.symmetric(), rng.symmetric(), rng.symmetric()),
                    )
                })
                .collect();
            let binned = touching_pairs(&cell, &s);
            assert_eq!(binned.len(), 6 * s.len(), "k = {k}");
            assert_eq!(binned, all_touching_pairs(&cell, &s), "k = {k}");
        }
        let cell = Cell::cubic(4.0).unwrap();
        let mut rng = SplitMix(9);
        let gas: Vec<DVec3> = (0..300)
            .map(|_| {
                Cell::wrap(0.5 * DVec3::new(rng.symmetric(), rng.symmetric(), rng.symmetric()))
            })
            .collect();
        assert_eq!(touching_pairs(&cell, &gas), all_touching_pairs(&cell, &gas));
    }
}
