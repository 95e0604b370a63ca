//! Integration tests of isopack-io: round trips, damaged files, LAMMPS
//! exports, atomic writes.

mod atomic;
mod bad_files;
mod common;
mod dump_read;
mod export;
mod fuzz;
mod lammps;
mod properties;
mod roundtrip;
