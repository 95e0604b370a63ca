//! The hard-sphere fluid equation of state against Carnahan–Starling.

use crate::common::fcc_start;
use isopack_ed::MeltParams;

fn carnahan_starling(phi: f64) -> f64 {
    (1.0 + phi + phi * phi - phi * phi * phi) / (1.0 - phi).powi(3)
}

/// Melt, equilibrate, then measure PV/(nkT) over 200 collisions per bead for
/// n = 4000. CS is within 0.3% of simulation data up to Φ = 0.45; the
/// statistical error of this run is about 0.1%.
fn check_eos(phi: f64, seed: u64) {
    let mut hs = fcc_start(10, phi, seed);
    hs.melt(&MeltParams::default()).unwrap();
    hs.run_collisions_per_bead(20.0).unwrap();
    let z = hs.run_collisions_per_bead(200.0).unwrap().reduced_pressure;
    let cs = carnahan_starling(phi);
    assert!((z / cs - 1.0).abs() < 0.01, "Φ = {phi}: Z = {z}, CS = {cs}");
}

#[test]
fn equation_of_state_at_phi_030() {
    check_eos(0.30, 21);
}

#[test]
fn equation_of_state_at_phi_045() {
    check_eos(0.45, 22);
}

/// The dilute limit: the first virial correction 1 + 4Φ dominates.
#[test]
fn equation_of_state_dilute() {
    let mut hs = fcc_start(6, 0.05, 23);
    hs.run_collisions_per_bead(50.0).unwrap();
    let z = hs.run_collisions_per_bead(300.0).unwrap().reduced_pressure;
    let cs = carnahan_starling(0.05);
    assert!((z / cs - 1.0).abs() < 0.01, "Z = {z}, CS = {cs}");
}
