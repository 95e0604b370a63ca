//! Pair images packed four bytes to a `u32` (x in the lowest byte, then y,
//! z and a pad byte), each byte biased so that the differences the
//! conversion forms never borrow between bytes: plain integer arithmetic
//! then acts on all components at once.
//!
//! An entry's offset is `⌊s⌋ − g` per axis, `g ∈ {−1, 0, 1}` the shift of a
//! ghost copy: within ±33, as |s| ≤ 32.

/// Bias of each byte of an entry offset: 40 + [−33, 33] = [7, 73].
const OFFSET_BIAS: i16 = 40;

/// Bias of each byte of an image before unbiasing: with it,
/// `from + IMAGE_BIAS − to` is the image biased by 128 ∈ [62, 194] (no
/// carry, no borrow) and unbiasing is one XOR.
const IMAGE_BIAS: u32 = 0x8080_8080;

const fn pack(v: [i8; 4], bias: i16) -> u32 {
    // Each biased component is within 0..=255 by the bounds above.
    let mut bytes = [0u8; 4];
    let mut k = 0;
    while k < 4 {
        bytes[k] = (v[k] as i16 + bias) as u8;
        k += 1;
    }
    u32::from_le_bytes(bytes)
}

/// An entry offset `⌊s⌋ − g` (pad component 0).
pub(crate) fn offset(v: [i8; 4]) -> u32 {
    pack(v, OFFSET_BIAS)
}

/// The offset of a bead the caller wrapped, seen through the ghost shift
/// `g` (the real copy: `g = 0`).
pub(crate) const fn ghost_offset([gx, gy, gz]: [i8; 3]) -> u32 {
    pack([-gx, -gy, -gz, 0], OFFSET_BIAS)
}

/// The image `from − to` of a pair found from the entry with offset `from`
/// (a real bead, `⌊s_a⌋`) to the entry with offset `to` (`⌊s_b⌋ − g`):
/// `s_b + image` is the copy of `b` next to `a`. Negated when `flip` (the
/// pair is stored from `b`), as the three components of
/// [`NeighborPair::image`](crate::NeighborPair).
#[inline(always)]
pub(crate) fn image(from: u32, to: u32, flip: bool) -> [i8; 3] {
    // Each byte: image + 128.
    let v = from + IMAGE_BIAS - to;
    // Each byte 256 − v = (255 − v) + 1 = −image + 128, within 62..=194.
    let negated = !v + 0x0101_0101;
    let v = if flip { negated } else { v };
    let [x, y, z, _] = (v ^ 0x8080_8080).to_le_bytes();
    [x as i8, y as i8, z as i8]
}

#[cfg(test)]
mod tests {
    /// Every image the conversion can form, both orientations, against
    /// plain `i8` arithmetic.
    #[test]
    fn packed_image_matches_componentwise_arithmetic() {
        for from in -32..=32i8 {
            for to in -33..=33i8 {
                for g in -1..=1i8 {
                    let f = super::offset([from, -from, 0, 0]);
                    let t = super::offset([to, -to, g, 0]);
                    let plain = [from - to, to - from, -g];
                    assert_eq!(super::image(f, t, false), plain);
                    assert_eq!(super::image(f, t, true), plain.map(|c| -c));
                }
            }
        }
        assert_eq!(
            super::ghost_offset([1, -1, 0]),
            super::offset([-1, 1, 0, 0])
        );
    }
}
