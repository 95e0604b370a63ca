//! `cargo xtask`: reproduction pipelines and benchmarks of isopack.
//!
//! `main` only dispatches; each task lives in its own module.

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(name = "xtask", about = "isopack reproduction and benchmark tasks")]
struct Cli {
    #[command(subcommand)]
    task: Task,
}

#[derive(Subcommand)]
enum Task {
    /// Build the A, B, C, D states of Agnolin & Roux (2007) and print Table IV.
    ReproduceTableIv,
}

fn main() -> anyhow::Result<()> {
    match Cli::parse().task {
        Task::ReproduceTableIv => {
            anyhow::bail!("reproduce-table-iv is not built yet (issue 5): no table is printed")
        }
    }
}
