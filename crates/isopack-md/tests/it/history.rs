//! Tangential histories survive neighbour-list rebuilds and packing
//! round-trips; a lower µ takes effect at once.

use isopack_core::{Friction, Packing};
use isopack_md::{CellControl, Md, MdParams};

use crate::common::{dense_frictional, glass, stir};

fn params(skin: f64, zeta: f64) -> MdParams {
    let mut params = MdParams::new(glass(Friction::Coulomb(0.3), zeta));
    params.cell = CellControl::Fixed;
    params.skin = skin;
    params
}

fn run(packing: Packing, params: MdParams, steps: usize) -> Packing {
    let mut md = Md::new(packing, params).unwrap();
    for _ in 0..steps {
        md.step().unwrap();
    }
    md.packing()
}

/// Largest difference in tangential force over the contacts of both.
fn tangential_gap(a: &Packing, b: &Packing) -> f64 {
    assert_eq!(a.contacts.len(), b.contacts.len());
    a.contacts
        .iter()
        .zip(&b.contacts)
        .map(|(x, y)| {
            assert_eq!((x.i, x.j), (y.i, y.j));
            (x.tangential - y.tangential).length()
        })
        .fold(0.0, f64::max)
}

fn stirred() -> Packing {
    let mut packing = dense_frictional().clone();
    stir(&mut packing, 0.05, 0.1, 21);
    packing
}

#[test]
fn results_do_not_depend_on_how_often_the_list_is_rebuilt() {
    // A thin skin rebuilds every few steps, a thick one rarely: if histories
    // were lost at a rebuild, tangential forces would differ at O(µN).
    let thin = run(stirred(), params(0.002, 0.98), 300);
    let thick = run(stirred(), params(0.4, 0.98), 300);
    let t_max = thick
        .contacts
        .iter()
        .map(|c| c.tangential.length())
        .fold(0.0, f64::max);
    assert!(t_max > 1e-3);
    assert!(tangential_gap(&thin, &thick) < 1e-8 * t_max);
}

#[test]
fn a_run_resumed_from_its_packing_continues_the_same_trajectory() {
    // Without viscosity the forces at a step boundary depend on positions
    // and histories only, which the packing carries.
    let whole = run(stirred(), params(0.1, 0.0), 400);
    let half = run(stirred(), params(0.1, 0.0), 200);
    let resumed = run(half, params(0.1, 0.0), 200);
    let t_max = whole
        .contacts
        .iter()
        .map(|c| c.tangential.length())
        .fold(0.0, f64::max);
    assert!(tangential_gap(&whole, &resumed) < 1e-8 * t_max);
    for (a, b) in whole.beads.vel.iter().zip(&resumed.beads.vel) {
        assert!((*a - *b).length() < 1e-9);
    }
}

#[test]
fn lowering_friction_caps_every_tangential_force() {
    let mu = 0.02;
    let lower = glass(Friction::Coulomb(mu), 0.98);
    let capped = |out: &Packing| {
        assert_eq!(out.material.friction(), Friction::Coulomb(mu));
        assert!(out.contacts.iter().any(|c| c.tangential.length() > 0.0));
        for c in &out.contacts {
            assert!(c.tangential.length() <= mu * c.normal_force * (1.0 + 1e-12));
        }
    };
    // Mid-run (procedure B lowers µ on a running engine)...
    let mut md = Md::new(stirred(), params(0.1, 0.98)).unwrap();
    md.set_material(lower).unwrap();
    md.step().unwrap();
    capped(&md.packing());
    // ... or on resuming a packing made with µ = 0.3, before any step.
    let mut resumed = params(0.1, 0.98);
    resumed.material = lower;
    let made_with_03 = run(stirred(), params(0.1, 0.98), 10);
    capped(&Md::new(made_with_03, resumed).unwrap().packing());
}
