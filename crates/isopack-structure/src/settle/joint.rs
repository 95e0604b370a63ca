//! Group settling: every rattler moves at once under its own force, the
//! backbone frozen, frictionless rigid contacts, until all are at rest.
//!
//! The one-by-one pass ([`super`]) cannot fix rattlers that lean on each
//! other (each waits for the other). This is the paper's dynamics itself in
//! the limit it describes: a vanishing force makes the motion overdamped
//! (velocity = force, inertia negligible) and the contacts rigid. It is
//! integrated by Moreau's time stepping: each step the velocities v_i
//! minimise Σ |v_i − f_i|² under the non-penetration constraint
//! g + Δt (v_i − v_j)·n ≥ 0 of every pair near contact (gap g, normal n
//! from j to i), so each rattler moves along its force projected on its
//! active contacts, a rattler–rattler contact acting on both. The
//! multipliers λ ≥ 0 of the constraints are the contact forces
//! (compressive by construction), v_i = f_i + Σ λ n; they solve a linear
//! complementarity problem, here by projected Gauss–Seidel. Since
//! |x| ≥ x·n, a step meeting the linearised constraints creates no overlap.
//!
//! Equilibrium: the force residual |f_i + Σ λ n| of every rattler (its
//! velocity) below [`REST`] times its applied force (a unit vector).

use isopack_core::{Cell, DVec3};

/// Time step, in a per unit force: the longest move of a rattler in one
/// step is 0.01 a.
const DT: f64 = 0.01;
/// Pairs closer than a(1 + SKIN) get a constraint.
const SKIN: f64 = 0.5;
/// Frozen beads within this distance (in a) are listed once per rattler;
/// the list is renewed when the rattler has moved FAR − 1 − SKIN from
/// where it was made.
const FAR: f64 = 2.5;
/// At rest when every force residual is below this (the forces are unit).
pub(super) const REST: f64 = 1e-9;
/// Projected Gauss–Seidel stops when no force changed by more than this.
const SWEEP_TOL: f64 = 1e-15;
/// A rattler that has moved farther than this (in a) has left its cage:
/// the backbone does not hold it (a packing far from jammed), and the
/// settling stops with the rattlers still moving counted unsettled,
/// rather than letting them fall through the packing.
const ESCAPE: f64 = 1.0;
/// Most Gauss–Seidel sweeps in one step.
const MAX_SWEEPS: usize = 1000;
/// A constraint whose force exceeds this at rest is a contact.
const CONTACT_FORCE: f64 = 1e-12;

/// The rattlers at rest (or where the step budget left them).
pub(super) struct Rest {
    /// Contacts `(rattler, other bead, normal force)`, the force in units
    /// of the applied one; a rattler–rattler contact appears once.
    pub contacts: Vec<(u32, u32, f64)>,
    /// Force residual |f + Σ λ n| of each rattler, in its order.
    pub residual: Vec<f64>,
}

/// A pair near contact: rattler `a` and bead `bead` (rattler `b` when it
/// moves too) whose centre is at `r[bead] + offset` (a periodic image).
struct Constraint {
    a: usize,
    b: Option<usize>,
    bead: usize,
    offset: DVec3,
    lambda: f64,
}

/// Frozen beads near one rattler, as (bead, image offset).
struct FarList {
    origin: DVec3,
    beads: Vec<(usize, DVec3)>,
}

/// The moving rattlers and the frozen world around them.
pub(super) struct Group<'a> {
    pub cell: Cell,
    /// Real positions of all beads (rattlers updated in place).
    pub r: &'a mut [DVec3],
    /// Beads that never move (the backbone).
    pub frozen: &'a [bool],
    /// The rattlers, and the unit force on each.
    pub moving: &'a [u32],
    pub forces: &'a [DVec3],
}

impl Group<'_> {
    /// Moves every rattler at once until all are at rest or `max_steps`
    /// steps are spent.
    pub fn relax(&mut self, max_steps: usize) -> Rest {
        let mut far: Vec<FarList> = self.moving.iter().map(|&i| self.far_list(i)).collect();
        let mut built: Vec<DVec3> = Vec::new();
        let mut constraints = Vec::new();
        let mut residual = vec![f64::INFINITY; self.moving.len()];
        let start: Vec<DVec3> = self.moving.iter().map(|&i| self.r[i as usize]).collect();
        for _ in 0..max_steps {
            if self.needs_rebuild(&built) {
                constraints = self.constraints(&mut far);
                built = self.moving.iter().map(|&i| self.r[i as usize]).collect();
            }
            let v = self.velocities(&mut constraints);
            residual = v.iter().map(|v| v.length()).collect();
            if residual.iter().all(|&x| x <= REST) {
                break;
            }
            for (&i, v) in self.moving.iter().zip(&v) {
                self.r[i as usize] += DT * *v;
            }
            if self.escaped(&start) {
                break;
            }
        }
        // Only rattlers at rest have contacts: one given up is still moving.
        let at_rest = |k: usize| residual[k] <= REST;
        let contacts = constraints
            .iter()
            .filter(|c| c.lambda > CONTACT_FORCE && at_rest(c.a) && c.b.is_none_or(at_rest))
            .map(|c| (self.moving[c.a], c.bead as u32, c.lambda))
            .collect();
        Rest { contacts, residual }
    }

    /// True when a rattler is farther than [`ESCAPE`] from `start`.
    fn escaped(&self, start: &[DVec3]) -> bool {
        (self.moving.iter().zip(start)).any(|(&i, &at)| (self.r[i as usize] - at).length() > ESCAPE)
    }

    /// True before the first build and when a rattler has moved SKIN/2
    /// since the last (a pair then closes by at most SKIN).
    fn needs_rebuild(&self, built: &[DVec3]) -> bool {
        built.is_empty()
            || self
                .moving
                .iter()
                .zip(built)
                .any(|(&i, &at)| (self.r[i as usize] - at).length() > 0.5 * SKIN)
    }

    fn far_list(&self, i: u32) -> FarList {
        let origin = self.r[i as usize];
        let beads = (0..self.r.len())
            .filter(|&j| self.frozen[j])
            .flat_map(|j| {
                images(self.cell, origin, self.r[j], FAR)
                    .into_iter()
                    .map(move |o| (j, o))
            })
            .collect();
        FarList { origin, beads }
    }

    /// The constraints of every pair closer than 1 + SKIN, renewing the
    /// far lists of rattlers that left theirs.
    fn constraints(&self, far: &mut [FarList]) -> Vec<Constraint> {
        let reach = 1.0 + SKIN;
        let mut out = Vec::new();
        for (a, &i) in self.moving.iter().enumerate() {
            let p = self.r[i as usize];
            if (p - far[a].origin).length() > FAR - reach {
                far[a] = self.far_list(i);
            }
            for &(bead, offset) in &far[a].beads {
                if (self.r[bead] + offset - p).length() < reach {
                    out.push(Constraint {
                        a,
                        b: None,
                        bead,
                        offset,
                        lambda: 0.0,
                    });
                }
            }
            for (b, &j) in self.moving.iter().enumerate().skip(a + 1) {
                for offset in images(self.cell, p, self.r[j as usize], reach) {
                    out.push(Constraint {
                        a,
                        b: Some(b),
                        bead: j as usize,
                        offset,
                        lambda: 0.0,
                    });
                }
            }
        }
        out
    }

    /// Solves one step's complementarity problem by projected
    /// Gauss–Seidel (forces warm-started from the last step) and returns
    /// the rattlers' velocities f + Σ λ n.
    fn velocities(&self, constraints: &mut [Constraint]) -> Vec<DVec3> {
        // Normal (from the other bead to the rattler), gap/Δt, and the
        // inverse of the pair's effective mobility.
        let geometry: Vec<(DVec3, f64, f64)> = constraints
            .iter()
            .map(|c| {
                let d = self.r[self.moving[c.a] as usize] - (self.r[c.bead] + c.offset);
                let dist = d.length();
                let mobility = if c.b.is_some() { 2.0 } else { 1.0 };
                (d / dist, (dist - 1.0) / DT, 1.0 / mobility)
            })
            .collect();
        let mut v = self.forces.to_vec();
        for (c, &(n, _, _)) in constraints.iter().zip(&geometry) {
            v[c.a] += c.lambda * n;
            if let Some(b) = c.b {
                v[b] -= c.lambda * n;
            }
        }
        for _ in 0..MAX_SWEEPS {
            let mut change: f64 = 0.0;
            for (c, &(n, rate, inverse)) in constraints.iter_mut().zip(&geometry) {
                let closing = (v[c.a] - c.b.map_or(DVec3::ZERO, |b| v[b])).dot(n);
                let lambda = (c.lambda - (rate + closing) * inverse).max(0.0);
                let delta = lambda - c.lambda;
                if delta != 0.0 {
                    c.lambda = lambda;
                    v[c.a] += delta * n;
                    if let Some(b) = c.b {
                        v[b] -= delta * n;
                    }
                    change = change.max(delta.abs());
                }
            }
            if change <= SWEEP_TOL {
                break;
            }
        }
        v
    }
}

/// Offsets `o` (lattice vectors) such that the image `q + o` of a bead at
/// `q` is closer than `reach` to `p`: the nearest image, and in a cell
/// shorter than 2·reach the neighbouring ones too.
fn images(cell: Cell, p: DVec3, q: DVec3, reach: f64) -> Vec<DVec3> {
    let lengths = cell.lengths();
    let d = q - p;
    let nearest = lengths * (d / lengths).round();
    let shifts: &[f64] = if lengths.min_element() < 2.0 * reach {
        &[-1.0, 0.0, 1.0]
    } else {
        &[0.0]
    };
    let mut out = Vec::new();
    for &x in shifts {
        for &y in shifts {
            for &z in shifts {
                let offset = lengths * DVec3::new(x, y, z) - nearest;
                if (d + offset).length() < reach {
                    out.push(offset);
                }
            }
        }
    }
    out
}
