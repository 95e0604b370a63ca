//! Reading LAMMPS text dumps back as packings: a `dump custom` of the beads
//! and a `dump local` of the contacts, ours or a user's, in reduced units.

mod beads;
mod contacts;
mod error;
mod frame;

use std::fs;
use std::path::{Path, PathBuf};

use isopack_core::{Friction, Material, Packing};
use serde_json::Value;

pub use contacts::{ColumnRef, ContactColumns, ContactField};
pub use error::{DumpError, DumpProblem};

use beads::BeadTable;
use frame::{Frame, Rows};

/// What to read: the bead dump, the contact dump (if any), how its columns
/// map, the material and the pressure unit.
#[derive(Debug, Clone)]
pub struct DumpInput<'a> {
    /// `dump custom` of the beads: `id`, a position triple, `radius` or
    /// `diameter`; optionally `vx vy vz`, `omegax omegay omegaz`,
    /// `fx fy fz`, `tqx tqy tqz`.
    pub beads: &'a Path,
    /// `dump local` of the contacts; `None` gives a packing without contacts.
    pub contacts: Option<&'a Path>,
    /// Column mapping of the contact dump (empty: isopack's columns).
    pub columns: &'a ContactColumns,
    /// The contact material (κ, ν, µ, ζ) the packing was made with.
    pub material: Material,
    /// The confining pressure P in the dump's force/length² unit (1 for a
    /// dump in isopack's reduced units). Forces are divided by P a², torques
    /// by P a³, lengths and velocities by the bead diameter a of the dump.
    pub pressure: f64,
}

/// Reads a packing from LAMMPS text dumps. Beads are ordered by id (bead k
/// has the k-th smallest id); contacts get `i < j`, are sorted, their
/// branch vectors come from the positions (nearest image), and a contact
/// whose beads do not touch, a repeated id or pair, a non-finite value, a
/// row of the wrong length, a box that is not orthogonal and periodic, or a
/// dump without bead sizes is an error naming the file, line and column.
pub fn read_lammps_packing(input: &DumpInput<'_>) -> Result<Packing, DumpError> {
    let text = read(input.beads)?;
    let frame = Frame::parse(input.beads, &text, Rows::Atoms)?;
    let table = BeadTable::read(&frame, input.pressure)?;
    let contacts = match input.contacts {
        Some(path) => {
            let text = read(path)?;
            let frame = Frame::parse(path, &text, Rows::Entries)?;
            let force_unit = input.pressure * table.diameter * table.diameter;
            contacts::read_contacts(&frame, input.columns, &table, force_unit)?
        }
        None => Vec::new(),
    };
    let packing = Packing {
        cell: table.cell,
        beads: table.beads,
        contacts,
        material: input.material,
    };
    packing
        .validate()
        .map_err(|e| DumpError::file(input.beads, DumpProblem::Invalid(Box::new(e))))?;
    Ok(packing)
}

/// The contact dump that goes with bead dump `X.dump`: `X.contacts.dump`
/// (for a name without `.dump`, `<name>.contacts.dump`).
pub fn contacts_path_beside(beads: &Path) -> PathBuf {
    let name = beads
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let stem = name.strip_suffix(".dump").unwrap_or(&name);
    beads.with_file_name(format!("{stem}.contacts.dump"))
}

/// The material stated in the units sidecar of `dump` (see
/// [`units_sidecar_path`](crate::units_sidecar_path)); `Ok(None)` when the
/// dump has no sidecar.
pub fn read_units_sidecar(dump: &Path) -> Result<Option<Material>, DumpError> {
    let path = crate::units_sidecar_path(dump);
    if !path.exists() {
        return Ok(None);
    }
    let text = read(&path)?;
    let fail = |what: String| DumpError::file(&path, DumpProblem::Sidecar(what));
    let json: Value = serde_json::from_str(&text).map_err(|e| fail(format!("not JSON: {e}")))?;
    let m = &json["material"];
    let number = |key: &str| {
        m[key]
            .as_f64()
            .ok_or_else(|| fail(format!("`material.{key}` is not a number")))
    };
    let mu = match &m["mu"] {
        Value::String(s) if s == "inf" => f64::INFINITY,
        _ => number("mu")?,
    };
    let friction = Friction::from_mu(mu).map_err(|e| DumpError::file(&path, e.into()))?;
    let material = Material::from_kappa(
        number("kappa")?,
        number("poisson")?,
        friction,
        number("zeta")?,
    )
    .map_err(|e| DumpError::file(&path, e.into()))?;
    Ok(Some(material))
}

fn read(path: &Path) -> Result<String, DumpError> {
    fs::read_to_string(path).map_err(|e| DumpError::file(path, DumpProblem::Read(e)))
}
