//! How each kind of step ended, as stored with its result in the cache.

use isopack_core::Friction;
use serde::{Deserialize, Serialize};

/// How one step ended; stored in the snapshot's provenance so that a cached
/// result keeps its report. New variants go at the end.
///
/// Collision counts are recorded in both conventions ([`Collisions`]):
/// `per_bead` = 2 N_coll / n, the collisions a bead takes part in on average
/// (isopack-ed's count), and `pairs_per_bead` = N_coll / n.
///
/// - C's mixing length is `per_bead`: the paper runs it "until each
///   particle has had ncoll = 50 collisions on average" (Sec. IV B 3),
///   which counts each collision for both of its particles.
/// - The LS counts of A' ("typically 110 collisions per sphere in the range
///   0.49 ≤ Φ ≤ 0.58, and 90 collisions for 0.58 ≤ Φ ≤ 0.61", Sec. III B 2)
///   are read as `pairs_per_bead`. The words alone do not decide, the
///   numbers do: the paper's growth rate "started as" 1e-2 of the r.m.s.
///   velocity and the LS rule only adds kinetic energy between rescalings,
///   so its rate could only fall and its collisions per ΔΦ only exceed
///   those of a growth held at 1e-2. Held at 1e-2 (our LS step), n = 256
///   gives per_bead ≈ 193 and 139 on those intervals, more than 110 and
///   90, but pairs_per_bead ≈ 96 and 69, less: only N_coll / n is
///   consistent with the paper's counts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum StepOutcome {
    /// The gas: collisions per bead the melting took, final √n·ψ.
    Gas {
        /// Collisions per bead until melted.
        collisions_per_bead: f64,
        /// √n times the FCC order parameter at the end (gas: order 1).
        order_parameter: f64,
    },
    /// An MD stage.
    Md {
        /// True when the paper's equilibrium criteria were met (false: time
        /// limit).
        equilibrium: bool,
        /// Simulated time, in τ.
        duration: f64,
        /// Steps taken.
        steps: u64,
        /// Largest net force on a bead at the end, in a²P.
        max_force: f64,
        /// Largest relative stress error at the end.
        stress_error: f64,
        /// Kinetic energy per bead at the end, in Pa³.
        kinetic_energy_per_bead: f64,
        /// Times the velocities were set to zero because the kinetic energy
        /// had stalled with the forces balanced (`Equilibrium::stall_window`).
        #[serde(default)]
        quenches: u32,
        /// Largest elastic pressure at the checks (every τ/2), in P: above
        /// 1 when the cell overshoots while the packing jams. `None` in
        /// records written before it was kept.
        #[serde(default)]
        peak_pressure: Option<f64>,
    },
    /// Lubachevsky–Stillinger growth (A').
    Ls {
        /// Φ at the end (the target unless `jammed`).
        solid_fraction: f64,
        /// True if the growth stopped on the jamming pressure before the
        /// target.
        jammed: bool,
        /// The whole growth's collisions, 2 N_coll / n.
        collisions: Collisions,
        /// Collisions between consecutive Φ breaks (0.49, 0.58, 0.61).
        intervals: Vec<LsInterval>,
        /// Times the velocities were scaled back to the start kinetic energy.
        rescalings: u64,
    },
    /// Friction lowered (B).
    FrictionLowered {
        /// The new friction.
        friction: Friction,
        /// Contacts in the packing.
        contacts: usize,
        /// Contacts whose tangential force was projected onto the new cone.
        projected: usize,
    },
    /// Dilation and constant-volume mixing (C).
    Mix {
        /// Dilation factor λ.
        dilation: f64,
        /// Largest overlap of the input packing, in a (after dilation a pair
        /// at centre distance 1 − h is λ(1 − h) apart).
        max_input_overlap: f64,
        /// Φ after dilation (kept by the mixing).
        solid_fraction: f64,
        /// The mixing's collisions.
        collisions: Collisions,
        /// Reduced pressure PV/(n kT) of the hard-sphere mixing (NaN when no
        /// collision was run).
        reduced_pressure: f64,
    },
}

/// A collision count in both conventions (see [`StepOutcome`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Collisions {
    /// 2 N_coll / n: collisions each bead took part in, on average (the
    /// paper's "collisions per sphere").
    pub per_bead: f64,
    /// N_coll / n.
    pub pairs_per_bead: f64,
}

impl Collisions {
    /// From the count per bead, 2 N_coll / n.
    pub fn from_per_bead(per_bead: f64) -> Self {
        Collisions {
            per_bead,
            pairs_per_bead: 0.5 * per_bead,
        }
    }
}

/// Collisions of the LS growth while Φ grew from `from` to `to`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LsInterval {
    /// Φ at the start.
    pub from: f64,
    /// Φ at the end.
    pub to: f64,
    /// Collisions in the interval.
    pub collisions: Collisions,
}

/// In words and units, for progress lines and logs.
impl std::fmt::Display for StepOutcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StepOutcome::Gas {
                collisions_per_bead,
                order_parameter,
            } => write!(
                f,
                "melted after {collisions_per_bead:.0} collisions per bead (√n·ψ = {order_parameter:.2})"
            ),
            StepOutcome::Md {
                equilibrium,
                duration,
                steps,
                max_force,
                stress_error,
                kinetic_energy_per_bead,
                quenches,
                peak_pressure,
            } => {
                let verdict = if *equilibrium {
                    "equilibrium"
                } else {
                    "TIME LIMIT, not in equilibrium"
                };
                write!(
                    f,
                    "{verdict} after {duration:.1} τ ({steps} steps, {quenches} quench(es)): \
                     max net force {max_force:.1e} a²P, stress error {stress_error:.1e}, \
                     kinetic energy {kinetic_energy_per_bead:.1e} Pa³ per bead"
                )?;
                if let Some(p) = peak_pressure {
                    write!(f, ", peak elastic pressure {p:.3} P")?;
                }
                if !*equilibrium {
                    // The pipeline keeps the run's last check before its
                    // limit for this.
                    write!(f, "; a longer time limit goes on from here")?;
                }
                Ok(())
            }
            StepOutcome::Ls {
                solid_fraction,
                jammed,
                collisions,
                rescalings,
                ..
            } => {
                let how = if *jammed { "jammed at" } else { "grown to" };
                write!(
                    f,
                    "{how} Φ = {solid_fraction:.4}: {:.0} collisions per bead ({:.0} per bead as pairs), {rescalings} velocity rescalings",
                    collisions.per_bead, collisions.pairs_per_bead
                )
            }
            StepOutcome::FrictionLowered {
                friction,
                contacts,
                projected,
            } => write!(
                f,
                "µ lowered to {}: {projected} of {contacts} tangential forces projected onto the new cone",
                friction.mu()
            ),
            StepOutcome::Mix {
                dilation,
                solid_fraction,
                collisions,
                reduced_pressure,
                ..
            } => write!(
                f,
                "dilated by λ = {dilation} to Φ = {solid_fraction:.4}, mixed by {:.0} collisions per bead (PV/nkT = {reduced_pressure:.1})",
                collisions.per_bead
            ),
        }
    }
}
