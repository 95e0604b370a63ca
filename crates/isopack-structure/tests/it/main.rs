//! Integration tests of isopack-structure: hand-built networks with known
//! answers, crystals with closed forms, property tests of the invariants.

mod backbone;
mod common;
mod distributions;
mod gap_count;
mod geometry;
mod metrics;
mod motifs;
mod order;
mod properties;
mod settle;
