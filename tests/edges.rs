//! Parameters at their edges, explosions and thread determinism of the
//! engines (docs/RELIABILITY.md). Every field of `Material`, `MdParams`,
//! `StressControl`, `Equilibrium`, `MeltParams` and `LsParams` set to 0, a
//! negative value, NaN, ±∞ or a huge value is either refused with an error
//! naming the field or accepted and then runs to a bounded end; an MD run
//! made to blow up stops with an error naming the bead and the step; MD with
//! two contact-loop threads stays within round-off of one thread (the
//! documented exception to bitwise equality: per-thread partial sums).

use std::time::{Duration, Instant};

use isopack::ed::{EdError, HardSpheres, LsParams, MeltParams, Thermal};
use isopack::md::{
    random_loose_packing, CellControl, Equilibrium, Md, MdError, MdParams, StressControl, TimeStep,
};
use isopack::types::{Friction, Material, Packing, ParamError};

/// The edge values tried for every float field.
const EDGES: [f64; 6] = [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e300];

/// Longest any refused or accepted edge case may take.
const BOUND: Duration = Duration::from_secs(60);

/// True for 0, negatives and NaN: values no positive field accepts.
fn not_positive(v: f64) -> bool {
    v.is_nan() || v <= 0.0
}

fn glass() -> Material {
    Material::from_kappa(39000.0, 0.3, Friction::Coulomb(0.3), 0.98).unwrap()
}

fn loose() -> Packing {
    random_loose_packing(32, 0.3, 3, glass()).unwrap()
}

fn field_of_md(e: &MdError) -> Option<&'static str> {
    match e {
        MdError::Param(ParamError { field, .. }) => Some(field),
        _ => None,
    }
}

fn field_of_ed(e: &EdError) -> Option<&'static str> {
    match e {
        EdError::Param(ParamError { field, .. }) => Some(field),
        _ => None,
    }
}

/// Checks one edge case: `outcome` is the result; refused values must name
/// `field`, accepted ones must have ended within [`BOUND`].
fn check(field: &str, value: f64, outcome: Result<(), Option<&'static str>>, start: Instant) {
    assert!(
        start.elapsed() < BOUND,
        "{field} = {value}: took {:?}",
        start.elapsed()
    );
    if let Err(named) = outcome {
        assert_eq!(
            named,
            Some(field),
            "{field} = {value}: error names {named:?}"
        );
    }
}

#[test]
fn material_edges_are_refused_naming_the_field() {
    for v in EDGES {
        let cases = [
            ("kappa", Material::from_kappa(v, 0.3, Friction::None, 0.98)),
            ("nu", Material::from_kappa(39000.0, v, Friction::None, 0.98)),
            (
                "zeta",
                Material::from_kappa(39000.0, 0.3, Friction::None, v),
            ),
        ];
        for (field, result) in cases {
            let ok = result.as_ref().map(|_| ()).map_err(|e| e.field);
            // ν = 0 and ζ = 0 are physical; every other edge is refused.
            let physical = v == 0.0 && field != "kappa";
            assert_eq!(ok.is_ok(), physical, "{field} = {v}: {result:?}");
            check(field, v, ok.map_err(Some), Instant::now());
        }
        match Friction::from_mu(v) {
            Ok(f) => assert!(
                v == 0.0 || v == f64::INFINITY || v == 1e300,
                "mu = {v}: {f:?}"
            ),
            Err(e) => assert_eq!(e.field, "mu", "mu = {v}"),
        }
    }
}

/// `MdParams` with one field edited, built and run for 0.2 τ.
fn md_case(edit: impl Fn(&mut MdParams)) -> Result<(), MdError> {
    let mut params = MdParams::new(glass());
    edit(&mut params);
    let mut md = Md::new(loose(), params)?;
    md.run(&Equilibrium::paper(), 0.2, &mut |_| {})?;
    Ok(())
}

fn stress(edit: impl Fn(&mut StressControl)) -> impl Fn(&mut MdParams) {
    move |p: &mut MdParams| {
        let mut control = StressControl::isotropic(1.0);
        edit(&mut control);
        p.cell = CellControl::Stress(control);
    }
}

#[test]
fn md_parameter_edges_are_refused_naming_the_field_or_end() {
    for v in EDGES {
        type Edit = Box<dyn Fn(&mut MdParams)>;
        let cases: Vec<(&str, Edit)> = vec![
            ("skin", Box::new(move |p| p.skin = v)),
            ("max_overlap", Box::new(move |p| p.max_overlap = v)),
            ("dt", Box::new(move |p| p.time_step = TimeStep::Fixed(v))),
            (
                "time_step_fraction",
                Box::new(move |p| p.time_step = TimeStep::ContactTimeFraction(v)),
            ),
            ("stresses.x", Box::new(stress(move |c| c.stresses.x = v))),
            ("stresses.z", Box::new(stress(move |c| c.stresses.z = v))),
            (
                "cell_mass",
                Box::new(stress(move |c| c.cell_mass = Some(v))),
            ),
            (
                "max_inertia_number",
                Box::new(stress(move |c| c.max_inertia_number = Some(v))),
            ),
        ];
        for (field, edit) in cases {
            let start = Instant::now();
            let outcome = md_case(edit);
            // A huge or infinite value of an upper bound may be accepted (or
            // end in a named explosion); a non-positive or NaN one never.
            let bound_like = matches!(field, "max_overlap" | "cell_mass" | "max_inertia_number");
            if not_positive(v) || (v.is_infinite() && !bound_like) {
                let e = outcome
                    .as_ref()
                    .expect_err(&format!("{field} = {v} accepted"));
                assert_eq!(field_of_md(e), Some(field), "{field} = {v}: {e}");
            }
            let named = outcome.as_ref().map_err(|e| field_of_md(e).or(Some("run")));
            if let Err(Some("run")) = named {
                // Accepted, then stopped by a run error: it must say what.
                assert!(!outcome.unwrap_err().to_string().is_empty());
                continue;
            }
            check(field, v, named.map(|_| ()), start);
        }
    }
    let e = md_case(|p| p.threads = 0).unwrap_err();
    assert_eq!(field_of_md(&e), Some("threads"));
}

#[test]
fn equilibrium_edges_are_refused_naming_the_field() {
    for v in EDGES {
        type Edit = fn(&mut Equilibrium, f64);
        let cases: [(&str, Edit); 6] = [
            ("max_force", |e, v| e.max_force = v),
            ("max_moment", |e, v| e.max_moment = v),
            ("stress_tolerance", |e, v| e.stress_tolerance = v),
            ("max_kinetic_energy_per_bead", |e, v| {
                e.max_kinetic_energy_per_bead = v
            }),
            ("check_interval", |e, v| e.check_interval = v),
            ("stall_window", |e, v| e.stall_window = v),
        ];
        for (field, edit) in cases {
            let mut criteria = Equilibrium::paper();
            edit(&mut criteria, v);
            let start = Instant::now();
            let mut md = Md::new(loose(), MdParams::new(glass())).unwrap();
            let outcome = md.run(&criteria, 0.2, &mut |_| {});
            // A threshold of +∞ (or huge) disables its criterion: accepted.
            if not_positive(v) {
                let e = outcome
                    .as_ref()
                    .expect_err(&format!("{field} = {v} accepted"));
                assert_eq!(field_of_md(e), Some(field), "{field} = {v}: {e}");
            }
            check(
                field,
                v,
                outcome.map(|_| ()).map_err(|e| field_of_md(&e)),
                start,
            );
        }
        let mut md = Md::new(loose(), MdParams::new(glass())).unwrap();
        match md.run(&Equilibrium::paper(), v, &mut |_| {}) {
            Err(e) => assert_eq!(field_of_md(&e), Some("max_time"), "max_time = {v}: {e}"),
            Ok(_) => assert!(v >= 0.0, "max_time = {v} accepted"),
        }
    }
}

fn gas() -> HardSpheres {
    HardSpheres::fcc(
        2,
        0.45,
        Thermal {
            temperature: 1.0,
            seed: 1,
        },
    )
    .unwrap()
}

/// Checks an event-driven outcome: `refused` values must be an error naming
/// `field`; other errors (not melted, jammed) count as the run's own end.
fn check_ed<T>(field: &str, v: f64, refused: bool, outcome: Result<T, EdError>, start: Instant) {
    if refused {
        let e = outcome
            .as_ref()
            .err()
            .unwrap_or_else(|| panic!("{field} = {v} accepted"));
        assert_eq!(field_of_ed(e), Some(field), "{field} = {v}: {e}");
    }
    let named = outcome
        .map(|_| ())
        .map_err(|e| field_of_ed(&e).or(Some("run")));
    match named {
        Err(Some("run")) => check(field, v, Ok(()), start),
        other => check(field, v, other, start),
    }
}

#[test]
fn melt_and_ls_edges_are_refused_naming_the_field_or_end() {
    for v in EDGES {
        type MeltEdit = fn(&mut MeltParams, f64);
        let melt: [(&str, MeltEdit); 3] = [
            ("check_every", |p, v| p.check_every = v),
            ("gas_level", |p, v| p.gas_level = v),
            ("max_collisions_per_bead", |p, v| {
                p.max_collisions_per_bead = v
            }),
        ];
        for (field, edit) in melt {
            let mut params = MeltParams::default();
            edit(&mut params, v);
            eprintln!("melt {field} = {v}");
            let start = Instant::now();
            let outcome = gas().melt(&params);
            let refused = v.is_nan() || v < 0.0 || (v == 0.0 && field != "max_collisions_per_bead");
            check_ed(field, v, refused, outcome, start);
        }
        type LsEdit = fn(&mut LsParams, f64);
        let ls: [(&str, LsEdit); 5] = [
            ("growth_rate", |p, v| p.growth_rate = v),
            ("target_solid_fraction", |p, v| p.target_solid_fraction = v),
            ("kinetic_energy_tolerance", |p, v| {
                p.kinetic_energy_tolerance = v
            }),
            ("jamming_reduced_pressure", |p, v| {
                p.jamming_reduced_pressure = v
            }),
            ("pressure_window", |p, v| p.pressure_window = v),
        ];
        for (field, edit) in ls {
            let mut params = LsParams {
                target_solid_fraction: 0.5,
                phi_breaks: vec![0.5],
                ..LsParams::default()
            };
            edit(&mut params, v);
            if field == "target_solid_fraction" {
                params.phi_breaks.clear();
            }
            eprintln!("ls {field} = {v}");
            let start = Instant::now();
            let outcome = gas().ls_compress(&params);
            let refused = not_positive(v) || v.is_infinite() && field != "jamming_reduced_pressure";
            check_ed(field, v, refused, outcome, start);
        }
    }
}

/// A time step 100× too large, and a stiffness 10⁸× the paper's under the
/// paper's time step: the run stops with an error naming a bead (or pair),
/// the step and the quantity past its limit, within seconds.
#[test]
fn exploding_runs_stop_with_an_error_naming_bead_and_step() {
    let dense = random_loose_packing(108, 0.3, 5, glass()).unwrap();
    let stiff = Material::from_kappa(39000.0 * 1e8, 0.3, Friction::Coulomb(0.3), 0.98).unwrap();
    let dt = TimeStep::ContactTimeFraction(0.1)
        .resolve(&glass(), 1.0)
        .unwrap();
    let cases = [
        ("dt ×100", glass(), TimeStep::Fixed(100.0 * dt)),
        ("κ ×1e8", stiff, TimeStep::Fixed(dt)),
    ];
    for (what, material, time_step) in cases {
        let mut params = MdParams::new(material);
        params.time_step = time_step;
        let start = Instant::now();
        let mut md = Md::new(dense.clone(), params).unwrap();
        let err = md
            .run(&Equilibrium::paper(), 1e4, &mut |_| {})
            .expect_err(what);
        let msg = err.to_string();
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "{what}: took too long"
        );
        assert!(msg.starts_with("step "), "{what}: {msg}");
        assert!(msg.contains("bead"), "{what}: {msg}");
        // The quantity named is the one past its limit.
        let beyond = match err {
            MdError::Overlap { overlap, limit, .. } => overlap > limit,
            MdError::TooFast {
                displacement, skin, ..
            } => displacement > 0.5 * skin,
            MdError::NonFinite { .. } => msg.contains("non-finite velocity"),
            _ => false,
        };
        assert!(beyond, "{what}: {msg}");
        eprintln!("explosion {what}: {msg} after {:?}", start.elapsed());
    }
}

/// Same seed, same bits for one thread; two threads within round-off of
/// one (each thread sums its own share of the pairs: the documented
/// exception). From a packing compressed for 5 τ (many contacts), 0.1 τ
/// more with 1 and 2 threads: positions within 1e-9 a, cell lengths within
/// a relative 1e-12. The difference grows with time (the dynamics is
/// chaotic: 8.8e-3 a after 5 τ from the loose start), so only the bits at
/// one thread count are a contract.
#[test]
fn md_threads_repeat_bits_and_stay_within_round_off_of_one_thread() {
    let run = |start: Packing, threads: usize, time: f64| {
        let mut params = MdParams::new(glass());
        params.threads = threads;
        let mut md = Md::new(start, params).unwrap();
        md.run(&Equilibrium::paper(), time, &mut |_| {}).unwrap();
        md.packing()
    };
    let loose = random_loose_packing(256, 0.3, 9, glass()).unwrap();
    let dense = run(loose, 1, 5.0);
    assert!(
        dense.contacts.len() > 256,
        "{} contacts",
        dense.contacts.len()
    );
    let one = run(dense.clone(), 1, 0.1);
    assert_eq!(one, run(dense.clone(), 1, 0.1), "one thread, twice");
    let two = run(dense.clone(), 2, 0.1);
    assert_eq!(two, run(dense, 2, 0.1), "two threads, twice");
    let lengths = one.cell.lengths();
    let worst = (one.beads.s.iter().zip(&two.beads.s))
        .map(|(a, b)| ((*a - *b) * lengths).abs().max_element())
        .fold(0.0, f64::max);
    let cell = ((one.cell.lengths() - two.cell.lengths()) / lengths).abs();
    eprintln!("md threads 2 vs 1: largest position difference {worst:.3e} a, cell {cell:?}");
    assert!(worst < 1e-9, "{worst}");
    assert!(cell.max_element() < 1e-12, "{cell}");
}
