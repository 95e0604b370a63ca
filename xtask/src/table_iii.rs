//! `cargo xtask reproduce-table-iii`: D packings assembled at other
//! pressures, damping levels and strain-rate caps, or compressed
//! quasi-statically from D (the paper's Table III), and any other variant
//! of D's dynamics (`--variant`, issue 15's tests of cell mass, cap,
//! velocity resets and melting length), each beside the paper.
//!
//! Every row starts from the same seed's gas as D, through the one cached
//! pipeline: the 1 kPa row is D itself (its cache entries are Table IV's),
//! and the QS rows continue D's steps.

mod variant;

use std::path::Path;
use std::time::Instant;

use anyhow::Context;
use clap::Args;
use isopack_analysis::paper::{Origin, TableIiiRow, TABLE_III};
use isopack_analysis::{
    analyse, delta_over_se, row_name, Analysis, AnalysisParams, RunInfo, RunProvenance,
    StateResult, TableIii, TABLE_III_COLUMNS,
};
use isopack_cli::Progress;
use isopack_core::Packing;
use isopack_prep::{DVariant, Pipeline, Procedure, StepOutcome, StepRecord};
use rayon::prelude::*;

use crate::reproduce::{workers, write_sample_files, Finished};
use crate::run::RunArgs;
use variant::VariantSpec;

/// Options of `reproduce-table-iii`: the run options (with a smaller
/// default `--n`), the rows and the variants.
#[derive(Args, Debug)]
#[command(mut_arg("n", |n| n.default_value("1372").help(
    "Beads per sample (n = 4k³). The default is about a seventh of the paper-size \
     run's work (n = 4000, 5 samples: 43 min of CPU)"
)))]
pub struct TableIiiArgs {
    /// Rows of Table III to build, comma-separated, 1–7 in the paper's
    /// order (1: gas 1 kPa = D, 5: QS to 10 kPa, 7: QS to 100 kPa), `all`
    /// or `none`.
    #[arg(long, value_delimiter = ',', default_value = "all")]
    rows: Vec<String>,
    /// A variant of D's procedure, compared with D: comma-separated
    /// `key=value` among p_kpa, zeta, i_max (a number or `none`),
    /// cell_mass (M/(n·m)), quench (`never` or a stall window in τ), melt
    /// (melting length factor ≥ 1). Repeat for several variants.
    #[arg(long = "variant")]
    variants: Vec<String>,
    /// The run options (last: the SLURM ones close the help).
    #[command(flatten)]
    run: RunArgs,
}

/// What one job builds: a row of Table III or a variant of D.
#[derive(Debug, Clone)]
enum Kind {
    Row(usize),
    Variant(VariantSpec),
}

/// A job's name, file stem and procedure.
#[derive(Debug, Clone)]
struct Job {
    kind: Kind,
    label: String,
    stem: String,
    procedure: Procedure,
}

/// One finished sample of a job.
struct Sample {
    job: usize,
    index: usize,
    packing: Packing,
    records: Vec<StepRecord>,
    analysis: Analysis,
    seconds: f64,
}

impl TableIiiArgs {
    /// Every row of Table III and no variant, with the given run options
    /// (`cargo xtask reproduce --table III`).
    pub fn paper_rows(run: RunArgs) -> Self {
        TableIiiArgs {
            run,
            rows: vec!["all".into()],
            variants: Vec::new(),
        }
    }
}

/// Runs the task: builds, writes and prints the tables (or submits them to
/// SLURM, or builds one sample of them).
pub fn run(args: TableIiiArgs) -> anyhow::Result<()> {
    if args.run.submitted("Table III")? {
        return Ok(());
    }
    let Some(md) = write(&args)? else {
        return Ok(()); // one array task of a SLURM run: the collect job writes the tables
    };
    crate::stdout::line(format_args!("{md}"))?;
    let written = args.run.out.join("table-iii.md");
    crate::stdout::line(format_args!("written: {}", written.display()))?;
    Ok(())
}

/// Builds every job's samples and writes `table-iii.md/json`,
/// `d-variants.json` and the samples' dumps; returns the Markdown. With
/// `--sample K` builds and writes sample K only, and returns no table.
pub fn write(args: &TableIiiArgs) -> anyhow::Result<Option<String>> {
    let run = &args.run;
    run.check()?;
    let (n, samples) = run.size();
    let jobs = jobs(args, n)?;
    let provenance = run.provenance();
    let (pool, pipeline) = workers(run.threads, &run.out, &run.pipeline)?;
    let indices: Vec<usize> = match run.only_sample()? {
        Some(k) => vec![k],
        None => (0..samples).collect(),
    };
    let start = Instant::now();
    let finished =
        pool.install(|| build_all(&pipeline, &jobs, run.seed, &indices, n, run.max_time))?;
    let wall = start.elapsed().as_secs_f64();
    for s in &finished {
        write_sample(&run.out, &jobs[s.job], s, &provenance)?;
    }
    if indices.len() < samples {
        return Ok(None);
    }
    let info = RunInfo {
        n,
        samples,
        wall_seconds: wall,
        kappas: Vec::new(),
    };
    let mut md = String::new();
    if jobs.iter().any(|j| matches!(j.kind, Kind::Row(_))) {
        let table = table_iii(info.clone(), &jobs, &finished);
        md.push_str(&table.markdown(&provenance));
        isopack_io::write_text(
            run.out.join("table-iii.json"),
            &serde_json::to_string_pretty(&table.json(&provenance))?,
        )?;
    }
    if jobs.iter().any(|j| matches!(j.kind, Kind::Variant(_))) {
        let (text, json) = variants_table(&info, &jobs, &finished, &provenance);
        md.push_str(&text);
        isopack_io::write_text(
            run.out.join("d-variants.json"),
            &serde_json::to_string_pretty(&json)?,
        )?;
    }
    md.push_str(&sample_lines(&jobs, &finished));
    isopack_io::write_text(run.out.join("table-iii.md"), &md)?;
    Ok(Some(md))
}

/// The jobs the options ask for: the selected rows of Table III, then the
/// variants.
fn jobs(args: &TableIiiArgs, n: usize) -> anyhow::Result<Vec<Job>> {
    let mut jobs = Vec::new();
    for row in parse_rows(&args.rows)? {
        let paper = &TABLE_III[row];
        jobs.push(Job {
            kind: Kind::Row(row),
            label: row_name(paper),
            stem: format!("iii-{}", row + 1),
            procedure: row_procedure(paper, n, args.run.max_time)?,
        });
    }
    for (k, text) in args.variants.iter().enumerate() {
        let spec: VariantSpec = text
            .parse()
            .map_err(|e| anyhow::anyhow!("--variant {text}: {e}"))?;
        let procedure = Procedure::d_variant(n, args.run.max_time, &spec.variant)
            .map_err(|e| anyhow::anyhow!("--variant {text}: {e}"))?;
        jobs.push(Job {
            label: format!("D with {text}"),
            stem: format!("dvar-{}", k + 1),
            kind: Kind::Variant(spec),
            procedure,
        });
    }
    anyhow::ensure!(
        !jobs.is_empty(),
        "--rows none and no --variant: nothing to build"
    );
    Ok(jobs)
}

/// Row indices (0-based) from `--rows`.
fn parse_rows(names: &[String]) -> anyhow::Result<Vec<usize>> {
    let mut rows = Vec::new();
    for name in names.iter().map(|s| s.trim()) {
        match name {
            "all" => rows.extend(0..TABLE_III.len()),
            "none" => {}
            _ => {
                let k: usize = name
                    .parse()
                    .ok()
                    .filter(|k| (1..=TABLE_III.len()).contains(k))
                    .ok_or_else(|| {
                        anyhow::anyhow!(
                            "--rows: `{name}` is not a row of Table III (1–7, all, none)"
                        )
                    })?;
                rows.push(k - 1);
            }
        }
    }
    rows.sort_unstable();
    rows.dedup();
    Ok(rows)
}

/// The procedure of a Table III row: D's gas compressed at the row's
/// pressure, ζ and cap, or D compressed quasi-statically.
fn row_procedure(row: &TableIiiRow, n: usize, max_time: f64) -> anyhow::Result<Procedure> {
    let pressure_pa = row.p_kpa * 1e3;
    Ok(match row.origin {
        Origin::Gas => Procedure::d_variant(
            n,
            max_time,
            &DVariant {
                pressure_pa,
                zeta: row.zeta,
                max_inertia_number: Some(row.i_max),
                ..DVariant::paper()
            },
        )?,
        Origin::Qs => Procedure::d_quasistatic(n, max_time, pressure_pa)?,
    })
}

/// Builds every job's samples of the sample indices `samples`: first each
/// sample's gas (which every job
/// starts from, so that no two threads build it at once), then the jobs in
/// chains: jobs that continue another job's steps (QS after D) follow it
/// in one chain, the rest run in parallel.
fn build_all(
    pipeline: &Pipeline,
    jobs: &[Job],
    seed: u64,
    samples: &[usize],
    n: usize,
    max_time: f64,
) -> anyhow::Result<Vec<Sample>> {
    let gas = Procedure {
        name: "gas".into(),
        steps: Procedure::for_state(isopack_prep::State::D, n, max_time)?.steps[..1].to_vec(),
    };
    samples.par_iter().try_for_each(|&k| {
        let seed = seed + k as u64;
        pipeline
            .run(&gas, seed, &mut |_| {})
            .map(|_| ())
            .with_context(|| format!("the gas of sample {k} (seed {seed})"))
    })?;
    let chains = chains(jobs);
    let runs: Vec<(usize, &Vec<usize>)> = (samples.iter())
        .flat_map(|&k| chains.iter().map(move |c| (k, c)))
        .collect();
    let labels = runs
        .iter()
        .flat_map(|&(k, chain)| chain.iter().map(move |&j| line_label(&jobs[j], k)));
    let bars = Progress::new(labels);
    let done: anyhow::Result<Vec<Vec<Sample>>> = runs
        .par_iter()
        .map(|&(k, chain)| {
            chain
                .iter()
                .map(|&job| build_one(pipeline, jobs, (job, k, seed + k as u64), &bars))
                .collect::<anyhow::Result<Vec<Sample>>>()
        })
        .collect();
    bars.clear();
    let mut done: Vec<Sample> = done?.into_iter().flatten().collect();
    done.sort_by_key(|s| (s.job, s.index));
    Ok(done)
}

/// The progress line of sample `index` of `job`: "iii-5-2", "dvar-1-0".
fn line_label(job: &Job, index: usize) -> String {
    format!("{}-{index}", job.stem)
}

/// Job chains: a job whose procedure begins with another job's whole
/// procedure runs after it, in the same chain.
fn chains(jobs: &[Job]) -> Vec<Vec<usize>> {
    let mut by_length: Vec<usize> = (0..jobs.len()).collect();
    by_length.sort_by_key(|&j| jobs[j].procedure.steps.len());
    let mut chains: Vec<Vec<usize>> = Vec::new();
    for j in by_length {
        let steps = &jobs[j].procedure.steps;
        let base = chains.iter_mut().find(|c| {
            let last = &jobs[*c.last().expect("chains are not empty")]
                .procedure
                .steps;
            steps.len() > last.len() && steps[..last.len()] == last[..]
        });
        match base {
            Some(chain) => chain.push(j),
            None => chains.push(vec![j]),
        }
    }
    chains
}

/// Prepares and analyses sample `index` of job `job`.
fn build_one(
    pipeline: &Pipeline,
    jobs: &[Job],
    (job, index, seed): (usize, usize, u64),
    bars: &Progress,
) -> anyhow::Result<Sample> {
    let j = &jobs[job];
    let start = Instant::now();
    let bar = bars
        .line(&line_label(j, index))
        .context("every job has a progress line")?;
    let (packing, records) = pipeline
        .run(&j.procedure, seed, &mut |event| bar.event(&event))
        .with_context(|| format!("{}, sample {index} (seed {seed})", j.label))?;
    bar.finish();
    let analysis = analyse(&packing, &AnalysisParams::default())
        .with_context(|| format!("analysis of {}, sample {index}", j.label))?;
    let seconds = start.elapsed().as_secs_f64();
    Ok(Sample {
        job,
        index,
        packing,
        records,
        analysis,
        seconds,
    })
}

/// Table III from the row jobs' samples.
fn table_iii(info: RunInfo, jobs: &[Job], samples: &[Sample]) -> TableIii {
    let mut table = TableIii::new(info);
    for s in samples {
        if let Kind::Row(row) = jobs[s.job].kind {
            table.rows[row].1.push(&s.analysis);
        }
    }
    table
}

/// The paper's row a variant is compared with: the gas row with the same
/// pressure, ζ and cap (other fields, such as the cell mass, are what the
/// variant tests), else D's.
fn paper_row(v: &DVariant) -> &'static TableIiiRow {
    let same = |r: &&TableIiiRow| {
        r.origin == Origin::Gas
            && r.p_kpa * 1e3 == v.pressure_pa
            && r.zeta == v.zeta
            && Some(r.i_max) == v.max_inertia_number
    };
    TABLE_III.iter().find(same).unwrap_or(&TABLE_III[0])
}

/// The variants beside the paper's row of the same P, ζ and I_max (D's
/// when there is none) with Δ/SE, and the largest elastic pressure of
/// their last compression.
fn variants_table(
    info: &RunInfo,
    jobs: &[Job],
    samples: &[Sample],
    provenance: &RunProvenance,
) -> (String, serde_json::Value) {
    let mut text = format!(
        "\n### Variants of D (n = {}, {} sample(s)) beside the paper's row with the same P, ζ and I_max (else D's)\n\n\
         | variant | column | isopack | paper | Δ/SE |\n| --- | --- | --- | --- | --- |\n",
        info.n, info.samples
    );
    let mut rows = Vec::new();
    for (j, job) in jobs.iter().enumerate() {
        let Kind::Variant(spec) = &job.kind else {
            continue;
        };
        let d = paper_row(&spec.variant);
        let mine: Vec<&Sample> = samples.iter().filter(|s| s.job == j).collect();
        let mut result = StateResult::default();
        mine.iter().for_each(|s| result.push(&s.analysis));
        let mut obj = serde_json::json!({
            "variant": spec.text,
            "label": job.label,
            "paper_row": row_name(d),
        });
        for &col in TABLE_III_COLUMNS {
            let Some(ours) = result.stat(col) else {
                continue;
            };
            obj[col.key()] = ours.json();
            let k = col.display_scale();
            let (paper, delta) = match d.values.iter().find(|(c, _)| *c == col) {
                Some((_, r)) => (
                    r.err.map_or(format!("{:.4}", r.value * k), |e| {
                        format!("{:.4} ± {:.4}", r.value * k, e * k)
                    }),
                    delta_over_se(ours, *r).map_or("—".into(), |d| {
                        let mark = if r.err.is_none() { " †" } else { "" };
                        format!("{d:+.1}{mark}")
                    }),
                ),
                None => ("—".into(), "—".into()),
            };
            text.push_str(&format!(
                "| {} | {} | {:.4} ± {:.4} | {paper} | {delta} |\n",
                spec.text,
                col.header(),
                ours.mean * k,
                ours.std * k
            ));
        }
        let peaks: Vec<f64> = mine
            .iter()
            .filter_map(|s| peak_pressure(&s.records))
            .collect();
        obj["peak_pressure"] = serde_json::json!(peaks);
        rows.push(obj);
    }
    let json = serde_json::json!({
        "n": info.n,
        "samples": info.samples,
        "provenance": provenance,
        "variants": rows,
    });
    (text, json)
}

/// The last MD stage's largest elastic pressure, in its P.
fn peak_pressure(records: &[StepRecord]) -> Option<f64> {
    records.iter().rev().find_map(|r| match r.outcome {
        StepOutcome::Md { peak_pressure, .. } => peak_pressure,
        _ => None,
    })
}

/// "equilibrium → equilibrium (1 quench)", each MD stage's end.
fn verdicts(records: &[StepRecord]) -> String {
    let stages: Vec<String> = (records.iter())
        .filter_map(|r| match r.outcome {
            StepOutcome::Md {
                equilibrium: true,
                quenches: 0,
                ..
            } => Some("equilibrium".to_string()),
            StepOutcome::Md {
                equilibrium: true,
                quenches,
                ..
            } => Some(format!("equilibrium ({quenches} quench)")),
            StepOutcome::Md { .. } => Some("TIME LIMIT (not equilibrated)".to_string()),
            _ => None,
        })
        .collect();
    stages.join(" → ")
}

/// One line per sample: how its MD stages ended, the last one's time and
/// steps, its peak elastic pressure, and the wall time of the job.
fn sample_lines(jobs: &[Job], samples: &[Sample]) -> String {
    let mut out = String::from(
        "\n| job | sample | MD stages | τ (last) | steps (last) | peak pressure (last, P) | wall s |\n\
         | --- | --- | --- | --- | --- | --- | --- |\n",
    );
    for s in samples {
        let last = s.records.iter().rev().find_map(|r| match r.outcome {
            StepOutcome::Md {
                duration, steps, ..
            } => Some((duration, steps)),
            _ => None,
        });
        let (tau, steps) = last.map_or(("—".into(), "—".into()), |(d, k)| {
            (format!("{d:.1}"), k.to_string())
        });
        let peak = peak_pressure(&s.records).map_or("—".into(), |p| format!("{p:.4}"));
        out.push_str(&format!(
            "| {} | {} | {} | {tau} | {steps} | {peak} | {:.0} |\n",
            jobs[s.job].label,
            s.index,
            verdicts(&s.records),
            s.seconds
        ));
    }
    out
}

/// A sample's dumps and JSON, named by its job (`iii-5-2.dump`, ...).
fn write_sample(
    out: &Path,
    job: &Job,
    s: &Sample,
    provenance: &RunProvenance,
) -> anyhow::Result<()> {
    let finished = Finished {
        packing: &s.packing,
        analysis: &s.analysis,
        records: &s.records,
    };
    let stem = format!("{}-{}", job.stem, s.index);
    write_sample_files(out, &stem, &finished, Some(&job.label), provenance)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(clap::Parser)]
    struct Cli {
        #[command(flatten)]
        args: TableIiiArgs,
    }

    /// The options as the command line gives them.
    fn parse(words: &[&str]) -> TableIiiArgs {
        let line = ["reproduce-table-iii"].iter().chain(words);
        <Cli as clap::Parser>::try_parse_from(line).unwrap().args
    }

    fn args(rows: &[&str], variants: &[&str]) -> TableIiiArgs {
        let rows = rows.join(",");
        let mut words = vec!["--n", "108", "--samples", "1", "--max-time", "100"];
        words.extend(["--rows", &rows]);
        for v in variants {
            words.extend(["--variant", v]);
        }
        parse(&words)
    }

    #[test]
    fn table_iii_defaults_to_n_1372_and_full_to_4000() {
        let args = parse(&[]);
        assert_eq!(args.run.size(), (1372, 2));
        assert_eq!(args.rows, ["all"]);
        assert_eq!(parse(&["--full"]).run.size(), (4000, 5));
    }

    #[test]
    fn qs_rows_follow_d_in_one_chain_and_gas_rows_run_alone() {
        let jobs = jobs(&args(&["all"], &["cell_mass=10"]), 108).unwrap();
        let mut chains = chains(&jobs);
        chains.sort();
        // Rows 1 (D), 5 (QS 10) and 7 (QS 100) in that order; 2, 3, 4, 6
        // and the variant alone.
        assert!(chains.contains(&vec![0, 4, 6]), "{chains:?}");
        assert_eq!(chains.len(), 6, "{chains:?}");
        let mut all: Vec<usize> = chains.concat();
        all.sort_unstable();
        assert_eq!(all, (0..8).collect::<Vec<_>>());
    }

    #[test]
    fn bad_rows_and_variants_are_named() {
        let e = jobs(&args(&["8"], &[]), 108).unwrap_err().to_string();
        assert!(e.contains("`8`"), "{e}");
        let e = jobs(&args(&["none"], &["zeta=-1"]), 108)
            .unwrap_err()
            .to_string();
        assert!(e.contains("zeta"), "{e}");
        let e = jobs(&args(&["none"], &[]), 108).unwrap_err().to_string();
        assert!(e.contains("nothing to build"), "{e}");
    }
}
