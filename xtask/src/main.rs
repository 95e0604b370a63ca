//! `cargo xtask`: reproduction pipelines and benchmarks of isopack.
//!
//! `main` only dispatches; each task lives in its own module.

mod bench_ed;
mod bench_md;
mod bench_neighbors;
mod bench_rigidity;
mod cpu_time;
mod figures;
mod reproduce;
mod slurm;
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
    /// Draw the paper's figures from finished packings written as LAMMPS dumps.
    FiguresFromDumps(figures::FiguresFromDumpsArgs),
    /// Run a benchmark and print one JSON object per line (md, ed, neighbors, rigidity).
    Bench {
        /// Which benchmark to run.
        target: String,
        /// Options of `bench md`.
        #[command(flatten)]
        md: bench_md::BenchMdArgs,
    },
}

fn main() -> anyhow::Result<()> {
    match Cli::parse().task {
        Task::ReproduceTableIv(args) => reproduce::run(args),
        Task::Reproduce(args) => reproduce::select::run(args),
        Task::ReproduceTableIii(args) => table_iii::run(args),
        Task::FiguresFromDumps(args) => figures::run_from_dumps(args),
        Task::Bench { target, md } => match target.as_str() {
            // One arm per benchmark module: `"md" => bench_md::run(),`
            "ed" => bench_ed::run(),
            "md" => bench_md::run(&md),
            "neighbors" => bench_neighbors::run(),
            "rigidity" => bench_rigidity::run(),
            other => anyhow::bail!("unknown benchmark `{other}`"),
        },
    }
}
