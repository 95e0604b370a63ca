//! The figures at small n: every figure's three files are written and
//! well-formed (SVG with its axis labels, a PNG of the figure's size, one
//! CSV row per point), the power-law fit recovers a synthetic z(h)'s β,
//! and the paper's curves are transcribed right.

use isopack_analysis::{analyse, Analysis, AnalysisParams};
use isopack_core::{Friction, Material, Packing};
use isopack_md::{compressed_random_packing, dense_frictional_workload};
use isopack_prep::State;

use super::{divalent, forces, gaps, needs, write, FigureSample, FIGURES};

/// Cheap stand-ins for the states: frictionless compressed packings for A
/// and A' (and A at n = 32 for Fig. 1's second size), frictional ones for
/// B, C and D; one sample each, analysed without the rigidity check.
fn small_samples() -> Vec<(State, Packing, Analysis)> {
    let frictionless = Material::from_kappa(39000.0, 0.3, Friction::None, 0.98).unwrap();
    let mut out = Vec::new();
    let mut add = |state, packing: Packing| {
        let params = AnalysisParams {
            threshold: None,
            rigidity: None,
        };
        let analysis = analyse(&packing, &params).unwrap();
        out.push((state, packing, analysis));
    };
    add(
        State::A,
        compressed_random_packing(108, 1, frictionless, 20.0).unwrap(),
    );
    add(
        State::A,
        compressed_random_packing(32, 2, frictionless, 20.0).unwrap(),
    );
    add(
        State::Ap,
        compressed_random_packing(108, 3, frictionless, 20.0).unwrap(),
    );
    for (k, state) in [State::B, State::C, State::D].into_iter().enumerate() {
        add(state, dense_frictional_workload(108, 4 + k as u64).unwrap());
    }
    out
}

fn decoded_size(bytes: &[u8]) -> (u32, u32) {
    let reader = png::Decoder::new(std::io::Cursor::new(bytes))
        .read_info()
        .expect("a PNG");
    let info = reader.info();
    (info.width, info.height)
}

#[test]
fn every_figure_writes_an_svg_a_png_and_a_csv() {
    let built = small_samples();
    let samples: Vec<FigureSample<'_>> = built
        .iter()
        .enumerate()
        .map(|(index, (state, packing, analysis))| {
            FigureSample::new(
                *state,
                packing.n(),
                index,
                1 + index as u64,
                packing,
                analysis,
            )
        })
        .collect();
    let out = std::env::temp_dir().join(format!("isopack-figures-test-{}", std::process::id()));
    for number in FIGURES {
        let summary =
            write(number, &samples, &out).unwrap_or_else(|e| panic!("figure {number}: {e:#}"));
        assert!(summary.starts_with(&format!("Fig. {number}")), "{summary}");
        assert!(
            summary.contains("| --- |"),
            "figure {number}'s summary has its table"
        );
        let file = |ext: &str| out.join(format!("figure-{number}.{ext}"));
        let svg = std::fs::read_to_string(file("svg")).unwrap();
        assert!(svg.starts_with("<svg"), "figure {number}");
        roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("figure {number}'s SVG: {e}"));
        let x_label = match number {
            1 => "n^(−1/2)",
            2 | 11 => "f = N/⟨N⟩",
            3 | 5 => "r/a",
            10 => "tan α",
            _ => "h/a",
        };
        assert!(
            svg.contains(x_label),
            "figure {number}'s SVG lacks its x label `{x_label}`"
        );
        assert_eq!(
            decoded_size(&std::fs::read(file("png")).unwrap()),
            isopack_plot::DEFAULT_SIZE
        );
        let csv = std::fs::read_to_string(file("csv")).unwrap();
        assert_eq!(csv.lines().next(), Some("series,x,y,error"));
        assert!(csv.lines().count() > 2, "figure {number} has data");
    }
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn a_figure_without_its_states_is_refused() {
    let error = write(5, &[], std::path::Path::new("unused"))
        .unwrap_err()
        .to_string();
    assert_eq!(
        error,
        "figure 5 needs samples of state B, and none was given"
    );
    assert_eq!(
        needs(13).unwrap_err().to_string(),
        "the paper has no figure 13 (figures 1 to 12)"
    );
    assert_eq!(needs(12).unwrap(), [(State::D, None)]);
    assert_eq!(
        needs(1).unwrap(),
        [(State::A, None), (State::A, Some(1372)), (State::Ap, None)]
    );
}

#[test]
fn the_power_law_fit_recovers_a_synthetic_exponent_inside_its_range() {
    // z(h) = 4.5 + 7 h^0.51 up to 0.05a, then anything: only the range counts.
    let gaps = super::output::log_grid(1e-6, 1.0, 10);
    let z: Vec<f64> = gaps
        .iter()
        .map(|&h| {
            if h <= 0.05 {
                4.5 + 7.0 * h.powf(0.51)
            } else {
                100.0 * h
            }
        })
        .collect();
    let law = gaps::fit_in_range(&gaps, &z, 4.5, (1e-4, 0.05)).expect("points in range");
    assert!((law.exponent - 0.51).abs() < 1e-9, "{law:?}");
    assert!((law.prefactor - 7.0).abs() < 1e-7, "{law:?}");
    assert!(gaps::fit_in_range(&gaps, &z, 4.5, (1e-4, 2e-4)).is_some());
    assert!(
        gaps::fit_in_range(&gaps, &z, 4.5, (1e-4, 1e-4)).is_none(),
        "a single point fits nothing"
    );
}

#[test]
fn the_dts_fit_is_a_normalised_pdf_of_mean_one() {
    // ∫P = 1.009 and ∫fP = 1.028 for the paper's coefficients (midpoint
    // rule here); a digit wrong in the transcription moves them by more.
    let h = 1e-4;
    let f = |k: usize| (k as f64 + 0.5) * h;
    let norm: f64 = (0..200_000).map(|k| forces::dts_fit(f(k)) * h).sum();
    let mean: f64 = (0..200_000).map(|k| f(k) * forces::dts_fit(f(k)) * h).sum();
    assert!((norm - 1.0093).abs() < 1e-3, "{norm}");
    assert!((mean - 1.0285).abs() < 1e-3, "{mean}");
    assert!((forces::dts_fit(0.0) - 0.27).abs() < 1e-12);
}

#[test]
fn ks_distance_of_an_even_spread_is_half_a_step() {
    let mu = 0.3;
    let mut even: Vec<f64> = (0..50).map(|k| (k as f64 + 0.5) / 50.0 * mu).collect();
    assert!((divalent::ks_uniform(&mut even, mu) - 0.01).abs() < 1e-12);
    let mut all_zero = vec![0.0; 10];
    assert!((divalent::ks_uniform(&mut all_zero, mu) - 1.0).abs() < 1e-12);
}
