//! Packings built by hand for the tests.

use isopack_core::{fcc, Beads, Cell, ContactRecord, DVec3, Friction, Material, Packing};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Touching solid fraction of FCC, π/(3√2).
pub const PHI_FCC: f64 = 0.740_480_489_693_061;

pub fn material(friction: Friction) -> Material {
    Material::from_kappa(39000.0, 0.3, friction, 0.98).expect("valid material")
}

/// Contacts of every pair closer than `reach` (brute force, nearest image),
/// with normal force `force(i, j)` and no tangential force.
pub fn contacts_within(
    cell: &Cell,
    s: &[DVec3],
    reach: f64,
    force: impl Fn(u32, u32) -> f64,
) -> Vec<ContactRecord> {
    let mut contacts = Vec::new();
    for i in 0..s.len() {
        for j in i + 1..s.len() {
            let branch = cell.separation(s[i], s[j]);
            if branch.length() < reach {
                let (i, j) = (i as u32, j as u32);
                contacts.push(ContactRecord {
                    i,
                    j,
                    branch,
                    normal_force: force(i, j),
                    tangential: DVec3::ZERO,
                });
            }
        }
    }
    contacts
}

/// FCC of 4k³ beads at contact (nearest distance a), all 6n contacts with
/// N = 1.
pub fn fcc_at_contact(k: usize, friction: Friction) -> Packing {
    let (cell, s) = fcc(k, 1.0, PHI_FCC).expect("valid FCC");
    let contacts = contacts_within(&cell, &s, 1.0 + 1e-9, |_, _| 1.0);
    Packing {
        cell,
        beads: Beads::at_rest(s),
        contacts,
        material: material(friction),
    }
}

/// Adds a bead at `s` (its geometry is irrelevant to the network tests) with
/// contacts to `partners`, normal force `normal` each, their branches the
/// nearest-image separations; keeps contacts sorted.
pub fn add_bead(packing: &mut Packing, s: DVec3, partners: &[(u32, f64)]) -> u32 {
    let b = packing.n() as u32;
    packing.beads.s.push(s);
    for column in [
        &mut packing.beads.vel,
        &mut packing.beads.omega,
        &mut packing.beads.force,
        &mut packing.beads.torque,
    ] {
        column.push(DVec3::ZERO);
    }
    for &(other, normal_force) in partners {
        let (i, j) = (other.min(b), other.max(b));
        packing.contacts.push(ContactRecord {
            i,
            j,
            branch: branch(&packing.cell, &packing.beads.s, i, j),
            normal_force,
            tangential: DVec3::ZERO,
        });
    }
    packing.contacts.sort_by_key(|c| (c.i, c.j));
    b
}

/// The nearest-image separation of beads `i` and `j`, or any non-zero
/// vector when one of them does not exist (tests of bad indices).
fn branch(cell: &Cell, s: &[DVec3], i: u32, j: u32) -> DVec3 {
    match (s.get(i as usize), s.get(j as usize)) {
        (Some(&si), Some(&sj)) => cell.separation(si, sj),
        _ => DVec3::X,
    }
}

/// Beads at arbitrary positions joined by the given contacts `(i, j, N, T)`,
/// sorted by (i, j).
pub fn network(n: usize, contacts: &[(u32, u32, f64, DVec3)], friction: Friction) -> Packing {
    let s: Vec<DVec3> = (0..n)
        .map(|b| DVec3::new((b as f64 * 0.618).fract(), (b as f64 * 0.414).fract(), 0.5))
        .collect();
    let cell = Cell::cubic(10.0).expect("valid");
    let mut contacts = contacts.to_vec();
    contacts.sort_by_key(|&(i, j, _, _)| (i, j));
    Packing {
        contacts: contacts
            .iter()
            .map(|&(i, j, normal_force, tangential)| ContactRecord {
                i,
                j,
                branch: branch(&cell, &s, i, j),
                normal_force,
                tangential,
            })
            .collect(),
        cell,
        beads: Beads::at_rest(s),
        material: material(friction),
    }
}

/// Beads at fractional positions `s` in `cell`, no contacts (geometry tests).
pub fn free_beads(cell: Cell, s: Vec<DVec3>) -> Packing {
    Packing {
        cell,
        beads: Beads::at_rest(s),
        contacts: Vec::new(),
        material: material(Friction::None),
    }
}

/// `n` beads uniformly in a cell of edges `lengths` (overlaps allowed),
/// positions drawn from `seed`: an ideal gas.
pub fn random_gas(n: usize, lengths: DVec3, seed: u64) -> Packing {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let s = (0..n)
        .map(|_| DVec3::new(rng.random(), rng.random(), rng.random()))
        .collect();
    free_beads(Cell::new(lengths).expect("valid cell"), s)
}
