//! No allocation once the buffers have grown: the neighbour-list build
//! (a second pass over the same boxes and positions allocates nothing) and
//! the MD step (stepping a stirred dense packing through list rebuilds,
//! contacts opening and closing). One test binary with a counting global
//! allocator that counts per thread, so the tests do not see each other.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell as Counter;

use isopack::md::{dense_frictional_workload, Md, MdParams};
use isopack::neighbors::VerletList;
use isopack::types::{Cell, DVec3, Friction, Material};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Counts the allocations of the thread that switched counting on.
struct Counting;

thread_local! {
    static ALLOCATIONS: Counter<Option<u64>> = const { Counter::new(None) };
}

fn count() {
    ALLOCATIONS.with(|a| a.set(a.get().map(|n| n + 1)));
}

// SAFETY: every call is forwarded unchanged to the system allocator; the
// counter is a const-initialised thread-local without destructor, so
// counting itself never allocates.
#[allow(unsafe_code, reason = "a counting global allocator")]
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: the caller's contract is passed on.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: as above.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: as above.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// The allocations `f` makes on this thread.
fn allocations(f: impl FnOnce()) -> u64 {
    ALLOCATIONS.with(|a| a.set(Some(0)));
    f();
    ALLOCATIONS.with(|a| a.replace(None)).unwrap_or(0)
}

#[test]
fn neighbour_rebuilds_allocate_nothing_once_grown() {
    let n = 4000;
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let s: Vec<DVec3> = (0..n)
        .map(|_| DVec3::new(rng.random(), rng.random(), rng.random()))
        .collect();
    // Moved, unwrapped by a period, and in a box compressed by 2 %.
    let moved: Vec<DVec3> = (s.iter().enumerate())
        .map(|(k, &si)| {
            si + DVec3::splat(0.003) + DVec3::new(f64::from((k % 3) as u8) - 1.0, 0.0, 0.0)
        })
        .collect();
    let boxes = [
        Cell::cubic_for_solid_fraction(n, 1.0, 0.64).expect("box"),
        Cell::cubic_for_solid_fraction(n, 1.0, 0.64 / 0.98f64.powi(3)).expect("box"),
    ];
    let mut list = VerletList::new(1.0, 0.1).expect("valid parameters");
    let pass = |list: &mut VerletList| {
        for cell in &boxes {
            for positions in [&s, &moved] {
                list.build(cell, positions).expect("box large enough");
                assert!(list.is_valid(cell, positions));
            }
        }
    };
    let first = allocations(|| pass(&mut list));
    assert!(
        first > 0,
        "the first pass grows the buffers (the counter works)"
    );
    assert_eq!(allocations(|| pass(&mut list)), 0);
}

#[test]
fn md_steps_allocate_nothing_once_grown() {
    let mut packing = dense_frictional_workload(500, 3).expect("workload");
    // Stirred (about 0.3 a/τ, a fixed pattern) and undamped, so that beads
    // keep moving far enough for list rebuilds, and contacts open and close.
    packing.material =
        Material::from_kappa(39000.0, 0.3, Friction::Coulomb(0.3), 0.0).expect("material");
    for (k, v) in packing.beads.vel.iter_mut().enumerate() {
        let k = k as f64;
        *v = 0.3 * DVec3::new(k.sin(), (1.3 * k).cos(), (2.1 * k).sin());
    }
    let params = MdParams::new(packing.material);
    let mut md = None;
    let construction = allocations(|| md = Some(Md::new(packing, params).expect("engine")));
    assert!(
        construction > 0,
        "building the engine allocates (the counter works)"
    );
    let mut md = md.expect("built");
    let run = |md: &mut Md, steps: usize| {
        for _ in 0..steps {
            md.step().expect("step");
        }
    };
    // The list and the contact columns reach their size at the first
    // rebuilds (capacity grows by doubling).
    run(&mut md, 2000);
    let builds = md.list_builds();
    let stepping = allocations(|| run(&mut md, 4000));
    assert!(md.list_builds() >= builds + 2, "the steps rebuild the list");
    assert_eq!(stepping, 0);
}
