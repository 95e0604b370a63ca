//! Checks that a packing is one the rest of isopack can use.

use isopack_core::{Cell, DVec3, Material, Packing, ParamError};

use crate::PackingError;

/// Checks everything a reader of a packing relies on: cell lengths, bead
/// diameter and material parameters valid; every bead column of length n;
/// every bead value finite with `s ∈ [0, 1)³`; every contact with
/// `i < j < n`, contacts sorted by strictly increasing `(i, j)`, finite
/// values and a non-zero branch vector. Returns the first problem found.
///
/// Both [`write_snapshot`](crate::write_snapshot) and
/// [`read_snapshot`](crate::read_snapshot) call it, so an invalid packing is
/// refused when written, not discovered when read back.
pub fn validate_packing(packing: &Packing) -> Result<(), PackingError> {
    validate_parameters(packing)?;
    validate_beads(packing)?;
    validate_contacts(packing)
}

/// Serde bypasses the validating constructors of core, so rebuild through
/// them.
fn validate_parameters(packing: &Packing) -> Result<(), PackingError> {
    Cell::new(packing.cell.lengths())?;
    ParamError::positive("diameter", packing.diameter)?;
    let m = &packing.material;
    Material::from_kappa(m.kappa(), m.poisson(), m.friction(), m.zeta())?;
    Ok(())
}

fn validate_beads(packing: &Packing) -> Result<(), PackingError> {
    let beads = &packing.beads;
    let n = beads.s.len();
    let columns = [
        ("vel", &beads.vel),
        ("omega", &beads.omega),
        ("force", &beads.force),
        ("torque", &beads.torque),
    ];
    for (column, values) in columns {
        if values.len() != n {
            return Err(PackingError::ColumnLength {
                column,
                len: values.len(),
                n,
            });
        }
    }
    for (bead, s) in beads.s.iter().enumerate() {
        if !s.is_finite() {
            return Err(PackingError::NonFiniteBead { bead, column: "s" });
        }
        if s.min_element() < 0.0 || s.max_element() >= 1.0 {
            return Err(PackingError::OutsideCell {
                bead,
                s: s.to_array(),
            });
        }
    }
    for (column, values) in columns {
        if let Some(bead) = values.iter().position(|v| !v.is_finite()) {
            return Err(PackingError::NonFiniteBead { bead, column });
        }
    }
    Ok(())
}

fn validate_contacts(packing: &Packing) -> Result<(), PackingError> {
    let n = packing.n();
    let mut previous: Option<(u32, u32)> = None;
    for (contact, c) in packing.contacts.iter().enumerate() {
        if c.i >= c.j || c.j as usize >= n {
            return Err(PackingError::ContactIndex {
                contact,
                i: c.i,
                j: c.j,
                n,
            });
        }
        if previous.is_some_and(|p| p >= (c.i, c.j)) {
            return Err(PackingError::ContactOrder {
                contact,
                i: c.i,
                j: c.j,
            });
        }
        previous = Some((c.i, c.j));
        let bad_field = if !c.branch.is_finite() || c.branch == DVec3::ZERO {
            Some("branch")
        } else if !c.normal_force.is_finite() {
            Some("normal_force")
        } else if !c.tangential.is_finite() {
            Some("tangential")
        } else {
            None
        };
        if let Some(field) = bad_field {
            return Err(PackingError::NonFiniteContact { contact, field });
        }
    }
    Ok(())
}
