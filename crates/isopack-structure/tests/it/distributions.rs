//! P(f) and power-law fits against known distributions and exact laws.

use isopack_core::{DVec3, Friction};
use isopack_structure::{fit_power_law, force_distribution, Backbone, Threshold};

use crate::common::network;

/// Forces at the quantiles of a unit exponential (mean 1) on a ring of
/// frictional beads: P(f) = e^{−f} bin by bin.
#[test]
fn exponential_forces_give_exponential_pdf() {
    let k = 20_000;
    let contacts: Vec<(u32, u32, f64, DVec3)> = (0..k)
        .map(|q| {
            let f = -(1.0 - (q as f64 + 0.5) / k as f64).ln();
            let (i, j) = (q as u32, ((q + 1) % k) as u32);
            (i.min(j), i.max(j), f, DVec3::ZERO)
        })
        .collect();
    let p = network(k, &contacts, Friction::Coulomb(0.3));
    let b = Backbone::identify(&p, Threshold::new(2, 0.0).expect("valid")).expect("valid");
    assert_eq!(b.contacts.len(), k);
    let d = force_distribution(&p, &b, 4.0, 20).expect("valid");
    let width = 0.2;
    for (&f, &pdf) in d.f.iter().zip(&d.pdf) {
        let exact = ((-(f - 0.1)).exp() - (-(f + 0.1)).exp()) / width;
        assert!((pdf - exact).abs() < 2e-3, "P({f}) = {pdf} vs {exact}");
    }
    assert!((d.beyond - (-4.0f64).exp()).abs() < 1e-3);
    let total: f64 = d.pdf.iter().sum::<f64>() * width + d.beyond;
    assert!((total - 1.0).abs() < 1e-12);
}

#[test]
fn exact_power_law_is_recovered() {
    let gaps: Vec<f64> = (0..30).map(|k| 1e-4 * 1.3f64.powi(k)).collect();
    let z: Vec<f64> = gaps.iter().map(|h| 6.07 + 11.0 * h.powf(0.6)).collect();
    let fit = fit_power_law(&gaps, &z, 6.07).expect("fit");
    assert!((fit.exponent - 0.6).abs() < 1e-9, "{fit:?}");
    assert!((fit.prefactor - 11.0).abs() < 1e-7, "{fit:?}");
    assert_eq!(fit_power_law(&gaps[..1], &z[..1], 6.07), None);
    assert_eq!(fit_power_law(&[0.1, 0.1], &[7.0, 7.0], 6.0), None);
}
