//! The stress tensor of eq. 8 equals a brute-force virial sum.

use glam::DMat3;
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
    let v = &packing.beads.vel;
    let mut sigma = DMat3::ZERO;
    for u in v {
        sigma += outer(*u, *u);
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
        sigma += outer(normal * n + t, r);
    }
    let expected = sigma / packing.cell.volume();
    let error = (md.stress() - expected).abs().to_cols_array();
    let scale = expected
        .abs()
        .to_cols_array()
        .into_iter()
        .fold(0.0, f64::max);
    assert!(
        error.iter().all(|e| *e < 1e-9 * scale),
        "eq. 8 {:?} vs brute force {expected:?}",
        md.stress()
    );
}

/// Entry (α, β) = a^α b^β, written out independently of the crate's.
fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols_array_2d(&[
        [a.x * b.x, a.y * b.x, a.z * b.x],
        [a.x * b.y, a.y * b.y, a.z * b.y],
        [a.x * b.z, a.y * b.z, a.z * b.z],
    ])
}
