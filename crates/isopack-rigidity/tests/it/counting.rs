//! k, h and rank G against hand counts (Sec. II C 2, IV D 2), by the dense
//! SVD and by the sparse check.

use glam::DVec3;
use isopack_rigidity::{dense_rank, RigidityChecker, DEFAULT_RANK_TOLERANCE};

use crate::common::{fcc_packing, sphere_on_fixed, whole};

/// Eq. 19/20 must hold for every dense count.
fn assert_rank_nullity(r: &isopack_rigidity::DenseRank) {
    assert_eq!(r.dofs + r.self_stresses, r.rows + r.mechanisms);
}

#[test]
fn divalent_sphere_has_one_mechanism_and_one_self_stress() {
    // Fig. 10: 6 degrees of freedom, 2 frictional contacts = 6 rows.
    let n1 = DVec3::new(1.0, 0.2, -0.3);
    let n2 = DVec3::new(-0.7, 0.5, 0.4);
    let (_, net) = sphere_on_fixed(&[n1, n2], 1e-3, true);
    let r = dense_rank(&net, DEFAULT_RANK_TOLERANCE).unwrap();
    assert_eq!((r.dofs, r.rows), (6, 6));
    assert_eq!((r.mechanisms, r.self_stresses, r.rank), (1, 1, 5));
    assert_rank_nullity(&r);
    // The check impedes the rolling and then passes: k = 1, h = 1 again.
    let report = RigidityChecker::default().check(&net).unwrap();
    assert!(report.is_rigid(), "{report:?}");
    assert_eq!(
        report.anchored_bead, None,
        "fixed beads: no trivial mechanism"
    );
    assert_eq!(report.impeded_rollings, vec![0]);
    assert_eq!(report.mechanisms(), Some(1));
    assert_eq!(report.self_stresses(), Some(1));
}

#[test]
fn sphere_with_three_frictionless_contacts_is_isostatic() {
    let normals = [
        DVec3::new(1.0, 0.1, 0.0),
        DVec3::new(-0.4, 1.0, 0.2),
        DVec3::new(0.1, -0.3, 1.0),
    ];
    let (_, net) = sphere_on_fixed(&normals, 1e-3, false);
    let r = dense_rank(&net, DEFAULT_RANK_TOLERANCE).unwrap();
    assert_eq!(
        (r.dofs, r.rows, r.rank, r.mechanisms, r.self_stresses),
        (3, 3, 3, 0, 0)
    );
    // With friction the same sphere has 6 dofs, 9 rows, no mechanism, h = 3.
    let (_, net) = sphere_on_fixed(&normals, 1e-3, true);
    let r = dense_rank(&net, DEFAULT_RANK_TOLERANCE).unwrap();
    assert_eq!(
        (r.dofs, r.rows, r.rank, r.mechanisms, r.self_stresses),
        (6, 9, 6, 0, 3)
    );
    assert_rank_nullity(&r);
}

#[test]
fn coplanar_frictionless_contacts_leave_a_mechanism() {
    // Three normals in the xy plane: the sphere can move along z.
    let normals = [
        DVec3::new(1.0, 0.0, 0.0),
        DVec3::new(-0.5, 0.8, 0.0),
        DVec3::new(-0.5, -0.8, 0.0),
    ];
    let (_, net) = sphere_on_fixed(&normals, 1e-3, false);
    let r = dense_rank(&net, DEFAULT_RANK_TOLERANCE).unwrap();
    assert_eq!((r.rank, r.mechanisms, r.self_stresses), (2, 1, 1));
    let report = RigidityChecker::default().check(&net).unwrap();
    assert!(!report.is_rigid());
}

#[test]
fn frictionless_fcc_counts() {
    // n = 32, z = 12: Nc = 6n, Nf = 3n + 3; k = 3 translations, so
    // rank = 3n and h = Nc − 3n = 3n.
    let p = fcc_packing(2, 0.7405 * 1.003, false);
    let n = p.n();
    assert_eq!(p.contacts.len(), 6 * n);
    let net = whole(&p);
    let r = dense_rank(&net, DEFAULT_RANK_TOLERANCE).unwrap();
    assert_eq!((r.dofs, r.rows), (3 * n + 3, 6 * n));
    assert_eq!((r.rank, r.mechanisms, r.self_stresses), (3 * n, 3, 3 * n));
    let report = RigidityChecker::default().check(&net).unwrap();
    assert!(report.is_rigid(), "{report:?}");
    assert_eq!(report.mechanisms(), Some(r.mechanisms));
    assert_eq!(report.self_stresses(), Some(r.self_stresses));
}

#[test]
fn frictional_fcc_counts() {
    // Nf = 6n + 3, 3Nc = 18n rows; only the 3 translations are mechanisms,
    // so rank = 6n and h = 12n.
    let p = fcc_packing(2, 0.7405 * 1.003, true);
    let n = p.n();
    let net = whole(&p);
    let r = dense_rank(&net, DEFAULT_RANK_TOLERANCE).unwrap();
    assert_eq!((r.dofs, r.rows), (6 * n + 3, 18 * n));
    assert_eq!((r.rank, r.mechanisms, r.self_stresses), (6 * n, 3, 12 * n));
    assert_rank_nullity(&r);
    let report = RigidityChecker::default().check(&net).unwrap();
    assert!(report.is_rigid(), "{report:?}");
    assert_eq!(report.self_stresses(), Some(12 * n));
}

#[test]
fn indeterminacy_of_a_decorated_fcc_follows_eq_34() {
    // Frictional FCC (n = 32, h = 12n) plus 2 divalent beads, each touching
    // two crystal beads: N*_f = 6·34 + 3, k = 3 + 2; each adds 6 dofs, 6
    // rows and one rolling, hence one self-stress (its wedging, Fig. 10):
    // h = 12n + 2.
    use isopack_rigidity::Network;
    let mut p = fcc_packing(2, 0.7405 * 1.003, true);
    let law = isopack_contact::HertzMindlin::new(&p.material);
    // Two crystal contacts, far apart: each new bead sits over one of them.
    let pairs = [0, 100].map(|k| (p.contacts[k].i, p.contacts[k].j));
    for (a, b) in pairs {
        let (sa, sb) = (p.beads.s[a as usize], p.beads.s[b as usize]);
        let mid = p.cell.to_real(sa) + 0.5 * p.cell.separation(sa, sb);
        // Out of the line of a and b, at distance 0.999 from both.
        let half = 0.5 * p.cell.separation(sa, sb).length();
        let up = p.cell.separation(sa, sb).any_orthonormal_vector();
        let centre = mid + (0.999f64.powi(2) - half * half).sqrt() * up;
        let s = p.cell.to_frac(centre);
        let new = p.beads.s.len() as u32;
        p.beads.s.push(isopack_core::Cell::wrap(s));
        for other in [a, b] {
            let branch = p
                .cell
                .separation(p.beads.s[other as usize], p.beads.s[new as usize]);
            p.contacts.push(isopack_core::ContactRecord {
                i: other,
                j: new,
                branch,
                normal_force: law.normal_force(1.0 - branch.length()),
                tangential: DVec3::ZERO,
            });
        }
    }
    let n = p.beads.s.len();
    p.beads = isopack_core::Beads::at_rest(p.beads.s.clone());
    p.contacts.sort_by_key(|c| (c.i, c.j));
    let net = Network::backbone(&p, &vec![true; n]).unwrap();
    let report = RigidityChecker::default().check(&net).unwrap();
    assert!(report.is_rigid(), "{report:?}");
    assert_eq!(report.impeded_rollings, vec![32, 33]);
    let counts = report.indeterminacy(&net).unwrap();
    assert_eq!(counts.mechanisms, 5);
    assert_eq!(counts.self_stresses, 12 * 32 + 2);
    let dense = dense_rank(&net, DEFAULT_RANK_TOLERANCE).unwrap();
    assert_eq!((dense.mechanisms, dense.self_stresses), (5, 12 * 32 + 2));
    // Eq. 34: h/N*_f ≈ (z** − 4)/4, exact up to the 3s of N*_f and k.
    let exact = (3.0 * counts.backbone_contacts as f64 + 3.0 + counts.divalent_beads as f64
        - counts.dofs as f64)
        / counts.dofs as f64;
    assert!((counts.h_per_dof() - exact).abs() < 1e-12);
    let z_star_star = counts.z_star() + 2.0 * counts.x2() / (3.0 * (1.0 - counts.x0()));
    assert!((counts.z_star_star() - z_star_star).abs() < 1e-12);
    assert!((counts.h_per_dof_eq34() - counts.h_per_dof()).abs() < 3.0 / counts.dofs as f64 * 2.0);
    assert!((counts.z0() - (4.0 * (1.0 - counts.x0()) - 2.0 * counts.x2() / 3.0)).abs() < 1e-12);
}
