//! GSD files (the HOOMD-blue schema, read by OVITO, freud and MDAnalysis):
//! a small writer of the documented version-2 file layout, one frame.
//!
//! Layout written: the 256-byte header (magic `0x65DF65DF65DF65DF`, index
//! and name-list locations, schema `hoomd` 1.4, file version 2.0), the
//! chunks' data one after another, the index (32 bytes per chunk: frame,
//! N, location, M, name id, type, flags; sorted by frame then id), and the
//! name list (null-terminated names in id order, zero-padded to a multiple
//! of 64 bytes).

use std::path::Path;

use isopack_core::Packing;

use crate::atomic::write_export;
use crate::IoError;

const MAGIC: u64 = 0x65DF_65DF_65DF_65DF;
const HEADER_LEN: usize = 256;
const NAME_BLOCK: usize = 64;

/// `gsd_make_version(major, minor)`.
const fn version(major: u32, minor: u32) -> u32 {
    (major << 16) | minor
}

/// GSD element types (`enum gsd_type`).
#[derive(Clone, Copy)]
enum Kind {
    U8 = 1,
    U32 = 3,
    U64 = 4,
    I8 = 5,
    F32 = 9,
    F64 = 10,
}

/// One data chunk of frame 0: N rows of M values.
struct Chunk {
    name: &'static str,
    kind: Kind,
    n: u64,
    m: u32,
    bytes: Vec<u8>,
}

impl Chunk {
    fn new<T: Copy>(
        name: &'static str,
        kind: Kind,
        m: u32,
        values: &[T],
        le: fn(T) -> Vec<u8>,
    ) -> Self {
        Chunk {
            name,
            kind,
            n: (values.len() / m as usize) as u64,
            m,
            bytes: values.iter().flat_map(|&v| le(v)).collect(),
        }
    }

    fn f32(name: &'static str, m: u32, values: &[f64]) -> Self {
        // GSD's hoomd schema stores positions and sizes as float32.
        Chunk::new(name, Kind::F32, m, values, |v| {
            (v as f32).to_le_bytes().to_vec()
        })
    }

    fn f64(name: &'static str, m: u32, values: &[f64]) -> Self {
        Chunk::new(name, Kind::F64, m, values, |v| v.to_le_bytes().to_vec())
    }

    fn u32(name: &'static str, m: u32, values: &[u32]) -> Self {
        Chunk::new(name, Kind::U32, m, values, |v| v.to_le_bytes().to_vec())
    }

    /// A list of type names as the hoomd schema stores them: int8, one row
    /// per name, each null-padded to the longest name plus one.
    fn types(name: &'static str, names: &[&str]) -> Self {
        let width = names.iter().map(|n| n.len()).max().unwrap_or(0) + 1;
        let mut bytes = Vec::with_capacity(width * names.len());
        for n in names {
            bytes.extend_from_slice(n.as_bytes());
            bytes.resize(bytes.len() + width - n.len(), 0);
        }
        Chunk {
            name,
            kind: Kind::I8,
            n: names.len() as u64,
            m: width as u32,
            bytes,
        }
    }
}

/// Writes `packing` as a one-frame GSD file (hoomd schema), atomically.
///
/// Standard chunks: `configuration/step` (0), `configuration/dimensions`
/// (3), `configuration/box` `[L1, L2, L3, 0, 0, 0]`, `particles/N`,
/// `particles/types` (`bead`), `particles/typeid`, `particles/position`
/// (float32, **centred on the origin**: `r − L/2`, as GSD boxes are),
/// `particles/diameter`, `bonds/N`, `bonds/types` (`contact`),
/// `bonds/typeid`, `bonds/group` (0-based bead indices i, j of each contact).
/// Logged chunks, f64: `log/particles/position_f64` (the same centred
/// positions, exact), `log/configuration/box_f64` (`[L1, L2, L3]`),
/// `log/bonds/normal_force` (N, elastic, in a²P, repulsive positive),
/// `log/bonds/tangential_force` (T exerted by i on j, 3 columns, in a²P),
/// `log/bonds/branch` (vector from i to the nearest image of j, in a).
/// Units are reduced: lengths in a, forces in a²P.
pub fn write_gsd(path: impl AsRef<Path>, packing: &Packing) -> Result<(), IoError> {
    write_export(path.as_ref(), packing, |p| encode(&chunks(p)))
}

fn chunks(packing: &Packing) -> Vec<Chunk> {
    let n = packing.n();
    let lengths = packing.cell.lengths();
    let half = 0.5 * lengths;
    let flat = |v: &mut dyn Iterator<Item = isopack_core::DVec3>| -> Vec<f64> {
        v.flat_map(|x| x.to_array()).collect()
    };
    let positions = flat(
        &mut packing
            .beads
            .s
            .iter()
            .map(|&s| packing.cell.to_real(s) - half),
    );
    let contacts = &packing.contacts;
    let group: Vec<u32> = contacts.iter().flat_map(|c| [c.i, c.j]).collect();
    let normal: Vec<f64> = contacts.iter().map(|c| c.normal_force).collect();
    let tangential = flat(&mut contacts.iter().map(|c| c.tangential));
    let branch = flat(&mut contacts.iter().map(|c| c.branch));
    let l = lengths.to_array();
    vec![
        Chunk::new("configuration/step", Kind::U64, 1, &[0u64], |v| {
            v.to_le_bytes().to_vec()
        }),
        Chunk::new("configuration/dimensions", Kind::U8, 1, &[3u8], |v| vec![v]),
        Chunk::f32("configuration/box", 1, &[l[0], l[1], l[2], 0.0, 0.0, 0.0]),
        Chunk::u32("particles/N", 1, &[n as u32]),
        Chunk::types("particles/types", &["bead"]),
        Chunk::u32("particles/typeid", 1, &vec![0; n]),
        Chunk::f32("particles/position", 3, &positions),
        Chunk::f32("particles/diameter", 1, &vec![1.0; n]),
        Chunk::u32("bonds/N", 1, &[contacts.len() as u32]),
        Chunk::types("bonds/types", &["contact"]),
        Chunk::u32("bonds/typeid", 1, &vec![0; contacts.len()]),
        Chunk::u32("bonds/group", 2, &group),
        Chunk::f64("log/particles/position_f64", 3, &positions),
        Chunk::f64("log/configuration/box_f64", 1, &l),
        Chunk::f64("log/bonds/normal_force", 1, &normal),
        Chunk::f64("log/bonds/tangential_force", 3, &tangential),
        Chunk::f64("log/bonds/branch", 3, &branch),
    ]
}

/// The file bytes: header, data, index (chunk k has name id k, so the
/// index is sorted by (frame, id)), name list.
fn encode(chunks: &[Chunk]) -> Vec<u8> {
    let data_len: usize = chunks.iter().map(|c| c.bytes.len()).sum();
    let index_location = HEADER_LEN + data_len;
    let namelist_location = index_location + 32 * chunks.len();
    let mut names: Vec<u8> = chunks
        .iter()
        .flat_map(|c| c.name.bytes().chain([0]))
        .collect();
    // At least one zero byte after the last name marks the end of the list.
    let padded = (names.len() / NAME_BLOCK + 1) * NAME_BLOCK;
    names.resize(padded, 0);

    let mut out = Vec::with_capacity(namelist_location + names.len());
    for word in [
        MAGIC,
        index_location as u64,
        chunks.len() as u64,
        namelist_location as u64,
        (names.len() / NAME_BLOCK) as u64,
    ] {
        out.extend_from_slice(&word.to_le_bytes());
    }
    out.extend_from_slice(&version(1, 4).to_le_bytes());
    out.extend_from_slice(&version(2, 0).to_le_bytes());
    push_fixed(&mut out, b"isopack", NAME_BLOCK);
    push_fixed(&mut out, b"hoomd", NAME_BLOCK);
    out.resize(HEADER_LEN, 0);

    let mut locations = Vec::with_capacity(chunks.len());
    for c in chunks {
        locations.push(out.len() as u64);
        out.extend_from_slice(&c.bytes);
    }
    for (id, (c, location)) in chunks.iter().zip(locations).enumerate() {
        out.extend_from_slice(&0u64.to_le_bytes());
        out.extend_from_slice(&c.n.to_le_bytes());
        out.extend_from_slice(&location.to_le_bytes());
        out.extend_from_slice(&c.m.to_le_bytes());
        out.extend_from_slice(&(id as u16).to_le_bytes());
        out.push(c.kind as u8);
        out.push(0);
    }
    out.extend_from_slice(&names);
    out
}

/// `text` null-padded to `width` bytes.
fn push_fixed(out: &mut Vec<u8>, text: &[u8], width: usize) {
    let start = out.len();
    out.extend_from_slice(text);
    out.resize(start + width, 0);
}
