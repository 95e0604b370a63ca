//! Bit-compatibility with engine revision 7: an MD run of the benchmark
//! workload must give exactly the packing it gave before the SIMD tokens
//! and the contact-loop refactoring (the hash below was computed on main at
//! d191ebf, engine revision 7). A change of one bit anywhere in the
//! positions, velocities, spins or contacts changes the hash.

use isopack_core::Packing;
use isopack_md::{dense_frictional_workload, Md, MdParams};

/// FNV-1a over 64-bit words.
fn fnv(words: impl IntoIterator<Item = u64>) -> u64 {
    let mut hash = 0xcbf2_9ce4_8422_2325_u64;
    for w in words {
        for byte in w.to_le_bytes() {
            hash = (hash ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3);
        }
    }
    hash
}

/// Every bit of a packing's cell, beads and contacts, hashed.
pub fn fingerprint(p: &Packing) -> u64 {
    let b = &p.beads;
    let vectors = (b.s.iter().chain(&b.vel).chain(&b.omega).chain(&b.force))
        .chain(&b.torque)
        .flat_map(|v| v.to_array());
    let contacts = p.contacts.iter().flat_map(|c| {
        let ij = [f64::from(c.i), f64::from(c.j), c.normal_force];
        ij.into_iter()
            .chain(c.branch.to_array())
            .chain(c.tangential.to_array())
    });
    let cell = p.cell.lengths().to_array();
    fnv(cell
        .into_iter()
        .chain(vectors)
        .chain(contacts)
        .map(f64::to_bits))
}

/// The workload (frictionless compression, then 300 frictional steps).
pub fn revision_7_run() -> Packing {
    let packing = dense_frictional_workload(300, 5).expect("workload");
    let material = packing.material;
    let mut md = Md::new(packing, MdParams::new(material)).expect("engine");
    for _ in 0..300 {
        md.step().expect("step");
    }
    md.packing()
}

#[test]
fn an_md_run_gives_the_bits_of_engine_revision_7() {
    let hash = fingerprint(&revision_7_run());
    println!("fingerprint {hash:#018x}");
    assert_eq!(hash, 0x433e_72a0_6766_b32f);
}
