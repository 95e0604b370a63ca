//! Triangles and tetrahedra of contacts against counted-by-hand graphs.

use isopack_core::{DVec3, Friction};
use isopack_structure::{Backbone, ContactMotifs, Threshold};

use crate::common::{fcc_at_contact, network};

fn motifs_of_cliques(n: usize, missing: &[(u32, u32)]) -> ContactMotifs {
    let mut contacts = Vec::new();
    for i in 0..n as u32 {
        for j in i + 1..n as u32 {
            if !missing.contains(&(i, j)) {
                contacts.push((i, j, 1.0, DVec3::ZERO));
            }
        }
    }
    let p = network(n, &contacts, Friction::Coulomb(0.3));
    let b = Backbone::identify(&p, Threshold::paper(Friction::Coulomb(0.3))).expect("valid");
    ContactMotifs::new(&p, &b)
}

#[test]
fn one_tetrahedron() {
    let m = motifs_of_cliques(4, &[]);
    assert_eq!(m.triangles, 4);
    assert_eq!(m.triangles_per_bead, Some(3.0));
    assert_eq!(m.tetrahedra, 1);
    assert_eq!(m.tetrahedron_bead_fraction, Some(1.0));
    assert_eq!(m.tetrahedron_pairs_sharing_face, 0);
    // Each of the 6 edges is shared by 2 triangles.
    assert_eq!(m.triangle_pairs_sharing_edge, 6);
}

/// Triangular bipyramid: K5 without the apex–apex edge (3, 4): two
/// tetrahedra on the common face (0, 1, 2).
#[test]
fn two_tetrahedra_sharing_a_face() {
    let m = motifs_of_cliques(5, &[(3, 4)]);
    assert_eq!(m.triangles, 7);
    assert_eq!(m.tetrahedra, 2);
    assert_eq!(m.tetrahedron_pairs_sharing_face, 1);
    // Edges of the base: 3 triangles each (3 pairs); the 6 side edges: 2.
    assert_eq!(m.triangle_pairs_sharing_edge, 3 * 3 + 6);
}

/// FCC: 24 triangles per bead (the cuboctahedron's edges), 8 tetrahedra per
/// bead, each face between a tetrahedron and an octahedron, and 4 common
/// neighbours per contact.
#[test]
fn fcc_motifs() {
    let p = fcc_at_contact(3, Friction::None);
    let b = Backbone::identify(&p, Threshold::paper(Friction::None)).expect("valid");
    let m = ContactMotifs::new(&p, &b);
    let n = p.n();
    assert_eq!(m.triangles_per_bead, Some(24.0));
    assert_eq!(m.tetrahedra, 2 * n);
    assert_eq!(m.tetrahedron_bead_fraction, Some(1.0));
    assert_eq!(m.tetrahedron_pairs_sharing_face, 0);
    assert_eq!(m.triangle_pairs_sharing_edge, 6 * n * 6);
}
