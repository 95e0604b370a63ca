//! A full or read-only file system under the output folder: a small tmpfs
//! (`mount -t tmpfs`, root only: skipped with a message when mounting is not
//! permitted). The run must fail with an error naming a path inside the
//! folder, leave no temporary file and no cache file that does not read
//! back, and, once there is space (or write access) again, finish with the
//! reference's bytes.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::common::{
    all_files, assert_cache_whole, assert_same_as_reference,
    assert_same_as_reference_but_missing_limits, output, reference, reproduce, scratch, succeed,
    visible_files,
};

/// A tmpfs mounted on a scratch folder, unmounted on drop.
struct Tmpfs {
    dir: PathBuf,
}

impl Tmpfs {
    /// Mounts a tmpfs of `size` (mount's syntax: `64k`, `16m`), or `None`
    /// with a message when this process may not mount.
    fn mount(name: &str, size: &str) -> Option<Tmpfs> {
        let dir = scratch(name);
        let ok = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"])
            .arg(&dir)
            .output()
            .is_ok_and(|o| o.status.success());
        if !ok {
            eprintln!("SKIPPED {name}: cannot mount a tmpfs (needs root): no disk-full test");
            return None;
        }
        Some(Tmpfs { dir })
    }

    /// Remounts with `options` (`size=16m`, `ro`, `rw`).
    fn remount(&self, options: &str) {
        let status = Command::new("mount")
            .args(["-o", &format!("remount,{options}")])
            .arg(&self.dir)
            .status()
            .expect("mount runs");
        assert!(status.success(), "remount {options}");
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.dir).status();
    }
}

/// Runs the reproduction into `out`, expecting a failure that names a path
/// under `root` and `problem`; returns false if the run succeeded instead.
fn fails_naming_path(out: &Path, root: &Path, problem: &str) -> bool {
    let run = output(&mut reproduce(out));
    if run.status.success() {
        return false;
    }
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.contains(&*root.to_string_lossy()),
        "no path in: {stderr}"
    );
    assert!(stderr.contains(problem), "no `{problem}` in: {stderr}");
    let error = stderr.find("Error:").map_or(&*stderr, |k| &stderr[k..]);
    eprintln!("{}", error.replace('\n', " "));
    true
}

/// No temporary file left anywhere under `dir`.
fn assert_no_temporaries(dir: &Path, what: &str) {
    let visible = visible_files(dir);
    let hidden: Vec<_> = all_files(dir)
        .into_iter()
        .filter(|p| !visible.contains(p))
        .collect();
    assert!(hidden.is_empty(), "{what}: temporaries left: {hidden:?}");
}

#[test]
fn a_full_disk_is_a_clear_error_and_the_run_resumes_with_space() {
    reference();
    let mut full = 0;
    for size in ["32k", "64k", "128k", "256k", "384k"] {
        let Some(fs) = Tmpfs::mount(&format!("full-{size}"), size) else {
            return;
        };
        let out = fs.dir.join("out");
        let what = format!("tmpfs of {size}");
        if fails_naming_path(&out, &fs.dir, "No space left on device") {
            full += 1;
        }
        assert_no_temporaries(&fs.dir, &what);
        assert_cache_whole(&out, &what);
        fs.remount("size=16m");
        succeed(&mut reproduce(&out));
        assert_same_as_reference_but_missing_limits(&out, &what);
    }
    eprintln!("disk full: {full} of 5 tmpfs sizes ran out of space, all resumed identical");
    assert!(full >= 3, "the tmpfs sizes no longer fill up: shrink them");
}

#[test]
fn a_read_only_folder_is_a_clear_error_and_the_run_resumes_when_writable() {
    reference();
    let Some(fs) = Tmpfs::mount("read-only", "16m") else {
        return;
    };
    let out = fs.dir.join("out");
    // Nothing written yet: the output folder cannot be created.
    fs.remount("ro");
    assert!(fails_naming_path(&out, &fs.dir, "Read-only file system"));
    // The cache is complete, the outputs are gone: the dumps cannot be
    // written.
    fs.remount("rw");
    succeed(&mut reproduce(&out));
    for path in visible_files(&out) {
        if !path.starts_with(out.join("cache")) {
            std::fs::remove_file(path).expect("removable");
        }
    }
    fs.remount("ro");
    assert!(fails_naming_path(&out, &fs.dir, "Read-only file system"));
    fs.remount("rw");
    assert_no_temporaries(&fs.dir, "read-only");
    succeed(&mut reproduce(&out));
    assert_same_as_reference(&out, "read-only, then writable");
}
