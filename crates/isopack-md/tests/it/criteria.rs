//! What the equilibrium criteria measure.

use isopack_core::{Beads, Cell, DVec3, Friction, Packing};
use isopack_md::{CellControl, Equilibrium, Md, MdParams, RunOutcome};

use crate::common::glass;

/// Beads 0 and 1 touch (deflection 1e-4), bead 2 is alone; each spins.
fn spinning_trio() -> Packing {
    let cell = Cell::cubic(6.0).unwrap();
    let s = vec![
        DVec3::new(0.2, 0.5, 0.5),
        DVec3::new(0.2 + (1.0 - 1e-4) / 6.0, 0.5, 0.5),
        DVec3::new(0.7, 0.1, 0.1),
    ];
    let mut beads = Beads::at_rest(s);
    beads.omega[0] = DVec3::new(0.0, 0.0, 0.01);
    beads.omega[2] = DVec3::new(0.0, 0.0, 1.0);
    Packing {
        cell,
        diameter: 1.0,
        beads,
        contacts: Vec::new(),
        material: glass(Friction::Coulomb(0.3), 0.98),
    }
}

#[test]
fn a_free_rattlers_spin_does_not_count_against_equilibrium() {
    // Nothing damps the spin of a bead without contacts, and it acts on
    // nothing: the criterion counts the spin of touching beads only.
    let packing = spinning_trio();
    let mut params = MdParams::new(packing.material);
    params.cell = CellControl::Fixed;
    let md = Md::new(packing, params).unwrap();
    let inertia = 0.1;
    let touching_spin = 0.5 * inertia * 0.01f64.powi(2);
    let free_spin = 0.5 * inertia * 1.0;
    assert!((md.kinetic_energy() - (touching_spin + free_spin)).abs() < 1e-15);
    let observed = md.observe().state.kinetic_energy_per_bead;
    assert!((observed - touching_spin / 3.0).abs() < 1e-15, "{observed}");
}

#[test]
fn a_spin_about_the_only_contacts_normal_does_not_count() {
    // Beads 0 and 1 touch along x. A spin of bead 0 about x moves no
    // contact point: nothing damps it, and the criterion leaves it out;
    // about y it is counted. A third bead touching bead 0 along y holds
    // every spin of bead 0.
    let observed = |omega: DVec3, third_along_y: bool| {
        let mut packing = spinning_trio();
        packing.beads.omega = vec![omega, DVec3::ZERO, DVec3::ZERO];
        if third_along_y {
            packing.beads.s[2] = packing.beads.s[0] + DVec3::new(0.0, (1.0 - 1e-4) / 6.0, 0.0);
        }
        let mut params = MdParams::new(packing.material);
        params.cell = CellControl::Fixed;
        let md = Md::new(packing, params).unwrap();
        md.observe().state.kinetic_energy_per_bead
    };
    let spin = 0.5 * 0.1 * 0.01f64.powi(2) / 3.0;
    assert_eq!(observed(DVec3::new(0.01, 0.0, 0.0), false), 0.0);
    assert!((observed(DVec3::new(0.0, 0.01, 0.0), false) - spin).abs() < 1e-15);
    assert!((observed(DVec3::new(0.01, 0.0, 0.0), true) - spin).abs() < 1e-15);
}

#[test]
fn the_paper_criteria_are_met_only_when_all_four_hold() {
    let criteria = Equilibrium::paper();
    let md = Md::new(
        spinning_trio(),
        MdParams::new(glass(Friction::Coulomb(0.3), 0.98)),
    )
    .unwrap();
    let state = md.observe().state;
    // A contact of 1e-4 deflection at κ = 39000 is far from balanced, and
    // the cell carries almost no stress.
    assert!(state.max_force > criteria.max_force);
    assert!(state.stress_error > criteria.stress_tolerance);
    assert!(!criteria.is_met(&state));
    let mut relaxed = state;
    relaxed.max_force = 0.0;
    relaxed.max_moment = 0.0;
    relaxed.stress_error = 0.0;
    relaxed.kinetic_energy_per_bead = 0.0;
    assert!(criteria.is_met(&relaxed));
    for field in 0..4 {
        let mut one_off = relaxed;
        match field {
            0 => one_off.max_force = 2e-4,
            1 => one_off.max_moment = 2e-4,
            2 => one_off.stress_error = 2e-4,
            _ => one_off.kinetic_energy_per_bead = 2e-8,
        }
        assert!(!criteria.is_met(&one_off), "criterion {field} ignored");
    }
}

/// Two beads gliding side by side through a periodic cell, never meeting:
/// nothing damps them, every
/// force criterion holds, so the run quenches once after the stall window
/// and is then in equilibrium; without quenches it runs into the time limit.
#[test]
fn undamped_motion_is_quenched_after_the_stall_window() {
    let lone = || {
        let mut beads = Beads::at_rest(vec![DVec3::splat(0.5), DVec3::new(0.5, 0.0, 0.0)]);
        beads.vel = vec![DVec3::new(0.01, 0.0, 0.0); 2];
        let packing = Packing {
            cell: Cell::cubic(4.0).unwrap(),
            diameter: 1.0,
            beads,
            contacts: Vec::new(),
            material: glass(Friction::Coulomb(0.3), 0.98),
        };
        let mut params = MdParams::new(packing.material);
        params.cell = CellControl::Fixed;
        Md::new(packing, params).unwrap()
    };
    let criteria = Equilibrium {
        stall_window: 5.0,
        ..Equilibrium::paper()
    };
    let report = lone().run(&criteria, 100.0, &mut |_| {}).unwrap();
    assert_eq!(report.outcome, RunOutcome::Equilibrium);
    assert_eq!(report.quenches, 1);
    assert!((5.0..6.5).contains(&report.duration), "{}", report.duration);
    let never = Equilibrium {
        stall_window: f64::INFINITY,
        ..criteria
    };
    let report = lone().run(&never, 20.0, &mut |_| {}).unwrap();
    assert_eq!(
        (report.outcome, report.quenches),
        (RunOutcome::TimeLimit, 0)
    );
    let bad = Equilibrium {
        stall_window: 0.0,
        ..criteria
    };
    let err = lone().run(&bad, 1.0, &mut |_| {}).unwrap_err();
    assert!(err.to_string().contains("stall_window"), "{err}");
}
