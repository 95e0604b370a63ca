//! The rule that tells force-carrying contacts and rattlers apart
//! (Sec. III E 1, IV B).

use isopack_core::{Friction, ParamError};
use serde::Serialize;

use crate::StructureError;

/// The rule that separates force-carrying contacts and backbone beads from
/// rattlers (Sec. III E 1 and IV B).
///
/// A contact carries force when its elastic normal force exceeds
/// `force_tolerance`; a bead stays in the backbone when it keeps at least
/// `min_contacts` force-carrying contacts with other backbone beads.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Threshold {
    min_contacts: usize,
    force_tolerance: f64,
}

impl Threshold {
    /// The paper's force tolerance, 1e-4 a²P: its equilibrium criterion
    /// (Sec. III B 2) accepts a net force of 1e-4 a²P on every bead, so a
    /// smaller contact force cannot be told from the force on a rattler
    /// resting against the backbone. It is about 1e-4 ⟨N⟩ (⟨N⟩ = πa²P/(zΦ)
    /// ≈ 0.8–1.3 a²P by eq. 22).
    pub const PAPER_FORCE_TOLERANCE: f64 = 1e-4;

    /// Fewest force-carrying contacts of a frictionless backbone bead: fewer
    /// than three is a mechanism, exactly three cannot balance compressive
    /// normal forces (Sec. III E 1).
    pub const FRICTIONLESS_MIN_CONTACTS: usize = 4;

    /// Fewest force-carrying contacts of a frictional backbone bead: two
    /// contacts can carry (even large) forces with friction (Sec. IV B).
    pub const FRICTIONAL_MIN_CONTACTS: usize = 2;

    /// The paper's rule for contacts of friction `friction`: 4 contacts
    /// without friction, 2 with (any µ > 0, including µ = ∞), tolerance
    /// [`Threshold::PAPER_FORCE_TOLERANCE`].
    pub fn paper(friction: Friction) -> Self {
        let min_contacts = if friction.is_frictional() {
            Self::FRICTIONAL_MIN_CONTACTS
        } else {
            Self::FRICTIONLESS_MIN_CONTACTS
        };
        Threshold {
            min_contacts,
            force_tolerance: Self::PAPER_FORCE_TOLERANCE,
        }
    }

    /// A custom rule: `min_contacts ≥ 1`, `force_tolerance` finite and ≥ 0
    /// (in a²P).
    pub fn new(min_contacts: usize, force_tolerance: f64) -> Result<Self, StructureError> {
        if min_contacts == 0 {
            return Err(ParamError {
                field: "min_contacts",
                value: 0.0,
                reason: "a backbone bead needs at least one contact",
            }
            .into());
        }
        ParamError::non_negative("force_tolerance", force_tolerance)?;
        Ok(Threshold {
            min_contacts,
            force_tolerance,
        })
    }

    /// Fewest force-carrying contacts a backbone bead must keep.
    pub fn min_contacts(&self) -> usize {
        self.min_contacts
    }

    /// Normal force a contact must exceed to carry force, in a²P.
    pub fn force_tolerance(&self) -> f64 {
        self.force_tolerance
    }

    /// True when a contact with elastic normal force `normal_force` carries
    /// force.
    pub fn carries_force(&self, normal_force: f64) -> bool {
        normal_force > self.force_tolerance
    }
}
