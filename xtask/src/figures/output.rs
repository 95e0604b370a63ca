//! What every figure shares: writing its three files, statistics over the
//! samples, and the text of its summary.

use std::path::Path;

use anyhow::Context;
use isopack_analysis::{delta_over_se, Stat};
use isopack_plot::Figure;

/// Writes `figure-<number>.svg`, `.png` and `.csv` into `out` (created if
/// missing), each atomically.
pub(crate) fn write_files(number: u32, figure: &Figure, out: &Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let path = |ext: &str| out.join(format!("figure-{number}.{ext}"));
    isopack_io::write_text(path("svg"), &figure.svg()?)?;
    isopack_io::write_bytes(path("png"), &figure.png()?)?;
    isopack_io::write_text(path("csv"), &figure.csv())?;
    Ok(())
}

/// Point-wise mean and standard error σ/√k of equally long curves, one per
/// sample.
pub(super) fn band(curves: &[Vec<f64>]) -> Vec<Stat> {
    let len = curves.first().map_or(0, Vec::len);
    (0..len)
        .map(|k| {
            let column: Vec<f64> = curves.iter().map(|c| c[k]).collect();
            Stat::of(&column).expect("at least one curve")
        })
        .collect()
}

/// Mean and standard deviation over samples (`values` non-empty).
pub(super) fn stat(values: &[f64]) -> Stat {
    Stat::of(values).expect("at least one sample")
}

/// `mean ± std` with `digits` decimals.
pub(super) fn pm(stat: Stat, digits: usize) -> String {
    format!("{:.digits$} ± {:.digits$}", stat.mean, stat.std)
}

/// Δ/SE of `ours` against the paper's `value` (± `err`, one sample-to-sample
/// deviation over 5 samples), as text; "—" when undefined.
pub(super) fn delta(ours: Stat, value: f64, err: Option<f64>) -> String {
    let reference = isopack_analysis::paper::Reference { value, err };
    delta_over_se(ours, reference).map_or("—".to_string(), |d| format!("{d:+.1}"))
}

/// A Markdown table from a header and rows.
pub(crate) fn table(header: &[&str], rows: &[Vec<String>]) -> String {
    let line = |cells: &[String]| format!("| {} |\n", cells.join(" | "));
    let head: Vec<String> = header.iter().map(|h| h.to_string()).collect();
    let rule: Vec<String> = header.iter().map(|_| "---".to_string()).collect();
    let mut out = line(&head) + &line(&rule);
    for row in rows {
        out += &line(row);
    }
    out
}

/// `points` log-spaced from `min` to `max` (both > 0), `per_decade` a decade.
pub(super) fn log_grid(min: f64, max: f64, per_decade: usize) -> Vec<f64> {
    let decades = (max / min).log10();
    let steps = (decades * per_decade as f64).ceil() as usize;
    (0..=steps)
        .map(|k| min * 10f64.powf(decades * k as f64 / steps as f64))
        .collect()
}
