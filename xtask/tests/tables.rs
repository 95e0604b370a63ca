//! `cargo xtask reproduce --table …` at n = 108, one sample: every
//! structure table is written as Markdown and as JSON of the documented
//! shape, and a second command finds its states in the cache; and
//! `reproduce --all` (issue 16) writes every table's JSON and every
//! figure's SVG (valid XML), PNG (decoded to its last pixel) and CSV.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

const TABLES: [&str; 7] = ["i", "ii", "v", "vi", "vii", "viii", "a-extra"];

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir
}

fn reproduce(out: &Path, what: &[&str]) -> String {
    let run = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .arg("reproduce")
        .args(what)
        .args([
            "--n",
            "108",
            "--samples",
            "1",
            "--max-time",
            "20",
            "--threads",
            "2",
        ])
        .arg("--out")
        .arg(out)
        .output()
        .expect("xtask starts");
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "xtask failed: {stderr}");
    String::from_utf8_lossy(&run.stdout).into_owned()
}

fn cache_files(out: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(out.join("cache"))
        .expect("cache folder")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn every_structure_table_is_written_and_parses() {
    let out = scratch("tables-small");
    // Table V first builds B, C and D (and A, C's base) ...
    let stdout = reproduce(&out, &["--table", "V"]);
    assert!(stdout.contains("Table V"), "{stdout}");
    let before = cache_files(&out);
    // ... so the rest needs only A' more.
    reproduce(&out, &["--table", "I,II,VI,VII,VIII,extra"]);
    let after = cache_files(&out);
    let new: Vec<&String> = after.iter().filter(|f| !before.contains(f)).collect();
    assert!(
        !new.is_empty() && new.len() <= 3,
        "new cache entries {new:?}"
    );
    for stem in TABLES {
        let md = std::fs::read_to_string(out.join(format!("table-{stem}.md"))).expect("markdown");
        assert!(
            md.contains("| state | variant | column | isopack | paper | Δ/SE |"),
            "{stem}"
        );
        let text = std::fs::read_to_string(out.join(format!("table-{stem}.json"))).expect("json");
        let js: serde_json::Value = serde_json::from_str(&text).expect("valid JSON");
        assert_eq!(js["n"], 108, "{stem}");
        assert_eq!(js["samples"], 1, "{stem}");
        assert!(js["provenance"]["seeds"].is_array(), "{stem}");
        let rows = js["rows"].as_array().expect("rows");
        assert!(!rows.is_empty(), "{stem}");
        for row in rows {
            assert!(row["state"].is_string(), "{stem}: {row}");
            let measured = row
                .as_object()
                .expect("row object")
                .iter()
                .filter(|(_, v)| v.get("mean").is_some() && v.get("std").is_some())
                .count();
            assert!(measured > 0, "{stem}: no measured column in {row}");
        }
    }
    // Definition II rows exist for every state of Table V; the only beads
    // left without contacts are the rattlers that found no rest.
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("table-v.json")).unwrap()).unwrap();
    let second: Vec<&serde_json::Value> = v["rows"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| r["definition"] == "II")
        .collect();
    assert_eq!(second.len(), 3);
    for row in second {
        let x0 = row["x0"]["mean"].as_f64().unwrap();
        let unsettled = row["unsettled"]["mean"].as_f64().unwrap();
        assert!((x0 * 108.0 - unsettled).abs() < 1e-9, "{row}");
    }
}

/// The figures `--all` draws: the paper's 1 to 11 (Fig. 12, App. E's
/// stability tests, is not made yet).
const FIGURES: std::ops::RangeInclusive<u32> = 1..=11;

/// Decodes the whole PNG (every row), returns its width and height.
fn decode_png(path: &Path) -> (u32, u32) {
    let file = std::fs::File::open(path).expect("PNG opens");
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut pixels = vec![0; reader.output_buffer_size().expect("PNG size fits")];
    let frame = reader
        .next_frame(&mut pixels)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    (frame.width, frame.height)
}

/// A CSV of a header and at least one data row, every row as wide as the
/// header (quoted fields count as one).
fn assert_csv(path: &Path) {
    let text = std::fs::read_to_string(path).expect("CSV");
    let width = |line: &str| {
        line.split('"')
            .step_by(2)
            .map(|p| p.matches(',').count())
            .sum::<usize>()
    };
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap_or_else(|| panic!("{} is empty", path.display()));
    let rows: Vec<&str> = lines.collect();
    assert!(!rows.is_empty(), "{}: no data", path.display());
    for row in rows {
        assert_eq!(width(row), width(header), "{}: `{row}`", path.display());
    }
}

#[test]
fn all_writes_every_table_and_figure_and_every_png_decodes() {
    let out = scratch("reproduce-all");
    let start = Instant::now();
    reproduce(&out, &["--all"]);
    eprintln!(
        "reproduce --all at n = 108, 1 sample: {:.1} s",
        start.elapsed().as_secs_f64()
    );
    let tables = TABLES.iter().chain(&["iii", "iv"]);
    for stem in tables {
        let path = out.join(format!("table-{stem}.json"));
        let text =
            std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let js: serde_json::Value = serde_json::from_str(&text).expect("valid JSON");
        assert_eq!(js["n"], 108, "{stem}");
        assert!(out.join(format!("table-{stem}.md")).is_file(), "{stem}");
    }
    for number in FIGURES {
        let file = |ext: &str| out.join(format!("figure-{number}.{ext}"));
        let svg = std::fs::read_to_string(file("svg")).expect("SVG");
        roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("figure {number}'s SVG: {e}"));
        let (width, height) = decode_png(&file("png"));
        assert!(
            width > 100 && height > 100,
            "figure {number}: {width}×{height}"
        );
        assert_csv(&file("csv"));
    }
    std::fs::remove_dir_all(&out).expect("scratch removed");
}
