//! VTK XML PolyData (`.vtp`, ParaView): beads as points with a radius,
//! contacts as line cells with their normal force and ‖T‖. ASCII.

use std::fmt::Write as _;
use std::path::Path;

use isopack_core::{DVec3, Packing};

use crate::atomic::write_export;
use crate::lammps::push_num;
use crate::IoError;

/// Writes `packing` as a `.vtp` file, atomically.
///
/// Points: the n bead centres `r = L·s` (in a), then for each contact k the
/// two images of its contact point, `r_i + b/2` and `r_j − b/2` (b the
/// branch vector, nearest image). Each contact is two line cells, bead i →
/// its contact point and bead j → the other image, so a contact across the
/// periodic boundary is drawn at both beads and never across the cell.
/// Point data: `radius` (a/2 for beads, 0 for contact points: glyphs scaled
/// by it show beads only). Cell data, per half-contact: `normal_force` (N,
/// in a²P), `tangential_norm` (‖T‖, in a²P), `contact` (index of the
/// contact in the packing). Field data: `cell_lengths` (L1, L2, L3).
pub fn write_vtp(path: impl AsRef<Path>, packing: &Packing) -> Result<(), IoError> {
    write_export(path.as_ref(), packing, |p| polydata(p).into_bytes())
}

fn polydata(packing: &Packing) -> String {
    let n = packing.n();
    let contacts = &packing.contacts;
    let nc = contacts.len();
    let centre = |b: u32| packing.cell.to_real(packing.beads.s[b as usize]);
    let mut points: Vec<DVec3> = (0..n as u32).map(centre).collect();
    for c in contacts {
        points.push(centre(c.i) + 0.5 * c.branch);
        points.push(centre(c.j) - 0.5 * c.branch);
    }
    let mut radius = vec![0.5; n];
    radius.resize(points.len(), 0.0);
    let mut connectivity = Vec::with_capacity(4 * nc);
    for (k, c) in contacts.iter().enumerate() {
        let p = (n + 2 * k) as u64;
        connectivity.extend([u64::from(c.i), p, u64::from(c.j), p + 1]);
    }
    let offsets: Vec<u64> = (1..=2 * nc as u64).map(|k| 2 * k).collect();
    let twice = |f: &dyn Fn(usize) -> f64| -> Vec<f64> { (0..2 * nc).map(|h| f(h / 2)).collect() };
    let normal = twice(&|k| contacts[k].normal_force);
    let tangential = twice(&|k| contacts[k].tangential.length());
    let index: Vec<u64> = (0..2 * nc as u64).map(|h| h / 2).collect();

    let mut x = String::new();
    x.push_str("<?xml version=\"1.0\"?>\n");
    x.push_str("<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<PolyData>\n");
    x.push_str("<FieldData>\n");
    array(
        &mut x,
        "Float64",
        "cell_lengths",
        1,
        &packing.cell.lengths().to_array(),
    );
    x.push_str("</FieldData>\n");
    let _ = writeln!(
        x,
        "<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"{}\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">",
        points.len(),
        2 * nc
    );
    x.push_str("<PointData Scalars=\"radius\">\n");
    array(&mut x, "Float64", "radius", 1, &radius);
    x.push_str("</PointData>\n<CellData Scalars=\"normal_force\">\n");
    array(&mut x, "Float64", "normal_force", 1, &normal);
    array(&mut x, "Float64", "tangential_norm", 1, &tangential);
    array(&mut x, "Int64", "contact", 1, &index);
    x.push_str("</CellData>\n<Points>\n");
    let flat: Vec<f64> = points.iter().flat_map(|p| p.to_array()).collect();
    array(&mut x, "Float64", "Points", 3, &flat);
    x.push_str("</Points>\n<Lines>\n");
    array(&mut x, "Int64", "connectivity", 1, &connectivity);
    array(&mut x, "Int64", "offsets", 1, &offsets);
    x.push_str("</Lines>\n</Piece>\n</PolyData>\n</VTKFile>\n");
    x
}

/// A value of a `DataArray`, written after a separator.
trait Value: Copy {
    fn push(self, x: &mut String);
}

impl Value for f64 {
    fn push(self, x: &mut String) {
        push_num(x, self);
    }
}

impl Value for u64 {
    fn push(self, x: &mut String) {
        let _ = write!(x, " {self}");
    }
}

/// One ASCII `DataArray`; floats in shortest round-trip notation.
fn array<T: Value>(x: &mut String, kind: &str, name: &str, components: u32, values: &[T]) {
    let _ = write!(
        x,
        "<DataArray type=\"{kind}\" Name=\"{name}\" NumberOfComponents=\"{components}\" format=\"ascii\">"
    );
    for (k, v) in values.iter().enumerate() {
        if k % 12 == 0 {
            x.push('\n');
        }
        v.push(x);
    }
    x.push_str("\n</DataArray>\n");
}
