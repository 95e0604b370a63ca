//! Checks of the input packing and parameters, and the thread pool.

use std::sync::Arc;

use isopack_core::Packing;
use rayon::{ThreadPool, ThreadPoolBuilder};

use crate::params::CellControl;
use crate::stress::CellDynamics;
use crate::{ExternalForce, MdError, MdParams};

/// What the parameters fix for `n` beads.
pub(super) struct Derived {
    /// 0 for frozen beads, 1 for mobile ones.
    pub mobility: Vec<f64>,
    /// Time step, in τ.
    pub dt: f64,
    /// The cell's equation of motion, for a stress-controlled cell.
    pub dynamics: Option<CellDynamics>,
}

/// The mobility, time step and cell dynamics `params` give `n` beads,
/// after checking the frozen mask and the external forces against `n`.
pub(super) fn derived(params: &MdParams, n: usize) -> Result<Derived, MdError> {
    let mobility = mobility(params, n)?;
    check_external_forces(&params.external_forces, n)?;
    let dt = params
        .time_step
        .resolve(&params.material, params.cell.reference_pressure())?;
    let dynamics = match &params.cell {
        CellControl::Fixed => None,
        CellControl::Stress(control) => Some(CellDynamics::new(control, n)),
    };
    Ok(Derived {
        mobility,
        dt,
        dynamics,
    })
}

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
fn check_external_forces(forces: &[ExternalForce], n: usize) -> Result<(), MdError> {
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
fn mobility(params: &MdParams, n: usize) -> Result<Vec<f64>, MdError> {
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
