//! K(1) and K(2) against independent references: the Hessian of the Hertz
//! energy by finite differences (frictionless), objectivity under a rigid
//! rotation (frictional), and the paper's diagonal block (App. B).

use glam::DVec3;
use isopack_contact::HertzMindlin;
use isopack_core::Packing;
use isopack_rigidity::{
    constitutive_stiffness, geometric_stiffness, internal_forces, CellDofs, ContactModel, Network,
    Selection,
};

use crate::common::random_cluster;

/// Gradient of the elastic energy Σ w(h_c) with respect to U = (ũ, ε) for
/// the configuration r_ij(U) = (1 − ε)·r_ij + ũ_j − ũ_i (frictionless).
fn energy_gradient(p: &Packing, law: &HertzMindlin, u: &[f64]) -> Vec<f64> {
    let n = p.n();
    let mut grad = vec![0.0; u.len()];
    let eps = DVec3::new(u[3 * n], u[3 * n + 1], u[3 * n + 2]);
    let at = |b: usize| DVec3::new(u[3 * b], u[3 * b + 1], u[3 * b + 2]);
    for c in &p.contacts {
        let (i, j) = (c.i as usize, c.j as usize);
        let r = (DVec3::ONE - eps) * c.branch + at(j) - at(i);
        let n_hat = r.normalize();
        let force = law.normal_force(1.0 - r.length());
        for a in 0..3 {
            grad[3 * i + a] += force * n_hat[a];
            grad[3 * j + a] -= force * n_hat[a];
            grad[3 * n + a] += force * n_hat[a] * c.branch[a];
        }
    }
    grad
}

#[test]
fn frictionless_k1_plus_k2_is_the_energy_hessian() {
    for seed in 0..4 {
        let (p, _) = random_cluster(seed, 12, 0.6, false);
        let law = HertzMindlin::new(&p.material);
        let net = Network::new(
            &p,
            &law,
            &Selection::whole(p.n(), ContactModel::Frictionless),
        )
        .unwrap();
        let k = (constitutive_stiffness(&net).to_dense() + geometric_stiffness(&net).to_dense())
            .to_owned();
        let nf = net.dofs();
        // The energy gradient at U = 0 is Gᵀf.
        let g0 = energy_gradient(&p, &law, &vec![0.0; nf]);
        let gtf = internal_forces(&net);
        for (a, b) in g0.iter().zip(&gtf) {
            assert!((a - b).abs() < 1e-12 * (1.0 + a.abs()));
        }
        let scale = (0..nf).map(|i| k[(i, i)].abs()).fold(0.0, f64::max);
        let step = 1e-6;
        for col in 0..nf {
            let mut plus = vec![0.0; nf];
            let mut minus = vec![0.0; nf];
            plus[col] = step;
            minus[col] = -step;
            let gp = energy_gradient(&p, &law, &plus);
            let gm = energy_gradient(&p, &law, &minus);
            for row in 0..nf {
                let fd = (gp[row] - gm[row]) / (2.0 * step);
                assert!(
                    (fd - k[(row, col)]).abs() < 1e-6 * scale,
                    "seed {seed}: K[{row},{col}] = {} but finite difference {fd}",
                    k[(row, col)]
                );
            }
        }
        // Hence symmetric.
        for i in 0..nf {
            for j in 0..nf {
                assert!((k[(i, j)] - k[(j, i)]).abs() < 1e-12 * scale);
            }
        }
    }
}

#[test]
fn geometric_stiffness_rotates_forces_with_a_rigid_rotation() {
    // Objectivity (App. B): under a small rigid rotation ω of an isolated
    // cluster, δu = 0 so K(1)U = 0, and the generalized forces turn with
    // it: K(2)U = ω × (Gᵀf) bead by bead.
    let omega = DVec3::new(0.3, -0.5, 0.7);
    for seed in 0..4 {
        let (p, positions) = random_cluster(100 + seed, 15, 0.6, true);
        let law = HertzMindlin::new(&p.material);
        let mut selection = Selection::whole(p.n(), ContactModel::Frictional);
        selection.cell = CellDofs::Fixed;
        let net = Network::new(&p, &law, &selection).unwrap();
        let mut u = vec![0.0; net.dofs()];
        for (b, r) in positions.iter().enumerate() {
            let v = omega.cross(*r);
            u[6 * b..6 * b + 3].copy_from_slice(&v.to_array());
            u[6 * b + 3..6 * b + 6].copy_from_slice(&omega.to_array());
        }
        let k1 = constitutive_stiffness(&net).to_dense();
        let k2 = geometric_stiffness(&net).to_dense();
        let gtf = internal_forces(&net);
        let apply = |m: &faer::Mat<f64>| -> Vec<f64> {
            (0..net.dofs())
                .map(|i| (0..net.dofs()).map(|j| m[(i, j)] * u[j]).sum())
                .collect()
        };
        let scale = gtf.iter().fold(1.0f64, |m, v| m.max(v.abs())) * omega.length();
        let k1_scale = (0..net.dofs()).map(|i| k1[(i, i)]).fold(0.0, f64::max);
        let u_scale = u.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let k1u = apply(&k1);
        let k2u = apply(&k2);
        for (k, v) in k1u.iter().enumerate() {
            assert!(
                v.abs() < 1e-12 * k1_scale * u_scale,
                "seed {seed}: K(1)U[{k}] = {v}"
            );
        }
        for v in 0..2 * p.n() {
            let f = DVec3::new(gtf[3 * v], gtf[3 * v + 1], gtf[3 * v + 2]);
            let got = DVec3::new(k2u[3 * v], k2u[3 * v + 1], k2u[3 * v + 2]);
            let want = omega.cross(f);
            assert!(
                (got - want).length() < 1e-10 * scale,
                "seed {seed}, triple {v}: {got} vs {want}"
            );
        }
    }
}

#[test]
fn geometric_diagonal_block_is_the_papers() {
    // App. B: the ũ_i–ũ_i block of one contact is −(N/r)(1 − n⊗n) + n⊗T/r.
    let (p, _) = random_cluster(7, 2, 1.0, true);
    assert_eq!(p.contacts.len(), 1, "two close beads make one contact");
    let c = p.contacts[0];
    let law = HertzMindlin::new(&p.material);
    let net = Network::new(&p, &law, &Selection::whole(2, ContactModel::Frictional)).unwrap();
    let k2 = geometric_stiffness(&net).to_dense();
    let n = c.normal();
    let r = c.branch.length();
    let t = c.tangential;
    for a in 0..3 {
        for b in 0..3 {
            let delta = if a == b { 1.0 } else { 0.0 };
            let want = -c.normal_force / r * (delta - n[a] * n[b]) + n[a] * t[b] / r;
            assert!(
                (k2[(a, b)] - want).abs() < 1e-13,
                "[{a},{b}]: {} vs {want}",
                k2[(a, b)]
            );
        }
    }
}
