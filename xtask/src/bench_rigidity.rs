//! `cargo xtask bench rigidity`: assembly of K(1) and the floppy-mode check
//! (symbolic + numeric sparse Cholesky) on the seeded synthetic backbone of
//! `isopack_rigidity::diluted_fcc`: n = 4000 beads, frictional z ≈ 4.6
//! (Nc = 9200, Nf = 24003, every bead keeping ≥ 4 contacts) and
//! frictionless z ≈ 6.5 (≥ 5 contacts), one thread. Both are rigid.
//!
//! `assemble_ms` times `constitutive_stiffness`; `check_ms` a fresh
//! checker's `check` (assembly, springs, AMD + symbolic, numeric);
//! `cholesky_ms` is their difference. Each is the on-CPU time of the calling
//! thread per call (faer runs sequentially on it), averaged over the
//! repetitions, so that the other jobs of this shared machine do not count;
//! the fastest wall time is printed beside it (`*_wall_ms`).

use isopack_core::{Friction, Material};
use isopack_rigidity::{
    constitutive_stiffness, diluted_fcc, ContactModel, DilutedFcc, Network, RigidityChecker,
};

const SEED: u64 = 2007;
const REPEATS: usize = 7;

/// Runs the benchmark and prints one JSON object per line.
pub fn run() -> anyhow::Result<()> {
    for (model, target_z, min_contacts) in [
        (ContactModel::Frictional, 4.6, 4),
        (ContactModel::Frictionless, 6.5, 5),
    ] {
        let friction = match model {
            ContactModel::Frictional => Friction::Coulomb(0.3),
            ContactModel::Frictionless => Friction::None,
        };
        let material = Material::from_kappa(181000.0, 0.3, friction, 0.98)?;
        let spec = DilutedFcc {
            k: 10,
            target_z,
            min_contacts,
            jitter: 1e-3,
            seed: SEED,
        };
        let packing = diluted_fcc(&spec, material)?;
        let net = Network::backbone(&packing, &vec![true; packing.n()])?;
        let (assemble, assemble_wall) = time_ms(|| {
            std::hint::black_box(constitutive_stiffness(&net));
            Ok(())
        })?;
        let mut report = None;
        let (check, check_wall) = time_ms(|| {
            report = Some(RigidityChecker::default().check(&net)?);
            Ok(())
        })?;
        let report = report.expect("timed at least once");
        crate::stdout::line(format_args!(
            "{{\"assemble_ms\":{assemble:.2},\"assemble_wall_ms\":{assemble_wall:.2},\"check_ms\":{check:.1},\"check_wall_ms\":{check_wall:.1},\"cholesky_ms\":{:.1},\"model\":\"{model:?}\",\"n\":{},\"name\":\"rigidity.check\",\"nc\":{},\"nf\":{},\"nnz_l\":{},\"ordering\":\"{}\",\"rigid\":{},\"seed\":{SEED},\"threads\":1}}",
            check - assemble,
            packing.n(),
            net.contacts(),
            net.dofs(),
            report.nnz_l,
            report.ordering,
            report.is_rigid(),
        ))?;
    }
    Ok(())
}

/// On-CPU time per call and fastest wall time of `op`, in milliseconds.
fn time_ms(op: impl FnMut() -> anyhow::Result<()>) -> anyhow::Result<(f64, f64)> {
    let (cpu, wall) = crate::cpu_time::time_repeated(REPEATS, op)?;
    Ok((cpu * 1e3, wall * 1e3))
}
