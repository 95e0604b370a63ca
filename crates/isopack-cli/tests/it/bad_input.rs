//! Every bad file of isopack-io's golden folders, given to each subcommand
//! that reads a packing (`info`, `analyse`, `export`): exit code 1, one
//! `error:` line with the reader's message (`NAME.expected`), no panic.
//! The folders are the readers' own fixtures, so a message changed there
//! is checked here too.

use std::fs;
use std::path::{Path, PathBuf};

use crate::common::{arg, fails_with, scratch};

/// isopack-io's `tests/NAME` folder.
fn io_fixtures(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../isopack-io/tests")
        .join(name)
}

/// The cases of a golden folder: (input file, its `.mapping` if any, the
/// expected message).
fn cases(folder: &str, extension: &str) -> Vec<(PathBuf, Option<String>, String)> {
    let dir = io_fixtures(folder);
    let mut out: Vec<_> = fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| {
            let path = e.unwrap().path();
            let stem = path.file_name()?.to_str()?.strip_suffix(".expected")?;
            let input = dir.join(format!("{stem}.{extension}"));
            let mapping = fs::read_to_string(dir.join(format!("{stem}.mapping"))).ok();
            let expected = fs::read_to_string(&path).unwrap().trim().to_string();
            Some((input, mapping.map(|m| m.trim().to_string()), expected))
        })
        .collect();
    out.sort();
    out
}

/// `isopack SUBCOMMAND FILE EXTRA...` for each subcommand that reads one.
fn each_reader(file: &Path, extra: &[&str], needle: &str) {
    let out = scratch("bad_input_export").join("out.gsd");
    let commands: [&[&str]; 3] = [
        &["info"],
        &["analyse"],
        &["export", "--format", "gsd", "--out", arg(&out)],
    ];
    for command in commands {
        let args = [command, &[arg(file)], extra].concat();
        fails_with(&args, needle);
    }
    assert!(!out.exists(), "{}: an output was written", file.display());
}

#[test]
fn every_bad_dump_gets_its_message_from_every_subcommand() {
    let cases = cases("bad_dumps", "dump");
    assert!(cases.len() >= 12, "only {} bad dumps", cases.len());
    for (dump, mapping, expected) in cases {
        let mut extra = vec!["--kappa", "39000"];
        if let Some(m) = &mapping {
            extra.extend(["--contact-columns", m]);
        }
        each_reader(&dump, &extra, &expected);
    }
}

#[test]
fn every_bad_snapshot_gets_its_message_from_every_subcommand() {
    let cases = cases("bad", "isnap");
    assert!(cases.len() >= 12, "only {} bad snapshots", cases.len());
    for (snapshot, _, expected) in cases {
        each_reader(&snapshot, &[], &expected);
    }
}
