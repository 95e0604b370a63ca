//! Appendix E: the free motion of a divalent bead and the paper's test of
//! its stability.
//!
//! A divalent bead i touching j and k can roll and pivot on both without
//! moving either contact point (eqs. E1–E2, [`FreeRolling`]): its centre
//! turns at ω0 about the line of the centres of j and k (direction e, at
//! distance D), `v_i = ω0 D t`, `Ω_i = 2 ω0 e`. The paper gives one such
//! bead, carrying a large force, this motion with ω0 small (centrifugal
//! acceleration ω0² D = 1e-4 ‖F_ij‖/m) and runs MD at constant stress
//! ([`run_mechanism`]), with every pair allowed to touch or with only the
//! contacts that existed at the start ([`ContactSet`]). Each run is
//! classified ([`Verdict`]) from what the paper describes: the bead keeps
//! turning on its circle with its kinetic energy (stable), it is stopped by
//! a new contact (third contact), the kinetic energy grows past what was
//! given to the bead — energy released by the packing — and the packing
//! restabilises (rearranged), or, with only the pre-existing contacts, the
//! network breaks (fell apart: energy released, most contacts open, or the
//! engine stops on a collapse).
//!
//! Units: a = 1, m = 1, lengths in a, times in τ, energies in Pa³, forces
//! in a²P, at the packing's own pressure P = 1.

use isopack_core::{ContactRecord, DVec3, Packing};
use isopack_md::{Md, MdParams};
use serde::{Deserialize, Serialize};

use crate::PrepError;

/// The paper's centrifugal acceleration ω0² D over ‖F_ij‖/m (App. E).
pub const CENTRIFUGAL_RATIO: f64 = 1e-4;

/// Moment of inertia of a bead, m a²/10 (the MD engine's).
const MOMENT_OF_INERTIA: f64 = 0.1;

/// Kinetic energy, over the energy given at the start, beyond which the
/// packing has released energy (elastic, or work of the confining stress):
/// a free rolling motion only keeps or dissipates what it was given.
pub const RELEASE_RATIO: f64 = 10.0;

/// Fraction of the bead's initial kinetic energy below which it has stopped.
const STOPPED_RATIO: f64 = 0.05;

/// Fraction of the initial contacts below which the network has fallen
/// apart.
const FALLEN_APART_KEPT: f64 = 0.5;

/// A divalent bead and the two beads it touches.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Mechanism {
    /// The mobile bead i.
    pub bead: u32,
    /// Its contacts j and k.
    pub partners: [u32; 2],
}

/// The free motion of eqs. E1–E2 of a bead touching two fixed ones.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FreeRolling {
    /// e = (n_ik − n_ij)/‖n_ik − n_ij‖, the direction of the line of the
    /// centres of j and k.
    pub axis: DVec3,
    /// D = a √(1 − (e·n_ij)²), the distance of i's centre to that line, in a.
    pub distance: f64,
    /// t = n_ij × n_ik / ‖n_ij × n_ik‖, normal to the plane of the centres.
    pub direction: DVec3,
    /// ω0, the angular velocity of i's centre about the line, in 1/τ.
    pub omega0: f64,
    /// v_i = ω0 D t (E1), in a/τ.
    pub velocity: DVec3,
    /// Ω_i = 2 ω0 e (E2), in 1/τ.
    pub spin: DVec3,
}

impl FreeRolling {
    /// Eqs. E1–E2 for the unit normals `n_ij`, `n_ik` from i towards j and
    /// k, at angular velocity `omega0`; `None` when the normals are
    /// parallel or opposite (no plane, no mechanism of this form).
    pub fn new(n_ij: DVec3, n_ik: DVec3, omega0: f64) -> Option<Self> {
        let (difference, cross) = (n_ik - n_ij, n_ij.cross(n_ik));
        if difference.length() < 1e-9 || cross.length() < 1e-9 {
            return None;
        }
        let axis = difference.normalize();
        let distance = (1.0 - axis.dot(n_ij).powi(2)).max(0.0).sqrt();
        let direction = cross.normalize();
        Some(FreeRolling {
            axis,
            distance,
            direction,
            omega0,
            velocity: omega0 * distance * direction,
            spin: 2.0 * omega0 * axis,
        })
    }

    /// ω0 whose centrifugal acceleration ω0² D is [`CENTRIFUGAL_RATIO`]
    /// times `force`/m (force in a²P, D in a, m = 1).
    pub fn centrifugal_omega0(force: f64, distance: f64) -> f64 {
        (CENTRIFUGAL_RATIO * force / distance).sqrt()
    }

    /// Velocity of i's material point at (a/2) n from its centre:
    /// v_i + Ω_i × (a/2) n, in a/τ (zero at both contacts).
    pub fn point_velocity(&self, n: DVec3) -> DVec3 {
        self.velocity + self.spin.cross(0.5 * n)
    }

    /// One turn, 2π/ω0, in τ.
    pub fn period(&self) -> f64 {
        std::f64::consts::TAU / self.omega0
    }

    /// Kinetic energy of the motion, (m v² + I Ω²)/2, in Pa³.
    pub fn kinetic_energy(&self) -> f64 {
        0.5 * self.velocity.length_squared() + 0.5 * MOMENT_OF_INERTIA * self.spin.length_squared()
    }
}

/// Which pairs may be in contact during the run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum ContactSet {
    /// Every pair that touches (ordinary MD).
    All,
    /// Only the pairs in contact at the start (the paper's modified MD,
    /// which tests the pre-existing network alone).
    PreExisting,
}

/// How a test ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum Verdict {
    /// The bead kept turning on both contacts, the network kept every
    /// contact and no energy was released.
    Stable,
    /// The bead was stopped by a contact with a third bead, without an
    /// energy release.
    ThirdContact,
    /// The packing released energy (kinetic energy beyond
    /// [`RELEASE_RATIO`] times the energy given) and restabilised.
    Rearranged,
    /// Only pre-existing contacts: the network broke (energy released, or
    /// fewer than half the initial contacts left, or the engine stopped on
    /// the collapse).
    FellApart,
    /// The bead lost one of its two contacts without meeting a third bead
    /// or releasing energy.
    Detached,
}

/// What one test runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MechanismTest {
    /// The divalent bead and its partners.
    pub mechanism: Mechanism,
    /// Which pairs may touch.
    pub contacts: ContactSet,
    /// Duration, in turns 2π/ω0 (the run stops earlier once the verdict
    /// is clear).
    pub turns: f64,
    /// Observations per turn (the trajectory's points).
    pub points_per_turn: usize,
}

/// One observation of a test.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrajectoryPoint {
    /// Time since the start, in τ.
    pub time: f64,
    /// i's centre relative to the midpoint of j and k, in the plane
    /// orthogonal to the initial e: components along the initial radial
    /// direction and along t, in a (the start is (D, 0), the turn
    /// counter-clockwise).
    pub plane: [f64; 2],
    /// Kinetic energy of bead i, in Pa³.
    pub bead_kinetic_energy: f64,
    /// Kinetic energy of the packing, in Pa³.
    pub kinetic_energy: f64,
    /// Solid fraction Φ.
    pub solid_fraction: f64,
    /// Fraction of the initial contacts still touching.
    pub contacts_kept: f64,
    /// Fraction of the contacts at the Coulomb limit.
    pub sliding: f64,
    /// i's contacts with beads it did not touch at the start.
    pub new_partners: u32,
    /// Whether i still touches both j and k.
    pub on_partners: bool,
}

/// The result of one test.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MechanismRun {
    /// What was run.
    pub test: MechanismTest,
    /// The motion given to the bead.
    pub rolling: FreeRolling,
    /// ‖F_ij‖, the force of each of i's two contacts, in a²P.
    pub force: f64,
    /// Mean normal force of the packing's contacts ⟨N⟩, in a²P.
    pub mean_normal_force: f64,
    /// Steps and time simulated, in τ.
    pub steps: u64,
    /// Time simulated, in τ.
    pub duration: f64,
    /// The observations, the start first.
    pub trajectory: Vec<TrajectoryPoint>,
    /// The classification.
    pub verdict: Verdict,
    /// Largest kinetic energy over the energy at the start.
    pub peak_kinetic_ratio: f64,
    /// Largest fraction of sliding contacts.
    pub max_sliding: f64,
    /// Smallest fraction of the initial contacts still touching.
    pub min_contacts_kept: f64,
    /// Φ at the end minus Φ at the start.
    pub delta_phi: f64,
    /// The engine's error that ended a pre-existing-contacts run (a
    /// collapse), if one did.
    pub engine_stop: Option<String>,
}

/// The contact record of pair (a, b) in a packing (sorted by (i, j)).
fn record(packing: &Packing, a: u32, b: u32) -> Option<&ContactRecord> {
    let key = (a.min(b), a.max(b));
    let at = packing
        .contacts
        .binary_search_by_key(&key, |c| (c.i, c.j))
        .ok()?;
    Some(&packing.contacts[at])
}

/// Unit normal from `bead` towards the other bead of `contact`, and the
/// norm of the contact force.
fn normal_from(bead: u32, contact: &ContactRecord) -> (DVec3, f64) {
    let n = contact.normal();
    let force = (contact.normal_force * n + contact.tangential).length();
    (if contact.i == bead { n } else { -n }, force)
}

/// Eqs. E1–E2 for `mechanism` in `packing`, with the paper's ω0, and the
/// force ‖F_ij‖ it is derived from.
///
/// Errors: a bead out of range, a partner it does not touch, or normals
/// with no plane between them.
pub fn free_rolling(
    packing: &Packing,
    mechanism: &Mechanism,
) -> Result<(FreeRolling, f64), PrepError> {
    let Mechanism { bead, partners } = *mechanism;
    let problem = |problem: String| PrepError::Mechanism { bead, problem };
    if let Some(b) = [bead, partners[0], partners[1]]
        .into_iter()
        .find(|&b| b as usize >= packing.n())
    {
        return Err(problem(format!(
            "bead {b} is not among the {} beads",
            packing.n()
        )));
    }
    let contact = |partner: u32| {
        record(packing, bead, partner)
            .map(|c| normal_from(bead, c))
            .ok_or_else(|| problem(format!("it does not touch bead {partner}")))
    };
    let ((n_ij, force), (n_ik, _)) = (contact(partners[0])?, contact(partners[1])?);
    let unit = FreeRolling::new(n_ij, n_ik, 1.0)
        .ok_or_else(|| problem("its two contact normals are parallel".into()))?;
    let omega0 = FreeRolling::centrifugal_omega0(force, unit.distance);
    let rolling = FreeRolling::new(n_ij, n_ik, omega0).expect("the same normals");
    Ok((rolling, force))
}

/// i's centre relative to the midpoint of j and k (nearest images), in a.
fn from_partners(packing: &Packing, mechanism: &Mechanism) -> DVec3 {
    let s = &packing.beads.s;
    let at = |b: u32| s[b as usize];
    let [j, k] = mechanism.partners;
    let i = at(mechanism.bead);
    -0.5 * (packing.cell.separation(i, at(j)) + packing.cell.separation(i, at(k)))
}

/// What the observations of a run have seen so far.
struct Watch {
    initial: Vec<(u32, u32)>,
    mechanism: Mechanism,
    rolling: FreeRolling,
    /// Initial radial unit vector and t: the basis of the plane ⊥ e.
    basis: [DVec3; 2],
    energy: f64,
    mu: Option<f64>,
    trajectory: Vec<TrajectoryPoint>,
    released: bool,
    met_third: bool,
}

impl Watch {
    /// Observes the engine now.
    fn observe(&mut self, md: &Md) -> TrajectoryPoint {
        let packing = md.packing();
        let Mechanism { bead, partners } = self.mechanism;
        let rel = from_partners(&packing, &self.mechanism);
        let (v, w) = (
            packing.beads.vel[bead as usize],
            packing.beads.omega[bead as usize],
        );
        let touching: Vec<(u32, u32)> = packing.contacts.iter().map(|c| (c.i, c.j)).collect();
        let kept = touching
            .iter()
            .filter(|p| self.initial.binary_search(p).is_ok())
            .count();
        let sliding = self.mu.map_or(0, |mu| {
            (packing.contacts.iter())
                .filter(|c| c.tangential.length() >= (1.0 - 1e-6) * mu * c.normal_force.max(0.0))
                .count()
        });
        let of_bead = touching.iter().filter(|p| p.0 == bead || p.1 == bead);
        let new_partners = of_bead
            .clone()
            .filter(|p| self.initial.binary_search(p).is_err())
            .count() as u32;
        let on = |partner: u32| of_bead.clone().any(|p| p.0 == partner || p.1 == partner);
        let point = TrajectoryPoint {
            time: md.time(),
            plane: [rel.dot(self.basis[0]), rel.dot(self.basis[1])],
            bead_kinetic_energy: 0.5 * v.length_squared()
                + 0.5 * MOMENT_OF_INERTIA * w.length_squared(),
            kinetic_energy: md.kinetic_energy(),
            solid_fraction: packing.solid_fraction(),
            contacts_kept: kept as f64 / self.initial.len().max(1) as f64,
            sliding: sliding as f64 / touching.len().max(1) as f64,
            new_partners,
            on_partners: on(partners[0]) && on(partners[1]),
        };
        self.released |= point.kinetic_energy > RELEASE_RATIO * self.energy;
        self.met_third |= new_partners > 0;
        self.trajectory.push(point);
        point
    }

    /// The verdict once it is clear, before the end of the run.
    fn early_verdict(&self, contacts: ContactSet, p: &TrajectoryPoint) -> Option<Verdict> {
        let bead_stopped = p.bead_kinetic_energy < STOPPED_RATIO * self.rolling.kinetic_energy();
        match contacts {
            ContactSet::PreExisting if self.released || p.contacts_kept < FALLEN_APART_KEPT => {
                Some(Verdict::FellApart)
            }
            // Restabilised: the released energy is back below what was given.
            ContactSet::All if self.released => {
                (p.kinetic_energy < self.energy).then_some(Verdict::Rearranged)
            }
            ContactSet::All if self.met_third && bead_stopped => Some(Verdict::ThirdContact),
            _ => None,
        }
    }

    /// The verdict at the end of the run.
    fn final_verdict(&self, contacts: ContactSet, p: &TrajectoryPoint) -> Verdict {
        if let Some(v) = self.early_verdict(contacts, p) {
            return v;
        }
        match (self.released, self.met_third, p.on_partners) {
            (true, _, _) => Verdict::Rearranged,
            (false, true, _) => Verdict::ThirdContact,
            (false, false, true) => Verdict::Stable,
            (false, false, false) => Verdict::Detached,
        }
    }
}

/// Runs App. E's test: `packing` (equilibrated, with its contact
/// histories, at its own pressure) with the free motion of
/// [`free_rolling`] given to the test's bead, under `params` (the
/// packing's own MD parameters: material, stress control; their
/// `contacts_only_between` is set from the test's [`ContactSet`]), for
/// `test.turns` turns or until the verdict is clear, observed
/// `test.points_per_turn` times per turn.
///
/// Errors: a bad mechanism ([`free_rolling`]), bad parameters, an engine
/// failure in a run with every contact (with only the pre-existing ones, a
/// failure is the collapse and ends the run as [`Verdict::FellApart`]).
pub fn run_mechanism(
    packing: &Packing,
    test: &MechanismTest,
    mut params: MdParams,
) -> Result<MechanismRun, PrepError> {
    let md_error = |source| PrepError::Md {
        step: "mechanism".into(),
        source,
    };
    let (rolling, force) = free_rolling(packing, &test.mechanism)?;
    if !(test.turns.is_finite() && test.turns > 0.0) || test.points_per_turn == 0 {
        return Err(PrepError::Mechanism {
            bead: test.mechanism.bead,
            problem: format!(
                "turns {} must be finite and > 0, points per turn {} ≥ 1",
                test.turns, test.points_per_turn
            ),
        });
    }
    let initial: Vec<(u32, u32)> = packing.contacts.iter().map(|c| (c.i, c.j)).collect();
    params.contacts_only_between = match test.contacts {
        ContactSet::All => None,
        ContactSet::PreExisting => Some(initial.clone()),
    };
    let mut start = packing.clone();
    let i = test.mechanism.bead as usize;
    start.beads.vel[i] = rolling.velocity;
    start.beads.omega[i] = rolling.spin;
    let mu = packing
        .material
        .friction()
        .is_frictional()
        .then(|| packing.material.friction().mu());
    let mut md = Md::new(start, params).map_err(md_error)?;
    let rel0 = from_partners(packing, &test.mechanism);
    let radial = (rel0 - rel0.dot(rolling.axis) * rolling.axis).normalize();
    let mut watch = Watch {
        initial,
        mechanism: test.mechanism,
        rolling,
        basis: [radial, rolling.direction],
        energy: md.kinetic_energy(),
        mu,
        trajectory: Vec::new(),
        released: false,
        met_third: false,
    };
    let first = watch.observe(&md);
    let interval = rolling.period() / test.points_per_turn as f64;
    let steps_per_point = ((interval / md.dt()).ceil() as u64).max(1);
    let points = (test.turns * test.points_per_turn as f64).ceil() as usize;
    let mut last = first;
    let mut engine_stop = None;
    let mut verdict = None;
    'run: for _ in 0..points {
        for _ in 0..steps_per_point {
            if let Err(e) = md.step() {
                if test.contacts == ContactSet::PreExisting {
                    engine_stop = Some(e.to_string());
                    verdict = Some(Verdict::FellApart);
                    break 'run;
                }
                return Err(md_error(e));
            }
        }
        last = watch.observe(&md);
        verdict = watch.early_verdict(test.contacts, &last);
        if verdict.is_some() {
            break;
        }
    }
    let verdict = verdict.unwrap_or_else(|| watch.final_verdict(test.contacts, &last));
    let trajectory = watch.trajectory;
    let max =
        |f: fn(&TrajectoryPoint) -> f64| trajectory.iter().map(f).fold(f64::NEG_INFINITY, f64::max);
    let min =
        |f: fn(&TrajectoryPoint) -> f64| trajectory.iter().map(f).fold(f64::INFINITY, f64::min);
    let contacts = packing.contacts.len().max(1) as f64;
    Ok(MechanismRun {
        test: test.clone(),
        rolling,
        force,
        mean_normal_force: packing.contacts.iter().map(|c| c.normal_force).sum::<f64>() / contacts,
        steps: md.steps(),
        duration: md.time(),
        peak_kinetic_ratio: max(|p| p.kinetic_energy) / watch.energy,
        max_sliding: max(|p| p.sliding),
        min_contacts_kept: min(|p| p.contacts_kept),
        delta_phi: last.solid_fraction - first.solid_fraction,
        trajectory,
        verdict,
        engine_stop,
    })
}
