//! The error of the rigidity analysis.

use isopack_core::PackingError;
use thiserror::Error;

/// Everything that can go wrong in the rigidity analysis. Each variant names
/// the bead, contact or field at fault. A network that is merely *not rigid*
/// is not an error: it is a verdict of the check (see
/// [`RigidityReport::require_rigid`](crate::RigidityReport::require_rigid)).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum RigidityError {
    /// A selection slice does not have one entry per bead or per contact.
    #[error("{what} has {found} entries, expected {expected}")]
    SelectionLength {
        /// Which selection (`bead roles`, `contact mask`).
        what: &'static str,
        /// Entries expected (beads or contacts of the packing).
        expected: usize,
        /// Entries given.
        found: usize,
    },
    /// The packing breaks its contract ([`Packing::validate`](isopack_core::Packing::validate)).
    #[error("invalid packing: {0}")]
    Packing(#[from] PackingError),
    /// A contact index given to a selection is beyond the packing's contacts.
    #[error("contact index {index} out of range: the packing has {total} contacts")]
    ContactOutOfRange {
        /// The offending index.
        index: usize,
        /// Number of contacts of the packing.
        total: usize,
    },
    /// A parameter of the analysis is out of range.
    #[error("invalid parameter `{field}` = {value}: {reason}")]
    Param {
        /// Field name as written in the params struct.
        field: &'static str,
        /// The rejected value.
        value: f64,
        /// What it should have been.
        reason: &'static str,
    },
    /// The network is too large for a dense computation.
    #[error("dense {what} of a {rows} x {cols} matrix refused: limit is {limit} rows or columns")]
    TooLargeForDense {
        /// Which computation (`SVD of G`, ...).
        what: &'static str,
        /// Rows of the matrix.
        rows: usize,
        /// Columns of the matrix.
        cols: usize,
        /// Largest dimension accepted.
        limit: usize,
    },
    /// faer failed for a reason other than a non-positive pivot (memory,
    /// index overflow) or the SVD did not converge.
    #[error("linear algebra failure in {stage}: {detail}")]
    LinearAlgebra {
        /// Which stage (`symbolic Cholesky`, `numeric Cholesky`, `SVD`).
        stage: &'static str,
        /// faer's own description.
        detail: String,
    },
    /// The backbone is not rigid: the check found a floppy mode.
    #[error("network not rigid: floppy mode through {dof} (relative pivot {relative_pivot:e})")]
    Floppy {
        /// The degree of freedom whose pivot failed, in packing numbering.
        dof: crate::Dof,
        /// Pivot divided by the matrix diagonal (≤ tolerance).
        relative_pivot: f64,
    },
}
