//! Snapshots come back bit for bit, and the format does not drift.

use isopack_io::{decode_snapshot, encode_snapshot, read_snapshot, write_snapshot, Snapshot};

use crate::common::{bless, raw_file_v1, sample_snapshot, sample_snapshot_v1, scratch, tests_dir};

/// Every f64 of the packing, as bits, in a fixed order.
fn float_bits(snapshot: &Snapshot) -> Vec<u64> {
    let p = &snapshot.packing;
    let b = &p.beads;
    let mut bits: Vec<u64> = p.cell.lengths().to_array().map(f64::to_bits).to_vec();
    for column in [&b.s, &b.vel, &b.omega, &b.force, &b.torque] {
        bits.extend(column.iter().flat_map(|v| v.to_array().map(f64::to_bits)));
    }
    for c in &p.contacts {
        bits.extend(c.branch.to_array().map(f64::to_bits));
        bits.push(c.normal_force.to_bits());
        bits.extend(c.tangential.to_array().map(f64::to_bits));
    }
    bits
}

#[test]
fn bytes_round_trip_bit_exact() {
    let original = sample_snapshot();
    let bytes = encode_snapshot(&original).expect("valid snapshot");
    let back = decode_snapshot(&bytes).expect("own bytes decode");
    assert_eq!(back, original);
    // PartialEq says -0.0 == 0.0: compare the bits too.
    assert_eq!(float_bits(&back), float_bits(&original));
    assert_eq!(encode_snapshot(&back).expect("valid"), bytes);
}

#[test]
fn file_round_trip_bit_exact() {
    let dir = scratch("file_round_trip");
    let path = dir.join("d.isnap");
    let original = sample_snapshot();
    write_snapshot(&path, &original).expect("writable");
    let back = read_snapshot(&path).expect("readable");
    assert_eq!(float_bits(&back), float_bits(&original));
    assert_eq!(back.provenance, original.provenance);
    let leftovers: Vec<_> = std::fs::read_dir(&dir).expect("dir").collect();
    assert_eq!(leftovers.len(), 1, "temporary file left behind");
}

#[test]
fn parameters_are_sorted_json() {
    let p = sample_snapshot().provenance;
    assert_eq!(
        p.parameters,
        r#"{"i_max":0.001,"kappa":181000.0,"pressure_kpa":1.0}"#
    );
    assert_eq!(p.parameters_json().expect("json")["kappa"], 181000.0);
    let fresh = isopack_io::Provenance::new("A", "melt", 1, &()).expect("unit");
    assert_eq!(fresh.isopack_version, env!("CARGO_PKG_VERSION"));
}

/// Files of the current format must stay readable: the stored golden file
/// must decode to the sample, and encoding the sample must give its bytes.
/// Regenerate only on a deliberate format change (bump FORMAT_VERSION and
/// add a golden file for the new version; keep the old ones).
#[test]
fn golden_version_2_file_is_stable() {
    assert_eq!(isopack_io::FORMAT_VERSION, 2);
    let path = tests_dir("data").join("sample_v2.isnap");
    let sample = sample_snapshot();
    if bless() {
        write_snapshot(&path, &sample).expect("writable");
    }
    let stored = std::fs::read(&path).expect("golden file present");
    assert_eq!(encode_snapshot(&sample).expect("valid"), stored);
    let back = read_snapshot(&path).expect("golden file readable");
    assert_eq!(float_bits(&back), float_bits(&sample));
}

/// The golden format-1 file (written by the format-1 code, never
/// regenerated) still reads, bit for bit, and the test's own format-1
/// layout gives its bytes, so the fixtures built with it are format 1 too.
#[test]
fn golden_version_1_file_still_reads() {
    let path = tests_dir("data").join("sample_v1.isnap");
    let sample = sample_snapshot_v1();
    let stored = std::fs::read(&path).expect("golden file present");
    assert_eq!(raw_file_v1(&sample, 1.0), stored);
    let back = read_snapshot(&path).expect("golden file readable");
    assert_eq!(float_bits(&back), float_bits(&sample));
    assert_eq!(back.provenance, sample.provenance);
}
