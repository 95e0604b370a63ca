//! Spatial (Morton) ordering of beads for cache locality, the permutation
//! helpers that apply and invert it, and a packing relabelled by it.

use glam::DVec3;
use isopack_core::{Beads, Cell, ContactRecord, Packing};

/// Bits per axis of the Morton code (3 × 21 = 63 bits).
const MORTON_BITS: u32 = 21;

/// A permutation for cache locality: new index `k` holds old bead `perm[k]`.
///
/// Beads are binned into cells about one bead diameter wide and ordered along
/// a Morton (Z-order) curve through the cells, ties by old index, so beads
/// near in space get near indices and the result is deterministic. `s` need
/// not be wrapped; non-finite coordinates are put in the first cell rather
/// than rejected (ordering is only an optimisation).
///
/// Reordering changes bead indices: rebuild any [`VerletList`](crate::VerletList)
/// afterwards, and remap per-contact data with [`invert_permutation`].
pub fn spatial_order(cell: &Cell, s: &[DVec3]) -> Vec<u32> {
    let per_axis =
        (cell.lengths().to_array()).map(|l| (l.floor() as u64).clamp(1, 1 << MORTON_BITS) as f64);
    let mut keyed: Vec<(u64, u32)> = s
        .iter()
        .enumerate()
        .map(|(k, &si)| {
            let p = si - si.floor();
            let bin = |axis: usize| {
                let m = per_axis[axis];
                // `as u64` maps NaN to 0 and saturates; min keeps p = 1.0 inside.
                ((p[axis] * m) as u64).min(m as u64 - 1)
            };
            (morton(bin(0), bin(1), bin(2)), k as u32)
        })
        .collect();
    keyed.sort_unstable();
    keyed.into_iter().map(|(_, k)| k).collect()
}

/// `packing` with its beads relabelled in spatial order
/// ([`spatial_order`]): beads near in space get near indices, which keeps
/// the contact loop's loads through bead indices in cache (about 5 % less
/// time per step at n = 4000; LAMMPS sorts atoms for the same reason). The
/// physics does not depend on labels; the round-off does. Contacts are
/// relabelled (with i < j: branch and T change sign where a pair's order
/// swaps) and sorted by (i, j).
pub fn in_spatial_order(packing: Packing) -> Packing {
    let perm = spatial_order(&packing.cell, &packing.beads.s);
    let rank = invert_permutation(&perm).expect("spatial_order returns a permutation");
    let reorder = |v: &[DVec3]| permute(&perm, v).expect("a permutation of the beads");
    let b = &packing.beads;
    let beads = Beads {
        s: reorder(&b.s),
        vel: reorder(&b.vel),
        omega: reorder(&b.omega),
        force: reorder(&b.force),
        torque: reorder(&b.torque),
    };
    let mut contacts: Vec<ContactRecord> = (packing.contacts.iter())
        .map(|c| {
            let (i, j) = (rank[c.i as usize], rank[c.j as usize]);
            let flip = if i < j { 1.0 } else { -1.0 };
            ContactRecord {
                i: i.min(j),
                j: i.max(j),
                branch: flip * c.branch,
                normal_force: c.normal_force,
                tangential: flip * c.tangential,
            }
        })
        .collect();
    contacts.sort_by_key(|c| (c.i, c.j));
    Packing {
        beads,
        contacts,
        ..packing
    }
}

/// Interleaves the low 21 bits of x, y, z (x lowest).
fn morton(x: u64, y: u64, z: u64) -> u64 {
    spread(x) | (spread(y) << 1) | (spread(z) << 2)
}

/// Inserts two zero bits between each of the low 21 bits of `v`.
fn spread(v: u64) -> u64 {
    let mut v = v & ((1 << MORTON_BITS) - 1);
    v = (v | (v << 32)) & 0x001f_0000_0000_ffff;
    v = (v | (v << 16)) & 0x001f_0000_ff00_00ff;
    v = (v | (v << 8)) & 0x100f_00f0_0f00_f00f;
    v = (v | (v << 4)) & 0x10c3_0c30_c30c_30c3;
    v = (v | (v << 2)) & 0x1249_2492_4924_9249;
    v
}

/// `values` reordered by `perm`: element `k` of the result is
/// `values[perm[k]]`. Returns `None` if `perm` names an index out of range.
pub fn permute<T: Clone>(perm: &[u32], values: &[T]) -> Option<Vec<T>> {
    perm.iter()
        .map(|&old| values.get(old as usize).cloned())
        .collect()
}

/// The inverse permutation: `inverse[perm[k]] = k`, i.e. the new index of
/// each old bead. Returns `None` if `perm` is not a permutation of `0..n`.
pub fn invert_permutation(perm: &[u32]) -> Option<Vec<u32>> {
    let mut inverse = vec![u32::MAX; perm.len()];
    for (new, &old) in perm.iter().enumerate() {
        let slot = inverse.get_mut(old as usize)?;
        if *slot != u32::MAX {
            return None;
        }
        *slot = new as u32;
    }
    Some(inverse)
}
