//! Atomic file replacement: write a temporary file beside the target, flush
//! it to disk, rename it over the target. A crash leaves either the old file
//! or the new one, never half of one.

use std::fs::{self, File};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use isopack_core::Packing;

use crate::IoError;

/// Writes `text` to `path` atomically (temporary file in the same directory,
/// fsync, rename). For tables and JSON results.
pub fn write_text(path: impl AsRef<Path>, text: &str) -> Result<(), IoError> {
    write_atomic(path.as_ref(), text.as_bytes())
}

/// Checks `packing` (an invalid one is refused with the path), then writes
/// `encode(packing)` to `path` atomically: the exporters' common frame.
pub(crate) fn write_export(
    path: &Path,
    packing: &Packing,
    encode: impl FnOnce(&Packing) -> Vec<u8>,
) -> Result<(), IoError> {
    packing.validate().map_err(|source| IoError::Export {
        path: path.to_path_buf(),
        source,
    })?;
    write_atomic(path, &encode(packing))
}

/// Writes `bytes` to `path` atomically. On failure the temporary file is
/// removed and `path` is left as it was.
pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), IoError> {
    let tmp = temporary_path(path);
    let result = write_synced(&tmp, bytes).and_then(|()| {
        fs::rename(&tmp, path).map_err(|source| IoError::File {
            op: "rename temporary file onto",
            path: path.to_path_buf(),
            source,
        })
    });
    match result {
        Ok(()) => {
            sync_parent(path);
            Ok(())
        }
        Err(e) => {
            // Best effort: the temporary file is garbage whatever happened.
            let _ = fs::remove_file(&tmp);
            Err(e)
        }
    }
}

fn write_synced(tmp: &Path, bytes: &[u8]) -> Result<(), IoError> {
    let fail = |op| {
        move |source| IoError::File {
            op,
            path: tmp.to_path_buf(),
            source,
        }
    };
    let mut file = File::create(tmp).map_err(fail("create"))?;
    file.write_all(bytes).map_err(fail("write"))?;
    file.sync_all().map_err(fail("fsync"))
}

/// `dir/.name.tmp-<pid>-<k>`: same directory, so the rename never crosses
/// file systems; hidden; unique per process and per call, so concurrent
/// writers (threads or processes) never share a temporary file.
fn temporary_path(path: &Path) -> PathBuf {
    static CALLS: AtomicU64 = AtomicU64::new(0);
    let k = CALLS.fetch_add(1, Ordering::Relaxed);
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp-{}-{k}", std::process::id()))
}

/// Makes the rename durable. Some platforms cannot open a directory; the
/// data itself is already synced, so a failure here is not reported.
fn sync_parent(path: &Path) {
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if let Ok(dir) = File::open(parent) {
        let _ = dir.sync_all();
    }
}
