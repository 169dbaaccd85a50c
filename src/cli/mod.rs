//! Subcommand registry. To add a subcommand: write `src/cli/<name>.rs` with an
//! `Args` struct (clap `Args`) and `pub fn run(args: Args) -> anyhow::Result<()>`,
//! then add one variant to [`Command`] and one arm to [`run`].

use clap::{Parser, Subcommand};

pub(crate) mod car;
pub(crate) mod common;
pub(crate) mod elliptic;
pub(crate) mod engel;
pub(crate) mod figure;
pub(crate) mod output;
pub(crate) mod paper;
pub(crate) mod park;
pub(crate) mod plan;
pub(crate) mod progress;
pub(crate) mod se2;
pub(crate) mod simulate;
pub(crate) mod steer;
pub(crate) mod time_optimal;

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
    #[command(after_help = "Example:\n  hitch elliptic --mc 1e-12 --u 0,1,10")]
    Elliptic(elliptic::Args),
    /// Simulate the robot with a trailer under a control table (JSON or CSV).
    #[command(allow_negative_numbers = true)]
    #[command(after_help = "Example:\n  hitch simulate controls.csv --lr 1 --lt 2 --json")]
    Simulate(simulate::Args),
    /// Shortest forward path of the car between two poses (Dubins).
    #[command(allow_negative_numbers = true)]
    #[command(
        after_help = "Example:\n  hitch dubins --from 0,0,0 --to 3,1,pi/2 --radius 1 --svg dubins.svg"
    )]
    Dubins(car::Args),
    /// Shortest forward path of the car to a point, final heading free (Markov).
    #[command(allow_negative_numbers = true)]
    #[command(after_help = "Example:\n  hitch markov --from 0,0,0 --to 3,-2 --radius 1")]
    Markov(car::Args),
    /// Shortest path of the car driving forward and backward (Reeds–Shepp).
    #[command(allow_negative_numbers = true)]
    #[command(
        after_help = "Example:\n  hitch reeds-shepp --to -1,2,pi/3 --ds 0.05 --format csv > path.csv"
    )]
    ReedsShepp(car::RsArgs),
    /// Optimal geodesic of the Engel group from 0 to a point x,y,z,v.
    #[command(allow_negative_numbers = true)]
    #[command(after_help = "Example:\n  hitch engel --to 1,0.5,0.3,0.2 --svg engel.svg")]
    Engel(engel::Args),
    /// The seed paper's eight examples: table (Markdown, JSON) and SVGs.
    #[command(allow_negative_numbers = true)]
    #[command(after_help = "Example:\n  hitch paper --out paper/")]
    Paper(paper::Args),
    /// Plan a motion of the robot with a trailer between two poses.
    #[command(allow_negative_numbers = true)]
    #[command(
        after_help = "Example:\n  hitch park --lr 1 --lt 4 --from 0,0,0,pi/3 --to -1,1,pi/2,0 --format json --v-max 0.5"
    )]
    Park(park::Args),
    /// Change the trailer angle only (x = y = θ = 0 at both ends).
    #[command(allow_negative_numbers = true)]
    #[command(
        after_help = "Example:\n  hitch repark --lr 0 --lt 2 --from-phi pi/4 --to-phi pi/2 --svg repark.svg"
    )]
    Repark(park::RepArgs),
    /// Optimal differential-drive path (sub-Riemannian geodesic on SE(2)).
    #[command(after_help = "Example:\n  hitch se2 --to 0,1,0 --json")]
    Se2(se2::Se2Args),
    /// Optimal Euler elastica of a given length (minimum ∫u²).
    #[command(allow_negative_numbers = true)]
    #[command(after_help = "Example:\n  hitch elastica --to 0.5,0,0 --length 1 --svg elastica.svg")]
    Elastica(se2::ElasticaArgs),
    /// Plan a collision-free path among obstacles from a scenario file (TOML).
    #[command(allow_negative_numbers = true)]
    #[command(
        after_help = "Example:\n  hitch plan scenarios/parallel_parking.toml --svg plan.svg --ds 0.1 --format csv"
    )]
    Plan(plan::Args),
    /// Time-optimal motion of the trailer (l_r = 0, l_t = 1, |u₁|, |u₂| ≤ 1).
    #[command(
        allow_negative_numbers = true,
        after_help = "Example:\n  hitch time-optimal --from 0,0,0,0 --to 0.6,0.3,0.2,0.1 --json --svg to.svg"
    )]
    TimeOptimal(time_optimal::Args),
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
        Command::TimeOptimal(a) => time_optimal::run(a),
    }
}
