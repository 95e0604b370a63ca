//! Contacts from the rows of a `dump local`: isopack's own columns, or any
//! columns through a user-given mapping (`i=1,j=2,fx=3,fy=4,fz=5`), turned
//! into isopack's [`ContactRecord`]s (sorted, i < j, branch from the
//! positions, elastic normal force and tangential force exerted by i on j).

use std::fmt;
use std::str::FromStr;

use isopack_core::{ContactRecord, DVec3};

use super::beads::BeadTable;
use super::frame::Frame;
use super::{DumpError, DumpProblem};

/// Centre distance beyond which two beads of a contact are taken not to
/// touch, in bead diameters: loose, since LAMMPS' default `%g` keeps six
/// digits and a deflection is ~1/κ ~ 1e-5.
const TOUCH_TOLERANCE: f64 = 1e-2;

/// A quantity of a contact that a dump column can hold.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum ContactField {
    /// Id of the first bead.
    I,
    /// Id of the second bead.
    J,
    /// Normal force magnitude (repulsive positive), in force units.
    Fn,
    /// Tangential force exerted by `i` on `j`, x component.
    Tx,
    /// Tangential force, y component.
    Ty,
    /// Tangential force, z component.
    Tz,
    /// Total contact force on bead `i` exerted by `j` (the sign of LAMMPS'
    /// `compute pair/local fx fy fz`), x component.
    Fx,
    /// y component.
    Fy,
    /// z component.
    Fz,
}

impl ContactField {
    const ALL: [(ContactField, &'static str); 9] = [
        (ContactField::I, "i"),
        (ContactField::J, "j"),
        (ContactField::Fn, "fn"),
        (ContactField::Tx, "tx"),
        (ContactField::Ty, "ty"),
        (ContactField::Tz, "tz"),
        (ContactField::Fx, "fx"),
        (ContactField::Fy, "fy"),
        (ContactField::Fz, "fz"),
    ];

    fn name(self) -> &'static str {
        ContactField::ALL
            .iter()
            .find(|(f, _)| *f == self)
            .map_or("?", |(_, n)| n)
    }
}

/// Where a field is: a 1-based position on the `ITEM: ENTRIES` line, or a
/// column name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ColumnRef {
    /// 1-based position.
    Position(usize),
    /// Column name as in the header (`c_1[3]`, `v_fn`, ...).
    Name(String),
}

/// Which dump column holds which contact quantity. Empty: isopack's own
/// columns (`id1 id2 nx ny nz N Tx Ty Tz`). Parsed from
/// `i=1,j=2,fn=c_1[3],tx=4,ty=5,tz=6` or `i=1,j=2,fx=3,fy=4,fz=5`.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ContactColumns {
    fields: Vec<(ContactField, ColumnRef)>,
}

impl fmt::Display for ContactColumns {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (k, (field, col)) in self.fields.iter().enumerate() {
            let sep = if k == 0 { "" } else { "," };
            match col {
                ColumnRef::Position(p) => write!(f, "{sep}{}={p}", field.name())?,
                ColumnRef::Name(n) => write!(f, "{sep}{}={n}", field.name())?,
            }
        }
        Ok(())
    }
}

impl FromStr for ContactColumns {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        let mut fields: Vec<(ContactField, ColumnRef)> = Vec::new();
        for pair in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
            let (key, col) = pair
                .split_once('=')
                .ok_or_else(|| format!("`{pair}` is not `field=column`"))?;
            let key = key.trim().to_ascii_lowercase();
            let field = ContactField::ALL
                .iter()
                .find(|(_, n)| *n == key)
                .map(|(f, _)| *f)
                .ok_or_else(|| {
                    format!("unknown field `{key}` (known: i, j, fn, tx, ty, tz, fx, fy, fz)")
                })?;
            if fields.iter().any(|(f, _)| *f == field) {
                return Err(format!("field `{key}` is given twice"));
            }
            let col = col.trim();
            let col = match col.parse::<usize>() {
                Ok(0) => return Err(format!("`{pair}`: column positions start at 1")),
                Ok(p) => ColumnRef::Position(p),
                Err(_) if col.is_empty() => return Err(format!("`{pair}` names no column")),
                Err(_) => ColumnRef::Name(col.to_string()),
            };
            fields.push((field, col));
        }
        Ok(ContactColumns { fields })
    }
}

/// The mapping resolved against one file's columns.
struct Resolved {
    i: usize,
    j: usize,
    force: Force,
}

/// How the force of a contact is given.
enum Force {
    /// Normal magnitude and, optionally, the tangential vector on j by i.
    Split { fn_: usize, t: Option<[usize; 3]> },
    /// Total force vector on i by j.
    Total([usize; 3]),
}

impl ContactColumns {
    /// Whether no mapping was given (isopack's own columns).
    pub fn is_empty(&self) -> bool {
        self.fields.is_empty()
    }

    fn resolve(&self, frame: &Frame) -> Result<Resolved, DumpError> {
        let fail = |problem| DumpError::file(frame.path, problem);
        if self.is_empty() {
            let own = ["id1", "id2", "N", "Tx", "Ty", "Tz"].map(|n| frame.column(n));
            return match own {
                [Some(i), Some(j), Some(fn_), tx, ty, tz] => Ok(Resolved {
                    i,
                    j,
                    force: Force::Split {
                        fn_,
                        t: tx.zip(ty).zip(tz).map(|((x, y), z)| [x, y, z]),
                    },
                }),
                _ => Err(fail(DumpProblem::NeedMapping(frame.columns.join(" ")))),
            };
        }
        let find = |field: ContactField| -> Result<Option<usize>, DumpError> {
            let Some((_, col)) = self.fields.iter().find(|(f, _)| *f == field) else {
                return Ok(None);
            };
            let k = match col {
                ColumnRef::Position(p) => (*p <= frame.columns.len()).then(|| p - 1),
                ColumnRef::Name(n) => frame.column(n),
            };
            k.map(Some)
                .ok_or_else(|| fail(DumpProblem::UnknownColumn(col_text(col))))
        };
        let need = |field: ContactField| {
            find(field)?.ok_or_else(|| {
                fail(DumpProblem::Mapping(format!(
                    "no column for `{}`",
                    field.name()
                )))
            })
        };
        let triple = |fields: [ContactField; 3]| -> Result<Option<[usize; 3]>, DumpError> {
            let found = [find(fields[0])?, find(fields[1])?, find(fields[2])?];
            match found {
                [Some(x), Some(y), Some(z)] => Ok(Some([x, y, z])),
                [None, None, None] => Ok(None),
                _ => Err(fail(DumpProblem::Mapping(format!(
                    "give all three of {}, {}, {} or none",
                    fields[0].name(),
                    fields[1].name(),
                    fields[2].name()
                )))),
            }
        };
        let (i, j) = (need(ContactField::I)?, need(ContactField::J)?);
        let fn_ = find(ContactField::Fn)?;
        let t = triple([ContactField::Tx, ContactField::Ty, ContactField::Tz])?;
        let total = triple([ContactField::Fx, ContactField::Fy, ContactField::Fz])?;
        let force = match (fn_, total) {
            (Some(fn_), None) => Force::Split { fn_, t },
            (None, Some(f)) if t.is_none() => Force::Total(f),
            (None, None) => {
                return Err(fail(DumpProblem::Mapping(
                    "no force: give fn (and tx, ty, tz) or fx, fy, fz".into(),
                )))
            }
            _ => {
                return Err(fail(DumpProblem::Mapping(
                    "give either fn (with tx, ty, tz) or fx, fy, fz, not both".into(),
                )))
            }
        };
        Ok(Resolved { i, j, force })
    }
}

fn col_text(col: &ColumnRef) -> String {
    match col {
        ColumnRef::Position(p) => format!("column {p}"),
        ColumnRef::Name(n) => n.clone(),
    }
}

/// Reads the contacts of `frame` between the beads of `table`; forces are
/// divided by `force_unit` (P a² in the dump's units).
pub(crate) fn read_contacts(
    frame: &Frame,
    columns: &ContactColumns,
    table: &BeadTable,
    force_unit: f64,
) -> Result<Vec<ContactRecord>, DumpError> {
    let map = columns.resolve(frame)?;
    let mut out: Vec<(ContactRecord, usize)> = Vec::with_capacity(frame.len());
    for row in 0..frame.len() {
        out.push((contact(frame, row, &map, table, force_unit)?, row));
    }
    out.sort_by_key(|(c, _)| (c.i, c.j));
    if let Some(w) = out
        .windows(2)
        .find(|w| (w[0].0.i, w[0].0.j) == (w[1].0.i, w[1].0.j))
    {
        let problem = DumpProblem::DuplicateContact {
            i: table.ids[w[1].0.i as usize],
            j: table.ids[w[1].0.j as usize],
            first: frame.line(w[0].1),
        };
        return Err(frame.error(w[1].1, None, problem));
    }
    Ok(out.into_iter().map(|(c, _)| c).collect())
}

fn contact(
    frame: &Frame,
    row: usize,
    map: &Resolved,
    table: &BeadTable,
    force_unit: f64,
) -> Result<ContactRecord, DumpError> {
    let bead = |col: usize| -> Result<(u64, u32), DumpError> {
        let id = frame.id(row, col)?;
        let k = table
            .index(id)
            .ok_or_else(|| frame.error(row, Some(col), DumpProblem::UnknownId(id)))?;
        Ok((id, k))
    };
    let ((id_a, a), (id_b, b)) = (bead(map.i)?, bead(map.j)?);
    if a == b {
        return Err(frame.error(row, Some(map.j), DumpProblem::SelfContact(id_a)));
    }
    let s = &table.beads.s;
    let branch = table.cell.separation(s[a as usize], s[b as usize]);
    let distance = branch.length();
    if distance > 1.0 + TOUCH_TOLERANCE {
        let problem = DumpProblem::NotTouching {
            i: id_a,
            j: id_b,
            distance,
        };
        return Err(frame.error(row, None, problem));
    }
    let n = branch / distance;
    let value = |c: usize| frame.value(row, c) / force_unit;
    let vector = |c: [usize; 3]| DVec3::from_array(c.map(value));
    // Force exerted by a on b, split along the normal from a to b.
    let (normal_force, tangential) = match map.force {
        Force::Split { fn_, t } => (value(fn_), t.map_or(DVec3::ZERO, vector)),
        Force::Total(f) => {
            let on_b = -vector(f);
            let normal = on_b.dot(n);
            (normal, on_b - normal * n)
        }
    };
    // Swapping the roles reverses n and the force: N stays, T changes sign.
    let (i, j, branch, tangential) = if a < b {
        (a, b, branch, tangential)
    } else {
        (b, a, -branch, -tangential)
    };
    Ok(ContactRecord {
        i,
        j,
        branch,
        normal_force,
        tangential,
    })
}
