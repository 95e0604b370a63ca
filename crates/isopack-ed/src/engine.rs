//! The event loop: delayed per-bead states, one scheduled event per bead, and
//! the three kinds of events (pair collision, shell exit, list rebuild).
//!
//! Invariant: every bead's scheduled event is no later than its next real
//! event. A bead's event is re-predicted whenever its own velocity changes;
//! an event whose partner has collided since the prediction is detected by
//! the partner's collision counter when it comes up, and replaced by the
//! runner-up of the same prediction (re-predicted only if that one was used
//! already). The runner-up is a valid schedule even if its own partner has
//! collided too: every pair of the bead whose partner has changed velocity
//! since is covered by the partner's own (later) prediction, and the pairs
//! and shell exit left unchanged are no earlier than the runner-up. A stale
//! runner-up is caught like any event when it comes up.

use glam::DVec3;
use isopack_core::{Cell, ParamError};

use crate::calendar::Calendar;
use crate::neighbours::Neighbours;
use crate::pairs::{PairColumns, CHUNK};
use crate::periodic::PeriodicBox;
use crate::predict::{collision_impulse, shell_exit_delay};
use crate::velocities::{maxwell_boltzmann, Thermal};
use crate::{EdError, EdState};

/// Partner value of a shell-exit event.
const SHELL: u32 = u32::MAX;
/// Partner value of a runner-up that is not known (already used).
const UNKNOWN: u32 = u32::MAX - 1;
/// Shell radius δ in diameters: the neighbour reach is σ + 2δ = 1.5σ.
const SHELL_FRACTION: f64 = 0.25;
/// Smallest usable shell (in diameters) when the cell forces a thinner one.
const MIN_SHELL_FRACTION: f64 = 0.02;
/// Shells are made this much (relative to σ) thinner than the list reach
/// allows, so that round-off in the exit time can never hide a pair.
const SHELL_MARGIN: f64 = 1e-9;

/// A bead's state at its own time `t` (delayed update), with its collision
/// count; one cache line.
#[derive(Debug, Clone, Copy)]
#[repr(C, align(64))]
struct Bead {
    r: DVec3,
    v: DVec3,
    t: f64,
    collisions: u64,
}

/// A predicted event of one bead.
#[derive(Debug, Clone, Copy)]
struct Event {
    time: f64,
    /// The partner bead, `SHELL` or `UNKNOWN`.
    partner: u32,
    /// The partner's collision count when the event was predicted.
    partner_collisions: u64,
}

impl Event {
    const UNKNOWN: Event = Event {
        time: f64::INFINITY,
        partner: UNKNOWN,
        partner_collisions: 0,
    };
}

/// A bead's scheduled event and the runner-up of the same prediction.
#[derive(Debug, Clone, Copy)]
struct Plan {
    first: Event,
    runner_up: Event,
}

/// The two smallest delays offered so far with their list positions
/// (`SHELL` for the shell exit, `UNKNOWN` for none); ties keep the first.
struct TwoEarliest {
    first: (f64, u32),
    runner_up: (f64, u32),
}

impl TwoEarliest {
    fn new(shell_exit: f64) -> Self {
        TwoEarliest {
            first: (shell_exit, SHELL),
            runner_up: (f64::INFINITY, UNKNOWN),
        }
    }

    #[inline]
    fn offer(&mut self, delay: f64, at: u32) {
        if delay < self.runner_up.0 {
            if delay < self.first.0 {
                self.runner_up = self.first;
                self.first = (delay, at);
            } else {
                self.runner_up = (delay, at);
            }
        }
    }
}

/// Why [`HardSpheres::run`] returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Stop {
    /// The clock reached `Limits::until_time`; all beads are synchronised.
    Time,
    /// The total collision count reached `Limits::max_collisions`.
    Collisions,
    /// The kinetic energy exceeded `Limits::max_kinetic_energy`.
    KineticEnergy,
}

/// When [`HardSpheres::run`] must stop; whichever comes first.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Limits {
    pub until_time: f64,
    pub max_collisions: u64,
    pub max_kinetic_energy: f64,
}

/// Elastic hard spheres of common diameter σ(t) = σ_ref + g (t − t_ref) in a
/// periodic rectangular cell, advanced event by event (bead mass m = 1).
///
/// Conserves momentum and, at g = 0, kinetic energy up to round-off;
/// with g > 0 each collision adds `g·Δp` of kinetic energy (LS). Lengths are
/// in the units of the cell, velocities in length per time unit.
#[derive(Debug, Clone)]
pub struct HardSpheres {
    cell: Cell,
    pbox: PeriodicBox,
    beads: Vec<Bead>,
    plans: Vec<Plan>,
    calendar: Calendar,
    neighbours: Neighbours,
    /// Scratch columns of the pairs being predicted.
    pairs: Box<PairColumns>,
    /// Shell radius δ and the diameter σ₀ at which the lists were built.
    shell: f64,
    sigma_lists: f64,
    sigma_ref: f64,
    t_ref: f64,
    growth: f64,
    clock: f64,
    collisions: u64,
    /// Σ over collisions of r_ij·Δp_j (collisional virial, m = 1).
    virial: f64,
    /// Kinetic energy Σ v²/2, updated per collision.
    kinetic: f64,
}

impl HardSpheres {
    /// Beads of diameter `diameter` at fractional positions `positions` in
    /// `cell`, with the given velocities, at time 0 and without growth.
    ///
    /// Errors: fewer than 2 beads, mismatched lengths, non-finite input, a
    /// pair closer than `diameter`, or a cell too small for the neighbour grid.
    pub fn new(
        cell: Cell,
        positions: &[DVec3],
        velocities: &[DVec3],
        diameter: f64,
    ) -> Result<Self, EdError> {
        let n = positions.len();
        if n < 2 {
            return Err(EdError::TooFewBeads { n });
        }
        if velocities.len() != n {
            return Err(EdError::LengthMismatch {
                positions: n,
                velocities: velocities.len(),
            });
        }
        ParamError::positive("diameter", diameter)?;
        let pbox = PeriodicBox::new(cell.lengths());
        let beads = positions
            .iter()
            .zip(velocities)
            .enumerate()
            .map(|(bead, (&s, &v))| {
                if !s.is_finite() {
                    return Err(EdError::NonFinite {
                        bead,
                        field: "position",
                    });
                }
                if !v.is_finite() {
                    return Err(EdError::NonFinite {
                        bead,
                        field: "velocity",
                    });
                }
                Ok(Bead {
                    r: pbox.wrap(cell.to_real(s)),
                    v,
                    t: 0.0,
                    collisions: 0,
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let kinetic = beads.iter().map(|b| 0.5 * b.v.length_squared()).sum();
        let (shell, neighbours) = build_lists(&pbox, &beads, diameter)?;
        let mut hs = HardSpheres {
            cell,
            pbox,
            beads,
            plans: vec![
                Plan {
                    first: Event::UNKNOWN,
                    runner_up: Event::UNKNOWN,
                };
                n
            ],
            calendar: Calendar::new(n),
            neighbours,
            pairs: PairColumns::new(),
            shell,
            sigma_lists: diameter,
            sigma_ref: diameter,
            t_ref: 0.0,
            growth: 0.0,
            clock: 0.0,
            collisions: 0,
            virial: 0.0,
            kinetic,
        };
        hs.check_no_overlap()?;
        hs.schedule_all();
        Ok(hs)
    }

    /// As [`HardSpheres::new`] with seeded Maxwell–Boltzmann velocities of
    /// zero total momentum and kinetic energy exactly `(3/2) n kT`.
    pub fn with_maxwell_velocities(
        cell: Cell,
        positions: &[DVec3],
        diameter: f64,
        thermal: Thermal,
    ) -> Result<Self, EdError> {
        let v = maxwell_boltzmann(positions.len(), thermal)?;
        HardSpheres::new(cell, positions, &v, diameter)
    }

    /// Number of beads n.
    pub fn len(&self) -> usize {
        self.beads.len()
    }

    /// Always false: a system has at least two beads.
    pub fn is_empty(&self) -> bool {
        self.beads.is_empty()
    }

    /// Current time (time of the last processed event or stop).
    pub fn time(&self) -> f64 {
        self.clock
    }

    /// Diameter σ at the current time.
    pub fn diameter(&self) -> f64 {
        self.sigma_at(self.clock)
    }

    /// Diameter growth rate g = dσ/dt (0 at constant volume).
    pub fn growth_rate(&self) -> f64 {
        self.growth
    }

    /// Solid fraction Φ = n π σ³ / (6 V) at the current time.
    pub fn solid_fraction(&self) -> f64 {
        self.cell().solid_fraction(self.len(), self.diameter())
    }

    /// The periodic cell.
    pub fn cell(&self) -> Cell {
        self.cell
    }

    /// Total number of pair collisions so far.
    pub fn collisions(&self) -> u64 {
        self.collisions
    }

    /// Collisions per bead: the mean over beads of the number of collisions
    /// each took part in, `2 N_coll / n`.
    pub fn collisions_per_bead(&self) -> f64 {
        2.0 * self.collisions as f64 / self.len() as f64
    }

    /// Kinetic energy Σ v²/2 (m = 1), summed afresh from the velocities.
    pub fn kinetic_energy(&self) -> f64 {
        self.beads.iter().map(|b| 0.5 * b.v.length_squared()).sum()
    }

    /// Temperature kT = 2 E_kin / (3 n).
    pub fn temperature(&self) -> f64 {
        2.0 * self.kinetic_energy() / (3.0 * self.len() as f64)
    }

    /// Total momentum Σ v (m = 1).
    pub fn momentum(&self) -> DVec3 {
        self.beads.iter().map(|b| b.v).sum()
    }

    /// Collisional virial accumulated so far: Σ over collisions of
    /// `r_ij·Δp_j` (m = 1); its rate gives the excess pressure.
    pub fn collisional_virial(&self) -> f64 {
        self.virial
    }

    /// The state synchronised to the current time: cell, fractional
    /// positions wrapped into `[0,1)³`, velocities, diameter and time.
    pub fn state(&mut self) -> EdState {
        self.synchronise();
        let cell = self.cell();
        EdState {
            cell,
            positions: self
                .beads
                .iter()
                .map(|b| Cell::wrap(cell.to_frac(b.r)))
                .collect(),
            velocities: self.beads.iter().map(|b| b.v).collect(),
            diameter: self.diameter(),
            time: self.clock,
        }
    }

    /// Running kinetic energy (updated per collision, exact at g = 0).
    pub(crate) fn running_kinetic_energy(&self) -> f64 {
        self.kinetic
    }

    /// Sets the diameter growth rate from now on and re-predicts every event.
    pub(crate) fn set_growth_rate(&mut self, growth: f64) -> Result<(), EdError> {
        ParamError::non_negative("growth_rate", growth)?;
        self.sigma_ref = self.diameter();
        self.t_ref = self.clock;
        self.growth = growth;
        self.rebuild_lists()
    }

    /// Multiplies every velocity by `factor` now and re-predicts every event.
    pub(crate) fn scale_velocities(&mut self, factor: f64) {
        self.synchronise();
        self.beads.iter_mut().for_each(|b| b.v *= factor);
        self.kinetic = self.kinetic_energy();
        self.schedule_all();
    }

    /// Processes events until one of the limits is reached.
    pub(crate) fn run(&mut self, limits: &Limits) -> Result<Stop, EdError> {
        loop {
            let Some((i, t)) = self.calendar.first() else {
                return Err(EdError::NoEvents { time: self.clock });
            };
            let rebuild_at = self.list_rebuild_time();
            let barrier = limits.until_time.min(rebuild_at);
            if t > barrier || t == f64::INFINITY {
                if barrier == f64::INFINITY {
                    return Err(EdError::NoEvents { time: self.clock });
                }
                self.clock = barrier;
                if limits.until_time <= rebuild_at {
                    self.synchronise();
                    return Ok(Stop::Time);
                }
                self.rebuild_lists()?;
                continue;
            }
            self.clock = t;
            let event = self.plans[i].first;
            if event.partner == SHELL {
                self.recentre(i);
                continue;
            }
            let j = event.partner as usize;
            if self.beads[j].collisions != event.partner_collisions {
                self.promote_runner_up(i);
                continue;
            }
            self.collide(i, j);
            if self.collisions >= limits.max_collisions {
                return Ok(Stop::Collisions);
            }
            if self.kinetic > limits.max_kinetic_energy {
                return Ok(Stop::KineticEnergy);
            }
        }
    }

    fn sigma_at(&self, t: f64) -> f64 {
        self.sigma_ref + self.growth * (t - self.t_ref)
    }

    /// Time at which growth has used half of every shell (`σ − σ₀ = δ`): the
    /// lists are then rebuilt around the current positions.
    fn list_rebuild_time(&self) -> f64 {
        if self.growth > 0.0 {
            self.t_ref + (self.sigma_lists + self.shell - self.sigma_ref) / self.growth
        } else {
            f64::INFINITY
        }
    }

    /// Moves bead `i` to the current time. Not wrapped: a bead is wrapped
    /// only when its shell is recentred, which keeps its listed images.
    #[inline]
    fn advance(&mut self, i: usize) {
        let b = &mut self.beads[i];
        b.r += b.v * (self.clock - b.t);
        b.t = self.clock;
    }

    fn synchronise(&mut self) {
        for i in 0..self.beads.len() {
            self.advance(i);
        }
    }

    fn collide(&mut self, i: usize, j: usize) {
        self.advance(i);
        self.advance(j);
        let (bi, bj) = (self.beads[i], self.beads[j]);
        let dr = self.pbox.nearest_image(bj.r - bi.r);
        let distance = dr.length();
        let normal = dr / distance;
        let q = collision_impulse(normal, bj.v - bi.v, self.growth);
        self.beads[i].v -= q * normal;
        self.beads[j].v += q * normal;
        // ΔE_kin = q (v_n + q) = q g exactly, since q = g − v_n.
        self.kinetic += q * self.growth;
        self.virial += distance * q;
        self.beads[i].collisions += 1;
        self.beads[j].collisions += 1;
        self.collisions += 1;
        self.schedule(i);
        self.schedule(j);
    }

    fn recentre(&mut self, i: usize) {
        self.advance(i);
        let r = self.pbox.wrap(self.beads[i].r);
        self.beads[i].r = r;
        self.neighbours.recentre(&self.pbox, i, r);
        self.schedule(i);
    }

    /// Rebuilds every list around the synchronised positions for the current
    /// diameter and re-predicts every event.
    fn rebuild_lists(&mut self) -> Result<(), EdError> {
        self.synchronise();
        for b in &mut self.beads {
            b.r = self.pbox.wrap(b.r);
        }
        let sigma = self.diameter();
        let (shell, neighbours) = build_lists(&self.pbox, &self.beads, sigma)?;
        self.shell = shell;
        self.neighbours = neighbours;
        self.sigma_lists = sigma;
        self.schedule_all();
        Ok(())
    }

    /// Re-predicts every bead and rebuilds the calendar around the new times.
    fn schedule_all(&mut self) {
        let times: Vec<f64> = (0..self.beads.len())
            .map(|i| {
                self.plans[i] = self.predict(i);
                self.plans[i].first.time
            })
            .collect();
        self.calendar.rebuild(&times, self.clock);
    }

    #[inline]
    fn schedule(&mut self, i: usize) {
        self.plans[i] = self.predict(i);
        self.calendar.set(i, self.plans[i].first.time);
    }

    /// Bead `i`'s event is void (its partner has collided): schedules the
    /// runner-up (see the module doc), or re-predicts if it was used.
    ///
    /// Checking the runner-up's partner here and re-predicting at once was
    /// slower: a stale runner-up often never comes up, because the bead
    /// collides before and is re-predicted then anyway.
    fn promote_runner_up(&mut self, i: usize) {
        let next = self.plans[i].runner_up;
        if next.partner == UNKNOWN {
            self.schedule(i);
        } else {
            self.plans[i] = Plan {
                first: next,
                runner_up: Event::UNKNOWN,
            };
            self.calendar.set(i, next.time);
        }
    }

    /// The two earliest events of bead `i` from now among its shell exit
    /// and collisions with its listed neighbours (ties: list order).
    #[inline]
    fn predict(&mut self, i: usize) -> Plan {
        let now = self.clock;
        let bi = self.beads[i];
        let ri = bi.r + bi.v * (now - bi.t);
        let sigma = self.sigma_at(now);
        let budget = self.shell - 0.5 * (sigma - self.sigma_lists) - SHELL_MARGIN * sigma;
        let offset = ri - self.neighbours.centre(i);
        let shell_exit = shell_exit_delay(offset, bi.v, budget, self.growth);
        let mut earliest = TwoEarliest::new(shell_exit);
        let (beads, neighbours) = (&self.beads, &self.neighbours);
        let list = neighbours.of(i);
        for (batch, entries) in list.chunks(CHUNK).enumerate() {
            self.pairs.gather(entries, |e| {
                let (j, shift) = neighbours.entry(e);
                let bj = &beads[j];
                (bj.r + bj.v * (now - bj.t) - ri + shift, bj.v - bi.v)
            });
            for (k, &delay) in self.pairs.delays(sigma, self.growth).iter().enumerate() {
                earliest.offer(delay, (batch * CHUNK + k) as u32);
            }
        }
        let event = |(delay, at): (f64, u32)| {
            let (partner, partner_collisions) = match at {
                SHELL | UNKNOWN => (at, 0),
                at => {
                    let j = neighbours.entry(list[at as usize]).0;
                    (j as u32, beads[j].collisions)
                }
            };
            Event {
                time: now + delay,
                partner,
                partner_collisions,
            }
        };
        Plan {
            first: event(earliest.first),
            runner_up: event(earliest.runner_up),
        }
    }

    /// Fails on the first pair (in bead order) closer than the diameter.
    fn check_no_overlap(&self) -> Result<(), EdError> {
        let sigma = self.diameter();
        for i in 0..self.len() {
            for &e in self.neighbours.of(i) {
                let (j, shift) = self.neighbours.entry(e);
                let d = (self.beads[j].r - self.beads[i].r + shift).length();
                if j > i && d < sigma {
                    return Err(EdError::Overlap {
                        i,
                        j,
                        distance: d,
                        diameter: sigma,
                    });
                }
            }
        }
        Ok(())
    }
}

/// Shell radius for diameter `sigma` (0.25σ, thinner in a small cell) and
/// the lists around the beads' current positions.
fn build_lists(
    pbox: &PeriodicBox,
    beads: &[Bead],
    sigma: f64,
) -> Result<(f64, Neighbours), EdError> {
    let l = pbox.lengths().min_element();
    let shell = (SHELL_FRACTION * sigma).min(0.5 * (l / 3.0 - sigma) * (1.0 - 1e-9));
    if shell < MIN_SHELL_FRACTION * sigma {
        let axis = pbox.lengths().min_position();
        return Err(EdError::CellTooSmall {
            axis,
            length: l,
            needed: 3.0 * (1.0 + 2.0 * MIN_SHELL_FRACTION) * sigma,
        });
    }
    let centres: Vec<DVec3> = beads.iter().map(|b| b.r).collect();
    let neighbours = Neighbours::build(pbox, sigma + 2.0 * shell, &centres)?;
    Ok((shell, neighbours))
}
