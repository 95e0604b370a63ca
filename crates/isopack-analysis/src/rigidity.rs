//! The backbone's floppy-mode check and degrees of indeterminacy (Sec. II C,
//! IV D 2–3, eqs. 19, 34, 35), summarised for tables.

use isopack_contact::HertzMindlin;
use isopack_core::Packing;
use isopack_rigidity::{
    CheckParams, ContactModel, Network, RigidityChecker, RigidityError, Selection, Verdict,
};
use isopack_structure::Backbone;
use serde::Serialize;

/// What the rigidity check says of one backbone.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RigiditySummary {
    /// K(1) with the trivial and divalent-rolling mechanisms impeded is
    /// positive definite.
    pub rigid: bool,
    /// Bead of the failing pivot, when not rigid.
    pub failing_bead: Option<u32>,
    /// Degrees of freedom N*_f of the backbone.
    pub dofs: usize,
    /// Mechanisms k (3 translations + divalent rollings), when rigid.
    pub k: Option<usize>,
    /// Self-stress states h = 3Nc + k − N*_f (eq. 19), when rigid.
    pub h: Option<usize>,
    /// h / N*_f (paper: 0.141 in D, eq. 34).
    pub h_per_dof: Option<f64>,
    /// z0 of eq. 35 (paper: 3.54 in D).
    pub z0: Option<f64>,
    /// z** of eq. 34.
    pub z_star_star: Option<f64>,
    /// Nonzeros of the Cholesky factor.
    pub nnz_l: usize,
}

/// Runs the check on the force-carrying backbone of `packing`.
pub(crate) fn check(
    packing: &Packing,
    backbone: &Backbone,
    params: CheckParams,
) -> Result<RigiditySummary, RigidityError> {
    let law = HertzMindlin::new(&packing.material);
    let selection = Selection::backbone(&backbone.in_backbone, ContactModel::of(&law))
        .keep_contacts(&backbone.contacts, packing.contacts.len())?;
    let net = Network::new(packing, &law, &selection)?;
    let report = RigidityChecker::new(params)?.check(&net)?;
    let counts = report.indeterminacy(&net);
    Ok(RigiditySummary {
        rigid: report.is_rigid(),
        failing_bead: match report.verdict {
            Verdict::Floppy { dof, .. } => dof.bead(),
            Verdict::PositiveDefinite => None,
        },
        dofs: report.dofs,
        k: report.mechanisms(),
        h: report.self_stresses(),
        h_per_dof: counts.as_ref().map(|c| c.h_per_dof()),
        z0: counts.as_ref().map(|c| c.z0()),
        z_star_star: counts.as_ref().map(|c| c.z_star_star()),
        nnz_l: report.nnz_l,
    })
}
