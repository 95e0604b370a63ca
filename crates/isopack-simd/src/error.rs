//! Why a requested instruction level cannot be used.

use std::fmt;

use crate::{Level, ENV_VAR};

/// A level forced through [`ENV_VAR`] that cannot be used.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SimdError {
    /// The value names no level.
    Unknown {
        /// The value given.
        value: String,
    },
    /// The CPU lacks the level asked for.
    Unsupported {
        /// The level asked for.
        requested: Level,
        /// The best level this CPU has.
        best: Level,
    },
}

impl fmt::Display for SimdError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimdError::Unknown { value } => write!(
                f,
                "{ENV_VAR}={value:?} names no instruction level: use portable, avx2 or avx512 (or leave it unset for the best detected)"
            ),
            SimdError::Unsupported { requested, best } => write!(
                f,
                "{ENV_VAR}={requested} asks for instructions this CPU lacks: its best level is {best}"
            ),
        }
    }
}

impl std::error::Error for SimdError {}
