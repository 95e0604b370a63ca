//! `--slurm`: a run of independent samples as a SLURM job array (issue 18),
//! for every command that builds samples into a step cache (`cargo xtask
//! reproduce-table-iv`, `reproduce`, `reproduce-table-iii`, `isopack
//! prepare`). One array task per sample index runs this same command with
//! `--sample $SLURM_ARRAY_TASK_ID` into the shared step cache `DIR/cache`;
//! a collect job, submitted with `--dependency=afterok` on the array, runs
//! it once more without `--sample`, finds every step cached and writes
//! what the whole run writes (tables, figures, snapshots). The cache is
//! safe to share across hosts: every snapshot is written to a temporary
//! file named by host, pid and random bits and renamed into place
//! (`isopack_io`'s atomic writes), so a task killed by SLURM leaves only
//! finished steps and its resubmission resumes from the last of them.
//!
//! The tasks run a copy of the binary (`DIR/slurm/<binary>`), so a rebuild
//! cannot change the code under queued or running tasks. Nothing here
//! knows a command's own options: the task command is this process's
//! command line minus the SLURM options (and any the caller names).

use std::ffi::OsString;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{bail, Context};
use clap::{ArgGroup, Args};

/// Options of a run that is submitted to SLURM, or of one sample of it.
#[derive(Args, Debug, Default, Clone)]
#[command(group(ArgGroup::new("submit").args(["slurm", "slurm_dry_run"]).multiple(true)))]
pub struct SlurmArgs {
    /// Submit to SLURM: an sbatch job array (one task per sample, into the
    /// shared DIR/cache), then a job that collects the results after it.
    #[arg(long)]
    slurm: bool,
    /// Write the sbatch scripts into DIR/slurm/ (and the binary they run)
    /// without submitting them.
    #[arg(long)]
    slurm_dry_run: bool,
    /// SLURM partition of every job (sbatch --partition).
    #[arg(long, requires = "submit")]
    partition: Option<String>,
    /// SLURM account charged (sbatch --account).
    #[arg(long, requires = "submit")]
    account: Option<String>,
    /// Time limit of each job (sbatch --time: minutes, or [D-]HH:MM:SS).
    #[arg(long, requires = "submit")]
    time: Option<String>,
    /// Memory of each job (sbatch --mem: e.g. 4G).
    #[arg(long, requires = "submit")]
    mem: Option<String>,
    /// Cores of each job (sbatch --cpus-per-task); the jobs run with
    /// `--threads` set to it.
    #[arg(
        long,
        requires = "submit",
        default_value_t = 1,
        allow_negative_numbers = true
    )]
    cpus_per_task: usize,
    /// Run only sample K (seed + K), as one array task does: writes its
    /// steps into the cache and its per-sample files, no table.
    #[arg(long, conflicts_with = "submit", allow_negative_numbers = true)]
    sample: Option<usize>,
}

/// The options this module consumes: flags, then options with a value.
/// `--threads` is replaced by `--cpus-per-task` in the jobs' command.
const FLAGS: [&str; 2] = ["--slurm", "--slurm-dry-run"];
const VALUED: [&str; 7] = [
    "--partition",
    "--account",
    "--time",
    "--mem",
    "--cpus-per-task",
    "--sample",
    "--threads",
];

impl SlurmArgs {
    /// True when the run is to be submitted (or only written) for SLURM.
    pub fn submits(&self) -> bool {
        self.slurm || self.slurm_dry_run
    }

    /// Refuses MD threads (`--md-threads`) beyond the cores each job is
    /// given (`--cpus-per-task`), when submitting.
    pub fn check_md_threads(&self, md_threads: usize) -> anyhow::Result<()> {
        if self.submits() && md_threads > self.cpus_per_task {
            bail!(
                "--md-threads {md_threads} needs --cpus-per-task {md_threads} or more: each job gets --cpus-per-task cores (now {})",
                self.cpus_per_task
            );
        }
        Ok(())
    }

    /// The one sample to run (`--sample`), checked against `samples`.
    pub fn sample(&self, samples: usize) -> anyhow::Result<Option<usize>> {
        match self.sample {
            Some(k) if k >= samples => {
                bail!("--sample {k}: must be below --samples {samples} (samples 0..{samples})")
            }
            k => Ok(k),
        }
    }
}

/// What a command submits.
#[derive(Debug, Clone, Copy)]
pub struct Array<'a> {
    /// The command's output directory DIR: the scripts, their logs and the
    /// binary copy go into `DIR/slurm/`.
    pub out: &'a Path,
    /// Array tasks: task K runs sample K (`--sample K`).
    pub samples: usize,
    /// What the collect job writes, for the message: "the tables".
    pub collects: &'a str,
    /// Flags (without a value) of the command that the jobs must not
    /// repeat, because the submitting process did their work (`isopack
    /// prepare --fresh` empties the samples' cache once, not per job).
    pub done_here: &'a [&'a str],
}

/// Writes the job scripts and the binary copy into `DIR/slurm/` and, unless
/// `--slurm-dry-run`, submits them; returns what to tell the user: the job
/// ids and how to watch and resume them (or how to submit the scripts).
pub fn submit(args: &SlurmArgs, array: &Array<'_>) -> anyhow::Result<String> {
    let samples = array.samples;
    if args.cpus_per_task == 0 || args.cpus_per_task > 1024 {
        bail!(
            "--cpus-per-task {}: must be between 1 and 1024",
            args.cpus_per_task
        );
    }
    let dir = array.out.join("slurm");
    fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    let dir = dir
        .canonicalize()
        .with_context(|| format!("resolving {}", dir.display()))?;
    let binary = copy_binary(&dir)?;
    let command = task_command(
        &binary,
        std::env::args_os().skip(1),
        array.done_here,
        args.cpus_per_task,
    )?;
    let workdir = std::env::current_dir().context("reading the working directory")?;
    let jobs = Jobs {
        dir: &dir,
        workdir: &workdir,
        command: &command,
        sbatch_options: sbatch_options(args),
    };
    let script = dir.join("sample.sh");
    let collect = dir.join("collect.sh");
    isopack_io::write_text(&script, &jobs.array_script(samples))?;
    isopack_io::write_text(&collect, &jobs.collect_script())?;
    if args.slurm_dry_run {
        return Ok(format!(
            "written: {} (array of {samples} tasks) and {}; submit with\n  \
             sbatch --parsable {}\n  \
             sbatch --dependency=afterok:<array job id> --kill-on-invalid-dep=yes {}",
            script.display(),
            collect.display(),
            script.display(),
            collect.display()
        ));
    }
    let array_id = sbatch(&[], &script)?;
    let collect_id = sbatch(
        &[
            format!("--dependency=afterok:{array_id}"),
            "--kill-on-invalid-dep=yes".into(),
        ],
        &collect,
    )?;
    let d = dir.display();
    Ok(format!(
        "array job {array_id}: samples 0..{}, one task each (logs: {d}/sample-<K>.out)\n\
         collect job {collect_id}: {}, after every task succeeded (log: {d}/collect.out)\n\
         watch: squeue -j {array_id},{collect_id}   (finished jobs: sacct -j {array_id},{collect_id})\n\
         a task that failed or was killed resumes from its last cached step:\n  \
         sbatch --array=<K> {d}/sample.sh, then sbatch --dependency=afterok:<its job id> {d}/collect.sh",
        samples - 1,
        array.collects
    ))
}

/// The sbatch options of every job, from `--partition` etc.
fn sbatch_options(args: &SlurmArgs) -> Vec<String> {
    let named = [
        ("partition", &args.partition),
        ("account", &args.account),
        ("time", &args.time),
        ("mem", &args.mem),
    ];
    named
        .iter()
        .filter_map(|(name, value)| value.as_ref().map(|v| format!("--{name}={v}")))
        .chain([format!("--cpus-per-task={}", args.cpus_per_task)])
        .collect()
}

/// Copies the running binary into `dir`, under its own name, through a
/// temporary file and a rename: tasks already running keep the file they
/// started from.
fn copy_binary(dir: &Path) -> anyhow::Result<PathBuf> {
    let exe = std::env::current_exe().context("locating the running binary")?;
    let name = exe
        .file_name()
        .context("the running binary has no file name")?;
    let target = dir.join(name);
    let tmp = dir.join(format!(
        ".{}.tmp-{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    fs::copy(&exe, &tmp)
        .and_then(|_| fs::rename(&tmp, &target))
        .with_context(|| format!("copying {} to {}", exe.display(), target.display()))
        .inspect_err(|_| {
            let _ = fs::remove_file(&tmp);
        })?;
    Ok(target)
}

/// The jobs' command: `binary`, then `args` (this process's arguments)
/// without the SLURM options, `--threads` and the flags `done_here`, then
/// `--threads cpus`.
fn task_command(
    binary: &Path,
    args: impl IntoIterator<Item = OsString>,
    done_here: &[&str],
    cpus: usize,
) -> anyhow::Result<Vec<String>> {
    let mut command = vec![binary.display().to_string()];
    let mut args = args.into_iter();
    while let Some(arg) = args.next() {
        let Some(arg) = arg.to_str().map(str::to_owned) else {
            bail!("--slurm: an argument is not UTF-8: {arg:?}");
        };
        let name = arg.split_once('=').map_or(arg.as_str(), |(n, _)| n);
        if FLAGS.contains(&arg.as_str()) || done_here.contains(&arg.as_str()) {
            continue;
        }
        if VALUED.contains(&name) {
            if !arg.contains('=') {
                args.next(); // its value
            }
            continue;
        }
        command.push(arg);
    }
    command.extend(["--threads".to_owned(), cpus.to_string()]);
    Ok(command)
}

/// What both job scripts share.
struct Jobs<'a> {
    /// `DIR/slurm`, absolute.
    dir: &'a Path,
    /// Where the submitting command ran: relative paths in `command` are
    /// relative to it.
    workdir: &'a Path,
    command: &'a [String],
    sbatch_options: Vec<String>,
}

impl Jobs<'_> {
    /// The array: task K runs sample K.
    fn array_script(&self, samples: usize) -> String {
        let log = self.dir.join("sample-%a.out");
        self.script(
            &[
                format!("--array=0-{}", samples - 1),
                format!("--output={}", log.display()),
            ],
            " --sample \"$SLURM_ARRAY_TASK_ID\"",
        )
    }

    /// The collect job: the whole command, every step cached.
    fn collect_script(&self) -> String {
        let log = self.dir.join("collect.out");
        self.script(&[format!("--output={}", log.display())], "")
    }

    fn script(&self, own: &[String], tail: &str) -> String {
        let mut s = String::from("#!/bin/bash\n# Written by `... --slurm` (isopack).\n");
        let options = [
            "--job-name=isopack".to_owned(),
            format!("--chdir={}", self.workdir.display()),
        ];
        for o in options.iter().chain(own).chain(&self.sbatch_options) {
            s.push_str(&format!("#SBATCH {}\n", shell_quote(o)));
        }
        let words: Vec<String> = self.command.iter().map(|w| shell_quote(w)).collect();
        s.push_str(&format!("set -eu\nexec {}{tail}\n", words.join(" ")));
        s
    }
}

/// `word` as one shell word: bare when it is made of safe characters,
/// otherwise in single quotes (a `'` inside written `'\''`).
fn shell_quote(word: &str) -> String {
    let safe = |c: char| c.is_ascii_alphanumeric() || "-_./=:,+%@".contains(c);
    if !word.is_empty() && word.chars().all(safe) {
        word.to_owned()
    } else {
        format!("'{}'", word.replace('\'', "'\\''"))
    }
}

/// Submits `script` with `sbatch --parsable` and `options`; returns the
/// job id.
fn sbatch(options: &[String], script: &Path) -> anyhow::Result<u64> {
    let mut cmd = Command::new("sbatch");
    cmd.arg("--parsable").args(options).arg(script);
    let stdout = run_tool(&mut cmd)?;
    // `--parsable` prints `id` or `id;cluster`.
    let id = stdout.trim().split(';').next().unwrap_or_default();
    id.parse()
        .with_context(|| format!("{}: unexpected output {stdout:?}", show(&cmd)))
}

/// Runs `cmd` and returns its standard output; a failure names the command
/// line, its exit status and its standard error.
fn run_tool(cmd: &mut Command) -> anyhow::Result<String> {
    let out = cmd.output().with_context(|| {
        format!(
            "cannot run `{}` (is SLURM installed? --slurm-dry-run writes the scripts only)",
            show(cmd)
        )
    })?;
    if !out.status.success() {
        bail!(
            "`{}` failed ({}): {}",
            show(cmd),
            out.status,
            String::from_utf8_lossy(&out.stderr).trim()
        );
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

fn show(cmd: &Command) -> String {
    std::iter::once(cmd.get_program())
        .chain(cmd.get_args())
        .map(|a| shell_quote(&a.to_string_lossy()))
        .collect::<Vec<_>>()
        .join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn words(line: &str) -> Vec<OsString> {
        line.split(' ').map(OsString::from).collect()
    }

    #[test]
    fn the_task_command_drops_every_slurm_option_in_both_spellings() {
        let args = words(
            "reproduce-table-iv --slurm --n 108 --partition=short --account acct \
             --time 10 --mem=2G --threads 3 --cpus-per-task=2 --slurm-dry-run --out runs/x",
        );
        let command = task_command(Path::new("/d/xtask"), args, &[], 2).unwrap();
        assert_eq!(
            command.join(" "),
            "/d/xtask reproduce-table-iv --n 108 --out runs/x --threads 2"
        );
        let args = words("prepare --fresh --slurm --seeds 1..8 --out o");
        let command = task_command(Path::new("/d/isopack"), args, &["--fresh"], 1).unwrap();
        assert_eq!(
            command.join(" "),
            "/d/isopack prepare --seeds 1..8 --out o --threads 1"
        );
    }

    #[test]
    fn a_quoted_word_reads_back_through_the_shell() {
        for word in ["plain", "two words", "it's", "$HOME", "", "a\"b\\c"] {
            let out = Command::new("sh")
                .arg("-c")
                .arg(format!("printf %s {}", shell_quote(word)))
                .output()
                .unwrap();
            assert_eq!(String::from_utf8(out.stdout).unwrap(), word);
        }
    }

    #[test]
    fn the_array_script_runs_one_sample_per_task_with_the_options() {
        let command = vec![
            "/d/xtask".to_owned(),
            "--out".to_owned(),
            "my runs".to_owned(),
        ];
        let args = SlurmArgs {
            partition: Some("short".into()),
            mem: Some("2G".into()),
            cpus_per_task: 2,
            ..SlurmArgs::default()
        };
        let jobs = Jobs {
            dir: Path::new("/o/slurm"),
            workdir: Path::new("/w"),
            command: &command,
            sbatch_options: sbatch_options(&args),
        };
        let script = jobs.array_script(5);
        for line in [
            "#SBATCH --array=0-4",
            "#SBATCH --output=/o/slurm/sample-%a.out",
            "#SBATCH --chdir=/w",
            "#SBATCH --partition=short",
            "#SBATCH --mem=2G",
            "#SBATCH --cpus-per-task=2",
            "exec /d/xtask --out 'my runs' --sample \"$SLURM_ARRAY_TASK_ID\"",
        ] {
            assert!(script.lines().any(|l| l == line), "{line} in\n{script}");
        }
        let collect = jobs.collect_script();
        assert!(!collect.contains("--array") && !collect.contains("--sample"));
        assert!(collect.ends_with("exec /d/xtask --out 'my runs'\n"));
    }

    #[test]
    fn a_failing_tool_is_reported_with_its_command_status_and_stderr() {
        let mut cmd = Command::new("sh");
        cmd.args(["-c", "echo 'sbatch: error: invalid partition' >&2; exit 3"]);
        let error = run_tool(&mut cmd).unwrap_err().to_string();
        assert!(error.contains("`sh -c"), "{error}");
        assert!(error.contains("exit status: 3"), "{error}");
        assert!(error.contains("invalid partition"), "{error}");
        let missing = run_tool(&mut Command::new("/nonexistent/sbatch"));
        assert!(missing
            .unwrap_err()
            .to_string()
            .contains("is SLURM installed"));
    }

    #[test]
    fn a_sample_past_the_last_is_refused() {
        let args = SlurmArgs {
            sample: Some(4),
            ..SlurmArgs::default()
        };
        let error = args.sample(4).unwrap_err().to_string();
        assert!(error.contains("--sample 4"), "{error}");
        assert_eq!(args.sample(5).unwrap(), Some(4));
    }
}
