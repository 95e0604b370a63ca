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
    /// A contact record names a bead that the packing does not have.
    #[error("contact {contact} names bead {bead}, but the packing has {n} beads")]
    BeadOutOfRange {
        /// Index of the contact in `Packing::contacts`.
        contact: usize,
        /// The offending bead index.
        bead: u32,
        /// Number of beads of the packing.
        n: usize,
    },
    /// A contact index given to a selection is beyond the packing's contacts.
    #[error("contact index {index} out of range: the packing has {total} contacts")]
    ContactOutOfRange {
        /// The offending index.
        index: usize,
        /// Number of contacts of the packing.
        total: usize,
    },
    /// A contact joins a bead to (an image of) itself.
    #[error("contact {contact} joins bead {bead} to itself")]
    SelfContact {
        /// Index of the contact in `Packing::contacts`.
        contact: usize,
        /// The bead.
        bead: u32,
    },
    /// A contact carries a non-finite or degenerate value.
    #[error("contact {contact} (beads {i}-{j}): {problem}")]
    BadContact {
        /// Index of the contact in `Packing::contacts`.
        contact: usize,
        /// First bead.
        i: u32,
        /// Second bead.
        j: u32,
        /// What is wrong (`non-finite branch vector`, `zero-length branch`, ...).
        problem: &'static str,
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
