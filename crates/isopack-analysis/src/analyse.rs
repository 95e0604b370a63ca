//! [`analyse`]: packing → backbone → metrics → rigidity, in one place.

use isopack_core::Packing;
use isopack_rigidity::CheckParams;
use isopack_structure::{Backbone, NetworkMetrics, Threshold};
use serde::Serialize;

use crate::{rigidity, AnalysisError, RigiditySummary};

/// How to analyse a packing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnalysisParams {
    /// Rule separating force-carrying contacts and backbone beads from
    /// rattlers; `None`: the paper's rule for the packing's friction
    /// ([`Threshold::paper`]: 4 contacts without friction, 2 with, forces
    /// above 1e-4 a²P).
    pub threshold: Option<Threshold>,
    /// Floppy-mode check of the backbone; `None` skips it (it is the costly
    /// part: a sparse Cholesky factorisation of K(1)).
    pub rigidity: Option<CheckParams>,
}

impl Default for AnalysisParams {
    /// The paper's analysis: its rattler rule and the rigidity check.
    fn default() -> Self {
        AnalysisParams {
            threshold: None,
            rigidity: Some(CheckParams::default()),
        }
    }
}

/// Everything measured on one packing.
#[derive(Debug, Clone, Serialize)]
pub struct Analysis {
    /// Backbone beads, rattlers and force-carrying contacts.
    #[serde(skip)]
    pub backbone: Backbone,
    /// Network metrics of definition I on the backbone.
    pub metrics: NetworkMetrics,
    /// The backbone's rigidity, when it was checked.
    pub rigidity: Option<RigiditySummary>,
}

/// Analyses `packing`: identifies its backbone, measures it and, when
/// `params.rigidity` is set, checks that it is rigid.
pub fn analyse(packing: &Packing, params: &AnalysisParams) -> Result<Analysis, AnalysisError> {
    let threshold = params
        .threshold
        .unwrap_or_else(|| Threshold::paper(packing.material.friction()));
    let backbone = Backbone::identify(packing, threshold)?;
    let metrics = NetworkMetrics::new(packing, &backbone)?;
    let rigidity = params
        .rigidity
        .map(|check| rigidity::check(packing, &backbone, check))
        .transpose()?;
    Ok(Analysis {
        backbone,
        metrics,
        rigidity,
    })
}
