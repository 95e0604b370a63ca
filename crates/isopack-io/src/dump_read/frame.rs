//! One frame of a LAMMPS text dump (`dump custom` or `dump local`): the
//! timestep, the box, the column names and the rows as numbers, each row
//! with its line number for error messages.

use std::path::Path;

use super::{DumpError, DumpProblem};

/// Which rows a dump carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Rows {
    /// `ITEM: NUMBER OF ATOMS` / `ITEM: ATOMS ...` (`dump custom`).
    Atoms,
    /// `ITEM: NUMBER OF ENTRIES` / `ITEM: ENTRIES ...` (`dump local`).
    Entries,
}

impl Rows {
    fn item(self) -> &'static str {
        match self {
            Rows::Atoms => "ATOMS",
            Rows::Entries => "ENTRIES",
        }
    }

    fn expected(self) -> &'static str {
        match self {
            Rows::Atoms => "dump of atoms (`ITEM: ATOMS`)",
            Rows::Entries => "local dump of contacts (`ITEM: ENTRIES`)",
        }
    }
}

/// A parsed frame. Values are row-major, `columns.len()` per row.
#[derive(Debug)]
pub(crate) struct Frame<'p> {
    pub path: &'p Path,
    /// Box bounds `[lo, hi]` along x, y, z, in the dump's length unit.
    pub bounds: [[f64; 2]; 3],
    pub columns: Vec<String>,
    values: Vec<f64>,
    lines: Vec<usize>,
}

/// Lines with their 1-based numbers, blank lines skipped.
type Lines<'t> = std::iter::Peekable<Box<dyn Iterator<Item = (usize, &'t str)> + 't>>;

impl<'p> Frame<'p> {
    /// Parses the single frame of `text` (the contents of `path`).
    pub fn parse(path: &'p Path, text: &str, rows: Rows) -> Result<Self, DumpError> {
        let numbered: Box<dyn Iterator<Item = (usize, &str)>> = Box::new(
            text.lines()
                .enumerate()
                .map(|(k, l)| (k + 1, l.trim()))
                .filter(|(_, l)| !l.is_empty()),
        );
        let mut lines: Lines = numbered.peekable();
        let mut count = None;
        let mut bounds = None;
        loop {
            let (line, text) = lines
                .next()
                .ok_or_else(|| DumpError::file(path, DumpProblem::Truncated("`ITEM:` lines")))?;
            let at = |problem| at_line(path, line, None, problem);
            let item = text
                .strip_prefix("ITEM:")
                .map(str::trim)
                .ok_or_else(|| at(DumpProblem::NotAnItem(text.to_string())))?;
            if let Some(kind) = item.strip_prefix("NUMBER OF ") {
                check_kind(path, line, kind, rows)?;
                let (l, v) = next_line(path, &mut lines, "the count")?;
                count = Some(integer(path, l, None, v)? as usize);
            } else if let Some(flags) = item.strip_prefix("BOX BOUNDS") {
                bounds = Some(box_bounds(path, line, flags, &mut lines)?);
            } else if let Some(names) = ["ATOMS", "ENTRIES"].iter().find_map(|k| {
                item.strip_prefix(k)
                    .filter(|r| r.is_empty() || r.starts_with(' '))
            }) {
                check_kind(path, line, item, rows)?;
                let count = count
                    .ok_or_else(|| at(DumpProblem::MissingItem("NUMBER OF ATOMS / ENTRIES")))?;
                let bounds = bounds.ok_or_else(|| at(DumpProblem::MissingItem("BOX BOUNDS")))?;
                let columns: Vec<String> = names.split_whitespace().map(String::from).collect();
                let mut frame = Frame {
                    path,
                    bounds,
                    columns,
                    values: Vec::with_capacity(count * names.len()),
                    lines: Vec::with_capacity(count),
                };
                frame.read_rows(&mut lines, count)?;
                frame.check_end(&mut lines, count)?;
                return Ok(frame);
            } else {
                // TIMESTEP, UNITS, TIME and other items: skip their lines.
                while lines.peek().is_some_and(|(_, l)| !l.starts_with("ITEM:")) {
                    lines.next();
                }
            }
        }
    }

    fn read_rows(&mut self, lines: &mut Lines, count: usize) -> Result<(), DumpError> {
        let ncol = self.columns.len();
        for _ in 0..count {
            let (line, text) = next_line(self.path, lines, "a row")?;
            let fields: Vec<&str> = text.split_whitespace().collect();
            if fields.len() != ncol {
                return Err(at_line(
                    self.path,
                    line,
                    None,
                    DumpProblem::RowLength {
                        found: fields.len(),
                        expected: ncol,
                    },
                ));
            }
            for (c, field) in fields.iter().enumerate() {
                let column = || Some(self.columns[c].clone());
                let value: f64 = field.parse().map_err(|_| {
                    at_line(
                        self.path,
                        line,
                        column(),
                        DumpProblem::NotANumber(field.to_string()),
                    )
                })?;
                if !value.is_finite() {
                    return Err(at_line(
                        self.path,
                        line,
                        column(),
                        DumpProblem::NotFinite(field.to_string()),
                    ));
                }
                self.values.push(value);
            }
            self.lines.push(line);
        }
        Ok(())
    }

    fn check_end(&self, lines: &mut Lines, count: usize) -> Result<(), DumpError> {
        match lines.next() {
            None => Ok(()),
            Some((line, text)) => {
                let problem = if text.starts_with("ITEM:") {
                    DumpProblem::SeveralFrames
                } else {
                    DumpProblem::ExtraRows { declared: count }
                };
                Err(at_line(self.path, line, None, problem))
            }
        }
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.lines.len()
    }

    /// Position of the column `name`, if present.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// Value of row `row` in column `col`.
    pub fn value(&self, row: usize, col: usize) -> f64 {
        self.values[row * self.columns.len() + col]
    }

    /// Line number of row `row`.
    pub fn line(&self, row: usize) -> usize {
        self.lines[row]
    }

    /// An error at row `row`, in column `col` when given.
    pub fn error(&self, row: usize, col: Option<usize>, problem: DumpProblem) -> DumpError {
        let column = col.map(|c| self.columns[c].clone());
        at_line(self.path, self.line(row), column, problem)
    }

    /// Value of row `row`, column `col` as an id (a non-negative integer).
    pub fn id(&self, row: usize, col: usize) -> Result<u64, DumpError> {
        let v = self.value(row, col);
        if v >= 0.0 && v.fract() == 0.0 && v < 2f64.powi(53) {
            Ok(v as u64)
        } else {
            Err(self.error(row, Some(col), DumpProblem::NotAnInteger(v.to_string())))
        }
    }
}

pub(crate) fn at_line(
    path: &Path,
    line: usize,
    column: Option<String>,
    problem: DumpProblem,
) -> DumpError {
    DumpError {
        path: path.to_path_buf(),
        line: Some(line),
        column,
        problem,
    }
}

fn next_line<'t>(
    path: &Path,
    lines: &mut Lines<'t>,
    what: &'static str,
) -> Result<(usize, &'t str), DumpError> {
    lines
        .next()
        .ok_or_else(|| DumpError::file(path, DumpProblem::Truncated(what)))
}

fn check_kind(path: &Path, line: usize, item: &str, rows: Rows) -> Result<(), DumpError> {
    if item.starts_with(rows.item()) {
        Ok(())
    } else {
        Err(at_line(
            path,
            line,
            None,
            DumpProblem::WrongKind {
                found: item.to_string(),
                expected: rows.expected(),
            },
        ))
    }
}

fn integer(path: &Path, line: usize, column: Option<String>, text: &str) -> Result<u64, DumpError> {
    text.parse().map_err(|_| {
        at_line(
            path,
            line,
            column,
            DumpProblem::NotAnInteger(text.to_string()),
        )
    })
}

/// `ITEM: BOX BOUNDS pp pp pp` and its three `lo hi` lines; a triclinic
/// (`xy xz yz`, `abc origin`) or non-periodic box is refused.
fn box_bounds(
    path: &Path,
    line: usize,
    flags: &str,
    lines: &mut Lines,
) -> Result<[[f64; 2]; 3], DumpError> {
    let flags: Vec<&str> = flags.split_whitespace().collect();
    let at = |problem| at_line(path, line, None, problem);
    if flags
        .iter()
        .any(|f| ["xy", "xz", "yz", "abc", "origin"].contains(f))
    {
        return Err(at(DumpProblem::Triclinic(flags.join(" "))));
    }
    if let Some(f) = flags.iter().find(|f| **f != "pp") {
        return Err(at(DumpProblem::NotPeriodic(f.to_string())));
    }
    let mut bounds = [[0.0; 2]; 3];
    for b in &mut bounds {
        let (l, text) = next_line(path, lines, "three `lo hi` box lines")?;
        let bad = || at_line(path, l, None, DumpProblem::BadBounds(text.to_string()));
        let v: Vec<f64> = text
            .split_whitespace()
            .map(|t| t.parse::<f64>().map_err(|_| bad()))
            .collect::<Result<_, _>>()?;
        match v[..] {
            [lo, hi] if lo.is_finite() && hi.is_finite() && lo < hi => *b = [lo, hi],
            [_, _, _] => {
                return Err(at_line(
                    path,
                    l,
                    None,
                    DumpProblem::Triclinic(text.to_string()),
                ))
            }
            _ => return Err(bad()),
        }
    }
    Ok(bounds)
}
