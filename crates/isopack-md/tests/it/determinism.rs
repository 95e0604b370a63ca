//! Same input, same bits; the thread count changes round-off only.

use isopack_core::{Friction, Packing};
use isopack_md::{Equilibrium, Md, MdParams};

use crate::common::{compressed, dense_frictional, glass, random_gas, stir};

/// `steps` steps on `threads` threads from the dense packing stirred at
/// speeds up to `v` (a/τ); the packing and the list builds of the run.
fn advance(threads: usize, steps: usize, v: f64) -> (Packing, u64) {
    let mut start = dense_frictional().clone();
    stir(&mut start, v, 0.05, 1);
    let mut params = MdParams::new(glass(Friction::Coulomb(0.3), 0.98));
    params.threads = threads;
    let mut md = Md::new(start, params).unwrap();
    for _ in 0..steps {
        md.step().unwrap();
    }
    (md.packing(), md.list_builds())
}

#[test]
fn a_run_repeated_gives_the_same_bits() {
    let a = compressed(64, 3, Friction::Coulomb(0.3), 2.0);
    let b = compressed(64, 3, Friction::Coulomb(0.3), 2.0);
    assert_eq!(a, b);
    // 128 beads on 3 threads: per-bead chunks of 48, 48 and 32; stirred
    // hard enough to rebuild the list (where chaos would amplify any
    // scheduling-dependent round-off).
    for threads in [2, 3] {
        let (run, builds) = advance(threads, 600, 1.0);
        assert!(builds >= 3, "{builds} list builds: the run rebuilds");
        assert_eq!(run, advance(threads, 600, 1.0).0, "{threads} threads");
    }
}

#[test]
fn more_threads_agree_with_one_to_round_off() {
    let one = advance(1, 50, 0.02).0;
    for two in [advance(2, 50, 0.02).0, advance(3, 50, 0.02).0] {
        assert_eq!(one.contacts.len(), two.contacts.len());
        for (a, b) in one.beads.force.iter().zip(&two.beads.force) {
            assert!((*a - *b).length() < 1e-9, "{a} vs {b}");
        }
        for (a, b) in one.contacts.iter().zip(&two.contacts) {
            assert!((a.tangential - b.tangential).length() < 1e-9);
        }
    }
}

/// A run fuses the last half-kick of each step with the first of the next
/// (one pass over the beads instead of two): it must give the bits of
/// taking the same steps one at a time. A stress-controlled, frictional
/// compression from a gas, long enough for contacts to form and the list
/// to be rebuilt, on 1 and 2 threads; never-met criteria and no stall
/// quench, so both sides take the same steps.
#[test]
fn a_run_gives_the_bits_of_single_steps() {
    let criteria = Equilibrium {
        max_kinetic_energy_per_bead: 1e-300,
        check_interval: 0.7,
        stall_window: 1e9,
        ..Equilibrium::paper()
    };
    for threads in [1, 2] {
        let material = glass(Friction::Coulomb(0.3), 0.5);
        let mut params = MdParams::new(material);
        params.threads = threads;
        let gas = random_gas(160, 0.3, 5, material);
        let mut run = Md::new(gas.clone(), params.clone()).unwrap();
        let report = run.run(&criteria, 6.0, &mut |_| {}).unwrap();
        let mut single = Md::new(gas, params).unwrap();
        for _ in 0..report.steps {
            single.step().unwrap();
        }
        assert!(run.list_builds() >= 5, "{} list builds", run.list_builds());
        assert!(report.last.contacts > 0, "no contacts formed");
        assert_eq!(run.packing(), single.packing(), "{threads} threads");
        assert_eq!(run.cell_rate(), single.cell_rate(), "{threads} threads");
        assert_eq!(run.list_builds(), single.list_builds());
    }
}
