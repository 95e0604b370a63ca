//! `isopack prepare`: the example procedure files are the built-in states,
//! a file and a state give the same packing, the cache is reused, a
//! corrupt cache entry is rebuilt with a warning, and bad input is named.

use std::fs;

use crate::common::{arg, fails_with, isopack, ok, prepare_a, procedures_dir, scratch};

/// Each example file prints back as exactly the procedure of its state:
/// same TOML, hence the same serde value and the same cache keys.
#[test]
fn example_files_are_the_built_in_states() {
    for state in ["A", "D"] {
        let file = procedures_dir().join(format!("{state}.toml"));
        assert!(
            file.exists(),
            "{} missing: write it with `isopack prepare --state {state} --print-procedure`",
            file.display()
        );
        let from_file = ok(&["prepare", arg(&file), "--print-procedure"]).stdout;
        let built_in = ok(&["prepare", "--state", state, "--print-procedure"]).stdout;
        let body = |t: &str| {
            t.lines()
                .filter(|l| !l.starts_with('#'))
                .collect::<Vec<_>>()
                .join("\n")
        };
        assert_eq!(body(&from_file), body(&built_in), "state {state}");
        let parsed: toml::Value = toml::from_str(&fs::read_to_string(&file).unwrap()).unwrap();
        assert_eq!(parsed["name"].as_str(), Some(state));
        assert_eq!(parsed["steps"][0]["Gas"]["n"].as_integer(), Some(4000));
    }
}

/// The file at `--n 32` and `--state A --n 32`, in separate folders (no
/// shared cache): the same packing, bit for bit.
#[test]
fn a_file_and_its_state_make_the_same_packing() {
    let (by_file, by_state) = (scratch("prepare_by_file"), scratch("prepare_by_state"));
    let file = procedures_dir().join("A.toml");
    ok(&[
        "prepare",
        arg(&file),
        "--n",
        "32",
        "--seed",
        "5",
        "--out",
        arg(&by_file),
    ]);
    prepare_a(5, &by_state, &[]);
    let a = ok(&["info", "--json", arg(&by_file.join("A-5.isnap"))]);
    let b = ok(&["info", "--json", arg(&by_state.join("A-5.isnap"))]);
    let (a, b) = (crate::common::json(&a), crate::common::json(&b));
    for key in ["n", "contacts", "box", "phi", "material"] {
        assert_eq!(a[key], b[key], "{key}");
    }
    let bytes = |d: &std::path::Path| {
        let mut files: Vec<_> = fs::read_dir(d.join("cache"))
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        files.sort();
        files
            .iter()
            .map(|f| (f.file_name().unwrap().to_owned(), fs::read(f).unwrap()))
            .collect::<Vec<_>>()
    };
    assert_eq!(
        bytes(&by_file),
        bytes(&by_state),
        "same cache files, same bytes"
    );
}

#[test]
fn the_cache_is_reused_fresh_ignores_it_and_a_corrupt_entry_is_rebuilt() {
    let dir = scratch("prepare_cache");
    let first = prepare_a(9, &dir, &[]);
    assert!(
        first.stderr.contains("compress: running"),
        "{}",
        first.stderr
    );
    let info = || crate::common::json(&ok(&["info", "--json", arg(&dir.join("A-9.isnap"))]));
    let before = info();
    let again = prepare_a(9, &dir, &[]);
    assert!(
        again.stderr.contains("compress: read from the cache"),
        "{}",
        again.stderr
    );
    let fresh = prepare_a(9, &dir, &["--fresh"]);
    assert!(
        fresh.stderr.contains("compress: running"),
        "{}",
        fresh.stderr
    );
    // Corrupt the compress step's cache file: a warning naming it, then
    // the same packing rebuilt.
    let cached = fs::read_dir(dir.join("cache"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| {
            p.file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with("compress-")
        })
        .unwrap();
    let mut bytes = fs::read(&cached).unwrap();
    let last = bytes.len() - 1;
    bytes[last] ^= 0xff;
    fs::write(&cached, bytes).unwrap();
    let rebuilt = prepare_a(9, &dir, &[]);
    assert!(
        rebuilt.stderr.contains("warning: snapshot `"),
        "{}",
        rebuilt.stderr
    );
    assert!(
        rebuilt.stderr.contains("checksum mismatch"),
        "{}",
        rebuilt.stderr
    );
    assert!(
        rebuilt.stderr.contains("compress: running"),
        "{}",
        rebuilt.stderr
    );
    // The same packing (the provenance's creation time differs).
    let after = info();
    for key in ["n", "contacts", "box", "phi"] {
        assert_eq!(before[key], after[key], "{key}");
    }
}

#[test]
fn bad_input_is_named() {
    let dir = scratch("prepare_bad");
    let out = arg(&dir);
    fails_with(
        &["prepare", "--state", "Q", "--out", out],
        "unknown state `Q`",
    );
    fails_with(
        &["prepare", "--state", "A", "--n", "33", "--out", out],
        "invalid parameter `n` = 33",
    );
    fails_with(
        &["prepare", "--state", "A", "--max-time", "-1", "--out", out],
        "invalid parameter `max_time` = -1",
    );
    fails_with(
        &["prepare", arg(&dir.join("absent.toml")), "--out", out],
        "cannot read procedure file",
    );
    let negative = dir.join("negative.toml");
    let text = fs::read_to_string(procedures_dir().join("A.toml")).unwrap();
    fs::write(
        &negative,
        text.replacen("kappa = 38967.6693776991", "kappa = -1.0", 1),
    )
    .unwrap();
    fails_with(
        &["prepare", arg(&negative), "--out", out],
        "step 1 `gas`: invalid parameter `kappa` = -1",
    );
    let broken = dir.join("broken.toml");
    fs::write(&broken, "name = \"A\"\n[[steps]]\n[steps.Melt]\nn = 32\n").unwrap();
    fails_with(&["prepare", arg(&broken), "--out", out], "broken.toml`");
    // clap's own usage errors: exit code 2, no panic.
    assert_eq!(isopack(&["prepare", "--out", out]).code, 2);
}
