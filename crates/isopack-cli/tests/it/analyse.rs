//! `isopack analyse` and `isopack table`: a LAMMPS-format packing written
//! by hand (`tests/fixtures/fcc.dump`, `fcc.pairs.dump`) gives the values
//! computed by hand and the values the same packing has as an isopack
//! snapshot; a folder of snapshots gives Table IV.
//!
//! The fixture: FCC, 2 x 2 x 2 cells of side 1.414 a (32 beads, centre
//! distance l = 1.414/√2 = 0.99985 a, deflection 1.5e-4 a), every one of
//! the 192 nearest-neighbour pairs listed as LAMMPS' `compute pair/local`
//! writes them (ids j before i, the force on the first atom), bead 1's 12
//! contacts with zero force, the other 180 with N = 32 l²/(60√2), which
//! makes each diagonal stress exactly 1: σ_αα = (1/Ω) Σ N l n_α², with
//! Σ n_α² = 60 over the 180 contacts and Ω = 32 l³/√2.

use std::path::{Path, PathBuf};

use isopack_core::{Beads, Cell, ContactRecord, DVec3, Friction, Material, Packing};
use isopack_io::{write_snapshot, Provenance, Snapshot};

use crate::common::{arg, fails_with, json, ok, scratch, small_a};

const SIDE: f64 = 1.414;

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
}

/// `isopack analyse` of the fixture dump, as JSON.
fn analyse_fixture(extra: &[&str]) -> serde_json::Value {
    let dump = fixture("fcc.dump");
    let pairs = fixture("fcc.pairs.dump");
    let base = [
        "analyse",
        arg(&dump),
        "--contacts",
        arg(&pairs),
        "--contact-columns",
        "i=1,j=2,fx=3,fy=4,fz=5",
        "--kappa",
        "39000",
        "--mu",
        "0",
        "--json",
    ];
    json(&ok(&[&base[..], extra].concat()))
}

/// The fixture's packing built in Rust, as a snapshot.
fn fixture_snapshot(dir: &Path) -> PathBuf {
    let l = SIDE / 2f64.sqrt();
    let normal_force = 32.0 * l * l / (60.0 * 2f64.sqrt());
    let cell = Cell::new(DVec3::splat(2.0 * SIDE)).unwrap();
    let basis = [
        [0.0, 0.0, 0.0],
        [0.5, 0.5, 0.0],
        [0.5, 0.0, 0.5],
        [0.0, 0.5, 0.5],
    ];
    let mut s = Vec::new();
    for (i, j, k) in (0..8).map(|c| (c / 4, c / 2 % 2, c % 2)) {
        for b in basis {
            s.push(DVec3::new(i as f64 + b[0], j as f64 + b[1], k as f64 + b[2]) / 2.0);
        }
    }
    let mut contacts = Vec::new();
    for i in 0..s.len() {
        for j in i + 1..s.len() {
            let branch = cell.separation(s[i], s[j]);
            if branch.length() < 1.0 {
                let n = if i == 0 { 0.0 } else { normal_force };
                let (i, j) = (i as u32, j as u32);
                contacts.push(ContactRecord {
                    i,
                    j,
                    branch,
                    normal_force: n,
                    tangential: DVec3::ZERO,
                });
            }
        }
    }
    let material = Material::from_kappa(39000.0, 0.3, Friction::None, 0.98).unwrap();
    let packing = Packing {
        cell,
        beads: Beads::at_rest(s),
        contacts,
        material,
    };
    let provenance = Provenance::new("fcc", "by hand", 0, &()).unwrap();
    let path = dir.join("fcc.isnap");
    write_snapshot(
        &path,
        &Snapshot {
            packing,
            provenance,
        },
    )
    .unwrap();
    path
}

#[test]
fn a_hand_written_lammps_packing_gives_the_hand_computed_values() {
    let j = analyse_fixture(&[]);
    assert_eq!(j["n"], 32);
    let phi = 32.0 * std::f64::consts::PI / 6.0 / (2.0 * SIDE).powi(3);
    let close = |key: &str, want: f64, tol: f64| {
        let got = j[key]
            .as_f64()
            .unwrap_or_else(|| panic!("no `{key}` in {j}"));
        assert!((got - want).abs() <= tol, "{key}: {got} vs {want}");
    };
    close("phi", phi, 1e-12);
    close("x0", 1.0 / 32.0, 1e-15);
    close("z_star", 360.0 / 31.0, 1e-12);
    close("x2", 0.0, 0.0);
    // N printed with 9 digits: the stress is 1 to ~1e-9.
    close("pressure", 1.0, 1e-8);
    assert!(j["mechanics"]["stress_error"].as_f64().unwrap() < 1e-8);
    // The 12 neighbours of the rattler miss one push each: net force N.
    let n = 32.0 * SIDE * SIDE / 2.0 / (60.0 * 2f64.sqrt());
    assert!((j["mechanics"]["max_force"].as_f64().unwrap() - n).abs() < 1e-8);
}

/// `text` (a dump) with the box bounds times `length` and, in each row,
/// columns `from..to` (0-based) times `factor`.
fn scaled(text: &str, length: f64, (from, to): (usize, usize), factor: f64) -> String {
    let mut section = "";
    let mut out = String::new();
    for line in text.lines() {
        if let Some(item) = line.strip_prefix("ITEM: ") {
            section = item.split_whitespace().next().unwrap_or("");
            out.push_str(line);
        } else {
            let scale = |k: usize, v: &str| {
                let x: f64 = v.parse().unwrap();
                match section {
                    "BOX" => x * length,
                    "ATOMS" | "ENTRIES" if (from..to).contains(&k) => x * factor,
                    _ => x,
                }
            };
            let fields: Vec<String> = line
                .split_whitespace()
                .enumerate()
                .map(|(k, v)| match section {
                    "BOX" | "ATOMS" | "ENTRIES" => scale(k, v).to_string(),
                    _ => v.to_string(),
                })
                .collect();
            out.push_str(&fields.join(" "));
        }
        out.push('\n');
    }
    out
}

/// The fixture in the units a LAMMPS user might have: lengths in mm with
/// beads of 2 mm (a = 2), forces in N at P = 1e3 N/mm² (P a² = 4000 N),
/// contact columns mapped by name; `--pressure 1e3` gives the reduced
/// packing back.
#[test]
fn a_dump_in_other_units_measures_the_same_with_its_pressure() {
    let dir = scratch("analyse_units");
    let read = |name: &str| std::fs::read_to_string(fixture(name)).unwrap();
    let dump = dir.join("mm.dump");
    let pairs = dir.join("mm.contacts.dump");
    // Columns id type x y z radius: x, y, z, radius are lengths.
    std::fs::write(&dump, scaled(&read("fcc.dump"), 2.0, (2, 6), 2.0)).unwrap();
    std::fs::write(&pairs, scaled(&read("fcc.pairs.dump"), 2.0, (2, 5), 4000.0)).unwrap();
    let theirs = json(&ok(&[
        "analyse",
        arg(&dump),
        "--contact-columns",
        "i=c_pair[1],j=c_pair[2],fx=c_force[1],fy=c_force[2],fz=c_force[3]",
        "--kappa",
        "39000",
        "--mu",
        "0",
        "--pressure",
        "1e3",
        "--json",
    ]));
    let reduced = analyse_fixture(&[]);
    for key in ["phi", "z_star", "x0", "x2", "Z2", "pressure"] {
        let (a, b) = (
            reduced[key].as_f64().unwrap(),
            theirs[key].as_f64().unwrap(),
        );
        assert!((a - b).abs() < 1e-12, "{key}: reduced {a}, in mm and N {b}");
    }
}

#[test]
fn the_lammps_packing_measures_as_the_same_packing_in_isopack() {
    let dir = scratch("analyse_same");
    let snapshot = fixture_snapshot(&dir);
    let ours = json(&ok(&["analyse", "--json", arg(&snapshot)]));
    let theirs = analyse_fixture(&[]);
    for key in ["phi", "z_star", "x0", "x2", "Z2", "pressure"] {
        let (a, b) = (ours[key].as_f64().unwrap(), theirs[key].as_f64().unwrap());
        assert!((a - b).abs() < 1e-8, "{key}: snapshot {a}, dump {b}");
    }
    assert_eq!(ours["rigidity"]["rigid"], theirs["rigidity"]["rigid"]);
    assert_eq!(ours["rigidity"]["h"], theirs["rigidity"]["h"]);
}

#[test]
fn text_report_and_several_packings() {
    let text = ok(&["analyse", arg(small_a())]).stdout;
    for needle in [
        "backbone:",
        "z* =",
        "stress: P =",
        "residuals",
        "order (dc = 1.35 a)",
        "rigidity:",
    ] {
        assert!(text.contains(needle), "no `{needle}` in\n{text}");
    }
    // Eq. 35's z0 counts frictional contacts: not shown for state A.
    assert!(!text.contains("z0 ="), "{text}");
    let two = json(&ok(&[
        "analyse",
        "--json",
        "--no-rigidity",
        arg(small_a()),
        arg(small_a()),
    ]));
    assert_eq!(two["packings"].as_array().unwrap().len(), 2);
    assert_eq!(two["packings"][0]["rigidity"], serde_json::Value::Null);
}

#[test]
fn analyse_bad_input_is_named() {
    let dir = scratch("analyse_bad");
    fails_with(&["analyse", arg(&dir.join("absent.dump"))], "cannot read `");
    let (dump, pairs) = (fixture("fcc.dump"), fixture("fcc.pairs.dump"));
    let with_kappa = |kappa: &str, needle: &str| {
        let args = [
            "analyse",
            arg(&dump),
            "--contacts",
            arg(&pairs),
            "--kappa",
            kappa,
        ];
        fails_with(&args, needle);
    };
    with_kappa("-3", "invalid parameter `kappa` = -3");
    // The pair dump's columns are not isopack's and no mapping is given.
    with_kappa("39000", "are not isopack's");
}

#[test]
fn table_tabulates_a_folder_of_snapshots() {
    let folder = small_a().parent().unwrap();
    let md = ok(&["table", arg(folder), "--no-rigidity"]).stdout;
    assert!(md.contains("| A | Φ |"), "{md}");
    let table = json(&ok(&["table", "--json", arg(folder)]));
    let one = json(&ok(&["analyse", "--json", arg(small_a())]));
    assert_eq!(table["states"]["A"]["phi"]["mean"], one["phi"]);
    assert_eq!(table["n"], 32);
}

#[test]
fn table_bad_folders_are_named() {
    let empty = scratch("table_empty");
    fails_with(&["table", arg(&empty)], "no snapshots (*.isnap) in `");
    fails_with(
        &["table", arg(&empty.join("absent"))],
        "cannot read folder `",
    );
    // Two sizes: refused, unless --n picks one.
    let mixed = scratch("table_mixed");
    std::fs::copy(small_a(), mixed.join("A-3.isnap")).unwrap();
    fixture_snapshot(&mixed);
    let big = scratch("table_mixed_108");
    ok(&[
        "prepare",
        "--state",
        "A",
        "--n",
        "108",
        "--seed",
        "1",
        "--out",
        arg(&big),
    ]);
    std::fs::copy(big.join("A-1.isnap"), mixed.join("A-1.isnap")).unwrap();
    fails_with(
        &["table", "--no-rigidity", arg(&mixed)],
        "holds packings of 32 to 108 beads: choose one size with --n",
    );
    let only = json(&ok(&[
        "table",
        "--json",
        "--no-rigidity",
        "--n",
        "108",
        arg(&mixed),
    ]));
    assert_eq!(only["n"], 108);
    assert_eq!(only["samples"], 1);
    let both = json(&ok(&[
        "table",
        "--json",
        "--no-rigidity",
        "--n",
        "32",
        arg(&mixed),
    ]));
    assert_eq!(both["samples"], 1, "A-3 and fcc: one sample per state");
    assert!(both["states"]["fcc"].is_object(), "{both}");
    fails_with(
        &["table", "--n", "500", arg(&mixed)],
        "no snapshot of 500 beads in `",
    );
    // A corrupt snapshot among them is named.
    let mut bytes = std::fs::read(small_a()).unwrap();
    bytes[100] ^= 0x01;
    std::fs::write(mixed.join("B-1.isnap"), bytes).unwrap();
    fails_with(&["table", "--n", "32", arg(&mixed)], "B-1.isnap");
}

/// The rattler rule's options, on the fixture (contact forces N ≈ 0.377
/// a²P, bead 1's twelve zero): a tolerance above N leaves no
/// force-carrying contact, so every bead is a rattler; a tolerance below
/// it is the paper's rule. With 11 contacts required, bead 1's twelve
/// neighbours (11 force-carrying contacts each) stay; with 12 they go,
/// and the removal cascades through the whole crystal.
#[test]
fn the_rattler_rule_options_move_the_backbone_as_the_crystal_says() {
    let l = SIDE / 2f64.sqrt();
    let normal_force = 32.0 * l * l / (60.0 * 2f64.sqrt());
    let x0 = |extra: &[&str]| analyse_fixture(extra)["x0"].as_f64().unwrap();
    let above = format!("{}", normal_force * 1.01);
    let below = format!("{}", normal_force * 0.99);
    assert_eq!(x0(&["--force-tolerance", &above]), 1.0);
    assert_eq!(x0(&["--force-tolerance", &below]), 1.0 / 32.0);
    assert_eq!(x0(&["--min-contacts", "11"]), 1.0 / 32.0);
    assert_eq!(x0(&["--min-contacts", "12"]), 1.0);
    for (option, value, field) in [
        ("--min-contacts", "0", "min_contacts"),
        ("--force-tolerance", "NaN", "force_tolerance"),
    ] {
        fails_with(&["analyse", arg(small_a()), option, value], field);
    }
}
