//! SIGKILL anywhere: ten runs, each in a fresh folder, killed at a seeded
//! random moment of the reference run's wall time or while the k-th
//! temporary file of an atomic write exists (a snapshot of the step cache,
//! a checkpoint, or a dump, table or JSON output), then restarted to the
//! end. After each kill every visible cache file (checkpoints included)
//! must read back; after each restart the folder must equal the reference,
//! byte for byte. Some kills must land in a compression after its first
//! checkpoint, so that some restarts go on from a checkpoint.

use std::path::Path;
use std::process::Child;
use std::time::{Duration, Instant};

use crate::common::{
    assert_cache_whole, assert_same_as_reference, reference, reproduce, scratch, succeed, SplitMix,
};

/// When to kill.
#[derive(Debug, Clone, Copy)]
enum Moment {
    /// After this long.
    After(Duration),
    /// When the `k`-th distinct temporary file is seen.
    Write(usize),
}

/// How a kill went: the process was still running, and whether a
/// temporary file existed at the kill.
struct Kill {
    killed: bool,
    during_write: bool,
}

fn temporaries(dir: &Path) -> Vec<String> {
    [dir.to_path_buf(), dir.join("cache")]
        .iter()
        .filter_map(|d| std::fs::read_dir(d).ok())
        .flatten()
        .filter_map(|e| {
            let name = e.ok()?.file_name().to_string_lossy().into_owned();
            name.contains(".tmp-").then_some(name)
        })
        .collect()
}

/// Whether the cache of `dir` holds a checkpoint of a step in progress.
fn has_checkpoint(dir: &Path) -> bool {
    std::fs::read_dir(dir.join("cache"))
        .into_iter()
        .flatten()
        .any(|e| e.is_ok_and(|e| e.path().extension().is_some_and(|x| x == "partial")))
}

/// Polls `child` until `moment` and kills it with SIGKILL.
fn kill_at(child: &mut Child, dir: &Path, moment: Moment) -> Kill {
    let start = Instant::now();
    let mut seen: Vec<String> = Vec::new();
    loop {
        if child.try_wait().expect("wait").is_some() {
            return Kill {
                killed: false,
                during_write: false,
            };
        }
        let now = temporaries(dir);
        for t in &now {
            if !seen.contains(t) {
                seen.push(t.clone());
            }
        }
        let due = match moment {
            Moment::After(d) => start.elapsed() >= d,
            Moment::Write(k) => seen.len() > k && !now.is_empty(),
        };
        if due {
            // Child::kill sends SIGKILL on Unix.
            child.kill().expect("kill");
            child.wait().expect("reaped");
            return Kill {
                killed: true,
                during_write: !now.is_empty(),
            };
        }
        std::thread::sleep(Duration::from_micros(100));
    }
}

#[test]
fn sigkill_at_ten_moments_then_restart_gives_the_reference_bits() {
    let wall = reference().wall;
    let mut rng = SplitMix(19);
    let (mut killed, mut during_write, mut mid_step) = (0, 0, 0);
    for trial in 0..10 {
        let moment = if trial % 3 == 2 {
            Moment::Write((rng.unit() * 20.0) as usize)
        } else {
            Moment::After(wall.mul_f64(0.05 + 0.9 * rng.unit()))
        };
        let dir = scratch(&format!("kill-{trial}"));
        let mut child = reproduce(&dir)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .expect("xtask starts");
        let kill = kill_at(&mut child, &dir, moment);
        killed += usize::from(kill.killed);
        during_write += usize::from(kill.during_write);
        let what = format!("trial {trial} ({moment:?})");
        assert_cache_whole(&dir, &what);
        mid_step += usize::from(has_checkpoint(&dir));
        succeed(&mut reproduce(&dir));
        assert_same_as_reference(&dir, &what);
        let _ = std::fs::remove_dir_all(&dir);
    }
    eprintln!(
        "kill: 10 trials, {killed} killed ({during_write} during a write, {mid_step} \
         resumed from a checkpoint), all restarts identical"
    );
    assert!(
        mid_step > 0,
        "no kill left a checkpoint: resumption untested"
    );
    assert!(
        killed >= 8,
        "only {killed} of 10 runs were still running at the kill"
    );
}
