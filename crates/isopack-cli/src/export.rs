//! `isopack export PACKING --format lammps|gsd|vtp --out FILE`.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use isopack_io::{
    contacts_path_beside, write_gsd, write_lammps_contacts, write_lammps_dump, write_vtp,
};

use crate::load::{load, DumpArgs};
use crate::output;

/// Export formats.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum Format {
    /// LAMMPS text dumps: FILE (beads, dump custom), FILE's `.contacts.dump` (dump local;
    /// OVITO's bond import reads it) and `.units.json` sidecars.
    Lammps,
    /// GSD, HOOMD schema (OVITO, freud, MDAnalysis): box centred on the origin, contacts as bonds,
    /// N, T and exact f64 positions under log/.
    Gsd,
    /// VTK XML PolyData (ParaView): beads as points with `radius`, contacts as lines with
    /// `normal_force` and `tangential_norm`.
    Vtp,
}

/// Options of `isopack export`.
#[derive(Args, Debug)]
pub struct ExportArgs {
    /// An isopack snapshot or a LAMMPS text dump of the beads.
    pub packing: PathBuf,
    /// Output format.
    #[arg(long, value_enum)]
    pub format: Format,
    /// Output file (written atomically).
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub dump: DumpArgs,
}

/// Runs `isopack export`.
pub fn run(args: &ExportArgs) -> anyhow::Result<()> {
    let packing = load(&args.packing, &args.dump)?.packing;
    match args.format {
        Format::Lammps => {
            write_lammps_dump(&args.out, &packing, 0)?;
            let contacts = contacts_path_beside(&args.out);
            write_lammps_contacts(&contacts, &packing, 0)?;
            output::line(&format!(
                "written: {} and {}",
                args.out.display(),
                contacts.display()
            ))
        }
        Format::Gsd => {
            write_gsd(&args.out, &packing)?;
            output::line(&format!("written: {}", args.out.display()))
        }
        Format::Vtp => {
            write_vtp(&args.out, &packing)?;
            output::line(&format!("written: {}", args.out.display()))
        }
    }
}
