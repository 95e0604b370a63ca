//! End-to-end: each new procedure (A', B, C, Z) at n = 256 beside the state
//! it is compared with in the paper, same seed, to equilibrium. The bands are
//! wide (one small sample is not the paper's five of n = 4000) but each
//! separates the two states as the paper's tables do (Table IV and
//! Sec. III B 2, IV D 6):
//! - A' is denser than A (0.6422 vs 0.6370);
//! - C, A's packing shaken, has many more rattlers than A (13.3 % vs 1.3 %)
//!   and z* far below (4.56 vs 6.07);
//! - B, D's packing with µ = 0.02, is denser (0.627 vs 0.592) and better
//!   coordinated (z* 5.80 vs 4.55), with little friction mobilised
//!   (M1 = 0.016);
//! - Z, D with µ = ∞, has more divalent beads (x2 6.8 % vs 2.4 %) and a
//!   lower z* (4.07 vs 4.55).
//!
//! B and C start from D's and A's cached steps; the tests check that
//! through the `StepStarted` events and the files in the cache.

use std::path::{Path, PathBuf};

use isopack_core::Packing;
use isopack_prep::{Event, Pipeline, Procedure, State, StepOutcome};
use isopack_structure::NetworkMetrics;

const N: usize = 256;
const SEED: u64 = 11;
const MAX_TIME: f64 = 3000.0;

struct Built {
    packing: Packing,
    metrics: NetworkMetrics,
    /// Per step: read from the cache.
    cached: Vec<bool>,
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("isopack-states-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn build(cache: &Path, state: State) -> Built {
    let procedure = Procedure::for_state(state, N, MAX_TIME).unwrap();
    let mut cached = Vec::new();
    let (packing, records) = Pipeline::new(cache)
        .run(&procedure, SEED, &mut |e| {
            if let Event::StepStarted { cached: c, .. } = e {
                cached.push(c);
            }
        })
        .unwrap_or_else(|e| panic!("state {state}: {e}"));
    for r in &records {
        if let StepOutcome::Md {
            equilibrium,
            duration,
            ..
        } = r.outcome
        {
            assert!(
                equilibrium,
                "{state}: not in equilibrium after {duration} τ"
            );
        }
    }
    let (_, metrics) = NetworkMetrics::of_packing(&packing).unwrap();
    Built {
        packing,
        metrics,
        cached,
    }
}

fn z_star(b: &Built) -> f64 {
    b.metrics.z_star.expect("a backbone")
}

/// Builds `base`, then `derived` on top of it in the same cache: the
/// derived state reads the base's gas and compression from the cache and
/// runs its own two steps, so each of the base's steps is stored once.
fn base_and_derived(cache: &Path, base: State, derived: State) -> (Built, Built) {
    let first = build(cache, base);
    let second = build(cache, derived);
    assert_eq!(
        second.cached,
        [true, true, false, false],
        "{derived} on {base}"
    );
    let files = std::fs::read_dir(cache).unwrap().count();
    assert_eq!(files, 4, "{base}'s two steps are stored once");
    (first, second)
}

#[test]
fn frictional_family_b_and_z_against_d() {
    let cache = scratch("frictional");
    let (d, b) = base_and_derived(&cache, State::D, State::B);
    let z = build(&cache, State::Z);
    assert_eq!(z.cached, [true, false], "Z grows from D's gas");
    std::fs::remove_dir_all(&cache).unwrap();

    let phi = |s: &Built| s.packing.solid_fraction();
    assert!((0.575..0.61).contains(&phi(&d)), "Φ(D) = {}", phi(&d));
    assert!(
        phi(&b) > phi(&d) + 0.015,
        "Φ: B {} vs D {}",
        phi(&b),
        phi(&d)
    );
    assert!(
        z_star(&b) > z_star(&d) + 0.7,
        "z*: B {} vs D {}",
        z_star(&b),
        z_star(&d)
    );
    let m1 = b.metrics.forces.m1.unwrap();
    // Coulomb bounds M1 by µ = 0.02; the paper's B mobilises most of it.
    assert!(
        m1 > 0.008 && m1 <= 0.02 + 1e-12,
        "B's friction mobilisation M1 = {m1}"
    );
    assert!(b.metrics.x0 < 0.06, "x0(B) = {}", b.metrics.x0);

    assert!((0.575..0.61).contains(&phi(&z)), "Φ(Z) = {}", phi(&z));
    assert!(
        z.metrics.x2 > d.metrics.x2,
        "x2: Z {} vs D {}",
        z.metrics.x2,
        d.metrics.x2
    );
    assert!(
        z_star(&z) < z_star(&d),
        "z*: Z {} vs D {}",
        z_star(&z),
        z_star(&d)
    );
    assert!(
        z_star(&z) > 3.8,
        "z*(Z) = {} (isostatic µ = ∞ limit: 4)",
        z_star(&z)
    );
}

#[test]
fn frictionless_family_a_prime_and_c_against_a() {
    let cache = scratch("frictionless");
    let (a, c) = base_and_derived(&cache, State::A, State::C);
    let ap = build(&cache, State::Ap);
    assert_eq!(ap.cached, [true, false, false], "A' grows from A's gas");
    std::fs::remove_dir_all(&cache).unwrap();

    let phi = |s: &Built| s.packing.solid_fraction();
    assert!(phi(&ap) > phi(&a), "Φ: A' {} vs A {}", phi(&ap), phi(&a));
    assert!(
        ap.metrics.x2 == 0.0 && z_star(&ap) > 5.8,
        "A' is frictionless, z* ≈ 6"
    );

    assert!(
        c.metrics.x0 > a.metrics.x0 + 0.05,
        "x0: C {} vs A {}",
        c.metrics.x0,
        a.metrics.x0
    );
    assert!(
        z_star(&c) < z_star(&a) - 1.0,
        "z*: C {} vs A {}",
        z_star(&c),
        z_star(&a)
    );
    assert!((0.62..0.645).contains(&phi(&c)), "Φ(C) = {}", phi(&c));
    assert!(
        c.metrics.x2 > 0.0 || c.metrics.forces.m1.unwrap() > 0.05,
        "C is frictional"
    );
}
