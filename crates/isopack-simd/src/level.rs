//! The levels, their tokens, and the choice of one: detected, or forced by
//! [`ENV_VAR`].

use std::fmt;
use std::sync::OnceLock;

use crate::detect::cpu_has;
use crate::SimdError;

/// The environment variable that forces a level: `portable`, `avx2` or
/// `avx512`; unset or empty for the best detected.
pub const ENV_VAR: &str = "ISOPACK_SIMD";

/// An instruction level the kernels are compiled for, lowest first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Level {
    /// Code for any CPU (on x86-64: SSE2).
    Portable,
    /// AVX2, FMA and POPCNT.
    Avx2,
    /// AVX-512F, BMI2 and POPCNT, with AVX2 and FMA.
    Avx512,
}

impl Level {
    /// Every level, lowest first.
    pub const ALL: [Level; 3] = [Level::Portable, Level::Avx2, Level::Avx512];

    /// The name [`ENV_VAR`] takes.
    pub fn name(self) -> &'static str {
        match self {
            Level::Portable => "portable",
            Level::Avx2 => "avx2",
            Level::Avx512 => "avx512",
        }
    }

    /// The best level this CPU has.
    pub fn best() -> Level {
        Level::ALL
            .into_iter()
            .rfind(|&l| cpu_has(l))
            .unwrap_or(Level::Portable)
    }

    /// The levels this CPU has, lowest first.
    pub fn available() -> impl Iterator<Item = Level> {
        Level::ALL.into_iter().filter(|&l| cpu_has(l))
    }

    /// The levels this CPU lacks, lowest first.
    pub fn missing() -> impl Iterator<Item = Level> {
        Level::ALL.into_iter().filter(|&l| !cpu_has(l))
    }

    /// The level a value of [`ENV_VAR`] asks for on a CPU whose best level
    /// is `best`: `None` or empty gives `best`; a lower or equal level is
    /// granted; a higher one, or a name that is no level, is an error.
    pub fn resolve(request: Option<&str>, best: Level) -> Result<Level, SimdError> {
        let Some(value) = request.filter(|v| !v.is_empty()) else {
            return Ok(best);
        };
        let Some(requested) = Level::ALL.into_iter().find(|l| l.name() == value) else {
            return Err(SimdError::Unknown {
                value: value.to_string(),
            });
        };
        if requested > best {
            return Err(SimdError::Unsupported { requested, best });
        }
        Ok(requested)
    }
}

impl fmt::Display for Level {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The portable level: any CPU has it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Portable;

/// Proof that this CPU has AVX2, FMA and POPCNT: made only by
/// [`Avx2::try_new`] (or from an [`Avx512`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Avx2 {
    _detected: (),
}

impl Avx2 {
    /// The token, if the CPU has the features.
    pub fn try_new() -> Option<Avx2> {
        cpu_has(Level::Avx2).then_some(Avx2 { _detected: () })
    }
}

/// Proof that this CPU has AVX-512F, BMI2 and POPCNT (and AVX2 and FMA):
/// made only by [`Avx512::try_new`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Avx512 {
    _detected: (),
}

impl Avx512 {
    /// The token, if the CPU has the features.
    pub fn try_new() -> Option<Avx512> {
        cpu_has(Level::Avx512).then_some(Avx512 { _detected: () })
    }

    /// The AVX2 token: detection checked AVX2, FMA and POPCNT too.
    pub fn avx2(self) -> Avx2 {
        Avx2 { _detected: () }
    }
}

/// The level an engine runs its kernels at, with its token.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Simd {
    /// Portable code.
    Portable(Portable),
    /// The AVX2 kernels.
    Avx2(Avx2),
    /// The AVX-512 kernels.
    Avx512(Avx512),
}

impl Simd {
    /// `level` with its token, if the CPU has it.
    pub fn at(level: Level) -> Option<Simd> {
        match level {
            Level::Portable => Some(Simd::Portable(Portable)),
            Level::Avx2 => Avx2::try_new().map(Simd::Avx2),
            Level::Avx512 => Avx512::try_new().map(Simd::Avx512),
        }
    }

    /// The best level this CPU has.
    pub fn best() -> Simd {
        Simd::at(Level::best()).unwrap_or(Simd::Portable(Portable))
    }

    /// The level [`ENV_VAR`] asks for (read once per process; see
    /// [`Level::resolve`]), or the best detected when it is unset.
    pub fn from_env() -> Result<Simd, SimdError> {
        static CHOSEN: OnceLock<Result<Level, SimdError>> = OnceLock::new();
        let chosen = CHOSEN.get_or_init(|| {
            let value = std::env::var_os(ENV_VAR).map(|v| v.to_string_lossy().into_owned());
            Level::resolve(value.as_deref(), Level::best())
        });
        let level = chosen.clone()?;
        Ok(Simd::at(level).unwrap_or(Simd::Portable(Portable)))
    }

    /// Every level this CPU has, lowest first, with its token: for code
    /// that runs each path (the tests that compare them; they name
    /// [`Level::missing`] as skipped).
    pub fn each_available() -> Vec<Simd> {
        Level::available().filter_map(Simd::at).collect()
    }

    /// The level.
    pub fn level(self) -> Level {
        match self {
            Simd::Portable(_) => Level::Portable,
            Simd::Avx2(_) => Level::Avx2,
            Simd::Avx512(_) => Level::Avx512,
        }
    }

    /// The AVX-512 token, at that level.
    pub fn avx512(self) -> Option<Avx512> {
        match self {
            Simd::Avx512(token) => Some(token),
            _ => None,
        }
    }
}

impl fmt::Display for Simd {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.level().fmt(f)
    }
}
