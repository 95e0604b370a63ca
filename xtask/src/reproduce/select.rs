//! `cargo xtask reproduce --table … --figure … [--all]`: every table and
//! figure of the paper from one command. Each asks for the states (and
//! bead counts) it needs; the union is built once through the cached
//! pipeline ([`super::ensemble`]), so asking for Table I after Table IV
//! builds only A'.

use std::collections::{BTreeMap, BTreeSet};

use anyhow::{bail, Context};
use clap::Args;
use isopack_analysis::tables::{measure, Table, TableId};
use isopack_analysis::{AnalysisParams, RunProvenance};
use isopack_prep::State;
use rayon::prelude::*;

use super::ensemble::{self, Ensemble};
use super::{limits, parse_states, write_table_iv, ReproduceArgs};
use crate::figures::{self, FigureSample};
use crate::run::RunArgs;
use crate::table_iii::TableIiiArgs;

/// Options of `reproduce`: those of `reproduce-table-iv` (its `--states`
/// choose Table IV's states) and what to produce.
#[derive(Args, Debug)]
pub struct SelectArgs {
    /// Tables, comma-separated: I, II, III, IV, V, VI, VII, VIII, and
    /// `extra` (A's other numbers: z, Z(5/3), ΔΦ, triangles, tetrahedra).
    #[arg(long, value_delimiter = ',')]
    table: Vec<String>,
    /// Figures, comma-separated: 1 to 12.
    #[arg(long, value_delimiter = ',')]
    figure: Vec<u32>,
    /// Every table and Figs. 1–11 (Fig. 12 runs App. E's MD tests, hours at
    /// n = 4000: ask for it with `--figure 12`).
    #[arg(long)]
    all: bool,
    /// Table IV's and the run options (last: the SLURM ones close the
    /// help).
    #[command(flatten)]
    iv: ReproduceArgs,
}

/// A table the command can write.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Wanted {
    /// Table III (D under other pressures, ζ, I_max): the lead's module.
    TableIii,
    /// Table IV, for `--states`.
    TableIv,
    /// A structure table of isopack-analysis.
    Structure(TableId),
}

fn parse_table(name: &str) -> anyhow::Result<Wanted> {
    match name.trim() {
        n if n.eq_ignore_ascii_case("III") => Ok(Wanted::TableIii),
        n if n.eq_ignore_ascii_case("IV") => Ok(Wanted::TableIv),
        n => TableId::parse(n).map(Wanted::Structure).ok_or_else(|| {
            anyhow::anyhow!(
                "--table {n}: unknown table (known: I, II, III, IV, V, VI, VII, VIII, extra)"
            )
        }),
    }
}

/// Runs the task.
pub fn run(args: SelectArgs) -> anyhow::Result<()> {
    let run = &args.iv.run;
    let (n, samples) = run.size();
    limits::check(&args.iv)?;
    let (tables, figures) = selection(&args)?;
    let iv_states = parse_states(&args.iv.states)?;
    let needs = needs(&tables, &figures, &iv_states, n)?;
    if run.submitted("the tables and figures")? {
        return Ok(());
    }
    let provenance = run.provenance();
    // The rigidity check is the costly part of the analysis; only Tables
    // III and IV report it.
    let params = if tables.contains(&Wanted::TableIv) || tables.contains(&Wanted::TableIii) {
        AnalysisParams::default()
    } else {
        AnalysisParams {
            rigidity: None,
            ..AnalysisParams::default()
        }
    };
    let mut ensembles = BTreeMap::new();
    for (&bead_count, states) in &needs {
        let states: Vec<State> = states.iter().copied().collect();
        let built = ensemble::build(&args.iv, bead_count, samples, &states, &params, &provenance)?;
        ensembles.insert(bead_count, built);
    }
    // Table III's rows are D variants with their own procedures
    // (reproduce-table-iii), built in the same cache.
    let table_iii = TableIiiArgs::paper_rows(run.clone());
    if run.only_sample()?.is_some() {
        if tables.contains(&Wanted::TableIii) {
            crate::table_iii::write(&table_iii)?;
        }
        return Ok(()); // one array task of a SLURM run: the collect job writes the rest
    }
    let own = &ensembles[&n];
    let mut written = Vec::new();
    for &table in &tables {
        let md = match table {
            Wanted::TableIv => write_table_iv(&args.iv, &iv_states, own, &provenance)?,
            Wanted::TableIii => crate::table_iii::write(&table_iii)?
                .context("Table III of the whole run (no --sample)")?,
            Wanted::Structure(id) => write_structure_table(run, id, own, &provenance)?,
        };
        crate::stdout::line(format_args!("{md}"))?;
        written.push(table_stem(table));
    }
    let all_samples: Vec<FigureSample<'_>> = ensembles.values().flat_map(figure_samples).collect();
    for &number in &figures {
        let md = if number == 12 {
            crate::appendix_e::write(&crate::appendix_e::Options {
                out: &run.out,
                n,
                samples,
                seed: run.seed,
                max_time: run.max_time,
                threads: run.threads,
                pipeline: &run.pipeline,
                tests: crate::appendix_e::TESTS_PER_PRESSURE,
                turns: crate::appendix_e::TURNS,
            })
        } else {
            figures::write(number, &all_samples, &run.out)
        }
        .with_context(|| format!("figure {number}"))?;
        crate::stdout::line(format_args!("{md}"))?;
        written.push(format!("figure-{number}"));
    }
    crate::stdout::line(format_args!(
        "written in {}: {}",
        run.out.display(),
        written.join(", ")
    ))?;
    Ok(())
}

/// The tables and figures asked for, each once, in order.
fn selection(args: &SelectArgs) -> anyhow::Result<(BTreeSet<Wanted>, BTreeSet<u32>)> {
    let mut tables: BTreeSet<Wanted> = args
        .table
        .iter()
        .map(|t| parse_table(t))
        .collect::<anyhow::Result<_>>()?;
    let mut figures: BTreeSet<u32> = args.figure.iter().copied().collect();
    if args.all {
        tables.extend([Wanted::TableIii, Wanted::TableIv]);
        tables.extend(TableId::ALL.map(Wanted::Structure));
        // Every figure this build draws (Fig. 12 is asked by name only
        // until it exists: `--all` must not fail on it).
        figures.extend(figures::FIGURES);
    }
    if let Some(bad) = figures.iter().find(|f| !(1..=12).contains(*f)) {
        bail!("--figure {bad}: the paper's figures are 1 to 12");
    }
    if tables.is_empty() && figures.is_empty() {
        bail!("nothing to reproduce: give --table, --figure or --all");
    }
    Ok((tables, figures))
}

/// The states each bead count needs: Table IV's `--states`, each structure
/// table's states at the run's `n`, and what each figure declares.
fn needs(
    tables: &BTreeSet<Wanted>,
    figures: &BTreeSet<u32>,
    iv_states: &[State],
    n: usize,
) -> anyhow::Result<BTreeMap<usize, BTreeSet<State>>> {
    let mut needs: BTreeMap<usize, BTreeSet<State>> = BTreeMap::new();
    for &table in tables {
        let states: Vec<State> = match table {
            Wanted::TableIv => iv_states.to_vec(),
            // Table III builds its own D variants (the lead's module).
            Wanted::TableIii => Vec::new(),
            Wanted::Structure(id) => table_states(id)?,
        };
        needs.entry(n).or_default().extend(states);
    }
    for &number in figures {
        for (state, count) in figures::needs(number)? {
            let count = count.unwrap_or(n);
            if isopack_core::fcc_edge_cells(count).is_none() {
                bail!("figure {number} asks for n = {count}, which is not 4k³");
            }
            needs.entry(count).or_default().insert(state);
        }
    }
    // The run's own bead count always has an ensemble (possibly empty).
    needs.entry(n).or_default();
    Ok(needs)
}

/// The states structure table `id` reads.
fn table_states(id: TableId) -> anyhow::Result<Vec<State>> {
    id.states()
        .iter()
        .map(|s| s.parse::<State>().map_err(|e| anyhow::anyhow!("{e}")))
        .collect()
}

fn table_stem(table: Wanted) -> String {
    match table {
        Wanted::TableIii => "table-iii".into(),
        Wanted::TableIv => "table-iv".into(),
        Wanted::Structure(id) => id.file_stem(),
    }
}

/// Measures every sample of the table's states (in parallel), writes
/// `DIR/table-<x>.md` and `.json`, and returns the Markdown.
fn write_structure_table(
    args: &RunArgs,
    id: TableId,
    ensemble: &Ensemble,
    provenance: &RunProvenance,
) -> anyhow::Result<String> {
    let (n, samples) = args.size();
    let chosen = ensemble.of(&table_states(id)?);
    let measured: Vec<(String, _)> = chosen
        .par_iter()
        .map(|s| {
            let state = s.state.to_string();
            let rows = measure(id, &state, &s.packing, &s.analysis, s.seed)
                .with_context(|| format!("table {}: {state}-{}", id.name(), s.index))?;
            Ok((state, rows))
        })
        .collect::<anyhow::Result<_>>()?;
    let mut table = Table::new(id, n, samples);
    for (state, rows) in measured {
        table.push(&state, rows);
    }
    let md = table.markdown(provenance);
    let stem = id.file_stem();
    isopack_io::write_text(args.out.join(format!("{stem}.md")), &md)?;
    isopack_io::write_text(
        args.out.join(format!("{stem}.json")),
        &serde_json::to_string_pretty(&table.json(provenance))?,
    )?;
    Ok(md)
}

fn figure_samples(ensemble: &Ensemble) -> impl Iterator<Item = FigureSample<'_>> {
    ensemble
        .samples
        .iter()
        .map(|s| FigureSample::new(s.state, s.n, s.index, s.seed, &s.packing, &s.analysis))
}
