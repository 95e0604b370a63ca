//! Packings built by hand for the tests.

use isopack_core::{fcc, Beads, Cell, ContactRecord, DVec3, Friction, Material, Packing};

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
        diameter: 1.0,
        beads: Beads::at_rest(s),
        contacts,
        material: material(friction),
    }
}

/// Adds a bead at `s` (its geometry is irrelevant to the network tests) with
/// contacts to `partners`, normal force `normal` each; keeps contacts
/// sorted.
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
        packing.contacts.push(ContactRecord {
            i: other.min(b),
            j: other.max(b),
            branch: DVec3::new(1.0, 0.0, 0.0),
            normal_force,
            tangential: DVec3::ZERO,
        });
    }
    packing.contacts.sort_by_key(|c| (c.i, c.j));
    b
}

/// Beads at arbitrary positions joined by the given contacts `(i, j, N, T)`.
pub fn network(n: usize, contacts: &[(u32, u32, f64, DVec3)], friction: Friction) -> Packing {
    let s = (0..n)
        .map(|b| DVec3::new((b as f64 * 0.618).fract(), (b as f64 * 0.414).fract(), 0.5))
        .collect();
    Packing {
        cell: Cell::cubic(10.0).expect("valid"),
        diameter: 1.0,
        beads: Beads::at_rest(s),
        contacts: contacts
            .iter()
            .map(|&(i, j, normal_force, tangential)| ContactRecord {
                i,
                j,
                branch: DVec3::X,
                normal_force,
                tangential,
            })
            .collect(),
        material: material(friction),
    }
}

/// Beads at fractional positions `s` in `cell`, no contacts (geometry tests).
pub fn free_beads(cell: Cell, s: Vec<DVec3>) -> Packing {
    Packing {
        cell,
        diameter: 1.0,
        beads: Beads::at_rest(s),
        contacts: Vec::new(),
        material: material(Friction::None),
    }
}
