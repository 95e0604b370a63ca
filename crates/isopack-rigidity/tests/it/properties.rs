//! Property tests over random small networks (n ≤ 40, random contacts,
//! with and without friction, clustered or periodic).

use faer::{Mat, Side};
use glam::DVec3;
use isopack_contact::HertzMindlin;
use isopack_rigidity::{
    constitutive_stiffness, contact_stiffness, dense_rank, floppy_modes, internal_forces,
    rigidity_matrix, CellDofs, CheckParams, ContactModel, Network, RigidityChecker, Selection,
    DEFAULT_RANK_TOLERANCE,
};
use proptest::prelude::*;

use crate::common::random_network;

fn max_abs(m: &Mat<f64>) -> f64 {
    let mut largest = 0.0f64;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            largest = largest.max(m[(i, j)].abs());
        }
    }
    largest
}

fn model(frictional: bool) -> ContactModel {
    if frictional {
        ContactModel::Frictional
    } else {
        ContactModel::Frictionless
    }
}

fn network(
    seed: u64,
    n: usize,
    p: f64,
    frictional: bool,
    periodic: bool,
) -> (isopack_core::Packing, Vec<DVec3>, Network) {
    // A few divalent beads on frictional networks (their rolling is one of
    // the mechanisms the check removes).
    let divalent = if frictional { (seed % 4) as usize } else { 0 };
    let (packing, positions) =
        random_network(seed, n + divalent, p, frictional, periodic, divalent);
    let law = HertzMindlin::new(&packing.material);
    let net = Network::new(
        &packing,
        &law,
        &Selection::whole(packing.n(), model(frictional)),
    )
    .unwrap();
    (packing, positions, net)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn sparse_k1_is_the_dense_product(seed in 0u64..1 << 32, n in 2usize..40, p in 0.3f64..1.0,
                                      frictional: bool, periodic: bool) {
        let (_, _, net) = network(seed, n, p, frictional, periodic);
        let g = rigidity_matrix(&net).to_dense();
        let k = contact_stiffness(&net).to_dense();
        let dense = g.transpose() * &k * &g;
        let sparse = constitutive_stiffness(&net).to_dense();
        let diff = &sparse - &dense;
        prop_assert!(max_abs(&diff) <= 1e-12 * max_abs(&dense).max(1.0));
        // Symmetric positive semi-definite.
        prop_assert!(max_abs(&(&sparse - sparse.transpose())) <= 1e-13 * max_abs(&sparse).max(1.0));
        if net.dofs() > 0 {
            let eig = sparse.self_adjoint_eigenvalues(Side::Lower).unwrap();
            let top = eig.iter().copied().fold(0.0, f64::max);
            prop_assert!(eig.iter().all(|&l| l >= -1e-12 * top.max(1.0)), "negative eigenvalue");
        }
    }

    #[test]
    fn cholesky_verdict_matches_dense_svd(seed in 0u64..1 << 32, n in 2usize..40, p in 0.3f64..1.0,
                                          frictional: bool, periodic: bool) {
        let (_, _, net) = network(seed, n, p, frictional, periodic);
        let report = RigidityChecker::default().check(&net).unwrap();
        let removed = 3 + report.impeded_rollings.len();
        let dense = dense_rank(&net, DEFAULT_RANK_TOLERANCE).unwrap();
        let modes = floppy_modes(&net, &CheckParams::default(), DEFAULT_RANK_TOLERANCE).unwrap();
        prop_assert_eq!(report.is_rigid(), dense.mechanisms == removed,
            "check {:?} vs dense k = {} (removed {})", report.verdict, dense.mechanisms, removed);
        prop_assert_eq!(report.is_rigid(), modes.ncols() == 0);
        if report.is_rigid() {
            prop_assert_eq!(report.mechanisms(), Some(dense.mechanisms));
            prop_assert_eq!(report.self_stresses(), Some(dense.self_stresses));
        } else {
            // The failing pivot's bead moves in some floppy mode.
            let isopack_rigidity::Verdict::Floppy { dof, .. } = report.verdict else { unreachable!() };
            let index = (0..net.dofs()).find(|&k| net.dof(k) == Some(dof)).unwrap();
            let moved = (0..modes.ncols()).any(|j| modes[(index, j)].abs() > 1e-8);
            prop_assert!(moved, "{} is in no floppy mode", dof);
        }
    }

    #[test]
    fn rigid_motions_are_mechanisms(seed in 0u64..1 << 32, n in 2usize..40, p in 0.3f64..1.0,
                                    frictional: bool) {
        let (packing, positions) = random_network(seed, n, p, frictional, false, 0);
        let law = HertzMindlin::new(&packing.material);
        let mut selection = Selection::whole(n, model(frictional));
        selection.cell = CellDofs::Fixed;
        let net = Network::new(&packing, &law, &selection).unwrap();
        let g = rigidity_matrix(&net).to_dense();
        let d = model(frictional).dofs_per_bead();
        let translation = DVec3::new(0.3, -1.1, 0.6);
        let omega = DVec3::new(-0.4, 0.2, 0.9);
        let mut motions = vec![Mat::<f64>::zeros(net.dofs(), 1)];
        if frictional {
            motions.push(Mat::<f64>::zeros(net.dofs(), 1));
        }
        for (b, r) in positions.iter().enumerate() {
            for a in 0..3 {
                motions[0][(d * b + a, 0)] = translation[a];
                if frictional {
                    motions[1][(d * b + a, 0)] = omega.cross(*r)[a];
                    motions[1][(d * b + 3 + a, 0)] = omega[a];
                }
            }
        }
        for u in &motions {
            let du = &g * u;
            prop_assert!(max_abs(&du) < 1e-12 * 40.0 * max_abs(u));
        }
    }

    #[test]
    fn virial_is_the_strain_rows_of_gtf(seed in 0u64..1 << 32, n in 2usize..40, p in 0.3f64..1.0,
                                        frictional: bool, periodic: bool) {
        let (packing, _, net) = network(seed, n, p, frictional, periodic);
        // Eq. 16 summed from the contact records.
        let virial: DVec3 = packing.contacts.iter()
            .map(|c| (c.normal_force * c.normal() + if frictional { c.tangential } else { DVec3::ZERO }) * c.branch)
            .sum();
        // Gᵀf through the sparse G and a force vector built from the records.
        let mut f = Mat::<f64>::zeros(net.rows(), 1);
        for (k, c) in packing.contacts.iter().enumerate() {
            let force = c.normal_force * c.normal() + c.tangential;
            if frictional {
                for a in 0..3 { f[(3 * k + a, 0)] = force[a]; }
            } else {
                f[(k, 0)] = c.normal_force;
            }
        }
        let gtf = rigidity_matrix(&net).to_dense().transpose() * &f;
        let direct = internal_forces(&net);
        let s = net.dofs() - 3;
        let scale = virial.abs().max_element().max(1.0);
        for a in 0..3 {
            prop_assert!((gtf[(s + a, 0)] - virial[a]).abs() < 1e-12 * scale);
            prop_assert!((direct[s + a] - virial[a]).abs() < 1e-12 * scale);
        }
        for k in 0..net.dofs() {
            prop_assert!((gtf[(k, 0)] - direct[k]).abs() < 1e-12 * scale.max(1.0) * 10.0);
        }
    }
}
