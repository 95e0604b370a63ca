//! Invariants of the periodic cell and the parameter types.

use isopack_core::{Cell, DVec3, Friction, GlassSi, Material};
use proptest::prelude::*;

fn frac() -> impl Strategy<Value = DVec3> {
    (-3.0f64..3.0, -3.0f64..3.0, -3.0f64..3.0).prop_map(|(x, y, z)| DVec3::new(x, y, z))
}

fn lengths() -> impl Strategy<Value = DVec3> {
    (0.5f64..40.0, 0.5f64..40.0, 0.5f64..40.0).prop_map(|(x, y, z)| DVec3::new(x, y, z))
}

proptest! {
    #[test]
    fn wrap_lands_in_unit_cube(s in frac()) {
        let w = Cell::wrap(s);
        for c in w.to_array() {
            prop_assert!((0.0..1.0).contains(&c), "{c}");
        }
        // Wrapping moves by whole periods only.
        let d = s - w;
        prop_assert!((d - d.round()).abs().max_element() < 1e-12);
    }

    #[test]
    fn separation_is_nearest_image(l in lengths(), si in frac(), sj in frac()) {
        let cell = Cell::new(l).unwrap();
        let r = cell.separation(si, sj);
        // Brute force over the 27 neighbouring images.
        let base = cell.to_real(Cell::wrap(sj) - Cell::wrap(si));
        let mut best = f64::INFINITY;
        for a in -2..=2 { for b in -2..=2 { for c in -2..=2 {
            let img = base + l * DVec3::new(a as f64, b as f64, c as f64);
            best = best.min(img.length());
        }}}
        prop_assert!((r.length() - best).abs() < 1e-9 * (1.0 + best));
        // Antisymmetry.
        prop_assert!((cell.separation(sj, si) + r).length() < 1e-9 * (1.0 + best));
    }
}

#[test]
fn solid_fraction_round_trip() {
    let cell = Cell::cubic_for_solid_fraction(4000, 1.0, 0.45).unwrap();
    assert!((cell.solid_fraction(4000, 1.0) - 0.45).abs() < 1e-12);
    // n = 4000 at Φ = 0.45: L = (4000 π/6 / 0.45)^(1/3) ≈ 16.696
    assert!((cell.lengths().x - 16.696).abs() < 2e-3);
}

#[test]
fn glass_kappa_matches_paper() {
    // Paper, eq. 21: κ ≃ 39000 at 10 kPa, κ ≃ 181000 at 1 kPa.
    let m10 = Material::from_si(&GlassSi::glass(1e4), Friction::None, 0.98).unwrap();
    let m1 =
        Material::from_si(&GlassSi::glass(1e3), Friction::from_mu(0.3).unwrap(), 0.98).unwrap();
    assert!(
        (m10.kappa() / 39000.0 - 1.0).abs() < 0.01,
        "{}",
        m10.kappa()
    );
    assert!((m1.kappa() / 181000.0 - 1.0).abs() < 0.01, "{}", m1.kappa());
    assert!((m10.e_tilde() - m10.kappa().powf(1.5)).abs() < 1e-6 * m10.e_tilde());
}

#[test]
fn bad_parameters_name_their_field() {
    let e = Material::from_kappa(-1.0, 0.3, Friction::None, 0.5).unwrap_err();
    assert_eq!(e.field, "kappa");
    let e = Material::from_kappa(1e4, 0.5, Friction::None, 0.5).unwrap_err();
    assert_eq!(e.field, "nu");
    let e = Material::from_kappa(1e4, f64::NAN, Friction::None, 0.5).unwrap_err();
    assert_eq!(e.field, "nu");
    let e = Material::from_kappa(1e4, 0.3, Friction::None, f64::NAN).unwrap_err();
    assert_eq!(e.field, "zeta");
    let e = Friction::from_mu(-0.1).unwrap_err();
    assert_eq!(e.field, "mu");
    assert!(e.to_string().contains("mu"));
    let e = Cell::new(DVec3::new(1.0, 0.0, 1.0)).unwrap_err();
    assert_eq!(e.field, "L2");
    assert_eq!(
        Friction::from_mu(f64::INFINITY).unwrap(),
        Friction::Infinite
    );
    assert_eq!(Friction::from_mu(0.0).unwrap(), Friction::None);
}

#[test]
fn fcc_has_twelve_neighbours_at_the_lattice_spacing() {
    let k = 3;
    let phi = 0.45;
    let (cell, s) = isopack_core::fcc(k, 1.0, phi).unwrap();
    assert_eq!(s.len(), 108);
    assert_eq!(isopack_core::fcc_edge_cells(108), Some(3));
    assert_eq!(isopack_core::fcc_edge_cells(100), None);
    assert!((cell.solid_fraction(s.len(), 1.0) - phi).abs() < 1e-12);
    // Nearest-neighbour distance of FCC: (L/k)/√2.
    let d_nn = cell.lengths().x / k as f64 / 2f64.sqrt();
    for i in 0..s.len() {
        let close = (0..s.len())
            .filter(|&j| j != i && (cell.separation(s[i], s[j]).length() - d_nn).abs() < 1e-9)
            .count();
        assert_eq!(close, 12, "bead {i}");
    }
}

#[test]
fn kappa_beyond_f64_range_is_refused() {
    assert_eq!(
        Material::from_kappa(1e300, 0.3, Friction::None, 0.0)
            .unwrap_err()
            .field,
        "kappa"
    );
    assert_eq!(
        Material::from_kappa(1e-300, 0.3, Friction::None, 0.0)
            .unwrap_err()
            .field,
        "kappa"
    );
}
