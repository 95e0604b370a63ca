//! Network metrics against closed forms and hand computations.

use isopack_core::{DVec3, Friction};
use isopack_structure::{reduced_moment, NetworkMetrics};

use crate::common::{fcc_at_contact, network, PHI_FCC};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1.0)
}

#[test]
fn fcc_crystal_is_twelve_coordinated() {
    let p = fcc_at_contact(2, Friction::None);
    let (_, m) = NetworkMetrics::of_packing(&p).expect("valid");
    assert_eq!(m.z, 12.0);
    assert_eq!(m.z_star, Some(12.0));
    assert_eq!(m.x0, 0.0);
    assert_eq!(m.x2, 0.0);
    assert_eq!(m.contact_distribution.len(), 13);
    assert_eq!(m.contact_distribution[12], 1.0);
    assert_eq!(m.z2, Some(1.0));
    assert_eq!(m.forces.m1, None, "no contact above the mean");
    assert_eq!(m.forces.m2, Some(0.0));
    assert_eq!(m.forces.x1, Some(0.0));
    assert!(close(m.solid_fraction, PHI_FCC, 1e-12));
}

/// Eq. 22 against the virial pressure P = (1/3Ω) Σ N |branch| computed
/// from the contacts, for an FCC crystal with unequal forces.
#[test]
fn eq22_pressure_matches_virial_stress() {
    let mut p = fcc_at_contact(2, Friction::None);
    for (k, c) in p.contacts.iter_mut().enumerate() {
        c.normal_force = 0.5 + (k % 7) as f64 * 0.1;
    }
    let virial: f64 = p
        .contacts
        .iter()
        .map(|c| c.normal_force * c.branch.length())
        .sum::<f64>()
        / (3.0 * p.cell.volume());
    let (_, m) = NetworkMetrics::of_packing(&p).expect("valid");
    let eq22 = m.pressure_eq22.expect("backbone present");
    assert!(close(eq22, virial, 1e-9), "{eq22} vs {virial}");
}

#[test]
fn moments_of_small_lists() {
    assert_eq!(
        reduced_moment(&[1.0, 2.0, 3.0], 2.0),
        Some(14.0 / 3.0 / 4.0)
    );
    assert_eq!(reduced_moment(&[], 2.0), None);
    assert_eq!(reduced_moment(&[0.0, 0.0], 2.0), None);
    let z1 = reduced_moment(&[0.3, 7.0, 1.1], 1.0).expect("defined");
    assert!(close(z1, 1.0, 1e-15));
}

/// Exponentially distributed forces: Z(2) = Γ(3) = 2, Z(5/3) = Γ(8/3).
#[test]
fn moments_of_an_exponential_distribution() {
    let k = 200_000;
    // Quantiles of the unit exponential: a deterministic sample.
    let forces: Vec<f64> = (0..k)
        .map(|q| -(1.0 - (q as f64 + 0.5) / k as f64).ln())
        .collect();
    let z2 = reduced_moment(&forces, 2.0).expect("defined");
    let z53 = reduced_moment(&forces, 5.0 / 3.0).expect("defined");
    let gamma_8_3 = 1.504_575_488_251_556_6;
    assert!(close(z2, 2.0, 1e-3), "{z2}");
    assert!(close(z53, gamma_8_3, 1e-3), "{z53}");
}

/// Two triangles sharing nothing, frictional, all divalent: hand-computed
/// X1, M1, M2 and the valence split.
#[test]
fn mobilisation_of_a_frictional_network() {
    let t = |x: f64| DVec3::new(0.0, x, 0.0);
    // Triangle 0-1-2 with N = 0.5, 1.5, 1.0; triangle 3-4-5 with N = 1.0.
    let p = network(
        6,
        &[
            (0, 1, 0.5, t(0.25)),
            (0, 2, 1.5, t(0.15)),
            (1, 2, 1.0, t(0.1)),
            (3, 4, 1.0, t(0.0)),
            (3, 5, 1.0, t(0.3)),
            (4, 5, 1.0, t(0.2)),
        ],
        Friction::Coulomb(0.3),
    );
    let (b, m) = NetworkMetrics::of_packing(&p).expect("valid");
    assert!(b.rattlers.is_empty());
    assert_eq!(m.z, 2.0);
    assert_eq!(m.x2, 1.0);
    assert_eq!(m.divalent_pairs, 6);
    assert_eq!(m.mean_normal_force, Some(1.0));
    // Strong: only N = 1.5 (T/N = 0.1). Weak: 0.5, 1, 1, 1, 1.
    assert_eq!(m.forces.x1, Some(1.0 / 6.0));
    assert!(close(m.forces.m1.expect("one strong"), 0.1, 1e-15));
    let m2 = (0.5 + 0.1 + 0.0 + 0.3 + 0.2) / 5.0;
    assert!(close(m.forces.m2.expect("weak"), m2, 1e-15));
    let z2 = (0.25 + 2.25 + 4.0) / 6.0;
    assert!(close(m.z2.expect("defined"), z2, 1e-15));
    let two = m
        .by_valence
        .iter()
        .find(|v| v.valence == 2)
        .expect("valence 2");
    assert_eq!(two.forces.contacts, 6);
    assert_eq!(two.forces.x1, m.forces.x1);
    let one = m
        .by_valence
        .iter()
        .find(|v| v.valence == 1)
        .expect("valence 1");
    assert_eq!(one.forces.contacts, 0);
    assert_eq!(one.forces.mean_normal_force, None);
}

/// Table VI: a divalent bead (8) hanging between two frictional K4 cliques
/// (beads 0–3 and 4–7, valence 3, except 0 and 4 which touch bead 8 and
/// have valence 4). Only its two contacts count for valence 2.
#[test]
fn valence_split_selects_contacts_of_divalent_beads() {
    let mut contacts = Vec::new();
    for clique in [0u32, 4] {
        for a in clique..clique + 4 {
            for b in a + 1..clique + 4 {
                contacts.push((a, b, 1.0, DVec3::ZERO));
            }
        }
    }
    contacts.push((0, 8, 0.2, DVec3::new(0.05, 0.0, 0.0)));
    contacts.push((4, 8, 0.4, DVec3::new(0.0, 0.2, 0.0)));
    let p = network(9, &contacts, Friction::Coulomb(0.3));
    let (_, m) = NetworkMetrics::of_packing(&p).expect("valid");
    assert!(close(
        m.mean_normal_force.expect("defined"),
        12.6 / 14.0,
        1e-15
    ));
    let two = m
        .by_valence
        .iter()
        .find(|v| v.valence == 2)
        .expect("valence 2");
    assert_eq!(two.forces.contacts, 2);
    assert!(close(
        two.forces.mean_normal_force.expect("defined"),
        0.3,
        1e-15
    ));
    assert_eq!(two.forces.x1, Some(0.0));
    assert_eq!(two.forces.m1, None);
    assert!(close(
        two.forces.m2.expect("weak"),
        (0.25 + 0.5) / 2.0,
        1e-15
    ));
    let three = m
        .by_valence
        .iter()
        .find(|v| v.valence == 3)
        .expect("valence 3");
    assert_eq!(three.forces.contacts, 12);
    let four = m
        .by_valence
        .iter()
        .find(|v| v.valence == 4)
        .expect("valence 4");
    assert_eq!(four.forces.contacts, 3 + 3 + 2);
    assert_eq!(m.x2, 1.0 / 9.0);
    assert_eq!(m.divalent_pairs, 0);
    assert_eq!(m.contact_distribution[3], 6.0 / 9.0);
    assert_eq!(m.contact_distribution[4], 2.0 / 9.0);
}

#[test]
fn empty_backbone_has_no_moments() {
    let p = network(4, &[(0, 1, 1.0, DVec3::ZERO)], Friction::None);
    let (b, m) = NetworkMetrics::of_packing(&p).expect("valid");
    assert_eq!(b.rattlers.len(), 4);
    assert_eq!((m.z, m.z_star, m.x0), (0.0, None, 1.0));
    assert_eq!(m.contact_distribution[0], 1.0);
    assert_eq!(m.z2, None);
    assert_eq!(m.mean_normal_force, None);
}

#[test]
fn backbone_of_another_packing_is_refused() {
    let small = fcc_at_contact(2, Friction::None);
    let (b, _) = NetworkMetrics::of_packing(&small).expect("valid");
    let mut other = small.clone();
    other.contacts.truncate(10);
    assert_eq!(
        NetworkMetrics::new(&other, &b),
        Err(isopack_structure::StructureError::ForeignBackbone)
    );
}

/// The lead's tables read the metrics as JSON: names are stable and
/// undefined values are `null`.
#[test]
fn metrics_serialise_to_json() {
    let p = fcc_at_contact(2, Friction::None);
    let (_, m) = NetworkMetrics::of_packing(&p).expect("valid");
    let json = serde_json::to_value(&m).expect("serialisable");
    assert_eq!(json["z_star"], 12.0);
    assert_eq!(json["x0"], 0.0);
    assert_eq!(json["contact_distribution"][12], 1.0);
    assert_eq!(json["threshold"]["min_contacts"], 4);
    assert!(json["forces"]["m1"].is_null());
    assert_eq!(json["motifs"]["triangles_per_bead"], 24.0);
}
