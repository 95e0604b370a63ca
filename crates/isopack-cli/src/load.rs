//! A packing from a file: an isopack snapshot, or a LAMMPS text dump of the
//! beads with its contact dump, whose units come from our `.units.json`
//! sidecar or from the command line.

use std::fs::File;
use std::io::Read;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use clap::Args;
use isopack_core::{Friction, Material, Packing};
use isopack_io::{
    contacts_path_beside, read_lammps_packing, read_snapshot, read_units_sidecar, ContactColumns,
    DumpInput, Provenance, CHECKPOINT_MAGIC, MAGIC,
};
use isopack_prep::{checkpoint_packing, is_checkpoint_file};

/// How to read a LAMMPS dump (ignored for snapshots, which state
/// everything).
#[derive(Args, Debug, Clone, Default)]
pub struct DumpArgs {
    /// Contact dump (`dump local`) of a LAMMPS bead dump [default: X.contacts.dump beside X.dump].
    #[arg(long, value_name = "FILE")]
    pub contacts: Option<PathBuf>,
    /// Which columns of the contact dump hold what, e.g. `i=1,j=2,fx=3,fy=4,fz=5` (total force
    /// on i by j, as compute pair/local writes it) or `i=1,j=2,fn=c_1[3],tx=4,ty=5,tz=6`;
    /// positions from 1 or column names [default: isopack's columns id1 id2 N Tx Ty Tz].
    #[arg(long, value_name = "MAP", value_parser = parse_columns)]
    pub contact_columns: Option<ContactColumns>,
    /// Stiffness level κ = (Ẽ/P)^(2/3) of the dump's contacts (eq. 21) [default: from the
    /// dump's .units.json sidecar].
    #[arg(long, allow_negative_numbers = true)]
    pub kappa: Option<f64>,
    /// Friction coefficient µ (0, > 0, or inf) [default: sidecar, or 0.3 with --kappa].
    #[arg(long, allow_negative_numbers = true)]
    pub mu: Option<f64>,
    /// Poisson ratio ν [default: sidecar, or 0.3 with --kappa].
    #[arg(long, allow_negative_numbers = true)]
    pub poisson: Option<f64>,
    /// Damping level ζ (eq. 5) [default: sidecar, or 0.98 with --kappa].
    #[arg(long, allow_negative_numbers = true)]
    pub zeta: Option<f64>,
    /// Confining pressure P in the dump's force/length² unit: forces are divided by P a², with
    /// a the dump's bead diameter [default: 1, a dump in isopack's reduced units].
    #[arg(long, allow_negative_numbers = true, default_value_t = 1.0)]
    pub pressure: f64,
}

fn parse_columns(text: &str) -> Result<ContactColumns, String> {
    text.parse()
}

/// A packing read from a file.
pub struct Loaded {
    /// The packing, in reduced units.
    pub packing: Packing,
    /// How it was made (snapshots only).
    pub provenance: Option<Provenance>,
    /// `"isopack snapshot"`, `"LAMMPS dump"` or `"isopack checkpoint at
    /// t = … τ"`.
    pub format: String,
}

/// Reads `path` as a snapshot (by its magic bytes or its `.isnap` name,
/// so that a damaged snapshot gets the snapshot reader's diagnosis), the
/// checkpoint of a compression (`.partial` in a step cache, or `.limit`
/// for one stopped by its time limit: its packing as it stands), or a
/// LAMMPS text dump (a file that starts with `ITEM:`).
pub fn load(path: &Path, args: &DumpArgs) -> anyhow::Result<Loaded> {
    let mut head = [0u8; 8];
    let read = File::open(path)
        .and_then(|mut f| f.read(&mut head))
        .with_context(|| format!("cannot read `{}`", path.display()))?;
    let head = &head[..read];
    if head == MAGIC || path.extension().is_some_and(|e| e == "isnap") {
        refuse_dump_options(path, args)?;
        let snapshot = read_snapshot(path)?;
        return Ok(Loaded {
            packing: snapshot.packing,
            provenance: Some(snapshot.provenance),
            format: "isopack snapshot".into(),
        });
    }
    if head == CHECKPOINT_MAGIC || is_checkpoint_file(path) {
        refuse_dump_options(path, args)?;
        let (time, packing) = checkpoint_packing(path)?;
        return Ok(Loaded {
            packing,
            provenance: None,
            format: format!("isopack checkpoint at t = {time:.1} τ"),
        });
    }
    if !String::from_utf8_lossy(head)
        .trim_start()
        .starts_with("ITEM:")
    {
        bail!(
            "`{}` is neither an isopack snapshot or checkpoint nor a LAMMPS text dump (it starts with neither `ISOPACK`, `ISOPCKPT` nor `ITEM:`)",
            path.display()
        );
    }
    Ok(Loaded {
        packing: load_dump(path, args)?,
        provenance: None,
        format: "LAMMPS dump".into(),
    })
}

fn refuse_dump_options(path: &Path, args: &DumpArgs) -> anyhow::Result<()> {
    let given = [
        ("--contacts", args.contacts.is_some()),
        ("--contact-columns", args.contact_columns.is_some()),
        ("--kappa", args.kappa.is_some()),
        ("--mu", args.mu.is_some()),
        ("--poisson", args.poisson.is_some()),
        ("--zeta", args.zeta.is_some()),
        ("--pressure", args.pressure != 1.0),
    ];
    if let Some((flag, _)) = given.iter().find(|(_, on)| *on) {
        bail!(
            "{flag} applies to LAMMPS dumps; `{}` is a snapshot, which states its own material and contacts",
            path.display()
        );
    }
    Ok(())
}

fn load_dump(path: &Path, args: &DumpArgs) -> anyhow::Result<Packing> {
    let columns = args.contact_columns.clone().unwrap_or_default();
    let mut input = DumpInput {
        beads: path,
        contacts: None,
        columns: &columns,
        material: material(path, args)?,
        pressure: args.pressure,
    };
    let beside = contacts_path_beside(path);
    let contacts = args.contacts.as_deref().unwrap_or(&beside);
    if !contacts.exists() && args.contacts.is_none() {
        // The bead dump's own problems first, then the missing contacts.
        read_lammps_packing(&input)?;
        bail!(
            "no contact dump `{}` beside `{}`: name one with --contacts FILE",
            beside.display(),
            path.display()
        );
    }
    input.contacts = Some(contacts);
    Ok(read_lammps_packing(&input)?)
}

/// The material from `--kappa` (with `--mu`, `--poisson`, `--zeta` or
/// their defaults), else from the sidecar (each flag given overriding it).
fn material(path: &Path, args: &DumpArgs) -> anyhow::Result<Material> {
    let base = match args.kappa {
        Some(kappa) => Material::from_kappa(kappa, 0.3, Friction::Coulomb(0.3), 0.98)?,
        None => match read_units_sidecar(path)? {
            Some(m) => m,
            None => bail!(
                "the units of `{}` are unknown: it has no sidecar `{}`; give --kappa (and --mu, --pressure)",
                path.display(),
                isopack_io::units_sidecar_path(path).display()
            ),
        },
    };
    let friction = match args.mu {
        Some(mu) => Friction::from_mu(mu)?,
        None => base.friction(),
    };
    Ok(Material::from_kappa(
        base.kappa(),
        args.poisson.unwrap_or(base.poisson()),
        friction,
        args.zeta.unwrap_or(base.zeta()),
    )?)
}
