//! Temporary profiling driver.
use isopack_core::{Friction, Material};
use isopack_md::{compressed_random_packing, Md, MdParams};
use std::time::Instant;
fn cpu() -> f64 { std::fs::read_to_string("/proc/thread-self/schedstat").unwrap().split_whitespace().next().unwrap().parse::<f64>().unwrap() * 1e-9 }
fn main() {
    if std::env::args().nth(1).as_deref() == Some("law") { law_only(); fast_only(); return; }
    let n: usize = std::env::args().nth(1).map_or(1000, |a| a.parse().unwrap());
    let material = Material::from_kappa(39000.0, 0.3, Friction::Coulomb(0.3), 0.98).unwrap();
    let t0 = Instant::now();
    let packing = compressed_random_packing(n, 1, material, 20.0).unwrap();
    eprintln!("setup {:?} phi {} z {}", t0.elapsed(), packing.solid_fraction(), 2.0 * packing.contacts.len() as f64 / n as f64);
    let packing = if std::env::var("SORT").is_ok() {
        let perm = isopack_neighbors::spatial_order(&packing.cell, &packing.beads.s);
        let mut p = packing.clone();
        let b = &packing.beads;
        p.beads.s = perm.iter().map(|&o| b.s[o as usize]).collect();
        p.beads.vel = perm.iter().map(|&o| b.vel[o as usize]).collect();
        p.beads.omega = perm.iter().map(|&o| b.omega[o as usize]).collect();
        p.contacts.clear();
        p
    } else { let mut p = packing; p.contacts.clear(); p };
    let mut md = Md::new(packing, MdParams::new(material)).unwrap();
    let steps = 5000;
    let t0 = Instant::now();
    let c0 = cpu();
    for _ in 0..steps { md.step().unwrap(); }
    let el = t0.elapsed().as_secs_f64();
    eprintln!("ns/particle-step {} cpu {}", el * 1e9 / (steps * n) as f64, (cpu() - c0) * 1e9 / (steps * n) as f64);
}
#[allow(dead_code)]
pub fn law_only() {
    use isopack_contact::{ContactHistory, ContactKinematics, HertzMindlin};
    use isopack_core::DVec3;
    let material = Material::from_kappa(39000.0, 0.3, Friction::Coulomb(0.3), 0.98).unwrap();
    let law = HertzMindlin::new(&material);
    let m = 4096;
    let mut hist: Vec<ContactHistory> = (0..m).map(|k| ContactHistory { tangential: DVec3::new(0.0, 1e-2 * (k % 7) as f64, 0.0), normal: DVec3::X, overlap: 1e-4 }).collect();
    let kin: Vec<ContactKinematics> = (0..m).map(|k| { let a = 1e-5 * k as f64; ContactKinematics { normal: DVec3::new(1.0, a, -a).normalize(), overlap: 1e-4 * (1.0 + 1e-3 * (k % 5) as f64), overlap_rate: 1e-4, slip: DVec3::new(0.0, 1e-9, 2e-9), pivot_angle: 1e-6 } }).collect();
    let reps = 2000;
    let t0 = Instant::now();
    let c0 = cpu();
    let mut acc = 0.0;
    for _ in 0..reps { for (k, h) in kin.iter().zip(hist.iter_mut()) { acc += law.update(k, h).normal; } }
    let el = t0.elapsed().as_secs_f64();
    eprintln!("ns per update {} cpu {} ({acc})", el * 1e9 / (reps * m) as f64, (cpu() - c0) * 1e9 / (reps * m) as f64);
}
#[allow(dead_code)]
mod fast {
    use isopack_contact::{ContactHistory, ContactKinematics};
    use isopack_core::DVec3;
    pub struct Law { pub e: f64, pub ratio: f64, pub mu: f64, pub zeta: f64 }
    impl Law {
        #[inline]
        pub fn update(&self, k: &ContactKinematics, hist: &mut ContactHistory) -> (f64, f64, DVec3) {
            let h = k.overlap;
            if h <= 0.0 { *hist = ContactHistory::new(k.normal); return (0.0, 0.0, DVec3::ZERO); }
            let sh = h.sqrt();
            let n_el = self.e / 3.0 * h * sh;
            let kn = self.e / 2.0 * sh;
            let mut t = hist.tangential;
            let mag2 = t.length_squared();
            if mag2 > 0.0 {
                let n_old = hist.normal; let n_new = k.normal;
                let axis = n_old.cross(n_new); let c = n_old.dot(n_new);
                if c > -1.0 + 1e-12 { t = t * c + axis.cross(t) + axis * (axis.dot(t) / (1.0 + c)); }
                let th = k.pivot_angle;
                let (sin, cos) = if th.abs() < 1e-3 { let t2 = th * th; (th * (1.0 - t2 / 6.0), 1.0 - 0.5 * t2 * (1.0 - t2 / 12.0)) } else { th.sin_cos() };
                t = t * cos + n_new.cross(t) * sin + n_new * (n_new.dot(t) * (1.0 - cos));
                t -= t.dot(n_new) * n_new;
                let len2 = t.length_squared();
                t = if len2 > 0.0 { t * (mag2 / len2).sqrt() } else { DVec3::ZERO };
                if h < hist.overlap { t *= (h / hist.overlap).sqrt(); }
            }
            let slip_t = k.slip - k.slip.dot(k.normal) * k.normal;
            t += self.ratio * kn * slip_t;
            let limit = self.mu * n_el;
            let m2 = t.length_squared();
            if m2 > limit * limit { t *= limit / m2.sqrt(); }
            *hist = ContactHistory { tangential: t, normal: k.normal, overlap: h };
            let visc = self.zeta * (2.0 * kn).sqrt() * k.overlap_rate;
            let total = n_el + visc;
            (if total < 0.0 { 0.0 } else { total }, n_el, t)
        }
    }
}
#[allow(dead_code)]
pub fn fast_only() {
    use isopack_contact::{ContactHistory, ContactKinematics};
    use isopack_core::DVec3;
    let e = 39000f64.powf(1.5);
    let law = fast::Law { e, ratio: 1.4 / 1.7, mu: 0.3, zeta: 0.98 };
    let m = 4096;
    let mut hist: Vec<ContactHistory> = (0..m).map(|k| ContactHistory { tangential: DVec3::new(0.0, 1e-2 * (k % 7) as f64, 0.0), normal: DVec3::X, overlap: 1e-4 }).collect();
    let kin: Vec<ContactKinematics> = (0..m).map(|k| { let a = 1e-5 * k as f64; ContactKinematics { normal: DVec3::new(1.0, a, -a).normalize(), overlap: 1e-4 * (1.0 + 1e-3 * (k % 5) as f64), overlap_rate: 1e-4, slip: DVec3::new(0.0, 1e-9, 2e-9), pivot_angle: 1e-6 } }).collect();
    let reps = 2000;
    let t0 = Instant::now();
    let c0 = cpu();
    let mut acc = 0.0;
    for _ in 0..reps { for (k, h) in kin.iter().zip(hist.iter_mut()) { acc += law.update(k, h).0; } }
    let el = t0.elapsed().as_secs_f64();
    eprintln!("ns per fast update {} cpu {} ({acc})", el * 1e9 / (reps * m) as f64, (cpu() - c0) * 1e9 / (reps * m) as f64);
}
