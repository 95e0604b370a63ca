//! The paper's structure tables as typed data: Table I (crystalline order),
//! Tables II and V (contacts per bead, definitions I and II), Table VI
//! (friction mobilisation by valence), Tables VII and VIII (local
//! (Q4, Q6) environments, App. D) and the other numbers given for A
//! (Sec. III E–F). Fractions are stored as fractions, as in [`super`].
//!
//! Where the paper writes "< 10⁻² %" (the fcc columns of Tables VII and
//! VIII) the value is stored as 0 without an error bar: an upper bound,
//! said so under the printed table.

use serde::Serialize;

use super::{r, v, Reference};

/// How the beads of a state were counted in a row.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Variant {
    /// The state as a whole.
    Whole,
    /// Bonds join centres closer than dc, in a (Tables I, VII, VIII).
    Cutoff(f64),
    /// Contacts counted under definition I or II (Tables II, V).
    Definition(Definition),
}

/// The two ways of counting contacts per bead of Tables II and V
/// (Sec. III E 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
pub enum Definition {
    /// Rattlers and their contacts ignored (rattlers have 0 contacts).
    I,
    /// Rattlers first fixed onto the backbone (each resting on three
    /// contacts).
    II,
}

/// One row of a structure table in the paper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperRow {
    /// State name as the paper writes it (`"A"`, `"A'"`, ...).
    pub state: &'static str,
    /// The row's variant (cutoff or definition).
    pub variant: Variant,
    /// Values by column key.
    pub values: &'static [(&'static str, Reference)],
}

impl PaperRow {
    /// The paper's value in column `key`, if it gives one.
    pub fn get(&self, key: &str) -> Option<Reference> {
        self.values.iter().find(|(k, _)| *k == key).map(|&(_, r)| r)
    }
}

/// The row of `rows` for `state` and `variant`.
pub fn row<'a>(rows: &'a [PaperRow], state: &str, variant: Variant) -> Option<&'a PaperRow> {
    rows.iter()
        .find(|p| p.state == state && p.variant == variant)
}

use Definition::{I, II};
use Variant::{Cutoff, Definition as Def, Whole};

/// Table I: incipient crystalline order of A and A' (κ = 39000): Z, Zcr,
/// global Q6, mean Q6loc, Q6loc of crystalline beads, xcr, ⟨ncr⟩.
pub const TABLE_I: [PaperRow; 4] = [
    PaperRow {
        state: "A",
        variant: Cutoff(1.35),
        values: &[
            ("Z", r(12.36, 0.03)),
            ("Zcr", r(2.91, 0.06)),
            ("Q6", r(0.017, 0.003)),
            ("Q6loc", r(0.392, 0.001)),
            ("Q6loc_cr", r(0.417, 0.003)),
            ("xcr", r(0.080, 0.005)),
            ("ncr", v(19.8)),
        ],
    },
    PaperRow {
        state: "A'",
        variant: Cutoff(1.35),
        values: &[
            ("Z", r(12.50, 0.02)),
            ("Zcr", r(3.13, 0.11)),
            ("Q6", r(0.019, 0.005)),
            ("Q6loc", r(0.398, 0.0005)),
            ("Q6loc_cr", r(0.420, 0.002)),
            ("xcr", r(0.104, 0.006)),
            ("ncr", v(54.8)),
        ],
    },
    PaperRow {
        state: "A",
        variant: Cutoff(1.40),
        values: &[
            ("Z", r(13.11, 0.02)),
            ("Zcr", r(2.94, 0.06)),
            ("Q6", r(0.016, 0.003)),
            ("Q6loc", r(0.370, 0.001)),
            ("Q6loc_cr", r(0.394, 0.002)),
            ("xcr", r(0.083, 0.006)),
            ("ncr", v(22.8)),
        ],
    },
    PaperRow {
        state: "A'",
        variant: Cutoff(1.40),
        values: &[
            ("Z", r(13.20, 0.02)),
            ("Zcr", r(3.16, 0.11)),
            ("Q6", r(0.018, 0.003)),
            ("Q6loc", r(0.377, 0.0006)),
            ("Q6loc_cr", r(0.397, 0.003)),
            ("xcr", r(0.103, 0.006)),
            ("ncr", v(64.5)),
        ],
    },
];

/// Table II: x_i (fractions) of A and A' under definitions I and II.
pub const TABLE_II: [PaperRow; 4] = [
    PaperRow {
        state: "A",
        variant: Def(I),
        values: &[
            ("x0", v(0.013)),
            ("x1", v(0.0)),
            ("x2", v(0.0)),
            ("x3", v(0.0)),
            ("x4", v(0.111)),
            ("x5", v(0.232)),
            ("x6", v(0.284)),
            ("x7", v(0.226)),
            ("x8", v(0.103)),
            ("x9", v(0.028)),
            ("x10", v(0.003)),
            ("x11", v(0.0002)),
        ],
    },
    PaperRow {
        state: "A'",
        variant: Def(I),
        values: &[
            ("x0", v(0.018)),
            ("x1", v(0.0)),
            ("x2", v(0.0)),
            ("x3", v(0.0)),
            ("x4", v(0.116)),
            ("x5", v(0.225)),
            ("x6", v(0.282)),
            ("x7", v(0.223)),
            ("x8", v(0.106)),
            ("x9", v(0.028)),
            ("x10", v(0.003)),
            ("x11", v(0.0001)),
        ],
    },
    PaperRow {
        state: "A",
        variant: Def(II),
        values: &[
            ("x0", v(0.0)),
            ("x1", v(0.0)),
            ("x2", v(0.0)),
            ("x3", v(0.011)),
            ("x4", v(0.107)),
            ("x5", v(0.227)),
            ("x6", v(0.282)),
            ("x7", v(0.229)),
            ("x8", v(0.109)),
            ("x9", v(0.031)),
            ("x10", v(0.003)),
            ("x11", v(0.0002)),
        ],
    },
    PaperRow {
        state: "A'",
        variant: Def(II),
        values: &[
            ("x0", v(0.0)),
            ("x1", v(0.0)),
            ("x2", v(0.0)),
            ("x3", v(0.017)),
            ("x4", v(0.109)),
            ("x5", v(0.219)),
            ("x6", v(0.282)),
            ("x7", v(0.225)),
            ("x8", v(0.114)),
            ("x9", v(0.031)),
            ("x10", v(0.003)),
            ("x11", v(0.0001)),
        ],
    },
];

/// Table V: x_i (fractions) of B, C and D under definitions I and II (the
/// paper stops at x10).
pub const TABLE_V: [PaperRow; 6] = [
    PaperRow {
        state: "B",
        variant: Def(I),
        values: &[
            ("x0", v(0.0195)),
            ("x1", v(0.0)),
            ("x2", v(0.0005)),
            ("x3", v(0.005)),
            ("x4", v(0.163)),
            ("x5", v(0.269)),
            ("x6", v(0.275)),
            ("x7", v(0.184)),
            ("x8", v(0.071)),
            ("x9", v(0.014)),
            ("x10", v(0.001)),
        ],
    },
    PaperRow {
        state: "C",
        variant: Def(I),
        values: &[
            ("x0", v(0.133)),
            ("x1", v(0.0)),
            ("x2", v(0.026)),
            ("x3", v(0.151)),
            ("x4", v(0.265)),
            ("x5", v(0.234)),
            ("x6", v(0.132)),
            ("x7", v(0.048)),
            ("x8", v(0.009)),
            ("x9", v(0.0015)),
            ("x10", v(0.0)),
        ],
    },
    PaperRow {
        state: "D",
        variant: Def(I),
        values: &[
            ("x0", v(0.111)),
            ("x1", v(0.0)),
            ("x2", v(0.024)),
            ("x3", v(0.138)),
            ("x4", v(0.291)),
            ("x5", v(0.256)),
            ("x6", v(0.133)),
            ("x7", v(0.04)),
            ("x8", v(0.007)),
            ("x9", v(0.0003)),
            ("x10", v(0.0)),
        ],
    },
    PaperRow {
        state: "B",
        variant: Def(II),
        values: &[
            ("x0", v(0.0)),
            ("x1", v(0.0)),
            ("x2", v(0.0)),
            ("x3", v(0.021)),
            ("x4", v(0.153)),
            ("x5", v(0.265)),
            ("x6", v(0.275)),
            ("x7", v(0.189)),
            ("x8", v(0.078)),
            ("x9", v(0.016)),
            ("x10", v(0.002)),
        ],
    },
    PaperRow {
        state: "C",
        variant: Def(II),
        values: &[
            ("x0", v(0.0)),
            ("x1", v(0.0)),
            ("x2", v(0.0)),
            ("x3", v(0.189)),
            ("x4", v(0.228)),
            ("x5", v(0.27)),
            ("x6", v(0.186)),
            ("x7", v(0.093)),
            ("x8", v(0.028)),
            ("x9", v(0.005)),
            ("x10", v(0.001)),
        ],
    },
    PaperRow {
        state: "D",
        variant: Def(II),
        values: &[
            ("x0", v(0.0)),
            ("x1", v(0.0)),
            ("x2", v(0.0)),
            ("x3", v(0.172)),
            ("x4", v(0.254)),
            ("x5", v(0.29)),
            ("x6", v(0.185)),
            ("x7", v(0.077)),
            ("x8", v(0.019)),
            ("x9", v(0.003)),
            ("x10", v(0.0)),
        ],
    },
];

/// Table VI: friction mobilisation of B, C and D; superscripts (2), (3) are
/// the keys' suffixes `_2`, `_3` (contacts of beads with 2 or 3 contacts);
/// N2, N3: their mean normal force in a²P. B's divalent columns are "n.d."
/// (no divalent bead) and absent here. Beside our definition-I row (the
/// backbone's contacts and valences); see `tables::measure` for the
/// definition-II row.
pub const TABLE_VI: [PaperRow; 3] = [
    PaperRow {
        state: "B",
        variant: Def(I),
        values: &[
            ("X1", v(0.42)),
            ("M1", v(0.016)),
            ("M2", v(0.018)),
            ("N3", v(0.23)),
            ("X1_3", v(0.09)),
            ("M1_3", v(0.02)),
            ("M2_3", v(0.01)),
        ],
    },
    PaperRow {
        state: "C",
        variant: Def(I),
        values: &[
            ("X1", v(0.41)),
            ("M1", v(0.14)),
            ("M2", v(0.18)),
            ("N2", v(0.58)),
            ("X1_2", v(0.19)),
            ("M1_2", v(0.14)),
            ("M2_2", v(0.17)),
            ("N3", v(0.24)),
            ("X1_3", v(0.09)),
            ("M1_3", v(0.13)),
            ("M2_3", v(0.04)),
        ],
    },
    PaperRow {
        state: "D",
        variant: Def(I),
        values: &[
            ("X1", v(0.41)),
            ("M1", v(0.16)),
            ("M2", v(0.22)),
            ("N2", v(0.71)),
            ("X1_2", v(0.22)),
            ("M1_2", v(0.16)),
            ("M2_2", v(0.18)),
            ("N3", v(0.26)),
            ("X1_3", v(0.10)),
            ("M1_3", v(0.15)),
            ("M2_3", v(0.05)),
        ],
    },
];

/// Table VII: fractions of beads within ±0.05 of the dense experimental
/// (Q̂4, Q̂6) ("dis"), of fcc and of hcp, for A, A' and C.
pub const TABLE_VII: [PaperRow; 12] = [
    PaperRow {
        state: "A",
        variant: Cutoff(1.1),
        values: &[("dis", v(0.32)), ("fcc", v(0.0)), ("hcp", v(0.04))],
    },
    PaperRow {
        state: "A",
        variant: Cutoff(1.2),
        values: &[("dis", v(0.37)), ("fcc", v(0.0)), ("hcp", v(0.05))],
    },
    PaperRow {
        state: "A",
        variant: Cutoff(1.3),
        values: &[("dis", v(0.43)), ("fcc", v(0.0)), ("hcp", v(0.08))],
    },
    PaperRow {
        state: "A",
        variant: Cutoff(1.4),
        values: &[("dis", v(0.46)), ("fcc", v(0.0)), ("hcp", v(0.12))],
    },
    PaperRow {
        state: "A'",
        variant: Cutoff(1.1),
        values: &[("dis", v(0.31)), ("fcc", v(0.0)), ("hcp", v(0.05))],
    },
    PaperRow {
        state: "A'",
        variant: Cutoff(1.2),
        values: &[("dis", v(0.4)), ("fcc", v(0.0)), ("hcp", v(0.06))],
    },
    PaperRow {
        state: "A'",
        variant: Cutoff(1.3),
        values: &[("dis", v(0.45)), ("fcc", v(0.0)), ("hcp", v(0.1))],
    },
    PaperRow {
        state: "A'",
        variant: Cutoff(1.4),
        values: &[("dis", v(0.48)), ("fcc", v(0.0)), ("hcp", v(0.15))],
    },
    PaperRow {
        state: "C",
        variant: Cutoff(1.1),
        values: &[("dis", v(0.31)), ("fcc", v(0.0)), ("hcp", v(0.04))],
    },
    PaperRow {
        state: "C",
        variant: Cutoff(1.2),
        values: &[("dis", v(0.37)), ("fcc", v(0.0)), ("hcp", v(0.05))],
    },
    PaperRow {
        state: "C",
        variant: Cutoff(1.3),
        values: &[("dis", v(0.43)), ("fcc", v(0.0)), ("hcp", v(0.08))],
    },
    PaperRow {
        state: "C",
        variant: Cutoff(1.4),
        values: &[("dis", v(0.46)), ("fcc", v(0.0)), ("hcp", v(0.13))],
    },
];

/// Table VIII: as Table VII for B and D, each against its own experimental
/// (Q̂4, Q̂6).
pub const TABLE_VIII: [PaperRow; 8] = [
    PaperRow {
        state: "B",
        variant: Cutoff(1.1),
        values: &[("dis", v(0.3)), ("fcc", v(0.0)), ("hcp", v(0.027))],
    },
    PaperRow {
        state: "B",
        variant: Cutoff(1.2),
        values: &[("dis", v(0.38)), ("fcc", v(0.0)), ("hcp", v(0.076))],
    },
    PaperRow {
        state: "B",
        variant: Cutoff(1.3),
        values: &[("dis", v(0.43)), ("fcc", v(0.0)), ("hcp", v(0.1))],
    },
    PaperRow {
        state: "B",
        variant: Cutoff(1.4),
        values: &[("dis", v(0.46)), ("fcc", v(0.0)), ("hcp", v(0.1))],
    },
    PaperRow {
        state: "D",
        variant: Cutoff(1.1),
        values: &[("dis", v(0.24)), ("fcc", v(0.0)), ("hcp", v(0.01))],
    },
    PaperRow {
        state: "D",
        variant: Cutoff(1.2),
        values: &[("dis", v(0.32)), ("fcc", v(0.0)), ("hcp", v(0.044))],
    },
    PaperRow {
        state: "D",
        variant: Cutoff(1.3),
        values: &[("dis", v(0.37)), ("fcc", v(0.0)), ("hcp", v(0.061))],
    },
    PaperRow {
        state: "D",
        variant: Cutoff(1.4),
        values: &[("dis", v(0.43)), ("fcc", v(0.0)), ("hcp", v(0.075))],
    },
];

/// The most frequent experimental (Q̂4, Q̂6) of Aste et al. that the "dis"
/// column of Tables VII and VIII counts around, by state and dc: the dense
/// sample's for A, A' and C, the two looser samples' for B and D.
pub const DISORDERED_CENTRES: [(&str, f64, (f64, f64)); 12] = [
    ("dense", 1.1, (0.23, 0.44)),
    ("dense", 1.2, (0.16, 0.45)),
    ("dense", 1.3, (0.13, 0.42)),
    ("dense", 1.4, (0.10, 0.38)),
    ("B", 1.1, (0.25, 0.44)),
    ("B", 1.2, (0.19, 0.44)),
    ("B", 1.3, (0.15, 0.40)),
    ("B", 1.4, (0.11, 0.36)),
    ("D", 1.1, (0.30, 0.45)),
    ("D", 1.2, (0.23, 0.44)),
    ("D", 1.3, (0.16, 0.38)),
    ("D", 1.4, (0.14, 0.35)),
];

/// (Q4, Q6) of the fcc and hcp environments of Tables VII and VIII.
pub const FCC_CENTRE: (f64, f64) = (0.191, 0.574);
/// See [`FCC_CENTRE`].
pub const HCP_CENTRE: (f64, f64) = (0.097, 0.485);

/// The experimental (Q̂4, Q̂6) the paper compares `state` with at cutoff
/// `dc` (A, A', C: the dense sample; B, D: their own).
pub fn disordered_centre(state: &str, dc: f64) -> Option<(f64, f64)> {
    let sample = match state {
        "A" | "A'" | "C" => "dense",
        "B" | "D" => state,
        _ => return None,
    };
    DISORDERED_CENTRES
        .iter()
        .find(|(s, d, _)| *s == sample && (d - dc).abs() < 1e-9)
        .map(|&(_, _, c)| c)
}

/// A's other numbers (Sec. III E–F): z, Z(5/3), ΔΦ to the rigid limit
/// (eq. 31), equilateral contact triangles per backbone bead, fraction of
/// beads in tetrahedra.
pub const A_EXTRA: [PaperRow; 1] = [PaperRow {
    state: "A",
    variant: Whole,
    values: &[
        ("z", v(5.995)),
        ("Z5_3", v(1.284)),
        ("delta_phi", v(1.15e-4)),
        ("triangles", r(2.04, 0.04)),
        ("tetrahedra", v(0.025)),
    ],
}];
