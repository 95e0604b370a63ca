//! Sparse assembly of G (eqs. 10–11, 20), K (eq. 13), K(1) = GᵀKG (eq. 18,
//! assembled directly, never through G) and K(2) (App. B).

use faer::sparse::{SparseColMat, SymbolicSparseColMat, Triplet};

use crate::blocks::{self, LocalDofs, Square};
use crate::network::{NetContact, Network};

/// Sparse real matrix with `usize` indices, as faer stores it.
pub type SparseMatrix = SparseColMat<usize, f64>;

/// Rigidity matrix G (eq. 11): rows are the relative displacements δu of
/// the contacts (3 global components each, or the normal one only in the
/// frictionless model), columns the degrees of freedom U (eq. 9).
pub fn rigidity_matrix(net: &Network) -> SparseMatrix {
    let rows = net.model.rows_per_contact();
    let mut triplets = Vec::with_capacity(net.rows() * 15);
    for (c_index, c) in net.contacts.iter().enumerate() {
        let local = LocalDofs::of(net, c);
        let g = blocks::jacobian(c, net.model);
        for (r, g_row) in g.iter().enumerate().take(rows) {
            for (col, global) in local.global[..local.width].iter().enumerate() {
                if let (Some(global), true) = (global, g_row[col] != 0.0) {
                    triplets.push(Triplet::new(c_index * rows + r, *global, g_row[col]));
                }
            }
        }
    }
    from_triplets(net.rows(), net.dofs(), &triplets)
}

/// Contact stiffness matrix K (eqs. 12–13), block diagonal, in the same
/// global components as the rows of G.
pub fn contact_stiffness(net: &Network) -> SparseMatrix {
    let rows = net.model.rows_per_contact();
    let mut triplets = Vec::with_capacity(net.rows() * rows);
    for (c_index, c) in net.contacts.iter().enumerate() {
        let k = blocks::stiffness(c, net.model);
        for r in 0..rows {
            for s in 0..rows {
                triplets.push(Triplet::new(
                    c_index * rows + r,
                    c_index * rows + s,
                    k.col(s)[r],
                ));
            }
        }
    }
    from_triplets(net.rows(), net.rows(), &triplets)
}

/// Constitutive stiffness K(1) = GᵀKG (eq. 18), symmetric, stored with both
/// triangles. Assembled contact by contact into a precomputed block pattern.
pub fn constitutive_stiffness(net: &Network) -> SparseMatrix {
    let pattern = StiffnessPattern::new(net);
    let values = pattern.assemble(net);
    pattern.into_matrix(values)
}

/// Geometric stiffness K(2) (App. B): not symmetric with friction. `K(1) +
/// K(2)` is the Jacobian of the generalized internal forces Gᵀf with
/// respect to U, U measured from the present configuration (strains of the
/// present cell); for frictionless contacts it is the Hessian of the
/// elastic energy. Load terms (the change of ΩΣ with Ω) are not included.
pub fn geometric_stiffness(net: &Network) -> SparseMatrix {
    let mut triplets = Vec::new();
    for c in &net.contacts {
        let local = LocalDofs::of(net, c);
        let k2 = blocks::geometric(c, net.model, local.width);
        scatter_triplets(&local, &k2, &mut triplets);
    }
    from_triplets(net.dofs(), net.dofs(), &triplets)
}

/// Generalized internal forces Gᵀf (eq. 15): per free bead the sum of the
/// contact forces and moments it exerts, then ΩΣ_α = Σ F^α r^α (eq. 16).
pub fn internal_forces(net: &Network) -> Vec<f64> {
    let mut out = vec![0.0; net.dofs()];
    for c in &net.contacts {
        let local = LocalDofs::of(net, c);
        let f = blocks::internal_force(c, net.model);
        for (col, global) in local.global[..local.width].iter().enumerate() {
            if let Some(g) = global {
                out[*g] += f[col];
            }
        }
    }
    out
}

fn scatter_triplets(local: &LocalDofs, m: &Square, out: &mut Vec<Triplet<usize, usize, f64>>) {
    for (a, row) in m.iter().enumerate().take(local.width) {
        let Some(ga) = local.global[a] else { continue };
        for (b, v) in row.iter().enumerate().take(local.width) {
            if let (Some(gb), true) = (local.global[b], *v != 0.0) {
                out.push(Triplet::new(ga, gb, *v));
            }
        }
    }
}

fn from_triplets(
    nrows: usize,
    ncols: usize,
    triplets: &[Triplet<usize, usize, f64>],
) -> SparseMatrix {
    // Indices are built in range by construction; duplicates are summed.
    SparseColMat::try_new_from_triplets(nrows, ncols, triplets)
        .expect("indices are in range by construction")
}

/// Block sparsity pattern of K(1), full symmetric storage.
///
/// Columns of free bead b hold, in order, the d rows of each bead adjacent
/// to b (b itself included, sorted), then the 3 strain rows; strain
/// columns are dense. Every contact's 15×15 block then lands at fixed
/// offsets, found once per contact.
#[derive(Debug, Clone)]
pub(crate) struct StiffnessPattern {
    d: usize,
    beads: usize,
    strains: usize,
    adj_ptr: Vec<usize>,
    adj: Vec<usize>,
    pub(crate) col_ptr: Vec<usize>,
    pub(crate) row_idx: Vec<usize>,
}

/// A column part of a contact: its first local column, its length, and the
/// free bead it belongs to (`None` for the strain part).
type Part = (usize, usize, Option<usize>);

impl StiffnessPattern {
    pub(crate) fn new(net: &Network) -> Self {
        let d = net.model.dofs_per_bead();
        let beads = net.free.len();
        let strains = net.strain_dofs();
        let mut lists: Vec<Vec<usize>> = (0..beads).map(|b| vec![b]).collect();
        for c in &net.contacts {
            if let (Some(i), Some(j)) = (c.i, c.j) {
                lists[i].push(j);
                lists[j].push(i);
            }
        }
        let mut adj_ptr = Vec::with_capacity(beads + 1);
        let mut adj = Vec::new();
        adj_ptr.push(0);
        for list in &mut lists {
            list.sort_unstable();
            list.dedup();
            adj.extend_from_slice(list);
            adj_ptr.push(adj.len());
        }
        let nf = beads * d + strains;
        let mut col_ptr = Vec::with_capacity(nf + 1);
        let mut row_idx = Vec::new();
        col_ptr.push(0);
        for b in 0..beads {
            for _ in 0..d {
                for &nb in &adj[adj_ptr[b]..adj_ptr[b + 1]] {
                    row_idx.extend(nb * d..nb * d + d);
                }
                row_idx.extend(beads * d..nf);
                col_ptr.push(row_idx.len());
            }
        }
        for _ in 0..strains {
            row_idx.extend(0..nf);
            col_ptr.push(row_idx.len());
        }
        StiffnessPattern {
            d,
            beads,
            strains,
            adj_ptr,
            adj,
            col_ptr,
            row_idx,
        }
    }

    /// Number of degrees of freedom (matrix order).
    pub(crate) fn order(&self) -> usize {
        self.beads * self.d + self.strains
    }

    /// Position in the values of the diagonal entry of column `col`.
    pub(crate) fn diagonal_position(&self, col: usize) -> usize {
        let base = self.col_ptr[col];
        if col >= self.beads * self.d {
            return base + col;
        }
        let b = col / self.d;
        base + self.d * self.rank(b, b) + col % self.d
    }

    /// Rank of bead `row_bead` in the adjacency list of `col_bead`.
    fn rank(&self, col_bead: usize, row_bead: usize) -> usize {
        let list = &self.adj[self.adj_ptr[col_bead]..self.adj_ptr[col_bead + 1]];
        list.binary_search(&row_bead)
            .expect("contact beads are adjacent by construction")
    }

    /// Offset, inside a column of `col` part, of the first row of `row` part.
    fn row_base(&self, col: Part, row: Part) -> usize {
        match (col.2, row.2) {
            (Some(cb), Some(rb)) => self.d * self.rank(cb, rb),
            (Some(cb), None) => self.d * (self.adj_ptr[cb + 1] - self.adj_ptr[cb]),
            (None, Some(rb)) => rb * self.d,
            (None, None) => self.beads * self.d,
        }
    }

    fn parts(&self, c: &NetContact) -> ([Part; 3], usize) {
        let mut parts = [(0, 0, None); 3];
        let mut count = 0;
        for (k, bead) in [c.i, c.j].into_iter().enumerate() {
            if let Some(b) = bead {
                parts[count] = (k * self.d, self.d, Some(b));
                count += 1;
            }
        }
        if self.strains == 3 {
            parts[count] = (2 * self.d, 3, None);
            count += 1;
        }
        (parts, count)
    }

    /// Adds the local square `m` of contact `c` into `values`.
    pub(crate) fn add(&self, c: &NetContact, local: &LocalDofs, m: &Square, values: &mut [f64]) {
        let (parts, count) = self.parts(c);
        for &col_part in &parts[..count] {
            for &row_part in &parts[..count] {
                let base = self.row_base(col_part, row_part);
                for qc in 0..col_part.1 {
                    let a = col_part.0 + qc;
                    let Some(global_col) = local.global[a] else {
                        continue;
                    };
                    let start = self.col_ptr[global_col] + base;
                    for qr in 0..row_part.1 {
                        values[start + qr] += m[row_part.0 + qr][a];
                    }
                }
            }
        }
    }

    /// Values of K(1) in this pattern.
    pub(crate) fn assemble(&self, net: &Network) -> Vec<f64> {
        let mut values = vec![0.0; self.row_idx.len()];
        for c in &net.contacts {
            let local = LocalDofs::of(net, c);
            let m = blocks::constitutive(c, net.model, local.width);
            self.add(c, &local, &m, &mut values);
        }
        values
    }

    /// Wraps values of this pattern into a faer matrix.
    pub(crate) fn into_matrix(self, values: Vec<f64>) -> SparseMatrix {
        let nf = self.order();
        let symbolic = SymbolicSparseColMat::new_checked(nf, nf, self.col_ptr, None, self.row_idx);
        SparseColMat::new(symbolic, values)
    }
}
