//! `isopack info`: a snapshot's contents and provenance, a dump's contents
//! with its units from the sidecar or the command line; bad files named.

use std::fs;

use crate::common::{arg, export, fails_with, json, ok, scratch, small_a};

#[test]
fn snapshot_info_shows_contents_and_provenance() {
    let text = ok(&["info", arg(small_a())]).stdout;
    assert!(text.contains("(isopack snapshot)"), "{text}");
    assert!(text.contains("beads: 32"), "{text}");
    assert!(
        text.contains("made by: procedure A, step compress, seed 3"),
        "{text}"
    );
    // The steps in words, not the parameters' JSON.
    assert!(text.contains("\n  1. gas [key "), "{text}");
    assert!(text.contains("\n  2. compress [key "), "{text}");
    assert!(text.contains("equilibrium after "), "{text}");
    assert!(!text.contains("{\""), "{text}");
    let j = json(&ok(&["info", "--json", arg(small_a())]));
    assert_eq!(j["n"], 32);
    let l = j["box"].as_array().unwrap();
    let volume: f64 = l.iter().map(|x| x.as_f64().unwrap()).product();
    // Φ = n π a³ / (6 V).
    let phi = 32.0 * std::f64::consts::PI / 6.0 / volume;
    assert!((j["phi"].as_f64().unwrap() - phi).abs() < 1e-12);
    assert_eq!(j["material"]["mu"], 0.0);
    assert_eq!(j["provenance"]["seed"], 3);
    assert!(j["provenance"]["created_utc"]
        .as_str()
        .unwrap()
        .ends_with('Z'));
}

#[test]
fn a_dump_reads_with_its_sidecar_or_the_given_units() {
    let dir = scratch("info_dump");
    let dump = dir.join("A.dump");
    export(small_a(), "lammps", &dump);
    let ours = json(&ok(&["info", "--json", arg(small_a())]));
    let back = json(&ok(&["info", "--json", arg(&dump)]));
    assert_eq!(back["format"], "LAMMPS dump");
    assert_eq!(back["provenance"], serde_json::Value::Null);
    for key in ["n", "contacts", "box", "material"] {
        assert_eq!(ours[key], back[key], "{key}");
    }
    assert!((ours["phi"].as_f64().unwrap() - back["phi"].as_f64().unwrap()).abs() < 1e-12);
    let given = json(&ok(&[
        "info",
        "--json",
        arg(&dump),
        "--kappa",
        "1000",
        "--mu",
        "inf",
    ]));
    assert_eq!(given["material"]["kappa"], 1000.0);
    assert_eq!(given["material"]["mu"], "inf");
    fails_with(
        &["info", arg(&dump), "--kappa", "-1"],
        "invalid parameter `kappa` = -1: must be finite and > 0",
    );
    fails_with(
        &["info", arg(&dump), "--pressure", "0"],
        "invalid parameter `pressure` = 0",
    );
    fs::remove_file(isopack_units(&dump)).unwrap();
    fails_with(&["info", arg(&dump)], "the units of");
    fails_with(
        &["info", arg(small_a()), "--kappa", "5"],
        "--kappa applies to LAMMPS dumps",
    );
}

fn isopack_units(dump: &std::path::Path) -> std::path::PathBuf {
    let mut name = dump.as_os_str().to_owned();
    name.push(".units.json");
    name.into()
}

#[test]
fn bad_files_get_their_message() {
    let dir = scratch("info_bad");
    fails_with(&["info", arg(&dir.join("absent.isnap"))], "cannot read `");
    fails_with(&["info", arg(&dir.join("absent.isnap"))], "No such file");
    // A corrupt snapshot: one flipped payload byte.
    let corrupt = dir.join("corrupt.isnap");
    let mut bytes = fs::read(small_a()).unwrap();
    bytes[100] ^= 0x01;
    fs::write(&corrupt, bytes).unwrap();
    fails_with(&["info", arg(&corrupt)], "checksum mismatch");
    let other = dir.join("notes.txt");
    fs::write(&other, "hello").unwrap();
    fails_with(
        &["info", arg(&other)],
        "neither an isopack snapshot or checkpoint nor a LAMMPS text dump",
    );
    // A dump without radius, and wrong contact columns.
    let dump = dir.join("user.dump");
    fs::write(
        &dump,
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n0 3\n0 3\n0 3\nITEM: ATOMS id type x y z\n1 1 1 1 1\n2 1 1.99 1 1\n",
    )
    .unwrap();
    let no_radius = "user.dump`: no `radius` or `diameter` column";
    // The bead dump's problem comes before the missing contact dump.
    fails_with(&["info", arg(&dump), "--kappa", "39000"], no_radius);
    let contacts = dir.join("user.contacts.dump");
    fs::write(
        &contacts,
        "ITEM: NUMBER OF ENTRIES\n1\nITEM: BOX BOUNDS pp pp pp\n0 3\n0 3\n0 3\nITEM: ENTRIES c_1[1] c_1[2] c_1[3]\n1 2 0.5\n",
    )
    .unwrap();
    fails_with(&["info", arg(&dump), "--kappa", "39000"], no_radius);
    let with_radius = fs::read_to_string(&dump).unwrap().replace(
        "x y z\n1 1 1 1 1\n2 1 1.99 1 1",
        "x y z radius\n1 1 1 1 1 0.5\n2 1 1.99 1 1 0.5",
    );
    fs::write(&dump, with_radius).unwrap();
    let elsewhere = dir.join("elsewhere.dump");
    fs::copy(&dump, &elsewhere).unwrap();
    fails_with(
        &["info", arg(&elsewhere), "--kappa", "39000"],
        "no contact dump `",
    );
    fails_with(
        &["info", arg(&dump), "--kappa", "39000"],
        "columns `c_1[1] c_1[2] c_1[3]` are not isopack's",
    );
    fails_with(
        &[
            "info",
            arg(&dump),
            "--kappa",
            "39000",
            "--contact-columns",
            "i=1,j=2,fn=4",
        ],
        "names `column 4`",
    );
    let mapped = json(&ok(&[
        "info",
        "--json",
        arg(&dump),
        "--kappa",
        "39000",
        "--contact-columns",
        "i=1,j=2,fn=3",
    ]));
    assert_eq!(mapped["contacts"], 1);
    let typo = crate::common::isopack(&["info", arg(&dump), "--contact-columns", "i=1,q=2"]);
    assert_eq!(typo.code, 2, "a malformed mapping is a usage error");
    assert!(typo.stderr.contains("unknown field `q`"), "{}", typo.stderr);
}

/// A running preparation's checkpoint (`cache/*.partial`), copied while
/// the compression runs: `info` gives its packing as it stands and the
/// time, `export` writes it; a damaged one is refused naming the check.
#[test]
fn a_running_compressions_checkpoint_can_be_looked_at() {
    let dir = scratch("info_checkpoint");
    let out = dir.join("run");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_isopack"))
        .args(["prepare", "--state", "A", "--n", "108", "--max-time", "400"])
        .args(["--checkpoint-every", "0", "--out", arg(&out)])
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("isopack starts");
    let copy = dir.join("running.partial");
    let start = std::time::Instant::now();
    // The first checkpoint is the gas at t = 0: wait for a later one.
    let j = loop {
        assert!(
            child.try_wait().unwrap().is_none(),
            "finished before a checkpoint"
        );
        assert!(
            start.elapsed().as_secs() < 120,
            "no checkpoint after t = 0 in 2 min"
        );
        let cache = fs::read_dir(out.join("cache"))
            .into_iter()
            .flatten()
            .flatten();
        let partial = cache
            .map(|e| e.path())
            .find(|p| p.extension() == Some("partial".as_ref()));
        // A rename replaces the file: the copy reads one whole version.
        if partial.is_some_and(|p| fs::copy(&p, &copy).is_ok()) {
            let j = json(&ok(&["info", "--json", arg(&copy)]));
            if !j["format"].as_str().unwrap().ends_with("t = 0.0 τ") {
                break j;
            }
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    };
    let _ = child.kill();
    let _ = child.wait();
    assert!(
        j["format"]
            .as_str()
            .unwrap()
            .starts_with("isopack checkpoint at t = "),
        "{j}"
    );
    assert_eq!(j["n"], 108);
    let phi = j["phi"].as_f64().unwrap();
    assert!((0.45..0.7).contains(&phi), "Φ = {phi}: the gas compressing");
    export(&copy, "lammps", &dir.join("running.dump"));
    let mut bytes = fs::read(&copy).unwrap();
    let last = bytes.len() - 1;
    bytes[last] ^= 1;
    fs::write(&copy, bytes).unwrap();
    fails_with(&["info", arg(&copy)], "checksum");
}
