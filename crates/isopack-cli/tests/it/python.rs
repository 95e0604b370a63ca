//! Our GSD file read by Python's `gsd` package in the virtual environment
//! of `.ci/python-roundtrip.sh` (that script is the full check; `.ci/run`
//! runs it first). Without the environment the test fails in CI (`CI` set)
//! and is skipped with a message elsewhere.

use std::path::Path;
use std::process::Command;

use crate::common::{arg, export, json, ok, scratch, small_a};

#[test]
fn python_gsd_reads_our_file() {
    let python =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/python-roundtrip/venv/bin/python");
    if !python.exists() {
        let missing = format!(
            "no Python environment at {} (.ci/python-roundtrip.sh makes it)",
            python.display()
        );
        assert!(std::env::var_os("CI").is_none(), "in CI: {missing}");
        eprintln!("skipped: {missing}");
        return;
    }
    let dir = scratch("python_gsd");
    let gsd = dir.join("a.gsd");
    export(small_a(), "gsd", &gsd);
    let ours = json(&ok(&["info", "--json", arg(small_a())]));
    let script = "import sys, gsd.hoomd\nf = gsd.hoomd.open(sys.argv[1], 'r')[0]\nprint(f.particles.N, f.bonds.N, *f.configuration.box[:3])";
    let out = Command::new(&python)
        .args(["-c", script, arg(&gsd)])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let fields: Vec<f64> = text
        .split_whitespace()
        .map(|t| t.parse().unwrap())
        .collect();
    assert_eq!(fields[0], ours["n"].as_f64().unwrap());
    assert_eq!(fields[1], ours["contacts"].as_f64().unwrap());
    for a in 0..3 {
        let l = ours["box"][a].as_f64().unwrap();
        assert!((fields[2 + a] - l).abs() < 1e-6 * l, "box {a}");
    }
}
