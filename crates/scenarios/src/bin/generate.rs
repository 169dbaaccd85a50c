//! `generate --out DIR [--seed S] [--family NAME] [--count N]`: writes the
//! family problems (scenario TOML files and their maps) under
//! `DIR/<family>/`. The committed set is
//! `generate --out scenarios/families` (seed 14, every family at its
//! committed count).

use std::path::PathBuf;
use std::process::ExitCode;

fn run() -> Result<(), String> {
    let mut out: Option<PathBuf> = None;
    let mut seed = hitch_scenarios::SEED;
    let mut family: Option<String> = None;
    let mut count: Option<usize> = None;
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        let mut val = || it.next().ok_or_else(|| format!("{a} needs a value"));
        match a.as_str() {
            "--out" => out = Some(PathBuf::from(val()?)),
            "--seed" => {
                let v = val()?;
                seed = v.parse().map_err(|e| format!("--seed {v}: {e}"))?;
            }
            "--family" => family = Some(val()?),
            "--count" => {
                let v = val()?;
                count = Some(v.parse().map_err(|e| format!("--count {v}: {e}"))?);
            }
            "-h" | "--help" => {
                println!("generate --out DIR [--seed S] [--family NAME] [--count N]");
                for f in hitch_scenarios::FAMILIES {
                    println!("  {:14} {:3}  {}", f.name, f.count, f.about);
                }
                return Ok(());
            }
            s => return Err(format!("unexpected argument {s} (see --help)")),
        }
    }
    let out = out.ok_or("--out DIR is required")?;
    let problems = match family {
        None if count.is_none() => hitch_scenarios::generate_all(seed),
        None => {
            let mut v = Vec::new();
            for f in hitch_scenarios::FAMILIES {
                v.extend(
                    hitch_scenarios::generate_family(f.name, seed, count.unwrap_or(f.count))
                        .map_err(|e| e.to_string())?,
                );
            }
            Ok(v)
        }
        Some(name) => {
            let n = match count {
                Some(n) => n,
                None => hitch_scenarios::FAMILIES
                    .iter()
                    .find(|f| f.name == name)
                    .map_or(0, |f| f.count),
            };
            hitch_scenarios::generate_family(&name, seed, n)
        }
    }
    .map_err(|e| e.to_string())?;
    let files = hitch_scenarios::write(&problems, &out).map_err(|e| e.to_string())?;
    println!("{} problems written under {}", files.len(), out.display());
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("generate: {e}");
            ExitCode::FAILURE
        }
    }
}
