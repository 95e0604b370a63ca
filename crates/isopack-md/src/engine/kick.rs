//! The velocity kicks of velocity Verlet over all beads, written for the
//! compiler to vectorise. The last half-kick of a step and the first of the
//! next one read the same forces and cell lengths, so they can be done in
//! one pass ([`Kicks::Twice`]), which reads and writes the velocities once
//! instead of twice; each half-kick gives the bits it gives alone. The
//! loops: the bead vectors are read as flat arrays of
//! components, eight beads (24 components) per group, with one partial
//! kinetic sum per component slot (a single running sum would chain every
//! addition on the last), and no early exit (a failed check is rare; the
//! caller then looks for the bead). Compiled twice, portable and for
//! AVX-512F (at that level); the same IEEE operations either way, so the
//! same bits.

use glam::DVec3;
#[cfg(target_arch = "x86_64")]
use isopack_simd::Avx512;
use isopack_simd::Simd;

/// Beads per group.
pub(super) const GROUP: usize = 8;
/// Components per group.
const SLOTS: usize = 3 * GROUP;

/// How many half-kicks a pass applies, one after the other.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Kicks {
    Once,
    /// The last half-kick of a step, then the first of the next.
    Twice,
}

/// One half-kick of the translations, `ṡ += h m F / L` (m: the mobility, 0
/// or 1), or two in a row.
#[derive(Debug, Clone, Copy)]
pub(super) struct VelocityKick {
    pub h: f64,
    /// L, in a.
    pub lengths: DVec3,
    /// Largest allowed (L ṡ)², in (a/τ)².
    pub limit2: f64,
    pub kicks: Kicks,
}

/// Whether every bead stayed within the speed limit (false also for NaN)
/// after the first half-kick of a pass, and after the second (true when
/// there is none).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Within {
    pub first: bool,
    pub second: bool,
}

impl Within {
    pub const ALL: Within = Within {
        first: true,
        second: true,
    };

    pub fn and(self, other: Within) -> Within {
        Within {
            first: self.first & other.first,
            second: self.second & other.second,
        }
    }
}

/// Kicks `sdot` by `force`, at the level `simd`; returns Σ (L ṡ)² per axis
/// after the first half-kick, and whether every bead stayed within the
/// limit.
pub(super) fn kick_velocities(
    simd: Simd,
    kick: &VelocityKick,
    sdot: &mut [DVec3],
    mobility: &[f64],
    force: &[DVec3],
) -> (DVec3, Within) {
    let (sdot, force) = (flat_mut(sdot), flat(force));
    #[cfg(target_arch = "x86_64")]
    if let Some(token) = simd.avx512() {
        // SAFETY: an `Avx512` token exists only where run-time detection
        // found AVX-512F.
        #[allow(unsafe_code, reason = "calling the AVX-512 build")]
        return unsafe { velocities_avx512(token, kick, sdot, mobility, force) };
    }
    velocities(kick, sdot, mobility, force)
}

fn flat(v: &[DVec3]) -> &[f64] {
    bytemuck::cast_slice(v)
}

fn flat_mut(v: &mut [DVec3]) -> &mut [f64] {
    bytemuck::cast_slice_mut(v)
}

/// `v` repeated along the component slots of a group.
fn per_slot(v: DVec3) -> [f64; SLOTS] {
    std::array::from_fn(|q| v[q % 3])
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn velocities_avx512(
    _: Avx512,
    kick: &VelocityKick,
    sdot: &mut [f64],
    mobility: &[f64],
    force: &[f64],
) -> (DVec3, Within) {
    velocities(kick, sdot, mobility, force)
}

/// [`kick_velocities`] on flat components.
#[inline(always)]
fn velocities(
    kick: &VelocityKick,
    sdot: &mut [f64],
    mobility: &[f64],
    force: &[f64],
) -> (DVec3, Within) {
    match kick.kicks {
        Kicks::Once => velocities_times::<false>(kick, sdot, mobility, force),
        Kicks::Twice => velocities_times::<true>(kick, sdot, mobility, force),
    }
}

/// [`velocities`], kicking twice when `TWICE`.
#[inline(always)]
fn velocities_times<const TWICE: bool>(
    kick: &VelocityKick,
    sdot: &mut [f64],
    mobility: &[f64],
    force: &[f64],
) -> (DVec3, Within) {
    let mut sums = Sums {
        inv_l: per_slot(1.0 / kick.lengths),
        l: per_slot(kick.lengths),
        kinetic: [0.0; SLOTS],
        within: Within::ALL,
    };
    let mut v = sdot.chunks_exact_mut(SLOTS);
    let mut m = mobility.chunks_exact(GROUP);
    let mut f = force.chunks_exact(SLOTS);
    for ((v, m), f) in (&mut v).zip(&mut m).zip(&mut f) {
        sums.kick::<TWICE>(kick, v, m, f);
    }
    sums.kick::<TWICE>(kick, v.into_remainder(), m.remainder(), f.remainder());
    let axis = |c: usize| (0..GROUP).fold(0.0, |total, b| total + sums.kinetic[3 * b + c]);
    (DVec3::new(axis(0), axis(1), axis(2)), sums.within)
}

/// What the velocity kick carries from group to group.
struct Sums {
    /// 1/L and L along the component slots of a group.
    inv_l: [f64; SLOTS],
    l: [f64; SLOTS],
    /// Σ (L ṡ)² per component slot, after the first half-kick.
    kinetic: [f64; SLOTS],
    within: Within,
}

impl Sums {
    /// Kicks one group (or the last, shorter one), twice when `TWICE`:
    /// component slot q is component q % 3 of bead q / 3.
    #[inline(always)]
    fn kick<const TWICE: bool>(
        &mut self,
        kick: &VelocityKick,
        v: &mut [f64],
        m: &[f64],
        f: &[f64],
    ) {
        let mut v2 = [0.0; SLOTS];
        let mut again = [0.0; SLOTS];
        for q in 0..v.len() {
            let dv = ((kick.h * m[q / 3]) * f[q]) * self.inv_l[q];
            v[q] += dv;
            let real = v[q] * self.l[q];
            v2[q] = real * real;
            self.kinetic[q] += v2[q];
            if TWICE {
                v[q] += dv;
                let real = v[q] * self.l[q];
                again[q] = real * real;
            }
        }
        let within = |v2: &[f64; SLOTS], b: usize| {
            (v2[3 * b] + v2[3 * b + 1]) + v2[3 * b + 2] <= kick.limit2
        };
        for b in 0..m.len() {
            self.within.first &= within(&v2, b);
            if TWICE {
                self.within.second &= within(&again, b);
            }
        }
    }
}

/// Kicks `omega` by `hi m Γ` (`hi` = h/I), `kicks` times, at the level
/// `simd`; returns whether every spin is finite after the last kick (a spin
/// not finite after the first is not finite after the second).
pub(super) fn kick_spins(
    simd: Simd,
    hi: f64,
    kicks: Kicks,
    omega: &mut [DVec3],
    mobility: &[f64],
    torque: &[DVec3],
) -> bool {
    let (omega, torque) = (flat_mut(omega), flat(torque));
    #[cfg(target_arch = "x86_64")]
    if let Some(token) = simd.avx512() {
        // SAFETY: an `Avx512` token exists only where run-time detection
        // found AVX-512F.
        #[allow(unsafe_code, reason = "calling the AVX-512 build")]
        return unsafe { spins_avx512(token, hi, kicks, omega, mobility, torque) };
    }
    spins(hi, kicks, omega, mobility, torque)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn spins_avx512(
    _: Avx512,
    hi: f64,
    kicks: Kicks,
    omega: &mut [f64],
    mobility: &[f64],
    torque: &[f64],
) -> bool {
    spins(hi, kicks, omega, mobility, torque)
}

/// [`kick_spins`] on flat components.
#[inline(always)]
fn spins(hi: f64, kicks: Kicks, omega: &mut [f64], mobility: &[f64], torque: &[f64]) -> bool {
    match kicks {
        Kicks::Once => spins_times::<false>(hi, omega, mobility, torque),
        Kicks::Twice => spins_times::<true>(hi, omega, mobility, torque),
    }
}

/// [`spins`], kicking twice when `TWICE`.
#[inline(always)]
fn spins_times<const TWICE: bool>(
    hi: f64,
    omega: &mut [f64],
    mobility: &[f64],
    torque: &[f64],
) -> bool {
    let mut finite = true;
    let mut w = omega.chunks_exact_mut(SLOTS);
    let mut m = mobility.chunks_exact(GROUP);
    let mut t = torque.chunks_exact(SLOTS);
    for ((w, m), t) in (&mut w).zip(&mut m).zip(&mut t) {
        finite &= spin_group::<TWICE>(hi, w, m, t);
    }
    finite & spin_group::<TWICE>(hi, w.into_remainder(), m.remainder(), t.remainder())
}

/// Kicks one group of spins (twice when `TWICE`); returns whether all are
/// finite.
#[inline(always)]
fn spin_group<const TWICE: bool>(hi: f64, w: &mut [f64], m: &[f64], t: &[f64]) -> bool {
    let mut finite = true;
    for q in 0..w.len() {
        let dw = (hi * m[q / 3]) * t[q];
        w[q] += dw;
        if TWICE {
            w[q] += dw;
        }
        finite &= w[q].abs() < f64::INFINITY;
    }
    finite
}

#[cfg(test)]
mod tests {
    use super::*;
    use isopack_simd::Portable;

    const PORTABLE: Simd = Simd::Portable(Portable);

    fn beads(n: usize) -> (Vec<DVec3>, Vec<f64>, Vec<DVec3>) {
        let v = (0..n)
            .map(|b| DVec3::new(b as f64, -0.5, 0.25) * 1e-3)
            .collect();
        let m = (0..n).map(|b| f64::from(u8::from(b % 5 != 0))).collect();
        let f = (0..n).map(|b| DVec3::new(0.5, b as f64, -1.0)).collect();
        (v, m, f)
    }

    fn kick(h: f64, lengths: DVec3, kicks: Kicks) -> VelocityKick {
        VelocityKick {
            h,
            lengths,
            limit2: 1.0,
            kicks,
        }
    }

    /// The grouped sum equals the plain one to round-off, the kicked
    /// velocities are exactly the one-bead formula, and a NaN or a speeding
    /// bead is reported.
    #[test]
    fn velocity_kick_matches_the_formula() {
        let kick = kick(0.01, DVec3::new(10.0, 11.0, 12.0), Kicks::Once);
        for n in [0, 5, 8, 21] {
            let (mut v, m, f) = beads(n);
            let expected: Vec<DVec3> = (0..n)
                .map(|b| v[b] + (kick.h * m[b]) * f[b] * (1.0 / kick.lengths))
                .collect();
            let (sum, within) = kick_velocities(PORTABLE, &kick, &mut v, &m, &f);
            assert_eq!(v, expected);
            let plain: DVec3 = v.iter().map(|v| (*v * kick.lengths).powf(2.0)).sum();
            assert!((sum - plain).length() <= 1e-12 * plain.length());
            assert_eq!(within, Within::ALL);
        }
        let (mut v, m, mut f) = beads(21);
        f[13].y = f64::NAN; // a mobile bead (every fifth is frozen)
        assert!(!kick_velocities(PORTABLE, &kick, &mut v, &m, &f).1.first);
        let (mut v, m, mut f) = beads(21);
        f[19].x = 1e6; // mobile
        assert!(!kick_velocities(PORTABLE, &kick, &mut v, &m, &f).1.first);
    }

    /// A double kick is two single kicks, bit for bit, at every level this
    /// CPU has: the same velocities and spins, the kinetic sum and the
    /// speed check of the first; and the check after the second catches a
    /// bead that only the second pushes past the limit.
    #[test]
    fn a_double_kick_is_two_single_kicks() {
        let lengths = DVec3::new(9.0, 10.0, 13.0);
        let (once, twice) = (
            kick(0.37, lengths, Kicks::Once),
            kick(0.37, lengths, Kicks::Twice),
        );
        for simd in Simd::each_available() {
            for n in [0, 7, 8, 37] {
                let (mut a, m, f) = beads(n);
                let mut b = a.clone();
                let first = kick_velocities(simd, &once, &mut a, &m, &f);
                kick_velocities(simd, &once, &mut a, &m, &f);
                let both = kick_velocities(simd, &twice, &mut b, &m, &f);
                let first = (a, first.0, first.1.first);
                assert_eq!(first, (b, both.0, both.1.first), "{simd}, n = {n}");
                let (mut wa, m, t) = beads(n);
                let mut wb = wa.clone();
                kick_spins(simd, 0.3, Kicks::Once, &mut wa, &m, &t);
                kick_spins(simd, 0.3, Kicks::Once, &mut wa, &m, &t);
                assert!(kick_spins(simd, 0.3, Kicks::Twice, &mut wb, &m, &t));
                assert_eq!(wa, wb, "{simd}, n = {n}");
            }
            // Bead 6 (mobile) reaches 0.8 of the limit after one kick and
            // 1.6 after two.
            let (mut v, m, _) = beads(21);
            let mut f = vec![DVec3::ZERO; 21];
            v[6] = DVec3::ZERO;
            f[6] = DVec3::new(0.8 / 0.37, 0.0, 0.0);
            let (_, within) = kick_velocities(simd, &twice, &mut v, &m, &f);
            assert_eq!(
                within,
                Within {
                    first: true,
                    second: false
                },
                "{simd}"
            );
        }
    }

    /// Every level this CPU has (AVX-512 where available) gives the bits
    /// of the portable build.
    #[test]
    fn every_level_of_the_kicks_gives_the_portable_bits() {
        for kicks in [Kicks::Once, Kicks::Twice] {
            let kick = kick(0.37, DVec3::new(9.0, 10.0, 13.0), kicks);
            for simd in Simd::each_available() {
                let (mut a, m, f) = beads(37);
                let mut b = a.clone();
                let sums = (
                    velocities(&kick, flat_mut(&mut a), &m, flat(&f)),
                    kick_velocities(simd, &kick, &mut b, &m, &f),
                );
                assert_eq!(sums.0, sums.1, "{simd}");
                assert_eq!(a, b, "{simd}");
                let (mut wa, m, t) = beads(37);
                let mut wb = wa.clone();
                let portable = spins(0.3, kicks, flat_mut(&mut wa), &m, flat(&t));
                assert_eq!(portable, kick_spins(simd, 0.3, kicks, &mut wb, &m, &t));
                assert_eq!(wa, wb, "{simd}");
            }
        }
    }

    #[test]
    fn spin_kick_reports_a_non_finite_spin() {
        for kicks in [Kicks::Once, Kicks::Twice] {
            let (mut w, m, mut t) = beads(13);
            assert!(kick_spins(PORTABLE, 0.1, kicks, &mut w, &m, &t));
            t[12].z = f64::INFINITY;
            assert!(!kick_spins(PORTABLE, 0.1, kicks, &mut w, &m, &t));
        }
    }
}
