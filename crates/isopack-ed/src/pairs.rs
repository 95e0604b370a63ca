//! One bead's listed pairs as columns: the relative positions and velocities
//! of up to [`CHUNK`] neighbours at the prediction time, gathered first, then
//! their collision delays computed in one loop without branches, which the
//! compiler vectorises (two pairs per SSE2 instruction).
//!
//! Gathering and computing in separate loops also means that no comparison
//! waits for a square root and a division before the next pair can start:
//! the earliest delays are picked afterwards from finished numbers.

use glam::DVec3;

use crate::predict::pair_delay;

/// Pairs per batch (even); longer lists are processed in several batches.
pub const CHUNK: usize = 32;

/// Columns of relative position `r_j − r_i`, relative velocity `v_j − v_i`
/// and the computed delay, for the first `len` pairs of a batch.
#[derive(Debug, Clone)]
pub struct PairColumns {
    dr: [[f64; CHUNK]; 3],
    dv: [[f64; CHUNK]; 3],
    delay: [f64; CHUNK],
    len: usize,
}

impl PairColumns {
    /// Empty columns, boxed (about 2 KiB).
    pub fn new() -> Box<Self> {
        Box::new(PairColumns {
            dr: [[0.0; CHUNK]; 3],
            dv: [[0.0; CHUNK]; 3],
            delay: [0.0; CHUNK],
            len: 0,
        })
    }

    /// Fills the columns with the pairs of the first (at most [`CHUNK`])
    /// `entries`, `pair` giving each entry's relative position and velocity;
    /// returns how many were taken.
    #[inline]
    pub fn gather(&mut self, entries: &[u32], pair: impl Fn(u32) -> (DVec3, DVec3)) -> usize {
        let n = entries.len().min(CHUNK);
        for (k, &e) in entries[..n].iter().enumerate() {
            let (dr, dv) = pair(e);
            self.dr[0][k] = dr.x;
            self.dr[1][k] = dr.y;
            self.dr[2][k] = dr.z;
            self.dv[0][k] = dv.x;
            self.dv[1][k] = dv.y;
            self.dv[2][k] = dv.z;
        }
        self.len = n;
        n
    }

    /// Collision delay of every gathered pair ([`pair_delay`]; `+∞` for
    /// never) when the contact distance is `sigma` and grows at `growth`.
    #[inline]
    pub fn delays(&mut self, sigma: f64, growth: f64) -> &[f64] {
        let n = self.len;
        // An odd count is padded with a copy of the last pair, so that the
        // loop runs in whole vectors (the copy's delay is never read).
        let padded = n + (n & 1);
        if padded > n {
            for column in self.dr.iter_mut().chain(&mut self.dv) {
                column[n] = column[n - 1];
            }
        }
        let [dx, dy, dz] = &self.dr;
        let [ux, uy, uz] = &self.dv;
        let columns = dx[..padded]
            .iter()
            .zip(&dy[..padded])
            .zip(&dz[..padded])
            .zip(ux[..padded].iter().zip(&uy[..padded]).zip(&uz[..padded]));
        for (out, (((&x, &y), &z), ((&u, &v), &w))) in self.delay[..padded].iter_mut().zip(columns)
        {
            *out = pair_delay(DVec3::new(x, y, z), DVec3::new(u, v, w), sigma, growth);
        }
        &self.delay[..n]
    }
}

#[cfg(test)]
mod tests {
    use super::{PairColumns, CHUNK};
    use crate::pair_collision_delay;
    use glam::DVec3;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// The vectorised batch (odd counts padded) gives, bit for bit, the
        /// delay of each pair computed alone; `+∞` where it never collides.
        #[test]
        fn batch_matches_single_pairs(
            pairs in proptest::collection::vec(
                ((-2.0..2.0f64, -2.0..2.0f64, -2.0..2.0f64), (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64)),
                1..=CHUNK,
            ),
            growth in prop_oneof![Just(0.0), 0.0..0.5f64],
        ) {
            let v = |(x, y, z): (f64, f64, f64)| DVec3::new(x, y, z);
            let entries: Vec<u32> = (0..pairs.len() as u32).collect();
            let mut columns = PairColumns::new();
            let taken = columns.gather(&entries, |e| (v(pairs[e as usize].0), v(pairs[e as usize].1)));
            prop_assert_eq!(taken, pairs.len());
            let delays = columns.delays(1.0, growth);
            prop_assert_eq!(delays.len(), pairs.len());
            for (&delay, &(dr, dv)) in delays.iter().zip(&pairs) {
                let alone = pair_collision_delay(v(dr), v(dv), 1.0, growth).unwrap_or(f64::INFINITY);
                prop_assert_eq!(delay.to_bits(), alone.to_bits());
            }
        }
    }
}
