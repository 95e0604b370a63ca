//! Eqs. 15–16 on a compressed FCC crystal, whose equilibrium is exact by
//! symmetry: zero net force and moment on every bead, and a virial with the
//! closed form Σ_c N r n_α² = 2nNr.

use glam::DVec3;
use isopack_rigidity::equilibrium_residual;

use crate::common::{fcc_packing, sphere_on_fixed, whole};

#[test]
fn compressed_fcc_is_in_equilibrium_under_its_own_pressure() {
    for frictional in [false, true] {
        let p = fcc_packing(2, 0.7405 * 1.004, frictional);
        let c = p.contacts[0];
        let (force, r) = (c.normal_force, c.branch.length());
        let n = p.n() as f64;
        // Closed form: 6n contacts, each n_α² averaging 1/3 over the six
        // FCC directions.
        let virial = 2.0 * n * force * r;
        let pressure = virial / p.cell.volume();
        let res = equilibrium_residual(&whole(&p), DVec3::splat(pressure));
        let (_, max_force) = res.max_force().unwrap();
        assert!(max_force < 1e-12 * force, "net force {max_force}");
        let (_, max_torque) = res.max_torque().unwrap();
        assert!(max_torque < 1e-12 * force);
        assert!(
            res.stress_error() < 1e-12,
            "stress error {}",
            res.stress_error()
        );
        assert!((res.virial - DVec3::splat(virial)).abs().max_element() < 1e-12 * virial);
    }
}

#[test]
fn residual_names_the_unbalanced_bead() {
    // A free sphere pushed by one fixed neighbour along x is not in
    // equilibrium: its net force is −N x̂ (the neighbour pushes it away).
    let (p, net) = sphere_on_fixed(&[DVec3::X], 1e-3, true);
    let res = equilibrium_residual(&net, DVec3::ZERO);
    let (bead, value) = res.max_force().unwrap();
    assert_eq!(bead, 0);
    let n = p.contacts[0].normal_force;
    assert!((value - n).abs() < 1e-12 * n);
    assert!((res.force[0] + n * DVec3::X).length() < 1e-12 * n);
}
