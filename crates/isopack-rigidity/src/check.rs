//! The floppy-mode check (Sec. III B 2, IV D 2): is K(1), with the trivial
//! and divalent-rolling mechanisms impeded, positive definite? Answered by
//! faer's sparse supernodal Cholesky on an AMD ordering, without any
//! regularisation; the symbolic factorisation is kept and reused while the
//! sparsity pattern does not change.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::{LltError, LltRegularization};
use faer::sparse::linalg::cholesky::supernodal::SupernodalLltRef;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, SymbolicCholesky, SymbolicCholeskyRaw,
    SymmetricOrdering,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Par, Side};

use crate::assemble::StiffnessPattern;
use crate::counts::Indeterminacy;
use crate::impede::{CheckParams, Impedances};
use crate::network::{Dof, Network};
use crate::RigidityError;

/// Outcome of the check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Verdict {
    /// Every pivot is positive (above the stated tolerance): no mechanism
    /// besides the impeded ones.
    PositiveDefinite,
    /// A pivot failed: the degree of freedom it belongs to lies in the
    /// support of a floppy mode.
    Floppy {
        /// The failing pivot's degree of freedom, in packing numbering.
        dof: Dof,
        /// Its pivot over its diagonal entry (≤ 0 when faer stopped).
        relative_pivot: f64,
    },
}

/// What the check found, with the counts of eq. 19 when it passed.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidityReport {
    /// Positive definite or floppy.
    pub verdict: Verdict,
    /// Degrees of freedom Nf of the network.
    pub dofs: usize,
    /// Rows of G (3Nc or Nc).
    pub rows: usize,
    /// Contacts Nc.
    pub contacts: usize,
    /// Packing index of the bead whose translation was anchored, if any.
    pub anchored_bead: Option<u32>,
    /// Packing indices of the divalent beads whose rolling was impeded.
    pub impeded_rollings: Vec<u32>,
    /// Smallest pivot over its diagonal entry, `min_k L_kk²/A_kk` (over
    /// the pivots computed).
    pub min_relative_pivot: f64,
    /// Nonzeros of the lower-triangular factor L (fill-in included).
    pub nnz_l: usize,
    /// Fill-reducing ordering used.
    pub ordering: &'static str,
    /// True when the symbolic factorisation of a previous call was reused.
    pub symbolic_reused: bool,
}

impl RigidityReport {
    /// True when the verdict is positive definite.
    pub fn is_rigid(&self) -> bool {
        self.verdict == Verdict::PositiveDefinite
    }

    /// The verdict as a result: `Err` names the bead of the failing pivot.
    pub fn require_rigid(&self) -> Result<(), RigidityError> {
        match self.verdict {
            Verdict::PositiveDefinite => Ok(()),
            Verdict::Floppy {
                dof,
                relative_pivot,
            } => Err(RigidityError::Floppy {
                dof,
                relative_pivot,
            }),
        }
    }

    /// Degree of displacement indeterminacy k = dim ker G, known exactly
    /// when the check passed: the impeded mechanisms (3 + number of
    /// divalent beads, without fixed beads).
    pub fn mechanisms(&self) -> Option<usize> {
        self.is_rigid()
            .then(|| self.anchored_bead.map_or(0, |_| 3) + self.impeded_rollings.len())
    }

    /// Degree of force indeterminacy h = rows + k − Nf (eqs. 19, 20), when
    /// the check passed.
    pub fn self_stresses(&self) -> Option<usize> {
        self.mechanisms()
            .map(|k| (self.rows + k).saturating_sub(self.dofs))
    }

    /// The counts of eqs. 19, 34, 35 for the backbone `net` this report was
    /// made from, when the check passed (`None` flags a floppy backbone:
    /// never count it).
    pub fn indeterminacy(&self, net: &Network) -> Option<Indeterminacy> {
        Some(Indeterminacy {
            beads: net.packing_beads(),
            backbone_beads: net.free_beads(),
            backbone_contacts: net.contacts(),
            divalent_beads: self.impeded_rollings.len(),
            dofs: self.dofs,
            mechanisms: self.mechanisms()?,
            self_stresses: self.self_stresses()?,
        })
    }
}

/// Reusable floppy-mode checker: owns the symbolic factorisation of the
/// last sparsity pattern it saw.
#[derive(Debug, Default)]
pub struct RigidityChecker {
    params: CheckParams,
    cache: Option<CachedSymbolic>,
}

#[derive(Debug)]
struct CachedSymbolic {
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    symbolic: SymbolicCholesky<usize>,
}

impl RigidityChecker {
    /// A checker with the given stiffnesses and tolerance.
    pub fn new(params: CheckParams) -> Result<Self, RigidityError> {
        params.validate()?;
        Ok(RigidityChecker {
            params,
            cache: None,
        })
    }

    /// Parameters in use.
    pub fn params(&self) -> &CheckParams {
        &self.params
    }

    /// Assembles K(1) plus the impeding springs and factors it.
    pub fn check(&mut self, net: &Network) -> Result<RigidityReport, RigidityError> {
        let impedances = Impedances::new(net, &self.params);
        let pattern = StiffnessPattern::new(net);
        let mut values = pattern.assemble(net);
        add_springs(&pattern, net, &impedances, &mut values);
        let symbolic_reused = self.prepare_symbolic(&pattern)?;
        let cached = self.cache.as_ref().expect("prepared above");
        let (verdict, min_relative_pivot) =
            factor(&cached.symbolic, &pattern, &values, net, &self.params)?;
        Ok(RigidityReport {
            verdict,
            dofs: net.dofs(),
            rows: net.rows(),
            contacts: net.contacts(),
            anchored_bead: impedances.anchor.map(|b| net.free[b]),
            impeded_rollings: impedances.divalent.iter().map(|&b| net.free[b]).collect(),
            min_relative_pivot,
            nnz_l: factor_nonzeros(&cached.symbolic),
            ordering: "AMD (faer)",
            symbolic_reused,
        })
    }

    /// Reuses the cached symbolic factorisation if the pattern matches,
    /// else computes a new one. Returns true on reuse.
    fn prepare_symbolic(&mut self, pattern: &StiffnessPattern) -> Result<bool, RigidityError> {
        if let Some(c) = &self.cache {
            if c.col_ptr == pattern.col_ptr && c.row_idx == pattern.row_idx {
                return Ok(true);
            }
        }
        let n = pattern.order();
        let structure =
            SymbolicSparseColMatRef::new_checked(n, n, &pattern.col_ptr, None, &pattern.row_idx);
        let params = CholeskySymbolicParams {
            // Supernodal always, so the failing pivot index has one meaning.
            supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
            ..Default::default()
        };
        let symbolic =
            factorize_symbolic_cholesky(structure, Side::Lower, SymmetricOrdering::Amd, params)
                .map_err(|e| RigidityError::LinearAlgebra {
                    stage: "symbolic Cholesky",
                    detail: format!("{e:?}"),
                })?;
        self.cache = Some(CachedSymbolic {
            col_ptr: pattern.col_ptr.clone(),
            row_idx: pattern.row_idx.clone(),
            symbolic,
        });
        Ok(false)
    }
}

/// Adds each spring `k m⊗m` into its bead's diagonal block.
fn add_springs(pattern: &StiffnessPattern, net: &Network, imp: &Impedances, values: &mut [f64]) {
    let d = net.model.dofs_per_bead();
    for s in &imp.springs {
        for qc in 0..d {
            let col = s.bead * d + qc;
            let first_row = pattern.diagonal_position(col) - qc;
            for qr in 0..d {
                values[first_row + qr] += s.stiffness * s.mode[qr] * s.mode[qc];
            }
        }
    }
}

/// Numeric factorisation and verdict, with the smallest relative pivot.
fn factor(
    symbolic: &SymbolicCholesky<usize>,
    pattern: &StiffnessPattern,
    values: &[f64],
    net: &Network,
    params: &CheckParams,
) -> Result<(Verdict, f64), RigidityError> {
    let n = pattern.order();
    if n == 0 {
        return Ok((Verdict::PositiveDefinite, f64::INFINITY));
    }
    let diagonal: Vec<f64> = (0..n)
        .map(|k| values[pattern.diagonal_position(k)])
        .collect();
    if let Some(bad) = diagonal.iter().position(|v| !v.is_finite()) {
        return Err(RigidityError::LinearAlgebra {
            stage: "numeric Cholesky",
            detail: format!("non-finite diagonal entry at {}", net.name_dof(bad)),
        });
    }
    let par = match params.threads {
        1 => Par::Seq,
        t => Par::rayon(t),
    };
    let structure =
        SymbolicSparseColMatRef::new_checked(n, n, &pattern.col_ptr, None, &pattern.row_idx);
    let matrix = SparseColMatRef::new(structure, values);
    let mut l_values = vec![0.0; symbolic.len_val()];
    let mut buffer =
        MemBuffer::try_new(symbolic.factorize_numeric_llt_scratch::<f64>(par, Default::default()))
            .map_err(|e| RigidityError::LinearAlgebra {
                stage: "numeric Cholesky",
                detail: format!("{e:?}"),
            })?;
    let forward = symbolic.perm().map(|p| p.arrays().0.to_vec());
    let original = |k: usize| forward.as_ref().map_or(k, |f| f[k]);
    let result = symbolic.factorize_numeric_llt(
        &mut l_values,
        matrix,
        Side::Lower,
        LltRegularization::default(),
        par,
        MemStack::new(&mut buffer),
        Default::default(),
    );
    if let Err(LltError::NonPositivePivot { index }) = result {
        let dof = net.name_dof(original(index));
        return Ok((
            Verdict::Floppy {
                dof,
                relative_pivot: 0.0,
            },
            0.0,
        ));
    }
    let pivots = relative_pivots(symbolic, &l_values, |k| diagonal[original(k)]);
    let (k_min, rho_min) = pivots
        .iter()
        .copied()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or((0, f64::INFINITY));
    let verdict = if rho_min < params.pivot_tolerance {
        Verdict::Floppy {
            dof: net.name_dof(original(k_min)),
            relative_pivot: rho_min,
        }
    } else {
        Verdict::PositiveDefinite
    };
    Ok((verdict, rho_min))
}

/// `L_kk² / A_kk` for each pivot k, in the permuted order.
fn relative_pivots(
    symbolic: &SymbolicCholesky<usize>,
    l_values: &[f64],
    diagonal: impl Fn(usize) -> f64,
) -> Vec<f64> {
    let mut out = vec![0.0; symbolic.nrows()];
    let SymbolicCholeskyRaw::Supernodal(sn) = symbolic.raw() else {
        unreachable!("the symbolic factorisation is forced supernodal");
    };
    let factor = SupernodalLltRef::new(sn, l_values);
    for s in 0..sn.n_supernodes() {
        let node = factor.supernode(s);
        let start = node.start();
        let block = node.val();
        let width = sn.supernode_end()[s] - sn.supernode_begin()[s];
        for c in 0..width {
            let l = block[(c, c)];
            out[start + c] = l * l / diagonal(start + c);
        }
    }
    out
}

/// Nonzeros of L: lower triangles of the supernode diagonal blocks plus
/// their off-diagonal rows.
fn factor_nonzeros(symbolic: &SymbolicCholesky<usize>) -> usize {
    match symbolic.raw() {
        SymbolicCholeskyRaw::Supernodal(sn) => (0..sn.n_supernodes())
            .map(|s| {
                let w = sn.supernode_end()[s] - sn.supernode_begin()[s];
                w * (w + 1) / 2 + w * sn.supernode(s).pattern().len()
            })
            .sum(),
        SymbolicCholeskyRaw::Simplicial(sp) => sp.len_val(),
    }
}
