//! The paper's preparation procedures as lists of steps (Sec. III B 2,
//! IV B).

use std::fmt;
use std::str::FromStr;

use isopack_core::{fcc_edge_cells, Friction, GlassSi, Material, ParamError};
use serde::{Deserialize, Serialize};

/// Solid fraction of the granular gas every procedure starts from (FCC at
/// Φ = 0.45, below freezing, Sec. III B 2).
const GAS_SOLID_FRACTION: f64 = 0.45;
/// Damping level of all the paper's MD stages (Sec. II A).
const ZETA: f64 = 0.98;
/// Friction coefficient of glass beads (Sec. II A).
const GLASS_MU: f64 = 0.3;

/// One stage of a preparation procedure. Its serde encoding is part of the
/// cache key, so every parameter that changes the result is a field.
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
    },
    /// Stress-controlled MD (isopack-md) under isotropic pressure P = 1, from
    /// the input packing with velocities zeroed, until the paper's
    /// equilibrium criteria hold or `max_time` has elapsed.
    Compress {
        /// Contact material (κ, ν, µ, ζ).
        material: Material,
        /// Cap on the inertia number I (eq. 23); `None` for no cap.
        max_inertia_number: Option<f64>,
        /// Time limit, in τ.
        max_time: f64,
    },
}

impl Step {
    /// Short name, used in file names and progress lines.
    pub fn name(&self) -> &'static str {
        match self {
            Step::Gas { .. } => "gas",
            Step::Compress { .. } => "compress",
        }
    }

    /// True when the step starts from the previous step's packing.
    pub fn needs_input(&self) -> bool {
        !matches!(self, Step::Gas { .. })
    }
}

/// The states of Table IV that have a procedure so far.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum State {
    /// Frictionless, compressed from the gas at 10 kPa (κ ≃ 39000).
    A,
    /// µ = 0.3, compressed from the gas at 1 kPa (κ ≃ 181000), I ≤ 1e-3.
    D,
}

impl State {
    /// Every implemented state, in table order.
    pub const ALL: [State; 2] = [State::A, State::D];

    /// Material of the state's compression stage: glass at the state's
    /// pressure (κ from E = 70 GPa, ν = 0.3, eq. 21), ζ = 0.98.
    pub fn material(self) -> Material {
        let (pressure_pa, mu) = match self {
            State::A => (1e4, 0.0),
            State::D => (1e3, GLASS_MU),
        };
        let friction = Friction::from_mu(mu).expect("µ of the paper's states is valid");
        Material::from_si(&GlassSi::glass(pressure_pa), friction, ZETA)
            .expect("the paper's glass parameters are valid")
    }

    /// Inertia-number cap of the compression (eq. 23): none for A (the paper
    /// compresses A freely; it reaches its density in a few tens of τ),
    /// 1e-3 for D (Sec. IV B).
    pub fn max_inertia_number(self) -> Option<f64> {
        match self {
            State::A => None,
            State::D => Some(1e-3),
        }
    }
}

impl fmt::Display for State {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            State::A => "A",
            State::D => "D",
        })
    }
}

impl FromStr for State {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim() {
            "A" | "a" => Ok(State::A),
            "D" | "d" => Ok(State::D),
            "B" | "C" | "b" | "c" => Err(format!("state `{s}` has no procedure yet (A and D do)")),
            _ => Err(format!("unknown state `{s}` (known: A, D)")),
        }
    }
}

/// A named chain of steps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Procedure {
    /// Name (the state it makes).
    pub name: String,
    /// Steps in order; the first needs no input.
    pub steps: Vec<Step>,
}

impl Procedure {
    /// The paper's procedure for `state` with `n` beads (n = 4k³) and a time
    /// limit `max_time` (in τ) on the compression.
    pub fn for_state(state: State, n: usize, max_time: f64) -> Result<Self, ParamError> {
        if fcc_edge_cells(n).is_none() {
            return Err(ParamError {
                field: "n",
                value: n as f64,
                reason: "the FCC start needs n = 4k³ (32, 108, 256, 500, 864, 1372, 2048, 2916, 4000, ...)",
            });
        }
        ParamError::positive("max_time", max_time)?;
        let material = state.material();
        Ok(Procedure {
            name: state.to_string(),
            steps: vec![
                Step::Gas {
                    n,
                    phi: GAS_SOLID_FRACTION,
                    material,
                },
                Step::Compress {
                    material,
                    max_inertia_number: state.max_inertia_number(),
                    max_time,
                },
            ],
        })
    }
}
