//! Hand-made packings and networks shared by the tests.

use glam::DVec3;
use isopack_contact::HertzMindlin;
use isopack_core::{fcc, Beads, Cell, ContactRecord, Friction, Material, Packing};
use isopack_rigidity::{BeadRole, CellDofs, ContactModel, Network, Selection};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The paper's glass at 10 kPa (κ = 39000), with or without friction.
pub fn material(frictional: bool) -> Material {
    let friction = if frictional {
        Friction::Coulomb(0.3)
    } else {
        Friction::None
    };
    Material::from_kappa(39000.0, 0.3, friction, 0.98).unwrap()
}

/// A packing from real positions in `cell` (in bead diameters), with one
/// contact per listed pair (branch = nearest image), Hertz normal forces
/// and the given tangential forces; contacts sorted by (i, j).
pub fn packing(
    cell: Cell,
    positions: &[DVec3],
    pairs: &[(u32, u32, DVec3)],
    material: Material,
) -> Packing {
    let law = HertzMindlin::new(&material);
    let s: Vec<DVec3> = positions.iter().map(|&r| cell.to_frac(r)).collect();
    let mut contacts: Vec<ContactRecord> = pairs
        .iter()
        .map(|&(i, j, tangential)| {
            let branch = cell.separation(s[i as usize], s[j as usize]);
            let n = branch.normalize();
            ContactRecord {
                i,
                j,
                branch,
                normal_force: law.normal_force(1.0 - branch.length()),
                tangential: tangential - tangential.dot(n) * n,
            }
        })
        .collect();
    contacts.sort_by_key(|c| (c.i, c.j));
    Packing {
        cell,
        beads: Beads::at_rest(s),
        contacts,
        material,
    }
}

/// Compressed FCC crystal of 4k³ beads at solid fraction `phi`, every pair
/// closer than a = 1 in contact, no tangential force.
pub fn fcc_packing(k: usize, phi: f64, frictional: bool) -> Packing {
    let (cell, s) = fcc(k, 1.0, phi).unwrap();
    let positions: Vec<DVec3> = s.iter().map(|&s| cell.to_real(s)).collect();
    let mut pairs = Vec::new();
    for i in 0..s.len() {
        for j in i + 1..s.len() {
            if cell.separation(s[i], s[j]).length() < 1.0 {
                pairs.push((i as u32, j as u32, DVec3::ZERO));
            }
        }
    }
    packing(cell, &positions, &pairs, material(frictional))
}

/// One free sphere (bead 0) at the origin of a large cell touching fixed
/// spheres in directions `normals` with overlap `h`: the small structures
/// of Sec. IV D 2.
pub fn sphere_on_fixed(normals: &[DVec3], h: f64, frictional: bool) -> (Packing, Network) {
    let cell = Cell::cubic(20.0).unwrap();
    let centre = DVec3::splat(10.0);
    let mut positions = vec![centre];
    let mut pairs = Vec::new();
    for (k, n) in normals.iter().enumerate() {
        positions.push(centre + (1.0 - h) * n.normalize());
        pairs.push((0, k as u32 + 1, DVec3::ZERO));
    }
    let p = packing(cell, &positions, &pairs, material(frictional));
    let mut roles = vec![BeadRole::Fixed; positions.len()];
    roles[0] = BeadRole::Free;
    let model = if frictional {
        ContactModel::Frictional
    } else {
        ContactModel::Frictionless
    };
    let selection = Selection {
        roles,
        contacts: None,
        cell: CellDofs::Fixed,
        model,
    };
    let net = Network::new(&p, &HertzMindlin::new(&p.material), &selection).unwrap();
    (p, net)
}

/// The network of the whole packing with the kinematics of its material.
pub fn whole(p: &Packing) -> Network {
    let law = HertzMindlin::new(&p.material);
    Network::new(p, &law, &Selection::whole(p.n(), ContactModel::of(&law))).unwrap()
}

/// A random cluster of `n` beads in the middle of a large periodic cell (so
/// no contact crosses the boundary), each pair closer than a in contact
/// with probability `p_contact` (overlaps up to a: deep, so that all terms
/// are of order one), random tangential forces. Returns the packing and
/// the real positions.
pub fn random_cluster(
    seed: u64,
    n: usize,
    p_contact: f64,
    frictional: bool,
) -> (Packing, Vec<DVec3>) {
    random_network(seed, n, p_contact, frictional, false, 0)
}

/// As [`random_cluster`], or (`periodic`) with beads spread over a small
/// periodic cell so that contacts cross its faces; the last `divalent` of
/// the `n` beads touch only their two nearest neighbours among the others.
pub fn random_network(
    seed: u64,
    n: usize,
    p_contact: f64,
    frictional: bool,
    periodic: bool,
    divalent: usize,
) -> (Packing, Vec<DVec3>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let side = 0.6 * (n as f64).cbrt();
    let (cell, origin) = if periodic {
        (Cell::cubic(side.max(2.25)).unwrap(), DVec3::ZERO)
    } else {
        (Cell::cubic(20.0).unwrap(), DVec3::splat(10.0))
    };
    let spread = if periodic { side.max(2.25) } else { side };
    let positions: Vec<DVec3> = (0..n)
        .map(|_| origin + spread * DVec3::new(rng.random(), rng.random(), rng.random()))
        .collect();
    let s: Vec<DVec3> = positions.iter().map(|&r| cell.to_frac(r)).collect();
    let core = n - divalent.min(n);
    let mut pairs = Vec::new();
    let tangential = |rng: &mut ChaCha8Rng| {
        if frictional {
            0.3 * DVec3::new(rng.random(), rng.random(), rng.random()) - DVec3::splat(0.15)
        } else {
            DVec3::ZERO
        }
    };
    for i in 0..core {
        for j in i + 1..core {
            let d = cell.separation(s[i], s[j]).length();
            if d < 0.975 && d > 0.025 && rng.random::<f64>() < p_contact {
                let t = tangential(&mut rng);
                pairs.push((i as u32, j as u32, t));
            }
        }
    }
    for extra in core..n {
        let mut near: Vec<(f64, usize)> = (0..core)
            .map(|j| (cell.separation(s[extra], s[j]).length(), j))
            .filter(|&(d, _)| d < 0.975 && d > 0.025)
            .collect();
        near.sort_by(|a, b| a.0.total_cmp(&b.0));
        for &(_, j) in near.iter().take(2) {
            let t = tangential(&mut rng);
            pairs.push((j as u32, extra as u32, t));
        }
    }
    // κ = 1: forces, stiffnesses and tangential forces all of order one, so
    // the geometric terms are not swamped.
    let friction = if frictional {
        Friction::Coulomb(0.5)
    } else {
        Friction::None
    };
    let soft = Material::from_kappa(1.0, 0.3, friction, 0.5).unwrap();
    let p = packing(cell, &positions, &pairs, soft);
    (p, positions)
}
