//! The tiled benchmark workload: k³ copies of a packing are the same
//! packing at k³ times the size (every contact where its branch says, the
//! same pressure and contact count per bead).

use isopack_md::{dense_frictional_workload, tiled_packing, Md, MdParams};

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
