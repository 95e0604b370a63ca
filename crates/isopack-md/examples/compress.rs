//! Compressing a small packing with isopack-md alone, as a downstream user
//! would: 256 frictionless glass beads placed at random at Φ = 0.3, pressed
//! at the confining pressure P = 1 (eq. 7) until the paper's equilibrium
//! criteria hold (Sec. III B 2), with a line every 10 τ. At equilibrium the
//! elastic stress equals P on each axis (eq. 8), the check printed last.
//!
//! `cargo run --release -p isopack-md --example compress`

use isopack_core::{Friction, Material};
use isopack_md::{random_loose_packing, Equilibrium, Md, MdParams, RunOutcome};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let glass = Material::from_kappa(39_000.0, 0.3, Friction::None, 0.98)?;
    let gas = random_loose_packing(256, 0.3, 7, glass)?;
    let mut md = Md::new(gas, MdParams::new(glass))?;
    let mut next_line = 0.0;
    let report = md.run(&Equilibrium::paper(), 1000.0, &mut |o| {
        if o.time >= next_line {
            next_line += 10.0;
            println!(
                "t = {:6.1} τ  Φ = {:.4}  contacts {:4}  max net force {:.1e} a²P  stress error {:.1e}",
                o.time, o.solid_fraction, o.contacts, o.state.max_force, o.state.stress_error
            );
        }
    })?;
    let verdict = match report.outcome {
        RunOutcome::Equilibrium => "equilibrium",
        RunOutcome::TimeLimit => "time limit, not in equilibrium",
    };
    println!(
        "{verdict} after {:.1} τ ({} steps): z = {:.3}",
        report.duration, report.steps, report.coordination
    );
    let sigma = md.elastic_stress();
    println!(
        "elastic stress diagonal: {:.6} {:.6} {:.6} (P = 1)",
        sigma.x_axis.x, sigma.y_axis.y, sigma.z_axis.z
    );
    Ok(())
}
