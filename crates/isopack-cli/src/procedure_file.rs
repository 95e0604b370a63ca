//! Procedure files: a [`Procedure`] (its steps, their parameters and
//! materials) in TOML, so a variant of a state (another µ, P, ζ, I_max, n)
//! runs without code. The file is the serde encoding of `Procedure`, the
//! same one that keys the cache: a file equal to a built-in state's gives
//! that state's cache keys, hence its packings.

use std::path::Path;

use anyhow::{anyhow, Context};
use isopack_core::Material;
use isopack_prep::{Procedure, Step};
use serde_json::Value;

/// Reads and checks the procedure in `path`: TOML syntax and shape (the
/// toml crate's message names line and column), then every material
/// through [`Material::from_kappa`] (serde does not validate).
pub fn read_procedure(path: &Path) -> anyhow::Result<Procedure> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read procedure file `{}`", path.display()))?;
    let procedure: Procedure =
        toml::from_str(&text).map_err(|e| anyhow!("procedure file `{}`: {e}", path.display()))?;
    for (index, step) in procedure.steps.iter().enumerate() {
        check_materials(&serde_json::to_value(step)?).map_err(|e| {
            anyhow!(
                "procedure file `{}`: step {} `{}`: {e}",
                path.display(),
                index + 1,
                step.name()
            )
        })?;
    }
    Ok(procedure)
}

/// The procedure as TOML, with a comment line naming where it came from.
pub fn to_toml(procedure: &Procedure, origin: &str) -> anyhow::Result<String> {
    let body = toml::to_string(procedure)?;
    Ok(format!("# isopack procedure: {origin}\n# Run it with `isopack prepare FILE.toml --seed S --out DIR`.\n{body}"))
}

/// Validates every object that has the fields of a [`Material`].
fn check_materials(value: &Value) -> anyhow::Result<()> {
    match value {
        Value::Object(map) => {
            if ["kappa", "poisson", "friction", "zeta"]
                .iter()
                .all(|k| map.contains_key(*k))
            {
                let m: Material = serde_json::from_value(value.clone())?;
                Material::from_kappa(m.kappa(), m.poisson(), m.friction(), m.zeta())?;
            }
            map.values().try_for_each(check_materials)
        }
        Value::Array(items) => items.iter().try_for_each(check_materials),
        _ => Ok(()),
    }
}

/// Sets the number of beads of the procedure's gas step (`--n` on the
/// command line); `false` when it has none.
pub fn set_beads(procedure: &mut Procedure, beads: usize) -> bool {
    let mut found = false;
    for step in &mut procedure.steps {
        if let Step::Gas { n, .. } = step {
            *n = beads;
            found = true;
        }
    }
    found
}
