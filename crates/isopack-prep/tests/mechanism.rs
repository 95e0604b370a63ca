//! App. E: eqs. E1–E2 leave both contact points at rest (closed form,
//! random normals); a bead held between two frozen beads by frictional
//! contacts, given that motion, turns on its circle at constant ω0 for a
//! full turn (the engine's transport of the tangential forces, App. B, is
//! what keeps the force balance); bad mechanisms are named.

use std::f64::consts::{PI, TAU};

use isopack_core::{Beads, Cell, ContactRecord, DVec3, Friction, Material, Packing};
use isopack_md::{CellControl, MdParams};
use isopack_prep::{
    free_rolling, run_mechanism, ContactSet, FreeRolling, Mechanism, MechanismTest, PrepError,
    Verdict, CENTRIFUGAL_RATIO,
};
use proptest::prelude::*;

fn unit() -> impl Strategy<Value = DVec3> {
    (0.0..TAU, -1.0..1.0f64).prop_map(|(phi, z): (f64, f64)| {
        let r = (1.0 - z * z).sqrt();
        DVec3::new(r * phi.cos(), r * phi.sin(), z)
    })
}

proptest! {
    /// The material points of i at both contacts have zero velocity, the
    /// centre moves on the circle about the j–k line at ω0 (v = ω0 e × r⊥,
    /// |v| = ω0 D), and D is the distance of i's centre to that line.
    #[test]
    fn e1_e2_roll_without_slipping_on_both_contacts(
        n_ij in unit(), n_ik in unit(), omega0 in 1e-4..10.0f64,
    ) {
        prop_assume!(n_ij.cross(n_ik).length() > 1e-3);
        let m = FreeRolling::new(n_ij, n_ik, omega0).unwrap();
        for n in [n_ij, n_ik] {
            prop_assert!(m.point_velocity(n).length() < 1e-12 * omega0);
        }
        // Centre of j at n_ij (a = 1): r⊥ from the line to i's centre (the origin).
        let foot = n_ij - n_ij.dot(m.axis) * m.axis;
        let r_perp = -foot;
        prop_assert!((r_perp.length() - m.distance).abs() < 1e-12);
        prop_assert!((m.velocity - omega0 * m.axis.cross(r_perp)).length() < 1e-12 * omega0);
        prop_assert!((m.velocity.length() - omega0 * m.distance).abs() < 1e-12 * omega0);
        prop_assert!((m.spin.length() - 2.0 * omega0).abs() < 1e-12 * omega0);
    }
}

#[test]
fn parallel_normals_have_no_mechanism() {
    assert!(FreeRolling::new(DVec3::X, DVec3::X, 1.0).is_none());
    assert!(FreeRolling::new(DVec3::X, -DVec3::X, 1.0).is_none());
}

/// Half-angle (π − θ)/2 between −e and each normal: θ = 160°, tan α =
/// tan 10° = 0.18, inside the Coulomb cone µ = 0.3.
const HALF_ANGLE: f64 = 10.0 * PI / 180.0;
/// The force each contact carries, along e, in a²P.
const FORCE: f64 = 1.0;

/// Bead 0 squeezed along e = x between frozen beads 1 and 2, touching both
/// with the force FORCE along ±e (the divalent bead of Fig. 10): normal
/// Hertz forces from the deflections, tangential forces making up the rest.
fn trimer() -> Packing {
    let material = Material::from_kappa(39000.0, 0.3, Friction::Coulomb(0.3), 0.98).unwrap();
    let cell = Cell::cubic(6.0).unwrap();
    let centre = DVec3::splat(3.0);
    let (c, s) = (HALF_ANGLE.cos(), HALF_ANGLE.sin());
    let n_ij = DVec3::new(-c, s, 0.0);
    let n_ik = DVec3::new(c, s, 0.0);
    let e = DVec3::X;
    let normal_force = FORCE * c;
    let h = (3.0 * normal_force / material.e_tilde()).powf(2.0 / 3.0);
    let contact = |j: u32, n: DVec3, along: f64| {
        // Force on j from i = N n + T = −(force on i) = −along·FORCE e.
        let on_j = -along * FORCE * e;
        ContactRecord {
            i: 0,
            j,
            branch: (1.0 - h) * n,
            normal_force,
            tangential: on_j - on_j.dot(n) * n,
        }
    };
    let positions = [centre, centre + (1.0 - h) * n_ij, centre + (1.0 - h) * n_ik];
    Packing {
        cell,
        beads: Beads::at_rest(positions.iter().map(|&r| cell.to_frac(r)).collect()),
        // j pushes i towards k (+e), k towards j (−e).
        contacts: vec![contact(1, n_ij, 1.0), contact(2, n_ik, -1.0)],
        material,
    }
}

fn trimer_params(packing: &Packing) -> MdParams {
    let mut params = MdParams::new(packing.material);
    params.cell = CellControl::Fixed;
    params.frozen = vec![false, true, true];
    params
}

const MECHANISM: Mechanism = Mechanism {
    bead: 0,
    partners: [1, 2],
};

#[test]
fn the_trimer_is_divalent_with_the_papers_omega0() {
    let packing = trimer();
    packing.validate().unwrap();
    let (rolling, force) = free_rolling(&packing, &MECHANISM).unwrap();
    assert!((force - FORCE).abs() < 1e-12);
    assert!((rolling.distance - HALF_ANGLE.sin()).abs() < 1e-12);
    assert!((rolling.axis - DVec3::X).length() < 1e-12);
    let centrifugal = rolling.omega0.powi(2) * rolling.distance;
    assert!((centrifugal - CENTRIFUGAL_RATIO * FORCE).abs() < 1e-15);
}

/// A full turn: the centre stays on its circle (radius D within 1e-3 D),
/// turns by 2π in one period, and the bead keeps its kinetic energy within
/// 1 %; the contacts are kept, no energy is released: stable, with every
/// pair allowed and with only the pre-existing contacts.
#[test]
fn the_free_motion_of_the_trimer_keeps_its_circle_for_a_turn() {
    let packing = trimer();
    for contacts in [ContactSet::All, ContactSet::PreExisting] {
        let test = MechanismTest {
            mechanism: MECHANISM,
            contacts,
            turns: 1.0,
            points_per_turn: 72,
        };
        let run = run_mechanism(&packing, &test, trimer_params(&packing)).unwrap();
        assert_eq!(run.verdict, Verdict::Stable, "{contacts:?}");
        let d = run.rolling.distance;
        let e0 = run.rolling.kinetic_energy();
        let mut turned = 0.0;
        for pair in run.trajectory.windows(2) {
            let [a, b] = [pair[0].plane, pair[1].plane];
            let step = b[1].atan2(b[0]) - a[1].atan2(a[0]);
            turned += (step + PI).rem_euclid(TAU) - PI;
        }
        for p in &run.trajectory {
            let r = p.plane[0].hypot(p.plane[1]);
            assert!((r - d).abs() < 1e-3 * d, "t = {}: r = {r}, D = {d}", p.time);
            let drift = (p.bead_kinetic_energy - e0).abs() / e0;
            assert!(
                drift < 1e-2,
                "t = {}: kinetic energy off by {drift}",
                p.time
            );
            assert!(p.on_partners && p.contacts_kept == 1.0);
        }
        let expected = TAU * run.duration / run.rolling.period();
        assert!(
            (turned - expected).abs() < 1e-2,
            "turned {turned} rad in {} τ, ω0 gives {expected}",
            run.duration
        );
        assert!(run.duration >= run.rolling.period());
    }
}

#[test]
fn a_partner_the_bead_does_not_touch_is_named() {
    let mut packing = trimer();
    packing.contacts.pop();
    let err = free_rolling(&packing, &MECHANISM).unwrap_err();
    assert!(matches!(err, PrepError::Mechanism { bead: 0, .. }), "{err}");
    assert!(err.to_string().contains("does not touch bead 2"), "{err}");
    let far = Mechanism {
        bead: 0,
        partners: [1, 7],
    };
    let err = free_rolling(&trimer(), &far).unwrap_err();
    assert!(
        err.to_string().contains("bead 7 is not among the 3 beads"),
        "{err}"
    );
    let test = MechanismTest {
        mechanism: MECHANISM,
        contacts: ContactSet::All,
        turns: 0.0,
        points_per_turn: 10,
    };
    let packing = trimer();
    let err = run_mechanism(&packing, &test, trimer_params(&packing)).unwrap_err();
    assert!(err.to_string().contains("turns 0"), "{err}");
}
