//! Rigidity of the paper's states A and D on real packings (Sec. III B 2,
//! IV D 2–3): builds the state with `isopack-prep` (cached in
//! `target/rigidity-states/cache`), takes the backbone from
//! `isopack-structure`, runs the floppy-mode check and prints one JSON line
//! with the verdict, k, h and eqs. 34–35.
//!
//! `cargo run --release -p isopack-rigidity --example states -- <A|D> <n> <seed>`

use std::time::Instant;

use glam::DVec3;
use isopack_contact::HertzMindlin;
use isopack_prep::{Pipeline, Procedure, State};
use isopack_rigidity::{equilibrium_residual, ContactModel, Network, RigidityChecker, Selection};
use isopack_structure::{Backbone, Threshold};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let state = match args.get(1).map(String::as_str) {
        Some("A") => State::A,
        Some("D") => State::D,
        _ => return Err("usage: states <A|D> <n> <seed>".into()),
    };
    let n: usize = args.get(2).ok_or("missing n")?.parse()?;
    let seed: u64 = args.get(3).ok_or("missing seed")?.parse()?;
    let procedure = Procedure::for_state(state, n, 4000.0)?;
    let started = Instant::now();
    let (packing, _) =
        Pipeline::new("target/rigidity-states/cache").run(&procedure, seed, &mut |_| {})?;
    let prep_s = started.elapsed().as_secs_f64();
    let law = HertzMindlin::new(&packing.material);
    let backbone = Backbone::identify(&packing, Threshold::paper(packing.material.friction()))?;
    let selection = Selection::backbone(&backbone.in_backbone, ContactModel::of(&law))
        .keep_contacts(&backbone.contacts, packing.contacts.len())?;
    let net = Network::new(&packing, &law, &selection)?;
    let residual = equilibrium_residual(&net, DVec3::ONE);
    // The whole packing, rattlers included: the MD engine's own criterion.
    let all = Network::new(
        &packing,
        &law,
        &Selection::whole(packing.n(), ContactModel::of(&law)),
    )?;
    let residual_all = equilibrium_residual(&all, DVec3::ONE);
    let started = Instant::now();
    let report = RigidityChecker::default().check(&net)?;
    let check_s = started.elapsed().as_secs_f64();
    let counts = report.indeterminacy(&net);
    // Eqs. 34–35 count frictional degrees of freedom.
    let frictional = counts.filter(|_| net.model() == ContactModel::Frictional);
    println!(
        "{{\"state\":\"{state}\",\"n\":{n},\"seed\":{seed},\"phi\":{:.5},\"backbone\":{},\"contacts\":{},\"rigid\":{},\"verdict\":\"{:?}\",\"k\":{},\"h\":{},\"divalent\":{},\"z_star\":{:.4},\"x0\":{:.4},\"x2\":{:.4},\"h_per_dof\":{},\"h_per_dof_eq34\":{},\"z_star_0\":{},\"z_star_star\":{},\"z0\":{},\"min_relative_pivot\":{:e},\"nnz_l\":{},\"max_force\":{:e},\"max_torque\":{:e},\"stress_error\":{:e},\"max_force_all\":{:e},\"prep_s\":{prep_s:.1},\"check_s\":{check_s:.2}}}",
        packing.solid_fraction(),
        net.free_beads(),
        net.contacts(),
        report.is_rigid(),
        report.verdict,
        json(report.mechanisms().map(|k| k.to_string())),
        json(report.self_stresses().map(|h| h.to_string())),
        report.impeded_rollings.len(),
        2.0 * net.contacts() as f64 / net.free_beads() as f64,
        1.0 - net.free_beads() as f64 / n as f64,
        report.impeded_rollings.len() as f64 / n as f64,
        json(counts.map(|c| format!("{:.4}", c.h_per_dof()))),
        json(frictional.map(|c| format!("{:.4}", c.h_per_dof_eq34()))),
        json(frictional.map(|c| format!("{:.4}", c.z_star_0()))),
        json(frictional.map(|c| format!("{:.4}", c.z_star_star()))),
        json(frictional.map(|c| format!("{:.4}", c.z0()))),
        report.min_relative_pivot,
        report.nnz_l,
        residual.max_force().map_or(0.0, |m| m.1),
        residual.max_torque().map_or(0.0, |m| m.1),
        residual.stress_error(),
        residual_all.max_force().map_or(0.0, |m| m.1),
    );
    Ok(())
}

/// A JSON number from an optional value (`null` when absent).
fn json(value: Option<String>) -> String {
    value.unwrap_or_else(|| "null".into())
}
