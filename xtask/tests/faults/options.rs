//! Every numeric option at its edges (0, negative, NaN, ∞, huge, overflow)
//! ends within seconds in an error that names the option: no clamp, no
//! hang, no allocation the machine cannot make, no panic.

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::common::scratch;

/// (option, value, piece of the error message).
const CASES: [(&str, &str, &str); 37] = [
    ("--n", "0", "--n 0"),
    ("--n", "-108", "--n"),
    ("--n", "NaN", "--n"),
    ("--n", "100", "--n 100"),
    ("--n", "4000000000", "--n 4000000000"),
    ("--n", "18446744073709551616", "--n"),
    ("--samples", "0", "--samples 0"),
    ("--samples", "-1", "--samples"),
    ("--samples", "1000000000000", "--samples 1000000000000"),
    ("--threads", "0", "--threads 0"),
    ("--threads", "-2", "--threads"),
    ("--threads", "1000000", "--threads 1000000"),
    ("--seed", "-1", "--seed"),
    ("--seed", "18446744073709551615", "overflows"),
    ("--seed", "NaN", "--seed"),
    ("--max-time", "0", "--max-time 0"),
    ("--max-time", "-1", "--max-time -1"),
    ("--max-time", "NaN", "--max-time NaN"),
    ("--max-time", "inf", "--max-time inf"),
    ("--max-time", "1e309", "--max-time inf"),
    ("--c-dilation", "0.5", "--c-dilation 0.5"),
    ("--c-dilation", "-1", "--c-dilation -1"),
    ("--c-dilation", "NaN", "--c-dilation NaN"),
    ("--c-dilation", "inf", "--c-dilation inf"),
    ("--c-dilation", "1e300", "--c-dilation 1000"),
    ("--c-collisions", "-1", "--c-collisions -1"),
    ("--c-collisions", "NaN", "--c-collisions NaN"),
    ("--c-collisions", "inf", "--c-collisions inf"),
    ("--c-collisions", "1e300", "--c-collisions 1000"),
    ("--states", "", "--states"),
    ("--states", "A,Q", "unknown state `Q`"),
    ("--checkpoint-every", "-1", "--checkpoint-every -1"),
    ("--checkpoint-every", "NaN", "--checkpoint-every NaN"),
    ("--checkpoint-every", "inf", "--checkpoint-every inf"),
    ("--md-threads", "0", "--md-threads 0"),
    ("--md-threads", "-1", "--md-threads"),
    ("--md-threads", "1000000", "--md-threads 1000000"),
];

/// A small valid run with `option` set to `value` (clap refuses repeated
/// options, so the bad value replaces the valid one).
fn arguments(option: &str, value: &str) -> Vec<String> {
    let valid = [
        ("--n", "32"),
        ("--samples", "2"),
        ("--states", "A"),
        ("--max-time", "1"),
        ("--threads", "1"),
        ("--seed", "1"),
        ("--c-dilation", "1.005"),
        ("--c-collisions", "50"),
        ("--checkpoint-every", "300"),
        ("--md-threads", "1"),
    ];
    valid
        .iter()
        .flat_map(|&(o, v)| [o, if o == option { value } else { v }])
        .map(str::to_owned)
        .collect()
}

/// Most time an invalid option may take to be refused.
const DEADLINE: Duration = Duration::from_secs(30);

#[test]
fn bad_option_values_are_refused_naming_the_option() {
    let dir = scratch("options");
    for (option, value, expected) in CASES {
        let mut child = Command::new(env!("CARGO_BIN_EXE_xtask"))
            .arg("reproduce-table-iv")
            .args(arguments(option, value))
            .arg("--out")
            .arg(&dir)
            .env("RUST_BACKTRACE", "0")
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("xtask starts");
        let start = Instant::now();
        while child.try_wait().expect("wait").is_none() {
            if start.elapsed() > DEADLINE {
                child.kill().expect("kill");
                panic!("{option} {value}: still running after {DEADLINE:?}");
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let out = child.wait_with_output().expect("output");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{option} {value:?} accepted");
        assert!(!stderr.contains("panicked"), "{option} {value:?}: {stderr}");
        assert!(
            stderr.contains(expected),
            "{option} {value:?}: `{expected}` not in: {stderr}"
        );
    }
}
