//! Definition II: rattlers settled onto a frozen backbone, against a
//! pocket and a leaning pair whose resting points and contact forces are
//! known in closed form, and against the invariants of the quasi-static,
//! frictionless limit (no overlap, at least three compressive contacts
//! per rattler, each rattler's force balanced by them).

use isopack_core::{Cell, DVec3, Friction, Packing};
use isopack_structure::{settle_rattlers_under, Backbone, Settled, Threshold};
use proptest::prelude::*;

use crate::common::free_beads;

/// A backbone made by hand: `rattlers` are the rattlers, every other bead
/// is frozen (valences 0: only the new contacts are counted).
fn backbone(n: usize, rattlers: &[u32]) -> Backbone {
    let in_backbone: Vec<bool> = (0..n as u32).map(|b| !rattlers.contains(&b)).collect();
    Backbone {
        in_backbone,
        rattlers: rattlers.to_vec(),
        contacts: Vec::new(),
        valence: vec![0; n],
        sweeps: 1,
        threshold: Threshold::paper(Friction::None),
    }
}

fn packing_at(lengths: DVec3, real: &[DVec3]) -> Packing {
    let cell = Cell::new(lengths).expect("valid");
    free_beads(cell, real.iter().map(|&r| cell.to_frac(r)).collect())
}

/// Real position of bead `b` after settling, nearest to `near`.
fn position(p: &Packing, settled: &Settled, b: usize, near: DVec3) -> DVec3 {
    let s_near = p.cell.to_frac(near);
    near + p.cell.separation(s_near, settled.s[b])
}

/// Three frozen beads in an equilateral triangle of side 1.2 at z = 5 and
/// a rattler above, off-centre, pushed down: it lands on one bead, slides
/// onto a second, rolls along the circle of the two into the pocket and
/// rests touching all three, at the height √(1 − R²) above the triangle's
/// centre (R = 1.2/√3 its circumradius).
#[test]
fn rattler_comes_to_rest_in_a_pocket() {
    let centre = DVec3::new(5.0, 5.0, 5.0);
    let side = 1.2;
    let radius = side / 3f64.sqrt();
    let mut beads: Vec<DVec3> = (0..3)
        .map(|k| {
            let t = k as f64 * std::f64::consts::TAU / 3.0;
            centre + radius * DVec3::new(t.cos(), t.sin(), 0.0)
        })
        .collect();
    beads.push(centre + DVec3::new(0.31, -0.07, 1.6));
    let p = packing_at(DVec3::splat(10.0), &beads);
    let bb = backbone(4, &[3]);
    let settled = settle_rattlers_under(&p, &bb, |_| -DVec3::Z, 100).expect("settles");
    assert!(settled.unsettled.is_empty());
    let rest = position(&p, &settled, 3, centre);
    let expected = centre + DVec3::Z * (1.0 - radius * radius).sqrt();
    assert!(
        (rest - expected).length() < 1e-9,
        "rests at {rest}, expected {expected}"
    );
    let mut supports: Vec<u32> = settled.contacts.iter().map(|&(_, q)| q).collect();
    supports.sort();
    assert_eq!(supports, vec![0, 1, 2]);
    // Three equal reactions carry the unit weight: 3λ·√(1 − R²) = 1.
    for &f in &settled.forces {
        assert!((3.0 * f * (1.0 - radius * radius).sqrt() - 1.0).abs() < 1e-9);
    }
    assert_eq!(settled.valence, vec![1, 1, 1, 3]);
    assert_eq!(settled.rattler_pairs, 0);
    // z^II = 2·3/4 and x3 = 1/4, x1 = 3/4.
    assert!((settled.z() - 1.5).abs() < 1e-15);
    let x = settled.contact_distribution();
    assert_eq!((x[1], x[3]), (0.75, 0.25));
}

/// A second rattler dropped onto the first one, which rests in a pocket:
/// the first is pushed by the second (N_rr = 1) and both rest, with three
/// new contacts per rattler in all (the isostatic count: 6 contacts for
/// 2 × 3 degrees of freedom).
#[test]
fn a_rattler_supports_another() {
    let centre = DVec3::new(5.0, 5.0, 5.0);
    let radius = 1.2 / 3f64.sqrt();
    let mut beads: Vec<DVec3> = (0..3)
        .map(|k| {
            let t = k as f64 * std::f64::consts::TAU / 3.0;
            centre + radius * DVec3::new(t.cos(), t.sin(), 0.0)
        })
        .collect();
    // Rattler 3 lands in the pocket; two frozen beads beside its resting
    // point make, with it, a pocket for rattler 6 above.
    let top = centre + DVec3::Z * (1.0 - radius * radius).sqrt();
    beads.push(centre + DVec3::new(0.02, 0.01, 1.2));
    beads.push(top + DVec3::new(0.9, 0.0, 0.3));
    beads.push(top + DVec3::new(0.45, 0.78, 0.3));
    let apex = (top + beads[4] + beads[5]) / 3.0;
    beads.push(apex + DVec3::new(0.01, -0.02, 2.0));
    let p = packing_at(DVec3::splat(12.0), &beads);
    let bb = backbone(7, &[3, 6]);
    let settled = settle_rattlers_under(&p, &bb, |_| -DVec3::Z, 1000).expect("settles");
    assert!(settled.unsettled.is_empty(), "{:?}", settled.unsettled);
    assert!(settled.contacts.contains(&(3, 6)), "{:?}", settled.contacts);
    assert_eq!(settled.rattler_pairs, 1);
    assert_eq!(settled.contacts.len(), 6, "{:?}", settled.contacts);
    assert_balanced(&p, &settled, &bb.rattlers, |_| -DVec3::Z);
}

/// Two rattlers that lean on each other: A rests on three frozen beads
/// and on B, B on two frozen beads and on A, and neither force lies in the
/// cone of its own frozen beads' normals (so neither can rest without the
/// other, and one-by-one settling leaves both waiting). Built from its
/// resting state: A at the origin, B at x̂, B's frozen normals (0, ±1, 1)/√2
/// and force −(1, 0, 1)/√2, so B's reactions are λ_AB = 1/√2 and 1/2 on
/// each frozen bead; A's frozen normals (0, ±1, 1)/√2 and (1, 0, 2)/√5
/// with reaction 1/2 on the last and μ on the first two, μ fixed by a unit
/// force on A. Started 0.05 a away, both must return there.
#[test]
fn leaning_rattlers_settle_together() {
    let s2 = 2f64.sqrt();
    let lambda_ab = 1.0 / s2;
    let (up_y, down_y) = (
        DVec3::new(0.0, 1.0, 1.0) / s2,
        DVec3::new(0.0, -1.0, 1.0) / s2,
    );
    let back = DVec3::new(1.0, 0.0, 2.0) / 5f64.sqrt();
    // f_A = λ_AB x̂ − μ(n1 + n2) − ½ n3 with |f_A| = 1: n1 + n2 = √2 ẑ.
    let rest_x = lambda_ab - 0.5 * back.x;
    let mu = ((1.0 - rest_x * rest_x).sqrt() - 0.5 * back.z) / s2;
    assert!(mu > 0.0);
    let force_a = DVec3::new(rest_x, 0.0, -(mu * s2 + 0.5 * back.z));
    let force_b = -DVec3::new(1.0, 0.0, 1.0) / s2;
    let (a_rest, b_rest) = (DVec3::splat(5.0), DVec3::new(6.0, 5.0, 5.0));
    let frozen_a = [up_y, down_y, back];
    let frozen_b = [up_y, down_y];
    // The premise: neither rattler's force is held by its frozen beads.
    assert!(!in_cone(-force_a, &frozen_a) && -force_b.x > 0.0);
    let mut beads: Vec<DVec3> = frozen_a.iter().map(|&n| a_rest - n).collect();
    beads.extend(frozen_b.iter().map(|&n| b_rest - n));
    beads.push(a_rest + DVec3::new(-0.03, 0.02, 0.04));
    beads.push(b_rest + DVec3::new(0.04, -0.01, 0.03));
    let p = packing_at(DVec3::splat(10.0), &beads);
    let bb = backbone(7, &[5, 6]);
    let force = |b: u32| if b == 5 { force_a } else { force_b };
    let settled = settle_rattlers_under(&p, &bb, force, 1000).expect("settles");
    assert!(settled.unsettled.is_empty(), "{:?}", settled.unsettled);
    for (b, expected) in [(5, a_rest), (6, b_rest)] {
        let rest = position(&p, &settled, b, expected);
        assert!((rest - expected).length() < 1e-9, "{b} at {rest}");
    }
    let expected = [
        ((5, 0), mu),
        ((5, 1), mu),
        ((5, 2), 0.5),
        ((5, 6), lambda_ab),
        ((6, 3), 0.5),
        ((6, 4), 0.5),
    ];
    let mut got: Vec<((u32, u32), f64)> = settled
        .contacts
        .iter()
        .copied()
        .zip(settled.forces.iter().copied())
        .collect();
    got.sort_by_key(|&(pair, _)| pair);
    assert_eq!(got.len(), expected.len(), "{got:?}");
    for ((pair, f), (want, w)) in got.into_iter().zip(expected) {
        assert_eq!(pair, want);
        assert!((f - w).abs() < 1e-9, "{pair:?}: {f} against {w}");
    }
    assert_eq!(settled.rattler_pairs, 1);
}

/// Whether `v` is a non-negative combination of three independent
/// `normals` (Cramer's rule).
fn in_cone(v: DVec3, normals: &[DVec3; 3]) -> bool {
    let [a, b, c] = *normals;
    let det = a.dot(b.cross(c));
    [v.dot(b.cross(c)), a.dot(v.cross(c)), a.dot(b.cross(v))]
        .iter()
        .all(|&x| x / det >= 0.0)
}

/// Every rattler touches its contacts (distance a), has at least three of
/// them, each compressive, and their forces balance its own, |f + Σ λ n|
/// < 1e-8 |f|; no bead overlaps a rattler.
fn assert_balanced(p: &Packing, settled: &Settled, rattlers: &[u32], force: impl Fn(u32) -> DVec3) {
    let s = &settled.s;
    let mut balance: Vec<DVec3> = rattlers.iter().map(|&r| force(r).normalize()).collect();
    let mut count = vec![0; rattlers.len()];
    let slot = |b: u32| rattlers.iter().position(|&r| r == b);
    for (&(a, b), &f) in settled.contacts.iter().zip(&settled.forces) {
        assert!(f > 0.0, "contact {a}-{b} pulls: {f}");
        let branch = p.cell.separation(s[b as usize], s[a as usize]);
        assert!(
            (branch.length() - 1.0).abs() < 1e-9,
            "{a}-{b} at {}",
            branch.length()
        );
        for (bead, sign) in [(a, 1.0), (b, -1.0)] {
            if let Some(k) = slot(bead) {
                balance[k] += sign * f * branch.normalize();
                count[k] += 1;
            }
        }
    }
    for (k, &r) in rattlers.iter().enumerate() {
        assert!(count[k] >= 3, "rattler {r} has {} contacts", count[k]);
        assert!(
            balance[k].length() < 1e-8,
            "rattler {r} unbalanced by {}",
            balance[k]
        );
        for b in (0..p.n()).filter(|&b| b != r as usize) {
            let d = p.cell.separation(s[r as usize], s[b]).length();
            assert!(d > 1.0 - 1e-9, "rattler {r} overlaps {b} (distance {d})");
        }
    }
}

/// FCC of 4·3³ beads, nearest distance 1.15 a, with `holes` emptied and a
/// rattler put back near each hole's site.
fn caged(holes: &[usize], offsets: &[DVec3]) -> (Packing, Vec<u32>) {
    let spacing: f64 = 1.15;
    let phi = std::f64::consts::PI / (3.0 * 2f64.sqrt()) / spacing.powi(3);
    let (cell, mut s) = isopack_core::fcc(3, 1.0, phi).expect("valid FCC");
    for (&h, &offset) in holes.iter().zip(offsets) {
        s[h] = Cell::wrap(s[h] + cell.to_frac(offset));
    }
    let rattlers = holes.iter().map(|&h| h as u32).collect();
    (free_beads(cell, s), rattlers)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Whatever the forces, and with neighbouring holes (rattlers that
    /// lean on each other): every rattler settles, without overlap, on at
    /// least three compressive contacts that balance its force.
    #[test]
    fn settled_rattlers_rest_on_balanced_contacts(
        holes in proptest::collection::btree_set(0usize..32, 1..10),
        dirs in proptest::collection::vec((-1.0..1.0f64, 0.0..std::f64::consts::TAU), 10),
        offs in proptest::collection::vec((-0.05..0.05f64, -0.05..0.05f64, -0.05..0.05f64), 10),
    ) {
        let holes: Vec<usize> = holes.into_iter().collect();
        let offsets: Vec<DVec3> = offs.iter().map(|&(x, y, z)| DVec3::new(x, y, z)).collect();
        let (p, rattlers) = caged(&holes, &offsets);
        let force = |b: u32| {
            let k = rattlers.iter().position(|&r| r == b).expect("a rattler");
            let (z, phi) = dirs[k];
            let rho = (1.0 - z * z).sqrt();
            DVec3::new(rho * phi.cos(), rho * phi.sin(), z)
        };
        let bb = backbone(p.n(), &rattlers);
        let settled = settle_rattlers_under(&p, &bb, force, 10_000).expect("settles");
        prop_assert!(settled.unsettled.is_empty(), "{:?}", settled.unsettled);
        assert_balanced(&p, &settled, &rattlers, force);
    }
}

/// A rattler that no backbone holds (one frozen bead off its path, the
/// force along z) falls without end in the periodic cell: the settling
/// must give it up as unsettled once it has left any possible cage (one
/// diameter), not carry it through the packing.
#[test]
fn an_uncaged_rattler_is_given_up_after_one_diameter() {
    let start = DVec3::new(5.0, 5.0, 5.0);
    let p = packing_at(DVec3::splat(10.0), &[DVec3::new(1.0, 1.0, 1.0), start]);
    let bb = backbone(2, &[1]);
    let settled = settle_rattlers_under(&p, &bb, |_| -DVec3::Z, 100).expect("settles");
    assert_eq!(settled.unsettled, vec![1]);
    let moved = (position(&p, &settled, 1, start) - start).length();
    assert!(
        (0.5..=1.1).contains(&moved),
        "moved {moved} a before being given up"
    );
}

/// The pocket of `rattler_comes_to_rest_in_a_pocket` with a fourth frozen
/// bead beside the rattler's resting point, 5e-4 a from touching it: a
/// count at a resolution finer than that gap sees definition II's
/// valences; a coarser one counts the near pair as a contact at both ends.
#[test]
fn a_near_pair_counts_as_a_contact_only_past_its_gap() {
    let centre = DVec3::new(5.0, 5.0, 5.0);
    let radius = 1.2 / 3f64.sqrt();
    let rest = centre + DVec3::Z * (1.0 - radius * radius).sqrt();
    let mut beads: Vec<DVec3> = (0..3)
        .map(|k| {
            let t = k as f64 * std::f64::consts::TAU / 3.0;
            centre + radius * DVec3::new(t.cos(), t.sin(), 0.0)
        })
        .collect();
    // Opposite the side the rattler comes from, so it never touches it.
    beads.push(rest - DVec3::X * (1.0 + 5e-4));
    beads.push(centre + DVec3::new(0.31, -0.07, 1.6));
    let p = packing_at(DVec3::splat(10.0), &beads);
    let bb = backbone(5, &[4]);
    let settled = settle_rattlers_under(&p, &bb, |_| -DVec3::Z, 100).expect("settles");
    assert!((position(&p, &settled, 4, centre) - rest).length() < 1e-9);
    assert_eq!(settled.valence, vec![1, 1, 1, 0, 3]);
    for gap in [0.0, 1e-4, 4.9e-4] {
        let within = settled.valence_within(&p, &bb, gap).unwrap();
        assert_eq!(within, settled.valence, "gap {gap}");
    }
    for gap in [5.1e-4, 1e-3] {
        let within = settled.valence_within(&p, &bb, gap).unwrap();
        assert_eq!(within, vec![1, 1, 1, 1, 4], "gap {gap}");
    }
    let error = settled.valence_within(&p, &bb, -1e-3).unwrap_err();
    assert!(error.to_string().contains("gap"), "{error}");
}
