//! `cargo xtask figures-from-dumps`: the figures from finished packings
//! written as LAMMPS dumps (`X-k.dump`, `X-k.contacts.dump` and their
//! `.units.json` sidecars, as `reproduce-table-iv` writes them), without
//! the pipeline — how the n = 4000 figures are made from `/work/runs/full`
//! until `cargo xtask reproduce --figure N` exists.

use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::Args;
use isopack_analysis::{analyse, Analysis, AnalysisParams};
use isopack_core::Packing;
use isopack_io::{
    contacts_path_beside, read_lammps_packing, read_units_sidecar, ContactColumns, DumpInput,
};
use isopack_prep::State;

use super::{needs, write, FigureSample, FIGURES};

/// Options of `figures-from-dumps`.
#[derive(Args, Debug)]
pub struct FiguresFromDumpsArgs {
    /// Folder of the dumps (`A-0.dump`, `Ap-3.dump`, ...).
    #[arg(long)]
    dumps: PathBuf,
    /// Figures to draw, comma-separated (default: all that are made).
    #[arg(long, value_delimiter = ',')]
    figure: Vec<u32>,
    /// Samples per state read (k = 0 .. samples−1).
    #[arg(long, default_value_t = 5)]
    samples: usize,
    /// Output folder of `figure-<n>.svg/.png/.csv` and `figures.md`.
    #[arg(long, default_value = "target/figures")]
    out: PathBuf,
}

/// One loaded sample.
struct Loaded {
    state: State,
    index: usize,
    packing: Packing,
    analysis: Analysis,
}

/// Reads `X-k.dump` of `state` in `dir` and analyses it (no rigidity check:
/// no figure uses it).
fn load(dir: &Path, state: State, index: usize) -> anyhow::Result<Loaded> {
    let beads = dir.join(format!("{}-{index}.dump", state.file_stem()));
    let packing = read_dump(&beads)?;
    let params = AnalysisParams {
        threshold: None,
        rigidity: None,
    };
    let analysis =
        analyse(&packing, &params).with_context(|| format!("analysing {}", beads.display()))?;
    Ok(Loaded {
        state,
        index,
        packing,
        analysis,
    })
}

/// The packing of bead dump `beads` (`X-k.dump`), with its contact dump
/// `X-k.contacts.dump` and the material of its units sidecar, in isopack's
/// reduced units (as `reproduce-table-iv` writes them).
pub(crate) fn read_dump(beads: &Path) -> anyhow::Result<Packing> {
    let material = read_units_sidecar(beads)?
        .with_context(|| format!("no units sidecar beside {}", beads.display()))?;
    let contacts = contacts_path_beside(beads);
    let columns = ContactColumns::default();
    let input = DumpInput {
        beads,
        contacts: Some(&contacts),
        columns: &columns,
        material,
        pressure: 1.0,
    };
    Ok(read_lammps_packing(&input)?)
}

/// Loads what the figures need (samples of other bead counts than the
/// dumps' are skipped with a note) and writes them with their summaries.
pub fn run_from_dumps(args: FiguresFromDumpsArgs) -> anyhow::Result<()> {
    let figures = if args.figure.is_empty() {
        FIGURES.to_vec()
    } else {
        args.figure.clone()
    };
    let mut states: Vec<State> = Vec::new();
    for &f in &figures {
        for (state, n) in needs(f)? {
            match n {
                None if !states.contains(&state) => states.push(state),
                None => {}
                Some(n) => eprintln!(
                    "figure {f}: state {state} at n = {n} is not read from dumps; drawn without it"
                ),
            }
        }
    }
    let mut loaded = Vec::new();
    for &state in &states {
        for index in 0..args.samples {
            loaded.push(load(&args.dumps, state, index)?);
        }
    }
    let samples: Vec<FigureSample<'_>> = loaded
        .iter()
        // The dumps of reproduce-table-iv: sample k has seed 1 + k.
        .map(|l| {
            FigureSample::new(
                l.state,
                l.packing.n(),
                l.index,
                1 + l.index as u64,
                &l.packing,
                &l.analysis,
            )
        })
        .collect();
    let mut report = String::new();
    for &f in &figures {
        let summary = write(f, &samples, &args.out)?;
        println!("{summary}");
        report += &format!("{summary}\n");
    }
    isopack_io::write_text(args.out.join("figures.md"), &report)?;
    Ok(())
}
