//! The choice of a level: detection, the forced levels of `ISOPACK_SIMD`
//! and their errors, checked against `std`'s own feature detection.

use isopack_simd::{Avx2, Avx512, Level, Simd, SimdError};
use proptest::prelude::*;

/// What `std` says about this CPU, feature by feature.
fn std_has(level: Level) -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::is_x86_feature_detected as has;
        let avx2 = has!("avx2") && has!("fma") && has!("popcnt");
        match level {
            Level::Portable => true,
            Level::Avx2 => avx2,
            Level::Avx512 => avx2 && has!("avx512f") && has!("bmi2"),
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        level == Level::Portable
    }
}

#[test]
fn tokens_exist_exactly_where_the_cpu_has_the_features() {
    assert_eq!(Avx2::try_new().is_some(), std_has(Level::Avx2));
    assert_eq!(Avx512::try_new().is_some(), std_has(Level::Avx512));
    for level in Level::ALL {
        let simd = Simd::at(level);
        assert_eq!(simd.is_some(), std_has(level), "{level}");
        assert!(simd.is_none_or(|s| s.level() == level));
    }
    let best = Level::best();
    assert!(std_has(best) && Level::ALL.iter().all(|&l| l <= best || !std_has(l)));
    assert_eq!(Simd::best().level(), best);
    assert_eq!(Level::available().last(), Some(best));
    let each: Vec<Level> = Simd::each_available()
        .into_iter()
        .map(Simd::level)
        .collect();
    let has: Vec<Level> = Level::ALL.into_iter().filter(|&l| std_has(l)).collect();
    assert_eq!(each, has);
    let missing: Vec<Level> = Level::missing().collect();
    assert_eq!(
        missing,
        Level::ALL
            .into_iter()
            .filter(|&l| !std_has(l))
            .collect::<Vec<_>>()
    );
}

#[test]
fn unset_or_empty_gives_the_best_level() {
    for best in Level::ALL {
        assert_eq!(Level::resolve(None, best), Ok(best));
        assert_eq!(Level::resolve(Some(""), best), Ok(best));
    }
}

/// Where the CPU lacks a level (simulated by a lower `best`), asking for it
/// is an error that names both levels, and the portable path is always
/// granted.
#[test]
fn a_level_the_cpu_lacks_is_refused() {
    let err = Level::resolve(Some("avx512"), Level::Avx2).unwrap_err();
    assert_eq!(
        err,
        SimdError::Unsupported {
            requested: Level::Avx512,
            best: Level::Avx2
        }
    );
    let message = err.to_string();
    assert!(
        message.contains("ISOPACK_SIMD=avx512") && message.contains("avx2"),
        "{message}"
    );
    assert_eq!(
        Level::resolve(Some("portable"), Level::Portable),
        Ok(Level::Portable)
    );
}

#[test]
fn an_unknown_name_is_refused_with_the_valid_ones() {
    let err = Level::resolve(Some("AVX512"), Level::Avx512).unwrap_err();
    let message = err.to_string();
    assert!(message.contains("\"AVX512\"") && message.contains("portable, avx2 or avx512"));
}

proptest! {
    /// Every request is granted exactly when it names a level no higher
    /// than the best one, and then gives that level.
    #[test]
    fn a_request_is_granted_iff_it_names_a_level_at_most_the_best(
        request in "[a-z0-9]{0,8}",
        best in 0usize..3,
    ) {
        let best = Level::ALL[best];
        let named = Level::ALL.into_iter().find(|l| l.name() == request);
        match Level::resolve(Some(&request), best) {
            Ok(level) if request.is_empty() => prop_assert_eq!(level, best),
            Ok(level) => prop_assert!(named == Some(level) && level <= best),
            Err(SimdError::Unknown { value }) => prop_assert!(named.is_none() && value == request),
            Err(SimdError::Unsupported { requested, .. }) => {
                prop_assert!(named == Some(requested) && requested > best)
            }
        }
    }
}
