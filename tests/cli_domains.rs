//! Issue 19's edge cases of the command line: every input outside a
//! command's stated domain is a one-line error naming the flag and the
//! value (exit status 1), never a wrong answer with exit status 0; inputs
//! inside it are answered.

use std::process::{Command, Stdio};

fn hitch(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_hitch"))
        .args(args)
        .stdin(Stdio::null())
        .output()
        .expect("run the hitch binary")
}

/// `args` fail with exit status 1 and an error containing every `needle`.
fn refused(args: &[&str], needles: &[&str]) {
    let out = hitch(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
    assert!(out.stdout.is_empty(), "{args:?} printed an answer");
    assert!(
        err.starts_with("error:") && !err.contains("panicked"),
        "{args:?}: {err}"
    );
    for n in needles {
        assert!(err.contains(n), "{args:?}: {err:?} lacks {n:?}");
    }
}

fn answered(args: &[&str]) -> String {
    let out = hitch(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{args:?}: {err}");
    String::from_utf8(out.stdout).expect("UTF-8 output")
}

#[test]
fn car_queries_outside_the_domain_are_errors() {
    // Were: length 2.9976 (shorter than the straight line), length 0, NaN.
    refused(
        &["markov", "--to", "3,4", "--radius", "1e14"],
        &["--radius", "domain"],
    );
    refused(
        &["markov", "--to", "3,4", "--radius", "1e18"],
        &["--radius"],
    );
    refused(
        &["reeds-shepp", "--to", "1,1,0", "--radius", "1e308"],
        &["--radius"],
    );
    // Was: a path ending 8.8 m from its goal.
    refused(
        &["dubins", "--from", "0,0,1e20", "--to", "3,0,0"],
        &["--from θ"],
    );
    // Below the crate's tolerance: decided by rounding.
    refused(
        &["markov", "--to", "6e-7,8e-7", "--radius", "1e6"],
        &["1e-6 R"],
    );
    // Inside: the path ends on the goal.
    let out = answered(&["dubins", "--from", "0,0,1e6", "--to", "3,0,0", "--json"]);
    assert!(out.contains("\"path\""));
}

#[test]
fn se2_elastica_engel_elliptic_outside_the_domain_are_errors() {
    // Was: length 0.932 for a target √2 away.
    refused(&["se2", "--to", "1,1,0", "--alpha", "1e12"], &["--alpha"]);
    // Was: treated as 0 while dubins reduced it otherwise.
    refused(&["se2", "--to", "1,1,1e20"], &["--to θ"]);
    // Was: an optimum that misses its target.
    refused(
        &["elastica", "--to", "1,0,0", "--length", "1e10"],
        &["--length"],
    );
    // Were: length 0 with NaN controls, and length inf.
    refused(&["engel", "--to", "0,0,0,5e-324"], &["homogeneous size"]);
    refused(&["engel", "--to", "0,0,0,1e308"], &["homogeneous size"]);
    // Was: sn NaN and cn = -9.4e53.
    refused(
        &["elliptic", "--m", "0.9218626422552088", "--u", "1e20"],
        &["--u", "2^47 K"],
    );
    // Was: "m = 1 is outside [0, 1]", and clap's tip for the space form.
    refused(&["elliptic", "--mc", "-1e-300"], &["m_c = -"]);
    refused(&["elliptic", "--mc=-1e-300"], &["m_c = -"]);
    // Inside: answered and certified.
    answered(&["se2", "--to", "1,1,0", "--alpha", "2"]);
    answered(&["elastica", "--to", "0.5,0,0", "--length", "1"]);
    answered(&["engel", "--to", "0,0,0,1"]);
    answered(&["elliptic", "--m", "0.9218626422552088", "--u", "1e12"]);
}

#[test]
fn simulate_bounds_its_work_and_checks_its_options() {
    let dir = std::env::temp_dir().join(format!("hitch-cli-domains-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    let table = dir.join("controls.csv");
    std::fs::write(&table, "t,u1,u2\n0,1,0\n1,1,0.5\n").expect("a control table");
    let t = table.to_str().expect("UTF-8 path");
    let base = ["simulate", t, "--lr", "1", "--lt", "2"];
    let with = |extra: &[&'static str]| -> Vec<String> {
        base.iter().chain(extra).map(|s| s.to_string()).collect()
    };
    let cases: &[(&[&str], &str)] = &[
        // Were: a capacity-overflow panic and allocation aborts.
        (&["--samples", "18446744073709551615"], "--samples"),
        (&["--samples", "0"], "--samples"),
        (&["--poses", "1000000", "--svg", "/dev/null"], "--poses"),
        // Were accepted.
        (&["--phi-max", "0"], "--phi-max"),
        (&["--tol", "10"], "--tol"),
    ];
    for (extra, flag) in cases {
        let args = with(extra);
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        refused(&args, &[flag]);
    }
    let args = with(&["--samples", "5", "--json"]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    answered(&args);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn park_and_repark_check_their_domains_before_searching() {
    // Were: hangs past 30–60 s, or a limit ignored.
    refused(
        &[
            "park",
            "--lr",
            "0",
            "--lt",
            "2",
            "--from",
            "0,0,0,0",
            "--to",
            "1e6,0,0,0",
        ],
        &["--to", "domain"],
    );
    refused(
        &[
            "repark",
            "--lr",
            "1e20",
            "--lt",
            "2",
            "--from-phi",
            "0",
            "--to-phi",
            "1",
        ],
        &["--lr"],
    );
    refused(
        &[
            "repark",
            "--lr",
            "0",
            "--lt",
            "1e-8",
            "--from-phi",
            "0",
            "--to-phi",
            "1",
        ],
        &["--lt"],
    );
    for alpha in ["1e-8", "1e20"] {
        refused(
            &[
                "repark",
                "--lr",
                "1",
                "--lt",
                "2",
                "--from-phi",
                "0",
                "--to-phi",
                "1",
                "--alpha",
                alpha,
            ],
            &["--alpha"],
        );
    }
    for method in ["nilpotent", "improved"] {
        refused(
            &[
                "repark",
                "--lr",
                "1",
                "--lt",
                "2",
                "--from-phi",
                "0",
                "--to-phi",
                "1",
                "--phi-max",
                "-1",
                "--method",
                method,
            ],
            &["--phi-max -1"],
        );
    }
    refused(
        &[
            "repark",
            "--lr",
            "1",
            "--lt",
            "2",
            "--from-phi",
            "0",
            "--to-phi",
            "1",
            "--time-limit",
            "-1",
        ],
        &["--time-limit -1"],
    );
}

/// A time limit that has passed before the search starts (1 ns: the clock
/// starts after the one-off table build) stops every searching method of
/// `park` and `repark` with the time-limit error, whatever the weight (the
/// query of issue 19's overrun, `park --to 1,1,0,0 --alpha 1e-3`).
#[test]
fn park_and_repark_stop_at_a_passed_time_limit() {
    for method in ["improved", "exact", "optimal"] {
        refused(
            &[
                "park",
                "--lr",
                "1",
                "--lt",
                "4",
                "--from",
                "0,0,0,0",
                "--to",
                "1,1,0,0",
                "--alpha",
                "1e-3",
                "--time-limit",
                "1e-9",
                "--method",
                method,
            ],
            &["time limit"],
        );
        refused(
            &[
                "repark",
                "--lr",
                "1",
                "--lt",
                "2",
                "--from-phi",
                "0",
                "--to-phi",
                "1",
                "--time-limit",
                "1e-9",
                "--method",
                method,
            ],
            &["time limit"],
        );
    }
}

/// A trailer plan on a very large world (10 km square: Hybrid A*'s first
/// analytic expansion would run exact steering over 14 km) with a limit
/// that has passed before the first stage (1 ns: the Engel warm-up counts)
/// is the time-limit error, with no stage started and no exact steering
/// call made; the limit counts from the call, so this needs no clock in
/// the test.
#[test]
fn a_trailer_plan_past_its_limit_starts_no_stage() {
    let dir = std::env::temp_dir().join(format!("hitch-cli-limit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    let path = dir.join("huge_trailer.toml");
    std::fs::write(
        &path,
        r#"name = "huge"
bounds = [0.0, 0.0, 10000.0, 10000.0]
start = [10.0, 10.0, 0.0, 0.0]
goal = [9990.0, 9990.0, 0.0, 0.0]
[vehicle]
kind = "trailer"
l_r = 0.6
l_t = 2.5
phi_max = 1.2
robot = { shape = "rectangle", length = 2.0, width = 1.2, rear_overhang = 0.4 }
trailer = { shape = "rectangle", length = 3.0, width = 1.4, rear_overhang = 1.0 }
[[obstacles]]
kind = "disk"
center = [5000.0, 5000.0]
radius = 100.0
"#,
    )
    .expect("a scenario file");
    let p = path.to_str().expect("UTF-8 path");
    refused(
        &["plan", p, "--time-limit", "1e-9"],
        &["time limit", "not started", "0 exact steering calls"],
    );
    let _ = std::fs::remove_dir_all(&dir);
}
