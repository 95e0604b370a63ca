//! End-to-end: the paper's procedures A and D at n = 256, one sample each,
//! from FCC through the gas to an equilibrated packing, measured like
//! Table IV and checked by the rigidity analysis. Bands are wide (a small
//! sample is not the paper's n = 4000), but they separate the frictionless,
//! isostatic A state from the loose, frictional D state (Table IV:
//! z* = 6.07 vs 4.55, Φ = 0.637 vs 0.592; Sec. IV D: h/N*_f = 0.141 in D).

use isopack::analysis::{analyse, AnalysisParams, RigiditySummary};
use isopack::contact::HertzMindlin;
use isopack::prep::{Pipeline, Procedure, State, StepOutcome};
use isopack::rigidity::{equilibrium_residual, ContactModel, Network, Selection};
use isopack::structure::NetworkMetrics;
use isopack::types::{DVec3, Packing};

struct Prepared {
    metrics: NetworkMetrics,
    rigidity: RigiditySummary,
}

fn prepare(state: State) -> Prepared {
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
    check_equilibrium_independently(&packing);
    let analysis = analyse(&packing, &AnalysisParams::default()).unwrap();
    let rigidity = analysis
        .rigidity
        .expect("the default analysis checks rigidity");
    assert!(
        rigidity.rigid,
        "state {state}: backbone is floppy at bead {:?}",
        rigidity.failing_bead
    );
    // Eq. 19 on the backbone: N_f + h = rows + k, rows = 3Nc with friction.
    let nc = analysis.backbone.contacts.len();
    let rows = if packing.material.friction().is_frictional() {
        3 * nc
    } else {
        nc
    };
    assert_eq!(
        rigidity.dofs + rigidity.h.unwrap(),
        rows + rigidity.k.unwrap()
    );
    Prepared {
        metrics: analysis.metrics,
        rigidity,
    }
}

/// The MD engine's equilibrium, recomputed from the packing's contact forces
/// through the rigidity matrix (eqs. 15–16): another code path, same answer.
fn check_equilibrium_independently(packing: &Packing) {
    let law = HertzMindlin::new(&packing.material);
    let whole = Selection::whole(packing.n(), ContactModel::of(&law));
    let net = Network::new(packing, &law, &whole).unwrap();
    let residual = equilibrium_residual(&net, DVec3::ONE);
    let (bead, force) = residual.max_force().unwrap();
    assert!(force < 1e-4, "bead {bead} carries a net force {force}");
    assert!(
        residual.stress_error() < 1e-4,
        "stress error {}",
        residual.stress_error()
    );
}

#[test]
fn state_a_is_dense_isostatic_and_rigid() {
    let Prepared {
        metrics: m,
        rigidity,
    } = prepare(State::A);
    let z_star = m.z_star.unwrap();
    assert!(z_star > 5.9 && z_star < 6.3, "z* = {z_star}");
    assert!(
        m.solid_fraction > 0.62 && m.solid_fraction < 0.65,
        "Φ = {}",
        m.solid_fraction
    );
    assert_eq!(m.x2, 0.0, "no divalent bead without friction");
    assert!(m.x0 < 0.06, "x0 = {}", m.x0);
    // Isostatic up to a handful of extra contacts (Sec. III E 3).
    let h_per_dof = rigidity.h_per_dof.unwrap();
    assert!(h_per_dof < 0.03, "h/N_f = {h_per_dof}");
}

#[test]
fn state_d_is_loose_hyperstatic_and_rigid_but_for_rollings() {
    let Prepared {
        metrics: m,
        rigidity,
    } = prepare(State::D);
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
    // Sec. IV D 3: h/N*_f = 0.141 and z0 = 3.54 at n = 4000.
    let (h_per_dof, z0) = (rigidity.h_per_dof.unwrap(), rigidity.z0.unwrap());
    assert!(h_per_dof > 0.08 && h_per_dof < 0.2, "h/N*_f = {h_per_dof}");
    assert!(z0 > 3.3 && z0 < 3.8, "z0 = {z0}");
}
