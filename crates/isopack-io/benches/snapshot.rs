//! Snapshot encode/decode and LAMMPS export of an FCC packing of 4000 beads
//! with 24000 contacts (the paper's sample size).

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion};
use isopack_core::{fcc, Beads, ContactRecord, DVec3, Friction, Material, Packing};
use isopack_io::{decode_snapshot, encode_snapshot, write_lammps_dump, Provenance, Snapshot};

fn fcc_snapshot(k: usize) -> Snapshot {
    let (cell, s) = fcc(k, 1.0, 0.7).expect("valid FCC parameters");
    let n = s.len();
    let mut beads = Beads::at_rest(s);
    for (b, v) in beads.vel.iter_mut().enumerate() {
        *v = DVec3::new(b as f64 * 1e-3, 0.5, -0.25);
    }
    // Six fictitious contacts per bead: enough to size the contact table.
    let contacts = (0..n as u32)
        .flat_map(|i| (1..=6).map(move |d| (i, i + d)))
        .filter(|&(_, j)| (j as usize) < n)
        .map(|(i, j)| ContactRecord {
            i,
            j,
            branch: cell.separation(beads.s[i as usize], beads.s[j as usize]),
            normal_force: 0.8,
            tangential: DVec3::new(0.0, 0.01, 0.02),
        })
        .collect();
    let material =
        Material::from_kappa(39000.0, 0.3, Friction::Coulomb(0.3), 0.98).expect("valid material");
    let packing = Packing {
        cell,
        beads,
        contacts,
        material,
    };
    let provenance = Provenance::new("bench", "fcc", 1, &()).expect("unit serialises");
    Snapshot {
        packing,
        provenance,
    }
}

fn bench(c: &mut Criterion) {
    let snapshot = fcc_snapshot(10);
    let bytes = encode_snapshot(&snapshot).expect("valid snapshot");
    c.bench_function("io::encode_snapshot/n=4000", |b| {
        b.iter(|| encode_snapshot(&snapshot).expect("valid snapshot"))
    });
    c.bench_function("io::decode_snapshot/n=4000", |b| {
        b.iter(|| decode_snapshot(&bytes).expect("valid bytes"))
    });
    let dir = std::env::temp_dir().join(format!("isopack-io-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temporary directory");
    let dump = dir.join("bench.lammpstrj");
    c.bench_function("io::write_lammps_dump/n=4000", |b| {
        b.iter(|| write_lammps_dump(&dump, &snapshot.packing, 0).expect("writable"))
    });
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, bench);
criterion_main!(benches);
