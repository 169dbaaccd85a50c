//! The committed set is what the generator writes, and every problem in it
//! loads with a free start and goal.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use hitch_scenarios::{FAMILIES, SEED, generate_all};
use hitch_world::{Scenario, Vehicle};

fn committed() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/families")
}

/// Every file under `dir`, relative, with its bytes.
fn tree(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(dir).unwrap().to_path_buf();
                out.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    out
}

#[test]
fn regenerated_set_equals_the_committed_files() {
    let problems = generate_all(SEED).unwrap();
    let tmp = std::env::temp_dir().join(format!("hitch-scenarios-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    hitch_scenarios::write(&problems, &tmp).unwrap();
    let fresh = tree(&tmp);
    let old = tree(&committed());
    let _ = std::fs::remove_dir_all(&tmp);
    let (a, b): (BTreeSet<_>, BTreeSet<_>) = (fresh.keys().collect(), old.keys().collect());
    assert_eq!(
        a, b,
        "file lists differ: regenerate with `cargo run --release -p hitch-scenarios --bin generate -- --out scenarios/families`"
    );
    for (k, v) in &fresh {
        assert!(
            old[k] == *v,
            "{} differs from the generator's output",
            k.display()
        );
    }
}

#[test]
fn every_committed_problem_loads_free_with_both_vehicles_per_family() {
    let root = committed();
    let mut total = 0;
    for f in FAMILIES {
        let files = hitch_scenarios::files(&root, f.name).unwrap();
        assert_eq!(files.len(), f.count, "{}", f.name);
        let (mut cars, mut trailers, mut trucks) = (0, 0, 0);
        for file in &files {
            // The loader rejects a start or goal that collides (check_free).
            let sc =
                Scenario::from_file(file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
            for (what, st) in [("start", sc.start), ("goal", sc.goal)] {
                for (fp, pose) in sc.vehicle.bodies(st) {
                    let c = sc.world.clearance(&fp, pose);
                    assert!(
                        c >= hitch_scenarios::START_CLEARANCE,
                        "{} {what}: clearance {c}",
                        file.display()
                    );
                }
            }
            match sc.vehicle {
                Vehicle::Car { .. } => cars += 1,
                Vehicle::Trailer { phi_max, l_r, .. } => {
                    assert!((0.8..=1.3).contains(&phi_max) && l_r >= 0.0);
                    trailers += 1;
                }
                Vehicle::Truck {
                    wheelbase,
                    max_steer,
                    max_steer_rate,
                    hitch_offset,
                    trailer_length,
                    phi_max,
                    tractor,
                    trailer,
                } => {
                    // A consistent vehicle by the tractor crate's own check,
                    // within the family's ranges (or one of its presets).
                    let t = hitch_tractor::Tractor {
                        wheelbase,
                        max_steer,
                        max_steer_rate,
                        hitch_offset,
                        trailer_length,
                        phi_max,
                        tractor_body: tractor,
                        trailer_body: trailer,
                    };
                    t.validate()
                        .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
                    let preset = [
                        hitch_tractor::Tractor::car_with_caravan(),
                        hitch_tractor::Tractor::semi_trailer(),
                        hitch_tractor::Tractor::farm_tractor(),
                    ]
                    .contains(&t);
                    let r = t.min_radius();
                    assert!(
                        preset
                            || ((2.5..=4.5).contains(&wheelbase)
                                && (5.0 - 1e-9..=12.0 + 1e-9).contains(&r)
                                && (hitch_offset == 0.0 || (0.3..=1.2).contains(&hitch_offset))
                                && (3.0..=9.0).contains(&trailer_length)
                                && (0.8..=1.3).contains(&phi_max)),
                        "{}: {t:?}",
                        file.display()
                    );
                    assert_eq!(f.name, "truck", "{}", file.display());
                    trucks += 1;
                }
            }
        }
        if f.name == "truck" {
            assert!(cars + trailers == 0 && trucks == f.count, "{}", f.name);
        } else {
            assert!(
                cars > 0 && trailers > 0 && trucks == 0,
                "{}: {cars} cars, {trailers} trailers, {trucks} trucks",
                f.name
            );
        }
        total += files.len();
    }
    assert!(total >= 200, "{total} problems");
}

#[test]
fn large_map_is_1000_square_png_with_hundreds_of_obstacles() {
    let root = committed();
    let file = &hitch_scenarios::files(&root, "large-map").unwrap()[0];
    let sc = Scenario::from_file(file).unwrap();
    let map = sc.map.as_ref().unwrap();
    assert_eq!((map.width, map.height), (1000, 1000));
    // Connected occupied blobs (4-neighbour flood fill), an independent count.
    let mut seen = vec![false; map.width * map.height];
    let mut blobs = 0;
    for start in 0..seen.len() {
        if seen[start] || !map.occupied[start] {
            continue;
        }
        blobs += 1;
        let mut stack = vec![start];
        seen[start] = true;
        while let Some(k) = stack.pop() {
            let (r, c) = (k / map.width, k % map.width);
            let mut nb = Vec::new();
            if r > 0 {
                nb.push(k - map.width);
            }
            if r + 1 < map.height {
                nb.push(k + map.width);
            }
            if c > 0 {
                nb.push(k - 1);
            }
            if c + 1 < map.width {
                nb.push(k + 1);
            }
            for n in nb {
                if !seen[n] && map.occupied[n] {
                    seen[n] = true;
                    stack.push(n);
                }
            }
        }
    }
    assert!(blobs >= 200, "{blobs} obstacles");
    let png = std::fs::read(file.parent().unwrap().join("maps/large-1000.png")).unwrap();
    assert!(
        png.starts_with(b"\x89PNG") && png.len() < 200_000,
        "{} bytes",
        png.len()
    );
}

#[test]
fn unknown_family_is_a_typed_error() {
    let e = hitch_scenarios::generate_family("parking-lot", SEED, 1).unwrap_err();
    assert!(e.to_string().contains("parking-lot") && e.to_string().contains("corridor"));
}

#[test]
fn a_problem_does_not_depend_on_how_many_are_drawn() {
    for f in FAMILIES {
        let few = hitch_scenarios::generate_family(f.name, SEED, 3).unwrap();
        let all = hitch_scenarios::generate_family(f.name, SEED, 5).unwrap();
        for (a, b) in few.iter().zip(&all) {
            assert_eq!(a.toml, b.toml, "{} {}", f.name, a.index);
            assert!(a.maps == b.maps);
        }
        // Another seed draws other problems (the header, which names the
        // seed, left out).
        let body = |t: &str| -> String {
            t.lines()
                .filter(|l| !l.starts_with('#'))
                .collect::<Vec<_>>()
                .join("\n")
        };
        let other = hitch_scenarios::generate_family(f.name, SEED + 1, 1).unwrap();
        assert_ne!(body(&other[0].toml), body(&few[0].toml), "{}", f.name);
    }
}
