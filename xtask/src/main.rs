//! `cargo xtask`: reproduction pipelines and benchmarks of isopack.
//!
//! `main` only dispatches; each task lives in its own module.

mod appendix_e;
mod bench_cores;
mod bench_ed;
mod bench_md;
mod bench_neighbors;
mod bench_rigidity;
mod bench_size;
mod cpu_time;
mod figures;
mod peak_memory;
mod reproduce;
mod run;
mod stdout;
mod table_iii;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(name = "xtask", about = "isopack reproduction and benchmark tasks")]
struct Cli {
    #[command(subcommand)]
    task: Task,
}

#[derive(Subcommand)]
enum Task {
    /// Build the states of Agnolin & Roux (2007) (A, A', B, C, D, Z) and print Table IV beside the paper.
    ReproduceTableIv(reproduce::ReproduceArgs),
    /// Any of the paper's tables (I–VIII, `extra`) and figures (1–12), or `--all`, from the same cached packings.
    Reproduce(reproduce::select::SelectArgs),
    /// Build Table III's D variants (other pressures, ζ, I_max; quasi-static compression from D) and any --variant of D, beside the paper.
    ReproduceTableIii(table_iii::TableIiiArgs),
    /// App. E's stability tests of divalent mechanisms and Fig. 12 (what `reproduce --figure 12` runs), with fewer tests or turns.
    AppendixE(appendix_e::AppendixEArgs),
    /// Draw the paper's figures from finished packings written as LAMMPS dumps.
    FiguresFromDumps(figures::FiguresFromDumpsArgs),
    /// Run a benchmark and print one JSON object per line (md, ed, neighbors, rigidity, cores).
    Bench {
        /// Which benchmark to run.
        target: String,
        /// rigidity only: time the backbone of this finished packing
        /// (`X-k.dump`, beside `X-k.contacts.dump`) instead of the FCC
        /// workload of --n beads.
        #[arg(long)]
        dump: Option<std::path::PathBuf>,
        /// The workload's size (every benchmark; ed and rigidity are FCC
        /// crystals, n = 4k³) and md's own options.
        #[command(flatten)]
        md: bench_md::BenchMdArgs,
    },
}

fn main() -> anyhow::Result<()> {
    match Cli::parse().task {
        Task::ReproduceTableIv(args) => reproduce::run(args),
        Task::Reproduce(args) => reproduce::select::run(args),
        Task::ReproduceTableIii(args) => table_iii::run(args),
        Task::AppendixE(args) => appendix_e::run(args),
        Task::FiguresFromDumps(args) => figures::run_from_dumps(args),
        Task::Bench {
            target,
            dump: Some(path),
            ..
        } => match target.as_str() {
            "rigidity" => bench_rigidity::run_dump(&path),
            other => anyhow::bail!("--dump applies to bench rigidity only, not `{other}`"),
        },
        Task::Bench { target, md, .. } => match target.as_str() {
            // One arm per benchmark module.
            "cores" => bench_cores::run(),
            "ed" => bench_ed::run(md.n),
            "md" => bench_md::run(&md),
            "neighbors" => bench_neighbors::run(md.n),
            "rigidity" => bench_rigidity::run(md.n),
            other => anyhow::bail!("unknown benchmark `{other}`"),
        },
    }
}
