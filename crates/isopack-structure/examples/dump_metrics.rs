//! Metrics of a packing read from LAMMPS text dumps, as a downstream user
//! would compute them with isopack-structure (and isopack-io to read):
//! the backbone (rattlers removed, Sec. III E 1), z, z*, x0, Z(2), the first
//! peak of g(r) and the global Q6 at dc = 1.35 a (Table I).
//!
//! `cargo run --release -p isopack-structure --example dump_metrics -- X.dump`
//!
//! X.dump is a bead dump in isopack's reduced units with its contacts in
//! X.contacts.dump and its units in X.dump.units.json, as
//! `isopack export PACKING --format lammps --out X.dump` writes them.

use std::path::PathBuf;

use isopack_io::{
    contacts_path_beside, read_lammps_packing, read_units_sidecar, ContactColumns, DumpInput,
};
use isopack_structure::{
    bond_order, pair_correlation, Backbone, BondOrderParams, NetworkMetrics, RadialBins, Threshold,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let Some(path) = std::env::args_os().nth(1).map(PathBuf::from) else {
        return Err(
            "usage: dump_metrics X.dump (with X.contacts.dump and X.dump.units.json beside it)"
                .into(),
        );
    };
    let material =
        read_units_sidecar(&path)?.ok_or("no units sidecar X.dump.units.json beside the dump")?;
    let contacts = contacts_path_beside(&path);
    let packing = read_lammps_packing(&DumpInput {
        beads: &path,
        contacts: Some(&contacts),
        columns: &ContactColumns::default(),
        material,
        pressure: 1.0,
    })?;

    let backbone = Backbone::identify(&packing, Threshold::paper(material.friction()))?;
    let m = NetworkMetrics::new(&packing, &backbone)?;
    println!(
        "n = {}, Φ = {:.4}, {} rattlers",
        packing.n(),
        m.solid_fraction,
        backbone.rattlers.len()
    );
    let z_star = m.z_star.map_or("—".to_string(), |z| format!("{z:.3}"));
    println!("z = {:.3}, z* = {z_star}, x0 = {:.3}", m.z, m.x0);
    if let Some(z2) = m.z2 {
        println!("Z(2) = ⟨N²⟩/⟨N⟩² = {z2:.3}");
    }

    let r_max = (0.49 * packing.cell.lengths().min_element()).min(2.0);
    let g = pair_correlation(&packing, RadialBins::new(0.9, r_max, 110)?, None)?;
    if let Some((r, peak)) = g.r.iter().zip(&g.g).max_by(|a, b| a.1.total_cmp(b.1)) {
        println!("g(r): first peak {peak:.1} at r = {r:.3} a");
    }
    let order = bond_order(&packing, BondOrderParams::paper(1.35))?;
    println!(
        "Q6 = {:.4}, crystalline fraction {:.4}",
        order.global_q6, order.crystalline_fraction
    );
    Ok(())
}
