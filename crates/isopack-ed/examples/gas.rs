//! A hard-sphere gas with isopack-ed, as a downstream user would run one:
//! an FCC crystal at Φ = 0.45 melted by event-driven collisions (the start
//! of every procedure, Sec. III B 2), then 200 collisions per bead over
//! which the reduced pressure PV/(NkT) is measured from the collisional
//! virial, beside the Carnahan–Starling equation of state
//! Z = (1 + Φ + Φ² − Φ³)/(1 − Φ)³ (within about 1 % of simulations of the
//! hard-sphere fluid).
//!
//! `cargo run --release -p isopack-ed --example gas`

use isopack_ed::{HardSpheres, MeltParams, Thermal};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let phi = 0.45;
    let thermal = Thermal {
        temperature: 1.0,
        seed: 3,
    };
    let mut gas = HardSpheres::fcc(6, phi, thermal)?;
    let melt = gas.melt(&MeltParams::default())?;
    println!(
        "{} beads melted after {:.0} collisions per bead",
        gas.len(),
        melt.run.collisions_per_bead
    );
    let report = gas.run_collisions_per_bead(200.0)?;
    let carnahan_starling = (1.0 + phi + phi * phi - phi.powi(3)) / (1.0 - phi).powi(3);
    println!(
        "PV/(NkT) = {:.3} over {} collisions (Carnahan–Starling: {carnahan_starling:.3})",
        report.reduced_pressure, report.collisions
    );
    println!(
        "kT = {:.6} (1 at the start: collisions conserve energy)",
        gas.temperature()
    );
    Ok(())
}
