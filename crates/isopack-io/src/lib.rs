//! Files of isopack: binary snapshots of packings and LAMMPS text dumps.
//!
//! What it does:
//! - [`write_snapshot`] / [`read_snapshot`] store a [`Snapshot`] — the
//!   [`Packing`](isopack_core::Packing) (cell, beads with velocities, spins and
//!   forces, contacts with their elastic normal force and tangential force,
//!   which is the tangential history the MD engine restores, the material)
//!   plus the [`Provenance`] that says how it was made. The file is a 24-byte
//!   header (magic `ISOPACK\0`, format version `u32`, payload length `u64`,
//!   CRC32 of the payload `u32`, all little-endian) followed by the postcard
//!   encoding of the snapshot. Writes are atomic (temporary file in the same
//!   directory, fsync, rename). Reads check magic, version, length,
//!   checksum, then the packing itself against the contract of
//!   [`Packing::validate`](isopack_core::Packing::validate), and say which
//!   check failed in a typed [`IoError`]; a damaged file never yields a
//!   packing. Writes check the same contract, so an invalid packing is
//!   refused when written, not discovered when read back. Format 1 (which
//!   stored a bead diameter, always 1) is still read.
//! - [`write_checkpoint`] / [`read_checkpoint`]: the state of a run in
//!   progress (any serde value) in the same container under the magic
//!   `ISOPCKPT`, with the same atomic write and the same checks on read.
//! - [`write_lammps_dump`] and [`write_lammps_contacts`] export the beads
//!   (`ITEM: ATOMS id type x y z radius vx vy vz fx fy fz`) and the contacts
//!   (`ITEM: ENTRIES id1 id2 nx ny nz N Tx Ty Tz`) as LAMMPS text dumps that
//!   OVITO and freud read, in reduced units, with a JSON sidecar stating the
//!   units and how to convert them.
//! - [`read_lammps_packing`] reads a packing back from a LAMMPS `dump
//!   custom` of the beads (`id`, `x y z` / `xu yu zu` / `xs ys zs` /
//!   `xsu ysu zsu`, `radius` or `diameter`, optional velocities, spins,
//!   forces, torques) and a `dump local` of the contacts: isopack's own
//!   columns, or a user's through a [`ContactColumns`] mapping
//!   (`i=1,j=2,fx=3,fy=4,fz=5`, the total force of LAMMPS'
//!   `compute pair/local`, or `fn` with `tx ty tz`). Orthogonal periodic
//!   boxes only; every problem is a [`DumpError`] naming file, line and
//!   column. [`read_units_sidecar`] reads the material back from the
//!   sidecar.
//! - [`write_gsd`]: a one-frame GSD file (HOOMD-blue schema; OVITO, freud,
//!   MDAnalysis): beads with diameters, the box centred on the origin,
//!   contacts as bonds, per-bond N and T and exact f64 positions as `log/`
//!   chunks. [`write_vtp`]: VTK XML PolyData for ParaView, beads as points
//!   with a radius, contacts as lines with N and ‖T‖.
//! - [`write_text`] writes any text file (tables, JSON) atomically; every
//!   writer of this crate is atomic.
//!
//! Example: a snapshot read back gives the same bits, and a damaged one is
//! an error, never a packing:
//!
//! ```
//! use isopack_core::{fcc, Beads, Friction, Material, Packing};
//! use isopack_io::{read_snapshot, write_snapshot, Provenance, Snapshot};
//!
//! let (cell, s) = fcc(1, 1.0, 0.45)?;
//! let material = Material::from_kappa(39000.0, 0.3, Friction::Coulomb(0.3), 0.98)?;
//! let packing = Packing { cell, beads: Beads::at_rest(s), contacts: vec![], material };
//! let params = std::collections::BTreeMap::from([("phi", 0.45)]);
//! let provenance = Provenance::new("gas", "lattice", 7, &params)?;
//! let path = std::env::temp_dir().join(format!("isopack-doc-{}.isnap", std::process::id()));
//! write_snapshot(&path, &Snapshot { packing: packing.clone(), provenance })?;
//!
//! let back = read_snapshot(&path)?;
//! let bits = |p: &Packing| -> Vec<u64> {
//!     p.beads.s.iter().flat_map(|r| r.to_array()).map(f64::to_bits).collect()
//! };
//! assert_eq!(bits(&back.packing), bits(&packing));
//! assert_eq!(back.packing, packing);
//! assert_eq!(back.provenance.parameters, r#"{"phi":0.45}"#);
//!
//! let mut bytes = std::fs::read(&path)?;
//! let last = bytes.len() - 1;
//! bytes[last] ^= 1; // one bit of the payload flipped: the checksum fails
//! std::fs::write(&path, &bytes)?;
//! assert!(read_snapshot(&path).is_err());
//! # std::fs::remove_file(&path)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! What it does not: no physics and no analysis; it never prints. Snapshots
//! are the archive format: a dump read back has no provenance, and its
//! numbers are only as precise as the dump's text. No GSD or VTP reader
//! (Python's `gsd` and ParaView read them). Contacts are never inferred from
//! overlaps: a dump without its contact dump gives a packing without
//! contacts.
//!
//! Paper: none of its equations; it stores the state of Sec. II B (cell
//! lengths, `r = L·s`) and the contact forces of Sec. II A.

mod atomic;
mod checkpoint;
mod dump_read;
mod error;
mod format;
mod gsd;
mod lammps;
mod snapshot;
mod v1;
mod vtp;

pub use atomic::{write_bytes, write_text};
pub use checkpoint::{read_checkpoint, write_checkpoint};
pub use dump_read::{contacts_path_beside, read_lammps_packing, read_units_sidecar};
pub use dump_read::{ColumnRef, ContactColumns, ContactField, DumpError, DumpInput, DumpProblem};
pub use error::{IoError, SnapshotError};
pub use format::{CHECKPOINT_MAGIC, FORMAT_VERSION, HEADER_LEN, MAGIC, OLDEST_READABLE_VERSION};
pub use gsd::write_gsd;
pub use lammps::{units_sidecar_path, write_lammps_contacts, write_lammps_dump};
pub use snapshot::{decode_snapshot, encode_snapshot, read_snapshot, write_snapshot};
pub use snapshot::{Provenance, Snapshot};
pub use vtp::write_vtp;
