//! End-to-end: the paper's procedures A and D at n = 256, one sample each,
//! from FCC through the gas to an equilibrated packing, measured like
//! Table IV. Bands are wide (a small sample is not the paper's n = 4000), but
//! they separate the frictionless, isostatic A state from the loose,
//! frictional D state (Table IV: z* = 6.07 vs 4.55, Φ = 0.637 vs 0.592).

use isopack::prep::{Pipeline, Procedure, State, StepOutcome};
use isopack::structure::NetworkMetrics;

fn prepare(state: State) -> NetworkMetrics {
    let dir = std::env::temp_dir().join(format!("isopack-e2e-{state}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let procedure = Procedure::for_state(state, 256, 3000.0).unwrap();
    let (packing, records) = Pipeline::new(&dir)
        .run(&procedure, 11, &mut |_| {})
        .unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    match records.last().unwrap().outcome {
        StepOutcome::Md {
            equilibrium,
            duration,
            ..
        } => {
            assert!(
                equilibrium,
                "state {state} did not equilibrate in {duration} τ"
            )
        }
        ref other => panic!("last step of {state} is not MD: {other:?}"),
    }
    NetworkMetrics::of_packing(&packing).unwrap().1
}

#[test]
fn state_a_is_dense_and_isostatic() {
    let m = prepare(State::A);
    let z_star = m.z_star.unwrap();
    assert!(z_star > 5.9 && z_star < 6.3, "z* = {z_star}");
    assert!(
        m.solid_fraction > 0.62 && m.solid_fraction < 0.65,
        "Φ = {}",
        m.solid_fraction
    );
    assert_eq!(m.x2, 0.0, "no divalent bead without friction");
    assert!(m.x0 < 0.06, "x0 = {}", m.x0);
}

#[test]
fn state_d_is_loose_and_hypostatic_in_contacts() {
    let m = prepare(State::D);
    let z_star = m.z_star.unwrap();
    assert!(z_star < 5.0 && z_star > 4.0, "z* = {z_star}");
    assert!(
        m.solid_fraction < 0.61 && m.solid_fraction > 0.57,
        "Φ = {}",
        m.solid_fraction
    );
    assert!(m.x0 > 0.03, "friction leaves many rattlers, x0 = {}", m.x0);
    let m1 = m.forces.m1.unwrap();
    assert!(m1 > 0.05 && m1 < 0.3, "friction is mobilised, M1 = {m1}");
}
