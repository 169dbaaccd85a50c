//! Speed of the default method (`hitch plan` without `--method`: Laumond
//! for a car, `auto` for a robot with a trailer) on a small fixed subset
//! of the problem families in `scenarios/families` (crate
//! `hitch-scenarios`): the first car and the first trailer problem of
//! each family (problems 000 and 001), seed 0, under the report's time
//! limits (2 s car, 5 s trailer; a problem that fails is timed to its
//! failure). The whole set, every method, success rates and path quality:
//! `cargo run --release -p hitch-probe -- families report`.
//!
//! Run: `cargo bench --bench families -- --warm-up-time 1 --measurement-time 3`
//! (one family: append its name, e.g. `families/corridor`).
// criterion's macros define undocumented functions.
#![allow(missing_docs)]

use std::path::{Path, PathBuf};

use criterion::{Criterion, criterion_group, criterion_main};
use hitch::motion::{Options, plan};
use hitch::world::{Scenario, Vehicle};
use std::hint::black_box;

/// The first car and first trailer problem of every family folder, sorted.
fn subset() -> Vec<(String, PathBuf)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/families");
    let mut families: Vec<PathBuf> = std::fs::read_dir(&root)
        .unwrap_or_else(|e| panic!("{}: {e}", root.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_dir())
        .collect();
    families.sort();
    let mut out = Vec::new();
    for dir in families {
        let family = dir
            .file_name()
            .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
        let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect();
        files.sort();
        for kind in ["-car-", "-trailer-"] {
            if let Some(f) = files.iter().find(|f| f.to_string_lossy().contains(kind)) {
                out.push((family.clone(), f.clone()));
            }
        }
    }
    out
}

fn families(c: &mut Criterion) {
    hitch::planner::warm_up();
    let mut g = c.benchmark_group("families");
    g.sample_size(10);
    for (family, file) in subset() {
        let sc = match Scenario::from_file(&file) {
            Ok(s) => s,
            Err(e) => panic!("{}: {e}", file.display()),
        };
        let trailer = matches!(sc.vehicle, Vehicle::Trailer { .. });
        let opt = Options {
            time_limit: Some(if trailer { 5.0 } else { 2.0 }),
            ..Options::default()
        };
        let name = file
            .file_stem()
            .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
        g.bench_function(format!("{family}/{name}"), |b| {
            b.iter(|| plan(black_box(&sc), &opt).is_ok())
        });
    }
    g.finish();
}

criterion_group!(benches, families);
criterion_main!(benches);
