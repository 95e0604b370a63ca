//! Cache compatibility: the keys of A's and D's steps are pinned to the
//! values computed on main before the states A', B, C and Z were added
//! (commit d191ebf, ENGINE_REVISION 7). A change here means every cached A
//! and D snapshot is orphaned and the reproduction's A and D bits may move:
//! only an engine revision bump may change them.

use isopack_prep::{step_key, Procedure, State};

/// Keys of the chain of `state`'s procedure for `n`, `max_time`, `seed`.
fn keys(state: State, n: usize, max_time: f64, seed: u64) -> Vec<String> {
    let procedure = Procedure::for_state(state, n, max_time).unwrap();
    let mut parent = None;
    procedure
        .steps
        .iter()
        .map(|step| {
            let key = step_key(parent, seed, step).unwrap();
            parent = Some(key);
            format!("{}-{key:016x}", step.name())
        })
        .collect()
}

#[test]
fn keys_of_a_and_d_are_those_of_main() {
    let pinned = [
        (
            State::A,
            4000,
            5000.0,
            1,
            ["gas-4555bc67e259d2d9", "compress-ac93aef1ee6ab3b7"],
        ),
        (
            State::A,
            256,
            2000.0,
            7,
            ["gas-6fe4218f2b94d7bc", "compress-b0c9d8684b4cd4f6"],
        ),
        (
            State::D,
            4000,
            5000.0,
            1,
            ["gas-f9468942537df915", "compress-c78dd3b53c91c5e0"],
        ),
        (
            State::D,
            256,
            2000.0,
            7,
            ["gas-35fde40fca9cbeca", "compress-bd13ed3b1637ea68"],
        ),
    ];
    for (state, n, max_time, seed, expected) in pinned {
        assert_eq!(keys(state, n, max_time, seed), expected, "{state} n = {n}");
    }
}

#[test]
fn b_and_c_chain_from_d_and_a_and_a_prime_shares_a_gas() {
    let (n, t, seed) = (4000, 5000.0, 1);
    let d = keys(State::D, n, t, seed);
    let b = keys(State::B, n, t, seed);
    assert_eq!(b[..2], d[..]);
    assert_eq!(b.len(), 4);
    let a = keys(State::A, n, t, seed);
    let c = keys(State::C, n, t, seed);
    assert_eq!(c[..2], a[..]);
    assert_eq!(c.len(), 4);
    let ap = keys(State::Ap, n, t, seed);
    assert_eq!(ap[0], a[0]);
    assert_ne!(ap[2], a[1], "A' compresses another input than A");
    let z = keys(State::Z, n, t, seed);
    assert_eq!(z[0], d[0]);
    assert_ne!(z[1], d[1]);
    // Every state's last key differs.
    let mut last: Vec<&String> = [&a, &ap, &b, &c, &d, &z]
        .iter()
        .map(|k| k.last().unwrap())
        .collect();
    last.sort();
    last.dedup();
    assert_eq!(last.len(), 6);
}
