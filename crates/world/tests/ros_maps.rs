//! ROS maps as `map_server` reads them (issue 16): a map turned by the
//! origin's yaw, and the `scale` and `raw` modes, on map files written
//! the way `map_saver` writes them (P5 images, `map.yaml` with six-decimal
//! numbers). The expected occupancy is computed here from the pixels and
//! the map_server rules, independently of the crate's rectangles.

use hitch_world::ros::{LETHAL, Mode, UNKNOWN};
use hitch_world::{MapYaml, Scenario};
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hitch-ros-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A `w × h` P5 image as `map_saver` writes it.
fn write_pgm(dir: &Path, name: &str, w: usize, h: usize, px: &[u8]) {
    let mut bytes =
        format!("P5\n# CREATOR: map_saver.cpp 0.050 m/pix\n{w} {h}\n255\n").into_bytes();
    bytes.extend(px);
    std::fs::write(dir.join(name), bytes).unwrap();
}

fn scenario(dir: &Path, yaml: &str, extra: &str) -> Scenario {
    let text = format!(
        r#"
bounds = [-3.0, -3.0, 3.0, 3.0]
start = [-2.9, -2.9, 0.0]
goal = [-2.85, -2.9, 0.0]
[vehicle]
kind = "car"
turning_radius = 0.2
footprint = {{ shape = "disk", radius = 0.01 }}
[map]
yaml = "{yaml}"
{extra}
"#
    );
    Scenario::from_toml(&text, dir, "ros.toml").unwrap()
}

/// Deterministic pixels: 0 (occupied), 254 (free), 205 (unknown).
fn pixels(w: usize, h: usize) -> Vec<u8> {
    (0..w * h)
        .map(|k| match (k * 2_654_435_761usize) % 7 {
            0 | 1 => 0,
            2 => 205,
            _ => 254,
        })
        .collect()
}

/// A turned map: every probe point's occupancy in the world (and by
/// `occupied_at`) is that of the pixel it falls in, found by turning the
/// point back into the map's frame here.
#[test]
fn a_map_turned_by_its_origin_yaw_is_the_turned_pixels() {
    let dir = scratch("yaw");
    let (w, h, res) = (12usize, 9usize, 0.1);
    let px = pixels(w, h);
    write_pgm(&dir, "turned.pgm", w, h, &px);
    for yaw in [0.3, std::f64::consts::FRAC_PI_2, -2.0, 1.0, 3.0] {
        let origin = [-0.4, 0.2];
        std::fs::write(
            dir.join("turned.yaml"),
            format!(
                "image: turned.pgm\nresolution: {res:.6}\norigin: [{:.6}, {:.6}, {yaw:.6}]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n\n",
                origin[0], origin[1]
            ),
        )
        .unwrap();
        let yaw = format!("{yaw:.6}").parse::<f64>().unwrap();
        for (unknown, extra) in [(true, ""), (false, "unknown = \"free\"")] {
            let sc = scenario(&dir, "turned.yaml", extra);
            let map = sc.map.as_ref().unwrap();
            let (s, c) = yaw.sin_cos();
            let mut probes = 0;
            for i in 0..120 {
                for j in 0..120 {
                    let p = [-2.0 + 0.0331 * i as f64, -2.0 + 0.0337 * j as f64];
                    let (dx, dy) = (p[0] - origin[0], p[1] - origin[1]);
                    let (u, v) = ((c * dx + s * dy) / res, (-s * dx + c * dy) / res);
                    // Away from pixel edges (rounding decides there).
                    if (u - u.round()).abs() < 1e-6 || (v - v.round()).abs() < 1e-6 {
                        continue;
                    }
                    let want = if u < 0.0 || v < 0.0 || u >= w as f64 || v >= h as f64 {
                        false
                    } else {
                        let row = h - 1 - v.floor() as usize;
                        match px[row * w + u.floor() as usize] {
                            0 => true,
                            205 => unknown,
                            _ => false,
                        }
                    };
                    assert_eq!(sc.world.occupied(p[0], p[1]), want, "yaw {yaw}, {p:?}");
                    assert_eq!(map.occupied_at(p), want, "yaw {yaw}, {p:?}");
                    probes += usize::from(want);
                }
            }
            assert!(probes > 100, "yaw {yaw}: {probes} occupied probes");
        }
    }
    // A quarter turn by hand: pixel (col 0, bottom row) of a map with
    // origin (1, 1) turned by π/2 covers the square [0.9, 1] × [1, 1.1].
    let mut px = vec![254u8; w * h];
    px[(h - 1) * w] = 0;
    write_pgm(&dir, "one.pgm", w, h, &px);
    std::fs::write(
        dir.join("one.yaml"),
        "image: one.pgm\nresolution: 0.100000\norigin: [1.000000, 1.000000, 1.5707963267948966]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
    )
    .unwrap();
    let sc = scenario(&dir, "one.yaml", "");
    assert!(sc.world.occupied(0.95, 1.05));
    assert!(!sc.world.occupied(1.05, 1.05) && !sc.world.occupied(0.95, 0.95));
    assert!(!sc.world.occupied(0.85, 1.05) && !sc.world.occupied(0.95, 1.15));
    let _ = std::fs::remove_dir_all(&dir);
}

fn yaml(mode: Mode, negate: bool) -> MapYaml {
    let m = match mode {
        Mode::Scale => "mode: scale\n",
        Mode::Raw => "mode: raw\n",
        _ => "",
    };
    let text = format!(
        "image: m.pgm\n{m}resolution: 0.050000\norigin: [0.000000, 0.000000, 0.000000]\nnegate: {}\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
        u8::from(negate)
    );
    MapYaml::parse(&text, "m.yaml").unwrap()
}

/// Cell values of the three modes, by hand from map_server's rules.
#[test]
fn cell_values_follow_map_server_modes() {
    let t = yaml(Mode::Trinary, false);
    assert_eq!(t.mode, Mode::Trinary);
    // p = (255 − c)/255: 0 → 1 (occupied), 254 → 0.004 (free), 205 →
    // 0.196 (between the thresholds: unknown), 128 → 0.498 (unknown).
    assert_eq!(
        [0, 254, 205, 128].map(|c| t.value(c, 255)),
        [LETHAL, 0, UNKNOWN, UNKNOWN]
    );
    let s = yaml(Mode::Scale, false);
    // 128: 99 (0.498 − 0.196)/(0.65 − 0.196) = 65.9 → 66; 205: 0.0166 → 0.
    assert_eq!(
        [0, 254, 205, 128].map(|c| s.value(c, 255)),
        [LETHAL, 0, 0, 66]
    );
    // negate: c ↦ 255 − c.
    assert_eq!(yaml(Mode::Scale, true).value(127, 255), 66);
    let r = yaml(Mode::Raw, false);
    assert_eq!(
        [0, 50, 99, 100, 254, 255].map(|c| r.value(c, 255)),
        [0, 50, 99, 100, 254, 255]
    );
    assert_eq!(yaml(Mode::Raw, true).value(155, 255), 100);
    // A 16-bit image scales to 255.
    assert_eq!(r.value(65535, 65535), 255);
    assert_eq!(t.value(0, 65535), LETHAL);
}

/// `scale` and `raw` maps load: scale costs are free, raw 100 and above
/// occupied, raw 255 unknown (occupied unless `unknown = "free"`).
#[test]
fn scale_and_raw_maps_load_as_costmap_2d_reads_them() {
    let dir = scratch("modes");
    let (w, h) = (6usize, 1usize);
    // Raw as nav2's map_saver writes it (`--mode raw`): 0 free, 100
    // occupied, 255 unknown, and two costs.
    write_pgm(&dir, "raw.pgm", w, h, &[0, 100, 255, 40, 99, 180]);
    std::fs::write(
        dir.join("raw.yaml"),
        "image: raw.pgm\nmode: raw\nresolution: 0.100000\norigin: [0.000000, 0.000000, 0.000000]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.25\n",
    )
    .unwrap();
    let at = |k: usize| (0.05 + 0.1 * k as f64, 0.05);
    for (extra, unknown) in [("", true), ("unknown = \"free\"", false)] {
        let sc = scenario(&dir, "raw.yaml", extra);
        let occ: Vec<bool> = (0..w)
            .map(|k| sc.world.occupied(at(k).0, at(k).1))
            .collect();
        assert_eq!(occ, [false, true, unknown, false, false, true], "raw");
    }
    // Scale: 0 occupied, 254 free, 205 and 128 costs (free), in trinary
    // the same grey levels are unknown (occupied by default).
    write_pgm(&dir, "scale.pgm", w, h, &[0, 254, 205, 128, 60, 254]);
    for (mode, want) in [
        ("mode: scale\n", [true, false, false, false, true, false]),
        ("", [true, false, true, true, true, false]),
    ] {
        std::fs::write(
            dir.join("scale.yaml"),
            format!("image: scale.pgm\n{mode}resolution: 0.100000\norigin: [0.000000, 0.000000, 0.000000]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"),
        )
        .unwrap();
        let sc = scenario(&dir, "scale.yaml", "");
        let occ: Vec<bool> = (0..w)
            .map(|k| sc.world.occupied(at(k).0, at(k).1))
            .collect();
        assert_eq!(occ, want, "{mode:?}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
