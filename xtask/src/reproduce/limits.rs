//! Checks of the numeric options of `reproduce-table-iv` before any work
//! (the run options' own checks: [`crate::run::RunArgs::check`]): each bad
//! value is an error naming the option, never a clamp.

use anyhow::bail;

use super::ReproduceArgs;
/// Largest C dilation λ: Φ drops by λ³, so 2 already starts C from a gas
/// of Φ ≈ 0.08 (the paper: 1.005 and 1.01).
const MAX_DILATION: f64 = 2.0;
/// Longest C mixing, in collisions per bead (the paper: 50).
const MAX_MIXING: f64 = 1e6;

/// Checks the run options, `--c-dilation` and `--c-collisions` (the C
/// options even when C is not built).
pub fn check(args: &ReproduceArgs) -> anyhow::Result<()> {
    args.run.check()?;
    if !(1.0..=MAX_DILATION).contains(&args.c_dilation) {
        bail!(
            "--c-dilation {}: must lie in [1, {MAX_DILATION}]",
            args.c_dilation
        );
    }
    if !(0.0..=MAX_MIXING).contains(&args.c_collisions) {
        bail!(
            "--c-collisions {}: must lie in [0, {MAX_MIXING:e}] (collisions per bead)",
            args.c_collisions
        );
    }
    Ok(())
}
