//! A rigidity check as a downstream user would run one: an FCC crystal of
//! 500 frictional beads with contacts removed at random down to a target
//! coordination z, each network checked for floppy modes (Sec. II C). The
//! counting of eq. 19 says a frictional network needs z ≳ 4 (3 equations
//! per contact, 6 unknowns per bead): the dense ones are rigid, with their
//! degree of force indeterminacy h, and z* − 4 close to 4 h/N*_f (eq. 34),
//! the sparse ones floppy.
//!
//! `cargo run --release -p isopack-rigidity --example dilution`

use isopack_core::{Friction, Material};
use isopack_rigidity::{diluted_fcc, CheckParams, DilutedFcc, Network, RigidityChecker};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let glass = Material::from_kappa(39_000.0, 0.3, Friction::Coulomb(0.3), 0.98)?;
    let mut checker = RigidityChecker::new(CheckParams::default())?;
    for target_z in [8.0, 6.0, 4.6, 4.2, 3.6] {
        let spec = DilutedFcc {
            k: 5,
            target_z,
            min_contacts: 3,
            jitter: 0.01,
            seed: 1,
        };
        let packing = diluted_fcc(&spec, glass)?;
        let everyone = vec![true; packing.n()];
        let net = Network::backbone(&packing, &everyone)?;
        let report = checker.check(&net)?;
        let z = 2.0 * net.contacts() as f64 / net.free_beads() as f64;
        match report.indeterminacy(&net) {
            Some(c) => println!(
                "z = {z:.2}: rigid, k = {}, h = {}, h/N*_f = {:.3}, eq. 34 estimate {:.3}",
                c.mechanisms,
                c.self_stresses,
                c.h_per_dof(),
                c.h_per_dof_eq34()
            ),
            None => println!("z = {z:.2}: floppy"),
        }
    }
    Ok(())
}
