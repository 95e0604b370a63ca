//! Dense reference computations for small networks: the rank of G from a
//! full SVD (k and h directly, eq. 19) and a basis of the floppy modes of
//! the checked matrix.

use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::svd::{svd, svd_scratch, ComputeSvdVectors};
use faer::{Mat, MatRef, Par};

use crate::assemble::{contact_stiffness, rigidity_matrix};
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
    let a = weighted_rigidity(net, params);
    let (singular_values, v) = singular_decomposition(a.as_ref(), true)?;
    let rank = count_above(&singular_values, relative_tolerance);
    let v = v.expect("requested");
    Ok(v.subcols(rank, net.dofs() - rank).to_owned())
}

/// `[K^{1/2} G; S^{1/2}]` as a dense matrix.
fn weighted_rigidity(net: &Network, params: &CheckParams) -> Mat<f64> {
    let g = rigidity_matrix(net).to_dense();
    let k = contact_stiffness(net).to_dense();
    let root_k = symmetric_root(k.as_ref());
    let kg = &root_k * &g;
    let imp = Impedances::new(net, params);
    let d = net.model.dofs_per_bead();
    let mut a = Mat::<f64>::zeros(net.rows() + imp.springs.len(), net.dofs());
    a.as_mut().subrows_mut(0, net.rows()).copy_from(&kg);
    for (r, s) in imp.springs.iter().enumerate() {
        for q in 0..d {
            a[(net.rows() + r, s.bead * d + q)] = s.stiffness.sqrt() * s.mode[q];
        }
    }
    a
}

/// Square root of a symmetric positive semi-definite (block diagonal) matrix
/// by eigendecomposition.
fn symmetric_root(k: MatRef<'_, f64>) -> Mat<f64> {
    if k.nrows() == 0 {
        return Mat::zeros(0, 0);
    }
    let eig = k
        .self_adjoint_eigen(faer::Side::Lower)
        .expect("eigendecomposition of a small symmetric block converges");
    let u = eig.U();
    let s = eig.S();
    let mut scaled = u.to_owned();
    for j in 0..scaled.ncols() {
        let root = s[j].max(0.0).sqrt();
        for i in 0..scaled.nrows() {
            scaled[(i, j)] *= root;
        }
    }
    &scaled * u.transpose()
}

/// Singular values (largest first) and, if asked, the full V.
fn singular_decomposition(
    a: MatRef<'_, f64>,
    want_v: bool,
) -> Result<(Vec<f64>, Option<Mat<f64>>), RigidityError> {
    let (m, n) = a.shape();
    if m.max(n) > DENSE_LIMIT {
        return Err(RigidityError::TooLargeForDense {
            what: "SVD",
            rows: m,
            cols: n,
            limit: DENSE_LIMIT,
        });
    }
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

/// Number of singular values above `tol · σ_max`.
fn count_above(singular_values: &[f64], tol: f64) -> usize {
    let largest = singular_values.iter().copied().fold(0.0, f64::max);
    singular_values
        .iter()
        .filter(|&&s| s > tol * largest)
        .count()
}
