//! Integration tests of isopack-md: closed forms, conservation laws,
//! brute-force references and invariances.

mod bits;
mod collision;
mod common;
mod compression;
mod constraints;
mod criteria;
mod determinism;
mod energy;
mod errors;
mod history;
mod invariance;
mod lattice;
mod memory;
mod only_between;
mod resume;
mod strain_rate;
mod stress;
mod tiling;
