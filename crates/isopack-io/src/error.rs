//! The errors of the file operations.

use std::path::PathBuf;

use isopack_core::PackingError;
use thiserror::Error;

/// What is wrong with the bytes of a snapshot (or of a checkpoint), or with
/// the snapshot to write.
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
    #[error("bad magic bytes {found:?}: not an isopack {kind}")]
    BadMagic {
        /// What the file should be: "snapshot" or "checkpoint".
        kind: &'static str,
        /// The first 8 bytes found.
        found: [u8; 8],
    },
    /// The file was written by a newer (or unknown) format version.
    #[error("{kind} format version {found} is not supported (this isopack reads versions {oldest} to {newest}); upgrade isopack")]
    UnsupportedVersion {
        /// "snapshot" or "checkpoint".
        kind: &'static str,
        /// Version in the file.
        found: u32,
        /// Oldest version this build reads.
        oldest: u32,
        /// Version this build writes (the newest it reads).
        newest: u32,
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
    /// The payload passed the checksum but does not decode as what the
    /// file should be ("snapshot" or "checkpoint").
    #[error("payload does not decode as a {0}: {1}")]
    Decode(&'static str, postcard::Error),
    /// The payload decodes but is followed by extra bytes.
    #[error("payload has {extra} bytes after its end: written by a faulty writer")]
    TrailingPayload {
        /// Bytes left over.
        extra: usize,
    },
    /// The snapshot (or checkpoint: the first field) could not be encoded.
    #[error("{0} could not be encoded: {1}")]
    Encode(&'static str, postcard::Error),
    /// The decoded (or to-be-written) packing breaks the packing contract
    /// ([`Packing::validate`](isopack_core::Packing::validate)).
    #[error("invalid packing: {0}")]
    Packing(#[from] PackingError),
    /// A format-1 snapshot stores a bead diameter other than 1, which the
    /// unit of length (a = 1) cannot represent.
    #[error("format-1 snapshot has bead diameter {diameter}: lengths are in bead diameters, so only 1 can be read")]
    Diameter {
        /// The stored diameter.
        diameter: f64,
    },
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
    /// The checkpoint in (or for) the file is damaged or cannot be encoded.
    #[error("checkpoint `{}`: {source}", path.display())]
    Checkpoint {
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
