//! The stress tensor of eq. 8 equals a brute-force virial sum.

use isopack_contact::HertzMindlin;
use isopack_core::{DVec3, Friction};
use isopack_md::{CellControl, Md, MdParams};

use crate::common::{brute_force_pairs, dense_frictional, glass, stir};

#[test]
fn stress_equals_brute_force_virial_with_friction_and_damping() {
    let material = glass(Friction::Coulomb(0.3), 0.98);
    let mut packing = dense_frictional().clone();
    stir(&mut packing, 1e-3, 0.0, 5);
    assert!(packing.contacts.iter().any(|c| c.tangential.length() > 0.0));
    let mut params = MdParams::new(material);
    params.cell = CellControl::Fixed;
    let md = Md::new(packing.clone(), params).unwrap();

    let law = HertzMindlin::new(&material);
    let mut sigma = [[0.0f64; 3]; 3];
    let v = &packing.beads.vel;
    for b in 0..packing.n() {
        for (a, row) in sigma.iter_mut().enumerate() {
            for (c, x) in row.iter_mut().enumerate() {
                *x += v[b][a] * v[b][c];
            }
        }
    }
    for (i, j, r) in brute_force_pairs(&packing, 1.0) {
        let n = r.normalize();
        let h = 1.0 - r.length();
        let overlap_rate = (v[i] - v[j]).dot(n);
        let normal = (law.normal_force(h) + law.damping_coefficient(h) * overlap_rate).max(0.0);
        let t = packing
            .contacts
            .iter()
            .find(|c| (c.i as usize, c.j as usize) == (i, j))
            .map_or(DVec3::ZERO, |c| c.tangential);
        let f = normal * n + t;
        for (a, row) in sigma.iter_mut().enumerate() {
            for (c, x) in row.iter_mut().enumerate() {
                *x += f[a] * r[c];
            }
        }
    }
    let volume = packing.cell.volume();
    let stress = md.stress();
    for a in 0..3 {
        for c in 0..3 {
            let expected = sigma[a][c] / volume;
            let got = stress.col(c)[a];
            assert!(
                (got - expected).abs() < 1e-9 * (1.0 + expected.abs()),
                "σ[{a}][{c}] = {got} vs brute force {expected}"
            );
        }
    }
}
