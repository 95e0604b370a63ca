//! Same seed, same bits: two sample threads instead of one, and each SIMD
//! level forced through `ISOPACK_SIMD` (skipped with a message while this
//! build ignores the variable: an invalid level is then not refused).

use crate::common::{
    assert_same_as_reference, output, reference, reproduce, reproduce_on, scratch, succeed,
};

#[test]
fn two_sample_threads_give_the_reference_bits() {
    reference();
    let dir = scratch("threads-2");
    succeed(&mut reproduce_on(&dir, 2));
    assert_same_as_reference(&dir, "--threads 2");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn every_simd_level_gives_the_reference_bits() {
    reference();
    let probe = scratch("simd-probe");
    let bogus = output(reproduce(&probe).env("ISOPACK_SIMD", "no-such-level"));
    if bogus.status.success() {
        eprintln!("SKIPPED simd levels: ISOPACK_SIMD has no effect in this build");
        return;
    }
    for level in ["portable", "avx2", "avx512"] {
        let dir = scratch(&format!("simd-{level}"));
        let run = output(reproduce(&dir).env("ISOPACK_SIMD", level));
        if !run.status.success() {
            // A level the processor lacks must be refused, not emulated.
            let stderr = String::from_utf8_lossy(&run.stderr);
            assert!(stderr.contains(level), "{level}: {stderr}");
            eprintln!("simd {level}: not available here: {stderr}");
            continue;
        }
        assert_same_as_reference(&dir, &format!("ISOPACK_SIMD={level}"));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
