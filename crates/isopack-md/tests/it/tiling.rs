//! The tiled benchmark workload: k³ copies of a packing are the same
//! packing at k³ times the size (every contact where its branch says, the
//! same pressure and contact count per bead).

use glam::DVec3;
use isopack_core::{Cell, Packing};
use isopack_md::{dense_frictional_workload, tiled_packing, CellControl, Md, MdParams};
use isopack_simd::Simd;

#[test]
fn tiled_copies_keep_every_contact_and_the_pressure() {
    let base = dense_frictional_workload(300, 2).expect("workload");
    let tiled = tiled_packing(&base, 2);
    assert_eq!(tiled.n(), 8 * base.n());
    assert_eq!(tiled.contacts.len(), 8 * base.contacts.len());
    assert!((tiled.solid_fraction() - base.solid_fraction()).abs() < 1e-12);
    for c in &tiled.contacts {
        let (si, sj) = (tiled.beads.s[c.i as usize], tiled.beads.s[c.j as usize]);
        let nearest = tiled.cell.separation(si, sj);
        assert!(c.i < c.j, "{} {}", c.i, c.j);
        assert!(
            (nearest - c.branch).length() < 1e-9,
            "{nearest} {}",
            c.branch
        );
    }
    tiled.validate().expect("a valid packing");
    let pressure = |packing| {
        let md = Md::new(packing, MdParams::new(base.material)).expect("engine");
        let obs = md.observe();
        (obs.pressure_elastic, obs.contacts as f64 / md.n() as f64)
    };
    let (p_base, z_base) = pressure(base.clone());
    let (p_tiled, z_tiled) = pressure(tiled);
    assert!(
        (p_tiled - p_base).abs() < 1e-9 * p_base,
        "{p_tiled} {p_base}"
    );
    assert_eq!(z_tiled, z_base);
}

/// 4³ copies of a 300-bead packing hold 19 200 beads: past the size from
/// which the contact loop requests its partner beads' memory ahead of their
/// batch (16 000 beads), which the 300-bead packing is below. Each copy
/// must move as the packing it copies, at every instruction level: the
/// requests change no force.
#[test]
fn tiled_copies_move_as_the_packing_they_copy() {
    let base = dense_frictional_workload(300, 2).expect("workload");
    let k = 4;
    let tiled = tiled_packing(&base, k);
    let copy_of = originals(&base, &tiled, k);
    let run = |packing: Packing, simd: Simd| {
        let mut md = Md::new(packing, MdParams::new(base.material)).expect("engine");
        md.set_simd(simd);
        // A fixed cell: the stress control's generalised mass grows with n
        // faster than the lengths' driving force, so a tiled cell would
        // strain at another rate than the cell it tiles.
        md.set_cell_control(CellControl::Fixed).expect("fixed cell");
        for _ in 0..50 {
            md.step().expect("step");
        }
        md.packing()
    };
    for simd in Simd::each_available() {
        let (one, copies) = (run(base.clone(), simd), run(tiled.clone(), simd));
        let worst = (copies.beads.s.iter().zip(&copy_of))
            .map(|(s, &(b, o))| {
                let expected = (Cell::wrap(one.beads.s[b]) + o) / k as f64;
                copies.cell.separation(*s, expected).length()
            })
            .fold(0.0, f64::max);
        assert!(worst < 1e-9, "{simd:?}: a copy's bead {worst} away");
        let (p_one, p_copies) = (one_pressure(one), one_pressure(copies));
        assert!(
            (p_copies - p_one).abs() < 1e-9 * p_one,
            "{p_copies} {p_one}"
        );
    }
}

/// For each bead of `tiled`, the bead of `base` it copies and its copy's
/// offset in base cells, found by position (the tiling renumbers beads in
/// spatial order).
fn originals(base: &Packing, tiled: &Packing, k: usize) -> Vec<(usize, DVec3)> {
    let k = k as f64;
    (tiled.beads.s.iter())
        .map(|s| {
            let scaled = Cell::wrap(*s) * k;
            let gap = |b: &DVec3| {
                let d = scaled - Cell::wrap(*b);
                (d - d.round()).length()
            };
            let (b, s_b) = (base.beads.s.iter().enumerate())
                .min_by(|x, y| gap(x.1).total_cmp(&gap(y.1)))
                .expect("beads");
            assert!(gap(s_b) < 1e-12, "bead at {s} copies none");
            (b, (scaled - Cell::wrap(*s_b)).round())
        })
        .collect()
}

/// The elastic pressure of a packing, through a fresh engine.
fn one_pressure(packing: Packing) -> f64 {
    let material = packing.material;
    let md = Md::new(packing, MdParams::new(material)).expect("engine");
    md.observe().pressure_elastic
}
