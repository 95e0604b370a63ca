//! `isopack export`: LAMMPS, GSD and VTP files of a snapshot.

use std::fs;

use crate::common::{arg, export, fails_with, json, ok, scratch, small_a};

#[test]
fn every_format_is_written() {
    let dir = scratch("export_formats");
    let gsd = dir.join("a.gsd");
    export(small_a(), "gsd", &gsd);
    let bytes = fs::read(&gsd).unwrap();
    assert_eq!(
        u64::from_le_bytes(bytes[..8].try_into().unwrap()),
        0x65DF_65DF_65DF_65DF
    );
    let vtp = dir.join("a.vtp");
    export(small_a(), "vtp", &vtp);
    assert!(fs::read_to_string(&vtp)
        .unwrap()
        .contains("<VTKFile type=\"PolyData\""));
    let dump = dir.join("a.dump");
    let said = export(small_a(), "lammps", &dump).stdout;
    assert!(said.contains("a.contacts.dump"), "{said}");
    assert!(dir.join("a.contacts.dump").exists() && dir.join("a.dump.units.json").exists());
    // The dump exports again, to the same GSD bytes as the snapshot's
    // except for float32 rounding of positions read back from text.
    let again = dir.join("b.gsd");
    export(&dump, "gsd", &again);
    assert_eq!(fs::read(&again).unwrap().len(), bytes.len());
    assert_eq!(json(&ok(&["info", "--json", arg(&dump)]))["n"], 32);
}

#[test]
fn bad_requests_are_named() {
    let dir = scratch("export_bad");
    fails_with(
        &[
            "export",
            arg(small_a()),
            "--format",
            "gsd",
            "--out",
            arg(&dir.join("no/such/dir/a.gsd")),
        ],
        "cannot create a temporary file for `",
    );
    let unknown =
        crate::common::isopack(&["export", arg(small_a()), "--format", "xyz", "--out", "x"]);
    assert_eq!(unknown.code, 2);
    assert!(
        unknown.stderr.contains("invalid value 'xyz'"),
        "{}",
        unknown.stderr
    );
}
