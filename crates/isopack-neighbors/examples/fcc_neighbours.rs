//! A Verlet list of an FCC crystal, as a downstream user would build one:
//! every bead has its 12 nearest neighbours within cutoff + skin, so the
//! half list holds 6n pairs; the list is checked against the brute-force
//! O(n²) search, and shrinking the box uses up its skin margin (the list
//! is valid, with no rebuild, while the margin is positive).
//!
//! `cargo run --release -p isopack-neighbors --example fcc_neighbours`

use isopack_core::fcc;
use isopack_neighbors::VerletList;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // n = 4·6³ = 864 beads at Φ = 0.70: neighbours 1.019 a apart, the next
    // shell at 1.44 a, beyond cutoff + skin = 1.1 a.
    let (mut cell, s) = fcc(6, 1.0, 0.70)?;
    let mut list = VerletList::new(1.0, 0.1)?;
    list.build(&cell, &s)?;
    let n = s.len();
    println!("{n} beads: {} pairs (6n = {})", list.pairs().len(), 6 * n);

    let reach = list.cutoff() + list.skin();
    let brute = (0..n)
        .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
        .filter(|&(i, j)| cell.separation(s[i], s[j]).length() < reach)
        .count();
    println!("brute force: {brute} pairs within {reach} a");

    // Shrink the box 1% at a time: the affine motion eats the skin.
    for step in 1..=5 {
        cell.set_lengths(cell.lengths() * 0.99)?;
        println!(
            "box × 0.99^{step}: list valid = {}, displacement margin {:.4} a",
            list.is_valid(&cell, &s),
            list.displacement_margin(&cell, &s)
        );
    }
    Ok(())
}
