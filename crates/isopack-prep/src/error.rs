//! What can go wrong while preparing a packing.

use std::path::PathBuf;

use thiserror::Error;

/// What can go wrong while preparing a packing.
#[derive(Debug, Error)]
pub enum PrepError {
    /// A parameter of a procedure or step is invalid.
    #[error(transparent)]
    Param(#[from] isopack_core::ParamError),
    /// A parameter of step `number` (from 1) of a procedure is out of its
    /// range ([`crate::Procedure::validate`]).
    #[error("procedure `{procedure}`: step {number} `{step}`: {source}")]
    Step {
        /// Procedure name.
        procedure: String,
        /// Step number, from 1.
        number: usize,
        /// Step name.
        step: &'static str,
        /// The parameter and its range.
        source: isopack_core::ParamError,
    },
    /// The event-driven stage failed.
    #[error("event-driven stage `{step}`: {source}")]
    Ed {
        /// Step name.
        step: String,
        /// The engine's error.
        source: isopack_ed::EdError,
    },
    /// The molecular-dynamics stage failed.
    #[error("MD stage `{step}`: {source}")]
    Md {
        /// Step name.
        step: String,
        /// The engine's error.
        source: isopack_md::MdError,
    },
    /// A cache file could not be read or written.
    #[error("cache file {path}: {source}")]
    Cache {
        /// The file.
        path: PathBuf,
        /// What failed (boxed: a packing error names its values, and the
        /// other variants should not pay for its size).
        source: Box<isopack_io::IoError>,
    },
    /// A checkpoint records another run than the step it is named after
    /// (other parameters or bead count), or one the engine cannot resume.
    #[error("checkpoint {path} is not one of this step: {problem}")]
    StaleCheckpoint {
        /// The file.
        path: PathBuf,
        /// How it differs from the step.
        problem: String,
    },
    /// A cache file records another step than the one whose key names it.
    #[error("cache file {path} records step key {key}, not the key it is named after")]
    CacheRecord {
        /// The file.
        path: PathBuf,
        /// Key recorded in the file.
        key: String,
    },
    /// The dilation of a C preparation left two beads overlapping as hard
    /// spheres (the input's overlaps exceed 1 − 1/λ).
    #[error("step `mix`: dilation by λ = {dilation} leaves beads {i} and {j} overlapping (centre distance {distance} a < 1 a); the input's overlaps need a larger λ")]
    StillOverlapping {
        /// Dilation factor λ.
        dilation: f64,
        /// First bead.
        i: usize,
        /// Second bead.
        j: usize,
        /// Their centre distance after dilation, in a.
        distance: f64,
    },
    /// An App. E test names a mechanism the packing does not have.
    #[error("mechanism of bead {bead}: {problem}")]
    Mechanism {
        /// The mobile bead.
        bead: u32,
        /// What is wrong.
        problem: String,
    },
    /// A step record could not be encoded.
    #[error("step record: {0}")]
    Record(#[from] serde_json::Error),
    /// A step needs an input packing but is first in its procedure, or the
    /// reverse.
    #[error("procedure `{procedure}`: step {index} `{step}` {problem}")]
    Malformed {
        /// Procedure name.
        procedure: String,
        /// Step index.
        index: usize,
        /// Step name.
        step: String,
        /// What is wrong.
        problem: &'static str,
    },
}
