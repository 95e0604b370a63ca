//! Bit-compatibility with engine revision 7: an MD run of the benchmark
//! workload must give exactly the packing it gave before the SIMD tokens
//! and the contact-loop refactoring (the hash below was computed on main at
//! d191ebf, engine revision 7). A change of one bit anywhere in the
//! positions, velocities, spins or contacts changes the hash. Every
//! instruction level this CPU has gives these bits: forced through
//! `Md::set_simd`, and end to end through `ISOPACK_SIMD` in a child process.

use std::process::Command;

use isopack_core::Packing;
use isopack_md::{dense_frictional_workload, Md, MdError, MdParams};
use isopack_simd::{Level, Simd, ENV_VAR};

/// The pinned fingerprint of [`revision_7_run`].
const REVISION_7: u64 = 0x433e_72a0_6766_b32f;

/// FNV-1a over 64-bit words.
fn fnv(words: impl IntoIterator<Item = u64>) -> u64 {
    let mut hash = 0xcbf2_9ce4_8422_2325_u64;
    for w in words {
        for byte in w.to_le_bytes() {
            hash = (hash ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3);
        }
    }
    hash
}

/// Every bit of a packing's cell, beads and contacts, hashed.
pub fn fingerprint(p: &Packing) -> u64 {
    let b = &p.beads;
    let vectors = (b.s.iter().chain(&b.vel).chain(&b.omega).chain(&b.force))
        .chain(&b.torque)
        .flat_map(|v| v.to_array());
    let contacts = p.contacts.iter().flat_map(|c| {
        let ij = [f64::from(c.i), f64::from(c.j), c.normal_force];
        ij.into_iter()
            .chain(c.branch.to_array())
            .chain(c.tangential.to_array())
    });
    let cell = p.cell.lengths().to_array();
    fnv(cell
        .into_iter()
        .chain(vectors)
        .chain(contacts)
        .map(f64::to_bits))
}

/// The workload (frictionless compression), then 300 frictional steps at
/// the level `simd` (the level from the environment if `None`).
pub fn revision_7_run(simd: Option<Simd>) -> Packing {
    let packing = dense_frictional_workload(300, 5).expect("workload");
    let material = packing.material;
    let mut md = Md::new(packing, MdParams::new(material)).expect("engine");
    if let Some(simd) = simd {
        md.set_simd(simd);
    }
    for _ in 0..300 {
        md.step().expect("step");
    }
    md.packing()
}

/// Every level this CPU has; each one it lacks is named as skipped.
fn levels() -> Vec<Simd> {
    Level::missing().for_each(|l| eprintln!("skipped: level {l}, which this CPU lacks"));
    Simd::each_available()
}

#[test]
fn an_md_run_gives_the_bits_of_engine_revision_7_at_every_level() {
    for simd in levels() {
        assert_eq!(
            fingerprint(&revision_7_run(Some(simd))),
            REVISION_7,
            "{simd}"
        );
    }
}

/// Run by [`every_forced_level_gives_the_bits_of_engine_revision_7`] in a
/// child process with `ISOPACK_SIMD` set: the whole run, compression
/// included, at the level the environment forces.
#[test]
#[ignore = "run in a child process by the test below"]
fn child_run_at_the_level_of_the_environment() {
    let packing = revision_7_run(None);
    let level = Simd::from_env().expect("the level the engines ran at");
    println!("level {level} fingerprint {:#x}", fingerprint(&packing));
}

fn glass() -> isopack_core::Material {
    crate::common::glass(isopack_core::Friction::Coulomb(0.3), 0.98)
}

/// The test binary run on its own child test with `ISOPACK_SIMD=value`;
/// returns its standard output and whether it succeeded.
fn child(value: &str, test: &str) -> (String, bool) {
    let out = Command::new(std::env::current_exe().expect("test binary"))
        .args([
            "--exact",
            test,
            "--ignored",
            "--nocapture",
            "--test-threads=1",
        ])
        .env(ENV_VAR, value)
        .output()
        .expect("child test runs");
    (
        String::from_utf8_lossy(&out.stdout).into_owned(),
        out.status.success(),
    )
}

#[test]
fn every_forced_level_gives_the_bits_of_engine_revision_7() {
    for level in levels().into_iter().map(Simd::level) {
        let (out, ok) = child(
            level.name(),
            "bits::child_run_at_the_level_of_the_environment",
        );
        assert!(ok, "{level}: {out}");
        let expected = format!("level {level} fingerprint {REVISION_7:#x}");
        assert!(out.contains(&expected), "{level}: {out}");
    }
}

/// Run by [`a_bad_forced_level_is_an_engine_error`] with a level name
/// that is none.
#[test]
#[ignore = "run in a child process by the test below"]
fn child_engine_with_a_bad_level() {
    let (cell, s) = isopack_core::fcc(2, 1.0, 0.5).expect("fcc");
    let packing = Packing {
        cell,
        diameter: 1.0,
        beads: isopack_core::Beads::at_rest(s),
        contacts: Vec::new(),
        material: glass(),
    };
    match Md::new(packing, MdParams::new(glass())) {
        Err(MdError::Simd(e)) => println!("refused: {e}"),
        other => println!("accepted: {:?}", other.map(|md| md.simd())),
    }
}

#[test]
fn a_bad_forced_level_is_an_engine_error() {
    let (out, ok) = child("avx9000", "bits::child_engine_with_a_bad_level");
    assert!(ok, "{out}");
    assert!(
        out.contains("refused: ISOPACK_SIMD=\"avx9000\" names no instruction level"),
        "{out}"
    );
}
