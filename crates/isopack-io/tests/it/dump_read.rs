//! LAMMPS dumps read back: our own dumps round trip, user columns map as
//! documented, and every bad file in `tests/bad_dumps/` gets its message.

use std::fs;
use std::path::Path;

use isopack_core::{DVec3, Friction, Material, Packing};
use isopack_io::{
    contacts_path_beside, read_lammps_packing, read_units_sidecar, write_lammps_contacts,
    write_lammps_dump, ContactColumns, DumpInput,
};
use proptest::prelude::*;

use crate::common::{assert_same_packing, scratch, tests_dir, touching_packing};

fn glass() -> Material {
    Material::from_kappa(39000.0, 0.3, Friction::Coulomb(0.3), 0.98).unwrap()
}

fn read(beads: &Path, contacts: Option<&Path>, mapping: &str, pressure: f64) -> Packing {
    let columns: ContactColumns = mapping.parse().unwrap();
    read_lammps_packing(&DumpInput {
        beads,
        contacts,
        columns: &columns,
        material: glass(),
        pressure,
    })
    .unwrap()
}

/// The packing as our bead dump carries it: no spins, no torques, and the
/// material of `glass()` (the reader takes the material it is given).
fn as_dumped(mut p: Packing) -> Packing {
    p.beads.omega.iter_mut().for_each(|w| *w = DVec3::ZERO);
    p.beads.torque.iter_mut().for_each(|t| *t = DVec3::ZERO);
    p.material = glass();
    p
}

#[test]
fn our_dumps_round_trip_to_the_printed_precision() {
    let dir = scratch("dump_read_round_trip");
    let original = touching_packing();
    let dump = dir.join("X.dump");
    write_lammps_dump(&dump, &original, 7).unwrap();
    write_lammps_contacts(contacts_path_beside(&dump), &original, 7).unwrap();
    assert_eq!(contacts_path_beside(&dump), dir.join("X.contacts.dump"));
    let material = read_units_sidecar(&dump).unwrap().expect("sidecar written");
    assert_eq!(material, original.material);
    let back = read(&dump, Some(&contacts_path_beside(&dump)), "", 1.0);
    // Shortest round-trip digits: only r = L s -> s = r / L rounds.
    assert_same_packing(&as_dumped(original), &back, 1e-13);
}

#[test]
fn no_sidecar_is_none() {
    let dir = scratch("dump_read_no_sidecar");
    assert!(read_units_sidecar(&dir.join("absent.dump"))
        .unwrap()
        .is_none());
}

/// Two beads along x in a 4 x 3 x 3 box of a dump in SI-like units
/// (diameter 2e-3, pressure 1e3): scaled positions, the total force of
/// `compute pair/local` (on i, by j) and ids listed j before i.
#[test]
fn user_columns_map_and_scale_as_documented() {
    let dir = scratch("dump_read_user_columns");
    let beads = dir.join("user.dump");
    // Box 8e-3 x 6e-3 x 6e-3 = 4 x 3 x 3 diameters; beads 7 and 3 at
    // x = 1.0 a and 1.998 a: centre distance 0.998 a.
    fs::write(
        &beads,
        "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n\
         -4e-3 4e-3\n0 6e-3\n0 6e-3\nITEM: ATOMS id type xs ys zs diameter\n\
         7 1 0.25 0.5 0.5 2e-3\n3 1 0.4995 0.5 0.5 2e-3\n",
    )
    .unwrap();
    let contacts = dir.join("user.contacts.dump");
    // Bead 7 (packing index 1) at the smaller x. Listed as (i=7, j=3): the
    // force on 7 by 3 pushes 7 towards -x: (-8e-3, 2e-4, 0) N, in units of
    // P a^2 = 1e3 * 4e-6 = 4e-3 N: (-2, 0.05, 0).
    fs::write(
        &contacts,
        "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ENTRIES\n1\nITEM: BOX BOUNDS pp pp pp\n\
         -4e-3 4e-3\n0 6e-3\n0 6e-3\nITEM: ENTRIES c_p[1] c_p[2] c_f[1] c_f[2] c_f[3]\n\
         7 3 -8e-3 2e-4 0\n",
    )
    .unwrap();
    let p = read(&beads, Some(&contacts), "i=1,j=2,fx=3,fy=4,fz=5", 1e3);
    assert_eq!(p.n(), 2);
    assert!(
        (p.cell.lengths() - DVec3::new(4.0, 3.0, 3.0))
            .abs()
            .max_element()
            < 1e-12
    );
    let c = &p.contacts[0];
    // Packing bead 0 is id 3 (x = 1.998 a), bead 1 is id 7 (x = 1.0 a):
    // the branch from 0 to 1 points to -x, length 0.998.
    assert_eq!((c.i, c.j), (0, 1));
    assert!((c.branch - DVec3::new(-0.998, 0.0, 0.0)).length() < 1e-12);
    // Force exerted by bead 0 (id 3) on bead 1 (id 7) = (-2, 0.05, 0): along
    // n = -x that is N = 2 (repulsive) and T = (0, 0.05, 0).
    assert!((c.normal_force - 2.0).abs() < 1e-12, "{}", c.normal_force);
    assert!((c.tangential - DVec3::new(0.0, 0.05, 0.0)).length() < 1e-12);
    // Same file through the named columns and the split force: fn = 2 with
    // tx on j by i given for (7 -> 3), so T flips when the pair is swapped.
    fs::write(
        &contacts,
        "ITEM: NUMBER OF ENTRIES\n1\nITEM: BOX BOUNDS pp pp pp\n-4e-3 4e-3\n0 6e-3\n0 6e-3\n\
         ITEM: ENTRIES a b fn tx ty tz\n7 3 8e-3 0 -2e-4 0\n",
    )
    .unwrap();
    let q = read(
        &beads,
        Some(&contacts),
        "i=a,j=b,fn=fn,tx=tx,ty=ty,tz=tz",
        1e3,
    );
    assert!((q.contacts[0].normal_force - 2.0).abs() < 1e-12);
    assert!((q.contacts[0].tangential - c.tangential).length() < 1e-12);
}

#[test]
fn mapping_text_is_checked() {
    let bad = |text: &str, needle: &str| {
        let err = text.parse::<ContactColumns>().unwrap_err();
        assert!(err.contains(needle), "{text}: {err}");
    };
    bad("i=1,j", "`j` is not `field=column`");
    bad("i=1,k=2", "unknown field `k`");
    bad("i=1,i=2", "field `i` is given twice");
    bad("i=0", "positions start at 1");
    let ok: ContactColumns = "i=1, j=c_1[2], fn=3".parse().unwrap();
    assert_eq!(ok.to_string(), "i=1,j=c_1[2],fn=3");
}

/// Each `tests/bad_dumps/NAME.dump` (with `NAME.contacts.dump` and
/// `NAME.mapping` when present) fails with the text of `NAME.expected`,
/// and the message names the file at fault.
#[test]
fn every_bad_dump_gets_its_message() {
    let dir = tests_dir("bad_dumps");
    let mut checked = 0;
    for entry in fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let Some(stem) = name.strip_suffix(".expected") else {
            continue;
        };
        let expected = fs::read_to_string(&path).unwrap();
        let beads = dir.join(format!("{stem}.dump"));
        let contacts = contacts_path_beside(&beads);
        let mapping = fs::read_to_string(dir.join(format!("{stem}.mapping"))).unwrap_or_default();
        let columns: ContactColumns = mapping.trim().parse().unwrap();
        let err = read_lammps_packing(&DumpInput {
            beads: &beads,
            contacts: contacts.exists().then_some(contacts.as_path()),
            columns: &columns,
            material: glass(),
            pressure: 1.0,
        })
        .expect_err(stem)
        .to_string();
        assert!(
            err.contains(expected.trim()),
            "{stem}:\n  got      {err}\n  expected {expected}"
        );
        assert!(
            err.contains(".dump`"),
            "{stem}: message names no file: {err}"
        );
        checked += 1;
    }
    assert!(checked >= 12, "only {checked} bad dumps checked");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    /// The order of the rows in either dump does not matter: beads are
    /// ordered by id and contacts by (i, j).
    #[test]
    fn row_order_does_not_matter(seed in any::<u64>()) {
        let dir = scratch(&format!("dump_read_shuffle_{seed}"));
        let original = touching_packing();
        let dump = dir.join("S.dump");
        let contacts = contacts_path_beside(&dump);
        write_lammps_dump(&dump, &original, 0).unwrap();
        write_lammps_contacts(&contacts, &original, 0).unwrap();
        for file in [&dump, &contacts] {
            shuffle_rows(file, seed);
        }
        let back = read(&dump, Some(&contacts), "", 1.0);
        assert_same_packing(&as_dumped(original), &back, 1e-13);
    }
}

/// Permutes the rows after the last `ITEM:` line with a seeded LCG.
fn shuffle_rows(path: &Path, seed: u64) {
    let text = fs::read_to_string(path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let start = lines.iter().rposition(|l| l.starts_with("ITEM:")).unwrap() + 1;
    let (head, rows) = lines.split_at(start);
    let mut rows = rows.to_vec();
    let mut state = seed | 1;
    for k in (1..rows.len()).rev() {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        rows.swap(k, (state >> 33) as usize % (k + 1));
    }
    fs::write(path, [head.to_vec(), rows].concat().join("\n") + "\n").unwrap();
}
