//! The built list equals the brute-force minimum-image list exactly.

use isopack_core::{fcc, Cell, DVec3};
use isopack_neighbors::{NeighborPair, VerletList};
use proptest::prelude::*;

use crate::support::{brute_force, random_positions, sorted, systems};

fn built(cell: &Cell, s: &[DVec3], cutoff: f64, skin: f64) -> VerletList {
    let mut list = VerletList::new(cutoff, skin).expect("valid parameters");
    list.build(cell, s).expect("box large enough");
    list
}

/// CSR offsets are consistent with the pairs: row i holds exactly the pairs
/// whose lower index is i.
fn assert_rows_consistent(list: &VerletList, n: usize) {
    let offsets = list.row_offsets();
    assert_eq!(offsets.len(), n + 1);
    assert_eq!(offsets[n] as usize, list.pairs().len());
    for i in 0..n {
        assert!(list.row(i).iter().all(|p| p.i as usize == i), "row {i}");
        assert_eq!(
            list.row(i).len(),
            (offsets[i + 1] - offsets[i]) as usize,
            "row {i}"
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn list_equals_brute_force(sys in systems()) {
        let list = built(&sys.cell, &sys.s, sys.cutoff, sys.skin);
        let reference = brute_force(&sys.cell, &sys.s, sys.cutoff + sys.skin);
        prop_assert_eq!(sorted(list.pairs()), reference);
        assert_rows_consistent(&list, sys.s.len());
    }

    /// Rebuilding the same list object after its box and bead count changed
    /// gives what a fresh list gives (no stale buffers), and the same bits
    /// twice.
    #[test]
    fn reused_list_equals_fresh_list(a in systems(), b in systems()) {
        let mut list = VerletList::new(b.cutoff, b.skin).expect("valid parameters");
        // a's box may be too small for b's range: an error must leave
        // nothing behind either.
        let _ = list.build(&a.cell, &a.s);
        list.build(&b.cell, &b.s).expect("box large enough");
        let fresh = built(&b.cell, &b.s, b.cutoff, b.skin);
        prop_assert_eq!(list.pairs(), fresh.pairs());
        prop_assert_eq!(list.row_offsets(), fresh.row_offsets());
    }

    /// The parallel search gives the serial list bit for bit, on a pool of
    /// three threads (more slabs than cores, uneven slab sizes).
    #[test]
    fn parallel_build_equals_serial(sys in systems()) {
        let serial = built(&sys.cell, &sys.s, sys.cutoff, sys.skin);
        let mut parallel = VerletList::new(sys.cutoff, sys.skin).expect("valid parameters");
        parallel.set_parallel(true);
        let pool = rayon::ThreadPoolBuilder::new().num_threads(3).build().expect("pool");
        pool.install(|| parallel.build(&sys.cell, &sys.s)).expect("box large enough");
        prop_assert_eq!(parallel.pairs(), serial.pairs());
        prop_assert_eq!(parallel.row_offsets(), serial.row_offsets());
    }

    /// Coordinates left unwrapped (shifted by whole periods, or just outside
    /// [0,1)): the same pairs, and images that give the true separation.
    #[test]
    fn unwrapped_input_gives_same_pairs(sys in systems(), shifts in prop::collection::vec(-3i32..3, 3)) {
        let wrapped = built(&sys.cell, &sys.s, sys.cutoff, sys.skin);
        let shift = DVec3::new(shifts[0].into(), shifts[1].into(), shifts[2].into());
        let moved: Vec<DVec3> = sys.s.iter().enumerate()
            .map(|(k, &s)| if k % 2 == 0 { s + shift } else { s })
            .collect();
        let unwrapped = built(&sys.cell, &moved, sys.cutoff, sys.skin);
        let ids = |l: &VerletList| sorted(l.pairs()).iter().map(|p| (p.i, p.j)).collect::<Vec<_>>();
        prop_assert_eq!(ids(&unwrapped), ids(&wrapped));
        for p in unwrapped.pairs() {
            let (i, j) = (p.i as usize, p.j as usize);
            let r = sys.cell.to_real(moved[j] - moved[i] + p.image_shift());
            let expected = sys.cell.separation(sys.s[i], sys.s[j]);
            prop_assert!((r - expected).length() < 1e-9 * sys.cell.lengths().max_element());
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Pairs a few f32 roundings from the range, anywhere in boxes from a
    /// few diameters to 10⁵ long, in every direction: the f32 test with its
    /// f64 re-test decides each exactly as the f64 brute force does.
    #[test]
    fn pairs_at_the_range_are_decided_in_f64(
        long in 2.3f64..1e5,
        seed in any::<u64>(),
        offsets in prop::collection::vec((-64i32..64, 0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0), 1..40),
    ) {
        let cell = Cell::new(DVec3::new(2.3, 3.0, long)).expect("box");
        let range = 1.1;
        let mut s = random_positions(&cell, 2, range, seed);
        for (ulps, u, v, w) in offsets {
            // A partner of the last bead at range·(1 + ulps·2⁻²⁴), in a
            // random direction.
            let dir = DVec3::new(u - 0.5, v - 0.5, w - 0.5).normalize_or(DVec3::X);
            let distance = range * (1.0 + f64::from(ulps) * 2f64.powi(-24));
            let anchor = s[s.len() - 1];
            s.push(isopack_core::Cell::wrap(anchor + cell.to_frac(dir * distance)));
        }
        let list = built(&cell, &s, 1.0, 0.1);
        prop_assert_eq!(sorted(list.pairs()), brute_force(&cell, &s, range));
    }
}

#[test]
fn fcc_at_touching_density_has_twelve_neighbours_each() {
    // At Φ_fcc = π/(3√2) the nearest-neighbour distance is exactly 1.
    let (cell, s) = fcc(3, 1.0, std::f64::consts::PI / (3.0 * 2f64.sqrt())).expect("fcc");
    let list = built(&cell, &s, 1.0, 0.05);
    assert_eq!(list.pairs().len(), 12 * s.len() / 2);
    let mut degree = vec![0; s.len()];
    for p in list.pairs() {
        degree[p.i as usize] += 1;
        degree[p.j as usize] += 1;
    }
    assert!(degree.iter().all(|&d| d == 12), "{degree:?}");
}

#[test]
fn pair_across_every_face_and_corner_is_found() {
    // Two beads at opposite corners of a box of the smallest admissible size
    // (two cells per axis): they touch through the corner image.
    let cell = Cell::cubic(2.0 * 1.1 + 1e-9).expect("cube");
    let l = cell.lengths().x;
    let d = 0.9 / (3f64.sqrt() * l);
    let s = vec![DVec3::ZERO, DVec3::splat(1.0 - d)];
    let list = built(&cell, &s, 1.0, 0.1);
    assert_eq!(
        list.pairs(),
        &[NeighborPair {
            i: 0,
            j: 1,
            image: [-1, -1, -1]
        }]
    );
    let r = cell.to_real(s[1] - s[0] + list.pairs()[0].image_shift());
    assert!((r.length() - 0.9).abs() < 1e-12);
}

#[test]
fn beads_on_every_cell_face_match_brute_force() {
    // Positions on the lattice k/m of cell faces, in an elongated box.
    let cell = Cell::new(DVec3::new(2.21, 7.7, 33.0)).expect("box");
    let dims = (cell.lengths() / 1.1).floor();
    let mut s = Vec::new();
    for x in 0..dims.x as u32 {
        for y in 0..dims.y as u32 {
            for z in 0..dims.z as u32 {
                s.push(DVec3::new(x.into(), y.into(), z.into()) / dims);
            }
        }
    }
    let list = built(&cell, &s, 1.0, 0.1);
    assert_eq!(sorted(list.pairs()), brute_force(&cell, &s, 1.1));
}

#[test]
fn dilute_large_box_matches_brute_force() {
    // Far more cells fit than beads: the grid is coarsened, still exact.
    let cell = Cell::new(DVec3::new(300.0, 40.0, 2.3)).expect("box");
    let s = random_positions(&cell, 300, 1.1, 11);
    let mut s_close = s.clone();
    // Add close partners so the list is not empty.
    for &sk in &s[..100] {
        s_close.push(Cell::wrap(sk + cell.to_frac(DVec3::new(0.7, 0.3, 0.2))));
    }
    let list = built(&cell, &s_close, 1.0, 0.1);
    let reference = brute_force(&cell, &s_close, 1.1);
    assert!(reference.len() >= 100);
    assert_eq!(sorted(list.pairs()), reference);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// A list rebuilt from another's origin (a checkpoint's) has its pairs
    /// in its order, its rows and its build count, whatever the positions
    /// did since; a list never built has no origin.
    #[test]
    fn a_list_rebuilt_from_its_origin_is_the_same_list(sys in systems(), builds in 1u64..4) {
        let mut list = VerletList::new(sys.cutoff, sys.skin).unwrap();
        prop_assert!(list.origin().is_none());
        for _ in 0..builds {
            list.build(&sys.cell, &sys.s).unwrap();
        }
        let origin = list.origin().unwrap();
        let mut again = VerletList::new(sys.cutoff, sys.skin).unwrap();
        again.rebuild_from(&origin).unwrap();
        prop_assert_eq!(again.pairs(), list.pairs());
        prop_assert_eq!(again.row_offsets(), list.row_offsets());
        prop_assert_eq!(again.build_count(), builds);
        prop_assert!(again.is_valid(&sys.cell, &sys.s));
    }
}
