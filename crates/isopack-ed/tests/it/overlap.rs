//! No pair ever closer than σ(1 − 1e-12), at constant volume and during LS.

use isopack_ed::LsParams;
use proptest::prelude::*;

use crate::common::{fcc_start, min_pair_distance};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// Densities 0.1–0.6, batches of events, brute-force check after each.
    #[test]
    fn constant_volume_never_overlaps(seed in 0u64..1000, phi in 0.1..0.6f64) {
        let mut hs = fcc_start(3, phi, seed);
        for _ in 0..10 {
            hs.run_collisions_per_bead(3.0).unwrap();
            let st = hs.state();
            let d = min_pair_distance(&st);
            prop_assert!(d >= st.diameter * (1.0 - 1e-12), "Φ = {phi}: d = {d}");
        }
    }

    /// LS from Φ = 0.45 up to 0.63 (or jamming), checked at Φ steps.
    #[test]
    fn ls_never_overlaps(seed in 0u64..1000) {
        let mut hs = fcc_start(4, 0.45, seed);
        hs.run_collisions_per_bead(10.0).unwrap();
        for target in [0.5, 0.55, 0.58, 0.6, 0.61, 0.62, 0.63] {
            let params = LsParams {
                growth_rate: 0.03,
                target_solid_fraction: target,
                ..LsParams::default()
            };
            if hs.solid_fraction() >= target {
                break;
            }
            let report = hs.ls_compress(&params).unwrap();
            let st = hs.state();
            let d = min_pair_distance(&st);
            prop_assert!(d >= st.diameter * (1.0 - 1e-12), "Φ = {}: d/σ = {}", st.solid_fraction(), d / st.diameter);
            if report.jammed {
                break;
            }
        }
    }
}
