//! Instruction-level tokens for the SIMD kernels of isopack-md and
//! isopack-neighbors: soundness of their `#[target_feature]` code by type.
//!
//! What it does: one zero-sized token per instruction level the kernels are
//! compiled for — [`Portable`] (any CPU), [`Avx2`] (AVX2, FMA, POPCNT) and
//! [`Avx512`] (AVX-512F, BMI2, POPCNT, and AVX2 and FMA with it) — each
//! constructible only through run-time detection (`try_new`, one detection
//! function for the whole workspace). A kernel compiled with
//! `#[target_feature]` takes its token as an argument, so calling it needs a
//! token, and the `unsafe` call of the kernel rests on one fact: the token
//! exists. [`Simd`] is the level an engine runs at; [`Simd::from_env`] reads
//! the environment variable `ISOPACK_SIMD` (`portable`, `avx2` or
//! `avx512`) once per process, so that every code path can be run and
//! compared end to end. A level below the best detected is allowed; one the
//! CPU lacks, or an unknown name, is a [`SimdError`] (no silent fallback:
//! a forced level is a request to test that path). Unset or empty: the best
//! level detected. Beside the tokens, [`prefetch`]: a cache hint for loops
//! whose loads go through indices (the contact loop's partner beads), the
//! workspace's one other use of an intrinsic.
//!
//! What it does not: no kernels, no physics, no paper equation; the kernels
//! live beside the code they speed up and give the same bits at every level
//! (their crates test it). Tokens are `Copy` and carry no data.
//!
//! Why not `pulp` (the crate faer uses): its AVX-512 level bundles
//! AVX-512BW/CD/DQ/VL, which the kernels do not need, and brings six
//! dependencies; its dispatch through a closure trait is the shape that
//! left the contact loop's lane loops scalar when tried. The kernels here
//! are plain `#[target_feature]` functions; only the proof is shared.

mod detect;
mod error;
mod level;
mod prefetch;

pub use error::SimdError;
pub use level::{Avx2, Avx512, Level, Portable, Simd, ENV_VAR};
pub use prefetch::prefetch;
