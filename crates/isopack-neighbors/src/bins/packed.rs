//! Pair images packed four bytes to a `u32` (x in the lowest byte, then y,
//! z and a pad byte), each byte biased so that the sums and differences the
//! search forms never carry or borrow between bytes: plain integer
//! arithmetic then acts on all components at once.
//!
//! Components are within ±67: a cell shift (±1) plus two entry offsets
//! `⌊s⌋ − shift_x` (±33, as |s| ≤ 32).

/// Bias of each byte of an entry offset: 40 + [−33, 33] = [7, 73].
const OFFSET_BIAS: i16 = 40;

/// Bias of each byte of a strip shift: 128 + [−1, 1]. With it,
/// `cells + from − to` is the image biased by 128 ∈ [61, 195] (no carry,
/// no borrow) and unbiasing is one XOR.
const CELLS_BIAS: i16 = 128;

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

/// An entry offset (pad component 0).
pub(crate) fn offset(v: [i8; 4]) -> u32 {
    pack(v, OFFSET_BIAS)
}

/// The offset of a bead the caller wrapped (no ghost shift).
pub(crate) const ZERO_OFFSET: u32 = pack([0; 4], OFFSET_BIAS);

/// A strip shift in cells (pad component 0).
pub(crate) fn cells(v: [i8; 4]) -> u32 {
    pack(v, CELLS_BIAS)
}

/// The home bead's part of an image: the strip shift `cells` plus the
/// home entry's offset `from` (each byte at most 129 + 73: no carry).
#[inline(always)]
pub(crate) fn from_home(cells: u32, from: u32) -> u32 {
    cells + from
}

/// The image `cells + from − to` of a pair (`from_home = cells + from`),
/// negated when `flip`, as the three components of
/// [`NeighborPair::image`](crate::NeighborPair).
#[inline(always)]
pub(crate) fn image(from_home: u32, to: u32, flip: bool) -> [i8; 3] {
    // Each byte: image + 128 (see CELLS_BIAS).
    let v = from_home - to;
    // Each byte 256 − v = (255 − v) + 1 = −image + 128, within 61..=195.
    let negated = !v + 0x0101_0101;
    let v = if flip { negated } else { v };
    let [x, y, z, _] = (v ^ 0x8080_8080).to_le_bytes();
    [x as i8, y as i8, z as i8]
}

#[cfg(test)]
mod tests {
    /// Every image the search can form, both orientations, against plain
    /// `i8` arithmetic.
    #[test]
    fn packed_image_matches_componentwise_arithmetic() {
        for shift in -1..=1i8 {
            for from in -33..=33i8 {
                for to in -33..=33i8 {
                    let cells = super::cells([shift, -shift, 0, 0]);
                    let (f, t) = (
                        super::offset([from, to, from, 0]),
                        super::offset([to, from, -33, 0]),
                    );
                    let plain = [shift + from - to, -shift + to - from, from + 33];
                    assert_eq!(super::image(super::from_home(cells, f), t, false), plain);
                    assert_eq!(
                        super::image(super::from_home(cells, f), t, true),
                        plain.map(|c| -c)
                    );
                }
            }
        }
    }
}
