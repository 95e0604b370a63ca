use isopack_core::{Friction, Material};
use isopack_md::{random_loose_packing, Equilibrium, Md, MdParams};
use isopack_rigidity::*;
use std::time::Instant;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args[1].parse().unwrap();
    let mu: f64 = args[2].parse().unwrap();
    let friction = Friction::from_mu(mu).unwrap();
    let material = Material::from_kappa(39000.0, 0.3, friction, 0.98).unwrap();
    let gas = random_loose_packing(n, 0.3, 1, material).unwrap();
    let mut md = Md::new(gas, MdParams::new(material)).unwrap();
    let t = Instant::now();
    let rep = md
        .run(&Equilibrium::paper(), 2000.0, &mut |o| {
            if (o.time as u64) % 50 == 0 {
                eprintln!(
                    "t={:.1} phi={:.4} z={} {:?}",
                    o.time, o.solid_fraction, o.contacts, o.state
                )
            }
        })
        .unwrap();
    eprintln!("{:?} in {:.1}s", rep.outcome, t.elapsed().as_secs_f64());
    let p = md.packing();
    let min = if friction.is_frictional() { 2 } else { 4 };
    let mut keep = vec![true; p.n()];
    loop {
        let mut count = vec![0; p.n()];
        for c in &p.contacts {
            if keep[c.i as usize] && keep[c.j as usize] && c.normal_force > 0.0 {
                count[c.i as usize] += 1;
                count[c.j as usize] += 1;
            }
        }
        let mut changed = false;
        for b in 0..p.n() {
            if keep[b] && count[b] < min {
                keep[b] = false;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    let net = Network::backbone(&p, &keep).unwrap();
    let r = RigidityChecker::default().check(&net).unwrap();
    eprintln!(
        "backbone {} contacts {} {:?} k={:?} h={:?} rolls={}",
        net.free_beads(),
        net.contacts(),
        r.verdict,
        r.mechanisms(),
        r.self_stresses(),
        r.impeded_rollings.len()
    );
    let res = equilibrium_residual(&net, glam::DVec3::ONE);
    eprintln!(
        "residual max force {:?} torque {:?} stress err {:e}",
        res.max_force(),
        res.max_torque(),
        res.stress_error()
    );
}
