//! `cargo xtask reproduce-table-iv`: prepares the paper's states with
//! isopack-prep, measures them with isopack-analysis and prints Table IV
//! beside the paper's values. The ensemble of samples is built in
//! [`ensemble`], shared with `cargo xtask reproduce` ([`select`]).

mod ensemble;
mod limits;
pub mod select;

pub use ensemble::{workers, write_sample_files, Finished};

use std::collections::BTreeMap;

use anyhow::bail;
use clap::Args;
use isopack_analysis::{AnalysisParams, RunInfo, RunProvenance, TableIv};
use isopack_prep::{State, StepOutcome};

use crate::run::RunArgs;
use ensemble::{Ensemble, Recipe, Sample};

/// Options of `reproduce-table-iv`: the run options and the states.
#[derive(Args, Debug)]
pub struct ReproduceArgs {
    /// States to build, comma-separated: A, A' (or Ap), B, C, D, Z. B
    /// builds on D's packings and C on A's, from the same cache.
    #[arg(long, value_delimiter = ',', default_value = "A,B,C,D")]
    states: Vec<String>,
    /// State C's dilation λ before mixing (the paper: 1.005; its check of
    /// the route: 1.01).
    #[arg(long, default_value_t = 1.005, allow_negative_numbers = true)]
    c_dilation: f64,
    /// State C's mixing length, collisions per bead (2 N_coll / n; the
    /// paper: 50; its check of the route: 0, no mixing).
    #[arg(long, default_value_t = 50.0, allow_negative_numbers = true)]
    c_collisions: f64,
    /// The run options (last: the SLURM ones close the help).
    #[command(flatten)]
    run: RunArgs,
}

/// Runs the task.
pub fn run(args: ReproduceArgs) -> anyhow::Result<()> {
    let (n, samples) = args.run.size();
    limits::check(&args)?;
    let states = parse_states(&args.states)?;
    if args.run.submitted("Table IV")? {
        return Ok(());
    }
    let provenance = args.run.provenance();
    let ensemble = ensemble::build(
        &args,
        n,
        samples,
        &states,
        &AnalysisParams::default(),
        &provenance,
    )?;
    if args.run.only_sample()?.is_some() {
        return Ok(()); // one array task of a SLURM run: the collect job writes the tables
    }
    let md = write_table_iv(&args, &states, &ensemble, &provenance)?;
    crate::stdout::line(format_args!("{md}"))?;
    let written = args.run.out.join("table-iv.md");
    crate::stdout::line(format_args!("written: {}", written.display()))?;
    Ok(())
}

/// Writes `DIR/table-iv.md` and `DIR/table-iv.json` for `states` of the
/// ensemble and returns the Markdown.
fn write_table_iv(
    args: &ReproduceArgs,
    states: &[State],
    ensemble: &Ensemble,
    provenance: &RunProvenance,
) -> anyhow::Result<String> {
    let (n, samples) = args.run.size();
    let chosen = ensemble.of(states);
    let info = RunInfo {
        n,
        samples,
        wall_seconds: ensemble.wall_seconds,
        kappas: states
            .iter()
            .map(|s| (s.to_string(), s.material().kappa()))
            .collect(),
    };
    let table = TableIv {
        info,
        states: collect(&chosen),
    };
    let mut md = table.markdown(provenance);
    md.extend(Recipe::of(args, n).c_note(states));
    md.push_str(&sample_lines(&chosen));
    let json = table.json(provenance);
    isopack_io::write_text(args.run.out.join("table-iv.md"), &md)?;
    isopack_io::write_text(
        args.run.out.join("table-iv.json"),
        &serde_json::to_string_pretty(&json)?,
    )?;
    Ok(md)
}

fn parse_states(names: &[String]) -> anyhow::Result<Vec<State>> {
    let mut states: Vec<State> = names
        .iter()
        .map(|s| {
            s.parse::<State>()
                .map_err(|e| anyhow::anyhow!("--states: {e}"))
        })
        .collect::<anyhow::Result<_>>()?;
    states.sort();
    states.dedup();
    if states.is_empty() {
        bail!("--states is empty (known: A, A' (or Ap), B, C, D, Z)");
    }
    Ok(states)
}

/// Per-state results of Table IV from the samples' analyses.
fn collect(samples: &[&Sample]) -> BTreeMap<String, isopack_analysis::StateResult> {
    let mut out: BTreeMap<String, isopack_analysis::StateResult> = BTreeMap::new();
    for s in samples {
        out.entry(s.state.to_string())
            .or_default()
            .push(&s.analysis);
    }
    out
}

/// One line per sample: how each of its MD stages ended (B and C run the
/// stages of D and A first), the residuals of the last one, and what the
/// rigidity check says, so a sample stopped by the time limit or with a
/// floppy backbone is never silently counted.
fn sample_lines(samples: &[&Sample]) -> String {
    let mut out = String::from("\n| sample | MD stages | τ | steps | max force | stress error | Ek per bead | backbone | k | h | h/N*_f | z0 |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
    for s in samples {
        let md: Vec<&StepOutcome> = s
            .records
            .iter()
            .map(|r| &r.outcome)
            .filter(|o| matches!(o, StepOutcome::Md { .. }))
            .collect();
        let verdicts: Vec<String> = md.iter().map(|o| md_verdict(o)).collect();
        let Some(&&StepOutcome::Md {
            duration,
            steps,
            max_force,
            stress_error,
            kinetic_energy_per_bead,
            ..
        }) = md.last()
        else {
            continue;
        };
        let r = s.analysis.rigidity.as_ref();
        let rigid = match r.map(|r| (r.rigid, r.failing_bead)) {
            Some((true, _)) => "rigid".to_string(),
            Some((false, Some(b))) => format!("FLOPPY (bead {b})"),
            Some((false, None)) => "FLOPPY".to_string(),
            None => "not checked".to_string(),
        };
        let opt = |v: Option<usize>| v.map_or("—".into(), |v| v.to_string());
        let optf = |v: Option<f64>| v.map_or("—".into(), |v| format!("{v:.3}"));
        out.push_str(&format!(
            "| {}-{} | {} | {duration:.1} | {steps} | {max_force:.2e} | {stress_error:.2e} | {kinetic_energy_per_bead:.2e} | {rigid} | {} | {} | {} | {} |\n",
            s.state,
            s.index,
            verdicts.join(" → "),
            opt(r.and_then(|r| r.k)),
            opt(r.and_then(|r| r.h)),
            optf(r.and_then(|r| r.h_per_dof)),
            optf(r.and_then(|r| r.z0))
        ));
    }
    out
}

/// "equilibrium", "equilibrium (1 quench)" or a loud time-limit mark.
fn md_verdict(outcome: &StepOutcome) -> String {
    match outcome {
        StepOutcome::Md {
            equilibrium: true,
            quenches: 0,
            ..
        } => "equilibrium".to_string(),
        StepOutcome::Md {
            equilibrium: true,
            quenches,
            ..
        } => format!("equilibrium ({quenches} quench)"),
        _ => "TIME LIMIT (not equilibrated)".to_string(),
    }
}
