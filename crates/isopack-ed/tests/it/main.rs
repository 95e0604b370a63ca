//! Integration tests of isopack-ed: closed forms, conservation laws, the
//! hard-sphere equation of state, melting and LS jamming, bad input.

mod common;
mod conservation;
mod eos;
mod errors;
mod overlap;
mod predict;
mod procedures;
