//! The paper's procedures: melting, LS jamming, the state handed to MD.

use isopack_core::fcc;
use isopack_ed::{fcc_order_parameter, LsParams, MeltParams};

use crate::common::{fcc_start, min_pair_distance};

#[test]
fn perfect_crystal_has_order_one() {
    let (_, s) = fcc(5, 1.0, 0.45).unwrap();
    let psi = fcc_order_parameter(&s, 5);
    assert!((psi - 1.0).abs() < 1e-12, "ψ = {psi}");
}

/// FCC at Φ = 0.45 (below freezing, 0.494) melts: √n·ψ falls from √n to the
/// gas level, and stays there when the run continues.
#[test]
fn fcc_at_045_melts() {
    let mut hs = fcc_start(10, 0.45, 5);
    let report = hs.melt(&MeltParams::default()).unwrap();
    let n = hs.len() as f64;
    assert!((report.order_history[0] - n.sqrt()).abs() < 1e-6);
    assert!(report.order_history.last().unwrap() < &3.0);
    hs.run_collisions_per_bead(20.0).unwrap();
    let psi = fcc_order_parameter(&hs.state().positions, 10) * n.sqrt();
    assert!(psi < 5.0, "√n ψ = {psi} after melting");
}

/// A crystal well above melting (Φ = 0.60 > 0.545) does not melt.
#[test]
fn fcc_at_060_stays_crystalline() {
    let mut hs = fcc_start(5, 0.60, 6);
    let params = MeltParams {
        max_collisions_per_bead: 40.0,
        ..MeltParams::default()
    };
    assert!(matches!(
        hs.melt(&params),
        Err(isopack_ed::EdError::NotMelted { .. })
    ));
}

/// LS from the gas at the paper's rate γ = 1e-2 jams between 0.63 and 0.66
/// (random close packing; the paper's A' after MD: 0.6422).
#[test]
fn ls_from_gas_jams_near_random_close_packing() {
    let mut hs = fcc_start(5, 0.45, 8);
    hs.melt(&MeltParams::default()).unwrap();
    let params = LsParams {
        growth_rate: 1e-2,
        target_solid_fraction: 0.70,
        jamming_reduced_pressure: 1e4,
        ..LsParams::default()
    };
    let report = hs.ls_compress(&params).unwrap();
    assert!(report.jammed);
    let phi = report.run.solid_fraction;
    assert!((0.63..0.66).contains(&phi), "jammed at Φ = {phi}");
    let st = hs.state();
    assert!(min_pair_distance(&st) >= st.diameter * (1.0 - 1e-12));
}

/// The A' route to Φ = 0.61 ends on target with collisions counted in the
/// paper's Φ intervals, and rescales to a = 1 keeping Φ.
#[test]
fn ls_to_target_reports_intervals_and_rescales() {
    let mut hs = fcc_start(5, 0.45, 9);
    hs.melt(&MeltParams::default()).unwrap();
    let before = hs.collisions();
    let report = hs.ls_compress(&LsParams::default()).unwrap();
    assert!(!report.jammed);
    assert!((report.run.solid_fraction - 0.61).abs() < 1e-12);
    assert_eq!(report.intervals.len(), 2);
    assert_eq!(
        (report.intervals[0].from, report.intervals[0].to),
        (0.49, 0.58)
    );
    let counted: f64 = report.intervals.iter().map(|i| i.collisions_per_bead).sum();
    let total = 2.0 * (hs.collisions() - before) as f64 / hs.len() as f64;
    assert!(counted > 0.0 && counted <= total + 1e-9);
    let st = hs.state().rescaled_to_unit_diameter().unwrap();
    assert_eq!(st.diameter, 1.0);
    assert!((st.solid_fraction() - 0.61).abs() < 1e-12);
    assert!(min_pair_distance(&st) >= 1.0 - 1e-12);
    // Velocity rescaling holds the kinetic energy within the tolerance.
    let kt = hs.temperature();
    assert!(kt > 0.9 && kt < 1.06, "kT = {kt}");
}
