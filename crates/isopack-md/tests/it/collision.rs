//! A head-on collision of two beads lasts the analytic Hertz contact time.

use isopack_core::{Beads, Cell, DVec3, Friction, Packing};
use isopack_md::{CellControl, Md, MdParams, TimeStep};

use crate::common::glass;

/// Duration of an elastic head-on Hertz collision at relative speed `v`:
/// with N = k h^{3/2}, k = Ẽ√a/3, reduced mass µ = m/2 and
/// h_max = (5µv²/(4k))^{2/5}, the contact lasts
/// t_c = 2 (h_max/v) ∫₀¹ (1 − x^{5/2})^{-1/2} dx = 2.943 28 h_max/v,
/// the integral being √π Γ(7/5)/Γ(9/10) = 1.471 64.
fn hertz_contact_time(e_tilde: f64, v: f64) -> f64 {
    let k = e_tilde / 3.0;
    let h_max = (5.0 * 0.5 * v * v / (4.0 * k)).powf(0.4);
    2.0 * 1.471_64 * h_max / v
}

#[test]
fn head_on_collision_lasts_the_hertz_contact_time() {
    let material = glass(Friction::None, 0.0);
    let v = 0.1;
    let t_c = hertz_contact_time(material.e_tilde(), v);
    let cell = Cell::cubic(5.0).unwrap();
    let s = vec![
        DVec3::new(0.3, 0.5, 0.5),
        DVec3::new(0.3 + 1.02 / 5.0, 0.5, 0.5),
    ];
    let mut beads = Beads::at_rest(s);
    beads.vel[0] = DVec3::new(0.5 * v, 0.0, 0.0);
    beads.vel[1] = DVec3::new(-0.5 * v, 0.0, 0.0);
    let packing = Packing {
        cell,
        beads,
        contacts: Vec::new(),
        material,
    };
    let mut params = MdParams::new(material);
    params.cell = CellControl::Fixed;
    params.time_step = TimeStep::Fixed(t_c / 2000.0);
    let mut md = Md::new(packing, params).unwrap();
    let mut steps_in_contact = 0u64;
    let mut touched = false;
    for _ in 0..200_000 {
        md.step().unwrap();
        let touching = md.contact_count() > 0;
        if touching {
            steps_in_contact += 1;
            touched = true;
        } else if touched {
            break;
        }
    }
    let duration = steps_in_contact as f64 * md.dt();
    assert!(
        (duration / t_c - 1.0).abs() < 0.01,
        "contact lasted {duration} τ, Hertz predicts {t_c} τ"
    );
    // Elastic: the beads leave with their approach speed, reversed.
    let after = md.packing().beads.vel;
    assert!((after[0].x + 0.5 * v).abs() < 1e-3 * v, "{:?}", after[0]);
    assert!((after[1].x - 0.5 * v).abs() < 1e-3 * v, "{:?}", after[1]);
}
