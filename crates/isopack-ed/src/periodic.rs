//! The periodic rectangular box in real coordinates, as the event loop needs
//! it: wrapping into `[0, L)` and the nearest image of a short separation.

use glam::DVec3;

/// Edge lengths of the cell with their halves, for branch-only nearest images.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeriodicBox {
    lengths: DVec3,
    half: DVec3,
}

impl PeriodicBox {
    /// A box of the given edge lengths (already validated by `Cell`).
    pub fn new(lengths: DVec3) -> Self {
        PeriodicBox {
            lengths,
            half: 0.5 * lengths,
        }
    }

    /// Edge lengths L.
    #[inline]
    pub fn lengths(&self) -> DVec3 {
        self.lengths
    }

    /// Nearest image of a separation that is off by at most one period along
    /// each axis (both ends within about one shell of the cell): one branch
    /// per axis instead of a rounding.
    #[inline]
    pub fn nearest_image(&self, d: DVec3) -> DVec3 {
        DVec3::new(
            image_1d(d.x, self.lengths.x, self.half.x),
            image_1d(d.y, self.lengths.y, self.half.y),
            image_1d(d.z, self.lengths.z, self.half.z),
        )
    }

    /// Position wrapped into `[0, L)` along every axis.
    #[inline]
    pub fn wrap(&self, r: DVec3) -> DVec3 {
        DVec3::new(
            wrap_1d(r.x, self.lengths.x),
            wrap_1d(r.y, self.lengths.y),
            wrap_1d(r.z, self.lengths.z),
        )
    }
}

#[inline]
fn image_1d(d: f64, l: f64, half: f64) -> f64 {
    if d > half {
        d - l
    } else if d < -half {
        d + l
    } else {
        d
    }
}

#[inline]
fn wrap_1d(x: f64, l: f64) -> f64 {
    let w = if x < 0.0 {
        x + l
    } else if x >= l {
        x - l
    } else {
        return x;
    };
    if (0.0..l).contains(&w) {
        w
    } else {
        // Far outside (never in the event loop) or `x + l` rounded up to `l`.
        let f = w - l * (w / l).floor();
        if f >= l {
            0.0
        } else {
            f
        }
    }
}
