//! Subcommand registry. To add a subcommand: write `src/cli/<name>.rs` with an
//! `Args` struct (clap `Args`) and `pub fn run(args: Args) -> anyhow::Result<()>`,
//! then add one variant to [`Command`] and one arm to [`run`].

use clap::{Parser, Subcommand};

pub mod common;
pub mod elliptic;

/// Optimal motion planning for a car and a car with a trailer, by
/// sub-Riemannian geometry.
#[derive(Parser, Debug)]
#[command(name = "hitch", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Print a table of Jacobi elliptic functions and integrals.
    Elliptic(elliptic::Args),
}

/// Run the parsed command line.
pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Elliptic(a) => elliptic::run(a),
    }
}
