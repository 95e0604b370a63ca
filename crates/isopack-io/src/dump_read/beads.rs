//! Beads from the rows of a `dump custom`: ids, positions in any of LAMMPS'
//! four spellings, equal diameters, optional velocities, spins, forces and
//! torques, all scaled to isopack's reduced units.

use isopack_core::{Beads, Cell, DVec3, ParamError};

use super::frame::Frame;
use super::{DumpError, DumpProblem};

/// Position columns LAMMPS writes, in the order they are looked for: real
/// wrapped, real unwrapped, scaled wrapped, scaled unwrapped.
const POSITIONS: [([&str; 3], bool); 4] = [
    (["x", "y", "z"], false),
    (["xu", "yu", "zu"], false),
    (["xs", "ys", "zs"], true),
    (["xsu", "ysu", "zsu"], true),
];

/// The beads of a dump, sorted by id, and the scales that made them reduced.
pub(crate) struct BeadTable {
    /// Bead ids in increasing order; bead `k` of the packing has `ids[k]`.
    pub ids: Vec<u64>,
    /// The cell, in bead diameters.
    pub cell: Cell,
    /// Bead state in reduced units.
    pub beads: Beads,
    /// The bead diameter in the dump's length unit.
    pub diameter: f64,
}

impl BeadTable {
    /// Reads the beads of `frame`; forces are divided by `pressure · a²`,
    /// torques by `pressure · a³`, lengths and velocities by `a`.
    pub fn read(frame: &Frame, pressure: f64) -> Result<Self, DumpError> {
        ParamError::positive("pressure", pressure)
            .map_err(|e| DumpError::file(frame.path, e.into()))?;
        let id_col = frame
            .column("id")
            .ok_or_else(|| DumpError::file(frame.path, DumpProblem::MissingColumn("`id`")))?;
        let order = sorted_rows(frame, id_col)?;
        let diameter = diameter(frame)?;
        let lengths = DVec3::from_array(frame.bounds.map(|[lo, hi]| hi - lo));
        let cell =
            Cell::new(lengths / diameter).map_err(|e| DumpError::file(frame.path, e.into()))?;
        let s = positions(frame, &order, lengths)?;
        let mut beads = Beads::at_rest(s);
        let optional = |names: [&str; 3], scale: f64| {
            vector_column(frame, &order, names).map(|v| v.into_iter().map(|x| x * scale).collect())
        };
        let force_scale = 1.0 / (pressure * diameter * diameter);
        if let Some(v) = optional(["vx", "vy", "vz"], 1.0 / diameter) {
            beads.vel = v;
        }
        if let Some(v) = optional(["omegax", "omegay", "omegaz"], 1.0) {
            beads.omega = v;
        }
        if let Some(v) = optional(["fx", "fy", "fz"], force_scale) {
            beads.force = v;
        }
        if let Some(v) = optional(["tqx", "tqy", "tqz"], force_scale / diameter) {
            beads.torque = v;
        }
        let ids = order.iter().map(|&(id, _)| id).collect();
        Ok(BeadTable {
            ids,
            cell,
            beads,
            diameter,
        })
    }

    /// Packing index of bead `id`.
    pub fn index(&self, id: u64) -> Option<u32> {
        self.ids.binary_search(&id).ok().map(|k| k as u32)
    }
}

/// (id, row) sorted by id; a repeated id is an error naming both lines.
fn sorted_rows(frame: &Frame, id_col: usize) -> Result<Vec<(u64, usize)>, DumpError> {
    let mut order: Vec<(u64, usize)> = (0..frame.len())
        .map(|row| frame.id(row, id_col).map(|id| (id, row)))
        .collect::<Result<_, _>>()?;
    order.sort_unstable();
    if let Some(w) = order.windows(2).find(|w| w[0].0 == w[1].0) {
        let problem = DumpProblem::DuplicateId {
            id: w[1].0,
            first: frame.line(w[0].1),
        };
        return Err(frame.error(w[1].1, Some(id_col), problem));
    }
    Ok(order)
}

/// The common diameter from `radius` or `diameter`; beads must be equal to
/// within 1e-6 relative (the precision of LAMMPS' default `%g`).
fn diameter(frame: &Frame) -> Result<f64, DumpError> {
    if frame.len() == 0 {
        return Err(DumpError::file(frame.path, DumpProblem::NoBeads));
    }
    let (col, factor) = match (frame.column("radius"), frame.column("diameter")) {
        (Some(c), _) => (c, 2.0),
        (None, Some(c)) => (c, 1.0),
        (None, None) => {
            let problem = DumpProblem::MissingColumn("`radius` or `diameter`");
            return Err(DumpError::file(frame.path, problem));
        }
    };
    let first = factor * frame.value(0, col);
    if first <= 0.0 {
        return Err(frame.error(0, Some(col), DumpProblem::BadDiameter(first)));
    }
    for row in 1..frame.len() {
        let d = factor * frame.value(row, col);
        if (d - first).abs() > 1e-6 * first {
            let problem = DumpProblem::Polydisperse {
                found: d,
                first,
                first_line: frame.line(0),
            };
            return Err(frame.error(row, Some(col), problem));
        }
    }
    Ok(first)
}

/// Fractional positions in `[0, 1)³` from the first position columns found.
fn positions(
    frame: &Frame,
    order: &[(u64, usize)],
    lengths: DVec3,
) -> Result<Vec<DVec3>, DumpError> {
    let (names, scaled) = POSITIONS
        .iter()
        .find(|(names, _)| names.iter().all(|n| frame.column(n).is_some()))
        .ok_or_else(|| {
            DumpError::file(
                frame.path,
                DumpProblem::MissingColumn(
                    "position (`x y z`, `xu yu zu`, `xs ys zs` or `xsu ysu zsu`)",
                ),
            )
        })?;
    let lo = DVec3::from_array(frame.bounds.map(|[lo, _]| lo));
    let raw = vector_column(frame, order, *names).unwrap_or_default();
    Ok(raw
        .into_iter()
        .map(|r| Cell::wrap(if *scaled { r } else { (r - lo) / lengths }))
        .collect())
}

/// The three columns `names` in id order, when all three are present.
fn vector_column(frame: &Frame, order: &[(u64, usize)], names: [&str; 3]) -> Option<Vec<DVec3>> {
    let cols = [
        frame.column(names[0])?,
        frame.column(names[1])?,
        frame.column(names[2])?,
    ];
    Some(
        order
            .iter()
            .map(|&(_, row)| DVec3::from_array(cols.map(|c| frame.value(row, c))))
            .collect(),
    )
}
