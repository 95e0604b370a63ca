//! End to end at every instruction level: the paper's six procedures at
//! n = 108 (one sample, FCC → gas → MD, B and C on D's and A's packings
//! from the same cache) give bit for bit the packings and step outcomes of
//! engine revision 7 as main computed them before the SIMD tokens and the
//! contact-loop refactoring (`REVISION_7`, computed with this file's child
//! test on main at f614eb3). Each level runs in a child process with
//! `ISOPACK_SIMD` set, so the level reaches every engine the procedures
//! build; a level this CPU lacks is skipped and named on stderr.

use std::process::Command;

use isopack::prep::{Pipeline, Procedure, State};
use isopack::simd::{Level, Simd, ENV_VAR};

/// Beads per sample: the smallest FCC start, n = 4·3³.
const N: usize = 108;
/// The sample's seed.
const SEED: u64 = 3;
/// MD time limit of each compression, in τ.
const MAX_TIME: f64 = 3000.0;

/// FNV-1a of the JSON of each state's final packing and step outcomes,
/// in the order of [`ORDER`], computed on main at f614eb3.
const REVISION_7: [(&str, u64); 6] = [
    ("A", 0xa810_d7c3_f627_da32),
    ("D", 0x359e_04a3_1833_7830),
    ("A'", 0x67c2_bf39_8739_a341),
    ("B", 0x5bd7_9dc1_7cb8_64e1),
    ("C", 0xf860_f6b6_99d6_9ba1),
    ("Z", 0x0285_1ec9_4959_56e5),
];

/// The states in an order that finds B's and C's first steps in the cache.
const ORDER: [State; 6] = [State::A, State::D, State::Ap, State::B, State::C, State::Z];

/// FNV-1a (64 bit): stable across platforms and Rust versions.
fn fnv1a(bytes: &[u8]) -> u64 {
    (bytes.iter()).fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// Runs every state in one fresh cache and returns `state fingerprint`
/// lines. JSON prints each float in its shortest exact form, so one bit
/// changed anywhere changes the fingerprint.
fn fingerprints() -> Vec<String> {
    let dir = std::env::temp_dir().join(format!("isopack-simd-levels-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let pipeline = Pipeline::new(&dir);
    let lines = ORDER
        .iter()
        .map(|&state| {
            let procedure = Procedure::for_state(state, N, MAX_TIME).expect("procedure");
            let (packing, records) = pipeline.run(&procedure, SEED, &mut |_| {}).expect("run");
            let outcomes: Vec<_> = records.iter().map(|r| &r.outcome).collect();
            let json = serde_json::to_vec(&(&packing, &outcomes)).expect("json");
            format!("{state} {:#018x}", fnv1a(&json))
        })
        .collect();
    std::fs::remove_dir_all(&dir).expect("remove the cache");
    lines
}

/// Starts each line the child prints for its parent (libtest's own
/// output may share the line).
const MARK: &str = "simd-levels: ";

/// Run by [`every_level_reproduces_engine_revision_7`] in a child process
/// with `ISOPACK_SIMD` set: prints the level the engines run at and the
/// fingerprints.
#[test]
#[ignore = "run in a child process by the test below"]
fn child_reproduction_at_the_level_of_the_environment() {
    let level = Simd::from_env().expect("the level the engines run at");
    println!("{MARK}level {level}");
    for line in fingerprints() {
        println!("{MARK}{line}");
    }
}

/// The lines a child at `level` must print.
fn expected(level: Level) -> Vec<String> {
    let states = REVISION_7.iter();
    let lines = states.map(|(state, hash)| format!("{state} {hash:#018x}"));
    std::iter::once(format!("level {level}"))
        .chain(lines)
        .collect()
}

/// Every level this CPU has; each one it lacks is named as skipped.
fn levels() -> Vec<Simd> {
    Level::missing().for_each(|l| eprintln!("skipped: level {l}, which this CPU lacks"));
    Simd::each_available()
}

#[test]
fn every_level_reproduces_engine_revision_7() {
    for level in levels().into_iter().map(Simd::level) {
        let out = Command::new(std::env::current_exe().expect("test binary"))
            .args([
                "--exact",
                "child_reproduction_at_the_level_of_the_environment",
            ])
            .args(["--ignored", "--nocapture", "--test-threads=1"])
            .env(ENV_VAR, level.name())
            .output()
            .expect("child test runs");
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{level}: {stdout}");
        let printed: Vec<String> = (stdout.lines())
            .filter_map(|l| Some(l.split_once(MARK)?.1.to_string()))
            .collect();
        assert_eq!(printed, expected(level), "{level}");
        eprintln!("checked: level {level}");
    }
}
