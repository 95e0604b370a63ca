//! Energy and momentum conservation, determinism.

use crate::common::fcc_start;

/// 10⁶ collisions at Φ = 0.45, n = 4000: energy drifts by less than 1e-12
/// relative, momentum stays at round-off.
#[test]
fn constant_volume_conserves_energy_and_momentum() {
    let mut hs = fcc_start(10, 0.45, 11);
    let e0 = hs.kinetic_energy();
    let scale = (2.0 * e0).sqrt(); // |Σv| can reach √n·v_rms if broken
    assert!(hs.momentum().length() < 1e-12 * scale);
    let report = hs.run_collisions_per_bead(500.0).unwrap();
    assert_eq!(report.collisions, 1_000_000);
    let drift = (hs.kinetic_energy() - e0).abs() / e0;
    assert!(drift < 1e-12, "relative energy drift {drift:e}");
    let p = hs.momentum().length();
    assert!(p < 1e-11 * scale, "momentum {p:e}");
}

/// Same seed, same bits; another seed, another trajectory.
#[test]
fn runs_are_deterministic() {
    let run = |seed| {
        let mut hs = fcc_start(4, 0.5, seed);
        hs.run_collisions_per_bead(20.0).unwrap();
        hs.state()
    };
    let (a, b, c) = (run(3), run(3), run(4));
    assert_eq!(a, b);
    assert_ne!(a.positions, c.positions);
}
