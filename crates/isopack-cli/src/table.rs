//! `isopack table DIR`: Table IV (beside the paper's values) from the
//! finished snapshots in DIR, without rebuilding anything: each snapshot is
//! analysed, grouped by its procedure (state), and tabulated by
//! isopack-analysis' `TableIv`, as `cargo xtask reproduce-table-iv` does.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context};
use clap::Args;
use isopack_analysis::{RunInfo, RunProvenance, StateResult, TableIv};
use isopack_io::read_snapshot;
use isopack_prep::ENGINE_REVISION;

use crate::analyse::{measure, MeasureArgs};
use crate::output;

/// Options of `isopack table`.
#[derive(Args, Debug)]
pub struct TableArgs {
    /// A folder of finished snapshots (`*.isnap`, as `isopack prepare --out DIR` writes them).
    pub dir: PathBuf,
    /// Print `table-iv.json` instead of Markdown.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub measure: MeasureArgs,
    /// Only the snapshots of this many beads (a folder may hold several sizes).
    #[arg(long)]
    pub n: Option<usize>,
}

/// Runs `isopack table`.
pub fn run(args: &TableArgs) -> anyhow::Result<()> {
    let start = Instant::now();
    let files = snapshots(&args.dir)?;
    let mut states: BTreeMap<String, StateResult> = BTreeMap::new();
    let mut kappas: BTreeMap<String, f64> = BTreeMap::new();
    let mut seeds = Vec::new();
    let mut sizes = Vec::new();
    for file in &files {
        let snapshot = read_snapshot(file)?;
        if args.n.is_some_and(|n| n != snapshot.packing.n()) {
            continue;
        }
        let state = snapshot.provenance.procedure.clone();
        seeds.push(snapshot.provenance.seed);
        sizes.push(snapshot.packing.n());
        kappas.insert(state.clone(), snapshot.packing.material.kappa());
        let m = measure(snapshot.packing, &args.measure)
            .with_context(|| format!("analysing `{}`", file.display()))?;
        states.entry(state).or_default().push(&m.analysis);
    }
    sizes.sort_unstable();
    sizes.dedup();
    match sizes[..] {
        [] => bail!(
            "no snapshot of {} beads in `{}`",
            args.n.unwrap_or(0),
            args.dir.display()
        ),
        [_] => {}
        [small, .., large] => bail!(
            "`{}` holds packings of {small} to {large} beads: choose one size with --n",
            args.dir.display()
        ),
    }
    seeds.sort_unstable();
    seeds.dedup();
    let samples = states
        .values()
        .filter_map(|s| s.values.values().map(Vec::len).max())
        .max()
        .unwrap_or(0);
    let table = TableIv {
        info: RunInfo {
            n: sizes[0],
            samples,
            wall_seconds: start.elapsed().as_secs_f64(),
            kappas: kappas.into_iter().collect(),
        },
        states,
    };
    let provenance = RunProvenance::capture(seeds, ENGINE_REVISION);
    if args.json {
        output::line(&serde_json::to_string_pretty(&table.json(&provenance))?)
    } else {
        output::line(table.markdown(&provenance).trim_end())
    }
}

/// The `*.isnap` files directly in `dir`, sorted.
fn snapshots(dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let entries = std::fs::read_dir(dir)
        .with_context(|| format!("cannot read folder `{}`", dir.display()))?;
    let mut files = Vec::new();
    for entry in entries {
        let path = entry
            .with_context(|| format!("cannot read folder `{}`", dir.display()))?
            .path();
        if path.extension().is_some_and(|e| e == "isnap") {
            files.push(path);
        }
    }
    if files.is_empty() {
        bail!(
            "no snapshots (*.isnap) in `{}`: make some with `isopack prepare --out {}`",
            dir.display(),
            dir.display()
        );
    }
    files.sort();
    Ok(files)
}
