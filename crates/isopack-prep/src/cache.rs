//! Cache keys: a hash of everything that produced a step's output.

use serde::Serialize;

/// Revision of the engines' numerics, part of every first step's key: bump it
/// with any change that alters the bits a step produces, so that snapshots
/// cached by older code are not mixed with new ones. Revision 2: the contact
/// law evaluated in lanes (transport by two reflections); 3: the event-driven
/// engine's runner-up events (same physics, other round-off); 4: MD contact
/// slots, lane sums and beads of the gas labelled in spatial order; 5: MD
/// runs quench a stalled kinetic energy (`Equilibrium::stall_window`); 6:
/// the stall window no longer needs the forces balanced throughout; 7: the
/// neighbour list keeps its rows in search order (contact order changes).
pub const ENGINE_REVISION: u32 = 7;

/// Cache key of a step: FNV-1a (64 bit) over the parent's key (for the first
/// step, [`ENGINE_REVISION`]), the sample seed and the step's JSON encoding.
/// The chain of keys makes a step's output a function of everything that
/// produced it.
pub fn step_key(
    parent: Option<u64>,
    seed: u64,
    step: &impl Serialize,
) -> Result<u64, serde_json::Error> {
    let json = serde_json::to_string(step)?;
    let mut h = Fnv1a::new();
    match parent {
        Some(p) => h.write(&p.to_le_bytes()),
        None => {
            h.write(b"root");
            h.write(&ENGINE_REVISION.to_le_bytes());
        }
    }
    h.write(&seed.to_le_bytes());
    h.write(json.as_bytes());
    Ok(h.finish())
}

/// Fowler–Noll–Vo 1a: tiny, stable across platforms and Rust versions (unlike
/// `std::hash`), which is what a persistent cache key needs.
struct Fnv1a(u64);

impl Fnv1a {
    fn new() -> Self {
        Fnv1a(0xcbf2_9ce4_8422_2325)
    }

    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }

    fn finish(&self) -> u64 {
        self.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_matches_reference_vectors() {
        // Published FNV-1a 64 test vectors.
        let mut h = Fnv1a::new();
        h.write(b"");
        assert_eq!(h.finish(), 0xcbf2_9ce4_8422_2325);
        let mut h = Fnv1a::new();
        h.write(b"a");
        assert_eq!(h.finish(), 0xaf63_dc4c_8601_ec8c);
        let mut h = Fnv1a::new();
        h.write(b"foobar");
        assert_eq!(h.finish(), 0x8594_4171_f739_67e8);
    }

    #[test]
    fn key_depends_on_parent_seed_and_step() {
        let k = step_key(None, 1, &"x").unwrap();
        assert_ne!(k, step_key(None, 2, &"x").unwrap());
        assert_ne!(k, step_key(Some(0), 1, &"x").unwrap());
        assert_ne!(k, step_key(None, 1, &"y").unwrap());
        assert_eq!(k, step_key(None, 1, &"x").unwrap());
    }
}
