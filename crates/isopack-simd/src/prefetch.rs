//! A cache hint: asks the CPU to bring a value's first cache line closer
//! while the caller does other work.

/// Hints that `value` will be read soon (into every cache level). No effect
/// on results; a no-op where the architecture has no prefetch instruction.
#[inline(always)]
#[allow(unsafe_code, reason = "the SSE prefetch intrinsic")]
pub fn prefetch<T>(value: &T) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: `prefetch` is SSE, part of every x86_64 CPU; it only hints
    // and cannot fault, and the address is that of a live reference.
    unsafe {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        _mm_prefetch::<_MM_HINT_T0>(std::ptr::from_ref(value).cast());
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = value;
}
