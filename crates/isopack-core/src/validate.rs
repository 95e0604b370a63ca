//! The contract of a [`Packing`]: what every reader may rely on, checked in
//! one place with one error type.

use glam::DVec3;
use thiserror::Error;

use crate::{Cell, ContactRecord, Material, Packing, ParamError};

/// Largest distance, in a, allowed between a contact's branch vector and
/// the nearest-image separation of its beads' positions. Round-off of
/// `r = L·s` is below 1e-10 a for cells up to 10⁵ a long; a typical contact
/// deflection is 1/κ ≥ 5e-6 a, so a branch off by more than this describes
/// another geometry.
pub const BRANCH_TOLERANCE: f64 = 1e-9;

/// Why a packing breaks its contract: names the bead or contact, the field
/// and the value at fault.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PackingError {
    /// A cell length or a material parameter is invalid (deserialisation
    /// bypasses the validating constructors).
    #[error(transparent)]
    Parameter(#[from] ParamError),
    /// A bead column does not have one entry per bead.
    #[error("bead column `{column}` has {len} entries for {n} beads")]
    ColumnLength {
        /// Column name (`vel`, `omega`, `force`, `torque`).
        column: &'static str,
        /// Its length.
        len: usize,
        /// Number of beads (length of `s`).
        n: usize,
    },
    /// A bead value is NaN or infinite.
    #[error("bead {bead}: `{column}` is not finite ({value:?})")]
    NonFiniteBead {
        /// Bead index (0-based).
        bead: usize,
        /// Column name (`s`, `vel`, `omega`, `force`, `torque`).
        column: &'static str,
        /// The offending value.
        value: [f64; 3],
    },
    /// A fractional position lies outside `[0, 1)³`.
    #[error("bead {bead}: fractional position {s:?} is outside [0, 1)")]
    OutsideCell {
        /// Bead index (0-based).
        bead: usize,
        /// The offending fractional position.
        s: [f64; 3],
    },
    /// A contact's beads are not in increasing order (`i >= j`, which
    /// includes a bead touching itself).
    #[error("contact {contact}: beads ({i}, {j}) must satisfy i < j")]
    ContactOrientation {
        /// Contact index (0-based).
        contact: usize,
        /// First bead.
        i: u32,
        /// Second bead.
        j: u32,
    },
    /// A contact names a bead the packing does not have.
    #[error("contact {contact}: beads ({i}, {j}) must satisfy j < n = {n}")]
    ContactBeadOutOfRange {
        /// Contact index (0-based).
        contact: usize,
        /// First bead.
        i: u32,
        /// Second bead, the one out of range.
        j: u32,
        /// Number of beads.
        n: usize,
    },
    /// A contact repeats the one before it.
    #[error("contact {contact}: ({i}, {j}) repeats the previous contact")]
    DuplicateContact {
        /// Contact index (0-based).
        contact: usize,
        /// First bead.
        i: u32,
        /// Second bead.
        j: u32,
    },
    /// Contacts are not sorted by increasing `(i, j)`.
    #[error(
        "contact {contact}: ({i}, {j}) comes after {previous:?}: contacts must be sorted by (i, j)"
    )]
    ContactsUnsorted {
        /// Contact index (0-based).
        contact: usize,
        /// First bead.
        i: u32,
        /// Second bead.
        j: u32,
        /// `(i, j)` of the contact before it.
        previous: (u32, u32),
    },
    /// A contact vector (`branch`, `tangential`) is NaN or infinite.
    #[error("contact {contact} ({i}, {j}): `{field}` is not finite ({value:?})")]
    NonFiniteContact {
        /// Contact index (0-based).
        contact: usize,
        /// First bead.
        i: u32,
        /// Second bead.
        j: u32,
        /// Field name (`branch`, `tangential`).
        field: &'static str,
        /// The offending value.
        value: [f64; 3],
    },
    /// A contact's elastic normal force is NaN or infinite.
    #[error("contact {contact} ({i}, {j}): `normal_force` is not finite ({value})")]
    NonFiniteNormalForce {
        /// Contact index (0-based).
        contact: usize,
        /// First bead.
        i: u32,
        /// Second bead.
        j: u32,
        /// The offending value, in a²P.
        value: f64,
    },
    /// A contact's branch vector is zero: its normal is undefined.
    #[error("contact {contact} ({i}, {j}): `branch` is zero, the normal is undefined")]
    ZeroBranch {
        /// Contact index (0-based).
        contact: usize,
        /// First bead.
        i: u32,
        /// Second bead.
        j: u32,
    },
    /// A contact's branch vector is not the nearest-image separation of its
    /// beads' positions (within [`BRANCH_TOLERANCE`]).
    #[error("contact {contact} ({i}, {j}): `branch` differs from the nearest-image separation of the beads' positions ({branch:?} a against {separation:?} a)")]
    BranchMismatch {
        /// Contact index (0-based).
        contact: usize,
        /// First bead.
        i: u32,
        /// Second bead.
        j: u32,
        /// The stored branch vector, in a.
        branch: [f64; 3],
        /// `cell.separation(s_i, s_j)`, in a.
        separation: [f64; 3],
    },
}

impl Packing {
    /// Checks the whole contract of a packing and returns the first breach:
    /// [`Packing::validate_records`], then the geometry — every branch vector
    /// is the nearest-image separation `L·(s_j − s_i − round(s_j − s_i))` of
    /// its beads (Sec. II B) within [`BRANCH_TOLERANCE`].
    ///
    /// O(n + contacts), no allocation. Every crate that reads a packing
    /// relies on this contract and calls this check (wrapping its error),
    /// adding only conditions of its own.
    pub fn validate(&self) -> Result<(), PackingError> {
        self.validate_records()?;
        for (contact, c) in self.contacts.iter().enumerate() {
            check_branch(&self.cell, &self.beads.s, contact, c)?;
        }
        Ok(())
    }

    /// The contract without the geometry: cell lengths and material valid;
    /// every bead column of length n; every bead value finite with
    /// `s ∈ [0, 1)³`; every contact with `i < j < n`, sorted by strictly
    /// increasing `(i, j)`, with finite values and a non-zero branch.
    ///
    /// It is what format-1 snapshots promised (their branch vectors were not
    /// tied to the positions), so `isopack-io` reads them with it; every
    /// other reader calls [`Packing::validate`].
    pub fn validate_records(&self) -> Result<(), PackingError> {
        Cell::new(self.cell.lengths())?;
        let m = &self.material;
        Material::from_kappa(m.kappa(), m.poisson(), m.friction(), m.zeta())?;
        self.validate_beads()?;
        let mut previous = None;
        for (contact, c) in self.contacts.iter().enumerate() {
            check_contact(self.n(), previous, contact, c)?;
            previous = Some((c.i, c.j));
        }
        Ok(())
    }

    fn validate_beads(&self) -> Result<(), PackingError> {
        let beads = &self.beads;
        let n = beads.len();
        let columns = [
            ("vel", &beads.vel),
            ("omega", &beads.omega),
            ("force", &beads.force),
            ("torque", &beads.torque),
        ];
        for (column, values) in columns {
            if values.len() != n {
                let len = values.len();
                return Err(PackingError::ColumnLength { column, len, n });
            }
        }
        for (bead, s) in beads.s.iter().enumerate() {
            if !s.is_finite() {
                let value = s.to_array();
                return Err(PackingError::NonFiniteBead {
                    bead,
                    column: "s",
                    value,
                });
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
                let value = values[bead].to_array();
                return Err(PackingError::NonFiniteBead {
                    bead,
                    column,
                    value,
                });
            }
        }
        Ok(())
    }
}

/// The record checks of contact number `contact`, `previous` being the
/// `(i, j)` of the contact before it.
fn check_contact(
    n: usize,
    previous: Option<(u32, u32)>,
    contact: usize,
    c: &ContactRecord,
) -> Result<(), PackingError> {
    let (i, j) = (c.i, c.j);
    if i >= j {
        return Err(PackingError::ContactOrientation { contact, i, j });
    }
    if j as usize >= n {
        return Err(PackingError::ContactBeadOutOfRange { contact, i, j, n });
    }
    match previous {
        Some(p) if p == (i, j) => return Err(PackingError::DuplicateContact { contact, i, j }),
        Some(previous) if previous > (i, j) => {
            return Err(PackingError::ContactsUnsorted {
                contact,
                i,
                j,
                previous,
            })
        }
        _ => {}
    }
    let vector = |field, v: DVec3| {
        (!v.is_finite()).then_some(PackingError::NonFiniteContact {
            contact,
            i,
            j,
            field,
            value: v.to_array(),
        })
    };
    if let Some(e) = vector("branch", c.branch).or_else(|| vector("tangential", c.tangential)) {
        return Err(e);
    }
    if !c.normal_force.is_finite() {
        let value = c.normal_force;
        return Err(PackingError::NonFiniteNormalForce {
            contact,
            i,
            j,
            value,
        });
    }
    if c.branch == DVec3::ZERO {
        return Err(PackingError::ZeroBranch { contact, i, j });
    }
    Ok(())
}

/// The geometry check of one contact whose records passed.
fn check_branch(
    cell: &Cell,
    s: &[DVec3],
    contact: usize,
    c: &ContactRecord,
) -> Result<(), PackingError> {
    let separation = cell.separation(s[c.i as usize], s[c.j as usize]);
    if (c.branch - separation).length() <= BRANCH_TOLERANCE {
        return Ok(());
    }
    Err(PackingError::BranchMismatch {
        contact,
        i: c.i,
        j: c.j,
        branch: c.branch.to_array(),
        separation: separation.to_array(),
    })
}
