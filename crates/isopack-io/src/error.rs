use std::path::PathBuf;

use isopack_core::ParamError;
use thiserror::Error;

/// A packing that cannot be stored or was read back damaged: names the bead,
/// contact or field at fault.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PackingError {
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
    #[error("bead {bead}: `{column}` is not finite")]
    NonFiniteBead {
        /// Bead index (0-based).
        bead: usize,
        /// Column name.
        column: &'static str,
    },
    /// A fractional coordinate lies outside `[0, 1)`.
    #[error("bead {bead}: fractional position {s:?} is outside [0, 1)")]
    OutsideCell {
        /// Bead index (0-based).
        bead: usize,
        /// The offending fractional position.
        s: [f64; 3],
    },
    /// A contact refers to a bead that does not exist, or has `i >= j`.
    #[error("contact {contact}: beads ({i}, {j}) must satisfy i < j < n = {n}")]
    ContactIndex {
        /// Contact index (0-based).
        contact: usize,
        /// First bead.
        i: u32,
        /// Second bead.
        j: u32,
        /// Number of beads.
        n: usize,
    },
    /// Contacts are not sorted by strictly increasing `(i, j)`.
    #[error("contact {contact}: ({i}, {j}) is not after the previous contact (sorted by (i, j), no duplicates)")]
    ContactOrder {
        /// Contact index (0-based).
        contact: usize,
        /// First bead.
        i: u32,
        /// Second bead.
        j: u32,
    },
    /// A contact value is NaN or infinite, or its branch vector is zero.
    #[error("contact {contact}: `{field}` is not finite (or the branch is zero)")]
    NonFiniteContact {
        /// Contact index (0-based).
        contact: usize,
        /// Field name (`branch`, `normal_force`, `tangential`).
        field: &'static str,
    },
    /// A cell, diameter or material parameter is invalid.
    #[error(transparent)]
    Param(#[from] ParamError),
}

/// What is wrong with the bytes of a snapshot, or with the snapshot to write.
#[derive(Debug, Error)]
pub enum SnapshotError {
    /// Fewer bytes than the header.
    #[error(
        "file is {len} bytes, shorter than the {header}-byte header: truncated or not a snapshot"
    )]
    TooShort {
        /// Bytes present.
        len: usize,
        /// Header length.
        header: usize,
    },
    /// The file does not start with the isopack magic bytes.
    #[error("bad magic bytes {found:?}: not an isopack snapshot")]
    BadMagic {
        /// The first 8 bytes found.
        found: [u8; 8],
    },
    /// The file was written by a newer (or unknown) format version.
    #[error("snapshot format version {found} is not supported (this isopack reads version {supported}); upgrade isopack")]
    UnsupportedVersion {
        /// Version in the file.
        found: u32,
        /// Version this build reads and writes.
        supported: u32,
    },
    /// The payload is shorter or longer than the header says.
    #[error("payload is {actual} bytes but the header declares {declared}: file truncated or appended to")]
    PayloadLength {
        /// Length in the header.
        declared: u64,
        /// Bytes after the header.
        actual: u64,
    },
    /// The payload checksum does not match: the file is corrupted.
    #[error(
        "checksum mismatch (stored {stored:#010x}, computed {computed:#010x}): file corrupted"
    )]
    Checksum {
        /// CRC32 stored in the header.
        stored: u32,
        /// CRC32 of the payload read.
        computed: u32,
    },
    /// The payload passed the checksum but does not decode as a snapshot.
    #[error("payload does not decode as a snapshot: {0}")]
    Decode(postcard::Error),
    /// The payload decodes but is followed by extra bytes.
    #[error("payload has {extra} bytes after the snapshot: written by a faulty writer")]
    TrailingPayload {
        /// Bytes left over.
        extra: usize,
    },
    /// The snapshot could not be encoded.
    #[error("snapshot could not be encoded: {0}")]
    Encode(postcard::Error),
    /// The decoded (or to-be-written) packing is invalid.
    #[error("invalid packing: {0}")]
    Packing(#[from] PackingError),
    /// The provenance parameters are not valid JSON.
    #[error("provenance parameters are not valid JSON: {0}")]
    Parameters(#[from] serde_json::Error),
}

/// An error of one of the file operations of this crate, with the path.
#[derive(Debug, Error)]
pub enum IoError {
    /// The operating system refused an operation on the file.
    #[error("cannot {op} `{}`: {source}", path.display())]
    File {
        /// What was being done (`create`, `write`, `rename`, `read`, ...).
        op: &'static str,
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// The snapshot in (or for) the file is damaged or invalid.
    #[error("snapshot `{}`: {source}", path.display())]
    Snapshot {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        source: SnapshotError,
    },
    /// The packing to export is invalid.
    #[error("cannot export `{}`: {source}", path.display())]
    Export {
        /// The file.
        path: PathBuf,
        /// What is wrong with the packing.
        source: PackingError,
    },
}
