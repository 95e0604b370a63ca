//! GSD and VTP exports, parsed back by readers written from the formats'
//! documentation (GSD file layer v2 and the HOOMD schema; VTK XML
//! PolyData), not from the writers.

use std::collections::BTreeMap;
use std::fs;

use isopack_core::Packing;
use isopack_io::{write_gsd, write_vtp};

use crate::common::{scratch, touching_packing};

/// A GSD chunk: type code, N rows, M columns, raw little-endian bytes.
struct Chunk {
    kind: u8,
    n: u64,
    m: u32,
    bytes: Vec<u8>,
}

impl Chunk {
    fn f32s(&self) -> Vec<f64> {
        assert_eq!(self.kind, 9, "float32");
        self.bytes
            .chunks(4)
            .map(|b| f32::from_le_bytes(b.try_into().unwrap()) as f64)
            .collect()
    }
    fn f64s(&self) -> Vec<f64> {
        assert_eq!(self.kind, 10, "float64");
        self.bytes
            .chunks(8)
            .map(|b| f64::from_le_bytes(b.try_into().unwrap()))
            .collect()
    }
    fn u32s(&self) -> Vec<u32> {
        assert_eq!(self.kind, 3, "uint32");
        self.bytes
            .chunks(4)
            .map(|b| u32::from_le_bytes(b.try_into().unwrap()))
            .collect()
    }
}

fn u64_at(b: &[u8], at: usize) -> u64 {
    u64::from_le_bytes(b[at..at + 8].try_into().unwrap())
}

fn u32_at(b: &[u8], at: usize) -> u32 {
    u32::from_le_bytes(b[at..at + 4].try_into().unwrap())
}

/// Frame 0 of a GSD v2 file by name, checking what a reader relies on.
fn read_gsd(bytes: &[u8]) -> BTreeMap<String, Chunk> {
    assert_eq!(u64_at(bytes, 0), 0x65DF_65DF_65DF_65DF, "magic");
    let (index, entries) = (u64_at(bytes, 8) as usize, u64_at(bytes, 16) as usize);
    let (names_at, name_blocks) = (u64_at(bytes, 24) as usize, u64_at(bytes, 32) as usize);
    assert_eq!(u32_at(bytes, 40), (1 << 16) | 4, "hoomd schema 1.4");
    let version = u32_at(bytes, 44);
    assert!((2 << 16..3 << 16).contains(&version), "file layer 2.x");
    assert_eq!(&bytes[112..118], b"hoomd\0", "schema name");
    let names_block = &bytes[names_at..names_at + 64 * name_blocks];
    assert_eq!(
        names_block.last(),
        Some(&0),
        "name list ends in a null byte"
    );
    let names: Vec<String> = names_block
        .split(|&b| b == 0)
        .take_while(|n| !n.is_empty())
        .map(|n| String::from_utf8(n.to_vec()).unwrap())
        .collect();
    let mut out = BTreeMap::new();
    let mut previous = None;
    for k in 0..entries {
        let e = &bytes[index + 32 * k..index + 32 * (k + 1)];
        let (frame, n, location) = (u64_at(e, 0), u64_at(e, 8), u64_at(e, 16) as usize);
        let m = u32_at(e, 24);
        let id = u16::from_le_bytes([e[28], e[29]]);
        let (kind, flags) = (e[30], e[31]);
        assert_eq!((frame, flags), (0, 0));
        assert!(location >= 256, "chunk inside the header");
        assert!(previous < Some(id), "index sorted by (frame, id)");
        previous = Some(id);
        let size = match kind {
            1 | 5 => 1,
            3 | 9 => 4,
            4 | 10 => 8,
            other => panic!("unexpected type {other}"),
        };
        let len = n as usize * m as usize * size;
        assert!(location + len <= bytes.len(), "chunk past the end");
        let chunk = Chunk {
            kind,
            n,
            m,
            bytes: bytes[location..location + len].to_vec(),
        };
        out.insert(names[id as usize].clone(), chunk);
    }
    out
}

#[test]
fn gsd_holds_the_packing_in_the_hoomd_schema() {
    let dir = scratch("export_gsd");
    let p = touching_packing();
    let path = dir.join("p.gsd");
    write_gsd(&path, &p).unwrap();
    let chunks = read_gsd(&fs::read(&path).unwrap());
    let l = p.cell.lengths();
    assert_eq!(chunks["particles/N"].u32s(), [p.n() as u32]);
    let boxed = chunks["configuration/box"].f32s();
    assert_eq!(
        boxed,
        [
            l.x as f32 as f64,
            l.y as f32 as f64,
            l.z as f32 as f64,
            0.0,
            0.0,
            0.0
        ]
    );
    assert_eq!(chunks["log/configuration/box_f64"].f64s(), l.to_array());
    let types = &chunks["particles/types"];
    assert_eq!(
        (types.kind, types.n, types.m, types.bytes.as_slice()),
        (5, 1, 5, &b"bead\0"[..])
    );
    let exact = chunks["log/particles/position_f64"].f64s();
    let single = chunks["particles/position"].f32s();
    assert_eq!(chunks["particles/position"].m, 3);
    for b in 0..p.n() {
        let r = p.cell.to_real(p.beads.s[b]) - 0.5 * l;
        for a in 0..3 {
            assert!(r[a].abs() <= 0.5 * l[a], "centred on the origin");
            assert_eq!(exact[3 * b + a], r[a]);
            assert_eq!(single[3 * b + a], r[a] as f32 as f64);
        }
    }
    assert!(chunks["particles/diameter"]
        .f32s()
        .iter()
        .all(|&d| d == 1.0));
    assert_eq!(chunks["bonds/N"].u32s(), [p.contacts.len() as u32]);
    let group = chunks["bonds/group"].u32s();
    let normal = chunks["log/bonds/normal_force"].f64s();
    let tangential = chunks["log/bonds/tangential_force"].f64s();
    assert_eq!(chunks["log/bonds/tangential_force"].m, 3);
    for (k, c) in p.contacts.iter().enumerate() {
        assert_eq!([group[2 * k], group[2 * k + 1]], [c.i, c.j]);
        assert_eq!(normal[k], c.normal_force);
        assert_eq!(&tangential[3 * k..3 * k + 3], &c.tangential.to_array());
    }
}

#[test]
fn gsd_of_a_packing_without_contacts_has_empty_bond_chunks() {
    let dir = scratch("export_gsd_empty");
    let mut p = touching_packing();
    p.contacts.clear();
    write_gsd(dir.join("e.gsd"), &p).unwrap();
    let chunks = read_gsd(&fs::read(dir.join("e.gsd")).unwrap());
    assert_eq!(chunks["bonds/N"].u32s(), [0]);
    assert_eq!(chunks["bonds/group"].n, 0);
}

/// The numbers of a `DataArray` with its declared component count.
fn numbers(node: roxmltree::Node) -> (usize, Vec<f64>) {
    let components = node
        .attribute("NumberOfComponents")
        .unwrap()
        .parse()
        .unwrap();
    let values = node
        .text()
        .unwrap_or("")
        .split_whitespace()
        .map(|t| t.parse().unwrap())
        .collect();
    (components, values)
}

/// (parent element, array name) -> (components, values).
type Arrays = BTreeMap<(String, String), (usize, Vec<f64>)>;

fn vtp_arrays(text: &str) -> (usize, usize, Arrays) {
    let doc = roxmltree::Document::parse(text).unwrap();
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "VTKFile");
    assert_eq!(root.attribute("type"), Some("PolyData"));
    let piece = root
        .descendants()
        .find(|n| n.has_tag_name("Piece"))
        .unwrap();
    let points: usize = piece.attribute("NumberOfPoints").unwrap().parse().unwrap();
    let lines: usize = piece.attribute("NumberOfLines").unwrap().parse().unwrap();
    let mut arrays = BTreeMap::new();
    for a in root.descendants().filter(|n| n.has_tag_name("DataArray")) {
        assert_eq!(a.attribute("format"), Some("ascii"));
        let parent = a.parent_element().unwrap().tag_name().name().to_string();
        let name = a.attribute("Name").unwrap().to_string();
        arrays.insert((parent, name), numbers(a));
    }
    (points, lines, arrays)
}

#[test]
fn vtp_is_polydata_with_beads_and_half_contacts() {
    let dir = scratch("export_vtp");
    let p: Packing = touching_packing();
    write_vtp(dir.join("p.vtp"), &p).unwrap();
    let (points, lines, arrays) = vtp_arrays(&fs::read_to_string(dir.join("p.vtp")).unwrap());
    let (n, nc) = (p.n(), p.contacts.len());
    assert_eq!((points, lines), (n + 2 * nc, 2 * nc));
    let get = |parent: &str, name: &str| &arrays[&(parent.to_string(), name.to_string())];
    let (c, xyz) = get("Points", "Points");
    assert_eq!((*c, xyz.len()), (3, 3 * points));
    let (_, radius) = get("PointData", "radius");
    assert_eq!(radius.len(), points);
    assert!(radius[..n].iter().all(|&r| r == 0.5) && radius[n..].iter().all(|&r| r == 0.0));
    for name in ["normal_force", "tangential_norm", "contact"] {
        assert_eq!(
            get("CellData", name).1.len(),
            lines,
            "{name}: one value per line cell"
        );
    }
    let (_, conn) = get("Lines", "connectivity");
    let (_, offsets) = get("Lines", "offsets");
    assert_eq!(offsets.len(), lines);
    assert_eq!(*offsets.last().unwrap() as usize, conn.len());
    let point = |k: f64| {
        let k = k as usize;
        assert!(k < points);
        isopack_core::DVec3::new(xyz[3 * k], xyz[3 * k + 1], xyz[3 * k + 2])
    };
    let (_, normal) = get("CellData", "normal_force");
    for (k, contact) in p.contacts.iter().enumerate() {
        for half in 0..2 {
            let cell = 2 * k + half;
            let (from, to) = (conn[2 * cell], conn[2 * cell + 1]);
            assert_eq!(from as u32, if half == 0 { contact.i } else { contact.j });
            // Each half runs from a bead centre to the contact point.
            let length = (point(to) - point(from)).length();
            assert!((length - 0.5 * contact.branch.length()).abs() < 1e-12);
            assert_eq!(normal[cell], contact.normal_force);
        }
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(32))]

    /// Any valid packing: the GSD's f64 chunks hold its centred positions,
    /// bonds and forces exactly, and the VTP has one point per bead and
    /// contact point and two lines per contact.
    #[test]
    fn any_packing_exports_exactly(snapshot in crate::properties::snapshot()) {
        let dir = scratch("export_any");
        let p = snapshot.packing;
        write_gsd(dir.join("p.gsd"), &p).unwrap();
        let chunks = read_gsd(&fs::read(dir.join("p.gsd")).unwrap());
        let half = 0.5 * p.cell.lengths();
        let centred: Vec<f64> = p.beads.s.iter().flat_map(|&s| (p.cell.to_real(s) - half).to_array()).collect();
        proptest::prop_assert_eq!(chunks["log/particles/position_f64"].f64s(), centred);
        let group: Vec<u32> = p.contacts.iter().flat_map(|c| [c.i, c.j]).collect();
        proptest::prop_assert_eq!(chunks["bonds/group"].u32s(), group);
        let normal: Vec<f64> = p.contacts.iter().map(|c| c.normal_force).collect();
        proptest::prop_assert_eq!(chunks["log/bonds/normal_force"].f64s(), normal);
        write_vtp(dir.join("p.vtp"), &p).unwrap();
        let (points, lines, arrays) = vtp_arrays(&fs::read_to_string(dir.join("p.vtp")).unwrap());
        proptest::prop_assert_eq!((points, lines), (p.n() + 2 * p.contacts.len(), 2 * p.contacts.len()));
        let tangential = &arrays[&("CellData".to_string(), "tangential_norm".to_string())].1;
        for (k, c) in p.contacts.iter().enumerate() {
            proptest::prop_assert_eq!(tangential[2 * k], c.tangential.length());
        }
    }
}
