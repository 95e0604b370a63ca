//! The floppy-mode check: what it reports when it fails, the divalent
//! mechanism of Fig. 10 / App. E, reuse of the symbolic factorisation and
//! determinism.

use faer::Side;
use glam::DVec3;
use isopack_contact::HertzMindlin;
use isopack_rigidity::{
    floppy_modes, rigidity_matrix, BeadRole, CellDofs, CheckParams, ContactModel, Dof, Network,
    RigidityChecker, RigidityError, Selection, Verdict, DEFAULT_RANK_TOLERANCE,
};

use crate::common::{fcc_packing, sphere_on_fixed};

fn fig10() -> (DVec3, DVec3, Network) {
    let n1 = DVec3::new(1.0, 0.2, -0.3).normalize();
    let n2 = DVec3::new(-0.7, 0.5, 0.4).normalize();
    let (_, net) = sphere_on_fixed(&[n1, n2], 1e-3, true);
    (n1, n2, net)
}

#[test]
fn divalent_self_stress_lies_along_the_line_of_contact_points() {
    let (n1, n2, net) = fig10();
    let g = rigidity_matrix(&net).to_dense();
    // ker Gᵀ = ker G Gᵀ: the eigenvector of the smallest eigenvalue.
    let ggt = &g * g.transpose();
    let eig = ggt.self_adjoint_eigen(Side::Lower).unwrap();
    assert!(eig.S()[0].abs() < 1e-12 && eig.S()[1] > 1e-3);
    let f = eig.U().col(0);
    let f1 = DVec3::new(f[0], f[1], f[2]);
    let f2 = DVec3::new(f[3], f[4], f[5]);
    // Both contacts carry opposite forces along p2 − p1 (Fig. 10a).
    let line = ((1.0 - 1e-3) / 2.0 * (n2 - n1)).normalize();
    assert!((f1 + f2).length() < 1e-12);
    assert!(
        f1.normalize().cross(line).length() < 1e-12,
        "f1 = {f1}, line = {line}"
    );
}

#[test]
fn divalent_mechanism_is_the_free_rolling_of_appendix_e() {
    let (n1, n2, net) = fig10();
    // The kernel of G (the two neighbours are fixed) is one mode.
    let g = rigidity_matrix(&net).to_dense();
    let gtg = g.transpose() * &g;
    let eig = gtg.self_adjoint_eigen(Side::Lower).unwrap();
    assert!(eig.S()[0].abs() < 1e-12 && eig.S()[1] > 1e-3);
    let m = eig.U().col(0);
    let v = DVec3::new(m[0], m[1], m[2]);
    let omega = DVec3::new(m[3], m[4], m[5]);
    // Eqs. E1–E2 with ω0 = 1: Ω = 2e along the line of the neighbours'
    // centres, v = D t orthogonal to the plane of the centres, D the
    // distance from the centre to that line.
    let e = (n2 - n1).normalize();
    let t = n1.cross(n2).normalize();
    let a = 1.0 - 1e-3;
    let d = a * (1.0 - e.dot(n1).powi(2)).sqrt();
    let scale = omega.dot(e) / 2.0;
    assert!((omega - 2.0 * scale * e).length() < 1e-9 * omega.length());
    // v = ω0 D t, up to the orientation of t.
    let expected = scale * d * t;
    assert!(
        (v - expected).length() < 1e-9 || (v + expected).length() < 1e-9,
        "v = {v}, expected ±{expected}"
    );
    // And the check's impeding spring removes exactly that mode.
    let modes = floppy_modes(&net, &CheckParams::default(), DEFAULT_RANK_TOLERANCE).unwrap();
    assert_eq!(modes.ncols(), 0);
}

#[test]
fn failing_pivot_names_the_bead_without_contacts() {
    // FCC backbone where bead 7 is kept free but loses all its contacts.
    let p = fcc_packing(2, 0.7405 * 1.003, false);
    let mask: Vec<bool> = p.contacts.iter().map(|c| c.i != 7 && c.j != 7).collect();
    let law = HertzMindlin::new(&p.material);
    let mut selection = Selection::whole(p.n(), ContactModel::Frictionless);
    selection.contacts = Some(mask);
    let net = Network::new(&p, &law, &selection).unwrap();
    let report = RigidityChecker::default().check(&net).unwrap();
    match report.verdict {
        Verdict::Floppy { dof, .. } => assert_eq!(dof.bead(), Some(7), "{dof}"),
        Verdict::PositiveDefinite => panic!("bead 7 is free to move"),
    }
    match report.require_rigid() {
        Err(RigidityError::Floppy { dof, .. }) => assert_eq!(dof.bead(), Some(7)),
        other => panic!("expected a Floppy error, got {other:?}"),
    }
    let modes = floppy_modes(&net, &CheckParams::default(), DEFAULT_RANK_TOLERANCE).unwrap();
    assert_eq!(modes.ncols(), 3, "bead 7 translates freely in 3 directions");
    for j in 0..modes.ncols() {
        for k in 0..modes.nrows() {
            if modes[(k, j)].abs() > 1e-9 {
                let dof = net.dof(k).unwrap();
                assert_eq!(dof.bead(), Some(7), "mode {j} moves {dof}");
            }
        }
    }
}

#[test]
fn a_monovalent_frictional_bead_fails_the_check() {
    // Frictional FCC with bead 3 keeping a single contact.
    let p = fcc_packing(2, 0.7405 * 1.003, true);
    let keep = p
        .contacts
        .iter()
        .position(|c| c.i == 3 || c.j == 3)
        .unwrap();
    let mask: Vec<bool> = p
        .contacts
        .iter()
        .enumerate()
        .map(|(k, c)| k == keep || (c.i != 3 && c.j != 3))
        .collect();
    let law = HertzMindlin::new(&p.material);
    let mut selection = Selection::whole(p.n(), ContactModel::Frictional);
    selection.contacts = Some(mask);
    let net = Network::new(&p, &law, &selection).unwrap();
    let report = RigidityChecker::default().check(&net).unwrap();
    let Verdict::Floppy { dof, .. } = report.verdict else {
        panic!("a bead on one contact has 3 free rotations and 2 translations")
    };
    assert_eq!(dof.bead(), Some(3), "{dof}");
}

#[test]
fn symbolic_factorisation_is_reused_for_the_same_pattern() {
    let p = fcc_packing(2, 0.7405 * 1.003, true);
    let mut checker = RigidityChecker::default();
    let first = checker.check(&crate::common::whole(&p)).unwrap();
    // Same contacts, stiffer material: same pattern, new values.
    let mut stiffer = p.clone();
    stiffer.material =
        isopack_core::Material::from_kappa(181000.0, 0.3, p.material.friction(), 0.98).unwrap();
    let second = checker.check(&crate::common::whole(&stiffer)).unwrap();
    assert!(!first.symbolic_reused && second.symbolic_reused);
    assert!(first.is_rigid() && second.is_rigid());
    assert_eq!(first.nnz_l, second.nnz_l);
    // A different pattern (bead 0 excluded) gets a fresh factorisation.
    let mut mask = vec![true; p.n()];
    mask[0] = false;
    let law = HertzMindlin::new(&p.material);
    let net = Network::new(
        &p,
        &law,
        &Selection::backbone(&mask, ContactModel::Frictional),
    )
    .unwrap();
    assert_eq!(net.free_beads(), p.n() - 1);
    assert_eq!(
        net.contacts(),
        p.contacts.len() - 12,
        "bead 0's 12 contacts are dropped"
    );
    assert_eq!(net.dofs(), 6 * (p.n() - 1) + 3);
    assert!(!checker.check(&net).unwrap().symbolic_reused);
}

#[test]
fn check_is_deterministic() {
    let (p, _) = crate::common::random_cluster(11, 40, 0.5, true);
    let net = crate::common::whole(&p);
    let a = RigidityChecker::default().check(&net).unwrap();
    let b = RigidityChecker::default().check(&net).unwrap();
    assert_eq!(a, b);
    assert_eq!(
        a.min_relative_pivot.to_bits(),
        b.min_relative_pivot.to_bits()
    );
}

#[test]
fn fixed_cell_removes_the_strain_dofs() {
    let p = fcc_packing(2, 0.7405 * 1.003, false);
    let law = HertzMindlin::new(&p.material);
    let selection = Selection {
        roles: vec![BeadRole::Free; p.n()],
        contacts: None,
        cell: CellDofs::Fixed,
        model: ContactModel::Frictionless,
    };
    let net = Network::new(&p, &law, &selection).unwrap();
    assert_eq!(net.dofs(), 3 * p.n());
    assert!(matches!(
        net.dof(net.dofs() - 1).unwrap(),
        Dof::Translation { axis: 2, .. }
    ));
    assert_eq!(net.dof(net.dofs()), None);
    assert!(RigidityChecker::default().check(&net).unwrap().is_rigid());
}
