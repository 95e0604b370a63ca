//! The snapshot container: header + payload.

use crate::SnapshotError;

/// First 8 bytes of every snapshot file.
pub const MAGIC: [u8; 8] = *b"ISOPACK\0";

/// First 8 bytes of every checkpoint file.
pub const CHECKPOINT_MAGIC: [u8; 8] = *b"ISOPCKPT";

/// Snapshot format version written by this build. Bump it whenever the
/// postcard layout of `Snapshot` changes, and keep reading the older ones.
///
/// - 1: the packing stored its bead diameter (always 1), and its contract
///   did not tie branch vectors to positions.
/// - 2: no diameter (lengths are in bead diameters), the full contract of
///   [`Packing::validate`](isopack_core::Packing::validate).
pub const FORMAT_VERSION: u32 = 2;

/// Oldest format version this build reads.
pub const OLDEST_READABLE_VERSION: u32 = 1;

/// Header length in bytes: magic (8), version (u32), payload length (u64),
/// CRC32 of the payload (u32), all little-endian.
pub const HEADER_LEN: usize = 8 + 4 + 8 + 4;

/// A kind of file in this container: its magic bytes and the format
/// versions this build writes and reads.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Container {
    /// What the file is, for messages: "snapshot" or "checkpoint".
    pub kind: &'static str,
    pub magic: [u8; 8],
    /// Version written.
    pub version: u32,
    /// Oldest version read.
    pub oldest: u32,
}

/// Snapshot files.
pub(crate) const SNAPSHOT: Container = Container {
    kind: "snapshot",
    magic: MAGIC,
    version: FORMAT_VERSION,
    oldest: OLDEST_READABLE_VERSION,
};

/// Checkpoints of a run in progress: the same header, their own magic and
/// versions (the engine's state is not a packing).
pub(crate) const CHECKPOINT: Container = Container {
    kind: "checkpoint",
    magic: CHECKPOINT_MAGIC,
    version: 1,
    oldest: 1,
};

/// Prepends the header of `container` to `payload`.
pub(crate) fn frame(container: &Container, payload: &[u8]) -> Vec<u8> {
    let mut bytes = Vec::with_capacity(HEADER_LEN + payload.len());
    bytes.extend_from_slice(&container.magic);
    bytes.extend_from_slice(&container.version.to_le_bytes());
    bytes.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    bytes.extend_from_slice(&crc32fast::hash(payload).to_le_bytes());
    bytes.extend_from_slice(payload);
    bytes
}

/// Checks the header of `bytes` (a file of `container`'s kind) and returns
/// the format version and the payload it protects.
///
/// Checks run in the order magic, version, length, checksum, so a file of
/// another kind or version is reported as such rather than as corrupted.
pub(crate) fn unframe<'a>(
    container: &Container,
    bytes: &'a [u8],
) -> Result<(u32, &'a [u8]), SnapshotError> {
    let (header, payload) =
        bytes
            .split_first_chunk::<HEADER_LEN>()
            .ok_or(SnapshotError::TooShort {
                len: bytes.len(),
                header: HEADER_LEN,
            })?;
    let (magic, rest) = header.split_at(8);
    let (version, rest) = rest.split_at(4);
    let (length, crc) = rest.split_at(8);
    if magic != container.magic {
        let mut found = [0; 8];
        found.copy_from_slice(magic);
        return Err(SnapshotError::BadMagic {
            kind: container.kind,
            found,
        });
    }
    let version = u32::from_le_bytes(version.try_into().expect("4-byte slice"));
    if !(container.oldest..=container.version).contains(&version) {
        return Err(SnapshotError::UnsupportedVersion {
            kind: container.kind,
            found: version,
            oldest: container.oldest,
            newest: container.version,
        });
    }
    let declared = u64::from_le_bytes(length.try_into().expect("8-byte slice"));
    if declared != payload.len() as u64 {
        return Err(SnapshotError::PayloadLength {
            declared,
            actual: payload.len() as u64,
        });
    }
    let stored = u32::from_le_bytes(crc.try_into().expect("4-byte slice"));
    let computed = crc32fast::hash(payload);
    if stored != computed {
        return Err(SnapshotError::Checksum { stored, computed });
    }
    Ok((version, payload))
}
