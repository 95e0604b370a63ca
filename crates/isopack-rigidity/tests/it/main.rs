//! Integration tests of isopack-rigidity: hand counts (Fig. 10, single
//! spheres, FCC crystals), closed forms, finite differences and property
//! tests over random small networks.

mod common;
mod counting;
mod equilibrium;
mod errors;
mod floppy;
mod md_packings;
mod properties;
mod stiffness;
