//! Checks of the input packing and parameters, and the thread pool.

use std::sync::Arc;

use glam::DVec3;
use isopack_core::Packing;
use rayon::{ThreadPool, ThreadPoolBuilder};

use crate::{ExternalForce, MdError, MdParams};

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

/// Checks that each external force acts on one of the `n` beads and is
/// finite.
pub(super) fn check_external_forces(forces: &[ExternalForce], n: usize) -> Result<(), MdError> {
    for f in forces {
        if f.bead as usize >= n {
            return Err(MdError::BeadIndex {
                field: "external_forces",
                bead: f.bead,
                n,
            });
        }
        if !f.force.is_finite() {
            return Err(MdError::Packing(format!(
                "external force on bead {} is not finite",
                f.bead
            )));
        }
    }
    Ok(())
}

/// Checks the packing and returns its number of beads.
pub(super) fn check_packing(packing: &Packing) -> Result<usize, MdError> {
    if packing.diameter != 1.0 {
        return Err(MdError::Packing(format!(
            "bead diameter is {}, the engine works in units of a (diameter 1)",
            packing.diameter
        )));
    }
    let beads = &packing.beads;
    if !beads.is_consistent() {
        return Err(MdError::Packing(
            "bead columns have different lengths".into(),
        ));
    }
    let n = beads.len();
    if n < 2 {
        return Err(MdError::Packing(format!("{n} beads: need at least 2")));
    }
    let finite = |v: &[DVec3]| v.iter().position(|x| !x.is_finite());
    for (name, column) in [
        ("s", &beads.s),
        ("vel", &beads.vel),
        ("omega", &beads.omega),
    ] {
        if let Some(b) = finite(column) {
            return Err(MdError::Packing(format!(
                "bead {b}: `{name}` is not finite"
            )));
        }
    }
    let sorted = packing
        .contacts
        .windows(2)
        .all(|w| (w[0].i, w[0].j) < (w[1].i, w[1].j));
    if let Some(c) = packing
        .contacts
        .iter()
        .find(|c| c.i >= c.j || c.j as usize >= n)
    {
        return Err(MdError::Packing(format!(
            "contact ({}, {}) needs i < j < n = {n}",
            c.i, c.j
        )));
    }
    if !sorted {
        return Err(MdError::Packing("contacts are not sorted by (i, j)".into()));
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
