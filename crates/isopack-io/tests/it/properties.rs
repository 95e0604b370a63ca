//! Property tests: any valid packing round-trips bit for bit; any single
//! damaged byte or truncation is detected.

use isopack_core::{Beads, Cell, ContactRecord, DVec3, Friction, Material, Packing};
use isopack_io::{decode_snapshot, encode_snapshot, Provenance, Snapshot};
use proptest::prelude::*;

fn finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        -1e3..1e3f64,
        Just(-0.0),
        Just(5e-324),
        Just(1e300),
        (-300i32..300).prop_map(|e| 10f64.powi(e)),
    ]
}

fn vec3() -> impl Strategy<Value = DVec3> {
    (finite(), finite(), finite()).prop_map(|(x, y, z)| DVec3::new(x, y, z))
}

fn frac() -> impl Strategy<Value = DVec3> {
    (0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64).prop_map(|(x, y, z)| DVec3::new(x, y, z))
}

prop_compose! {
    pub fn snapshot()(n in 2usize..12)
        (s in prop::collection::vec(frac(), n),
         columns in prop::collection::vec((vec3(), vec3(), vec3(), vec3()), n),
         pairs in prop::collection::btree_set((0..n as u32, 0..n as u32), 0..20),
         forces in prop::collection::vec((vec3(), finite(), vec3()), 20),
         l in (0.5..10.0f64, 0.5..10.0f64, 0.5..10.0f64),
         mu in prop_oneof![Just(0.0), 0.01..1.0f64, Just(f64::INFINITY)],
         seed in any::<u64>())
        -> Snapshot
    {
        let mut beads = Beads::at_rest(s);
        for (b, (v, w, f, t)) in columns.into_iter().enumerate() {
            beads.vel[b] = v;
            beads.omega[b] = w;
            beads.force[b] = f;
            beads.torque[b] = t;
        }
        let contacts = pairs
            .into_iter()
            .filter(|(i, j)| i < j)
            .zip(forces)
            .map(|((i, j), (branch, normal_force, tangential))| ContactRecord {
                i,
                j,
                branch: branch + DVec3::X * 1e-3,
                normal_force,
                tangential,
            })
            .filter(|c| c.branch != DVec3::ZERO)
            .collect();
        let friction = Friction::from_mu(mu).expect("valid mu");
        let packing = Packing {
            cell: Cell::new(DVec3::new(l.0, l.1, l.2)).expect("valid cell"),
            diameter: 1.0,
            beads,
            contacts,
            material: Material::from_kappa(181000.0, 0.3, friction, 0.98).expect("valid"),
        };
        let provenance = Provenance::new("prop", "case", seed, &[seed]).expect("serialisable");
        Snapshot { packing, provenance }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn round_trip_is_bit_exact(snap in snapshot()) {
        let bytes = encode_snapshot(&snap).expect("valid snapshot");
        let back = decode_snapshot(&bytes).expect("own bytes decode");
        prop_assert_eq!(encode_snapshot(&back).expect("valid"), bytes);
        prop_assert_eq!(back, snap);
    }

    #[test]
    fn any_damaged_byte_is_detected(snap in snapshot(), at in any::<prop::sample::Index>(), flip in 1u8..=255) {
        let mut bytes = encode_snapshot(&snap).expect("valid snapshot");
        let k = at.index(bytes.len());
        bytes[k] ^= flip;
        prop_assert!(decode_snapshot(&bytes).is_err(), "byte {} changed unnoticed", k);
    }

    #[test]
    fn any_truncation_is_detected(snap in snapshot(), at in any::<prop::sample::Index>()) {
        let bytes = encode_snapshot(&snap).expect("valid snapshot");
        let k = at.index(bytes.len());
        prop_assert!(decode_snapshot(&bytes[..k]).is_err());
    }
}
