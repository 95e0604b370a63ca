//! `cargo xtask bench rigidity [--n N]`: assembly of K(1) and the
//! floppy-mode check (symbolic + numeric sparse Cholesky) on the seeded
//! synthetic backbone of `isopack_rigidity::diluted_fcc`: n = 4000 (or
//! N = 4k³) beads, frictional z ≈ 4.6 (at n = 4000: Nc = 9200, Nf = 24003,
//! every bead keeping ≥ 4 contacts) and frictionless z ≈ 6.5 (≥ 5
//! contacts), one thread. Both are rigid.
//!
//! `assemble_ms` times `constitutive_stiffness`; `check_ms` a fresh
//! checker's `check` (assembly, springs, AMD + symbolic, numeric);
//! `cholesky_ms` is their difference; `numeric_ms` is a second `check` of
//! the same checker (symbolic reused) less the assembly, so
//! `cholesky_ms − numeric_ms` is the ordering and symbolic factorisation.
//! Each is the on-CPU time of the calling thread per call (faer runs
//! sequentially on it), averaged over the repetitions (7 at n = 4000,
//! scaled as 1/n, at least 1), so that the other jobs of this shared
//! machine do not count; the fastest wall time is printed beside it
//! (`*_wall_ms`). `workload_s` is the wall time to build the backbone;
//! `peak_rss_mib` the process's peak resident set over one model
//! (`VmHWM`: backbone, K(1), L and faer's scratch).
//!
//! `--dump X-k.dump` runs the same timings on a real packing instead: the
//! force-carrying backbone of a finished sample (e.g. state A in
//! `/work/runs/full`), with its own contact model.

use std::path::Path;
use std::time::Instant;

use anyhow::Context;
use isopack_contact::HertzMindlin;
use isopack_core::{Friction, Material};
use isopack_rigidity::{
    constitutive_stiffness, diluted_fcc, ContactModel, DilutedFcc, Network, RigidityChecker,
    RigidityReport, Selection,
};
use isopack_structure::{Backbone, Threshold};

use crate::bench_size::scaled_repeats;

const SEED: u64 = 2007;
/// Timed repetitions at n = 4000.
const REPEATS: usize = 7;

/// Runs the benchmark on `n = 4k³` beads and prints one JSON object per
/// line.
pub fn run(n: usize) -> anyhow::Result<()> {
    let k = crate::bench_size::fcc_edge("rigidity", n)?;
    let repeats = scaled_repeats(REPEATS, n, 1);
    for (model, target_z, min_contacts) in [
        (ContactModel::Frictional, 4.6, 4),
        (ContactModel::Frictionless, 6.5, 5),
    ] {
        crate::peak_memory::reset()?;
        let friction = match model {
            ContactModel::Frictional => Friction::Coulomb(0.3),
            ContactModel::Frictionless => Friction::None,
        };
        let material = Material::from_kappa(181000.0, 0.3, friction, 0.98)?;
        let spec = DilutedFcc {
            k,
            target_z,
            min_contacts,
            jitter: 1e-3,
            seed: SEED,
        };
        let start = Instant::now();
        let packing = diluted_fcc(&spec, material)?;
        let net = Network::backbone(&packing, &vec![true; packing.n()])?;
        let workload = format!(
            "\"model\":\"{model:?}\",\"seed\":{SEED},\"workload\":\"diluted_fcc\",\"workload_s\":{:.2}",
            start.elapsed().as_secs_f64()
        );
        time_check(&net, repeats, &workload)?;
    }
    Ok(())
}

/// Runs the benchmark on the force-carrying backbone (rattlers removed by
/// the paper's threshold, as `reproduce-table-iv` does) of the packing in
/// LAMMPS dump `beads` (`X-k.dump` beside `X-k.contacts.dump` and its units
/// sidecar), with its own contact model, and prints one JSON line.
pub fn run_dump(beads: &Path) -> anyhow::Result<()> {
    crate::peak_memory::reset()?;
    let start = Instant::now();
    let packing = crate::figures::read_dump(beads)?;
    let threshold = Threshold::paper(packing.material.friction());
    let backbone = Backbone::identify(&packing, threshold)
        .with_context(|| format!("backbone of {}", beads.display()))?;
    let law = HertzMindlin::new(&packing.material);
    let model = ContactModel::of(&law);
    let selection = Selection::backbone(&backbone.in_backbone, model)
        .keep_contacts(&backbone.contacts, packing.contacts.len())?;
    let net = Network::new(&packing, &law, &selection)?;
    let workload = format!(
        "\"backbone_beads\":{},\"dump\":{:?},\"model\":\"{model:?}\",\"workload\":\"dump\",\"workload_s\":{:.2}",
        net.free_beads(),
        beads.display().to_string(),
        start.elapsed().as_secs_f64()
    );
    time_check(&net, scaled_repeats(REPEATS, packing.n(), 1), &workload)
}

/// Times assembly, a fresh check and a check with the symbolic
/// factorisation reused on `net`; prints them with `workload`'s fields.
fn time_check(net: &Network, repeats: usize, workload: &str) -> anyhow::Result<()> {
    let (assemble, assemble_wall) = time_ms(repeats, || {
        std::hint::black_box(constitutive_stiffness(net));
        Ok(())
    })?;
    let mut report = None;
    let (check, check_wall) = time_ms(repeats, || {
        report = Some(RigidityChecker::default().check(net)?);
        Ok(())
    })?;
    let report: RigidityReport = report.expect("timed at least once");
    let mut checker = RigidityChecker::default();
    checker.check(net)?;
    let (reused, _) = time_ms(repeats, || {
        anyhow::ensure!(checker.check(net)?.symbolic_reused, "symbolic not reused");
        Ok(())
    })?;
    let peak_mib = crate::peak_memory::peak_bytes()? as f64 / (1u64 << 20) as f64;
    crate::stdout::line(format_args!(
        "{{\"assemble_ms\":{assemble:.2},\"assemble_wall_ms\":{assemble_wall:.2},\"check_ms\":{check:.1},\"check_wall_ms\":{check_wall:.1},\"cholesky_ms\":{:.1},\"n\":{},\"name\":\"rigidity.check\",\"nc\":{},\"nf\":{},\"nnz_l\":{},\"numeric_ms\":{:.1},\"ordering\":\"{}\",\"peak_rss_mib\":{peak_mib:.1},\"repeats\":{repeats},\"rigid\":{},\"threads\":1,{workload}}}",
        check - assemble,
        net.packing_beads(),
        net.contacts(),
        net.dofs(),
        report.nnz_l,
        reused - assemble,
        report.ordering,
        report.is_rigid(),
    ))
}

/// On-CPU time per call and fastest wall time of `op`, in milliseconds.
fn time_ms(repeats: usize, op: impl FnMut() -> anyhow::Result<()>) -> anyhow::Result<(f64, f64)> {
    let (cpu, wall) = crate::cpu_time::time_repeated(repeats, op)?;
    Ok((cpu * 1e3, wall * 1e3))
}
