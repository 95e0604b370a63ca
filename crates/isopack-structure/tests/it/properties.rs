//! Invariants of rattler removal and of the metrics on random networks.

use isopack_core::{DVec3, Friction, Packing};
use isopack_structure::{reduced_moment, Backbone, ContactMotifs, NetworkMetrics, Threshold};
use proptest::prelude::*;

use crate::common::network;

/// The paper's procedure literally: full sweeps over all beads, each
/// recounting contacts with surviving beads, until a sweep removes nothing.
fn reference_backbone(p: &Packing, t: Threshold) -> Vec<bool> {
    let mut alive = vec![true; p.n()];
    loop {
        let mut count = vec![0usize; p.n()];
        for c in &p.contacts {
            let (i, j) = (c.i as usize, c.j as usize);
            if t.carries_force(c.normal_force) && alive[i] && alive[j] {
                count[i] += 1;
                count[j] += 1;
            }
        }
        let doomed: Vec<usize> = (0..p.n())
            .filter(|&b| alive[b] && count[b] < t.min_contacts())
            .collect();
        if doomed.is_empty() {
            return alive;
        }
        for b in doomed {
            alive[b] = false;
        }
    }
}

prop_compose! {
    /// Random networks of up to 40 beads; about a fifth of the forces are
    /// below the paper's tolerance.
    fn random_network()(n in 2usize..40)
        (edges in prop::collection::btree_set((0..n as u32, 0..n as u32), 0..160),
         forces in prop::collection::vec(prop_oneof![1 => 0.0..1e-4f64, 4 => 1e-4..3.0f64], 160),
         slip in prop::collection::vec(0.0..0.3f64, 160),
         frictional in any::<bool>(),
         n in Just(n))
        -> Packing
    {
        let contacts: Vec<(u32, u32, f64, DVec3)> = edges
            .into_iter()
            .filter(|(i, j)| i < j)
            .zip(forces.iter().zip(&slip))
            .map(|((i, j), (&f, &s))| (i, j, f, DVec3::new(0.0, s * f, 0.0)))
            .collect();
        let friction = if frictional { Friction::Coulomb(0.3) } else { Friction::None };
        network(n, &contacts, friction)
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn backbone_is_the_paper_fixed_point(p in random_network()) {
        let t = Threshold::paper(p.material.friction());
        let b = Backbone::identify(&p, t).expect("valid");
        prop_assert_eq!(&b.in_backbone, &reference_backbone(&p, t));
        for (bead, &kept) in b.in_backbone.iter().enumerate() {
            if kept {
                prop_assert!(b.valence[bead] as usize >= t.min_contacts(), "bead {} under threshold", bead);
            } else {
                prop_assert_eq!(b.valence[bead], 0);
            }
        }
        for &c in &b.contacts {
            let r = &p.contacts[c];
            prop_assert!(t.carries_force(r.normal_force));
            prop_assert!(b.in_backbone[r.i as usize] && b.in_backbone[r.j as usize]);
        }
    }

    #[test]
    fn distribution_is_consistent_with_z(p in random_network()) {
        let (b, m) = NetworkMetrics::of_packing(&p).expect("valid");
        let total: f64 = m.contact_distribution.iter().sum();
        prop_assert!((total - 1.0).abs() < 1e-12);
        let mean: f64 = m.contact_distribution.iter().enumerate().map(|(i, x)| i as f64 * x).sum();
        prop_assert!((mean - m.z).abs() < 1e-12);
        prop_assert_eq!(m.contact_distribution[0], m.x0);
        prop_assert_eq!(b.rattlers.len() as f64 / p.n() as f64, m.x0);
        if let Some(z_star) = m.z_star {
            prop_assert!((z_star * (1.0 - m.x0) - m.z).abs() < 1e-12);
        }
        if let (Some(x1), Some(m1), Some(m2)) = (m.forces.x1, m.forces.m1, m.forces.m2) {
            prop_assert!((0.0..=1.0).contains(&x1));
            prop_assert!(m1 >= 0.0 && m2 >= 0.0 && m1 <= 0.3 + 1e-12 && m2 <= 0.3 + 1e-12);
        }
    }

    /// Triangle and tetrahedron counts equal brute-force counts over all
    /// triples and quadruples of backbone beads.
    #[test]
    fn motifs_match_brute_force(p in random_network()) {
        let t = Threshold::paper(p.material.friction());
        let b = Backbone::identify(&p, t).expect("valid");
        let n = p.n();
        let mut touch = vec![vec![false; n]; n];
        for &c in &b.contacts {
            let r = &p.contacts[c];
            touch[r.i as usize][r.j as usize] = true;
            touch[r.j as usize][r.i as usize] = true;
        }
        let (mut triangles, mut tetrahedra) = (0, 0);
        for i in 0..n {
            for j in i + 1..n {
                for k in j + 1..n {
                    if touch[i][j] && touch[i][k] && touch[j][k] {
                        triangles += 1;
                        tetrahedra += (k + 1..n)
                            .filter(|&l| touch[i][l] && touch[j][l] && touch[k][l])
                            .count();
                    }
                }
            }
        }
        let m = ContactMotifs::new(&p, &b);
        prop_assert_eq!(m.triangles, triangles);
        prop_assert_eq!(m.tetrahedra, tetrahedra);
    }

    #[test]
    fn moments_of_constant_forces_are_one(f in 1e-6..1e6f64, k in 1usize..50, alpha in 0.5..3.0f64) {
        let forces = vec![f; k];
        let z = reduced_moment(&forces, alpha).expect("defined");
        prop_assert!((z - 1.0).abs() < 1e-12, "Z({}) = {}", alpha, z);
    }

    #[test]
    fn moments_are_scale_free_and_at_least_one(forces in prop::collection::vec(1e-3..10.0f64, 1..50), scale in 1e-3..1e3f64) {
        let z2 = reduced_moment(&forces, 2.0).expect("defined");
        let scaled: Vec<f64> = forces.iter().map(|f| f * scale).collect();
        let z2s = reduced_moment(&scaled, 2.0).expect("defined");
        prop_assert!(z2 >= 1.0 - 1e-12, "Jensen: Z(2) = {}", z2);
        prop_assert!((z2 - z2s).abs() < 1e-9 * z2);
    }
}
