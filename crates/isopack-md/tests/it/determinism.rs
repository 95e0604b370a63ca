//! Same input, same bits; the thread count changes round-off only.

use isopack_core::{Friction, Packing};
use isopack_md::{Md, MdParams};

use crate::common::{compressed, dense_frictional, glass, stir};

fn advance(threads: usize, steps: usize) -> Packing {
    let mut start = dense_frictional().clone();
    stir(&mut start, 0.02, 0.05, 1);
    let mut params = MdParams::new(glass(Friction::Coulomb(0.3), 0.98));
    params.threads = threads;
    let mut md = Md::new(start, params).unwrap();
    for _ in 0..steps {
        md.step().unwrap();
    }
    md.packing()
}

#[test]
fn a_run_repeated_gives_the_same_bits() {
    let a = compressed(64, 3, Friction::Coulomb(0.3), 2.0);
    let b = compressed(64, 3, Friction::Coulomb(0.3), 2.0);
    assert_eq!(a, b);
    assert_eq!(advance(2, 50), advance(2, 50));
}

#[test]
fn two_threads_agree_with_one_to_round_off() {
    let (one, two) = (advance(1, 50), advance(2, 50));
    assert_eq!(one.contacts.len(), two.contacts.len());
    for (a, b) in one.beads.force.iter().zip(&two.beads.force) {
        assert!((*a - *b).length() < 1e-9, "{a} vs {b}");
    }
    for (a, b) in one.contacts.iter().zip(&two.contacts) {
        assert!((a.tangential - b.tangential).length() < 1e-9);
    }
}
