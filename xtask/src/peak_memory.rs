//! Peak resident memory of this process (Linux's `VmHWM`), resettable so
//! that each case of a benchmark reports its own peak.

use anyhow::Context;

/// Resets the high-water mark to the current resident set (writing `5` to
/// `/proc/self/clear_refs`, Linux ≥ 4.0), so the next [`peak_bytes`]
/// covers only what runs after this call.
pub fn reset() -> anyhow::Result<()> {
    std::fs::write("/proc/self/clear_refs", "5")
        .context("resetting the peak resident set via /proc/self/clear_refs (Linux only)")
}

/// Peak resident set of this process since start or the last [`reset`],
/// in bytes (`VmHWM` of `/proc/self/status`).
pub fn peak_bytes() -> anyhow::Result<u64> {
    let status = std::fs::read_to_string("/proc/self/status")
        .context("reading /proc/self/status (Linux only)")?;
    let line = status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .context("no VmHWM line in /proc/self/status")?;
    let kib: u64 = line
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .with_context(|| format!("parsing VmHWM `{}`", line.trim()))?;
    Ok(kib * 1024)
}
