//! Shared fixtures: a small snapshot with every field populated, an
//! independent implementation of the documented header, scratch folders.

use std::path::PathBuf;

use isopack_core::{Beads, Cell, ContactRecord, DVec3, Friction, Material, Packing};
use isopack_io::{Provenance, Snapshot};
use serde::Serialize;

/// Seven beads in a non-cubic cell, every column non-trivial, contacts with
/// tangential forces and their branch vectors the beads' nearest-image
/// separations, values spanning many magnitudes (including -0.0 and a
/// subnormal, which must survive bit for bit).
pub fn sample_snapshot() -> Snapshot {
    let cell = Cell::new(DVec3::new(3.0, 3.5, 4.25)).expect("valid cell");
    let n = 7;
    let s = (0..n)
        .map(|b| {
            let x = b as f64;
            DVec3::new(
                0.1 + 0.12 * x,
                (0.37 * x).fract(),
                0.999_999_999_999 - 0.1 * x,
            )
        })
        .collect();
    let mut beads = Beads::at_rest(s);
    for b in 0..n {
        let x = b as f64 + 1.0;
        beads.vel[b] = DVec3::new(1e-7 * x, -0.0, 3.5 / x);
        beads.omega[b] = DVec3::new(-2.0 * x, 1e-300, 0.25);
        beads.force[b] = DVec3::new(x.sin(), x.cos(), 5e-324);
        beads.torque[b] = DVec3::new(1e6 * x, -1e-12, x.sqrt());
    }
    let pairs = [(0u32, 1u32), (0, 4), (1, 2), (2, 6), (3, 5), (5, 6)];
    let contacts = pairs
        .iter()
        .enumerate()
        .map(|(k, &(i, j))| {
            let t = k as f64;
            ContactRecord {
                i,
                j,
                branch: cell.separation(beads.s[i as usize], beads.s[j as usize]),
                normal_force: 0.8 + 0.1 * t,
                tangential: DVec3::new(0.0, 0.03 * t, -0.01),
            }
        })
        .collect();
    let material =
        Material::from_kappa(39000.0, 0.3, Friction::Coulomb(0.3), 0.98).expect("valid material");
    let packing = Packing {
        cell,
        beads,
        contacts,
        material,
    };
    #[derive(Serialize)]
    struct Params {
        pressure_kpa: f64,
        kappa: f64,
        i_max: f64,
    }
    let params = Params {
        pressure_kpa: 1.0,
        kappa: 181000.0,
        i_max: 1e-3,
    };
    let mut provenance = Provenance::new("D", "compress", 42, &params).expect("serialisable");
    // Fixed, so the golden file does not change with the crate version.
    provenance.isopack_version = "0.1.0".into();
    provenance.git_revision = Some("0123abc-dirty".into());
    provenance.parent = Some("gas.isnap crc 0xdeadbeef".into());
    Snapshot {
        packing,
        provenance,
    }
}

/// The sample as the golden format-1 file stores it: the branch vectors of
/// the day, not tied to the positions (format 1 did not promise it).
pub fn sample_snapshot_v1() -> Snapshot {
    let mut sample = sample_snapshot();
    for (k, c) in sample.packing.contacts.iter_mut().enumerate() {
        let t = k as f64;
        c.branch = DVec3::new(0.999 - 1e-5 * t, 0.01 * t, -0.02);
    }
    sample
}

/// The documented header (magic, version u32, length u64, CRC32 u32, all
/// little-endian) written independently of the crate, so tests check the
/// specification rather than the implementation.
pub fn frame(version: u32, payload: &[u8]) -> Vec<u8> {
    let mut bytes = b"ISOPACK\0".to_vec();
    bytes.extend_from_slice(&version.to_le_bytes());
    bytes.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    bytes.extend_from_slice(&crc32fast::hash(payload).to_le_bytes());
    bytes.extend_from_slice(payload);
    bytes
}

/// A snapshot file of `snapshot` framed by the test (format 2), bypassing
/// the crate's validation (for invalid packings).
pub fn raw_file(snapshot: &Snapshot) -> Vec<u8> {
    frame(2, &postcard::to_stdvec(snapshot).expect("encodable"))
}

/// A format-1 file of `snapshot` with bead diameter `diameter`, framed and
/// laid out by the test: the format-1 packing had the diameter after the
/// cell.
pub fn raw_file_v1(snapshot: &Snapshot, diameter: f64) -> Vec<u8> {
    #[derive(Serialize)]
    struct PackingV1<'a> {
        cell: &'a Cell,
        diameter: f64,
        beads: &'a Beads,
        contacts: &'a [ContactRecord],
        material: &'a Material,
    }
    let p = &snapshot.packing;
    let packing = PackingV1 {
        cell: &p.cell,
        diameter,
        beads: &p.beads,
        contacts: &p.contacts,
        material: &p.material,
    };
    let payload = postcard::to_stdvec(&(packing, &snapshot.provenance)).expect("encodable");
    frame(1, &payload)
}

/// A fresh empty folder under the target's scratch directory.
pub fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("isopack-io")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir
}

/// Path of a folder of the crate's `tests/`.
pub fn tests_dir(folder: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join(folder)
}

/// True when fixtures should be rewritten (`ISOPACK_BLESS=1`).
pub fn bless() -> bool {
    std::env::var_os("ISOPACK_BLESS").is_some_and(|v| v == "1")
}

/// A compressed FCC crystal of 32 beads whose contacts agree with the
/// positions (branch = nearest-image separation, deflection ~1e-3 a), with
/// distinct normal forces, tangential forces orthogonal to the normals, and
/// non-zero velocities, spins, forces and torques: what a dump must carry.
pub fn touching_packing() -> Packing {
    let contact_phi = std::f64::consts::PI / (3.0 * 2f64.sqrt());
    let (cell, s) = isopack_core::fcc(2, 1.0, contact_phi * 1.003).expect("valid lattice");
    let mut beads = Beads::at_rest(s);
    for b in 0..beads.len() {
        let x = b as f64 + 1.0;
        beads.vel[b] = DVec3::new(1e-3 * x, -2e-4, 0.5 / x);
        beads.omega[b] = DVec3::new(0.1 * x, -0.0, 0.25);
        beads.force[b] = DVec3::new(x.sin(), x.cos(), 1e-9);
        beads.torque[b] = DVec3::new(1e-3 * x, -1e-7, x.sqrt());
    }
    let mut contacts = Vec::new();
    for i in 0..beads.len() {
        for j in i + 1..beads.len() {
            let branch = cell.separation(beads.s[i], beads.s[j]);
            if branch.length() < 1.0 {
                let k = contacts.len() as f64;
                let n = branch.normalize();
                let t = n.cross(DVec3::new(0.3, -0.7, 0.2)).normalize() * (0.01 * k);
                contacts.push(ContactRecord {
                    i: i as u32,
                    j: j as u32,
                    branch,
                    normal_force: 0.5 + 0.01 * k,
                    tangential: t,
                });
            }
        }
    }
    let material =
        Material::from_kappa(181000.0, 0.3, Friction::Coulomb(0.3), 0.98).expect("valid material");
    Packing {
        cell,
        beads,
        contacts,
        material,
    }
}

/// Asserts that two packings agree: cell, material and contact pairs exactly,
/// every number to `tol` (absolute, in reduced units).
pub fn assert_same_packing(a: &Packing, b: &Packing, tol: f64) {
    let close = |x: DVec3, y: DVec3, what: &str, k: usize| {
        assert!((x - y).abs().max_element() <= tol, "{what} {k}: {x} vs {y}");
    };
    assert_eq!(a.cell.lengths(), b.cell.lengths());
    assert_eq!(a.material, b.material);
    assert_eq!(a.n(), b.n());
    for k in 0..a.n() {
        let (ra, rb) = (a.cell.to_real(a.beads.s[k]), b.cell.to_real(b.beads.s[k]));
        close(ra, rb, "position", k);
        close(a.beads.vel[k], b.beads.vel[k], "velocity", k);
        close(a.beads.omega[k], b.beads.omega[k], "spin", k);
        close(a.beads.force[k], b.beads.force[k], "force", k);
        close(a.beads.torque[k], b.beads.torque[k], "torque", k);
    }
    assert_eq!(a.contacts.len(), b.contacts.len());
    for (k, (x, y)) in a.contacts.iter().zip(&b.contacts).enumerate() {
        assert_eq!((x.i, x.j), (y.i, y.j), "contact {k}");
        close(x.branch, y.branch, "branch", k);
        assert!(
            (x.normal_force - y.normal_force).abs() <= tol,
            "N of contact {k}"
        );
        close(x.tangential, y.tangential, "T", k);
    }
}
