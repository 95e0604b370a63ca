//! Figs. 3 and 5: the pair correlation g(r) near and past contact under
//! definitions I (the beads as simulated) and II (rattlers settled onto
//! the backbone), averaged over samples: A in Fig. 3, B, C, D in Fig. 5.
//! The paper finds the two "coincide on this scale" but for the peak as
//! r → a⁺; the summary measures how far apart they are.

use isopack_analysis::Stat;
use isopack_plot::{Axis, Figure, Legend, Mark, Series};
use isopack_prep::State;
use isopack_structure::{pair_correlation, RadialBins};

use super::output::{band, pm, stat, table};
use super::{Definition, Drawn, FigureSample};

/// g(r) on 1 ≤ r/a < 2.2 (the paper draws 1–2; the extra 0.2a shows the
/// drop at 2a), bins of 0.005a; cut at half the smallest cell length in
/// small cells.
const R_MIN: f64 = 1.0;
const R_MAX: f64 = 2.2;
const BIN_WIDTH: f64 = 0.005;
/// Drawn range of g: the contact peak of the first bins goes far above.
const G_MAX: f64 = 4.0;
/// Where the contact peak ends, for comparing g^I and g^II past it: the
/// settled rattlers add their contacts to the peak (its weight differs by
/// design), not to the rest of the curve.
const PEAK_END: f64 = 1.02;

/// One state's curves and features.
struct Curve {
    r: Vec<f64>,
    g: Vec<Stat>,
}

/// Fig. 3 (A) or Fig. 5 (B, C, D): g^I and g^II of each state.
pub(super) fn figure<'s, 'a>(
    number: u32,
    wanted: &[(State, Option<usize>)],
    of: &dyn Fn(State) -> Vec<&'s FigureSample<'a>>,
) -> anyhow::Result<Drawn> {
    let mut figure = Figure::new(
        &format!("Fig. {number}: pair correlation g(r)"),
        Axis::linear("r/a", R_MIN, R_MAX)?,
        Axis::linear("g(r)", 0.0, G_MAX)?,
    )
    .legend_at(Legend::UpperRight);
    let mut rows = Vec::new();
    for &(state, _) in wanted {
        let samples = of(state);
        let phi = stat(
            &samples
                .iter()
                .map(|s| s.packing.solid_fraction())
                .collect::<Vec<_>>(),
        );
        let [one, two] = [Definition::AllBeads, Definition::Settled]
            .map(|definition| curve(&samples, definition).map(|c| (definition, c)));
        let (one, two) = (one?, two?);
        for (definition, curve) in [&one, &two] {
            let points = curve.r.iter().zip(&curve.g).map(|(&r, g)| (r, g.mean));
            let label = format!("{state}, g^{}", definition.numeral());
            figure = figure.with(Series::new(&label, Mark::Line, points));
            let mut row = features(&format!("{state} ({})", definition.numeral()), phi, curve);
            row.extend(apart(&one.1, curve));
            rows.push(row);
        }
    }
    let header = [
        "state (definition)",
        "Φ",
        "trough: min g on 1.1–1.5 at r/a",
        "g(√3 a⁻) / g(√3 a⁺)",
        "g(2a⁻) / g(2a⁺)",
        "peak weight, r < 1.02a",
        "largest Δg from g^I past the peak",
    ];
    let summary = format!(
        "Fig. {number}: g^I(r) and g^II(r), bins of 0.005a, mean over samples. \
         The paper: the two coincide on this scale but for the peak as r → a⁺; \
         a split second peak with sharp drops at √3·a and 2a; the trough \
         between 1.1a and 1.5a deepens with Φ. Drops: largest g in the 0.03a \
         below the distance over the mean g in the 0.03a above it. Peak \
         weight: ∫ g dr over the contact peak.\n\n{}",
        table(&header, &rows)
    );
    Ok(Drawn { figure, summary })
}

/// Mean g(r) over `samples` under `definition`.
fn curve(samples: &[&FigureSample<'_>], definition: Definition) -> anyhow::Result<Curve> {
    let half_cell = samples
        .iter()
        .map(|s| 0.5 * s.packing.cell.lengths().min_element())
        .fold(R_MAX, f64::min);
    let bins = ((half_cell - R_MIN) / BIN_WIDTH).floor() as usize;
    let bins = RadialBins::new(R_MIN, R_MIN + bins as f64 * BIN_WIDTH, bins)?;
    let mut r = Vec::new();
    let mut curves = Vec::new();
    for s in samples {
        let (packing, selection) = definition.beads(s)?;
        let g = pair_correlation(packing, bins, selection)?;
        r = g.r;
        curves.push(g.g);
    }
    Ok(Curve {
        r,
        g: band(&curves),
    })
}

/// The summary row of one curve.
fn features(label: &str, phi: Stat, curve: &Curve) -> Vec<String> {
    let in_range =
        |lo: f64, hi: f64| (0..curve.r.len()).filter(move |&k| curve.r[k] >= lo && curve.r[k] < hi);
    let trough = in_range(1.1, 1.5)
        .min_by(|&a, &b| curve.g[a].mean.total_cmp(&curve.g[b].mean))
        .expect("bins in the trough range");
    let drop = |at: f64| {
        let below = in_range(at - 0.03, at)
            .map(|k| curve.g[k].mean)
            .fold(0.0, f64::max);
        let above: Vec<f64> = in_range(at, at + 0.03).map(|k| curve.g[k].mean).collect();
        let above = above.iter().sum::<f64>() / above.len().max(1) as f64;
        format!("{below:.2} / {above:.2}")
    };
    vec![
        label.to_string(),
        pm(phi, 4),
        format!("{:.3} at {:.3}", curve.g[trough].mean, curve.r[trough]),
        drop(3f64.sqrt()),
        drop(2.0),
    ]
}

/// The contact peak's weight ∫ g dr on r < [`PEAK_END`] and the largest
/// |g − g^I| past it (how far `curve` is from definition I's).
fn apart(reference: &Curve, curve: &Curve) -> [String; 2] {
    let weight: f64 = (0..curve.r.len())
        .filter(|&k| curve.r[k] < PEAK_END)
        .map(|k| curve.g[k].mean * BIN_WIDTH)
        .sum();
    let largest = (0..curve.r.len())
        .filter(|&k| curve.r[k] >= PEAK_END)
        .map(|k| (curve.g[k].mean - reference.g[k].mean).abs())
        .fold(0.0, f64::max);
    [format!("{weight:.4}"), format!("{largest:.3}")]
}
