//! `hitch-probe AREA NAME [ARGS…]`: the workspace's diagnostics.
//!
//! Each probe prints what it measured and the command that reproduces it;
//! the results tables (`crates/*/RESULTS.md`) quote these commands. Run as
//! `cargo run --release -p hitch-probe -- AREA NAME [ARGS…]`;
//! `cargo run --release -p hitch-probe -- list` names every probe.

mod car;
mod elliptic;
mod engel;
mod families;
mod planner;
mod se2;
mod steering;
mod world;

use anyhow::{Result, bail};

/// One probe: area, name, one line of what it measures, and its entry.
pub(crate) struct Probe {
    pub(crate) area: &'static str,
    pub(crate) name: &'static str,
    pub(crate) about: &'static str,
    pub(crate) run: fn(&[String]) -> Result<()>,
}

fn all() -> Vec<Probe> {
    let mut v = Vec::new();
    v.extend(elliptic::probes());
    v.extend(car::probes());
    v.extend(se2::probes());
    v.extend(engel::probes());
    v.extend(planner::probes());
    v.extend(world::probes());
    v.extend(families::probes());
    v.extend(steering::probes());
    v
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let probes = all();
    match args.as_slice() {
        [] => bail!("usage: hitch-probe AREA NAME [ARGS…]  (hitch-probe list names them)"),
        [l] if l == "list" => {
            for p in &probes {
                println!("{:10} {:18} {}", p.area, p.name, p.about);
            }
            Ok(())
        }
        [area, name, rest @ ..] => match probes.iter().find(|p| p.area == area && p.name == name) {
            Some(p) => (p.run)(rest),
            None => bail!("no probe {area} {name} (hitch-probe list names them)"),
        },
        [area] => bail!("{area}: name a probe (hitch-probe list)"),
    }
}
