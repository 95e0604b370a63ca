//! The paper's figures (issue 16): each one drawn from the analysed samples
//! of the states it needs, written as `DIR/figure-<n>.svg`, `.png` and
//! `.csv` with isopack-plot, with a Markdown summary of the numbers it shows
//! beside the paper's.
//!
//! Figures: 1 (Φ of A and A' against n^(−1/2)), 2 and 11 (P(f)), 3 and 5
//! (g(r)), 4 and 6–9 (z(h) and its power laws), 10 (tan α of divalent
//! beads). Fig. 12 (App. E, stability tests of divalent beads) runs MD
//! tests of its own: `crate::appendix_e` draws it.
//! z^II (definition II: rattlers fixed onto the backbone by
//! `isopack_structure::settle_rattlers`, with the sample's seed as in
//! Tables II and V) is drawn where the paper draws it (Figs. 4, 6–9).

mod density;
mod dev;
mod divalent;
mod forces;
mod gaps;
pub(crate) mod output;
mod pair;
#[cfg(test)]
mod tests;

use std::path::Path;
use std::sync::OnceLock;

use anyhow::bail;
use isopack_analysis::Analysis;
use isopack_core::Packing;
use isopack_prep::State;
use isopack_structure::{settle_rattlers, SettleParams};

pub(crate) use dev::read_dump;
pub use dev::{run_from_dumps, FiguresFromDumpsArgs};

/// One analysed sample, as the reproduction pipeline hands it over.
pub struct FigureSample<'a> {
    /// Its state.
    pub state: State,
    /// Beads in the sample.
    pub n: usize,
    /// Sample index k (seed = first seed + k).
    pub index: usize,
    /// The finished packing.
    pub packing: &'a Packing,
    /// Its analysis (backbone, definition-I metrics).
    pub analysis: &'a Analysis,
    /// Seed of definition II's random forces (the sample's seed, as in
    /// Tables II and V).
    seed: u64,
    /// Definition II, made on first use: the packing with its rattlers
    /// settled, and z^II(0).
    settled: OnceLock<(Packing, f64)>,
}

impl<'a> FigureSample<'a> {
    /// Sample `index` of `state` at `n` beads, made with `seed`.
    pub fn new(
        state: State,
        n: usize,
        index: usize,
        seed: u64,
        packing: &'a Packing,
        analysis: &'a Analysis,
    ) -> Self {
        FigureSample {
            state,
            n,
            index,
            packing,
            analysis,
            seed,
            settled: OnceLock::new(),
        }
    }

    /// Definition II: the packing with its rattlers settled onto the
    /// backbone, and its coordination z^II(0) (new contacts counted).
    fn settled(&self) -> anyhow::Result<&(Packing, f64)> {
        if let Some(done) = self.settled.get() {
            return Ok(done);
        }
        let settled = settle_rattlers(
            self.packing,
            &self.analysis.backbone,
            SettleParams::new(self.seed),
        )?;
        let z = settled.z();
        let packing = settled.packing(self.packing, &self.analysis.backbone);
        Ok(self.settled.get_or_init(|| (packing, z)))
    }
}

/// The paper's three readings of a packing's geometry (Sec. III A): I, the
/// beads as simulated; II, the rattlers settled onto the backbone; III, the
/// backbone alone.
#[derive(Clone, Copy, PartialEq)]
enum Definition {
    /// Definition I, all beads where the compression left them.
    AllBeads,
    /// Definition II, all beads with the rattlers settled onto the
    /// backbone.
    Settled,
    /// Definition III, the backbone beads only.
    Backbone,
}

impl Definition {
    /// The packing a measurement reads under this definition, and the
    /// beads it is restricted to (`None`: all).
    fn beads<'s>(
        self,
        s: &'s FigureSample<'_>,
    ) -> anyhow::Result<(&'s Packing, Option<&'s [bool]>)> {
        Ok(match self {
            Definition::AllBeads => (s.packing, None),
            Definition::Settled => (&s.settled()?.0, None),
            Definition::Backbone => (s.packing, Some(s.analysis.backbone.in_backbone.as_slice())),
        })
    }

    /// The paper's superscript.
    fn numeral(self) -> &'static str {
        match self {
            Definition::AllBeads => "I",
            Definition::Settled => "II",
            Definition::Backbone => "III",
        }
    }
}

/// The figures this module draws from the packings (Fig. 12 runs MD tests
/// of its own, `crate::appendix_e`), and those `reproduce --all` draws.
pub const FIGURES: [u32; 11] = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11];

/// Bead count of the second size of Fig. 1 (the paper's other MD point).
pub const FIG1_SMALL_N: usize = 1372;

/// States and bead counts figure `number` needs; `None` = the run's n.
pub fn needs(number: u32) -> anyhow::Result<Vec<(State, Option<usize>)>> {
    use State::{Ap, A, B, C, D};
    let run = |states: &[State]| states.iter().map(|&s| (s, None)).collect();
    Ok(match number {
        1 => vec![(A, None), (A, Some(FIG1_SMALL_N)), (Ap, None)],
        2 => run(&[A, Ap]),
        3 | 4 => run(&[A]),
        5 => run(&[B, C, D]),
        6 | 11 => run(&[A, B, C, D]),
        7 => run(&[D]),
        8 => run(&[B]),
        9 => run(&[C]),
        10 => run(&[C, D]),
        // App. E's tests start from D (and D compressed to 10 kPa, which
        // `crate::appendix_e` builds itself).
        12 => run(&[D]),
        other => bail!("the paper has no figure {other} (figures 1 to 12)"),
    })
}

/// Writes `DIR/figure-<n>.svg/.png/.csv`; returns a Markdown summary (the
/// numbers the figure shows beside the paper's, e.g. fitted β).
pub fn write(number: u32, samples: &[FigureSample<'_>], out: &Path) -> anyhow::Result<String> {
    let wanted = needs(number)?;
    for (state, _) in &wanted {
        if !samples.iter().any(|s| s.state == *state) {
            bail!("figure {number} needs samples of state {state}, and none was given");
        }
    }
    let mut seen = std::collections::BTreeSet::new();
    if let Some(s) = samples
        .iter()
        .find(|s| !seen.insert((s.state, s.n, s.index)))
    {
        bail!(
            "figure {number}: sample {} of state {} at n = {} is given twice",
            s.index,
            s.state,
            s.n
        );
    }
    // Only Fig. 1 takes other bead counts than the run's.
    let run_n = run_n(samples);
    let of = |state: State| -> Vec<&FigureSample<'_>> {
        samples
            .iter()
            .filter(|s| s.state == state && s.n == run_n)
            .collect()
    };
    let every_n = |state: State| -> Vec<&FigureSample<'_>> {
        samples.iter().filter(|s| s.state == state).collect()
    };
    let drawn = match number {
        1 => density::figure_1(&every_n(State::A), &every_n(State::Ap))?,
        2 | 11 => forces::figure(number, &wanted, &of)?,
        3 | 5 => pair::figure(number, &wanted, &of)?,
        4 => gaps::figure_4(&of(State::A))?,
        6 => gaps::figure_6(&wanted, &of)?,
        7..=9 => gaps::figure_7_to_9(number, wanted[0].0, &of(wanted[0].0))?,
        10 => divalent::figure_10(&wanted, &of)?,
        12 => bail!("figure 12 runs App. E's MD tests: `crate::appendix_e::write` draws it"),
        _ => unreachable!("needs() refused figure {number}"),
    };
    output::write_files(number, &drawn.figure, out)?;
    Ok(drawn.summary)
}

/// The run's bead count: the most frequent n among the samples (every
/// state has it; Fig. 1's extra size only A), the larger on a tie.
fn run_n(samples: &[FigureSample<'_>]) -> usize {
    let mut counts = std::collections::BTreeMap::new();
    for s in samples {
        *counts.entry(s.n).or_insert(0usize) += 1;
    }
    counts
        .into_iter()
        .max_by_key(|&(n, count)| (count, n))
        .map_or(0, |(n, _)| n)
}

/// A drawn figure and its Markdown summary.
struct Drawn {
    figure: isopack_plot::Figure,
    summary: String,
}
