//! `cargo xtask bench … --n N`: small sizes run and print their `n`; sizes
//! a workload cannot take end in an error naming `--n` (and, for the FCC
//! workloads, the nearest sizes that are FCC), never a panic.

use std::process::{Command, Output};

fn bench(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_xtask"))
        .arg("bench")
        .args(args)
        .env("RUST_BACKTRACE", "0")
        .output()
        .expect("xtask starts")
}

/// The JSON lines of a successful run.
fn lines(args: &[&str]) -> Vec<serde_json::Value> {
    let out = bench(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

#[test]
fn neighbors_and_rigidity_run_at_the_size_asked() {
    let nb = lines(&["neighbors", "--n", "500"]);
    // Two Φ × (serial, parallel, spatial order, validity check).
    assert_eq!(nb.len(), 8);
    for line in &nb {
        assert_eq!(line["n"], 500, "{line}");
        assert!(line["peak_rss_mib"].as_f64().unwrap() > 0.0, "{line}");
    }
    // The same pairs whatever the numbering of the beads.
    assert_eq!(nb[0]["pairs"], nb[2]["pairs"]);
    let rig = lines(&["rigidity", "--n", "256"]);
    assert_eq!(rig.len(), 2);
    for line in &rig {
        assert_eq!(line["n"], 256, "{line}");
    }
    // Frictional Nf = 6n + 3; frictionless 3n + 3.
    assert_eq!(rig[0]["nf"], 6 * 256 + 3);
    assert_eq!(rig[1]["nf"], 3 * 256 + 3);
}

#[test]
fn sizes_a_workload_cannot_take_are_refused() {
    for (args, message) in [
        (
            &["ed", "--n", "5000"][..],
            "nearest: 4000 (k = 10) or 5324 (k = 11)",
        ),
        (
            &["rigidity", "--n", "100"],
            "nearest: 32 (k = 2) or 108 (k = 3)",
        ),
        (&["neighbors", "--n", "0"], "--n 0"),
        (&["md", "--n", "1"], "--n 1"),
        (&["neighbors", "--n", "1000000000000"], "--n 1000000000000"),
        (
            &["rigidity", "--n", "18446744073709551615"],
            "--n 18446744073709551615",
        ),
        (
            &["ed", "--dump", "x.dump"],
            "--dump applies to bench rigidity only",
        ),
    ] {
        let out = bench(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?} succeeded");
        assert!(stderr.contains(message), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
}
