//! A perfect FCC crystal under isotropic pressure settles to the lattice
//! spacing of the closed form (eq. 16 with 12 equal contacts per bead).

use isopack_contact::HertzMindlin;
use isopack_core::{fcc, Beads, Friction, Packing};
use isopack_md::{Equilibrium, Md, MdParams, RunOutcome};

use crate::common::glass;

/// Deflection h at which an FCC crystal of Hertz beads carries pressure `p`.
///
/// Eq. 16 with 6 contacts per bead (i < j), contact distance d = a − h and
/// volume per bead d³/√2 gives σ_αα = 2√2 N(h)/d² for each α.
fn fcc_overlap(law: &HertzMindlin, p: f64) -> f64 {
    let excess =
        |h: f64| 2.0 * std::f64::consts::SQRT_2 * law.normal_force(h) / (1.0 - h).powi(2) - p;
    let (mut lo, mut hi) = (0.0, 0.01);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if excess(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn fcc_crystal_settles_to_the_closed_form_spacing() {
    let material = glass(Friction::None, 0.98);
    let (cell, s) = fcc(3, 1.0, 0.70).unwrap();
    let packing = Packing {
        cell,
        beads: Beads::at_rest(s),
        contacts: Vec::new(),
        material,
    };
    let n = packing.n();
    let mut md = Md::new(packing, MdParams::new(material)).unwrap();
    let criteria = Equilibrium {
        max_force: 1e-9,
        max_moment: 1e-9,
        stress_tolerance: 1e-10,
        max_kinetic_energy_per_bead: 1e-16,
        check_interval: 1.0,
        // The closed form is reached by damping alone.
        stall_window: f64::INFINITY,
    };
    let report = md.run(&criteria, 400.0, &mut |_| {}).unwrap();
    assert_eq!(report.outcome, RunOutcome::Equilibrium, "{report:?}");

    let h = fcc_overlap(&HertzMindlin::new(&material), 1.0);
    let d = 1.0 - h;
    let phi = std::f64::consts::PI * std::f64::consts::SQRT_2 / (6.0 * d * d * d);
    let result = md.packing();
    assert!(
        (result.solid_fraction() / phi - 1.0).abs() < 1e-6,
        "Φ = {} vs closed form {phi}",
        result.solid_fraction()
    );
    assert_eq!(result.contacts.len(), 6 * n, "12 contacts per bead");
    for c in &result.contacts {
        let overlap = c.overlap();
        assert!((overlap / h - 1.0).abs() < 1e-6, "h = {overlap} vs {h}");
    }
}
