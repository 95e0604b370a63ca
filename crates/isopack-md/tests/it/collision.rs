//! A head-on collision of two beads in the MD engine: it lasts the analytic
//! Hertz contact time, and, damped, it gives the law's continuous-time
//! restitution coefficient to within the integrator's error at the
//! production time step (issue 15: is ζ = 0.98 the damping the paper has?).

use isopack_contact::HertzMindlin;
use isopack_core::{Friction, Material};
use isopack_md::{CellControl, Md, MdParams, TimeStep};

use crate::common::{glass, head_on};

/// What one collision gave.
struct Collision {
    duration: f64,
    restitution: f64,
    steps_in_contact: u64,
}

/// Two free beads in a large fixed cell, approaching head-on at relative
/// speed `v`, run until they separate.
fn collide(material: Material, v: f64, time_step: TimeStep) -> Collision {
    let packing = head_on(material, v);
    let mut params = MdParams::new(material);
    params.cell = CellControl::Fixed;
    params.time_step = time_step;
    let mut md = Md::new(packing, params).unwrap();
    let mut steps_in_contact = 0u64;
    let mut touched = false;
    for _ in 0..2_000_000 {
        md.step().unwrap();
        let touching = md.contact_count() > 0;
        if touching {
            steps_in_contact += 1;
            touched = true;
        } else if touched {
            break;
        }
    }
    let after = md.packing().beads.vel;
    Collision {
        duration: steps_in_contact as f64 * md.dt(),
        restitution: (after[1].x - after[0].x) / v,
        steps_in_contact,
    }
}

#[test]
fn head_on_collision_lasts_the_hertz_contact_time() {
    let material = glass(Friction::None, 0.0);
    let v = 0.1;
    let t_c = HertzMindlin::new(&material).elastic_contact_duration(v);
    let c = collide(material, v, TimeStep::Fixed(t_c / 2000.0));
    assert!(
        (c.duration / t_c - 1.0).abs() < 0.01,
        "contact lasted {} τ, Hertz predicts {t_c} τ",
        c.duration
    );
    // Elastic: the beads leave with their approach speed, reversed.
    assert!((c.restitution - 1.0).abs() < 2e-3, "e = {}", c.restitution);
}

/// At the engine's own time step (a tenth of the stiff contacts' time
/// scale), at the paper's two stiffness levels and over the range of
/// impact speeds of a compression (I ≤ 1e-3 gives relative speeds far
/// below 0.1 a/τ), the restitution coefficient at ζ = 0.98 is within 15 %
/// of the law's continuous-time value 0.1230, and below it: the viscous
/// force taken at the half-step velocity dissipates a little more with
/// 30–90 steps per contact (measured: e = 0.106–0.120; `cargo test ...
/// -- --nocapture` prints them). A damping bug (α off by √2, say) moves e
/// far outside.
#[test]
fn damped_restitution_at_the_production_time_step_is_the_continuous_one() {
    for kappa in [39_000.0, 181_000.0] {
        let material = Material::from_kappa(kappa, 0.3, Friction::Coulomb(0.3), 0.98).unwrap();
        let continuous = HertzMindlin::new(&material).restitution();
        for v in [1e-3, 1e-2, 1e-1] {
            let c = collide(material, v, MdParams::new(material).time_step);
            println!(
                "κ {kappa}, v {v}: e = {:.5} (continuous {continuous:.5}), {} steps in contact",
                c.restitution, c.steps_in_contact
            );
            let ratio = c.restitution / continuous;
            assert!(
                (0.85..1.0).contains(&ratio),
                "κ {kappa}, v {v}: e = {} vs continuous {continuous}",
                c.restitution
            );
        }
    }
}
