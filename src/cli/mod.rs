//! Subcommand registry. To add a subcommand: write `src/cli/<name>.rs` with an
//! `Args` struct (clap `Args`) and `pub fn run(args: Args) -> anyhow::Result<()>`,
//! then add one variant to [`Command`] and one arm to [`run`].

use clap::{Parser, Subcommand};

pub(crate) mod car;
pub(crate) mod common;
pub(crate) mod elliptic;
pub(crate) mod engel;
pub(crate) mod output;
pub(crate) mod paper;
pub(crate) mod park;
pub(crate) mod plan;
pub(crate) mod se2;
pub(crate) mod simulate;

/// Optimal motion planning for a car and a car with a trailer, by
/// sub-Riemannian geometry.
#[derive(Parser, Debug)]
#[command(name = "hitch", version, about, long_about = None)]
pub(crate) struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Print a table of Jacobi elliptic functions and integrals.
    #[command(allow_negative_numbers = true)]
    Elliptic(elliptic::Args),
    /// Simulate the robot with a trailer under a control table (JSON or CSV).
    #[command(allow_negative_numbers = true)]
    Simulate(simulate::Args),
    /// Shortest forward path of the car between two poses (Dubins).
    #[command(allow_negative_numbers = true)]
    Dubins(car::Args),
    /// Shortest forward path of the car to a point, final heading free (Markov).
    #[command(allow_negative_numbers = true)]
    Markov(car::Args),
    /// Shortest path of the car driving forward and backward (Reeds–Shepp).
    #[command(allow_negative_numbers = true)]
    ReedsShepp(car::RsArgs),
    /// Optimal geodesic of the Engel group from 0 to a point x,y,z,v.
    #[command(allow_negative_numbers = true)]
    Engel(engel::Args),
    /// The seed paper's eight examples: table (Markdown, JSON) and SVGs.
    #[command(allow_negative_numbers = true)]
    Paper(paper::Args),
    /// Plan a motion of the robot with a trailer between two poses.
    #[command(allow_negative_numbers = true)]
    Park(park::Args),
    /// Change the trailer angle only (x = y = θ = 0 at both ends).
    #[command(allow_negative_numbers = true)]
    Repark(park::RepArgs),
    /// Optimal differential-drive path (sub-Riemannian geodesic on SE(2)).
    Se2(se2::Se2Args),
    /// Optimal Euler elastica of a given length (minimum ∫u²).
    #[command(allow_negative_numbers = true)]
    Elastica(se2::ElasticaArgs),
    /// Plan a collision-free path among obstacles from a scenario file (TOML).
    #[command(allow_negative_numbers = true)]
    Plan(plan::Args),
}

/// Run the parsed command line.
pub(crate) fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Elliptic(a) => elliptic::run(a),
        Command::Simulate(a) => simulate::run(a),
        Command::Dubins(a) => car::run_dubins(a),
        Command::Markov(a) => car::run_markov(a),
        Command::ReedsShepp(a) => car::run_reeds_shepp(a),
        Command::Engel(a) => engel::run(a),
        Command::Paper(a) => paper::run(a),
        Command::Park(a) => park::run(a),
        Command::Repark(a) => park::run_repark(a),
        Command::Se2(a) => se2::run_se2(a),
        Command::Elastica(a) => se2::run_elastica(a),
        Command::Plan(a) => plan::run(a),
    }
}
