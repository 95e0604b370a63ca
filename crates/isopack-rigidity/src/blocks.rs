//! Dense blocks of one contact over its local columns: the degrees of freedom
//! of bead i, then of bead j (d = 6 or 3 each), then the 3 strains. Every
//! sparse matrix of the crate is assembled from these, so G, K(1), K(2) and
//! Gᵀf cannot disagree.

use glam::{DMat3, DVec3};

use crate::network::{ContactModel, NetContact, Network};

/// Largest number of local columns (frictional: 6 + 6 + 3).
pub(crate) const MAX_WIDTH: usize = 15;

/// Rows × local columns of one contact block.
pub(crate) type Rows3 = [[f64; MAX_WIDTH]; 3];
/// Local columns × local columns.
pub(crate) type Square = [[f64; MAX_WIDTH]; MAX_WIDTH];

/// Local column layout of a contact and the global index of each column
/// (`None` for the columns of a fixed bead or of fixed strains).
#[derive(Debug, Clone, Copy)]
pub(crate) struct LocalDofs {
    /// Number of local columns, 2d + 3.
    pub(crate) width: usize,
    /// Global degree of freedom of each local column.
    pub(crate) global: [Option<usize>; MAX_WIDTH],
}

impl LocalDofs {
    pub(crate) fn of(net: &Network, c: &NetContact) -> Self {
        let d = net.model.dofs_per_bead();
        let strain_base = net.free.len() * d;
        let mut global = [None; MAX_WIDTH];
        for (part, bead) in [c.i, c.j].into_iter().enumerate() {
            if let Some(b) = bead {
                for q in 0..d {
                    global[part * d + q] = Some(b * d + q);
                }
            }
        }
        if net.strain_dofs() == 3 {
            for a in 0..3 {
                global[2 * d + a] = Some(strain_base + a);
            }
        }
        LocalDofs {
            width: 2 * d + 3,
            global,
        }
    }
}

/// Cross-product matrix: `cross(v)·x = v × x`.
fn cross(v: DVec3) -> DMat3 {
    DMat3::from_cols(
        DVec3::new(0.0, v.z, -v.y),
        DVec3::new(-v.z, 0.0, v.x),
        DVec3::new(v.y, -v.x, 0.0),
    )
}

/// Writes the 3×3 matrix `m` at local columns `col..col+3` of `out`.
fn put(out: &mut Rows3, col: usize, m: DMat3) {
    for (r, row) in out.iter_mut().enumerate() {
        for k in 0..3 {
            row[col + k] = m.col(k)[r];
        }
    }
}

/// The rows of G for one contact (eq. 10), in global xyz components:
/// `δu = ũ_i − ũ_j − ℓ n×Δθ_i − ℓ n×Δθ_j + ε·r_ij`, ℓ the lever. The
/// frictionless row is `n·δu` without rotations (eq. 20).
pub(crate) fn jacobian(c: &NetContact, model: ContactModel) -> Rows3 {
    let mut g = [[0.0; MAX_WIDTH]; 3];
    let strain = DMat3::from_diagonal(c.branch);
    match model {
        ContactModel::Frictional => {
            let arm = -c.lever() * cross(c.normal);
            put(&mut g, 0, DMat3::IDENTITY);
            put(&mut g, 3, arm);
            put(&mut g, 6, -DMat3::IDENTITY);
            put(&mut g, 9, arm);
            put(&mut g, 12, strain);
        }
        ContactModel::Frictionless => {
            let n = c.normal;
            let row = &mut g[0];
            for a in 0..3 {
                row[a] = n[a];
                row[3 + a] = -n[a];
                row[6 + a] = n[a] * c.branch[a];
            }
        }
    }
    g
}

/// Contact stiffness block (eq. 13) in global components:
/// `K_N n⊗n + K_T (1 − n⊗n)`; frictionless: `K_N` in entry (0, 0).
pub(crate) fn stiffness(c: &NetContact, model: ContactModel) -> DMat3 {
    stiffness_with(c, model, c.kn, c.kt)
}

/// Square root of the contact stiffness block: `√K_N n⊗n + √K_T (1 − n⊗n)`.
pub(crate) fn stiffness_root(c: &NetContact, model: ContactModel) -> DMat3 {
    stiffness_with(c, model, c.kn.sqrt(), c.kt.sqrt())
}

fn stiffness_with(c: &NetContact, model: ContactModel, normal: f64, tangential: f64) -> DMat3 {
    match model {
        ContactModel::Frictional => {
            let nn = outer(c.normal, c.normal);
            normal * nn + tangential * (DMat3::IDENTITY - nn)
        }
        ContactModel::Frictionless => DMat3::from_diagonal(DVec3::new(normal, 0.0, 0.0)),
    }
}

/// `K_c^{1/2} G_c`: the rows of the stiffness-weighted rigidity matrix.
pub(crate) fn weighted_jacobian(c: &NetContact, model: ContactModel, width: usize) -> Rows3 {
    times(stiffness_root(c, model), &jacobian(c, model), width)
}

/// Contact force vector of the contact: `N n + T` (frictional) or `N`.
pub(crate) fn force(c: &NetContact, model: ContactModel) -> DVec3 {
    match model {
        ContactModel::Frictional => c.normal_force * c.normal + c.tangential,
        ContactModel::Frictionless => DVec3::new(c.normal_force, 0.0, 0.0),
    }
}

/// `G_cᵀ f_c`: the contribution of the contact to the generalized internal
/// forces (eq. 15), over the local columns.
pub(crate) fn internal_force(c: &NetContact, model: ContactModel) -> [f64; MAX_WIDTH] {
    let g = jacobian(c, model);
    let f = force(c, model);
    let mut out = [0.0; MAX_WIDTH];
    for (r, row) in g.iter().enumerate().take(model.rows_per_contact()) {
        for (o, gv) in out.iter_mut().zip(row) {
            *o += gv * f[r];
        }
    }
    out
}

/// `G_cᵀ K_c G_c`: the constitutive stiffness of one contact (eq. 18).
pub(crate) fn constitutive(c: &NetContact, model: ContactModel, width: usize) -> Square {
    let g = jacobian(c, model);
    let k = stiffness(c, model);
    let rows = model.rows_per_contact();
    // K_c G_c (the frictionless K_c has only its (0, 0) entry).
    let kg = times(k, &g, width);
    let mut out = [[0.0; MAX_WIDTH]; MAX_WIDTH];
    for (a, out_row) in out.iter_mut().enumerate().take(width) {
        for r in 0..rows {
            let gra = g[r][a];
            if gra != 0.0 {
                for b in 0..width {
                    out_row[b] += gra * kg[r][b];
                }
            }
        }
    }
    out
}

/// Geometric stiffness of one contact (App. B): the change of the contact's
/// generalized forces `G_cᵀ f_c` at fixed constitutive response.
///
/// With Δr = ũ_j − ũ_i − ε·r the change of the branch vector, the force
/// changes by `ΔF = A Δr + B (Δθ_i + Δθ_j)` with
/// `A = (N/r)(1 − n⊗n) − n⊗T/r` (rotation of N with n, rolling of T, B2–B4)
/// and `B = ½ (n×T)⊗n` (pivoting, B5). Rows: ũ_i gets ΔF, ũ_j gets −ΔF,
/// each rotation gets `½Δr×F + ½ r×ΔF` (the lever is r/2), strain α gets
/// `r^α ΔF^α`. The diagonal ũ_i block is the paper's
/// `−(N/r)(1 − n⊗n) + n⊗T/r`.
pub(crate) fn geometric(c: &NetContact, model: ContactModel, width: usize) -> Square {
    let d = model.dofs_per_bead();
    let n = c.normal;
    let r = c.branch.length();
    let t = c.tangential;
    let nn = outer(n, n);
    let a = c.normal_force / r * (DMat3::IDENTITY - nn) - outer(n, t) / r;
    // Δr over local columns.
    let mut dr = [[0.0; MAX_WIDTH]; 3];
    put(&mut dr, 0, -DMat3::IDENTITY);
    put(&mut dr, d, DMat3::IDENTITY);
    put(&mut dr, 2 * d, -DMat3::from_diagonal(c.branch));
    let mut df = times(a, &dr, width);
    if model == ContactModel::Frictional {
        let b = 0.5 * outer(n.cross(t), n);
        for (row, dfr) in df.iter_mut().enumerate() {
            for k in 0..3 {
                dfr[3 + k] += b.col(k)[row];
                dfr[d + 3 + k] += b.col(k)[row];
            }
        }
    }
    let mut out = [[0.0; MAX_WIDTH]; MAX_WIDTH];
    for row in 0..3 {
        for col in 0..width {
            out[row][col] = df[row][col];
            out[d + row][col] = -df[row][col];
            out[2 * d + row][col] = c.branch[row] * df[row][col];
        }
    }
    if model == ContactModel::Frictional {
        let lever_turn = times(-0.5 * cross(force(c, model)), &dr, width);
        let force_turn = times(0.5 * cross(c.branch), &df, width);
        for row in 0..3 {
            for col in 0..width {
                let m = lever_turn[row][col] + force_turn[row][col];
                out[3 + row][col] = m;
                out[d + 3 + row][col] = m;
            }
        }
    }
    out
}

/// `u ⊗ v` (the matrix with entries u_a v_b).
fn outer(u: DVec3, v: DVec3) -> DMat3 {
    DMat3::from_cols(u * v.x, u * v.y, u * v.z)
}

/// `m · x` for a 3-row block `x`.
fn times(m: DMat3, x: &Rows3, width: usize) -> Rows3 {
    let mut out = [[0.0; MAX_WIDTH]; 3];
    for (r, out_row) in out.iter_mut().enumerate() {
        for (s, x_row) in x.iter().enumerate() {
            let mrs = m.col(s)[r];
            for (o, xv) in out_row.iter_mut().zip(x_row).take(width) {
                *o += mrs * xv;
            }
        }
    }
    out
}
