//! Mutated snapshot files read through the public API: bit flips,
//! truncations, extensions, headers swapped between files, and damaged
//! payloads under a recomputed (valid) length and checksum, so the postcard
//! decoder and the packing checks see the damage. Every read must return, not
//! panic; a file whose checksum no longer matches must be refused; any error
//! must be the typed `IoError::Snapshot` naming the file.
//!
//! Cases: `PROPTEST_CASES` (default 2000, a few seconds). The long run of
//! docs/RELIABILITY.md: `PROPTEST_CASES=10000 cargo test --release -p
//! isopack-io --test it fuzz -- --nocapture`.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

use isopack_io::{encode_snapshot, read_snapshot, IoError, HEADER_LEN};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};

use isopack_core::{fcc, Beads};

use crate::common::{sample_snapshot, scratch};

/// One way of damaging a file.
#[derive(Debug, Clone)]
enum Mutation {
    /// XOR these (position, mask) pairs anywhere in the file.
    FlipBits(Vec<(prop::sample::Index, u8)>),
    /// Keep only the first `k` bytes.
    Truncate(prop::sample::Index),
    /// Append bytes.
    Extend(Vec<u8>),
    /// Put the other base file's header in front of this payload.
    SwapHeader,
    /// Edit the payload, then rewrite length and CRC so the header is valid.
    Payload(PayloadEdit),
}

/// Damage inside the payload, hidden from the checksum.
#[derive(Debug, Clone)]
enum PayloadEdit {
    /// XOR bytes.
    Flip(Vec<(prop::sample::Index, u8)>),
    /// Write an absurd varint (up to u64::MAX, or an over-long one) at a
    /// position: a length prefix claiming billions of elements, or a bead
    /// index far beyond n.
    HugeVarint(prop::sample::Index, Vec<u8>),
    /// Delete a range.
    Delete(prop::sample::Index, usize),
    /// Insert bytes.
    Insert(prop::sample::Index, Vec<u8>),
    /// Cut the payload short.
    Truncate(prop::sample::Index),
    /// Overwrite 8 bytes with a special f64 (NaN, ±∞, huge, subnormal).
    Float(prop::sample::Index, f64),
}

fn flips() -> impl Strategy<Value = Vec<(prop::sample::Index, u8)>> {
    prop::collection::vec((any::<prop::sample::Index>(), 1u8..=255), 1..8)
}

fn varint() -> impl Strategy<Value = Vec<u8>> {
    prop_oneof![
        Just(vec![
            0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0x01
        ]),
        Just(vec![0xff, 0xff, 0xff, 0xff, 0x0f]),
        Just(vec![
            0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80
        ]),
        prop::collection::vec(0x80u8..=0xff, 1..10).prop_map(|mut v| {
            v.push(0x7f);
            v
        }),
    ]
}

fn special_float() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(f64::MAX),
        Just(-0.0),
        Just(5e-324),
        any::<f64>(),
    ]
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let payload = prop_oneof![
        flips().prop_map(PayloadEdit::Flip),
        (any::<prop::sample::Index>(), varint()).prop_map(|(at, v)| PayloadEdit::HugeVarint(at, v)),
        (any::<prop::sample::Index>(), 1usize..64).prop_map(|(at, k)| PayloadEdit::Delete(at, k)),
        (
            any::<prop::sample::Index>(),
            prop::collection::vec(any::<u8>(), 1..32)
        )
            .prop_map(|(at, v)| PayloadEdit::Insert(at, v)),
        any::<prop::sample::Index>().prop_map(PayloadEdit::Truncate),
        (any::<prop::sample::Index>(), special_float())
            .prop_map(|(at, x)| PayloadEdit::Float(at, x)),
    ];
    prop_oneof![
        1 => flips().prop_map(Mutation::FlipBits),
        1 => any::<prop::sample::Index>().prop_map(Mutation::Truncate),
        1 => prop::collection::vec(any::<u8>(), 1..64).prop_map(Mutation::Extend),
        1 => Just(Mutation::SwapHeader),
        4 => payload.prop_map(Mutation::Payload),
    ]
}

/// The damaged bytes, and whether the header still protects the payload
/// (false: the checksum was recomputed over the damage).
fn apply(mutation: &Mutation, file: &[u8], other: &[u8]) -> (Vec<u8>, bool) {
    let mut bytes = file.to_vec();
    match mutation {
        Mutation::FlipBits(flips) => xor(&mut bytes, flips),
        Mutation::Truncate(at) => bytes.truncate(at.index(file.len())),
        Mutation::Extend(extra) => bytes.extend_from_slice(extra),
        Mutation::SwapHeader => bytes[..HEADER_LEN].copy_from_slice(&other[..HEADER_LEN]),
        Mutation::Payload(edit) => {
            let mut payload = file[HEADER_LEN..].to_vec();
            edit_payload(&mut payload, edit);
            return (frame(&payload), false);
        }
    }
    (bytes, true)
}

fn xor(bytes: &mut [u8], flips: &[(prop::sample::Index, u8)]) {
    for (at, mask) in flips {
        let k = at.index(bytes.len());
        bytes[k] ^= mask;
    }
}

fn edit_payload(payload: &mut Vec<u8>, edit: &PayloadEdit) {
    let len = payload.len();
    match edit {
        PayloadEdit::Flip(flips) => xor(payload, flips),
        PayloadEdit::HugeVarint(at, v) => {
            let k = at.index(len);
            let end = (k + v.len()).min(len);
            payload.splice(k..end, v.iter().copied());
        }
        PayloadEdit::Delete(at, count) => {
            let k = at.index(len);
            payload.drain(k..(k + count).min(len));
        }
        PayloadEdit::Insert(at, v) => {
            let k = at.index(len + 1);
            payload.splice(k..k, v.iter().copied());
        }
        PayloadEdit::Truncate(at) => payload.truncate(at.index(len)),
        PayloadEdit::Float(at, x) => {
            let k = at.index(len.saturating_sub(8).max(1));
            let end = (k + 8).min(len);
            payload.splice(k..end, x.to_le_bytes()[..end - k].iter().copied());
        }
    }
}

/// The documented header over `payload` (version 1, valid length and CRC).
fn frame(payload: &[u8]) -> Vec<u8> {
    crate::common::frame(1, payload)
}

/// Outcomes of the reads, for the summary line.
#[derive(Default)]
struct Tally {
    refused: AtomicU64,
    accepted: AtomicU64,
    panics: AtomicU64,
}

/// Reads `path`, catching a panic; `Err` describes a broken promise.
fn check_read(path: &Path, protected: bool, tally: &Tally) -> Result<(), String> {
    let result = catch_unwind(AssertUnwindSafe(|| read_snapshot(path)));
    let read = match result {
        Ok(read) => read,
        Err(_) => {
            tally.panics.fetch_add(1, Ordering::Relaxed);
            return Err("read_snapshot panicked".into());
        }
    };
    match read {
        Err(IoError::Snapshot {
            path: named,
            source,
        }) => {
            tally.refused.fetch_add(1, Ordering::Relaxed);
            if named != path || source.to_string().is_empty() {
                return Err(format!("error does not name the file: {source}"));
            }
            Ok(())
        }
        Err(other) => Err(format!("untyped error: {other}")),
        // An edit under a fresh checksum may give another valid snapshot
        // (a changed but finite value); it must then survive a round trip.
        Ok(snapshot) if !protected => {
            tally.accepted.fetch_add(1, Ordering::Relaxed);
            encode_snapshot(&snapshot)
                .map(|_| ())
                .map_err(|e| format!("accepted a snapshot it cannot write: {e}"))
        }
        Ok(_) => Err("damage under the original checksum went unnoticed".into()),
    }
}

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(2000)
}

#[test]
fn mutated_snapshots_never_panic_and_fail_with_typed_errors() {
    let dir = scratch(&format!("fuzz-{}", std::process::id()));
    let sample = encode_snapshot(&sample_snapshot()).expect("valid");
    let mut lattice = sample_snapshot();
    let (cell, s) = fcc(2, 1.0, 0.45).expect("valid lattice");
    lattice.packing.cell = cell;
    lattice.packing.beads = Beads::at_rest(s);
    lattice.packing.contacts.clear();
    let bases = [sample, encode_snapshot(&lattice).expect("valid")];
    let tally = Tally::default();
    let path = dir.join("mutated.isnap");
    let mut runner = TestRunner::new(Config {
        cases: cases(),
        failure_persistence: None,
        ..Config::default()
    });
    let strategy = (0..bases.len(), mutation());
    let result = runner.run(&strategy, |(base, mutation)| {
        let other = &bases[(base + 1) % bases.len()];
        let (bytes, protected) = apply(&mutation, &bases[base], other);
        if bytes == bases[base] {
            return Ok(());
        }
        std::fs::write(&path, &bytes).expect("scratch file");
        check_read(&path, protected, &tally).map_err(TestCaseError::fail)
    });
    let t = |c: &AtomicU64| c.load(Ordering::Relaxed);
    eprintln!(
        "fuzz: {} cases: {} refused with a typed error, {} accepted as another valid snapshot, {} panics",
        cases(),
        t(&tally.refused),
        t(&tally.accepted),
        t(&tally.panics)
    );
    let _ = std::fs::remove_dir_all(&dir);
    result.expect("every mutated file read without panic, damage refused");
}
