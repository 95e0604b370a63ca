//! The snapshot: a packing and how it was made.

use std::path::Path;

use isopack_core::Packing;
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

use crate::atomic::{read_file, write_atomic};
use crate::format::{frame, unframe, SNAPSHOT};
use crate::v1::SnapshotV1;
use crate::{IoError, SnapshotError};

/// Everything needed to resume from, or to analyse, a packing: the state and
/// its provenance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Snapshot {
    /// The packing (cell, beads, contacts with forces, material).
    pub packing: Packing,
    /// How it was made.
    pub provenance: Provenance,
}

/// How a packing was made, so that a result can be traced and redone.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Provenance {
    /// Preparation procedure (`"A"`, `"D"`, `"gas"`, ...).
    pub procedure: String,
    /// Step of the procedure that produced this state (`"melt"`,
    /// `"compress"`, ...).
    pub step: String,
    /// Seed of the random generator of the whole procedure.
    pub seed: u64,
    /// Parameters of the procedure as a JSON object with keys sorted at
    /// every level (see [`Provenance::new`]), so equal parameters give equal
    /// bytes.
    pub parameters: String,
    /// Version of isopack that wrote the snapshot.
    pub isopack_version: String,
    /// Git revision of the source tree, with `-dirty` if it had changes,
    /// when the caller knows it.
    pub git_revision: Option<String>,
    /// What this state was derived from (e.g. the parent snapshot's file
    /// name and checksum), when it was derived from another.
    pub parent: Option<String>,
    /// Wall-clock time of creation, seconds since the Unix epoch. `None`
    /// keeps files bit-identical between identical runs.
    pub created_unix_s: Option<u64>,
}

impl Provenance {
    /// Provenance of step `step` of procedure `procedure` run with `seed`
    /// and `parameters` (any serde-serialisable value, stored as canonical
    /// JSON with sorted keys). `isopack_version` is this crate's version;
    /// the optional fields are `None`.
    pub fn new(
        procedure: &str,
        step: &str,
        seed: u64,
        parameters: &impl Serialize,
    ) -> Result<Self, SnapshotError> {
        let value = canonical(serde_json::to_value(parameters)?);
        Ok(Provenance {
            procedure: procedure.to_owned(),
            step: step.to_owned(),
            seed,
            parameters: serde_json::to_string(&value)?,
            isopack_version: env!("CARGO_PKG_VERSION").to_owned(),
            git_revision: None,
            parent: None,
            created_unix_s: None,
        })
    }

    /// The parameters parsed back as JSON.
    pub fn parameters_json(&self) -> Result<Value, SnapshotError> {
        Ok(serde_json::from_str(&self.parameters)?)
    }
}

/// Sorts object keys at every level, whatever map type serde_json was built
/// with (its `preserve_order` feature keeps insertion order).
fn canonical(value: Value) -> Value {
    match value {
        Value::Object(map) => {
            let mut entries: Vec<(String, Value)> = map.into_iter().collect();
            entries.sort_by(|a, b| a.0.cmp(&b.0));
            let sorted: Map<String, Value> = entries
                .into_iter()
                .map(|(k, v)| (k, canonical(v)))
                .collect();
            Value::Object(sorted)
        }
        Value::Array(items) => Value::Array(items.into_iter().map(canonical).collect()),
        other => other,
    }
}

/// Encodes a snapshot as the bytes of a snapshot file (header + postcard
/// payload, format [`FORMAT_VERSION`](crate::FORMAT_VERSION)), after
/// checking the packing ([`Packing::validate`]) and the parameters JSON.
pub fn encode_snapshot(snapshot: &Snapshot) -> Result<Vec<u8>, SnapshotError> {
    snapshot.packing.validate()?;
    snapshot.provenance.parameters_json()?;
    let payload =
        postcard::to_stdvec(snapshot).map_err(|e| SnapshotError::Encode("snapshot", e))?;
    Ok(frame(&SNAPSHOT, &payload))
}

/// Decodes the bytes of a snapshot file, checking header, checksum, the
/// packing and the parameters JSON. Format 2 is checked against the whole
/// packing contract ([`Packing::validate`]); format 1, whose branch vectors
/// were not tied to the positions, against what it promised
/// ([`Packing::validate_records`], diameter 1).
pub fn decode_snapshot(bytes: &[u8]) -> Result<Snapshot, SnapshotError> {
    let snapshot = match unframe(&SNAPSHOT, bytes)? {
        (1, payload) => take_all::<SnapshotV1>("snapshot", payload)?.upgrade()?,
        (_, payload) => {
            let snapshot: Snapshot = take_all("snapshot", payload)?;
            snapshot.packing.validate()?;
            snapshot
        }
    };
    snapshot.provenance.parameters_json()?;
    Ok(snapshot)
}

/// The postcard value that is the whole of `payload`.
pub(crate) fn take_all<'a, T: Deserialize<'a>>(
    kind: &'static str,
    payload: &'a [u8],
) -> Result<T, SnapshotError> {
    let (value, rest) =
        postcard::take_from_bytes(payload).map_err(|e| SnapshotError::Decode(kind, e))?;
    if !rest.is_empty() {
        return Err(SnapshotError::TrailingPayload { extra: rest.len() });
    }
    Ok(value)
}

/// Writes `snapshot` to `path` atomically (temporary file in the same
/// directory, fsync, rename): readers see the old file or the new one.
pub fn write_snapshot(path: impl AsRef<Path>, snapshot: &Snapshot) -> Result<(), IoError> {
    let path = path.as_ref();
    let bytes = encode_snapshot(snapshot).map_err(|source| IoError::Snapshot {
        path: path.to_path_buf(),
        source,
    })?;
    write_atomic(path, &bytes)
}

/// Reads and checks the snapshot at `path`.
pub fn read_snapshot(path: impl AsRef<Path>) -> Result<Snapshot, IoError> {
    let path = path.as_ref();
    let bytes = read_file(path)?;
    decode_snapshot(&bytes).map_err(|source| IoError::Snapshot {
        path: path.to_path_buf(),
        source,
    })
}
