//! Triangles and tetrahedra of the backbone contact graph (Sec. III F 3).

use isopack_core::Packing;
use serde::Serialize;

use crate::Backbone;

/// Small cliques of the backbone contact graph (Sec. III F 3): triangles of
/// mutually touching beads (nearly equilateral, sides ≈ a) and tetrahedra.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ContactMotifs {
    /// Triangles of backbone contacts.
    pub triangles: usize,
    /// Mean number of triangles a backbone bead belongs to, 3T/n* (paper,
    /// state A: 2.04 ± 0.04; FCC: 24).
    pub triangles_per_bead: Option<f64>,
    /// Pairs of triangles sharing an edge (a common base): they make the
    /// pairs at distance a√3 behind the drop of g(r) there.
    pub triangle_pairs_sharing_edge: usize,
    /// Tetrahedra (4 mutually touching beads).
    pub tetrahedra: usize,
    /// Fraction of backbone beads in at least one tetrahedron (paper, state
    /// A: about 2.5%).
    pub tetrahedron_bead_fraction: Option<f64>,
    /// Pairs of tetrahedra sharing a triangle (paper: 5 in 5 samples of
    /// 4000 beads; FCC: 0).
    pub tetrahedron_pairs_sharing_face: usize,
}

impl ContactMotifs {
    /// Counts the motifs of the force-carrying contacts of `backbone`.
    pub fn new(packing: &Packing, backbone: &Backbone) -> Self {
        let graph = SortedAdjacency::new(packing, backbone);
        let n = backbone.n();
        let mut in_tetrahedron = vec![false; n];
        let (mut triangles, mut edge_pairs, mut tetrahedra, mut face_pairs) = (0, 0, 0, 0);
        let mut common = Vec::new();
        let mut apexes = Vec::new();
        for i in 0..n {
            for &j in graph.neighbours(i).iter().filter(|&&j| j > i) {
                intersect(graph.neighbours(i), graph.neighbours(j), &mut common);
                edge_pairs += common.len() * common.len().saturating_sub(1) / 2;
                for &k in common.iter().filter(|&&k| k > j) {
                    triangles += 1;
                    intersect(&common, graph.neighbours(k), &mut apexes);
                    face_pairs += apexes.len() * apexes.len().saturating_sub(1) / 2;
                    for &l in apexes.iter().filter(|&&l| l > k) {
                        tetrahedra += 1;
                        for b in [i, j, k, l] {
                            in_tetrahedron[b] = true;
                        }
                    }
                }
            }
        }
        let per_backbone_bead = |x: f64| {
            let nb = backbone.n_backbone();
            (nb > 0).then(|| x / nb as f64)
        };
        ContactMotifs {
            triangles,
            triangles_per_bead: per_backbone_bead(3.0 * triangles as f64),
            triangle_pairs_sharing_edge: edge_pairs,
            tetrahedra,
            tetrahedron_bead_fraction: per_backbone_bead(
                in_tetrahedron.iter().filter(|&&t| t).count() as f64,
            ),
            tetrahedron_pairs_sharing_face: face_pairs,
        }
    }
}

/// `out` = elements common to the sorted lists `a` and `b`, in order.
fn intersect(a: &[usize], b: &[usize], out: &mut Vec<usize>) {
    out.clear();
    let (mut x, mut y) = (0, 0);
    while x < a.len() && y < b.len() {
        match a[x].cmp(&b[y]) {
            std::cmp::Ordering::Less => x += 1,
            std::cmp::Ordering::Greater => y += 1,
            std::cmp::Ordering::Equal => {
                out.push(a[x]);
                x += 1;
                y += 1;
            }
        }
    }
}

/// Backbone contact graph with each bead's neighbours sorted.
struct SortedAdjacency {
    offsets: Vec<usize>,
    neighbours: Vec<usize>,
}

impl SortedAdjacency {
    fn new(packing: &Packing, backbone: &Backbone) -> Self {
        let n = backbone.n();
        let mut lists = vec![Vec::new(); n];
        for &c in &backbone.contacts {
            let r = &packing.contacts[c];
            lists[r.i as usize].push(r.j as usize);
            lists[r.j as usize].push(r.i as usize);
        }
        let mut offsets = Vec::with_capacity(n + 1);
        offsets.push(0);
        let mut neighbours = Vec::with_capacity(2 * backbone.contacts.len());
        for mut list in lists {
            list.sort_unstable();
            list.dedup();
            neighbours.extend(list);
            offsets.push(neighbours.len());
        }
        SortedAdjacency {
            offsets,
            neighbours,
        }
    }

    fn neighbours(&self, b: usize) -> &[usize] {
        &self.neighbours[self.offsets[b]..self.offsets[b + 1]]
    }
}
