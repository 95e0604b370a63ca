//! Atomic file replacement: write a temporary file beside the target, flush
//! it to disk, rename it over the target. A crash leaves either the old file
//! or the new one, never half of one.

use std::collections::hash_map::RandomState;
use std::fs::{self, File};
use std::hash::{BuildHasher, Hasher};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::OnceLock;

use isopack_core::Packing;

use crate::IoError;

/// The bytes of the file at `path`; an error names it.
pub(crate) fn read_file(path: &Path) -> Result<Vec<u8>, IoError> {
    fs::read(path).map_err(|source| IoError::File {
        op: "read",
        path: path.to_path_buf(),
        source,
    })
}

/// Writes `text` to `path` atomically (temporary file in the same directory,
/// fsync, rename). For tables and JSON results.
pub fn write_text(path: impl AsRef<Path>, text: &str) -> Result<(), IoError> {
    write_atomic(path.as_ref(), text.as_bytes())
}

/// Writes `bytes` to `path` atomically, as [`write_text`]. For images
/// (the figures' PNG files).
pub fn write_bytes(path: impl AsRef<Path>, bytes: &[u8]) -> Result<(), IoError> {
    write_atomic(path.as_ref(), bytes)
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

/// Writes `bytes` to `path` atomically. On failure (a full disk, a
/// read-only folder) the temporary file is removed, `path` is left as it
/// was, and the error names `path`.
pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), IoError> {
    let tmp = temporary_path(path);
    let fail = |op| {
        move |source| IoError::File {
            op,
            path: path.to_path_buf(),
            source,
        }
    };
    let result = write_synced(&tmp, bytes, fail)
        .and_then(|()| fs::rename(&tmp, path).map_err(fail("rename the temporary file onto")));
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

fn write_synced<F, E>(tmp: &Path, bytes: &[u8], fail: F) -> Result<(), IoError>
where
    F: Fn(&'static str) -> E,
    E: FnOnce(std::io::Error) -> IoError,
{
    let mut file = File::create(tmp).map_err(fail("create a temporary file for"))?;
    file.write_all(bytes)
        .map_err(fail("write the temporary file of"))?;
    file.sync_all().map_err(fail("fsync the temporary file of"))
}

/// `dir/.name.tmp-<host>-<pid>-<random>-<k>`: same directory, so the rename
/// never crosses file systems; hidden; unique per host, process and call (the
/// random part guards against equal pids on hosts with equal names sharing a
/// network folder), so concurrent writers never share a temporary file.
fn temporary_path(path: &Path) -> PathBuf {
    static CALLS: AtomicU64 = AtomicU64::new(0);
    static TAG: OnceLock<String> = OnceLock::new();
    let tag = TAG.get_or_init(|| {
        // std's hasher keys are random per process: 64 random bits without a
        // dependency.
        let random = RandomState::new().build_hasher().finish();
        format!("{}-{}-{random:016x}", host_name(), std::process::id())
    });
    let k = CALLS.fetch_add(1, Ordering::Relaxed);
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp-{tag}-{k}"))
}

/// The host name (Linux: the kernel's; elsewhere `HOSTNAME`), reduced to
/// file-name-safe characters; `host` when unknown.
fn host_name() -> String {
    let raw = fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .or_else(|| std::env::var("HOSTNAME").ok())
        .unwrap_or_default();
    let safe: String = raw
        .trim()
        .chars()
        .filter(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'))
        .take(64)
        .collect();
    if safe.is_empty() {
        "host".to_owned()
    } else {
        safe
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temporary_names_are_hidden_beside_the_target_and_unique_per_host_pid_and_call() {
        let target = Path::new("/shared/cache/compress-00ff.snap");
        let (a, b) = (temporary_path(target), temporary_path(target));
        assert_ne!(a, b, "two calls share a temporary file");
        for tmp in [&a, &b] {
            assert_eq!(tmp.parent(), target.parent(), "{}", tmp.display());
            let name = tmp.file_name().unwrap().to_string_lossy().into_owned();
            let tail = name
                .strip_prefix(".compress-00ff.snap.tmp-")
                .unwrap_or_else(|| panic!("{name}: not hidden beside the target"));
            // <host>-<pid>-<16 hex random digits>-<call>, the host itself
            // possibly holding dashes.
            let parts: Vec<&str> = tail.rsplitn(4, '-').collect();
            let [call, random, pid, host] = parts[..] else {
                panic!("{name}: not host-pid-random-call");
            };
            assert!(call.parse::<u64>().is_ok(), "{name}");
            assert_eq!(random.len(), 16, "{name}");
            assert!(random.chars().all(|c| c.is_ascii_hexdigit()), "{name}");
            assert_eq!(pid, std::process::id().to_string(), "{name}");
            let kernel = fs::read_to_string("/proc/sys/kernel/hostname").unwrap_or_default();
            if !kernel.trim().is_empty() {
                assert_eq!(host, kernel.trim(), "{name}");
            }
        }
    }
}
