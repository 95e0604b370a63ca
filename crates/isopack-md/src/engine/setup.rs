//! Checks of the input packing and parameters, and the thread pool.

use std::sync::Arc;

use isopack_core::Packing;
use rayon::{ThreadPool, ThreadPoolBuilder};

use crate::{MdError, MdParams};

/// A pool of `threads` threads, or none for one thread.
pub(super) fn thread_pool(threads: usize) -> Result<Option<Arc<ThreadPool>>, MdError> {
    if threads <= 1 {
        return Ok(None);
    }
    ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map(|pool| Some(Arc::new(pool)))
        .map_err(|e| MdError::Threads {
            threads,
            reason: e.to_string(),
        })
}

pub(super) fn bead_index(field: &'static str, bead: u32, n: usize) -> MdError {
    MdError::BeadIndex { field, bead, n }
}

/// Checks the packing's contract ([`Packing::validate`]) and the engine's
/// own condition (at least 2 beads); returns the number of beads.
pub(super) fn check_packing(packing: &Packing) -> Result<usize, MdError> {
    packing
        .validate()
        .map_err(|e| MdError::Packing(e.to_string()))?;
    let n = packing.n();
    if n < 2 {
        return Err(MdError::Packing(format!("{n} beads: need at least 2")));
    }
    Ok(n)
}

/// 0 for frozen beads, 1 for mobile ones.
pub(super) fn mobility(params: &MdParams, n: usize) -> Result<Vec<f64>, MdError> {
    match params.frozen.len() {
        0 => Ok(vec![1.0; n]),
        len if len == n => Ok(params
            .frozen
            .iter()
            .map(|&f| if f { 0.0 } else { 1.0 })
            .collect()),
        len => Err(MdError::Packing(format!(
            "frozen mask has {len} entries for {n} beads"
        ))),
    }
}
