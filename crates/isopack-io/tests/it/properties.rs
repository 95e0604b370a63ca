//! Property tests: any valid packing round-trips bit for bit; any single
//! damaged byte or truncation is detected.

use isopack_core::arbitrary;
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

/// A valid packing with values of every magnitude, and its provenance.
pub fn snapshot() -> impl Strategy<Value = Snapshot> {
    (arbitrary::packing(finite().boxed()), any::<u64>()).prop_map(|(packing, seed)| {
        let provenance = Provenance::new("prop", "case", seed, &[seed]).expect("serialisable");
        Snapshot {
            packing,
            provenance,
        }
    })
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
