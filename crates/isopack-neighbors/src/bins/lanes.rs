//! The distance test of one home bead against a group of [`LANES`]
//! consecutive sorted beads, and the compaction of the kept ones: fixed-size
//! loops without data-dependent branches, which the compiler turns into
//! vector instructions.

use glam::DVec3;

use super::Bins;

/// Candidates tested at once. Strips hold about five beads at Φ = 0.64, so
/// one group covers most of them and the group loop rarely runs twice.
pub(super) const LANES: usize = 8;

/// For each lane mask, the lanes of its set bits in increasing order.
static KEPT_LANES: [[u32; LANES]; 1 << LANES] = kept_lanes();

/// Number of set bits of each lane mask (baseline x86-64 has no `popcnt`).
static KEPT_COUNT: [u8; 1 << LANES] = kept_count();

const fn kept_lanes() -> [[u32; LANES]; 1 << LANES] {
    let mut table = [[0; LANES]; 1 << LANES];
    let mut mask = 0;
    while mask < 1 << LANES {
        let (mut lane, mut kept) = (0, 0);
        while lane < LANES {
            if mask >> lane & 1 == 1 {
                table[mask][kept] = lane as u32;
                kept += 1;
            }
            lane += 1;
        }
        mask += 1;
    }
    table
}

const fn kept_count() -> [u8; 1 << LANES] {
    let mut table = [0; 1 << LANES];
    let mut mask = 0;
    while mask < 1 << LANES {
        table[mask] = (mask as u32).count_ones() as u8;
        mask += 1;
    }
    table
}

/// A home bead: its sorted index and wrapped position.
#[derive(Clone, Copy)]
pub(super) struct Home {
    pub(super) index: u32,
    pub(super) p: [f64; 3],
    /// Input index and packed image offset of the home bead's entry.
    pub(super) bead: u32,
    pub(super) offset: u32,
}

impl Home {
    #[inline(always)]
    pub(super) fn new(bins: &Bins, index: u32) -> Self {
        let a = index as usize;
        let entry = bins.entry[a];
        Home {
            index,
            p: [bins.x[a], bins.y[a], bins.z[a]],
            bead: entry.bead,
            offset: entry.offset,
        }
    }
}

/// What is common to the kept partners of one home bead in one strip:
/// the home bead's input index and the part of the image it fixes (the
/// strip's shift plus the home entry's offset, see
/// [`packed::image`](super::packed::image)), as one `u64` so that a group
/// of lanes takes one broadcast store.
#[derive(Clone, Copy, Debug, Default)]
#[repr(transparent)]
pub(super) struct Tag(u64);

impl Tag {
    #[inline(always)]
    pub(super) fn new(bead: u32, image: u32) -> Self {
        Tag(u64::from(bead) | u64::from(image) << 32)
    }

    /// The home bead's input index and its part of the image.
    #[inline(always)]
    pub(super) fn get(self) -> (u32, u32) {
        (self.0 as u32, (self.0 >> 32) as u32)
    }

    /// The tag as stored.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    pub(super) fn bits(self) -> u64 {
        self.0
    }
}

/// Kept candidates of a search, in search order, as two columns.
#[derive(Debug, Default, Clone)]
pub(super) struct Hits {
    /// Sorted index of the partner.
    pub(super) partner: Vec<u32>,
    /// Home bead and strip the partner was found from.
    pub(super) tag: Vec<Tag>,
    pub(super) len: usize,
}

impl Hits {
    /// A writer that may append up to `more` candidates (kept or not) plus
    /// one group of lanes: the columns grow first if needed, so the writer
    /// never checks capacity (and keeps its state in registers).
    #[inline]
    pub(super) fn writer(&mut self, more: usize) -> HitWriter<'_> {
        let end = self.len + more + LANES;
        if end > self.partner.len() {
            let size = (2 * end).max(1024);
            self.partner.resize(size, 0);
            self.tag.resize(size, Tag::default());
        }
        // One common length, so one bounds check serves both stores.
        let room = self.partner.len().min(self.tag.len());
        HitWriter {
            written: self.len,
            partner: &mut self.partner[..room],
            tag: &mut self.tag[..room],
            len: &mut self.len,
        }
    }
}

/// Appends to [`Hits`] within the room reserved by [`Hits::writer`];
/// the count is stored back when dropped.
pub(super) struct HitWriter<'a> {
    partner: &'a mut [u32],
    tag: &'a mut [Tag],
    len: &'a mut usize,
    written: usize,
}

impl HitWriter<'_> {
    /// Appends the partners `first + lane` of the set bits of `mask`.
    /// Branch-free: all lanes are written, the count advances by the
    /// number of set bits.
    #[inline(always)]
    pub(super) fn push_lanes(&mut self, first: u32, mask: usize, tag: Tag) {
        let at = self.written;
        *group(self.partner, at) = KEPT_LANES[mask].map(|lane| first + lane);
        *group(self.tag, at) = [tag; LANES];
        self.written += usize::from(KEPT_COUNT[mask]);
    }

    /// [`push_lanes`](Self::push_lanes) for the AVX-512 scan: `partners`
    /// holds `first + lane` in its low eight 32-bit lanes, `tag` the tag
    /// in each 64-bit lane, `mask` the kept lanes; they are packed by
    /// `vpcompressd` (in lane order, like the table).
    ///
    /// # Safety
    ///
    /// The CPU must support AVX-512F and POPCNT.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,popcnt")]
    #[inline]
    #[allow(unsafe_code)]
    pub(super) unsafe fn push_compressed(
        &mut self,
        partners: std::arch::x86_64::__m512i,
        mask: u8,
        tag: std::arch::x86_64::__m512i,
    ) {
        use std::arch::x86_64::{
            _mm256_storeu_si256, _mm512_castsi512_si256, _mm512_maskz_compress_epi32,
            _mm512_storeu_si512,
        };
        let at = self.written;
        let kept = _mm512_maskz_compress_epi32(u16::from(mask), partners);
        // SAFETY: `group` gives `LANES` slots (eight `u32`, eight `Tag`s of
        // one `u64` each, `repr(transparent)`): 32 and 64 bytes, written
        // unaligned.
        unsafe {
            let partner = group(self.partner, at).as_mut_ptr();
            _mm256_storeu_si256(partner.cast(), _mm512_castsi512_si256(kept));
            let tags = group(self.tag, at).as_mut_ptr();
            _mm512_storeu_si512(tags.cast(), tag);
        }
        self.written += mask.count_ones() as usize;
    }
}

impl Drop for HitWriter<'_> {
    fn drop(&mut self) {
        *self.len = self.written;
    }
}

/// The `LANES` slots of `column` from `first` on (the writer reserved
/// them).
#[inline(always)]
fn group<T>(column: &mut [T], first: usize) -> &mut [T; LANES] {
    let Some(group) = column[first..].first_chunk_mut() else {
        unreachable!("the writer reserved a group of lanes past its count");
    };
    group
}

/// What the distance test needs: the position columns (x, y, z and the
/// ghosts' x shift), cut to one common length so that one bounds check
/// serves all loads of a group; box lengths and squared range.
/// `AVX512`: scan with the AVX-512 intrinsics of
/// [`avx512::scan`](super::avx512::scan) (only in the search compiled for
/// AVX-512).
#[derive(Clone, Copy)]
pub(super) struct Probe<'a, const AVX512: bool> {
    pub(super) columns: [&'a [f64]; 4],
    pub(super) lengths: [f64; 3],
    pub(super) range2: f64,
}

impl<'a> Probe<'a, false> {
    /// The probe of a search over `bins` with the range `range`.
    pub(super) fn new(bins: &'a Bins, lengths: DVec3, range: f64) -> Self {
        let columns = [&bins.x, &bins.y, &bins.z, &bins.shift_x];
        let len = columns.iter().map(|c| c.len()).min().unwrap_or(0);
        Probe {
            columns: columns.map(|c| &c[..len]),
            lengths: lengths.to_array(),
            range2: range * range,
        }
    }

    /// The same probe scanning with AVX-512 intrinsics; for the search
    /// compiled for AVX-512 only.
    #[cfg(target_arch = "x86_64")]
    pub(super) fn for_avx512(self) -> Probe<'a, true> {
        let Probe {
            columns,
            lengths,
            range2,
        } = self;
        Probe {
            columns,
            lengths,
            range2,
        }
    }
}

/// Mask of the first `len` lanes (all of them from `LANES` on): lanes past
/// a strip's end belong to other cells.
#[inline(always)]
pub(super) fn lane_limit(len: usize) -> usize {
    (1 << len.min(LANES)) - 1
}

/// The `LANES` entries of `column` from `first` on (the columns are
/// padded, so they exist).
#[inline(always)]
fn lanes<T: Copy + Default>(column: &[T], first: usize) -> [T; LANES] {
    let mut lanes = [T::default(); LANES];
    lanes.copy_from_slice(&column[first..first + LANES]);
    lanes
}

/// A group of [`LANES`] consecutive sorted entries: positions and x shifts.
pub(super) struct Group {
    p: [[f64; LANES]; 3],
    shift_x: [f64; LANES],
}

impl<const AVX512: bool> Probe<'_, AVX512> {
    /// The group of entries `first..first + LANES`; the x shifts only if
    /// `SHIFTED` (else zero).
    #[inline(always)]
    pub(super) fn group<const SHIFTED: bool>(&self, first: usize) -> Group {
        let [x, y, z, shift_x] = self.columns;
        Group {
            p: [lanes(x, first), lanes(y, first), lanes(z, first)],
            shift_x: if SHIFTED {
                lanes(shift_x, first)
            } else {
                [0.0; LANES]
            },
        }
    }

    /// Mask of the lanes of `group` closer than the range to `home`, seen
    /// through the strip's shift `(shift_x, shift_yz)`:
    /// `|L·((p_b − p_a) + shift)|² < range²` per lane, in the operation
    /// order of `Cell::separation`, squared as `(x² + y²) + z²`. Without `SHIFTED`
    /// (all shifts zero) the additions are left out: `d + 0 = d` exactly, up
    /// to the sign of a zero, which squaring removes. Every operand is a
    /// full group of lanes, so each step is one vector operation across
    /// lanes (not across axes).
    #[inline(always)]
    pub(super) fn close_lanes<const SHIFTED: bool>(
        &self,
        home: &Home,
        group: &Group,
        shift_yz: [f64; 2],
    ) -> usize {
        let shifts = [group.shift_x, [shift_yz[0]; LANES], [shift_yz[1]; LANES]];
        let axis = |a: usize| -> [f64; LANES] {
            let (p, home, length) = (&group.p[a], [home.p[a]; LANES], [self.lengths[a]; LANES]);
            std::array::from_fn(|k| {
                let d = p[k] - home[k];
                let d = length[k] * if SHIFTED { d + shifts[a][k] } else { d };
                d * d
            })
        };
        let (ax, ay, az) = (axis(0), axis(1), axis(2));
        let d2: [f64; LANES] = std::array::from_fn(|k| ax[k] + ay[k] + az[k]);
        let mut mask = 0;
        for (k, &d2) in d2.iter().enumerate() {
            mask |= usize::from(d2 < self.range2) << k;
        }
        mask
    }
}
