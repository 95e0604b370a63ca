//! Atomic writes: all or nothing, no temporary files left behind.

use isopack_io::{write_snapshot, write_text, IoError};

use crate::common::{sample_snapshot, scratch};

fn entries(dir: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn write_text_replaces_the_file() {
    let dir = scratch("write_text");
    let path = dir.join("table.json");
    write_text(&path, "first").expect("writable");
    write_text(&path, "{\"second\": 2}\n").expect("writable");
    assert_eq!(
        std::fs::read_to_string(&path).expect("readable"),
        "{\"second\": 2}\n"
    );
    assert_eq!(entries(&dir), ["table.json"]);
}

#[test]
fn missing_folder_is_a_file_error_naming_the_path() {
    let dir = scratch("missing_folder");
    let path = dir.join("no").join("such").join("t.txt");
    match write_text(&path, "x") {
        Err(e @ IoError::File { .. }) => assert!(e.to_string().contains("t.txt"), "{e}"),
        other => panic!("expected a file error, got {other:?}"),
    }
    assert_eq!(entries(&dir), Vec::<String>::new());
}

/// An invalid packing is refused at write time and the previous file stays.
#[test]
fn invalid_snapshot_leaves_old_file_intact() {
    let dir = scratch("invalid_write");
    let path = dir.join("s.isnap");
    write_snapshot(&path, &sample_snapshot()).expect("writable");
    let before = std::fs::read(&path).expect("readable");
    let mut bad = sample_snapshot();
    bad.packing.beads.force[0].x = f64::NAN;
    let err = write_snapshot(&path, &bad).expect_err("NaN refused");
    assert!(
        err.to_string().contains("bead 0: `force` is not finite"),
        "{err}"
    );
    assert_eq!(std::fs::read(&path).expect("readable"), before);
    assert_eq!(entries(&dir), ["s.isnap"]);
}

/// Concurrent writers of one path never interleave: the result is one of
/// the complete texts.
#[test]
fn concurrent_writers_leave_one_complete_file() {
    let dir = scratch("concurrent");
    let path = dir.join("c.txt");
    let texts: Vec<String> = (0..4).map(|k| format!("{k}").repeat(100_000)).collect();
    std::thread::scope(|scope| {
        for text in &texts {
            let path = &path;
            scope.spawn(move || write_text(path, text).expect("writable"));
        }
    });
    let result = std::fs::read_to_string(&path).expect("readable");
    assert!(texts.contains(&result));
    assert_eq!(entries(&dir), ["c.txt"]);
}
