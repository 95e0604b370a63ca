//! A head-on collision of two beads under the Hertz–Mindlin law, as a
//! downstream user would drive the law alone: the coefficient of
//! restitution for several damping levels ζ (eq. 5), and the contact
//! duration at ζ = 0 beside Hertz's closed form
//! t_c = 2.9432 h_max / v = 2.9432 (5µ*/(4k))^{2/5} v^{-1/5}, with
//! N = k h^{3/2}, k = Ẽ√a/3 (eq. 1), the reduced mass µ* = m/2 and h_max
//! from µ* v²/2 = (2/5) k h_max^{5/2}.
//!
//! `cargo run --release -p isopack-contact --example binary_collision`

use isopack_contact::{ContactHistory, ContactKinematics, HertzMindlin};
use isopack_core::{DVec3, Friction, Material};

/// Glass at 100 kPa (Table I): κ = (Ẽ/P)^{2/3}.
const KAPPA: f64 = 39_000.0;
/// Approach speed, in a/τ.
const SPEED: f64 = 1e-2;
/// Reduced mass of two beads of mass m = 1.
const REDUCED_MASS: f64 = 0.5;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    for zeta in [0.0, 0.05, 0.3, 0.98] {
        let material = Material::from_kappa(KAPPA, 0.3, Friction::None, zeta)?;
        let law = HertzMindlin::new(&material);
        let k = material.e_tilde() / 3.0;
        let hertz = 2.9432 * (1.25 * REDUCED_MASS / k).powf(0.4) * SPEED.powf(-0.2);
        let (restitution, duration) = collide(&law, hertz / 20_000.0);
        println!(
            "ζ = {zeta:4}: restitution e = {restitution:.4}, contact {duration:.5e} τ (Hertz, ζ = 0: {hertz:.5e} τ)"
        );
    }
    Ok(())
}

/// Integrates the deflection h of a head-on pair from first touch until
/// it separates, with time step `dt`: the restitution (speed out over
/// speed in) and the contact duration.
fn collide(law: &HertzMindlin, dt: f64) -> (f64, f64) {
    let mut history = ContactHistory::new(DVec3::X);
    let (mut h, mut rate, mut time) = (0.0, SPEED, 0.0);
    loop {
        h += rate * dt;
        time += dt;
        if h <= 0.0 {
            return (-rate / SPEED, time);
        }
        let k = ContactKinematics {
            normal: DVec3::X,
            overlap: h,
            overlap_rate: rate,
            slip: DVec3::ZERO,
            pivot_angle: 0.0,
        };
        // The force i exerts on j pushes them apart: it decelerates h.
        rate -= law.update(&k, &mut history).normal / REDUCED_MASS * dt;
    }
}
