//! What can be wrong with a LAMMPS text dump read as a packing: the file, the
//! line and the column, and the problem in words.

use std::fmt;
use std::path::PathBuf;

use isopack_core::ParamError;
use thiserror::Error;

/// A dump that cannot be read as a packing. Its message names the file, the
/// line (1-based) and the column when the problem has one.
#[derive(Debug, Error)]
#[error("`{}`{}: {problem}", path.display(), Location { line: *line, column })]
pub struct DumpError {
    /// The file.
    pub path: PathBuf,
    /// Line of the problem, from 1, when it has one.
    pub line: Option<usize>,
    /// Column name (as in the `ITEM: ATOMS` / `ITEM: ENTRIES` line), when
    /// the problem is in one column.
    pub column: Option<String>,
    /// What is wrong.
    pub problem: DumpProblem,
}

/// `, line 12, column `radius``.
struct Location<'a> {
    line: Option<usize>,
    column: &'a Option<String>,
}

impl fmt::Display for Location<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(line) = self.line {
            write!(f, ", line {line}")?;
        }
        if let Some(column) = self.column {
            write!(f, ", column `{column}`")?;
        }
        Ok(())
    }
}

/// The problems a dump can have.
#[derive(Debug, Error)]
pub enum DumpProblem {
    /// The operating system could not read the file.
    #[error("cannot read the file: {0}")]
    Read(std::io::Error),
    /// The file ends before an item or a row it announced.
    #[error("the file ends early: expected {0}")]
    Truncated(&'static str),
    /// A line that should start an item does not.
    #[error("expected an `ITEM:` line, found `{0}`")]
    NotAnItem(String),
    /// A required item is absent.
    #[error("no `ITEM: {0}` before the rows")]
    MissingItem(&'static str),
    /// A dump of atoms where contacts were expected, or the reverse.
    #[error("`ITEM: {found}`: expected a {expected}")]
    WrongKind {
        /// The item found.
        found: String,
        /// What this file should be.
        expected: &'static str,
    },
    /// A field is not a number.
    #[error("`{0}` is not a number")]
    NotANumber(String),
    /// A field is NaN or infinite.
    #[error("`{0}` is not finite")]
    NotFinite(String),
    /// An id or a count is not a non-negative integer.
    #[error("`{0}` is not a non-negative integer")]
    NotAnInteger(String),
    /// A row has the wrong number of fields.
    #[error("{found} values for the {expected} columns of the `ITEM:` header")]
    RowLength {
        /// Fields on the line.
        found: usize,
        /// Columns in the header.
        expected: usize,
    },
    /// More rows than `NUMBER OF ...` declared.
    #[error("more rows than the {declared} declared by `ITEM: NUMBER OF ...`")]
    ExtraRows {
        /// The declared count.
        declared: usize,
    },
    /// A second frame follows the first.
    #[error("a second frame starts here: isopack reads one frame per file (write the frame to analyse on its own)")]
    SeveralFrames,
    /// The box is triclinic.
    #[error("triclinic box (`{0}`): isopack's cell is rectangular (orthogonal boxes only)")]
    Triclinic(String),
    /// A boundary is not periodic.
    #[error(
        "boundary `{0}` is not periodic: isopack's cell is periodic in x, y and z (`pp pp pp`)"
    )]
    NotPeriodic(String),
    /// A box bound line is not `lo hi` with lo < hi.
    #[error("box bounds `{0}` are not `lo hi` with lo < hi")]
    BadBounds(String),
    /// A column the reader needs is absent.
    #[error("no {0} column")]
    MissingColumn(&'static str),
    /// A column named in the contact mapping is absent.
    #[error("the contact column mapping names `{0}`, which is not a column of this file")]
    UnknownColumn(String),
    /// The contact columns are not isopack's and no mapping was given.
    #[error("columns `{0}` are not isopack's (id1 id2 nx ny nz N Tx Ty Tz): give a contact column mapping such as i=1,j=2,fx=3,fy=4,fz=5")]
    NeedMapping(String),
    /// A bead id appears twice.
    #[error("bead id {id} appears twice (first on line {first})")]
    DuplicateId {
        /// The id.
        id: u64,
        /// Line of its first appearance.
        first: usize,
    },
    /// Beads of different sizes.
    #[error("bead diameter {found} differs from {first} (line {first_line}): isopack handles equal beads only")]
    Polydisperse {
        /// This bead's diameter.
        found: f64,
        /// The first bead's diameter.
        first: f64,
        /// Line of the first bead.
        first_line: usize,
    },
    /// The bead dump has no rows.
    #[error("the dump holds no beads")]
    NoBeads,
    /// A bead has a zero or negative size.
    #[error("bead diameter {0} is not > 0")]
    BadDiameter(f64),
    /// A contact names a bead that is not in the bead dump.
    #[error("bead id {0} is not in the bead dump")]
    UnknownId(u64),
    /// A contact joins a bead to itself.
    #[error("contact of bead {0} with itself")]
    SelfContact(u64),
    /// The same pair appears twice.
    #[error("contact ({i}, {j}) appears twice (first on line {first})")]
    DuplicateContact {
        /// First bead id.
        i: u64,
        /// Second bead id.
        j: u64,
        /// Line of its first appearance.
        first: usize,
    },
    /// The two beads of a contact are too far apart to touch.
    #[error("beads {i} and {j} are {distance:.4} a apart (nearest image), they do not touch: wrong column mapping, or contacts of another frame?")]
    NotTouching {
        /// First bead id.
        i: u64,
        /// Second bead id.
        j: u64,
        /// Centre distance, in bead diameters.
        distance: f64,
    },
    /// The contact column mapping itself is malformed or incomplete.
    #[error("contact column mapping: {0}")]
    Mapping(String),
    /// The units sidecar is unreadable.
    #[error("units sidecar: {0}")]
    Sidecar(String),
    /// The packing read fails isopack's checks.
    #[error("the packing read is invalid: {0}")]
    Invalid(Box<isopack_core::PackingError>),
    /// A parameter (pressure, κ, ...) is invalid.
    #[error(transparent)]
    Param(#[from] ParamError),
}

impl DumpError {
    /// An error of the whole file (no line, no column).
    pub(crate) fn file(path: &std::path::Path, problem: DumpProblem) -> Self {
        DumpError {
            path: path.to_path_buf(),
            line: None,
            column: None,
            problem,
        }
    }
}
