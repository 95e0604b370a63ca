//! End to end at every instruction level: the paper's six procedures at
//! n = 108 (one sample, FCC → gas → MD, B and C on D's and A's packings
//! from the same cache) give bit for bit the packings of engine revision 7
//! as main computed them before the SIMD tokens, the contact-loop
//! refactoring and the packing contract (`REVISION_7`). Each level runs in
//! a child process with `ISOPACK_SIMD` set, so the level reaches every engine the procedures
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

/// FNV-1a of [`packing_bits`] of each state's final packing, in the order
/// of [`ORDER`]. Pinned after the contract merge (no diameter field, so the
/// JSON fingerprints of f614eb3 no longer apply), on packings checked equal
/// to those of f614eb3/92a41ec: the LAMMPS dumps of beads and contacts of
/// all six states at this n and seed, written by both builds, are
/// identical (`cmp`, 2026-12-24).
const REVISION_7: [(&str, u64); 6] = [
    ("A", 0xffa4_20f5_3f40_8f76),
    ("D", 0x71b9_7043_dd94_e29e),
    ("A'", 0x57c9_46ed_34a1_b28f),
    ("B", 0xc574_ea88_bde8_624d),
    ("C", 0x5173_3b8b_49f3_f277),
    ("Z", 0x49bb_ca5c_761d_3338),
];

/// The states in an order that finds B's and C's first steps in the cache.
const ORDER: [State; 6] = [State::A, State::D, State::Ap, State::B, State::C, State::Z];

/// FNV-1a (64 bit): stable across platforms and Rust versions.
fn fnv1a(bytes: &[u8]) -> u64 {
    (bytes.iter()).fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// The bits of everything physical in a packing: the cell, the five bead
/// columns and each contact's pair, branch and forces. Not its JSON, whose
/// layout changes with the file format (the diameter field went) and
/// whose step outcomes read back from the cache are parsed, not computed.
fn packing_bits(p: &isopack::types::Packing) -> Vec<u8> {
    let b = &p.beads;
    let vectors = [p.cell.lengths()]
        .into_iter()
        .chain(
            [&b.s, &b.vel, &b.omega, &b.force, &b.torque]
                .into_iter()
                .flatten()
                .copied(),
        )
        .chain(p.contacts.iter().flat_map(|c| [c.branch, c.tangential]));
    let mut bytes: Vec<u8> = vectors
        .flat_map(|v| v.to_array())
        .flat_map(f64::to_le_bytes)
        .collect();
    for c in &p.contacts {
        bytes.extend(c.i.to_le_bytes());
        bytes.extend(c.j.to_le_bytes());
        bytes.extend(c.normal_force.to_le_bytes());
    }
    bytes
}

/// Runs every state in one fresh cache and returns `state fingerprint`
/// lines: one bit changed anywhere in a packing changes its fingerprint.
fn fingerprints() -> Vec<String> {
    let dir = std::env::temp_dir().join(format!("isopack-simd-levels-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let pipeline = Pipeline::new(&dir);
    let lines = ORDER
        .iter()
        .map(|&state| {
            let procedure = Procedure::for_state(state, N, MAX_TIME).expect("procedure");
            let (packing, _) = pipeline.run(&procedure, SEED, &mut |_| {}).expect("run");
            format!("{state} {:#018x}", fnv1a(&packing_bits(&packing)))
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
