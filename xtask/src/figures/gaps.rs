//! Figs. 4 and 6–9: the gap-dependent coordination z(h), the number of
//! neighbours per bead closer than a gap h (definition I: all beads;
//! II: all beads, rattlers settled onto the backbone; III: the backbone),
//! and its power laws z(h) = B + A h^β (eq. 32), fitted sample by sample
//! with B = z(0) of the definition (z for I, z^II(0) for II, z* for III;
//! the paper's fitted B are "a little smaller").

use isopack_analysis::Stat;
use isopack_plot::{Axis, Figure, Legend, Mark, Series};
use isopack_prep::State;
use isopack_structure::{fit_power_law, gap_coordination, PowerLaw};

use super::output::{band, delta, log_grid, pm, table};
use super::{Definition, Drawn, FigureSample};

/// Smallest gap fitted in Figs. 7–9: below it the gap is of the order of
/// the contact deflections (κ⁻¹; the paper's Figs. 7–9 start there).
const FIT_FROM: f64 = 1e-4;
/// Smallest gap fitted in Fig. 4 (A): z^III(h) − z* bends away from the
/// power law below about 1e-3 a at κ = 39000 (the paper: the regime
/// "extends to smaller and smaller h values as κ increases").
const FIG4_FIT_FROM: f64 = 1e-3;
/// Start of Fig. 4's second fit, the upper decade of the paper's range,
/// where its line is drawn: the fitted β depends on the range when the
/// local slope of z(h) − B drifts with h.
const FIG4_UPPER_FROM: f64 = 1e-2;

/// B of eq. 32: z(0) of the definition, from the backbone metrics.
fn b_of(definition: Definition, s: &FigureSample<'_>) -> anyhow::Result<f64> {
    let m = &s.analysis.metrics;
    Ok(match definition {
        Definition::AllBeads => m.z,
        Definition::Settled => s.settled()?.1,
        Definition::Backbone => m.z_star.unwrap_or(0.0),
    })
}

/// z(h) of one sample under `definition`, at each gap of `gaps`.
fn z_of(definition: Definition, s: &FigureSample<'_>, gaps: &[f64]) -> anyhow::Result<Vec<f64>> {
    let (packing, selection) = definition.beads(s)?;
    Ok(gap_coordination(packing, gaps, selection)?)
}

/// z(h) − B of one state and definition: each sample's curve and B, and
/// their mean, fitted per range by [`Excess::fit`].
struct Excess {
    gaps: Vec<f64>,
    /// Each sample's z(h) and its B.
    samples: Vec<(Vec<f64>, f64)>,
    excess: Vec<Stat>,
}

/// Eq. 32 fitted sample by sample on one range; `None` when no sample
/// could be fitted.
struct Fit {
    beta: Option<Stat>,
    prefactor: Option<Stat>,
}

/// Eq. 32 fitted with B = `offset` on the gaps in `[fit_from, fit_to]`.
pub(super) fn fit_in_range(
    gaps: &[f64],
    z: &[f64],
    offset: f64,
    (fit_from, fit_to): (f64, f64),
) -> Option<PowerLaw> {
    let (h, zh): (Vec<f64>, Vec<f64>) = gaps
        .iter()
        .zip(z)
        .filter(|(&h, _)| (fit_from..=fit_to).contains(&h))
        .unzip();
    fit_power_law(&h, &zh, offset)
}

fn excess(
    samples: &[&FigureSample<'_>],
    definition: Definition,
    gaps: &[f64],
) -> anyhow::Result<Excess> {
    let samples = samples
        .iter()
        .map(|s| Ok((z_of(definition, s, gaps)?, b_of(definition, s)?)))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let curves: Vec<Vec<f64>> = (samples.iter())
        .map(|(z, offset)| z.iter().map(|zh| zh - offset).collect())
        .collect();
    Ok(Excess {
        gaps: gaps.to_vec(),
        excess: band(&curves),
        samples,
    })
}

impl Excess {
    /// Eq. 32 fitted on `range`, sample by sample.
    fn fit(&self, range: (f64, f64)) -> Fit {
        // A sample whose z(h) never exceeds B in the range (an empty
        // backbone in a small test packing) has no fit; the others count.
        let laws: Vec<PowerLaw> = (self.samples.iter())
            .filter_map(|(z, offset)| fit_in_range(&self.gaps, z, *offset, range))
            .collect();
        Fit {
            beta: Stat::of(&laws.iter().map(|l| l.exponent).collect::<Vec<_>>()),
            prefactor: Stat::of(&laws.iter().map(|l| l.prefactor).collect::<Vec<_>>()),
        }
    }

    /// The mean curve, for drawing (points ≤ 0 are dropped by the log axis).
    fn series(&self, label: &str) -> Series {
        let points = self
            .gaps
            .iter()
            .zip(&self.excess)
            .map(|(&h, e)| (h, e.mean));
        Series::new(label, Mark::Points, points)
    }

    /// A dashed line of slope `beta` through the mean curve at the
    /// geometric middle of `[FIT_FROM, fit_to]`.
    fn slope_line(&self, label: &str, beta: f64, fit_to: f64) -> Series {
        let middle = (FIT_FROM * fit_to).sqrt();
        let k = self
            .gaps
            .iter()
            .enumerate()
            .min_by(|a, b| {
                (a.1 / middle)
                    .ln()
                    .abs()
                    .total_cmp(&(b.1 / middle).ln().abs())
            })
            .map_or(0, |(k, _)| k);
        let (h0, y0) = (self.gaps[k], self.excess[k].mean);
        let at = |h: f64| (h, y0 * (h / h0).powf(beta));
        Series::new(label, Mark::Dashed, [at(FIT_FROM), at(fit_to)])
    }

    fn y_range(&self) -> (f64, f64) {
        let positive = self.excess.iter().map(|e| e.mean).filter(|&v| v > 0.0);
        positive.fold((f64::INFINITY, 0.0f64), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        })
    }
}

/// A log-log figure of z(h) − B over `[1e-6, 1]` (Figs. 4, 7–9).
fn log_log(title: &str, curves: &[&Excess]) -> anyhow::Result<Figure> {
    let (lo, hi) = curves
        .iter()
        .map(|c| c.y_range())
        .fold((f64::INFINITY, 0.0f64), |(a, b), (lo, hi)| {
            (a.min(lo), b.max(hi))
        });
    let lo = if lo.is_finite() { lo.max(1e-4) } else { 1e-3 };
    Ok(Figure::new(
        title,
        Axis::log("h/a", 1e-6, 1.0)?,
        Axis::log("z(h) − B", lo / 2.0, (hi * 2.0).max(lo))?,
    )
    .legend_at(Legend::UpperLeft))
}

/// Fig. 4: A, z^I(h) − z and z^III(h) − z*, with the paper's z* + 11 h^0.6.
pub(super) fn figure_4(samples: &[&FigureSample<'_>]) -> anyhow::Result<Drawn> {
    let fit_to = 0.3;
    let gaps = log_grid(1e-6, 1.0, 10);
    let one = excess(samples, Definition::AllBeads, &gaps)?;
    let two = excess(samples, Definition::Settled, &gaps)?;
    let three = excess(samples, Definition::Backbone, &gaps)?;
    let paper = Series::new(
        "paper: z^III − z* = 11 h^0.6",
        Mark::Dashed,
        [1e-6, 1.0].map(|h: f64| (h, 11.0 * h.powf(0.6))),
    );
    let figure = log_log("Fig. 4: A, z(h) − B", &[&one, &two, &three])?
        .with(one.series("A, z^I − z"))
        .with(two.series("A, z^II − z^II(0)"))
        .with(three.series("A, z^III − z*"))
        .with(paper);
    let mut rows = Vec::new();
    for (from, in_label) in [(FIG4_FIT_FROM, false), (FIG4_UPPER_FROM, true)] {
        for (numeral, e) in [("I", &one), ("II", &two), ("III", &three)] {
            let label = match in_label {
                false => numeral.to_string(),
                true => format!("{numeral}, {from} ≤ h/a ≤ {fit_to}"),
            };
            rows.push(fit_row("A", &label, &e.fit((from, fit_to)), 0.6));
        }
    }
    let summary = format!(
        "Fig. 4: z(h) of A, fitted on {FIG4_FIT_FROM} ≤ h/a ≤ {fit_to} sample by \
         sample (B = z for I, z^II(0) for II, z* for III), and on the upper decade alone. \
         The paper: all definitions grow as z(0) + C h^0.6 up to h ≈ 0.3a, z^III with \
         C = 11.\n\n{}",
        fit_table(&rows)
    );
    Ok(Drawn { figure, summary })
}

/// The paper's β_I, β_II and upper end of the power-law range for the
/// states of Figs. 7 (D), 8 (B), 9 (C).
fn paper_fit(state: State) -> (f64, f64, f64) {
    match state {
        State::D => (0.35, 0.51, 0.05),
        State::B => (0.45, 0.56, 0.2),
        _ => (0.37, 0.6, 0.04),
    }
}

/// Figs. 7 (D), 8 (B), 9 (C): z^I(h) − z and z^II(h) − z^II(0) with their
/// fits and the paper's slopes β_I, β_II.
pub(super) fn figure_7_to_9(
    number: u32,
    state: State,
    samples: &[&FigureSample<'_>],
) -> anyhow::Result<Drawn> {
    let (beta_i, beta_ii, fit_to) = paper_fit(state);
    let range = (FIT_FROM, fit_to);
    let gaps = log_grid(1e-6, 1.0, 10);
    let one = excess(samples, Definition::AllBeads, &gaps)?;
    let two = excess(samples, Definition::Settled, &gaps)?;
    let figure = log_log(&format!("Fig. {number}: {state}, z(h) − B"), &[&one, &two])?
        .with(one.series(&format!("{state}, z^I − z")))
        .with(two.series(&format!("{state}, z^II − z^II(0)")))
        .with(one.slope_line(&format!("paper slope β_I = {beta_i}"), beta_i, fit_to))
        .with(two.slope_line(&format!("paper slope β_II = {beta_ii}"), beta_ii, fit_to));
    let rows = vec![
        fit_row(&state.to_string(), "I", &one.fit(range), beta_i),
        fit_row(&state.to_string(), "II", &two.fit(range), beta_ii),
    ];
    let summary = format!(
        "Fig. {number}: z(h) of {state}, fitted on {FIT_FROM} ≤ h/a ≤ {fit_to} \
         (the paper's power-law range) sample by sample, B = z for I and \
         z^II(0) for II.\n\n{}",
        fit_table(&rows)
    );
    Ok(Drawn { figure, summary })
}

fn fit_row(state: &str, definition: &str, fit: &Fit, paper_beta: f64) -> Vec<String> {
    let (Some(beta), Some(prefactor)) = (fit.beta, fit.prefactor) else {
        let none = "— (no sample fitted)".to_string();
        return vec![
            state.to_string(),
            definition.to_string(),
            none,
            format!("{paper_beta}"),
            "—".into(),
            "—".into(),
            "—".into(),
        ];
    };
    vec![
        state.to_string(),
        definition.to_string(),
        pm(beta, 3),
        format!("{paper_beta}"),
        format!("{:+.3}", beta.mean - paper_beta),
        delta(beta, paper_beta, None),
        pm(prefactor, 2),
    ]
}

fn fit_table(rows: &[Vec<String>]) -> String {
    table(
        &[
            "state",
            "definition",
            "β (mean ± std)",
            "paper β",
            "Δβ",
            "Δ/SE",
            "A",
        ],
        rows,
    )
}

/// Fig. 6: z^II(h) on linear axes for A–D.
pub(super) fn figure_6<'s, 'a>(
    wanted: &[(State, Option<usize>)],
    of: &dyn Fn(State) -> Vec<&'s FigureSample<'a>>,
) -> anyhow::Result<Drawn> {
    let gaps: Vec<f64> = (0..=100).map(|k| k as f64 * 0.002).collect();
    let mut figure = Figure::new(
        "Fig. 6: z^II(h), neighbours closer than h",
        Axis::linear("h/a", 0.0, 0.2)?,
        Axis::linear("z^II(h)", 0.0, 12.0)?,
    )
    .legend_at(Legend::LowerRight);
    let mut rows = Vec::new();
    for &(state, _) in wanted {
        let samples = of(state);
        let curves = samples
            .iter()
            .map(|s| z_of(Definition::Settled, s, &gaps))
            .collect::<anyhow::Result<Vec<_>>>()?;
        let mean = band(&curves);
        let at = |h: f64| mean[(h / 0.002).round() as usize];
        // z^II(0) from the contacts: the settled rattlers' gaps are ±1e-16.
        let contacts = samples
            .iter()
            .map(|s| b_of(Definition::Settled, s))
            .collect::<anyhow::Result<Vec<_>>>()?;
        rows.push(vec![
            state.to_string(),
            Stat::of(&contacts).map_or("—".into(), |z| pm(z, 3)),
            pm(at(0.02), 3),
            pm(at(0.04), 3),
            pm(at(0.2), 3),
        ]);
        let points = gaps.iter().zip(&mean).map(|(&h, z)| (h, z.mean));
        figure = figure.with(Series::new(&format!("{state}, z^II"), Mark::Line, points));
    }
    let summary = format!(
        "Fig. 6: z^II(h) (all beads, rattlers settled onto the backbone), \
         mean ± std over samples. The paper: z(h) follows coordination at small h and density from \
         h ≈ 0.04a; z^II of B and C cross near h ≈ 0.02a.\n\n{}",
        table(
            &[
                "state",
                "z^II(0)",
                "z^II(0.02a)",
                "z^II(0.04a)",
                "z^II(0.2a)"
            ],
            &rows
        )
    );
    Ok(Drawn { figure, summary })
}
