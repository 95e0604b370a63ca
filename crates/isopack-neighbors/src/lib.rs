//! Neighbour search for isopack: linked cells and a Verlet half list in a
//! periodic rectangular box whose lengths change during compression.
//!
//! What it does: bins beads by fractional coordinates into cells at least
//! `cutoff + skin` wide (re-dimensioned at every build, correct with one or
//! two cells along an axis and for beads exactly on cell or box faces);
//! lists every pair closer than `cutoff + skin` once (`i < j`) in CSR rows
//! by `i`, with the periodic image of each pair ([`VerletList`],
//! [`NeighborPair`]); answers in O(n), without allocation,
//! whether the list is still provably complete after bead moves *and* box
//! deformation ([`VerletList::is_valid`], proof in the [`VerletList`] doc);
//! and proposes a spatial (Morton) ordering of beads for cache locality
//! ([`spatial_order`], [`permute`], [`invert_permutation`]; a whole
//! `Packing`, contacts included, by [`in_spatial_order`]). The pair search
//! can run on the rayon pool ([`VerletList::set_parallel`]), and runs
//! compiled for AVX-512 or AVX2 (its group test written with intrinsics,
//! and with AVX-512 the conversion of hits to pairs too) on x86-64 CPUs
//! that have them (detected at run time); the list is the same bit for bit
//! either way. Candidates are tested in f32, sixteen at a
//! time, against thresholds from an error bound; the few the bound leaves
//! undecided are re-tested in f64, so the list is exactly the f64 one.
//!
//! The pair identity the MD engine relies on is `(i, j)` with its CSR row:
//! the tangential history of a contact `(i, j)` is carried to the new list
//! by looking `j` up in row `i` (a few entries: the neighbours of one bead
//! within `cutoff + skin`), so the carry takes time linear in the number of
//! contacts. Within a row the pairs are in search order, not sorted by `j`.
//!
//! ```
//! use isopack_core::fcc;
//! use isopack_neighbors::VerletList;
//!
//! // FCC at Φ = 0.70 (neighbours 1.019 a apart, the next shell at 1.44 a):
//! // within cutoff + skin = 1.1 a each bead has its 12 neighbours, so the
//! // half list holds 12n/2 pairs, each once with i < j.
//! let (cell, s) = fcc(3, 1.0, 0.70).unwrap();
//! let mut list = VerletList::new(1.0, 0.1).unwrap();
//! list.build(&cell, &s).unwrap();
//! assert_eq!(list.pairs().len(), 6 * s.len());
//! assert!(list.pairs().iter().all(|p| p.i < p.j));
//! assert!(list.is_valid(&cell, &s));
//! ```
//!
//! What it does not: no forces, no contact history, no integration, no
//! files. It owns no paper equation; it serves the pair sums of eqs. 6–8
//! (Sec. II B) with the `r = L·s` coordinates of that section.

mod bins;
mod counting;
mod error;
mod order;
mod pair;
mod verlet;

pub use error::NeighborError;
pub use order::{in_spatial_order, invert_permutation, permute, spatial_order};
pub use pair::NeighborPair;
pub use verlet::{ListOrigin, VerletList};
