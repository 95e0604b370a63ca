//! Integration tests of isopack-neighbors: the list against a brute-force
//! O(n²) minimum-image reference, the deforming-box rebuild criterion under
//! adversarial moves, spatial reordering, determinism and bad input.

mod bits;
mod build;
mod errors;
mod order;
mod support;
mod validity;
