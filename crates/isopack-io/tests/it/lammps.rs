//! LAMMPS dumps, parsed back by a small independent reader.

use isopack_io::{units_sidecar_path, write_lammps_contacts, write_lammps_dump};

use crate::common::{sample_snapshot, scratch};

/// A LAMMPS text dump: items in order, each with its header text and lines.
struct Dump {
    items: Vec<(String, Vec<String>)>,
}

impl Dump {
    fn parse(text: &str) -> Dump {
        let mut items: Vec<(String, Vec<String>)> = Vec::new();
        for line in text.lines() {
            match line.strip_prefix("ITEM: ") {
                Some(header) => items.push((header.to_owned(), Vec::new())),
                None => items
                    .last_mut()
                    .expect("file starts with ITEM:")
                    .1
                    .push(line.to_owned()),
            }
        }
        Dump { items }
    }

    fn headers(&self) -> Vec<&str> {
        self.items.iter().map(|(h, _)| h.as_str()).collect()
    }

    fn body(&self, k: usize) -> Vec<Vec<f64>> {
        self.items[k]
            .1
            .iter()
            .map(|l| {
                l.split_whitespace()
                    .map(|x| x.parse().expect("number"))
                    .collect()
            })
            .collect()
    }
}

#[test]
fn atoms_dump_reads_back_exactly() {
    let dir = scratch("atoms_dump");
    let path = dir.join("d.lammpstrj");
    let p = sample_snapshot().packing;
    write_lammps_dump(&path, &p, 1234).expect("writable");
    let dump = Dump::parse(&std::fs::read_to_string(&path).expect("readable"));
    assert_eq!(
        dump.headers(),
        [
            "TIMESTEP",
            "NUMBER OF ATOMS",
            "BOX BOUNDS pp pp pp",
            "ATOMS id type x y z radius vx vy vz fx fy fz"
        ]
    );
    assert_eq!(dump.body(0), [[1234.0]]);
    assert_eq!(dump.body(1), [[7.0]]);
    let bounds = dump.body(2);
    for (axis, l) in p.cell.lengths().to_array().into_iter().enumerate() {
        assert_eq!(bounds[axis], [0.0, l]);
    }
    let atoms = dump.body(3);
    assert_eq!(atoms.len(), 7);
    for (b, row) in atoms.iter().enumerate() {
        let r = p.cell.to_real(p.beads.s[b]);
        let v = p.beads.vel[b];
        let f = p.beads.force[b];
        let expected = [
            b as f64 + 1.0,
            1.0,
            r.x,
            r.y,
            r.z,
            0.5,
            v.x,
            v.y,
            v.z,
            f.x,
            f.y,
            f.z,
        ];
        // Shortest round-trip digits: the text gives back the same f64.
        assert_eq!(row.as_slice(), expected.as_slice(), "bead {b}");
        assert!(r.min_element() >= 0.0 && (r - p.cell.lengths()).max_element() < 0.0);
    }
}

#[test]
fn contacts_dump_reads_back_exactly() {
    let dir = scratch("contacts_dump");
    let path = dir.join("c.local");
    let p = sample_snapshot().packing;
    write_lammps_contacts(&path, &p, 7).expect("writable");
    let dump = Dump::parse(&std::fs::read_to_string(&path).expect("readable"));
    assert_eq!(
        dump.headers(),
        [
            "TIMESTEP",
            "NUMBER OF ENTRIES",
            "BOX BOUNDS pp pp pp",
            "ENTRIES id1 id2 nx ny nz N Tx Ty Tz"
        ]
    );
    assert_eq!(dump.body(1), [[6.0]]);
    for (row, c) in dump.body(3).iter().zip(&p.contacts) {
        assert_eq!(row[0], c.i as f64 + 1.0);
        assert_eq!(row[1], c.j as f64 + 1.0);
        let n = isopack_core::DVec3::new(row[2], row[3], row[4]);
        assert!((n.length() - 1.0).abs() < 1e-15);
        assert!((n - c.branch.normalize()).length() < 1e-15);
        assert_eq!(row[5], c.normal_force);
        assert_eq!(&row[6..9], c.tangential.to_array().as_slice());
    }
}

#[test]
fn sidecar_states_units_and_material() {
    let dir = scratch("sidecar");
    let path = dir.join("d.lammpstrj");
    let p = sample_snapshot().packing;
    write_lammps_dump(&path, &p, 0).expect("writable");
    let sidecar = units_sidecar_path(&path);
    assert_eq!(sidecar, dir.join("d.lammpstrj.units.json"));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&sidecar).expect("sidecar written"))
            .expect("valid JSON");
    assert_eq!(json["material"]["kappa"], 39000.0);
    assert_eq!(json["material"]["mu"], 0.3);
    assert!(json["units"]
        .as_str()
        .expect("text")
        .contains("bead diameter"));
    assert!(json["to_si"]["force_n"]
        .as_str()
        .expect("text")
        .contains("P_pa * a_m^2"));
}

#[test]
fn invalid_packing_is_not_exported() {
    let dir = scratch("invalid_export");
    let mut p = sample_snapshot().packing;
    p.contacts[0].j = 99;
    let err = write_lammps_contacts(dir.join("c.local"), &p, 0).expect_err("refused");
    assert!(err.to_string().contains("contact 0"), "{err}");
    assert!(std::fs::read_dir(&dir).expect("dir").next().is_none());
}
