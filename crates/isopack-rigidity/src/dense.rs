//! Dense reference computations for small networks: the rank of G from a
//! full SVD (k and h directly, eq. 19) and a basis of the floppy modes of
//! the checked matrix.

use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::svd::{svd, svd_scratch, ComputeSvdVectors};
use faer::{Mat, MatRef, Par};

use crate::assemble::rigidity_matrix;
use crate::blocks::{self, LocalDofs};
use crate::impede::{CheckParams, Impedances};
use crate::network::Network;
use crate::RigidityError;

/// Largest matrix dimension the dense routines accept.
pub const DENSE_LIMIT: usize = 4000;

/// Default relative tolerance on singular values: σ ≤ tol·σ_max is zero.
pub const DEFAULT_RANK_TOLERANCE: f64 = 1e-9;

/// Rank of G and the indeterminacies it implies.
#[derive(Debug, Clone, PartialEq)]
pub struct DenseRank {
    /// rank G.
    pub rank: usize,
    /// Degrees of freedom Nf (columns of G).
    pub dofs: usize,
    /// Rows of G (3Nc or Nc).
    pub rows: usize,
    /// k = Nf − rank G (mechanisms, trivial ones included).
    pub mechanisms: usize,
    /// h = rows − rank G (states of self-stress).
    pub self_stresses: usize,
    /// Singular values of G, largest first.
    pub singular_values: Vec<f64>,
}

/// Rank of G by dense SVD, with zero singular values below
/// `relative_tolerance · σ_max`.
pub fn dense_rank(net: &Network, relative_tolerance: f64) -> Result<DenseRank, RigidityError> {
    ensure_small(net.rows(), net.dofs())?;
    let g = rigidity_matrix(net).to_dense();
    let (singular_values, _) = singular_decomposition(g.as_ref(), false)?;
    let rank = count_above(&singular_values, relative_tolerance);
    Ok(DenseRank {
        rank,
        dofs: net.dofs(),
        rows: net.rows(),
        mechanisms: net.dofs() - rank,
        self_stresses: net.rows() - rank,
        singular_values,
    })
}

/// Orthonormal basis (columns, over U) of the floppy modes left after the
/// check's impeding springs: the kernel of `[K^{1/2} G; S^{1/2}]`, i.e. of
/// the matrix the Cholesky check factors. Empty exactly when that matrix is
/// positive definite.
pub fn floppy_modes(
    net: &Network,
    params: &CheckParams,
    relative_tolerance: f64,
) -> Result<Mat<f64>, RigidityError> {
    params.validate()?;
    ensure_small(net.rows(), net.dofs())?;
    let a = weighted_rigidity(net, params);
    let (singular_values, v) = singular_decomposition(a.as_ref(), true)?;
    let rank = count_above(&singular_values, relative_tolerance);
    let v = v.expect("requested");
    Ok(v.subcols(rank, net.dofs() - rank).to_owned())
}

/// `[K^{1/2} G; S^{1/2}]` as a dense matrix, built contact by contact.
fn weighted_rigidity(net: &Network, params: &CheckParams) -> Mat<f64> {
    let imp = Impedances::new(net, params);
    let rows = net.model.rows_per_contact();
    let d = net.model.dofs_per_bead();
    let mut a = Mat::<f64>::zeros(net.rows() + imp.springs.len(), net.dofs());
    for (k, c) in net.contacts.iter().enumerate() {
        let local = LocalDofs::of(net, c);
        let w = blocks::weighted_jacobian(c, net.model, local.width);
        for (r, w_row) in w.iter().enumerate().take(rows) {
            for (col, global) in local.global[..local.width].iter().enumerate() {
                if let Some(g) = global {
                    a[(k * rows + r, *g)] = w_row[col];
                }
            }
        }
    }
    for (r, s) in imp.springs.iter().enumerate() {
        for q in 0..d {
            a[(net.rows() + r, s.bead * d + q)] = s.stiffness.sqrt() * s.mode[q];
        }
    }
    a
}

/// Singular values (largest first) and, if asked, the full V.
fn singular_decomposition(
    a: MatRef<'_, f64>,
    want_v: bool,
) -> Result<(Vec<f64>, Option<Mat<f64>>), RigidityError> {
    let (m, n) = a.shape();
    let size = m.min(n);
    let mut s = Diag::<f64>::zeros(size);
    let mut v = want_v.then(|| Mat::<f64>::zeros(n, n));
    let v_mode = if want_v {
        ComputeSvdVectors::Full
    } else {
        ComputeSvdVectors::No
    };
    let par = Par::Seq;
    let mut buffer = MemBuffer::new(svd_scratch::<f64>(
        m,
        n,
        ComputeSvdVectors::No,
        v_mode,
        par,
        Default::default(),
    ));
    svd(
        a,
        s.as_mut(),
        None,
        v.as_mut().map(|v| v.as_mut()),
        par,
        MemStack::new(&mut buffer),
        Default::default(),
    )
    .map_err(|e| RigidityError::LinearAlgebra {
        stage: "SVD",
        detail: format!("{e:?}"),
    })?;
    let values: Vec<f64> = (0..size).map(|i| s[i]).collect();
    Ok((values, v))
}

/// Refuses matrices beyond [`DENSE_LIMIT`] before anything is allocated.
fn ensure_small(rows: usize, cols: usize) -> Result<(), RigidityError> {
    if rows.max(cols) > DENSE_LIMIT {
        return Err(RigidityError::TooLargeForDense {
            what: "SVD",
            rows,
            cols,
            limit: DENSE_LIMIT,
        });
    }
    Ok(())
}

/// Number of singular values above `tol · σ_max`.
fn count_above(singular_values: &[f64], tol: f64) -> usize {
    let largest = singular_values.iter().copied().fold(0.0, f64::max);
    singular_values
        .iter()
        .filter(|&&s| s > tol * largest)
        .count()
}
