//! Checkpoint files: the state of a run in progress (any serde value,
//! postcard-encoded) in the snapshot container under its own magic bytes,
//! written atomically, read back with the header's length and checksum
//! checked, so that a damaged or half-written file is never resumed from.

use std::path::Path;

use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::atomic::{read_file, write_atomic};
use crate::format::{frame, unframe, CHECKPOINT};
use crate::snapshot::take_all;
use crate::{IoError, SnapshotError};

/// Writes `state` to `path` atomically (temporary file, fsync, rename).
pub fn write_checkpoint<T: Serialize>(path: impl AsRef<Path>, state: &T) -> Result<(), IoError> {
    let path = path.as_ref();
    let payload = postcard::to_stdvec(state).map_err(|e| IoError::Checkpoint {
        path: path.to_path_buf(),
        source: SnapshotError::Encode(CHECKPOINT.kind, e),
    })?;
    write_atomic(path, &frame(&CHECKPOINT, &payload))
}

/// Reads the checkpoint at `path`: an error names the file and what is
/// wrong (not a checkpoint, another version, truncated, corrupted, or not
/// the state asked for).
pub fn read_checkpoint<T: DeserializeOwned>(path: impl AsRef<Path>) -> Result<T, IoError> {
    let path = path.as_ref();
    let bytes = read_file(path)?;
    let decode = || {
        let (_, payload) = unframe(&CHECKPOINT, &bytes)?;
        take_all(CHECKPOINT.kind, payload)
    };
    decode().map_err(|source| IoError::Checkpoint {
        path: path.to_path_buf(),
        source,
    })
}
