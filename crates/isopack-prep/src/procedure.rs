//! Steps and the paper's procedures as lists of steps.

use isopack_core::{Friction, Material, ParamError};
use serde::{Deserialize, Serialize};

use crate::transform::check_dilation;
use crate::validate::check_beads;
use crate::State;

/// Solid fraction of the granular gas every procedure starts from (FCC at
/// Φ = 0.45, below freezing, Sec. III B 2).
const GAS_SOLID_FRACTION: f64 = 0.45;
/// Lubachevsky–Stillinger growth rate of A', in units of the r.m.s. velocity
/// (Sec. III B 2: "started as 1e-2").
const LS_GROWTH_RATE: f64 = 1e-2;
/// Solid fraction at which the LS growth of A' stops (Sec. III B 2).
const LS_TARGET_SOLID_FRACTION: f64 = 0.61;
/// Dilation factor λ of C (Sec. IV B 3).
const C_DILATION: f64 = 1.005;
/// Collisions per bead, 2 N_coll / n, of C's mixing stage (Sec. IV B 3).
const C_COLLISIONS_PER_BEAD: f64 = 50.0;

/// When a compression sets every velocity to zero, the paper's remedy for
/// a kinetic energy nothing damps (Sec. III B 2, `Equilibrium::stall_window`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Quench {
    /// Never: the run waits for the damping alone.
    Never,
    /// When the kinetic energy has not halved over `window` τ with the
    /// forces balanced (the paper's criteria use 25 τ).
    AfterStall {
        /// Stall window, in τ (> 0).
        window: f64,
    },
}

/// One stage of a preparation procedure. Its serde encoding is part of the
/// cache key, so every parameter that changes the result is a field. New
/// variants go at the end: the encoding of the existing ones (and so the keys
/// of cached A and D steps) must not change.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Step {
    /// FCC crystal of `n = 4k³` beads at solid fraction `phi`, Maxwell
    /// velocities from the sample seed, event-driven elastic collisions in
    /// the fixed cubic cell until the FCC order parameter has decayed to the
    /// level of a gas (isopack-ed), then velocities set to zero.
    Gas {
        /// Number of beads (n = 4k³).
        n: usize,
        /// Solid fraction of the crystal and the gas.
        phi: f64,
        /// Material recorded with the gas (it has no contacts yet).
        material: Material,
        /// Melting length in units of the default one: after the order
        /// parameter has reached the gas level, the collisions so far are
        /// continued to `melt_factor` times their number (≥ 1; `None`: 1,
        /// the paper's gas; issue 15's longer-melt test).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        melt_factor: Option<f64>,
    },
    /// Stress-controlled MD (isopack-md) under isotropic pressure P = 1, from
    /// the input packing expressed in the units of `material`'s pressure
    /// ([`crate::in_pressure_units`]: a packing built at 1 kPa enters a
    /// 10 kPa compression at P = 0.1) with velocities zeroed, until the
    /// paper's equilibrium criteria hold or `max_time` has elapsed.
    Compress {
        /// Contact material (κ, ν, µ, ζ); κ sets the pressure (eq. 21).
        material: Material,
        /// Cap on the inertia number I (eq. 23) of each cell length; `None`
        /// for no cap.
        max_inertia_number: Option<f64>,
        /// Time limit, in τ.
        max_time: f64,
        /// Generalised mass of each cell length per bead, M/n, in m (`None`:
        /// 1, M = n·m, eq. 7).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        cell_mass_per_bead: Option<f64>,
        /// When the velocities are reset (`None`: the paper's criteria,
        /// [`Equilibrium::paper`](isopack_md::Equilibrium::paper)).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        quench: Option<Quench>,
    },
    /// Lubachevsky–Stillinger growth (isopack-ed, A', Sec. III B 2): the
    /// input's beads get Maxwell velocities (seeded from the sample seed),
    /// their diameters grow at `growth_rate` times the r.m.s. velocity under
    /// the LS collision rule until Φ = `target_solid_fraction`; then the
    /// cell is rescaled to a = 1 and the velocities set to zero.
    LsCompress {
        /// dσ/dt in units of the r.m.s. velocity (paper: 1e-2).
        growth_rate: f64,
        /// Φ at which the growth stops (paper: 0.61).
        target_solid_fraction: f64,
    },
    /// The friction coefficient lowered to `friction` (B, Sec. IV B 2): each
    /// stored tangential force is projected onto the new Coulomb cone,
    /// ‖T‖ ≤ µN, keeping its direction ([`crate::lower_friction`]).
    LowerFriction {
        /// The new friction (at most the input's).
        friction: Friction,
    },
    /// Dilation and mixing (C, Sec. IV B 3): all coordinates multiplied by
    /// `dilation` ([`crate::dilate`]), Maxwell velocities (seeded from the
    /// sample seed), event-driven elastic collisions at constant volume
    /// until `collisions_per_bead` (2 N_coll / n) more on average, then
    /// velocities set to zero.
    Mix {
        /// Dilation factor λ ≥ 1 (paper: 1.005; its check: 1.01).
        dilation: f64,
        /// Collisions per bead, 2 N_coll / n (paper: 50; its check: 0).
        collisions_per_bead: f64,
    },
}

impl Step {
    /// Short name, used in file names and progress lines.
    pub fn name(&self) -> &'static str {
        match self {
            Step::Gas { .. } => "gas",
            Step::Compress { .. } => "compress",
            Step::LsCompress { .. } => "ls-compress",
            Step::LowerFriction { .. } => "lower-friction",
            Step::Mix { .. } => "mix",
        }
    }

    /// True when the step starts from the previous step's packing.
    pub fn needs_input(&self) -> bool {
        !matches!(self, Step::Gas { .. })
    }

    /// The step with its time limit left out (`max_time` = 0), which names
    /// what a compression does before its limit stops it; `None` for the
    /// steps that have no limit.
    pub(crate) fn without_time_limit(&self) -> Option<Step> {
        let mut step = self.clone();
        match &mut step {
            Step::Compress { max_time, .. } => *max_time = 0.0,
            _ => return None,
        }
        Some(step)
    }

    /// The MD parameters a `Compress` step runs `n` beads with (its
    /// material, P = 1 in its own pressure unit, its I cap and cell mass);
    /// `None` for the other steps. A packing this step made continues
    /// under them at its own stress (App. E's tests).
    pub fn md_params(&self, n: usize) -> Option<isopack_md::MdParams> {
        match self {
            Step::Compress {
                material,
                max_inertia_number,
                cell_mass_per_bead,
                ..
            } => Some(crate::steps::compress_params(
                *material,
                n,
                *max_inertia_number,
                *cell_mass_per_bead,
            )),
            _ => None,
        }
    }

    /// The compression that ends `state`'s procedure.
    fn compress(state: State, max_time: f64) -> Step {
        Step::Compress {
            material: state.material(),
            max_inertia_number: state.max_inertia_number(),
            max_time,
            cell_mass_per_bead: None,
            quench: None,
        }
    }

    /// The gas, recording the material of `state`.
    fn gas(state: State, n: usize) -> Step {
        Step::Gas {
            n,
            phi: GAS_SOLID_FRACTION,
            material: state.material(),
            melt_factor: None,
        }
    }
}

/// A named chain of steps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Procedure {
    /// Name (the state it makes).
    pub name: String,
    /// Steps in order; the first needs no input.
    pub steps: Vec<Step>,
}

impl Procedure {
    /// The paper's procedure for `state` with `n` beads (n = 4k³) and a time
    /// limit `max_time` (in τ) on each compression:
    /// - A, D: gas → compress;
    /// - A': gas (as A's) → LS growth to Φ = 0.61 → compress as A;
    /// - B: D's steps → µ lowered to 0.02 → compress (1 kPa, I ≤ 1e-4);
    /// - C: A's steps → dilate by 1.005 and mix 50 collisions per bead →
    ///   compress (10 kPa, µ = 0.3);
    /// - Z: gas (as D's) → compress with µ = ∞ (1 kPa, I ≤ 1e-3).
    ///
    /// B and C begin with D's and A's own steps, so their keys chain from
    /// the same cache entries: building B and D builds D once.
    pub fn for_state(state: State, n: usize, max_time: f64) -> Result<Self, ParamError> {
        Procedure::build(state, n, max_time)
    }

    /// State C with another dilation λ and mixing length (collisions per
    /// bead, 2 N_coll / n): the paper's checks of the route use λ = 1.01
    /// and no mixing (0).
    ///
    /// Errors: λ not finite or below 1, a negative or non-finite mixing
    /// length, or a bad `n` or `max_time` (checked here, before A's steps
    /// are spent).
    pub fn c(
        n: usize,
        max_time: f64,
        dilation: f64,
        collisions_per_bead: f64,
    ) -> Result<Self, ParamError> {
        let mix = Step::Mix {
            dilation: check_dilation(dilation)?,
            collisions_per_bead: ParamError::non_negative(
                "collisions_per_bead",
                collisions_per_bead,
            )?,
        };
        Procedure::on_top_of(State::A, mix, State::C, n, max_time)
    }

    fn build(state: State, n: usize, max_time: f64) -> Result<Self, ParamError> {
        check_beads(n)?;
        ParamError::positive("max_time", max_time)?;
        let steps = match state {
            State::A | State::D => vec![Step::gas(state, n), Step::compress(state, max_time)],
            State::Ap => vec![
                Step::gas(State::A, n),
                Step::LsCompress {
                    growth_rate: LS_GROWTH_RATE,
                    target_solid_fraction: LS_TARGET_SOLID_FRACTION,
                },
                Step::compress(state, max_time),
            ],
            State::Z => vec![Step::gas(State::D, n), Step::compress(state, max_time)],
            State::B => {
                let lower = Step::LowerFriction {
                    friction: state.material().friction(),
                };
                return Procedure::on_top_of(State::D, lower, state, n, max_time);
            }
            State::C => {
                return Procedure::c(n, max_time, C_DILATION, C_COLLISIONS_PER_BEAD);
            }
        };
        Ok(Procedure {
            name: state.to_string(),
            steps,
        })
    }

    /// `base`'s procedure, then `step`, then `state`'s compression.
    fn on_top_of(
        base: State,
        step: Step,
        state: State,
        n: usize,
        max_time: f64,
    ) -> Result<Self, ParamError> {
        let mut procedure = Procedure::build(base, n, max_time)?;
        procedure.name = state.to_string();
        procedure
            .steps
            .extend([step, Step::compress(state, max_time)]);
        Ok(procedure)
    }
}
