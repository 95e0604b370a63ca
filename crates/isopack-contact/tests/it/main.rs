//! Integration tests of the Hertz–Mindlin contact law: closed forms of
//! Sec. II A, the invariants of App. A (Walton, energy) and App. B
//! (objective transport), and binary collisions integrated in time.

mod collision;
mod common;
mod energy;
mod friction;
mod lanes;
mod newton;
mod normal;
mod objectivity;
mod params;
