//! Two processes building the same states into the same folder at once:
//! both finish, with the reference's bytes, and every cache file reads
//! back (each writer renames its own complete temporary file into place).

use crate::common::{assert_cache_whole, assert_same_as_reference, reference, reproduce, scratch};

#[test]
fn two_runs_into_one_folder_both_finish_with_the_reference_bits() {
    reference();
    for trial in 0..3 {
        let dir = scratch(&format!("shared-{trial}"));
        let children: Vec<_> = (0..2)
            .map(|_| {
                reproduce(&dir)
                    .stdout(std::process::Stdio::null())
                    .stderr(std::process::Stdio::piped())
                    .spawn()
                    .expect("xtask starts")
            })
            .collect();
        for child in children {
            let out = child.wait_with_output().expect("waited");
            assert!(
                out.status.success(),
                "trial {trial}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        let what = format!("shared folder, trial {trial}");
        assert_cache_whole(&dir, &what);
        assert_same_as_reference(&dir, &what);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
