//! A fixed amount of constant-volume event-driven work for instruction counts
//! (`valgrind --tool=callgrind`): the xtask benchmark's input (n = 4000, FCC,
//! kT = 1, seed 2007, melted at Φ < 0.5, 20 collisions per bead), then
//! `per_bead` more collisions per bead, timed (on-CPU time of the thread,
//! Linux).
//!
//! `cargo run --release -p isopack-ed --example collisions -- 0.45 50`

use isopack_ed::{HardSpheres, MeltParams, Thermal};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let phi: f64 = args.next().unwrap_or_else(|| "0.45".into()).parse()?;
    let per_bead: f64 = args.next().unwrap_or_else(|| "50".into()).parse()?;
    let thermal = Thermal {
        temperature: 1.0,
        seed: 2007,
    };
    let mut hs = HardSpheres::fcc(10, phi, thermal)?;
    if phi < 0.5 {
        hs.melt(&MeltParams::default())?;
    }
    hs.run_collisions_per_bead(20.0)?;
    let start = on_cpu_seconds()?;
    let report = hs.run_collisions_per_bead(per_bead)?;
    let cpu = on_cpu_seconds()? - start;
    println!(
        "phi {phi}: {} collisions ({:.4e} per CPU second), E_kin {:.15e}, virial {:.15e}",
        report.collisions,
        report.collisions as f64 / cpu,
        hs.kinetic_energy(),
        hs.collisional_virial()
    );
    Ok(())
}

/// On-CPU time of this thread from `/proc/thread-self/schedstat`.
fn on_cpu_seconds() -> Result<f64, Box<dyn std::error::Error>> {
    let stat = std::fs::read_to_string("/proc/thread-self/schedstat")?;
    let ns: u64 = stat
        .split_whitespace()
        .next()
        .ok_or("empty schedstat")?
        .parse()?;
    Ok(ns as f64 * 1e-9)
}
