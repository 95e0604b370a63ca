//! Reproducible packings for tests and benchmarks (the `workloads`
//! feature): random loose starts, compressed dense packings, the benchmark
//! workload. Not part of the production API.

use glam::DVec3;
use isopack_core::{Beads, Cell, ContactRecord, Friction, Material, Packing};
use isopack_neighbors::in_spatial_order;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::{Equilibrium, Md, MdError, MdParams};

/// Failed placements in a row after which random sequential addition is
/// given up (it saturates near Φ = 0.38, and slows down well before).
const MAX_MISSES_IN_A_ROW: usize = 1_000_000;

/// `n` beads at rest, placed by random sequential addition (no overlap) in
/// a cube at solid fraction `phi`, seeded by `seed` (ChaCha8). `phi` must be
/// loose (≲ 0.35) for the placement to finish quickly; a `phi` it cannot
/// reach is an error, after a million misses in a row. Not a gas state of
/// the paper (that comes from event-driven melting of a crystal).
pub fn random_loose_packing(
    n: usize,
    phi: f64,
    seed: u64,
    material: Material,
) -> Result<Packing, MdError> {
    let cell = Cell::cubic_for_solid_fraction(n, 1.0, phi)?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut s: Vec<DVec3> = Vec::with_capacity(n);
    let mut misses = 0;
    while s.len() < n {
        let candidate = DVec3::new(rng.random(), rng.random(), rng.random());
        if s.iter()
            .all(|other| cell.separation(*other, candidate).length_squared() > 1.0)
        {
            s.push(candidate);
            misses = 0;
        } else if misses == MAX_MISSES_IN_A_ROW {
            return Err(MdError::Packing(format!(
                "random sequential addition stalled at {} of {n} beads: Φ = {phi} is too dense for it (≲ 0.35)",
                s.len()
            )));
        } else {
            misses += 1;
        }
    }
    Ok(in_spatial_order(Packing {
        cell,
        beads: Beads::at_rest(s),
        contacts: Vec::new(),
        material,
    }))
}

/// A dense packing: [`random_loose_packing`] at Φ = 0.3, compressed with the
/// default parameters for `material` (isotropic P = 1, M = n m, no cap) for
/// `time` τ. Φ passes 0.6 after about 10 τ at n = 4000; the result is
/// dense and moving, not equilibrated.
pub fn compressed_random_packing(
    n: usize,
    seed: u64,
    material: Material,
    time: f64,
) -> Result<Packing, MdError> {
    let gas = random_loose_packing(n, 0.3, seed, material)?;
    let mut md = Md::new(gas, MdParams::new(material))?;
    let criteria = Equilibrium {
        check_interval: time,
        ..Equilibrium::paper()
    };
    md.run(&criteria, time, &mut |_| {})?;
    Ok(md.packing())
}

/// The benchmark workload (`cargo xtask bench md` and the criterion bench):
/// glass at κ = 39000 (ν = 0.3, ζ = 0.98), `n` beads compressed without
/// friction from Φ = 0.3 for 20 τ (Φ ≈ 0.63, 5–6 contacts per bead; with
/// µ = 0.3 from the start it would jam near Φ ≈ 0.59 with 4), returned with
/// the material switched to µ = 0.3 so the runs that follow are frictional.
pub fn dense_frictional_workload(n: usize, seed: u64) -> Result<Packing, MdError> {
    let frictional = Material::from_kappa(39000.0, 0.3, Friction::Coulomb(0.3), 0.98)?;
    let mut packing =
        compressed_random_packing(n, seed, frictional.with_friction(Friction::None), 20.0)?;
    packing.material = frictional;
    Ok(packing)
}

/// Largest base packing [`dense_frictional_workload_at`] compresses; larger
/// `n` are tiled from one of at most this many beads.
const LARGEST_BASE: usize = 8000;

/// The benchmark workload at any size: [`dense_frictional_workload`] itself
/// up to 8000 beads; beyond, that workload for `n / k³` beads (the smallest
/// `k` that leaves at most 8000 and divides `n` exactly) tiled k × k × k
/// ([`tiled_packing`]). Compressing n = 256000 beads from scratch would
/// take ≈ 10 min of one core (20 τ, 42 400 steps) plus the quadratic
/// random sequential addition; the tiled packing has the same density,
/// contacts per bead and step cost. Its copies start identical and drift
/// apart only by round-off, so its list rebuilds follow one copy's largest
/// displacement, not the whole packing's. `n` with no such `k` (a prime
/// above 8000, say) is [`MdError::Packing`].
pub fn dense_frictional_workload_at(n: usize, seed: u64) -> Result<Packing, MdError> {
    let copies = (1..=n)
        .take_while(|k| k * k * k <= n)
        .find(|k| n.is_multiple_of(k * k * k) && n / (k * k * k) <= LARGEST_BASE)
        .ok_or_else(|| {
            MdError::Packing(format!(
                "{n} beads: not k³ copies of at most {LARGEST_BASE} beads for any k"
            ))
        })?;
    let base = dense_frictional_workload(n / copies.pow(3), seed)?;
    Ok(tiled_packing(&base, copies))
}

/// `packing` repeated `copies` times along each axis, in a cell `copies`
/// times as long, beads labelled in spatial order: velocities, spins and
/// forces copied, each contact copied to the partner in the copy its
/// branch vector reaches (tangential forces kept).
pub fn tiled_packing(packing: &Packing, copies: usize) -> Packing {
    let n = packing.n();
    let k = copies as f64;
    let lengths = packing.cell.lengths();
    let cell = Cell::new(lengths * k).expect("a longer valid cell");
    let offsets: Vec<DVec3> = (0..copies.pow(3))
        .map(|c| {
            let (x, y, z) = (c % copies, c / copies % copies, c / (copies * copies));
            DVec3::new(x as f64, y as f64, z as f64)
        })
        .collect();
    let b = &packing.beads;
    let repeat = |v: &[DVec3]| offsets.iter().flat_map(|_| v.iter().copied()).collect();
    let s: Vec<DVec3> = (offsets.iter())
        .flat_map(|o| b.s.iter().map(move |s| (Cell::wrap(*s) + *o) / k))
        .collect();
    let label = |o: DVec3| {
        let o = o.rem_euclid(DVec3::splat(k));
        (o.x + k * (o.y + k * o.z)) as usize * n
    };
    let mut contacts = Vec::with_capacity(packing.contacts.len() * offsets.len());
    for c in &packing.contacts {
        let (si, sj) = (Cell::wrap(b.s[c.i as usize]), Cell::wrap(b.s[c.j as usize]));
        // The periodic image of j that the branch reaches from i.
        let image = (si + c.branch / lengths - sj).round();
        for o in &offsets {
            let (i, j) = (label(*o) + c.i as usize, label(*o + image) + c.j as usize);
            let flip = if i < j { 1.0 } else { -1.0 };
            contacts.push(ContactRecord {
                i: i.min(j) as u32,
                j: i.max(j) as u32,
                branch: flip * c.branch,
                tangential: flip * c.tangential,
                ..*c
            });
        }
    }
    in_spatial_order(Packing {
        cell,
        beads: Beads {
            s,
            vel: repeat(&b.vel),
            omega: repeat(&b.omega),
            force: repeat(&b.force),
            torque: repeat(&b.torque),
        },
        contacts,
        material: packing.material,
    })
}
