//! Table IV of the paper beside our measurements: reference values, sample
//! statistics, Markdown and JSON rendering.

use std::collections::BTreeMap;

use serde::Serialize;

/// The columns of Table IV, in the paper's order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Column {
    Phi,
    ZStar,
    X0,
    X2,
    Z2,
    M1,
    M2,
}

impl Column {
    pub const ALL: [Column; 7] = [
        Column::Phi,
        Column::ZStar,
        Column::X0,
        Column::X2,
        Column::Z2,
        Column::M1,
        Column::M2,
    ];

    /// Key in `table-iv.json`.
    pub fn key(self) -> &'static str {
        match self {
            Column::Phi => "phi",
            Column::ZStar => "z_star",
            Column::X0 => "x0",
            Column::X2 => "x2",
            Column::Z2 => "Z2",
            Column::M1 => "M1",
            Column::M2 => "M2",
        }
    }

    /// Header in the Markdown table.
    fn header(self) -> &'static str {
        match self {
            Column::Phi => "Φ",
            Column::ZStar => "z*",
            Column::X0 => "x0 (%)",
            Column::X2 => "x2 (%)",
            Column::Z2 => "Z(2)",
            Column::M1 => "M1",
            Column::M2 => "M2",
        }
    }

    /// x0 and x2 are fractions in the JSON and percent in the Markdown.
    fn display_scale(self) -> f64 {
        match self {
            Column::X0 | Column::X2 => 100.0,
            _ => 1.0,
        }
    }
}

/// A value of the paper's Table IV: central value and, where the paper gives
/// one, its error bar (one sample-to-sample standard deviation, 5 samples of
/// n = 4000). Fractions, not percent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference {
    pub value: f64,
    pub err: Option<f64>,
}

const fn r(value: f64, err: f64) -> Option<Reference> {
    Some(Reference {
        value,
        err: Some(err),
    })
}

const fn v(value: f64) -> Option<Reference> {
    Some(Reference { value, err: None })
}

/// Table IV as transcribed in `shared/paper/TARGETS.md` (Φ, z*, x0, x2, Z(2),
/// M1, M2). For Φ of A the table's ±0.0002 is used (the text says ±0.0015).
pub fn paper(state: &str) -> [Option<Reference>; 7] {
    match state {
        "A" => [
            r(0.6370, 0.0002),
            r(6.074, 0.0015),
            r(0.013, 0.002),
            v(0.0),
            v(1.53),
            v(0.0),
            v(0.0),
        ],
        "B" => [
            r(0.6271, 0.0002),
            r(5.80, 0.007),
            r(0.0195, 0.0002),
            v(1e-6),
            v(1.52),
            v(0.016),
            v(0.018),
        ],
        "C" => [
            r(0.635, 0.002),
            r(4.56, 0.03),
            r(0.133, 0.005),
            v(0.0264),
            v(1.65),
            v(0.135),
            v(0.181),
        ],
        "D" => [
            r(0.5923, 0.0006),
            r(4.546, 0.009),
            r(0.111, 0.004),
            v(0.0239),
            v(1.58),
            v(0.160),
            v(0.217),
        ],
        _ => [None; 7],
    }
}

/// Mean and sample standard deviation of one column over the samples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stat {
    pub mean: f64,
    pub std: f64,
}

impl Stat {
    /// Statistics of `values`; `None` when there are none. With one sample the
    /// standard deviation is 0 (reported, not hidden: see `samples` in the
    /// table line).
    pub fn of(values: &[f64]) -> Option<Stat> {
        if values.is_empty() {
            return None;
        }
        let k = values.len() as f64;
        let mean = values.iter().sum::<f64>() / k;
        let var = if values.len() > 1 {
            values.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (k - 1.0)
        } else {
            0.0
        };
        Some(Stat {
            mean,
            std: var.sqrt(),
        })
    }
}

/// One state's measurements: for each column the per-sample values (a column
/// the state cannot have yet is absent, never made up).
#[derive(Debug, Clone, Default)]
pub struct StateResult {
    pub values: BTreeMap<Column, Vec<f64>>,
}

impl StateResult {
    fn stat(&self, col: Column) -> Option<Stat> {
        self.values.get(&col).and_then(|v| Stat::of(v))
    }
}

/// Header line of the run: size, samples, stiffness levels, wall time.
pub struct RunInfo {
    pub n: usize,
    pub samples: usize,
    pub wall_seconds: f64,
    pub kappas: Vec<(String, f64)>,
}

/// Renders Table IV as Markdown: ours (mean ± std), the paper's, and the
/// difference in units of the paper's error bar where it has one.
pub fn markdown(info: &RunInfo, states: &BTreeMap<String, StateResult>) -> String {
    let mut out = String::new();
    let kappas: Vec<String> = info
        .kappas
        .iter()
        .map(|(s, k)| format!("κ({s}) = {k:.0}"))
        .collect();
    out.push_str(&format!(
        "Table IV — n = {}, {} sample(s) per state, {}, wall time {:.0} s\n\n",
        info.n,
        info.samples,
        kappas.join(", "),
        info.wall_seconds
    ));
    out.push_str("| state | column | isopack | paper | Δ / paper error |\n");
    out.push_str("| --- | --- | --- | --- | --- |\n");
    for (state, result) in states {
        let refs = paper(state);
        for (col, reference) in Column::ALL.into_iter().zip(refs) {
            let ours = match result.stat(col) {
                Some(s) => fmt_stat(col, s),
                None => "not computed".to_string(),
            };
            let theirs = reference.map_or("—".into(), |r| fmt_ref(col, r));
            let delta = match (result.stat(col), reference) {
                (
                    Some(s),
                    Some(Reference {
                        value,
                        err: Some(e),
                    }),
                ) => {
                    format!("{:+.1}", (s.mean - value) / e)
                }
                _ => "—".into(),
            };
            out.push_str(&format!(
                "| {state} | {} | {ours} | {theirs} | {delta} |\n",
                col.header()
            ));
        }
    }
    out
}

fn fmt_stat(col: Column, s: Stat) -> String {
    let k = col.display_scale();
    format!("{:.4} ± {:.4}", s.mean * k, s.std * k)
}

fn fmt_ref(col: Column, r: Reference) -> String {
    let k = col.display_scale();
    match r.err {
        Some(e) => format!("{:.4} ± {:.4}", r.value * k, e * k),
        None => format!("{:.4}", r.value * k),
    }
}

/// `table-iv.json`: `{"n":N,"samples":K,"states":{"A":{"phi":{"mean":..,"std":..},..}}}`.
/// Columns not computed are left out.
pub fn json(info: &RunInfo, states: &BTreeMap<String, StateResult>) -> serde_json::Value {
    let mut out_states = serde_json::Map::new();
    for (state, result) in states {
        let mut cols = serde_json::Map::new();
        for col in Column::ALL {
            if let Some(s) = result.stat(col) {
                cols.insert(
                    col.key().into(),
                    serde_json::json!({"mean": s.mean, "std": s.std}),
                );
            }
        }
        out_states.insert(state.clone(), serde_json::Value::Object(cols));
    }
    serde_json::json!({
        "n": info.n,
        "samples": info.samples,
        "wall_seconds": info.wall_seconds,
        "states": out_states,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stat_matches_hand_computation() {
        let s = Stat::of(&[1.0, 2.0, 3.0, 4.0]).unwrap();
        assert!((s.mean - 2.5).abs() < 1e-15);
        // Sample variance: (2.25 + 0.25 + 0.25 + 2.25) / 3 = 5/3.
        assert!((s.std - (5.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert!(Stat::of(&[]).is_none());
    }

    #[test]
    fn uncomputed_columns_are_marked_not_made_up() {
        let mut states = BTreeMap::new();
        let mut a = StateResult::default();
        a.values.insert(Column::Phi, vec![0.6372, 0.6368]);
        states.insert("A".to_string(), a);
        let info = RunInfo {
            n: 256,
            samples: 2,
            wall_seconds: 1.0,
            kappas: vec![("A".into(), 39000.0)],
        };
        let md = markdown(&info, &states);
        assert!(
            md.contains("| A | Φ | 0.6370 ± 0.0003 | 0.6370 ± 0.0002 | +0.0 |"),
            "{md}"
        );
        assert!(md.contains("| A | z* | not computed |"), "{md}");
        let js = json(&info, &states);
        assert!(js["states"]["A"]["phi"]["mean"].as_f64().is_some());
        assert!(js["states"]["A"].get("z_star").is_none());
    }
}
