//! What every table and JSON file records about the run that made it.

use std::process::Command;
use std::time::SystemTime;

use serde::Serialize;

/// The provenance of a run's outputs: enough to find the source, the
/// machine and the inputs again.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct RunProvenance {
    /// Version of isopack.
    pub isopack_version: String,
    /// Git revision of the source tree the program was built from, when
    /// `git` could tell.
    pub git_revision: Option<String>,
    /// The tree had uncommitted changes to tracked files.
    pub git_dirty: Option<bool>,
    /// Host name.
    pub host: String,
    /// Start of the run, UTC, RFC 3339.
    pub utc_time: String,
    /// The command line, one argument per entry.
    pub command_line: Vec<String>,
    /// Seeds of the samples.
    pub seeds: Vec<u64>,
    /// Numerics revision of the engines (isopack-prep's `ENGINE_REVISION`).
    pub engine_revision: u32,
}

impl RunProvenance {
    /// Captures the provenance of the running program: the command line from
    /// the environment, the host, the time now, and the git state of the
    /// source tree this crate was compiled from (`None` when `git` or the
    /// tree is not there, as for an installed binary).
    pub fn capture(seeds: Vec<u64>, engine_revision: u32) -> Self {
        let tree = env!("CARGO_MANIFEST_DIR");
        let git = |args: &[&str]| {
            Command::new("git")
                .arg("-C")
                .arg(tree)
                .args(args)
                .output()
                .ok()
                .filter(|o| o.status.success())
                .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        };
        let git_revision = git(&["rev-parse", "HEAD"]);
        let git_dirty = git_revision
            .as_ref()
            .and_then(|_| git(&["status", "--porcelain", "--untracked-files=no"]))
            .map(|s| !s.is_empty());
        RunProvenance {
            isopack_version: env!("CARGO_PKG_VERSION").to_string(),
            git_revision,
            git_dirty,
            host: host_name(),
            utc_time: humantime::format_rfc3339_seconds(SystemTime::now()).to_string(),
            command_line: std::env::args().collect(),
            seeds,
            engine_revision,
        }
    }

    /// One Markdown line: version, revision, host, time, command.
    pub fn markdown_line(&self) -> String {
        let revision = match (&self.git_revision, self.git_dirty) {
            (Some(r), Some(true)) => format!("{}-dirty", short(r)),
            (Some(r), _) => short(r).to_string(),
            (None, _) => "unknown revision".into(),
        };
        format!(
            "isopack {} ({revision}, engine revision {}), host {}, {}: `{}`",
            self.isopack_version,
            self.engine_revision,
            self.host,
            self.utc_time,
            self.command_line.join(" ")
        )
    }
}

fn short(revision: &str) -> &str {
    revision.get(..12).unwrap_or(revision)
}

/// The kernel's host name, else `$HOSTNAME`, else "unknown".
fn host_name() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .or_else(|| std::env::var("HOSTNAME").ok())
        .unwrap_or_else(|| "unknown".into())
}
