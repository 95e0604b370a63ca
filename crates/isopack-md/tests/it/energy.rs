//! Without damping, friction or cell motion, total energy and momentum are
//! conserved.
//!
//! The velocity-Verlet error is O(dt²) and bounded (no drift); it comes
//! mostly from contacts opening and closing, where the Hertz force is not
//! smooth. In this hot state (kinetic ≈ elastic energy) it is about 9e-4
//! at the default dt = 0.1 √(m/K_N(h*)), 2.3e-4 at 0.05 and 4e-5 at 0.025, so
//! the test takes 0.025.

use isopack_core::Friction;
use isopack_md::{CellControl, Md, MdParams, TimeStep};

use crate::common::{dense_frictionless, glass, stir};

#[test]
fn energy_and_momentum_are_conserved_without_dissipation() {
    let material = glass(Friction::None, 0.0);
    let mut packing = dense_frictionless().clone();
    packing.material = material;
    stir(&mut packing, 0.01, 0.0, 3);
    let mut params = MdParams::new(material);
    params.cell = CellControl::Fixed;
    params.time_step = TimeStep::ContactTimeFraction(0.025);
    let mut md = Md::new(packing, params).unwrap();
    let energy = |md: &Md| md.kinetic_energy() + md.elastic_energy();
    let (e0, p0) = (energy(&md), md.momentum());
    assert!(
        md.elastic_energy() > 0.1 * e0,
        "a dense start stores elastic energy"
    );
    let mut worst: f64 = 0.0;
    for _ in 0..10_000 {
        md.step().unwrap();
        worst = worst.max((energy(&md) / e0 - 1.0).abs());
    }
    assert!(worst < 1e-4, "relative energy error {worst:e}");
    let drift = md.momentum() - p0;
    assert!(drift.length() < 1e-12, "momentum drift {drift:?}");
}
