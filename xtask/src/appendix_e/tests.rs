//! App. E's selection, cache and report at small n: mechanisms are the
//! divalent backbone beads by decreasing force (checked against the
//! contact records), taken one sample after the other; a test's result is
//! read back from its cache file instead of being run again; the counts,
//! the table and Fig. 12 are written and the PNG decodes.

use isopack_md::{dense_frictional_workload, MdParams};
use isopack_prep::{ContactSet, Mechanism, MechanismTest};
use isopack_structure::{Backbone, Threshold};

use super::report::{self, Context};
use super::{divalent_by_force, round_robin, run_cached, Job, Level, Prepared};

fn mechanism(bead: u32) -> Mechanism {
    Mechanism {
        bead,
        partners: [bead + 1, bead + 2],
    }
}

#[test]
fn each_samples_best_mechanism_comes_first() {
    let ranked = vec![
        (0, vec![mechanism(10), mechanism(11), mechanism(12)]),
        (1, vec![mechanism(20)]),
        (2, vec![mechanism(30), mechanism(31)]),
    ];
    let chosen: Vec<(usize, u32)> = round_robin(ranked, 5)
        .into_iter()
        .map(|(s, m)| (s, m.bead))
        .collect();
    assert_eq!(chosen, [(0, 10), (1, 20), (2, 30), (0, 11), (2, 31)]);
}

/// A frictional packing of 108 beads with divalent backbone beads.
fn packing() -> isopack_core::Packing {
    dense_frictional_workload(108, 5).unwrap()
}

#[test]
fn mechanisms_are_the_divalent_beads_by_decreasing_force() {
    let packing = packing();
    let chosen = divalent_by_force(&packing).unwrap();
    assert!(!chosen.is_empty(), "the workload has divalent beads");
    let backbone =
        Backbone::identify(&packing, Threshold::paper(packing.material.friction())).unwrap();
    let force = |m: &Mechanism| {
        let c = (packing.contacts.iter())
            .find(|c| (c.i, c.j) == (m.bead.min(m.partners[0]), m.bead.max(m.partners[0])))
            .expect("the bead touches its partner");
        (c.normal_force * c.normal() + c.tangential).length()
    };
    for m in &chosen {
        assert_eq!(backbone.valence[m.bead as usize], 2);
    }
    let divalent = backbone.valence.iter().filter(|&&v| v == 2).count();
    assert!(chosen.len() <= divalent);
    for pair in chosen.windows(2) {
        assert!(force(&pair[0]) >= force(&pair[1]));
    }
}

#[test]
fn a_cached_test_is_read_back_and_the_report_is_written() {
    let out = std::env::temp_dir().join(format!("isopack-appendix-e-{}", std::process::id()));
    let dir = out.join("appendix-e");
    std::fs::create_dir_all(&dir).unwrap();
    let packing = packing();
    let mechanism = divalent_by_force(&packing).unwrap()[0];
    let level = Level {
        label: "1 kPa",
        stem: "1kpa",
        procedure: isopack_prep::Procedure::for_state(isopack_prep::State::D, 108, 10.0).unwrap(),
    };
    let sample = Prepared {
        level: 0,
        index: 0,
        params: MdParams::new(packing.material),
        packing,
        key: "0123".into(),
    };
    let mut done = Vec::new();
    for contacts in [ContactSet::PreExisting, ContactSet::All] {
        let job = Job {
            sample: 0,
            rank: 0,
            test: MechanismTest {
                mechanism,
                contacts,
                turns: 0.01,
                points_per_turn: 400,
            },
        };
        let first = run_cached(&dir, &level, &sample, &job).unwrap();
        assert!(first.seconds > 0.0, "run");
        let again = run_cached(&dir, &level, &sample, &job).unwrap();
        assert_eq!(again.seconds, 0.0, "read back");
        assert_eq!(again.run, first.run);
        done.push(first);
    }
    let context = Context {
        out: &out,
        levels: vec!["1 kPa", "10 kPa"],
        n: 108,
        samples: 1,
        planned: 4,
        tests: 1,
        turns: 0.01,
    };
    let md = report::write(&context, &done).unwrap();
    assert!(md.contains("2 of 4 tests done"), "{md}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("appendix-e.json")).unwrap())
            .unwrap();
    let tests: Vec<u64> = (json["rows"].as_array().unwrap().iter())
        .map(|r| r["tests"].as_u64().unwrap())
        .collect();
    assert_eq!(tests, [1, 1, 0, 0]);
    let png = std::fs::read(out.join("figure-12.png")).unwrap();
    let reader = png::Decoder::new(std::io::Cursor::new(png))
        .read_info()
        .unwrap();
    assert_eq!((reader.info().width, reader.info().height), (1560, 1000));
    assert!(out.join("figure-12.csv").exists() && out.join("figure-12.svg").exists());
    let _ = std::fs::remove_dir_all(&out);
}

/// `cargo xtask appendix-e ARGS…`, parsed as clap would.
fn parsed(args: &[&str]) -> super::AppendixEArgs {
    #[derive(clap::Parser)]
    struct Cli {
        #[command(flatten)]
        args: super::AppendixEArgs,
    }
    let argv = std::iter::once("appendix-e").chain(args.iter().copied());
    <Cli as clap::Parser>::try_parse_from(argv).unwrap().args
}

#[test]
fn bad_options_are_refused_before_any_work() {
    let out = std::env::temp_dir().join(format!("isopack-appendix-e-bad-{}", std::process::id()));
    let out = out.to_str().unwrap();
    for (args, names) in [
        (&["--n", "100"][..], "--n 100"),
        (&["--turns", "0"], "--turns 0"),
        (&["--turns", "NaN"], "--turns NaN"),
        (&["--tests", "0"], "--tests"),
        (&["--threads", "0"], "--threads 0"),
        (&["--slurm"], "--slurm"),
    ] {
        let all: Vec<&str> = args.iter().copied().chain(["--out", out]).collect();
        let error = super::run(parsed(&all)).unwrap_err().to_string();
        assert!(error.contains(names), "{args:?}: {error}");
    }
    assert!(
        !std::path::Path::new(out).exists(),
        "nothing written for bad options"
    );
}
