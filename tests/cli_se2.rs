//! The `hitch se2` and `hitch elastica` commands, run as a user would: the
//! binary built by cargo, JSON fields of the issue (`length`, `end`,
//! `minimizers`, `cusps`; `energy`, `end`, `optima`), SVG output and typed
//! errors. Reference values: the oracle points of `docs/math/se2-elastica.md`
//! ((0, 1, 0): d = 3.340383019, two minimisers) and the library itself.

use hitch::se2::{Pose, elastica, se2};
use std::process::{Command, Output};

fn hitch(args: &[&str]) -> Output {
    let out = Command::new(env!("CARGO_BIN_EXE_hitch"))
        .args(args)
        .output();
    // Invariant: cargo built the binary for this test.
    out.expect("run the hitch binary")
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = hitch(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("valid JSON on stdout")
}

fn num(v: &serde_json::Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} missing in {v}"))
}

fn end_error(v: &serde_json::Value, q: [f64; 3]) -> f64 {
    // `end` is a pose object like every pose of the schema; the legacy
    // array `legacy_end` (kept for hitch/1) says the same.
    let e = [
        num(&v["end"], "x"),
        num(&v["end"], "y"),
        num(&v["end"], "theta"),
    ];
    let legacy: Vec<f64> = v["legacy_end"]
        .as_array()
        .expect("legacy_end is an array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect();
    assert_eq!(legacy, e);
    let dth = hitch::se2::wrap_pi(e[2] - q[2]);
    (e[0] - q[0]).abs().max((e[1] - q[1]).abs()).max(dth.abs())
}

fn tmp(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("hitch-cli-se2-{}-{name}", std::process::id()))
}

#[test]
fn se2_json_oracle_point_and_weight() {
    // Sideways by one: on the C2 cut locus, two minimisers (`docs/math/se2-elastica.md`, §1.5).
    let v = json(&["se2", "--to", "0,1,0", "--json"]);
    assert!((num(&v, "length") - 3.340383019).abs() < 1e-8, "{v}");
    assert_eq!(v["minimizers"].as_u64(), Some(2));
    assert!(v["cusps"].as_u64().is_some());
    assert!(end_error(&v, [0.0, 1.0, 0.0]) < 1e-9);
    // α by the dilation of the plane, and the library agrees with the CLI.
    let v = json(&["se2", "--to", "1,0.5,-0.3", "--alpha", "2", "--json"]);
    let lib = se2::solve(Pose::new(0.5, 0.25, -0.3), 1.0)
        .unwrap()
        .distance();
    assert!(
        (num(&v, "length") - 2.0 * lib).abs() < 1e-9,
        "{v} vs 2·{lib}"
    );
    assert!(end_error(&v, [1.0, 0.5, -0.3]) < 1e-9);
    // `pi` in the pose: (x, y, π) is a C1 Maxwell point.
    let v = json(&["se2", "--to", "0.5,0.5,pi", "--json"]);
    assert!((num(&v, "length") - 3.295078338).abs() < 1e-8, "{v}");
    assert_eq!(v["minimizers"].as_u64(), Some(2));
}

#[test]
fn elastica_json_mirror_pair_and_scaling() {
    // (0.5, 0, 0) with L = 1: two mirror optima; J agrees with the library.
    let v = json(&["elastica", "--to", "0.5,0,0", "--length", "1", "--json"]);
    assert_eq!(v["optima"].as_u64(), Some(2), "{v}");
    let lib = elastica::solve(Pose::new(0.5, 0.0, 0.0), 1.0)
        .unwrap()
        .energy();
    assert!((num(&v, "energy") - lib).abs() < 1e-9 * lib);
    assert!(end_error(&v, [0.5, 0.0, 0.0]) < 1e-9);
    // J_L(q) = J₁(q/L)/L through the CLI.
    let a = json(&["elastica", "--to", "0.3,0.2,0.7", "--length", "1", "--json"]);
    let b = json(&["elastica", "--to", "0.6,0.4,0.7", "--length", "2", "--json"]);
    assert!((num(&a, "energy") - 2.0 * num(&b, "energy")).abs() < 1e-9 * num(&a, "energy"));
    assert!(end_error(&b, [0.6, 0.4, 0.7]) < 1e-9);
}

#[test]
fn svg_files_are_written() {
    for (args, name) in [
        (vec!["se2", "--to", "1,2,0.5"], "se2.svg"),
        (
            vec!["elastica", "--to", "0.3,-0.4,2", "--length", "1"],
            "el.svg",
        ),
    ] {
        let path = tmp(name);
        let p = path.to_string_lossy().to_string();
        let mut a = args.clone();
        a.extend(["--svg", p.as_str()]);
        let out = hitch(&a);
        assert!(
            out.status.success(),
            "{a:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let svg = std::fs::read_to_string(&path).expect("the SVG file exists");
        let _ = std::fs::remove_file(&path);
        assert!(
            svg.contains("<svg") && svg.trim_end().ends_with("</svg>"),
            "{name}"
        );
        assert!(
            svg.contains("<polyline") || svg.contains("<path"),
            "{name}: no curve"
        );
    }
}

#[test]
fn bad_input_fails_with_a_message() {
    for args in [
        vec!["elastica", "--to", "2,0,0", "--length", "1"],
        vec!["elastica", "--to", "0.1,0,0", "--length", "-1"],
        vec!["se2", "--to", "nan,0,0"],
        vec!["se2", "--to", "1,0,0", "--alpha", "0"],
        vec!["se2", "--to", "1,0"],
    ] {
        let out = hitch(&args);
        assert!(!out.status.success(), "{args:?} succeeded");
        assert!(!out.stderr.is_empty(), "{args:?}: no message");
    }
}
