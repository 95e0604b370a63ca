//! Memory held by the engine stays well below 2 KiB per bead.

use isopack_core::Friction;
use isopack_md::{Md, MdParams};

use crate::common::{dense_frictional, glass};

#[test]
fn a_dense_packing_costs_well_under_2_kib_per_bead() {
    let mut params = MdParams::new(glass(Friction::Coulomb(0.3), 0.98));
    params.threads = 2;
    let mut md = Md::new(dense_frictional().clone(), params).unwrap();
    for _ in 0..20 {
        md.step().unwrap();
    }
    let per_bead = md.heap_bytes() as f64 / md.n() as f64;
    assert!(per_bead < 2048.0, "{per_bead} bytes per bead");
    println!("{per_bead} bytes per bead");
}
