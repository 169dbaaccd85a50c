//! Regression tests of issue 19's world cases (bounded work, typed errors)
//! and of ROS `map.yaml` maps (issue 16). Every file is written to a fresh
//! temporary folder of the test (nothing tracked is touched).

use hitch_world::bitmap::Pgm;
use hitch_world::{Error, Obstacle, Scenario, World, geom};
use std::path::{Path, PathBuf};

const HEAD: &str = r#"
bounds = [0.0, 0.0, 20.0, 10.0]
start = [2.0, 5.0, 0.0]
goal = [15.0, 5.0, 0.0]
[vehicle]
kind = "car"
turning_radius = 2.0
footprint = { shape = "rectangle", length = 2.0, width = 1.0, rear_overhang = 0.5 }
"#;

/// A fresh folder under the target's temporary directory, per test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hitch-world-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn load(text: &str, base: &Path) -> Result<Scenario, Error> {
    Scenario::from_toml(text, base, "test.toml")
}

fn invalid_field(r: Result<Scenario, Error>) -> String {
    match r {
        Err(Error::Invalid { field, reason }) => format!("{field}: {reason}"),
        Err(e) => format!("other: {e}"),
        Ok(_) => "ok".into(),
    }
}

#[test]
fn arrays_with_extra_items_are_rejected() {
    let here = Path::new(".");
    let bad = HEAD.replace("[0.0, 0.0, 20.0, 10.0]", "[0.0, 0.0, 20.0, 10.0, 1.0, 2.0]");
    let e = load(&bad, here).unwrap_err().to_string();
    assert!(e.contains("4 numbers") && e.contains("6"), "{e}");
    let bad = HEAD.replace("[0.0, 0.0, 20.0, 10.0]", "[0,0,20,10,1,2,3,\"junk\"]");
    assert!(matches!(load(&bad, here), Err(Error::Parse { .. })));
    let disk =
        format!("{HEAD}[[obstacles]]\nkind = \"disk\"\ncenter = [8.0, 6.0, 7.0]\nradius = 1.0\n");
    let e = load(&disk, here).unwrap_err().to_string();
    assert!(e.contains("2 numbers") && e.contains('3'), "{e}");
    let poly = format!(
        "{HEAD}[[obstacles]]\nkind = \"polygon\"\npoints = [[8.0, 8.0], [9.0, 8.0, 1.0], [9.0, 9.0]]\n"
    );
    assert!(
        load(&poly, here)
            .unwrap_err()
            .to_string()
            .contains("2 numbers")
    );
    let map =
        format!("{HEAD}[map]\npath = \"m.pgm\"\nresolution = 0.1\norigin = [8.0, 6.0, 7.0]\n");
    let e = load(&map, here).unwrap_err().to_string();
    assert!(e.contains("2 numbers"), "{e}");
}

#[test]
fn map_files_that_are_not_regular_fail_at_once() {
    for path in ["/dev/zero", "/dev/null"] {
        if !Path::new(path).exists() {
            continue;
        }
        let text = format!("{HEAD}[map]\npath = \"{path}\"\nresolution = 0.1\n");
        match load(&text, Path::new(".")) {
            Err(Error::Io { message, .. }) => {
                assert!(message.contains("not a regular file"), "{message}")
            }
            other => panic!("{path}: {other:?}"),
        }
    }
    // A FIFO: opening it would block; the metadata check refuses it first.
    let dir = scratch("fifo");
    let fifo = dir.join("map.pgm");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if made.is_ok_and(|s| s.success()) {
        let text = format!("{HEAD}[map]\npath = \"map.pgm\"\nresolution = 0.1\n");
        match load(&text, &dir) {
            Err(Error::Io { message, .. }) => {
                assert!(message.contains("not a regular file"), "{message}")
            }
            other => panic!("fifo: {other:?}"),
        }
        // The scenario file itself is read the same way.
        assert!(matches!(Scenario::from_file(&fifo), Err(Error::Io { .. })));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn pgm_header_numbers_too_large_say_so() {
    let e = Pgm::parse(b"P5\n100000000000000000000000 1\n255\n\0", "big.pgm").unwrap_err();
    let e = e.to_string();
    assert!(e.contains("width") && e.contains("too large"), "{e}");
    let e = Pgm::parse(b"P5\n4 100000000000000000000000\n255\n\0", "big.pgm").unwrap_err();
    assert!(e.to_string().contains("height"), "{e}");
    let e = Pgm::parse(b"P5\n5000 5000\n255\n", "big.pgm").unwrap_err();
    assert!(e.to_string().contains("pixels"), "{e}");
}

#[test]
fn tiny_resolutions_name_the_resolution() {
    let dir = scratch("res");
    let pgm = Pgm {
        width: 4,
        height: 4,
        maxval: 255,
        pixels: vec![0; 16],
    };
    std::fs::write(dir.join("m.pgm"), pgm.to_p5()).unwrap();
    for res in ["1e-300", "1e-9"] {
        let text = format!("{HEAD}[map]\npath = \"m.pgm\"\nresolution = {res}\n");
        let f = invalid_field(load(&text, &dir));
        assert!(f.starts_with("map.resolution:"), "{res}: {f}");
    }
    // Far from the origin a resolution must be a usable fraction of it.
    let text = format!("{HEAD}[map]\npath = \"m.pgm\"\nresolution = 1e-5\norigin = [1e9, 0.0]\n");
    assert!(invalid_field(load(&text, &dir)).starts_with("map.resolution:"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn huge_worlds_and_overflowing_bounds_are_rejected() {
    let here = Path::new(".");
    let huge = HEAD.replace("[0.0, 0.0, 20.0, 10.0]", "[0.0, 0.0, 1e6, 1e6]");
    let f = invalid_field(load(&huge, here));
    assert!(
        f.starts_with("bounds:") && f.contains("MAX_WORLD_SQUARES"),
        "{f}"
    );
    let wide = HEAD.replace("[0.0, 0.0, 20.0, 10.0]", "[-1e308, -1e308, 1e308, 1e308]");
    assert!(invalid_field(load(&wide, here)).starts_with("bounds:"));
    assert!(World::new([-1e308, 0.0, 1e308, 1.0]).is_err());
}

#[test]
fn a_map_outside_the_bounds_adds_no_obstacles() {
    // A 2048² checkerboard (every pixel its own rectangle) placed beside
    // the bounds: nothing of it is kept.
    let dir = scratch("outside");
    let n = 2048;
    let pgm = Pgm {
        width: n,
        height: n,
        maxval: 255,
        pixels: (0..n * n)
            .map(|k| if (k / n + k % n) % 2 == 0 { 0 } else { 255 })
            .collect(),
    };
    std::fs::write(dir.join("board.pgm"), pgm.to_p5()).unwrap();
    let text =
        format!("{HEAD}[map]\npath = \"board.pgm\"\nresolution = 0.01\norigin = [100.0, 100.0]\n");
    let sc = load(&text, &dir).unwrap();
    assert_eq!(sc.world.obstacles().len(), sc.explicit_obstacles);
    // Overlapping the bounds in one corner: only the pixels there are
    // kept, and occupancy inside the bounds is that of the map.
    let text =
        format!("{HEAD}[map]\npath = \"board.pgm\"\nresolution = 0.01\norigin = [19.5, 9.5]\n");
    let e = load(&text, &dir);
    // The goal is clear; the corner is a checkerboard of 50 × 50 pixels.
    let sc = e.unwrap();
    let kept = sc.world.obstacles().len();
    assert!(kept > 0 && kept <= 52 * 52, "{kept}");
    let map = sc.map.as_ref().unwrap();
    for i in 0..40 {
        for j in 0..40 {
            let p = [
                19.5 + 0.0125 * i as f64 + 0.003,
                9.5 + 0.0125 * j as f64 + 0.003,
            ];
            if p[0] < 20.0 && p[1] < 10.0 {
                assert_eq!(sc.world.occupied(p[0], p[1]), map.occupied_at(p), "{p:?}");
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn polygon_caps_and_large_polygons() {
    // A 100 000-vertex star polygon is valid (and validated by the grid).
    let n = 100_000;
    let star: Vec<[f64; 2]> = (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            let r = 3.0
                + 0.5 * (7.0 * a).sin()
                + 0.3 * (20.0 / n as f64) * ((k * 7919) % 13) as f64 / 13.0;
            [10.0 + r * a.cos(), 5.0 + r * a.sin()]
        })
        .collect();
    assert!(geom::is_simple(&star));
    let mut w = World::new([0.0, 0.0, 20.0, 10.0]).unwrap();
    w.add(
        Obstacle::Polygon {
            points: star.clone(),
        },
        "star",
    )
    .unwrap();
    // A crossing at the end is found.
    let mut bad = star;
    bad.swap(10, n / 2);
    assert!(!geom::is_simple(&bad));
    let too_many = vec![[0.0, 0.0]; hitch_world::limits::MAX_POLYGON_VERTICES + 1];
    let e = w
        .add(Obstacle::Polygon { points: too_many }, "big")
        .unwrap_err();
    assert!(
        matches!(e, Error::Invalid { ref field, .. } if field == "big.points"),
        "{e}"
    );
}

/// A 10 × 8 map as `map_saver` writes it: P5, 0 occupied, 254 free, 205
/// unknown, with its `map.yaml`.
fn write_ros_map(dir: &Path, negate: bool) {
    let (w, h) = (10usize, 8usize);
    let mut px = vec![254u8; w * h];
    // Row 0 is the top (y from 0.7 to 0.8 with resolution 0.1).
    px[..w].fill(0); // the top row: a wall
    px[4 * w + 2] = 0; // row 4, column 2: a pillar
    px[6 * w + 7] = 205; // row 6, column 7: unknown
    if negate {
        px.iter_mut().for_each(|v| *v = 255 - *v);
    }
    let mut bytes =
        format!("P5\n# CREATOR: map_saver.cpp 0.100 m/pix\n{w} {h}\n255\n").into_bytes();
    bytes.extend(&px);
    std::fs::write(dir.join("lab.pgm"), bytes).unwrap();
    let yaml = format!(
        "image: lab.pgm\nresolution: 0.100000\norigin: [-0.500000, 1.000000, 0.000000]\nnegate: {}\noccupied_thresh: 0.65\nfree_thresh: 0.196\n\n",
        u8::from(negate)
    );
    std::fs::write(dir.join("lab.yaml"), yaml).unwrap();
}

const ROS_HEAD: &str = r#"
bounds = [-0.5, 1.0, 0.5, 1.8]
start = [-0.35, 1.15, 0.0]
goal = [-0.3, 1.15, 0.0]
[vehicle]
kind = "car"
turning_radius = 0.2
footprint = { shape = "disk", radius = 0.02 }
"#;

#[test]
fn ros_map_yaml_loads_with_thresholds_unknown_cells_and_inflation() {
    let dir = scratch("ros");
    for negate in [false, true] {
        write_ros_map(&dir, negate);
        let sc = load(&format!("{ROS_HEAD}[map]\nyaml = \"lab.yaml\"\n"), &dir).unwrap();
        let map = sc.map.as_ref().unwrap();
        assert_eq!((map.width, map.height), (10, 8));
        assert!((map.resolution - 0.1).abs() < 1e-15);
        // Pixel (col, row) centre: x = -0.5 + (col + 0.5)·0.1, y = 1.0 + (8 − row − 0.5)·0.1.
        let at = |col: f64, row: f64| [-0.5 + (col + 0.5) * 0.1, 1.0 + (8.0 - row - 0.5) * 0.1];
        let occ = |p: [f64; 2]| sc.world.occupied(p[0], p[1]);
        assert!(occ(at(3.0, 0.0)), "the wall (negate {negate})");
        assert!(occ(at(2.0, 4.0)), "the pillar");
        assert!(occ(at(7.0, 6.0)), "unknown is occupied by default");
        assert!(!occ(at(5.0, 3.0)) && !occ(at(1.0, 7.0)), "free");
        // Unknown as free.
        let sc = load(
            &format!("{ROS_HEAD}[map]\nyaml = \"lab.yaml\"\nunknown = \"free\"\n"),
            &dir,
        )
        .unwrap();
        assert!(!sc.world.occupied(at(7.0, 6.0)[0], at(7.0, 6.0)[1]));
        // Inflation by 0.15 m (1.5 pixels): the pillar's 8 neighbours
        // (centres within √2 pixels) join it, the pixels 2 away do not.
        let sc = load(
            &format!(
                "{ROS_HEAD}[map]\nyaml = \"lab.yaml\"\nunknown = \"free\"\ninflation = 0.15\n"
            ),
            &dir,
        )
        .unwrap();
        let occ = |p: [f64; 2]| sc.world.occupied(p[0], p[1]);
        assert!(occ(at(3.0, 5.0)) && occ(at(1.0, 3.0)));
        assert!(!occ(at(4.0, 4.0)) && !occ(at(2.0, 6.0)) && !occ(at(5.0, 5.0)));
    }
    // Fields of the yaml are errors naming the key.
    write_ros_map(&dir, false);
    let yaml = std::fs::read_to_string(dir.join("lab.yaml")).unwrap();
    for (from, to, want) in [
        (
            "origin: [-0.500000, 1.000000, 0.000000]",
            "origin: [-0.5, 1.0, 2e6]",
            "origin",
        ),
        (
            "origin: [-0.500000, 1.000000, 0.000000]",
            "origin: [-0.5, 1.0]",
            "origin",
        ),
        ("resolution: 0.100000", "resolution: -1", "resolution"),
        ("negate: 0", "negate: 2", "negate"),
        ("free_thresh: 0.196", "free_thresh: 0.9", "occupied_thresh"),
        ("negate: 0", "mode: grey", "mode"),
    ] {
        std::fs::write(dir.join("bad.yaml"), yaml.replace(from, to)).unwrap();
        let f = invalid_field(load(
            &format!("{ROS_HEAD}[map]\nyaml = \"bad.yaml\"\n"),
            &dir,
        ));
        assert!(f.contains(want), "{to}: {f}");
    }
    std::fs::write(
        dir.join("bad.yaml"),
        yaml.replace("negate: 0", "colour: red"),
    )
    .unwrap();
    let e = load(&format!("{ROS_HEAD}[map]\nyaml = \"bad.yaml\"\n"), &dir).unwrap_err();
    assert!(
        e.to_string().contains("colour") && e.to_string().contains("line 4"),
        "{e}"
    );
    // Scenario keys that the yaml sets, or both sources, are refused.
    let f = invalid_field(load(
        &format!("{ROS_HEAD}[map]\nyaml = \"lab.yaml\"\nresolution = 0.1\n"),
        &dir,
    ));
    assert!(f.starts_with("map.resolution"), "{f}");
    let f = invalid_field(load(
        &format!("{ROS_HEAD}[map]\nyaml = \"lab.yaml\"\npath = \"lab.pgm\"\n"),
        &dir,
    ));
    assert!(f.starts_with("map.yaml"), "{f}");
    let f = invalid_field(load(
        &format!("{ROS_HEAD}[map]\nyaml = \"lab.yaml\"\ninflation = -1.0\n"),
        &dir,
    ));
    assert!(f.starts_with("map.inflation"), "{f}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn distance_transform_is_exact() {
    // Against the brute-force minimum over all set pixels.
    let (w, h) = (23usize, 17usize);
    let set: Vec<bool> = (0..w * h)
        .map(|k| (k * 2654435761usize).is_multiple_of(29))
        .collect();
    let d = hitch_world::ros::distance_transform(w, h, &set);
    for y in 0..h {
        for x in 0..w {
            let mut best = f64::INFINITY;
            for (k, _) in set.iter().enumerate().filter(|e| *e.1) {
                {
                    let (dx, dy) = (x as f64 - (k % w) as f64, y as f64 - (k / w) as f64);
                    best = best.min(dx * dx + dy * dy);
                }
            }
            assert!(
                (d[y * w + x] - best).abs() <= 1e-9,
                "{x} {y}: {} vs {best}",
                d[y * w + x]
            );
        }
    }
    assert!(
        hitch_world::ros::distance_transform(3, 2, &[false; 6])
            .iter()
            .all(|v| v.is_infinite())
    );
}
