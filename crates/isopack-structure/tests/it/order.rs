//! Bond-orientational order against lattice closed forms.

use isopack_core::{Cell, DVec3, Friction, Packing};
use isopack_structure::{bond_order, local_environment_fraction, steinhardt_q, BondOrderParams};
use proptest::prelude::*;

use crate::common::{fcc_at_contact, free_beads};

/// Closed forms (Steinhardt et al. 1983; Mickel et al. 2013).
const Q4_FCC: f64 = 0.190_941;
const Q6_FCC: f64 = 0.574_524;
const Q4_HCP: f64 = 0.097_222;
const Q6_HCP: f64 = 0.484_762;

fn fcc_neighbours() -> Vec<DVec3> {
    let mut v = Vec::new();
    for (a, b) in [(0, 1), (0, 2), (1, 2)] {
        for sa in [-1.0, 1.0] {
            for sb in [-1.0, 1.0] {
                let mut x = [0.0; 3];
                x[a] = sa;
                x[b] = sb;
                v.push(DVec3::from_array(x));
            }
        }
    }
    v
}

/// Six in-plane neighbours, three above and three below at the same
/// azimuths (ABA stacking).
fn hcp_neighbours() -> Vec<DVec3> {
    let c = (2.0f64 / 3.0).sqrt();
    let mut v: Vec<DVec3> = (0..6)
        .map(|k| {
            let t = k as f64 * std::f64::consts::FRAC_PI_3;
            DVec3::new(t.cos(), t.sin(), 0.0)
        })
        .collect();
    for k in 0..3 {
        let t = std::f64::consts::FRAC_PI_6 + k as f64 * 2.0 * std::f64::consts::FRAC_PI_3;
        let r = 1.0 / 3f64.sqrt();
        v.push(DVec3::new(r * t.cos(), r * t.sin(), c));
        v.push(DVec3::new(r * t.cos(), r * t.sin(), -c));
    }
    v
}

fn close(a: Option<f64>, b: f64, tol: f64) -> bool {
    a.is_some_and(|a| (a - b).abs() < tol)
}

#[test]
fn lattice_closed_forms() {
    let bcc: Vec<DVec3> = (0..8)
        .map(|k| {
            DVec3::new(
                1.0 - 2.0 * (k & 1) as f64,
                1.0 - (k & 2) as f64,
                1.0 - 0.5 * (k & 4) as f64,
            )
        })
        .collect();
    let sc = [
        DVec3::X,
        -DVec3::X,
        DVec3::Y,
        -DVec3::Y,
        DVec3::Z,
        -DVec3::Z,
    ];
    let cases: [(&str, &[DVec3], f64, f64); 4] = [
        ("fcc", &fcc_neighbours(), Q4_FCC, Q6_FCC),
        ("hcp", &hcp_neighbours(), Q4_HCP, Q6_HCP),
        ("bcc", &bcc, 0.509_175, 0.628_539),
        ("sc", &sc, 0.763_763, 0.353_553),
    ];
    for (name, bonds, q4, q6) in cases {
        assert!(
            bonds
                .iter()
                .all(|b| (b.length() - bonds[0].length()).abs() < 1e-12),
            "{name}"
        );
        assert!(
            close(steinhardt_q(4, bonds), q4, 2e-6),
            "{name} Q4 = {:?}",
            steinhardt_q(4, bonds)
        );
        assert!(
            close(steinhardt_q(6, bonds), q6, 2e-6),
            "{name} Q6 = {:?}",
            steinhardt_q(6, bonds)
        );
    }
    assert_eq!(steinhardt_q(6, &[]), None);
    assert_eq!(steinhardt_q(13, &[DVec3::X]), None);
}

/// Legendre polynomial by Bonnet's recurrence (independent of the crate).
fn legendre(l: usize, x: f64) -> f64 {
    let (mut p0, mut p1) = (1.0, x);
    if l == 0 {
        return p0;
    }
    for k in 1..l {
        let kf = k as f64;
        let p2 = ((2.0 * kf + 1.0) * x * p1 - kf * p0) / (kf + 1.0);
        p0 = p1;
        p1 = p2;
    }
    p1
}

fn direction() -> impl Strategy<Value = DVec3> {
    (-1.0..1.0f64, 0.0..std::f64::consts::TAU).prop_map(|(z, phi)| {
        let r = (1.0 - z * z).sqrt();
        DVec3::new(r * phi.cos(), r * phi.sin(), z)
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The addition theorem Σ_m Y_lm(a) Y_lm(b)* = (2l+1)/(4π) P_l(a·b)
    /// gives Q_l({a})= 1 and Q_l({a, b})² = (1 + P_l(a·b))/2: this checks
    /// every m, normalisation and phase of the harmonics.
    #[test]
    fn harmonics_obey_the_addition_theorem(a in direction(), b in direction(), l in 0usize..=12, scale in 0.1..10.0f64) {
        let one = steinhardt_q(l, &[a * scale]).expect("defined");
        prop_assert!((one - 1.0).abs() < 1e-10, "Q_{}({{a}}) = {}", l, one);
        let two = steinhardt_q(l, &[a, b * scale]).expect("defined");
        let expected = ((1.0 + legendre(l, a.dot(b))) / 2.0).sqrt();
        prop_assert!((two - expected).abs() < 1e-9, "Q_{} = {} vs {}", l, two, expected);
    }

    /// Q_l is invariant under a rotation of all bonds.
    #[test]
    fn q6_is_rotation_invariant(axis in direction(), angle in 0.0..6.3f64) {
        let q = glam::DQuat::from_axis_angle(axis, angle);
        let rotated: Vec<DVec3> = fcc_neighbours().iter().map(|&v| q * v).collect();
        prop_assert!(close(steinhardt_q(6, &rotated), Q6_FCC, 2e-6));
    }
}

#[test]
fn fcc_packing_is_fully_crystalline() {
    let p = fcc_at_contact(3, Friction::None);
    let order = bond_order(&p, BondOrderParams::paper(1.2)).expect("valid");
    assert_eq!(order.bonds_per_bead, 12.0);
    assert_eq!(order.crystalline_bonds_per_bead, 12.0);
    assert!(
        (order.global_q6 - Q6_FCC).abs() < 2e-6,
        "{}",
        order.global_q6
    );
    assert!(close(order.mean_local_q6, Q6_FCC, 2e-6));
    assert!(close(order.mean_local_q6_crystalline, Q6_FCC, 2e-6));
    assert_eq!(order.crystalline_fraction, 1.0);
    assert_eq!(order.mean_cluster_size, Some(108.0));
    assert_eq!(order.largest_cluster, 108);
    assert!(order.local_q4.iter().all(|&q| close(q, Q4_FCC, 2e-6)));
    assert_eq!(
        local_environment_fraction(&order, (0.191, 0.574), 0.05),
        1.0
    );
    assert_eq!(
        local_environment_fraction(&order, (0.097, 0.485), 0.05),
        0.0
    );
    // Second shell included (dc = 1.5): 12 + 6 bonds.
    let wide = bond_order(&p, BondOrderParams::paper(1.5)).expect("valid");
    assert_eq!(wide.bonds_per_bead, 18.0);
}

/// Periodic HCP: orthorhombic cell of 4 beads (a = 1, c = 2√(2/3)),
/// repeated 4 × 2 × 2.
fn hcp_packing() -> Packing {
    let (h, c) = (3f64.sqrt(), 2.0 * (2.0f64 / 3.0).sqrt());
    let basis = [
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(0.5, 0.5 * h, 0.0),
        DVec3::new(0.5, h / 6.0, 0.5 * c),
        DVec3::new(0.0, h / 6.0 + 0.5 * h, 0.5 * c),
    ];
    let reps = [4, 2, 2];
    let lengths = DVec3::new(4.0, 2.0 * h, 2.0 * c);
    let mut s = Vec::new();
    for x in 0..reps[0] {
        for y in 0..reps[1] {
            for z in 0..reps[2] {
                let corner = DVec3::new(x as f64, y as f64 * h, z as f64 * c);
                for b in basis {
                    s.push(Cell::wrap((corner + b + DVec3::splat(0.01)) / lengths));
                }
            }
        }
    }
    free_beads(Cell::new(lengths).expect("valid"), s)
}

#[test]
fn hcp_packing_has_hcp_local_order() {
    let p = hcp_packing();
    let order = bond_order(&p, BondOrderParams::paper(1.2)).expect("valid");
    assert_eq!(order.bonds_per_bead, 12.0);
    assert!(
        order.local_q6.iter().all(|&q| close(q, Q6_HCP, 2e-6)),
        "{:?}",
        order.local_q6
    );
    assert!(order.local_q4.iter().all(|&q| close(q, Q4_HCP, 2e-6)));
    assert_eq!(
        local_environment_fraction(&order, (0.097, 0.485), 0.05),
        1.0
    );
}

#[test]
fn isolated_beads_have_no_local_order() {
    // The FCC at contact spread to twice its spacing: nearest distance 2a.
    let mut p = fcc_at_contact(3, Friction::None);
    p.cell = Cell::new(2.0 * p.cell.lengths()).expect("valid");
    p.contacts.clear();
    // dc = 1.2a < nearest distance 2a: no bond at all.
    let order = bond_order(&p, BondOrderParams::paper(1.2)).expect("valid");
    assert_eq!(order.bonds_per_bead, 0.0);
    assert_eq!(order.global_q6, 0.0);
    assert_eq!(order.mean_local_q6, None);
    assert_eq!(order.mean_cluster_size, None);
    assert_eq!(order.crystalline_fraction, 0.0);
}
