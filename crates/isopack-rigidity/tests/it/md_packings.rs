//! Real packings from `isopack-md` (Sec. III B 2, IV D 2): a frictionless
//! backbone is rigid and nearly isostatic (eq. 20); a frictional one has no
//! mechanism besides the divalent rollings. n = 500 at κ = 39000 keeps the
//! MD runs to seconds; the paper's n = 4000 states are checked by
//! `cargo xtask` (docs/RESULTS.md).

use glam::DVec3;
use isopack_core::{Friction, Material, Packing};
use isopack_md::{random_loose_packing, Equilibrium, Md, MdParams, RunOutcome};
use isopack_rigidity::{
    dense_rank, equilibrium_residual, Network, RigidityChecker, DEFAULT_RANK_TOLERANCE,
};
use isopack_structure::{Backbone, Threshold};

/// Compresses a seeded gas at P = 1 to equilibrium (the paper's criteria),
/// zeroing velocities once on the way so rattlers stop flying.
fn equilibrated(n: usize, mu: f64, seed: u64) -> Packing {
    let material =
        Material::from_kappa(39000.0, 0.3, Friction::from_mu(mu).unwrap(), 0.98).unwrap();
    let gas = random_loose_packing(n, 0.3, seed, material).unwrap();
    let mut md = Md::new(gas, MdParams::new(material)).unwrap();
    let criteria = Equilibrium::paper();
    md.run(&criteria, 60.0, &mut |_| {}).unwrap();
    md.zero_velocities();
    let report = md.run(&criteria, 400.0, &mut |_| {}).unwrap();
    assert_eq!(report.outcome, RunOutcome::Equilibrium, "{report:?}");
    md.packing()
}

/// The backbone mask of Sec. III E 1, by `isopack_structure::Backbone` with
/// the paper's threshold for the packing's friction.
fn backbone(p: &Packing) -> Vec<bool> {
    let threshold = Threshold::paper(p.material.friction());
    Backbone::identify(p, threshold).unwrap().in_backbone
}

#[test]
fn frictionless_md_backbone_is_rigid_and_nearly_isostatic() {
    let p = equilibrated(500, 0.0, 1);
    let net = Network::backbone(&p, &backbone(&p)).unwrap();
    // The MD engine's equilibrium, cross-checked through Gᵀf (eq. 15).
    let res = equilibrium_residual(&net, DVec3::ONE);
    assert!(res.max_force().unwrap().1 < 1e-4, "{:?}", res.max_force());
    assert!(res.stress_error() < 1e-4, "{}", res.stress_error());
    let report = RigidityChecker::default().check(&net).unwrap();
    assert!(report.is_rigid(), "{:?}", report.verdict);
    assert_eq!(report.mechanisms(), Some(3));
    // Eq. 20: h = Nc − 3n*; isostatic up to a few contacts per hundred
    // beads (the paper's z* = 6.074 gives h ≈ 0.037 n*).
    let h = report.self_stresses().unwrap();
    assert_eq!(h, net.contacts() - 3 * net.free_beads());
    assert!(h as f64 <= 0.06 * net.free_beads() as f64, "h = {h}");
    // The dense SVD agrees.
    let dense = dense_rank(&net, DEFAULT_RANK_TOLERANCE).unwrap();
    assert_eq!((dense.mechanisms, dense.self_stresses), (3, h));
}

#[test]
fn frictional_md_backbone_has_only_divalent_mechanisms() {
    let p = equilibrated(500, 0.3, 2);
    let keep = backbone(&p);
    let net = Network::backbone(&p, &keep).unwrap();
    let res = equilibrium_residual(&net, DVec3::ONE);
    assert!(res.max_force().unwrap().1 < 1e-4);
    assert!(res.max_torque().unwrap().1 < 1e-4);
    let report = RigidityChecker::default().check(&net).unwrap();
    // Passing with the 3 translations and the rollings impeded proves
    // k = 3 + (number of divalent beads): both kinds are always mechanisms.
    assert!(report.is_rigid(), "{:?}", report.verdict);
    let divalent = net.contact_counts().iter().filter(|&&z| z == 2).count();
    assert!(
        divalent > 0,
        "the seeded sample has divalent beads (7 when written)"
    );
    assert_eq!(report.impeded_rollings.len(), divalent);
    let counts = report.indeterminacy(&net).unwrap();
    assert_eq!(counts.mechanisms, 3 + divalent);
    // Hyperstatic, as the paper finds for frictional packings.
    assert!(counts.h_per_dof() > 0.0);
    // No two divalent beads touch (Sec. IV D 2).
    let counts_per_bead = net.contact_counts();
    let local: std::collections::BTreeMap<u32, usize> = net
        .free_bead_indices()
        .iter()
        .enumerate()
        .map(|(l, &b)| (b, l))
        .collect();
    for c in p
        .contacts
        .iter()
        .filter(|c| keep[c.i as usize] && keep[c.j as usize])
    {
        let (i, j) = (local[&c.i], local[&c.j]);
        assert!(
            !(counts_per_bead[i] == 2 && counts_per_bead[j] == 2),
            "divalent pair {}-{}",
            c.i,
            c.j
        );
    }
}
