//! `isopack info FILE`: what a snapshot or dump holds (beads, contacts,
//! cell, Φ, material) and where it came from (provenance).

use std::path::PathBuf;

use clap::Args;
use isopack_core::Packing;
use isopack_io::Provenance;
use isopack_prep::StepRecord;
use serde_json::{json, Value};

use crate::load::{load, DumpArgs};
use crate::output;

/// Options of `isopack info`.
#[derive(Args, Debug)]
pub struct InfoArgs {
    /// An isopack snapshot or a LAMMPS text dump of the beads.
    pub file: PathBuf,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub dump: DumpArgs,
}

/// Runs `isopack info`.
pub fn run(args: &InfoArgs) -> anyhow::Result<()> {
    let loaded = load(&args.file, &args.dump)?;
    let summary = summary(&loaded.packing);
    if args.json {
        let mut object = summary;
        object["file"] = json!(args.file.display().to_string());
        object["format"] = json!(loaded.format);
        object["provenance"] = loaded
            .provenance
            .as_ref()
            .map_or(Value::Null, provenance_json);
        return output::line(&serde_json::to_string_pretty(&object)?);
    }
    output::line(&format!("{} ({})", args.file.display(), loaded.format))?;
    output::line(&text(&summary))?;
    match &loaded.provenance {
        Some(p) => output::line(&provenance_text(p)),
        None => output::line("provenance: none (not an isopack snapshot)"),
    }
}

/// The packing's counts, cell and material, with the key names of
/// `isopack analyse --json` (`phi`, ...). µ = ∞ is written `"inf"`.
pub fn summary(p: &Packing) -> Value {
    let m = &p.material;
    json!({
        "n": p.n(),
        "contacts": p.contacts.len(),
        "box": p.cell.lengths().to_array(),
        "phi": p.solid_fraction(),
        "diameter": 1.0, // the unit of length: every bead has it
        "material": {
            "kappa": m.kappa(),
            "poisson": m.poisson(),
            "mu": number_or_inf(m.friction().mu()),
            "zeta": m.zeta(),
        },
    })
}

/// A number, or `"inf"` for +∞ (JSON has no infinity).
pub fn number_or_inf(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        json!("inf")
    }
}

fn text(s: &Value) -> String {
    let b = &s["box"];
    let m = &s["material"];
    let mu = match &m["mu"] {
        Value::String(t) => t.clone(),
        v => v.to_string(),
    };
    format!(
        "beads: {}\ncontacts: {} (all recorded, before any force threshold)\ncell: {} × {} × {} a, Φ = {:.6}\nmaterial: κ = {}, ν = {}, µ = {mu}, ζ = {}",
        s["n"], s["contacts"], b[0], b[1], b[2],
        s["phi"].as_f64().unwrap_or(f64::NAN),
        m["kappa"], m["poisson"], m["zeta"]
    )
}

fn provenance_json(p: &Provenance) -> Value {
    json!({
        "procedure": p.procedure,
        "step": p.step,
        "seed": p.seed,
        "parameters": p.parameters_json().unwrap_or(Value::Null),
        "isopack_version": p.isopack_version,
        "git_revision": p.git_revision,
        "parent": p.parent,
        "created_utc": p.created_unix_s.map(utc),
    })
}

fn provenance_text(p: &Provenance) -> String {
    let optional = |v: &Option<String>| v.clone().unwrap_or_else(|| "not recorded".into());
    format!(
        "made by: procedure {}, step {}, seed {}\n{}\nisopack version: {}\ngit revision: {}\nparent step key: {}\ncreated: {}",
        p.procedure,
        p.step,
        p.seed,
        steps_text(p),
        p.isopack_version,
        optional(&p.git_revision),
        optional(&p.parent),
        optional(&p.created_unix_s.map(utc)),
    )
}

/// The steps that made a snapshot of `isopack prepare`, one line each in
/// words (`1. gas [key 041cfeb5aed11bd3]: melted after ...`); other
/// parameters as their JSON.
fn steps_text(p: &Provenance) -> String {
    let steps = p
        .parameters_json()
        .ok()
        .and_then(|v| serde_json::from_value::<Vec<StepRecord>>(v["steps"].clone()).ok());
    match steps {
        Some(steps) if !steps.is_empty() => {
            let lines: Vec<String> = steps
                .iter()
                .enumerate()
                .map(|(k, r)| {
                    format!(
                        "  {}. {} [key {}]: {}",
                        k + 1,
                        r.step.name(),
                        r.key,
                        r.outcome
                    )
                })
                .collect();
            format!("steps:\n{}", lines.join("\n"))
        }
        _ => format!("parameters: {}", p.parameters),
    }
}

/// RFC 3339 UTC time of a Unix time in seconds.
fn utc(unix_s: u64) -> String {
    let time = std::time::UNIX_EPOCH + std::time::Duration::from_secs(unix_s);
    humantime::format_rfc3339_seconds(time).to_string()
}

#[cfg(test)]
mod tests {
    use super::utc;

    #[test]
    fn utc_matches_known_dates() {
        assert_eq!(utc(0), "1970-01-01T00:00:00Z");
        // 2000-02-29 (a leap day of a century leap year) 12:34:56.
        assert_eq!(utc(951_827_696), "2000-02-29T12:34:56Z");
        assert_eq!(utc(4_102_444_799), "2099-12-31T23:59:59Z");
    }
}
