//! Bad input gives typed errors naming the problem.

use glam::DVec3;
use isopack_core::Cell;
use isopack_ed::{EdError, HardSpheres, LsParams, MeltParams, Thermal};

use crate::common::fcc_start;

fn cell() -> Cell {
    Cell::cubic(10.0).unwrap()
}

const THERMAL: Thermal = Thermal {
    temperature: 1.0,
    seed: 1,
};

#[test]
fn overlapping_start_is_rejected() {
    let s = [DVec3::splat(0.5), DVec3::new(0.55, 0.5, 0.5)];
    let err = HardSpheres::with_maxwell_velocities(cell(), &s, 1.0, THERMAL).unwrap_err();
    assert!(matches!(err, EdError::Overlap { i: 0, j: 1, .. }), "{err}");
}

#[test]
fn non_finite_input_names_the_bead() {
    let s = [DVec3::splat(0.1), DVec3::new(f64::NAN, 0.5, 0.5)];
    let err = HardSpheres::with_maxwell_velocities(cell(), &s, 1.0, THERMAL).unwrap_err();
    assert_eq!(
        err,
        EdError::NonFinite {
            bead: 1,
            field: "position"
        }
    );
    let s = [DVec3::splat(0.1), DVec3::splat(0.5)];
    let v = [DVec3::ZERO, DVec3::new(0.0, f64::INFINITY, 0.0)];
    let err = HardSpheres::new(cell(), &s, &v, 1.0).unwrap_err();
    assert_eq!(
        err,
        EdError::NonFinite {
            bead: 1,
            field: "velocity"
        }
    );
}

#[test]
fn bad_sizes_and_parameters_are_rejected() {
    let s = [DVec3::splat(0.1), DVec3::splat(0.5)];
    assert!(matches!(
        HardSpheres::new(cell(), &s[..1], &[DVec3::ZERO], 1.0),
        Err(EdError::TooFewBeads { n: 1 })
    ));
    assert!(matches!(
        HardSpheres::new(cell(), &s, &[DVec3::ZERO], 1.0),
        Err(EdError::LengthMismatch { .. })
    ));
    let err = HardSpheres::new(cell(), &s, &[DVec3::ZERO; 2], f64::NAN).unwrap_err();
    assert!(
        matches!(err, EdError::Param(ref p) if p.field == "diameter"),
        "{err}"
    );
    let hot = Thermal {
        temperature: -1.0,
        seed: 1,
    };
    let err = HardSpheres::with_maxwell_velocities(cell(), &s, 1.0, hot).unwrap_err();
    assert!(
        matches!(err, EdError::Param(ref p) if p.field == "temperature"),
        "{err}"
    );
    let err = HardSpheres::new(Cell::cubic(3.0).unwrap(), &s, &[DVec3::ZERO; 2], 1.0).unwrap_err();
    assert!(matches!(err, EdError::CellTooSmall { .. }), "{err}");
}

#[test]
fn ls_target_out_of_range_is_rejected() {
    let mut hs = fcc_start(3, 0.45, 2);
    for target in [0.40, 0.75, f64::NAN] {
        let params = LsParams {
            target_solid_fraction: target,
            ..LsParams::default()
        };
        let err = hs.ls_compress(&params).unwrap_err();
        assert!(
            matches!(err, EdError::Param(ref p) if p.field == "target_solid_fraction"),
            "{err}"
        );
    }
}

#[test]
fn melting_needs_an_fcc_size() {
    let s: Vec<DVec3> = (0..10)
        .map(|i| DVec3::new(0.1 * i as f64, 0.5, 0.5))
        .collect();
    let mut hs = HardSpheres::with_maxwell_velocities(cell(), &s, 0.5, THERMAL).unwrap();
    let err = hs.melt(&MeltParams::default()).unwrap_err();
    assert!(matches!(err, EdError::NotFcc { n: 10, .. }), "{err}");
}

#[test]
fn beads_at_rest_report_no_events() {
    let s = [DVec3::splat(0.1), DVec3::splat(0.5)];
    let mut hs = HardSpheres::new(cell(), &s, &[DVec3::ZERO; 2], 1.0).unwrap();
    assert!(matches!(
        hs.run_collisions_per_bead(1.0),
        Err(EdError::NoEvents { .. })
    ));
}
