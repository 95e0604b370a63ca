//! Frozen beads and external forces (treatment II of rattlers).

use isopack_core::{Cell, DVec3, Friction};
use isopack_md::{CellControl, ExternalForce, Md, MdParams, TimeStep};

use crate::common::{dense_frictional, glass, random_gas, stir};

#[test]
fn frozen_beads_keep_their_place_while_others_move() {
    let mut packing = dense_frictional().clone();
    stir(&mut packing, 0.01, 0.01, 9);
    let frozen: Vec<bool> = (0..packing.n()).map(|b| b % 3 == 0).collect();
    let mut params = MdParams::new(glass(Friction::Coulomb(0.3), 0.98));
    params.cell = CellControl::Fixed;
    params.frozen = frozen.clone();
    let before = packing.beads.s.clone();
    let mut md = Md::new(packing, params).unwrap();
    for _ in 0..200 {
        md.step().unwrap();
    }
    let after = md.packing();
    for (b, &f) in frozen.iter().enumerate() {
        let moved = (after.beads.s[b] - before[b]).length();
        if f {
            assert_eq!(moved, 0.0, "frozen bead {b} moved");
            assert_eq!(after.beads.omega[b], DVec3::ZERO);
        } else {
            assert!(moved > 0.0, "mobile bead {b} did not move");
        }
    }
}

#[test]
fn a_constant_external_force_accelerates_a_free_bead_exactly() {
    // Velocity Verlet integrates a constant force exactly: x = x0 + F t²/2.
    let mut packing = random_gas(2, 0.001, 1, glass(Friction::None, 0.98));
    packing.cell = Cell::cubic(30.0).unwrap();
    packing.beads.s = vec![DVec3::splat(0.25), DVec3::splat(0.75)];
    let force = DVec3::new(1e-3, -2e-3, 5e-4);
    let mut params = MdParams::new(packing.material);
    params.cell = CellControl::Fixed;
    params.time_step = TimeStep::Fixed(0.01);
    params.external_forces = vec![ExternalForce { bead: 1, force }];
    let mut md = Md::new(packing.clone(), params).unwrap();
    for _ in 0..1000 {
        md.step().unwrap();
    }
    let t = md.time();
    let out = md.packing();
    let moved = out.cell.separation(packing.beads.s[1], out.beads.s[1]);
    assert!((moved - 0.5 * force * t * t).length() < 1e-10, "{moved}");
    assert!((out.beads.vel[1] - force * t).length() < 1e-12);
    assert_eq!(out.beads.s[0], packing.beads.s[0]);
}
