//! The one run-time detection of the workspace: which [`Level`]s this CPU
//! runs.

use crate::Level;

/// Whether this CPU has every feature the kernels of `level` are compiled
/// with ([`Level::Avx512`]: AVX-512F, BMI2, POPCNT, AVX2, FMA;
/// [`Level::Avx2`]: AVX2, FMA, POPCNT; [`Level::Portable`]: always). The
/// standard library caches the answers.
pub(crate) fn cpu_has(level: Level) -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::is_x86_feature_detected as has;
        let avx2 = || has!("avx2") && has!("fma") && has!("popcnt");
        match level {
            Level::Portable => true,
            Level::Avx2 => avx2(),
            Level::Avx512 => avx2() && has!("avx512f") && has!("bmi2"),
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        level == Level::Portable
    }
}
