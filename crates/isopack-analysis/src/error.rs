//! Errors of the analysis stage: each names the stage that failed.

use isopack_rigidity::RigidityError;
use isopack_structure::StructureError;

/// Why a packing could not be analysed.
#[derive(Debug, thiserror::Error)]
pub enum AnalysisError {
    /// Backbone identification or network metrics failed.
    #[error("network metrics")]
    Structure(#[from] StructureError),
    /// The rigidity check could not be run (not: the backbone is floppy,
    /// which is a result, see [`crate::RigiditySummary::rigid`]).
    #[error("rigidity check")]
    Rigidity(#[from] RigidityError),
}
