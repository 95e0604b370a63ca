//! What the App. E tests report: counts of each verdict per pressure and
//! contact set beside the paper's (`DIR/appendix-e.json`, `.md`), one line
//! per finished test, and Fig. 12, the paths of the mobile beads in the
//! plane orthogonal to e (`DIR/figure-12.*`).

use std::path::Path;

use anyhow::Context as _;
use isopack_plot::{Axis, Figure, Legend, Mark, Series};
use isopack_prep::{ContactSet, Verdict};
use serde_json::json;

use super::{Done, POINTS_PER_TURN};

/// The run the report belongs to.
pub(super) struct Context<'a> {
    pub out: &'a Path,
    /// Label of each level ("1 kPa", "10 kPa").
    pub levels: Vec<&'static str>,
    pub n: usize,
    pub samples: usize,
    /// Tests planned (both contact sets counted).
    pub planned: usize,
    /// Mechanisms per pressure.
    pub tests: usize,
    /// Longest duration of a test, in turns.
    pub turns: f64,
}

const VERDICTS: [Verdict; 5] = [
    Verdict::Stable,
    Verdict::ThirdContact,
    Verdict::Rearranged,
    Verdict::FellApart,
    Verdict::Detached,
];

fn verdict_name(v: Verdict) -> &'static str {
    match v {
        Verdict::Stable => "stable",
        Verdict::ThirdContact => "third contact",
        Verdict::Rearranged => "rearranged",
        Verdict::FellApart => "fell apart",
        Verdict::Detached => "detached",
    }
}

fn contacts_name(c: ContactSet) -> &'static str {
    match c {
        ContactSet::All => "all contacts",
        ContactSet::PreExisting => "pre-existing only",
    }
}

/// What the paper reports for a pressure (level 0: 1 kPa, 1: 10 kPa) and
/// contact set.
fn paper(level: usize, contacts: ContactSet) -> &'static str {
    match (level, contacts) {
        (0, ContactSet::PreExisting) => "8 of 10 unstable",
        (_, ContactSet::PreExisting) => "2 of 10 unstable",
        (0, ContactSet::All) => "often a small rearrangement (ΔΦ ~ 1e-5, up to 25 % sliding), else a stop on a third contact",
        (_, ContactSet::All) => "third contact much more frequent; rearrangement never (0 of 10)",
    }
}

/// The energy-releasing outcomes: the network did not hold.
fn unstable(v: Verdict) -> bool {
    matches!(v, Verdict::Rearranged | Verdict::FellApart)
}

/// One progress line for a finished test.
pub(super) fn line(context: &Context<'_>, d: &Done) -> String {
    let run = &d.run;
    let source = if d.seconds > 0.0 {
        format!("{:.0} s", d.seconds)
    } else {
        "cached".into()
    };
    format!(
        "App. E {} D-{} bead {} ({}): {} after {:.1} τ of {:.1} ({source})",
        context.levels[d.level],
        d.sample_index,
        run.test.mechanism.bead,
        contacts_name(run.test.contacts),
        verdict_name(run.verdict),
        run.duration,
        run.rolling.period() * run.test.turns,
    )
}

/// The finished tests of a level and contact set, in rank order.
fn of(done: &[Done], level: usize, contacts: ContactSet) -> Vec<&Done> {
    let mut chosen: Vec<&Done> = (done.iter())
        .filter(|d| d.level == level && d.run.test.contacts == contacts)
        .collect();
    chosen.sort_by_key(|d| d.rank);
    chosen
}

/// Writes the counts and Fig. 12 from the tests done so far; returns the
/// Markdown.
pub(super) fn write(context: &Context<'_>, done: &[Done]) -> anyhow::Result<String> {
    let sets = [ContactSet::PreExisting, ContactSet::All];
    let mut rows = Vec::new();
    let mut json_rows = Vec::new();
    for level in 0..context.levels.len() {
        for contacts in sets {
            let tests = of(done, level, contacts);
            let count = |v: Verdict| tests.iter().filter(|d| d.run.verdict == v).count();
            let unstable_count = tests.iter().filter(|d| unstable(d.run.verdict)).count();
            let mut row = vec![
                context.levels[level].to_string(),
                contacts_name(contacts).to_string(),
                tests.len().to_string(),
            ];
            row.extend(VERDICTS.iter().map(|&v| count(v).to_string()));
            row.push(format!("{unstable_count} of {}", tests.len()));
            row.push(paper(level, contacts).to_string());
            rows.push(row);
            let counts: serde_json::Map<String, serde_json::Value> = VERDICTS
                .iter()
                .map(|&v| (verdict_name(v).replace(' ', "_"), count(v).into()))
                .collect();
            json_rows.push(json!({
                "pressure": context.levels[level],
                "contacts": contacts_name(contacts),
                "tests": tests.len(),
                "counts": counts,
                "unstable": unstable_count,
                "paper": paper(level, contacts),
            }));
        }
    }
    let mut header = vec!["P", "contacts", "tests"];
    header.extend(VERDICTS.iter().map(|&v| verdict_name(v)));
    header.extend(["unstable", "paper"]);
    let mut md = format!(
        "## Appendix E: stability of divalent mechanisms (D, n = {}, {} samples)\n\n{} of {} tests done ({} mechanisms per pressure, each with both contact sets; {} turn(s) of 2π/ω0 at most, {} points per turn).\n\n",
        context.n,
        context.samples,
        done.len(),
        context.planned,
        context.tests,
        context.turns,
        POINTS_PER_TURN,
    );
    md += &crate::figures::output::table(&header, &rows);
    md += "\n";
    md += &test_table(context, done);
    let tests: Vec<serde_json::Value> = (done.iter()).map(|d| test_json(context, d)).collect();
    let json = json!({
        "n": context.n,
        "samples": context.samples,
        "tests_per_pressure": context.tests,
        "turns": context.turns,
        "points_per_turn": POINTS_PER_TURN,
        "planned_tests": context.planned,
        "done_tests": done.len(),
        "rows": json_rows,
        "tests": tests,
    });
    let out = context.out;
    isopack_io::write_text(
        out.join("appendix-e.json"),
        &serde_json::to_string_pretty(&json)?,
    )?;
    isopack_io::write_text(out.join("appendix-e.md"), &md)?;
    crate::figures::output::write_files(12, &figure_12(context, done)?, out)
        .context("figure 12")?;
    Ok(md)
}

/// One row per test, in the order of the counts.
fn test_table(context: &Context<'_>, done: &[Done]) -> String {
    let header = [
        "P",
        "sample",
        "bead",
        "contacts",
        "‖F‖/⟨N⟩",
        "D/a",
        "ω0 τ",
        "verdict",
        "peak Ek/E0",
        "max sliding",
        "min kept",
        "ΔΦ",
        "τ run",
        "wall s",
    ];
    let mut rows = Vec::new();
    for level in 0..context.levels.len() {
        for contacts in [ContactSet::PreExisting, ContactSet::All] {
            for d in of(done, level, contacts) {
                let r = &d.run;
                rows.push(vec![
                    context.levels[level].to_string(),
                    format!("D-{}", d.sample_index),
                    r.test.mechanism.bead.to_string(),
                    contacts_name(contacts).to_string(),
                    format!("{:.2}", r.force / r.mean_normal_force),
                    format!("{:.3}", r.rolling.distance),
                    format!("{:.4}", r.rolling.omega0),
                    verdict_name(r.verdict).to_string(),
                    format!("{:.3}", r.peak_kinetic_ratio),
                    format!("{:.3}", r.max_sliding),
                    format!("{:.3}", r.min_contacts_kept),
                    format!("{:.1e}", r.delta_phi),
                    format!("{:.1}", r.duration),
                    format!("{:.0}", d.seconds),
                ]);
            }
        }
    }
    crate::figures::output::table(&header, &rows)
}

fn test_json(context: &Context<'_>, d: &Done) -> serde_json::Value {
    let r = &d.run;
    json!({
        "pressure": context.levels[d.level],
        "sample": d.sample_index,
        "bead": r.test.mechanism.bead,
        "partners": r.test.mechanism.partners,
        "contacts": contacts_name(r.test.contacts),
        "force": r.force,
        "force_over_mean_normal_force": r.force / r.mean_normal_force,
        "distance": r.rolling.distance,
        "omega0": r.rolling.omega0,
        "period": r.rolling.period(),
        "verdict": verdict_name(r.verdict),
        "peak_kinetic_ratio": r.peak_kinetic_ratio,
        "max_sliding": r.max_sliding,
        "min_contacts_kept": r.min_contacts_kept,
        "delta_phi": r.delta_phi,
        "duration": r.duration,
        "steps": r.steps,
        "engine_stop": r.engine_stop,
        "wall_seconds": d.seconds,
    })
}

/// Fig. 12: each pre-existing-contacts test's path of i's centre in the
/// plane orthogonal to e, in units of its D (the free motion is the unit
/// circle), solid at 1 kPa, dashed at 10 kPa; one unit is as long on
/// both axes, so circles look round, and the legend has the free room on
/// the left, clear of the paths.
fn figure_12(context: &Context<'_>, done: &[Done]) -> anyhow::Result<Figure> {
    let circle = (0..=120).map(|k| {
        let phi = std::f64::consts::TAU * k as f64 / 120.0;
        (phi.cos(), phi.sin())
    });
    let mut figure = Figure::new(
        "Fig. 12: divalent beads' paths ⊥ e, pre-existing contacts only",
        Axis::linear("x / D", -3.4, 1.6)?,
        Axis::linear("y / D", -1.6, 1.6)?,
    )
    .sized(1560, 1000)?
    .legend_at(Legend::UpperLeft)
    .with(Series::new(
        "E1–E2: circle of radius D",
        Mark::Points,
        circle,
    ));
    for level in 0..context.levels.len() {
        for d in of(done, level, ContactSet::PreExisting) {
            let r = &d.run;
            let scale = r.rolling.distance;
            let label = format!(
                "{} D-{} bead {}: {}",
                context.levels[level],
                d.sample_index,
                r.test.mechanism.bead,
                verdict_name(r.verdict)
            );
            let mark = if level == 0 { Mark::Line } else { Mark::Dashed };
            let path = (r.trajectory.iter()).map(|p| (p.plane[0] / scale, p.plane[1] / scale));
            figure = figure.with(Series::new(&label, mark, path));
        }
    }
    Ok(figure)
}
