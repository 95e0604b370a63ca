//! The paper's structure tables (I, II, V, VI, VII, VIII and A's other
//! numbers) beside our measurements: which states and columns each has,
//! per-sample values gathered into rows, Markdown and JSON with Δ/SE as
//! Table IV ([`crate::TableIv`] keeps its own `table-iv.json` layout; both
//! print through the same comparison cells).

mod measure;

use std::collections::BTreeMap;

use serde_json::{json, Map, Value};

use crate::paper::structure::{self as paper, Definition, PaperRow, Variant};
use crate::stats::comparison_cells;
use crate::{RunProvenance, Stat};

pub use measure::{measure, SampleRows};

/// A structure table of the paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum TableId {
    /// Incipient crystalline order (A, A'; dc = 1.35, 1.40).
    I,
    /// Contacts per bead of A and A', definitions I and II.
    II,
    /// Contacts per bead of B, C and D, definitions I and II.
    V,
    /// Friction mobilisation overall and by valence (B, C, D).
    VI,
    /// Local (Q4, Q6) environments of A, A' and C (dc = 1.1–1.4).
    VII,
    /// Local (Q4, Q6) environments of B and D (dc = 1.1–1.4).
    VIII,
    /// A's other numbers: z, Z(5/3), ΔΦ (eq. 31), triangles, tetrahedra.
    AExtra,
}

/// Bond cutoffs of Table I, in a.
pub const TABLE_I_CUTOFFS: [f64; 2] = [1.35, 1.40];
/// Bond cutoffs of Tables VII and VIII, in a.
pub const ENVIRONMENT_CUTOFFS: [f64; 4] = [1.1, 1.2, 1.3, 1.4];

impl TableId {
    /// Every structure table, in the paper's order.
    pub const ALL: [TableId; 7] = [
        TableId::I,
        TableId::II,
        TableId::V,
        TableId::VI,
        TableId::VII,
        TableId::VIII,
        TableId::AExtra,
    ];

    /// The table named `name` (`I`, `ii`, …, or `extra` for A's other
    /// numbers); `None` for a name that is not a structure table.
    pub fn parse(name: &str) -> Option<TableId> {
        TableId::ALL
            .into_iter()
            .find(|t| t.name().eq_ignore_ascii_case(name))
    }

    /// Its name on the command line and in headings.
    pub fn name(self) -> &'static str {
        match self {
            TableId::I => "I",
            TableId::II => "II",
            TableId::V => "V",
            TableId::VI => "VI",
            TableId::VII => "VII",
            TableId::VIII => "VIII",
            TableId::AExtra => "extra",
        }
    }

    /// Stem of its files: `table-i`, …, `table-a-extra`.
    pub fn file_stem(self) -> String {
        match self {
            TableId::AExtra => "table-a-extra".to_string(),
            other => format!("table-{}", other.name().to_ascii_lowercase()),
        }
    }

    /// What it shows, for the heading.
    pub fn title(self) -> &'static str {
        match self {
            TableId::I => "Table I — incipient crystalline order (eqs. 25–28)",
            TableId::II => "Table II — contacts per bead x_i (%), A and A'",
            TableId::V => "Table V — contacts per bead x_i (%), B, C and D",
            TableId::VI => "Table VI — friction mobilisation, overall and by valence",
            TableId::VII => "Table VII — local (Q4, Q6) environments (%), A, A' and C",
            TableId::VIII => "Table VIII — local (Q4, Q6) environments (%), B and D",
            TableId::AExtra => "A's other numbers (Sec. III E–F)",
        }
    }

    /// The states it needs, as the paper names them.
    pub fn states(self) -> &'static [&'static str] {
        match self {
            TableId::I | TableId::II => &["A", "A'"],
            TableId::V | TableId::VI => &["B", "C", "D"],
            TableId::VII => &["A", "A'", "C"],
            TableId::VIII => &["B", "D"],
            TableId::AExtra => &["A"],
        }
    }

    /// The paper's rows.
    fn paper_rows(self) -> &'static [PaperRow] {
        match self {
            TableId::I => &paper::TABLE_I,
            TableId::II => &paper::TABLE_II,
            TableId::V => &paper::TABLE_V,
            TableId::VI => &paper::TABLE_VI,
            TableId::VII => &paper::TABLE_VII,
            TableId::VIII => &paper::TABLE_VIII,
            TableId::AExtra => &paper::A_EXTRA,
        }
    }

    /// Its columns: (key, header, display factor).
    pub fn columns(self) -> Vec<ColumnSpec> {
        let c = |key: &'static str, header: &'static str, scale: f64| ColumnSpec {
            key: key.into(),
            header: header.into(),
            scale,
        };
        match self {
            TableId::I => vec![
                c("Z", "Z", 1.0),
                c("Zcr", "Zcr", 1.0),
                c("Q6", "global Q6", 1.0),
                c("Q6loc", "mean Q6loc", 1.0),
                c("Q6loc_cr", "Q6loc (crystalline)", 1.0),
                c("xcr", "xcr", 1.0),
                c("ncr", "⟨ncr⟩", 1.0),
            ],
            TableId::II | TableId::V => {
                let mut cols: Vec<ColumnSpec> = (0..=11)
                    .map(|i| ColumnSpec {
                        key: format!("x{i}"),
                        header: format!("x{i} (%)"),
                        scale: 100.0,
                    })
                    .collect();
                cols.extend([
                    c("z", "z", 1.0),
                    c("z_eq33", "z + 6x0 − 2N_rr/n (eq. 33)", 1.0),
                    c("rr_per_bead", "N_rr/n", 1.0),
                    c("new_per_rattler", "new contacts per rattler", 1.0),
                    c("divalent_changed", "divalent beads gaining contacts", 1.0),
                    c(
                        "x2_gap_1e-4",
                        "x2 with pairs within 1e-4 a as contacts (%)",
                        100.0,
                    ),
                    c(
                        "x2_gap_1e-3",
                        "x2 with pairs within 1e-3 a as contacts (%)",
                        100.0,
                    ),
                    c("unsettled", "rattlers not settled", 1.0),
                    c("max_residual", "largest force residual of a rattler", 1.0),
                ]);
                cols
            }
            TableId::VI => vec![
                c("X1", "X1", 1.0),
                c("M1", "M1", 1.0),
                c("M2", "M2", 1.0),
                c("N2", "N(2) (a²P)", 1.0),
                c("X1_2", "X1(2)", 1.0),
                c("M1_2", "M1(2)", 1.0),
                c("M2_2", "M2(2)", 1.0),
                c("N3", "N(3) (a²P)", 1.0),
                c("X1_3", "X1(3)", 1.0),
                c("M1_3", "M1(3)", 1.0),
                c("M2_3", "M2(3)", 1.0),
            ],
            TableId::VII | TableId::VIII => vec![
                c("dis", "dis (%)", 100.0),
                c("fcc", "fcc (%)", 100.0),
                c("hcp", "hcp (%)", 100.0),
                c("q4_mode", "our most frequent Q4loc", 1.0),
                c("q6_mode", "our most frequent Q6loc", 1.0),
                c("dis_mode", "within ±0.05 of ours (%)", 100.0),
            ],
            TableId::AExtra => vec![
                c("z", "z", 1.0),
                c("Z5_3", "Z(5/3)", 1.0),
                c("delta_phi", "ΔΦ to the rigid limit (eq. 31)", 1.0),
                c("triangles", "triangles per backbone bead", 1.0),
                c("tetrahedra", "beads in tetrahedra", 1.0),
            ],
        }
    }

    /// What the reader must know beside the numbers.
    fn notes(self) -> &'static str {
        match self {
            TableId::II | TableId::V => {
                "Definition I: rattlers and their contacts ignored. Definition II: rattlers settled \
                 onto the frozen backbone (`isopack_structure::settle_rattlers`: a constant random \
                 force each, frictionless rigid contacts, overdamped; one by one, then all at once \
                 for the groups that lean on each other) until every rattler's force residual is \
                 below 1e-9 of its force. z, eq. 33 and N_rr are for definition II; N_rr counts \
                 rattler–rattler contacts once. Isostaticity of the frictionless rattlers gives \
                 3 new contacts per rattler, z^II = z + 6x0; eq. 33's −2N_rr/n assumes instead \
                 that every rattler ends with three contacts in all."
            }
            TableId::VI => {
                "Contacts touching a bead of valence c count for c (for both ends). N(c): mean \
                 normal force of those contacts in a²P."
            }
            TableId::VII | TableId::VIII => {
                "dis: within ±0.05 of the experimental (Q̂4, Q̂6) the paper keeps for the state \
                 (Aste et al.); fcc: (0.191, 0.574); hcp: (0.097, 0.485); every bead counts in the \
                 denominator. The paper's fcc columns read \"< 10⁻² %\" (stored as 0, an upper \
                 bound). Our most frequent (Q4loc, Q6loc) is the centre of the ±0.05 box holding \
                 the most beads (0.01 grid)."
            }
            TableId::I => {
                "Bonds: centres closer than dc. Crystalline bond: |q̂6(i)·q̂6(j)*| ≥ 0.5 \
                 (normalised); crystalline bead: ≥ 7 crystalline bonds; ⟨ncr⟩: mass-averaged \
                 cluster size of crystalline beads."
            }
            TableId::AExtra => {
                "z = 2N_c/n; ΔΦ = 3^(5/3) Φ^(1/3) Z(5/3) (π/z)^(2/3) / κ (eq. 31); triangles: \
                 3T/n* over backbone contacts; tetrahedra: fraction of backbone beads in one."
            }
        }
    }
}

/// One column of a structure table.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnSpec {
    /// Key in the JSON rows and the paper's rows.
    pub key: String,
    /// Header in the Markdown table.
    pub header: String,
    /// Factor from the stored value to the displayed one.
    pub scale: f64,
}

/// Per-sample values of one row of a table: a state and its variant.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// State name (`"A"`, `"A'"`, ...).
    pub state: String,
    /// Cutoff or definition of the row.
    pub variant: Variant,
    /// Per-sample values by column key (a sample that cannot give a column
    /// is left out of it).
    pub values: BTreeMap<String, Vec<f64>>,
}

/// A structure table: our rows beside the paper's.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Which table.
    pub id: TableId,
    /// Beads per sample.
    pub n: usize,
    /// Samples per state.
    pub samples: usize,
    /// Rows in the order first measured (states, then variants).
    pub rows: Vec<Row>,
}

impl Table {
    /// An empty table of `id` for a run of `samples` samples of `n` beads.
    pub fn new(id: TableId, n: usize, samples: usize) -> Self {
        Table {
            id,
            n,
            samples,
            rows: Vec::new(),
        }
    }

    /// Adds one sample's values of `state` (from [`measure()`]).
    pub fn push(&mut self, state: &str, sample: SampleRows) {
        for (variant, key, value) in sample {
            let pos = match self
                .rows
                .iter()
                .position(|r| r.state == state && r.variant == variant)
            {
                Some(p) => p,
                None => {
                    self.rows.push(Row {
                        state: state.to_string(),
                        variant,
                        values: BTreeMap::new(),
                    });
                    self.rows.len() - 1
                }
            };
            self.rows[pos]
                .values
                .entry(key.to_string())
                .or_default()
                .push(value);
        }
    }

    fn paper_row(&self, row: &Row) -> Option<&'static PaperRow> {
        paper::row(self.id.paper_rows(), &row.state, row.variant)
    }

    /// Markdown: heading, run, provenance, notes, then one line per (row,
    /// column) with ours, the paper's and Δ/SE.
    pub fn markdown(&self, provenance: &RunProvenance) -> String {
        let mut out = format!(
            "{} — n = {}, {} sample(s) per state\n\n{}\n\n{}\n\nΔ/SE as in Table IV: our mean minus \
             the paper's over √(σ_paper²/5 + σ²/k); † where the paper gives no error bar (ours \
             alone).\n\n| state | variant | column | isopack | paper | Δ/SE |\n| --- | --- | --- | --- | --- | --- |\n",
            self.id.title(),
            self.n,
            self.samples,
            provenance.markdown_line(),
            self.id.notes(),
        );
        let columns = self.id.columns();
        for row in &self.rows {
            let reference = self.paper_row(row);
            for col in &columns {
                let ours = row.values.get(&col.key).and_then(|v| Stat::of(v));
                let theirs = reference.and_then(|p| p.get(&col.key));
                let scale = col.scale;
                if let Some([ours, theirs, delta]) =
                    comparison_cells(ours, theirs, &|x| number(x * scale))
                {
                    out.push_str(&format!(
                        "| {} | {} | {} | {ours} | {theirs} | {delta} |\n",
                        row.state,
                        variant_text(row.variant),
                        col.header
                    ));
                }
            }
        }
        out
    }

    /// `table-<x>.json`: `{"table","n","samples","provenance","rows":[{"state",
    /// "dc" or "definition", <column>: {"mean","std"}, …, "paper": {<column>:
    /// {"value","err"}}}]}`; values as stored (fractions, not percent).
    pub fn json(&self, provenance: &RunProvenance) -> Value {
        let rows: Vec<Value> = self.rows.iter().map(|row| self.json_row(row)).collect();
        json!({
            "table": self.id.name(),
            "n": self.n,
            "samples": self.samples,
            "provenance": provenance,
            "rows": rows,
        })
    }

    fn json_row(&self, row: &Row) -> Value {
        let mut obj = Map::new();
        obj.insert("state".into(), json!(row.state));
        match row.variant {
            Variant::Whole => {}
            Variant::Cutoff(dc) => {
                obj.insert("dc".into(), json!(dc));
            }
            Variant::Definition(d) => {
                obj.insert("definition".into(), json!(d));
            }
        }
        for (key, values) in &row.values {
            if let Some(s) = Stat::of(values) {
                obj.insert(key.clone(), json!({"mean": s.mean, "std": s.std}));
            }
        }
        if let Some(p) = self.paper_row(row) {
            let paper: Map<String, Value> = p
                .values
                .iter()
                .map(|(k, r)| (k.to_string(), json!({"value": r.value, "err": r.err})))
                .collect();
            obj.insert("paper".into(), Value::Object(paper));
        }
        Value::Object(obj)
    }
}

fn variant_text(variant: Variant) -> String {
    match variant {
        Variant::Whole => "—".into(),
        Variant::Cutoff(dc) => format!("dc = {dc:.2}"),
        Variant::Definition(Definition::I) => "I".into(),
        Variant::Definition(Definition::II) => "II".into(),
    }
}

/// Four decimals, or three significant digits in exponent form for small
/// non-zero values (ΔΦ ≈ 1e-4).
fn number(x: f64) -> String {
    if x != 0.0 && x.abs() < 0.01 {
        format!("{x:.3e}")
    } else {
        format!("{x:.4}")
    }
}
