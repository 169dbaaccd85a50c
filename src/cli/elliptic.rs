//! `hitch elliptic`: a table of elliptic functions.

/// Arguments of `hitch elliptic`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Print the table.
pub fn run(_args: Args) -> anyhow::Result<()> {
    Ok(())
}
