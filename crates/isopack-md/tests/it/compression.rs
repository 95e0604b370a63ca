//! A small frictionless packing compressed from a dilute random start
//! reaches the equilibrium criteria and is isostatic (Sec. III E 3).

use isopack_core::{Friction, Packing};
use isopack_md::{Equilibrium, Md, MdParams, RunOutcome};

use crate::common::{glass, random_gas};

/// Backbone coordination z*: beads with fewer than `min_contacts`
/// force-carrying contacts are removed repeatedly (rattlers, Sec. III E 1);
/// z* = 2 N_c / n over what remains.
fn backbone_coordination(packing: &Packing, min_contacts: usize) -> (f64, usize) {
    let n = packing.n();
    let mut alive = vec![true; n];
    loop {
        let mut degree = vec![0usize; n];
        for c in packing.contacts.iter().filter(|c| c.normal_force > 0.0) {
            let (i, j) = (c.i as usize, c.j as usize);
            if alive[i] && alive[j] {
                degree[i] += 1;
                degree[j] += 1;
            }
        }
        let removed: Vec<usize> = (0..n)
            .filter(|&b| alive[b] && degree[b] < min_contacts)
            .collect();
        if removed.is_empty() {
            let backbone = alive.iter().filter(|a| **a).count();
            let contacts: usize = degree.iter().sum::<usize>() / 2;
            return (2.0 * contacts as f64 / backbone as f64, n - backbone);
        }
        for b in removed {
            alive[b] = false;
        }
    }
}

#[test]
fn frictionless_compression_reaches_an_isostatic_equilibrium() {
    let material = glass(Friction::None, 0.98);
    let gas = random_gas(500, 0.35, 2024, material);
    let mut md = Md::new(gas, MdParams::new(material)).unwrap();
    let mut log = Vec::new();
    let report = md
        .run(&Equilibrium::paper(), 1000.0, &mut |o| log.push(*o))
        .unwrap();
    for o in log.iter().step_by(20) {
        println!("{o:?}");
    }
    println!("{report:?}");
    assert_eq!(report.outcome, RunOutcome::Equilibrium, "{report:?}");
    let packing = md.packing();
    let (z_star, rattlers) = backbone_coordination(&packing, 4);
    println!(
        "z* = {z_star}, rattlers {rattlers}, Φ = {}",
        packing.solid_fraction()
    );
    assert!((5.95..=6.25).contains(&z_star), "z* = {z_star}");
    let phi = packing.solid_fraction();
    assert!((0.62..0.66).contains(&phi), "Φ = {phi}");
}
