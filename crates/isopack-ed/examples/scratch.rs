//! scratch
#![allow(unsafe_code)]
use isopack_ed::*;
fn cpu() -> f64 { std::fs::read_to_string("/proc/thread-self/schedstat").unwrap().split_whitespace().next().unwrap().parse::<f64>().unwrap() * 1e-9 }
fn main() {
    let th = Thermal { temperature: 1.0, seed: 1 };
    for phi in [0.45, 0.6] {
        let mut hs = HardSpheres::fcc(10, phi, th).unwrap();
        if phi < 0.5 { hs.melt(&MeltParams::default()).unwrap(); }
        hs.run_collisions_per_bead(20.0).unwrap();
        let mut tot = [0.0f64; 2];
        for rep in 0..12 {
            let var = (rep % 2) as u8;
            unsafe { VARIANT = var; }
            let t0 = cpu();
            let r = hs.run_collisions_per_bead(100.0).unwrap();
            tot[var as usize] += cpu() - t0;
            let _ = r;
        }
        let c = 6.0 * 200000.0;
        println!("phi {phi}: variant0 {:.3e}/cpu-s variant1 {:.3e}/cpu-s", c / tot[0], c / tot[1]);
    }
}
