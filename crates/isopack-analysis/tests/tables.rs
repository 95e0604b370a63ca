//! The structure tables against closed forms (a compressed FCC crystal,
//! whose every count is known), their file shapes, and the paper's typed
//! values against the transcription in TARGETS.md.

use isopack_analysis::paper::structure::{self as paper, Definition, PaperRow, Variant};
use isopack_analysis::tables::{measure, Table, TableId};
use isopack_analysis::{analyse, AnalysisParams, RunProvenance};
use isopack_core::{Friction, Packing};

mod common;
use common::fcc_at_contact;

/// FCC (4·3³ beads) compressed so that every nearest-neighbour contact
/// carries N = 1, no tangential force.
fn fcc_crystal() -> Packing {
    fcc_at_contact(3, Friction::None)
}

fn value(rows: &[(Variant, String, f64)], variant: Variant, key: &str) -> f64 {
    rows.iter()
        .find(|(v, k, _)| *v == variant && k == key)
        .unwrap_or_else(|| panic!("{key} at {variant:?} missing"))
        .2
}

fn measured(id: TableId) -> Vec<(Variant, String, f64)> {
    let p = fcc_crystal();
    let a = analyse(
        &p,
        &AnalysisParams {
            rigidity: None,
            ..AnalysisParams::default()
        },
    )
    .unwrap();
    measure(id, "A", &p, &a, 1).unwrap()
}

#[test]
fn fcc_crystal_is_fully_crystalline_in_table_i() {
    let rows = measured(TableId::I);
    for dc in [1.35, 1.40] {
        let v = Variant::Cutoff(dc);
        assert_eq!(value(&rows, v, "Z"), 12.0);
        assert_eq!(value(&rows, v, "Zcr"), 12.0);
        assert_eq!(value(&rows, v, "xcr"), 1.0);
        assert_eq!(value(&rows, v, "ncr"), 108.0);
        // FCC's Q6 (Steinhardt et al. 1983), every bead and globally.
        assert!((value(&rows, v, "Q6loc") - 0.574_524).abs() < 1e-5);
        assert!((value(&rows, v, "Q6") - 0.574_524).abs() < 1e-5);
    }
}

#[test]
fn fcc_crystal_is_all_fcc_in_table_vii() {
    let rows = measured(TableId::VII);
    for dc in [1.1, 1.2, 1.3, 1.4] {
        let v = Variant::Cutoff(dc);
        assert_eq!(value(&rows, v, "fcc"), 1.0);
        assert_eq!(value(&rows, v, "hcp"), 0.0);
        // The most frequent box sits on FCC's (0.191, 0.575) to the grid.
        assert!((value(&rows, v, "q4_mode") - 0.19).abs() < 0.0051);
        assert!((value(&rows, v, "q6_mode") - 0.57).abs() < 0.0051);
        assert_eq!(value(&rows, v, "dis_mode"), 1.0);
    }
}

#[test]
fn fcc_crystal_has_the_closed_form_extra_numbers_and_mobilisation() {
    let rows = measured(TableId::AExtra);
    let w = Variant::Whole;
    assert_eq!(value(&rows, w, "z"), 12.0);
    assert!((value(&rows, w, "Z5_3") - 1.0).abs() < 1e-12);
    // Each FCC bead is in 24 triangles and 8 tetrahedra... of 4 beads.
    assert_eq!(value(&rows, w, "triangles"), 24.0);
    assert_eq!(value(&rows, w, "tetrahedra"), 1.0);
    // Eq. 31 with Z(5/3) = 1, z = 12.
    let p = fcc_crystal();
    let expected = 3f64.powf(5.0 / 3.0)
        * p.solid_fraction().cbrt()
        * (std::f64::consts::PI / 12.0).powf(2.0 / 3.0)
        / p.material.kappa();
    assert!((value(&rows, w, "delta_phi") / expected - 1.0).abs() < 1e-9);
    // No tangential force: no friction mobilised (X1 of equal forces is
    // decided by round-off, so it is not checked here).
    let vi = measured(TableId::VI);
    for (_, key, v) in vi.iter().filter(|(_, k, _)| k.starts_with('M')) {
        assert_eq!(*v, 0.0, "{key}");
    }
    assert!(vi.iter().any(|(_, k, _)| k == "M2"));
}

#[test]
fn no_rattler_means_both_definitions_agree() {
    let rows = measured(TableId::II);
    let (one, two) = (
        Variant::Definition(Definition::I),
        Variant::Definition(Definition::II),
    );
    assert_eq!(value(&rows, one, "x0"), 0.0);
    for i in 0..=11 {
        let key = format!("x{i}");
        assert_eq!(value(&rows, one, &key), value(&rows, two, &key), "{key}");
    }
    assert_eq!(value(&rows, two, "z"), 12.0);
    assert_eq!(value(&rows, two, "z_eq33"), 12.0);
}

#[test]
fn table_files_have_the_documented_shape() {
    let mut table = Table::new(TableId::I, 108, 2);
    for _ in 0..2 {
        table.push("A", measured(TableId::I));
    }
    let provenance = RunProvenance::capture(vec![1, 2], 7);
    let js = table.json(&provenance);
    assert_eq!(js["n"], 108);
    assert_eq!(js["samples"], 2);
    let rows = js["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[0]["state"], "A");
    assert_eq!(rows[0]["dc"], 1.35);
    assert_eq!(rows[0]["Z"]["mean"], 12.0);
    assert_eq!(rows[0]["Z"]["std"], 0.0);
    assert_eq!(rows[0]["paper"]["Zcr"]["value"], 2.91);
    assert_eq!(rows[0]["paper"]["Zcr"]["err"], 0.06);
    let md = table.markdown(&provenance);
    assert!(
        md.contains("| A | dc = 1.35 | Zcr | 12.0000 ± 0.0000 | 2.9100 ± 0.0600 |"),
        "{md}"
    );
    assert_eq!(TableId::parse("viii"), Some(TableId::VIII));
    assert_eq!(
        TableId::parse("extra").unwrap().file_stem(),
        "table-a-extra"
    );
    assert_eq!(TableId::VII.file_stem(), "table-vii");
    assert_eq!(TableId::parse("IX"), None);
}

/// Rows of the Markdown table after `heading` in TARGETS.md.
fn targets_table(text: &str, heading: &str) -> Vec<Vec<String>> {
    let start = text.find(heading).expect("heading in TARGETS.md");
    text[start..]
        .lines()
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'))
        .skip(2)
        .map(|l| l.split('|').map(|c| c.trim().to_string()).collect())
        .collect()
}

fn targets() -> Option<String> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/paper/TARGETS.md"
    );
    let text = std::fs::read_to_string(path).ok();
    if text.is_none() {
        eprintln!("skipped: {path} not found (shared/ lies beside the checkout)");
    }
    text
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + b.abs())
}

fn row<'a>(rows: &'a [PaperRow], state: &str, variant: Variant) -> &'a PaperRow {
    paper::row(rows, state, variant).unwrap_or_else(|| panic!("{state} {variant:?}"))
}

#[test]
fn typed_contact_distributions_are_the_transcription() {
    let Some(text) = targets() else { return };
    let rows = targets_table(&text, "## Tables II and V");
    assert_eq!(rows.len(), 10);
    for cells in rows {
        let (state, def) = cells[1].split_once(' ').unwrap();
        let def = if def == "(I)" {
            Definition::I
        } else {
            Definition::II
        };
        let typed = paper::TABLE_II
            .iter()
            .chain(&paper::TABLE_V)
            .find(|r| r.state == state && r.variant == Variant::Definition(def))
            .unwrap_or_else(|| panic!("{state} {def:?}"));
        for (i, cell) in cells[2..14].iter().enumerate() {
            let key = format!("x{i}");
            match (cell.parse::<f64>(), typed.get(&key)) {
                (Ok(x), Some(r)) => assert!(close(r.value, x / 100.0), "{state} {key}"),
                (Err(_), None) => {}
                (x, r) => panic!("{state} {def:?} {key}: TARGETS {x:?}, typed {r:?}"),
            }
        }
    }
}

#[test]
fn typed_table_i_and_vi_are_the_transcription() {
    let Some(text) = targets() else { return };
    let keys = ["Z", "Zcr", "Q6", "Q6loc", "Q6loc_cr", "xcr", "ncr"];
    for cells in targets_table(&text, "## Table I ") {
        let dc: f64 = cells[2].parse().unwrap();
        let typed = row(&paper::TABLE_I, &cells[1], Variant::Cutoff(dc));
        for (key, cell) in keys.iter().zip(&cells[3..]) {
            // "(1.7 ± 0.3)e-2" and "12.36 ± 0.03".
            let (scale, cell) = match cell.strip_suffix(")e-2") {
                Some(c) => (1e-2, c.trim_start_matches('(')),
                None => (1.0, cell.as_str()),
            };
            let mut parts = cell.split(" ± ");
            let value: f64 = parts.next().unwrap().parse().unwrap();
            let err: Option<f64> = parts.next().map(|e| e.parse().unwrap());
            let r = typed.get(key).unwrap();
            assert!(close(r.value, value * scale), "{} {dc} {key}", cells[1]);
            assert_eq!(r.err.is_some(), err.is_some(), "{} {key}", cells[1]);
            if let (Some(a), Some(b)) = (r.err, err) {
                assert!(close(a, b * scale), "{} {dc} {key} error", cells[1]);
            }
        }
    }
    let vi = [
        "X1", "M1", "M2", "N2", "X1_2", "M1_2", "M2_2", "N3", "X1_3", "M1_3", "M2_3",
    ];
    for cells in targets_table(&text, "## Table VI") {
        let typed = row(
            &paper::TABLE_VI,
            &cells[1],
            Variant::Definition(Definition::I),
        );
        for (key, cell) in vi.iter().zip(&cells[2..]) {
            match (cell.parse::<f64>(), typed.get(key)) {
                (Ok(x), Some(r)) => assert!(close(r.value, x), "{} {key}", cells[1]),
                (Err(_), None) => assert_eq!(cell, "n.d."),
                (x, r) => panic!("{} {key}: TARGETS {x:?}, typed {r:?}", cells[1]),
            }
        }
    }
}

#[test]
fn typed_environments_are_the_transcription() {
    let Some(text) = targets() else { return };
    let dense = targets_table(&text, "| dc | (Q̂4, Q̂6) dense");
    let loose = targets_table(&text, "| dc | (Q̂4, Q̂6) for B");
    let pair = |c: &str| -> (f64, f64) {
        let (a, b) = c
            .trim_matches(|c| c == '(' || c == ')')
            .split_once(", ")
            .unwrap();
        (a.parse().unwrap(), b.parse().unwrap())
    };
    let check = |state: &str, dc: f64, cell: &str, rows: &[PaperRow]| {
        let parts: Vec<&str> = cell.split(" / ").collect();
        let typed = row(rows, state, Variant::Cutoff(dc));
        assert!(close(
            typed.get("dis").unwrap().value,
            parts[0].parse::<f64>().unwrap() / 100.0
        ));
        assert_eq!(parts[1], "<0.01");
        assert_eq!(typed.get("fcc").unwrap().value, 0.0);
        assert!(
            close(
                typed.get("hcp").unwrap().value,
                parts[2].parse::<f64>().unwrap() / 100.0
            ),
            "{state} {dc}"
        );
    };
    for cells in dense {
        let dc: f64 = cells[1].parse().unwrap();
        assert_eq!(paper::disordered_centre("A", dc), Some(pair(&cells[2])));
        for (state, cell) in ["A", "A'", "C"].iter().zip(&cells[3..6]) {
            check(state, dc, cell, &paper::TABLE_VII);
        }
    }
    for cells in loose {
        let dc: f64 = cells[1].parse().unwrap();
        assert_eq!(paper::disordered_centre("B", dc), Some(pair(&cells[2])));
        assert_eq!(paper::disordered_centre("D", dc), Some(pair(&cells[4])));
        check("B", dc, &cells[3], &paper::TABLE_VIII);
        check("D", dc, &cells[5], &paper::TABLE_VIII);
    }
}
