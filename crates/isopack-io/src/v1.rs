//! Reading format-1 snapshots, whose packing stored a bead diameter.

use isopack_core::{Beads, Cell, ContactRecord, Material, Packing};
use serde::Deserialize;

use crate::{Provenance, Snapshot, SnapshotError};

/// The postcard layout of a format-1 snapshot.
#[derive(Deserialize)]
pub(crate) struct SnapshotV1 {
    packing: PackingV1,
    provenance: Provenance,
}

/// The format-1 packing: today's fields with the diameter after the cell.
#[derive(Deserialize)]
struct PackingV1 {
    cell: Cell,
    diameter: f64,
    beads: Beads,
    contacts: Vec<ContactRecord>,
    material: Material,
}

impl SnapshotV1 {
    /// Today's snapshot, checked as format 1 promised
    /// ([`Packing::validate_records`]); the diameter must be 1, the unit of
    /// length.
    pub(crate) fn upgrade(self) -> Result<Snapshot, SnapshotError> {
        let PackingV1 {
            cell,
            diameter,
            beads,
            contacts,
            material,
        } = self.packing;
        if diameter != 1.0 {
            return Err(SnapshotError::Diameter { diameter });
        }
        let packing = Packing {
            cell,
            beads,
            contacts,
            material,
        };
        packing.validate_records()?;
        Ok(Snapshot {
            packing,
            provenance: self.provenance,
        })
    }
}
