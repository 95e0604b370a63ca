//! Definition II of the paper (Sec. III E 1): rattlers fixed onto the
//! frozen backbone, each resting on three contacts.
//!
//! The paper does it with MD: backbone frozen, a small isotropically
//! distributed random force on each rattler, frictionless contacts, until
//! equilibrium. With a vanishing force the motion is quasi-static
//! (overdamped) and contacts are rigid, so each rattler follows its force
//! projected onto the tangent cone of its contacts, which this module
//! integrates exactly, event by event:
//! - no contact: a straight line along the force until it touches a bead;
//! - one contact: the great circle of the touched sphere (radius a around
//!   its centre) in the plane of the normal and the force, until a second
//!   contact or until the normal force vanishes (the bead rolls off: one
//!   contact on a convex sphere is never stable);
//! - two contacts: the circle where the two spheres meet, in the direction
//!   of the force, until a third contact or until one normal force
//!   vanishes;
//! - at rest when the force lies in the cone of the contact normals
//!   (generically three), found by projecting it onto that cone.
//!
//! Rattlers are first settled one after the other (increasing index). A
//! moving rattler treats every other bead as a rigid obstacle; it is fixed
//! when all of its supports are backbone beads or rattlers already fixed.
//! One resting against a rattler not yet fixed waits for the next pass;
//! passes repeat until every rattler is fixed or a pass changes nothing.
//! Groups of rattlers that lean on each other are left waiting by this
//! pass; the group settling of [`joint`] then moves every rattler at once
//! from there (those at rest stay, the waiting ones find their rest
//! together), and its contacts and forces are the result.

mod joint;

use std::collections::HashSet;

use isopack_core::{Beads, Cell, DVec3, Packing, ParamError};

use crate::network::contact_distribution;
use crate::pairs::pairs_within;
use crate::{Backbone, StructureError};

/// Obstacles farther than this from the rattler's centre (in a) are
/// ignored during one path: a path stays within 2a of its start and a hit
/// is within a of the path.
const GATHER: f64 = 3.0;
/// Longest straight flight before the obstacles are gathered again, in a.
const FLIGHT_MAX: f64 = 1.0;
/// A bead is touching when centres are closer than a(1 + this).
const TOUCH: f64 = 1e-9;
/// Path parameters below this are the point where the path starts.
const EPS: f64 = 1e-12;
/// At rest when the projected force is below this (the force is a unit
/// vector).
const REST: f64 = 1e-10;
/// Passes over the rattlers waiting for a support to be fixed.
const MAX_PASSES: usize = 64;
/// Steps of the group settling ([`joint`]) before it gives up.
const MAX_STEPS: usize = 100_000;

/// Parameters of [`settle_rattlers`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SettleParams {
    /// Seed of the random force directions (uniform on the sphere).
    pub seed: u64,
    /// Most path segments one rattler may take in one pass.
    pub max_events: usize,
}

impl SettleParams {
    /// Seeded, with a generous segment budget (a rattler needs a handful).
    pub fn new(seed: u64) -> Self {
        SettleParams {
            seed,
            max_events: 10_000,
        }
    }
}

/// Rattlers fixed onto the backbone (definition II).
#[derive(Debug, Clone, PartialEq)]
pub struct Settled {
    /// Fractional positions after settling (backbone beads unchanged).
    pub s: Vec<DVec3>,
    /// The new contacts, `(rattler, other bead)`; a contact between two
    /// rattlers appears once.
    pub contacts: Vec<(u32, u32)>,
    /// The normal force of each contact, in units of the force applied to
    /// a rattler (compressive, > 0).
    pub forces: Vec<f64>,
    /// Contacts per bead under definition II: the backbone's contacts
    /// (definition I) plus the new ones, counted at both ends.
    pub valence: Vec<u32>,
    /// New contacts between two rattlers (N_rr of eq. 33).
    pub rattler_pairs: usize,
    /// Rattlers not at rest when the step budget ran out (force residual
    /// above 1e-9 of the applied force); their contacts are counted.
    pub unsettled: Vec<u32>,
    /// The largest force residual |f + Σ λ n| of a rattler, relative to its
    /// applied force.
    pub max_residual: f64,
}

impl Settled {
    /// x_i under definition II: fraction of beads with i contacts.
    pub fn contact_distribution(&self) -> Vec<f64> {
        contact_distribution(&self.valence)
    }

    /// z^II = 2 N_c^II / n.
    pub fn z(&self) -> f64 {
        let total: u64 = self.valence.iter().map(|&v| v as u64).sum();
        total as f64 / self.valence.len().max(1) as f64
    }

    /// `packing` with its rattlers at their settled positions, at rest,
    /// and the backbone's contacts only (the rattlers' old contacts no
    /// longer hold; their new ones are [`Settled::contacts`]).
    pub fn packing(&self, packing: &Packing, backbone: &Backbone) -> Packing {
        let kept = &backbone.in_backbone;
        Packing {
            beads: Beads::at_rest(self.s.clone()),
            contacts: (packing.contacts.iter())
                .filter(|c| kept[c.i as usize] && kept[c.j as usize])
                .cloned()
                .collect(),
            ..packing.clone()
        }
    }

    /// Contacts per bead under definition II when every other pair of
    /// beads closer than a(1 + `gap`) counts as a contact too: what a
    /// geometric count at a resolution of `gap` (in a, ≥ 0) would report.
    /// `packing` and `backbone` are the ones that were settled.
    pub fn valence_within(
        &self,
        packing: &Packing,
        backbone: &Backbone,
        gap: f64,
    ) -> Result<Vec<u32>, StructureError> {
        ParamError::non_negative("gap", gap)?;
        if backbone.n() != packing.n() || self.s.len() != packing.n() {
            return Err(StructureError::ForeignBackbone);
        }
        let key = |i: u32, j: u32| (i.min(j), i.max(j));
        let counted: HashSet<(u32, u32)> = (backbone.contacts.iter())
            .map(|&c| key(packing.contacts[c].i, packing.contacts[c].j))
            .chain(self.contacts.iter().map(|&(i, j)| key(i, j)))
            .collect();
        let mut valence = self.valence.clone();
        let settled = self.packing(packing, backbone);
        for pair in pairs_within(&settled, 1.0 + gap, &vec![true; packing.n()])? {
            if pair.branch.length() < 1.0 + gap && !counted.contains(&key(pair.i, pair.j)) {
                valence[pair.i as usize] += 1;
                valence[pair.j as usize] += 1;
            }
        }
        Ok(valence)
    }
}

/// Settles every rattler of `backbone` onto it (see the module doc), each
/// under a random force direction drawn from `params.seed`.
/// `backbone` must be [`Backbone::identify`]'s for this packing.
pub fn settle_rattlers(
    packing: &Packing,
    backbone: &Backbone,
    params: SettleParams,
) -> Result<Settled, StructureError> {
    settle_rattlers_under(
        packing,
        backbone,
        |b| random_direction(params.seed, b),
        params.max_events,
    )
}

/// [`settle_rattlers`] with the force direction of each rattler given by
/// `force(bead)` (normalised here; e.g. all downwards, as under gravity).
/// A zero or non-finite force is a parameter error.
pub fn settle_rattlers_under(
    packing: &Packing,
    backbone: &Backbone,
    force: impl Fn(u32) -> DVec3,
    max_events: usize,
) -> Result<Settled, StructureError> {
    packing.validate()?;
    if backbone.n() != packing.n() {
        return Err(StructureError::ForeignBackbone);
    }
    let forces: Vec<DVec3> = backbone
        .rattlers
        .iter()
        .map(|&b| {
            let f = force(b);
            let length = f.length();
            ParamError::positive("rattler force", length)?;
            Ok(f / length)
        })
        .collect::<Result<_, StructureError>>()?;
    let mut world = World {
        cell: packing.cell,
        r: packing
            .beads
            .s
            .iter()
            .map(|&s| packing.cell.to_real(s))
            .collect(),
        fixed: backbone.in_backbone.clone(),
        images: packing.cell.lengths().min_element() < 2.0 * GATHER + 1.0,
    };
    world.settle_one_by_one(&backbone.rattlers, &forces, max_events);
    let rest = joint::Group {
        cell: packing.cell,
        r: &mut world.r,
        frozen: &backbone.in_backbone,
        moving: &backbone.rattlers,
        forces: &forces,
    }
    .relax(MAX_STEPS);
    let mut valence = backbone.valence.clone();
    for &(rattler, other, _) in &rest.contacts {
        valence[rattler as usize] += 1;
        valence[other as usize] += 1;
    }
    let rattler_pairs = rest
        .contacts
        .iter()
        .filter(|&&(_, other, _)| !backbone.in_backbone[other as usize])
        .count();
    Ok(Settled {
        s: world
            .r
            .iter()
            .map(|&r| Cell::wrap(world.cell.to_frac(r)))
            .collect(),
        contacts: rest.contacts.iter().map(|&(a, b, _)| (a, b)).collect(),
        forces: rest.contacts.iter().map(|&(_, _, f)| f).collect(),
        valence,
        rattler_pairs,
        unsettled: backbone
            .rattlers
            .iter()
            .zip(&rest.residual)
            .filter(|&(_, &x)| x > joint::REST)
            .map(|(&b, _)| b)
            .collect(),
        max_residual: rest.residual.iter().copied().fold(0.0, f64::max),
    })
}

/// A direction uniform on the unit sphere from (seed, bead), by splitmix64
/// (no random-number dependency for one draw per bead).
fn random_direction(seed: u64, bead: u32) -> DVec3 {
    let mut state = seed ^ (u64::from(bead) + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    let mut uniform = || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let z = 2.0 * uniform() - 1.0;
    let phi = std::f64::consts::TAU * uniform();
    let rho = (1.0 - z * z).max(0.0).sqrt();
    DVec3::new(rho * phi.cos(), rho * phi.sin(), z)
}

/// A bead near the moving rattler: its index and centre (the image
/// nearest the rattler, or one of several in a small cell).
#[derive(Clone, Copy)]
struct Obstacle {
    bead: usize,
    centre: DVec3,
}

/// The beads' real positions during the settling.
struct World {
    cell: Cell,
    r: Vec<DVec3>,
    fixed: Vec<bool>,
    /// Gather all 27 periodic images (cells shorter than 2·GATHER + a).
    images: bool,
}

/// A path of the rattler's centre: `p(t)` on a line or a circle.
enum Path {
    Line {
        from: DVec3,
        dir: DVec3,
    },
    Circle {
        centre: DVec3,
        radius: f64,
        a: DVec3,
        b: DVec3,
    },
}

impl Path {
    fn at(&self, t: f64) -> DVec3 {
        match *self {
            Path::Line { from, dir } => from + t * dir,
            Path::Circle {
                centre,
                radius,
                a,
                b,
            } => centre + radius * (t.cos() * a + t.sin() * b),
        }
    }

    /// First t > EPS where the path enters the sphere of radius a around
    /// `q` (the rattler touches that bead).
    fn hit(&self, q: DVec3) -> Option<f64> {
        match *self {
            Path::Line { from, dir } => {
                let d = from - q;
                let b = dir.dot(d);
                let disc = b * b - (d.length_squared() - 1.0);
                let t = -b - disc.max(0.0).sqrt();
                (disc >= 0.0 && t > EPS).then_some(t)
            }
            Path::Circle {
                centre,
                radius,
                a,
                b,
            } => {
                // |p − q|² − 1 = A cos t + B sin t − K, entering where it
                // falls through zero.
                let d = centre - q;
                let (ca, cb) = (2.0 * radius * d.dot(a), 2.0 * radius * d.dot(b));
                let k = 1.0 - d.length_squared() - radius * radius;
                roots(ca, cb, k)
                    .into_iter()
                    .flatten()
                    .filter(|&t| -ca * t.sin() + cb * t.cos() < 0.0)
                    .reduce(f64::min)
            }
        }
    }
}

/// The roots in (EPS, 2π) of `a cos t + b sin t = k`.
fn roots(a: f64, b: f64, k: f64) -> [Option<f64>; 2] {
    let r = a.hypot(b);
    if r == 0.0 || k.abs() > r {
        return [None, None];
    }
    let (base, spread) = (b.atan2(a), (k / r).acos());
    [base - spread, base + spread].map(|t| {
        let t = t.rem_euclid(std::f64::consts::TAU);
        (t > EPS).then_some(t)
    })
}

impl World {
    /// The one-by-one pass (module doc): moves the rattlers, marking those
    /// that rest on fixed beads as fixed.
    fn settle_one_by_one(&mut self, rattlers: &[u32], forces: &[DVec3], max_events: usize) {
        let mut pending: Vec<(u32, DVec3)> =
            rattlers.iter().copied().zip(forces.to_vec()).collect();
        for _ in 0..MAX_PASSES {
            let mut changed = false;
            pending.retain(|&(b, force)| {
                let before = self.r[b as usize];
                let fixed = self.settle_one(b as usize, force, max_events);
                self.fixed[b as usize] = fixed;
                changed |= fixed || (self.r[b as usize] - before).length() > EPS;
                !fixed
            });
            if pending.is_empty() || !changed {
                break;
            }
        }
    }

    /// Beads (not `b`) within GATHER of `p`, at the images nearest `p`.
    fn gather(&self, b: usize, p: DVec3) -> Vec<Obstacle> {
        let lengths = self.cell.lengths();
        let shifts: &[i32] = if self.images { &[-1, 0, 1] } else { &[0] };
        let mut out = Vec::new();
        for (bead, &r) in self.r.iter().enumerate().filter(|&(q, _)| q != b) {
            let d = r - p;
            let nearest = d - lengths * (d / lengths).round();
            for &x in shifts {
                for &y in shifts {
                    for &z in shifts {
                        let shift = lengths * DVec3::new(x as f64, y as f64, z as f64);
                        let centre = p + nearest + shift;
                        if (centre - p).length() < GATHER {
                            out.push(Obstacle { bead, centre });
                        }
                    }
                }
            }
        }
        out
    }

    /// Moves rattler `b` under the constant unit force `f` until it rests
    /// on fixed beads (true), or stops against a rattler not yet fixed, or
    /// runs out of segments (false; it stays where it stopped).
    fn settle_one(&mut self, b: usize, f: DVec3, max_events: usize) -> bool {
        let mut p = self.r[b];
        for _ in 0..max_events {
            let obstacles = self.gather(b, p);
            let touching: Vec<Obstacle> = obstacles
                .iter()
                .copied()
                .filter(|o| (o.centre - p).length() < 1.0 + TOUCH)
                .collect();
            let normals: Vec<DVec3> = touching
                .iter()
                .map(|o| (p - o.centre).normalize())
                .collect();
            let (v, active) = project_onto_tangent_cone(f, &normals);
            if v.length() <= REST {
                self.r[b] = p;
                return active.iter().all(|&k| self.fixed[touching[k].bead]);
            }
            let active: Vec<Obstacle> = active.iter().map(|&k| touching[k]).collect();
            let Some((path, release, end)) = path_of(p, f, v, &active) else {
                break;
            };
            let t = obstacles
                .iter()
                .filter(|o| {
                    !active
                        .iter()
                        .any(|a| a.bead == o.bead && a.centre == o.centre)
                })
                .filter_map(|o| path.hit(o.centre))
                .chain(release)
                .fold(end, f64::min);
            p = path.at(t);
        }
        self.r[b] = p;
        false
    }
}

/// The path the rattler at `p` takes under force `f` with projected force
/// `v` and the active contacts `active`, the first parameter at which an
/// active contact's normal force vanishes, and the path's last parameter.
/// `None` for a degenerate contact set (three or more active contacts and
/// a non-zero projected force: coplanar normals).
fn path_of(p: DVec3, f: DVec3, v: DVec3, active: &[Obstacle]) -> Option<(Path, Option<f64>, f64)> {
    let first = |r: [Option<f64>; 2]| r.into_iter().flatten().reduce(f64::min);
    match active {
        [] => Some((Path::Line { from: p, dir: f }, None, FLIGHT_MAX)),
        [one] => {
            // Great circle around the contact: n(t) = cos t n + sin t v̂;
            // its normal force −f·n(t) vanishes before t = π/2.
            let n = (p - one.centre).normalize();
            let t = v.normalize();
            let release = first(roots(-f.dot(n), -f.dot(t), 0.0));
            let path = Path::Circle {
                centre: one.centre,
                radius: 1.0,
                a: n,
                b: t,
            };
            Some((path, release, std::f64::consts::PI))
        }
        [one, two] => {
            // The circle where both spheres of radius a meet.
            let axis = two.centre - one.centre;
            let d = axis.length();
            let u = axis / d;
            let centre = 0.5 * (one.centre + two.centre);
            let radius = (1.0 - 0.25 * d * d).max(0.0).sqrt();
            let radial = p - centre;
            let e1 = (radial - radial.dot(u) * u).normalize();
            let e2 = u.cross(e1);
            let e2 = if v.dot(e2) >= 0.0 { e2 } else { -e2 };
            // λ1, λ2 ∝ −f·e(t)/ρ ∓ 2 f·u/d: each vanishes where
            // f·e(t) = ∓ 2ρ f·u/d.
            let (fa, fb, fu) = (f.dot(e1), f.dot(e2), f.dot(u));
            let k = 2.0 * radius * fu / d;
            let release = [first(roots(fa, fb, -k)), first(roots(fa, fb, k))]
                .into_iter()
                .flatten()
                .reduce(f64::min);
            let path = Path::Circle {
                centre,
                radius,
                a: e1,
                b: e2,
            };
            Some((path, release, std::f64::consts::TAU))
        }
        _ => None,
    }
}

/// Projects the force `f` onto the tangent cone of the contacts with
/// outward normals `normals`: the reactions λ ≥ 0 minimising
/// |f + Σ λ_k n_k| (at most three active, enough in 3D), by trying every
/// subset of up to three contacts. Returns the projected force and the
/// active contacts (λ > 0).
fn project_onto_tangent_cone(f: DVec3, normals: &[DVec3]) -> (DVec3, Vec<usize>) {
    let mut best = (f, Vec::new());
    let feasible = |v: DVec3| normals.iter().all(|n| v.dot(*n) >= -1e-12);
    if feasible(f) {
        return best;
    }
    let mut best_norm = f64::INFINITY;
    let m = normals.len();
    let mut consider = |subset: &[usize]| {
        if let Some(v) = reaction(f, normals, subset) {
            if feasible(v) && v.length() < best_norm {
                best_norm = v.length();
                best = (v, subset.to_vec());
            }
        }
    };
    for i in 0..m {
        consider(&[i]);
        for j in i + 1..m {
            consider(&[i, j]);
            for k in j + 1..m {
                consider(&[i, j, k]);
            }
        }
    }
    best
}

/// f + Σ λ_k n_k with λ solving the Gram system of `subset` (the residual
/// orthogonal to those normals), or `None` when a λ is not positive or the
/// normals are dependent.
fn reaction(f: DVec3, normals: &[DVec3], subset: &[usize]) -> Option<DVec3> {
    let n: Vec<DVec3> = subset.iter().map(|&k| normals[k]).collect();
    let lambda: Vec<f64> = match n.as_slice() {
        [a] => vec![-f.dot(*a)],
        [a, b] => {
            let g = a.dot(*b);
            let det = 1.0 - g * g;
            if det < 1e-14 {
                return None;
            }
            let (ra, rb) = (-f.dot(*a), -f.dot(*b));
            vec![(ra - g * rb) / det, (rb - g * ra) / det]
        }
        [a, b, c] => {
            // −f = λa a + λb b + λc c, by Cramer's rule.
            let det = a.dot(b.cross(*c));
            if det.abs() < 1e-12 {
                return None;
            }
            let g = -f;
            vec![
                g.dot(b.cross(*c)) / det,
                a.dot(g.cross(*c)) / det,
                a.dot(b.cross(g)) / det,
            ]
        }
        _ => return None,
    };
    if lambda.iter().any(|&l| l <= 0.0) {
        return None;
    }
    Some(f + n.iter().zip(&lambda).map(|(n, l)| *l * *n).sum::<DVec3>())
}
