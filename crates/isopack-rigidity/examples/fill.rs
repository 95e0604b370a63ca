//! Fill of the floppy-mode check's Cholesky factor against n, from the
//! symbolic factorisation alone (no numeric factor is formed, so sizes whose
//! L would not fit in memory can be counted): nnz(L), the bytes of its
//! values and the flops of the numeric factorisation, for faer's AMD
//! ordering (what `RigidityChecker` uses) and for a geometric nested
//! dissection of the contact graph (George 1973), on the frictional
//! backbone of `cargo xtask bench rigidity` (`diluted_fcc`, z ≈ 4.6, seed
//! 2007, n = 4k³). One JSON line per size and ordering.
//!
//! `cargo run --release -p isopack-rigidity --features workloads --example fill -- 10 20 40`

use std::time::Instant;

use faer::perm::PermRef;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, SymbolicCholeskyRaw, SymmetricOrdering,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::Side;
use isopack_core::{Friction, Material};
use isopack_rigidity::{constitutive_stiffness, diluted_fcc, DilutedFcc, Network};

/// Subdomains of at most this many beads are not dissected further.
const LEAF_BEADS: usize = 64;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let edges: Vec<usize> = std::env::args()
        .skip(1)
        .map(|a| a.parse())
        .collect::<Result<_, _>>()
        .map_err(|e| format!("arguments are FCC edges k (n = 4k³): {e}"))?;
    let material = Material::from_kappa(181000.0, 0.3, Friction::Coulomb(0.3), 0.98)?;
    for k in if edges.is_empty() { vec![10] } else { edges } {
        let spec = DilutedFcc {
            k,
            target_z: 4.6,
            min_contacts: 4,
            jitter: 1e-3,
            seed: 2007,
        };
        let packing = diluted_fcc(&spec, material)?;
        let net = Network::backbone(&packing, &vec![true; packing.n()])?;
        let matrix = constitutive_stiffness(&net);
        let positions: Vec<[f64; 3]> = packing.beads.s.iter().map(|s| s.to_array()).collect();
        let contacts: Vec<(usize, usize)> = packing
            .contacts
            .iter()
            .map(|c| (c.i as usize, c.j as usize))
            .collect();
        let forward = dof_order(&nested_dissection(&positions, &contacts), 6, net.dofs());
        let inverse = inverse_of(&forward);
        let nd = PermRef::new_checked(&forward, &inverse, forward.len());
        for (name, ordering) in [
            ("AMD (faer)", SymmetricOrdering::Amd),
            ("nested dissection", SymmetricOrdering::Custom(nd)),
        ] {
            let start = Instant::now();
            let params = CholeskySymbolicParams {
                supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
                ..Default::default()
            };
            let symbolic =
                factorize_symbolic_cholesky(matrix.symbolic(), Side::Lower, ordering, params)
                    .map_err(|e| format!("symbolic Cholesky: {e:?}"))?;
            let seconds = start.elapsed().as_secs_f64();
            let SymbolicCholeskyRaw::Supernodal(sn) = symbolic.raw() else {
                return Err("the symbolic factorisation is forced supernodal".into());
            };
            // Column c of a supernode of width w with r rows below it holds
            // w − c + r entries; its elimination costs their square.
            let (mut nnz, mut flops) = (0u128, 0f64);
            for s in 0..sn.n_supernodes() {
                let w = sn.supernode_end()[s] - sn.supernode_begin()[s];
                let r = sn.supernode(s).pattern().len();
                for c in 0..w {
                    let entries = (w - c + r) as f64;
                    nnz += (w - c + r) as u128;
                    flops += entries * entries;
                }
            }
            println!(
                "{{\"l_gib\":{:.3},\"flops\":{flops:.3e},\"n\":{},\"nc\":{},\"nf\":{},\"nnz_l\":{nnz},\"ordering\":\"{name}\",\"symbolic_s\":{seconds:.2}}}",
                nnz as f64 * 8.0 / (1u64 << 30) as f64,
                packing.n(),
                net.contacts(),
                net.dofs(),
            );
        }
    }
    Ok(())
}

/// Bead elimination order by nested dissection: split the beads at the
/// median of one coordinate (x, y, z in turn), take as separator the beads
/// of the lower half with a contact into the upper half (through either
/// face of the periodic cell, so the first cut takes both planes), order
/// each half recursively and the separator last.
fn nested_dissection(positions: &[[f64; 3]], contacts: &[(usize, usize)]) -> Vec<usize> {
    let n = positions.len();
    let mut neighbours = vec![Vec::new(); n];
    for &(i, j) in contacts {
        neighbours[i].push(j);
        neighbours[j].push(i);
    }
    let mut region = vec![0usize; n];
    let mut next_region = 1;
    let mut order = Vec::with_capacity(n);
    // Work stack: a subdomain to dissect, or a separator to emit once both
    // halves above it in the stack are done.
    enum Work {
        Dissect(Vec<usize>, usize),
        Emit(Vec<usize>),
    }
    let mut stack = vec![Work::Dissect((0..n).collect(), 0)];
    while let Some(work) = stack.pop() {
        let (mut beads, depth) = match work {
            Work::Emit(separator) => {
                order.extend(separator);
                continue;
            }
            Work::Dissect(beads, _) if beads.len() <= LEAF_BEADS => {
                order.extend(beads);
                continue;
            }
            Work::Dissect(beads, depth) => (beads, depth),
        };
        let axis = depth % 3;
        let mid = beads.len() / 2;
        beads.select_nth_unstable_by(mid, |&a, &b| {
            positions[a][axis].total_cmp(&positions[b][axis])
        });
        let (lower_id, upper_id) = (next_region, next_region + 1);
        next_region += 2;
        for (k, &b) in beads.iter().enumerate() {
            region[b] = if k < mid { lower_id } else { upper_id };
        }
        let (separator, lower): (Vec<usize>, Vec<usize>) = beads[..mid]
            .iter()
            .partition(|&&b| neighbours[b].iter().any(|&o| region[o] == upper_id));
        let upper = beads[mid..].to_vec();
        stack.push(Work::Emit(separator));
        stack.push(Work::Dissect(upper, depth + 1));
        stack.push(Work::Dissect(lower, depth + 1));
    }
    order
}

/// Degree-of-freedom order from a bead order: each bead's `d` consecutive
/// degrees of freedom in turn, then the cell's strains (the last
/// `total − d·beads`), which couple to every bead.
fn dof_order(beads: &[usize], d: usize, total: usize) -> Vec<usize> {
    let mut forward: Vec<usize> = beads
        .iter()
        .flat_map(|&b| (b * d..(b + 1) * d).collect::<Vec<_>>())
        .collect();
    forward.extend(beads.len() * d..total);
    forward
}

/// The inverse of permutation `forward` (forward[new] = old).
fn inverse_of(forward: &[usize]) -> Vec<usize> {
    let mut inverse = vec![0; forward.len()];
    for (new, &old) in forward.iter().enumerate() {
        inverse[old] = new;
    }
    inverse
}
