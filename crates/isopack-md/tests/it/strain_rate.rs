//! The strain-rate cap of eq. 23 holds during a compression.

use isopack_core::Friction;
use isopack_md::{CellControl, Equilibrium, Md, MdParams, StressControl};

use crate::common::{glass, random_gas};

#[test]
fn inertia_number_never_exceeds_its_cap() {
    let material = glass(Friction::Coulomb(0.3), 0.98);
    let gas = random_gas(64, 0.3, 5, material);
    let i_max = 1e-3;
    let mut params = MdParams::new(material);
    // Under P = 4 the time unit is τ = 1/2 in units of √(m/(a·1)).
    params.cell = CellControl::Stress(StressControl {
        max_inertia_number: Some(i_max),
        ..StressControl::isotropic(4.0)
    });
    let mut md = Md::new(gas, params).unwrap();
    let criteria = Equilibrium {
        check_interval: 0.05,
        ..Equilibrium::paper()
    };
    let mut largest: f64 = 0.0;
    let mut phi = Vec::new();
    md.run(&criteria, 5.0, &mut |o| {
        largest = largest.max(o.inertia_number);
        phi.push(o.solid_fraction);
    })
    .unwrap();
    assert!(largest <= i_max * (1.0 + 1e-12), "I reached {largest}");
    assert!(
        largest >= i_max * (1.0 - 1e-12),
        "the cap never bound: I ≤ {largest}"
    );
    // Capped isotropic compression: Φ grows at most by the factor e^{3 I t/τ}.
    let bound = 0.3 * (3.0 * i_max * 5.0 * 2.0f64).exp();
    assert!(
        phi.iter().all(|&p| p <= bound * (1.0 + 1e-9)),
        "Φ beyond {bound}"
    );
}
