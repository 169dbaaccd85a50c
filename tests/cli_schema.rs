//! Every subcommand's `--json` validated against `docs/schema/hitch-1.json`,
//! and the trajectory export (`--format csv`, `--ds`) checked against the
//! JSON it mirrors.
//!
//! The validator is the subset of JSON Schema the schema file uses (`type`,
//! `const`, `enum`, `required`, `properties`, `items`, `anyOf`, local
//! `$ref`), written here rather than taken from the `jsonschema` crate,
//! whose dependency tree (regex engines, an HTTP client for remote
//! references, …) would cost CI more build time than the whole CLI test
//! suite; a keyword the validator does not know fails the test, so the
//! schema cannot silently outgrow it.

use serde_json::Value;
use std::process::Command;

const KNOWN: &[&str] = &[
    "$schema",
    "$id",
    "title",
    "description",
    "type",
    "const",
    "enum",
    "required",
    "properties",
    "items",
    "anyOf",
    "$ref",
    "$defs",
];

fn resolve<'a>(root: &'a Value, r: &str) -> &'a Value {
    let path = r.strip_prefix("#/").expect("local $ref");
    path.split('/').fold(root, |v, k| &v[k])
}

fn validate(root: &Value, schema: &Value, v: &Value, at: &str, errs: &mut Vec<String>) {
    let Some(obj) = schema.as_object() else {
        errs.push(format!("{at}: schema is not an object"));
        return;
    };
    for k in obj.keys() {
        assert!(
            KNOWN.contains(&k.as_str()),
            "schema keyword {k} not supported"
        );
    }
    if let Some(r) = obj.get("$ref").and_then(Value::as_str) {
        validate(root, resolve(root, r), v, at, errs);
    }
    if let Some(t) = obj.get("type").and_then(Value::as_str) {
        let ok = match t {
            "object" => v.is_object(),
            "array" => v.is_array(),
            "string" => v.is_string(),
            "number" => v.is_number(),
            "integer" => v.is_u64() || v.is_i64(),
            "boolean" => v.is_boolean(),
            _ => panic!("type {t}"),
        };
        if !ok {
            errs.push(format!("{at}: {v} is not of type {t}"));
            return;
        }
    }
    if let Some(c) = obj.get("const")
        && c != v
    {
        errs.push(format!("{at}: {v} != {c}"));
    }
    if let Some(e) = obj.get("enum").and_then(Value::as_array)
        && !e.contains(v)
    {
        errs.push(format!("{at}: {v} not in {e:?}"));
    }
    if let (Some(req), Some(o)) = (obj.get("required").and_then(Value::as_array), v.as_object()) {
        for r in req {
            if !o.contains_key(r.as_str().unwrap_or("")) {
                errs.push(format!("{at}: missing {r}"));
            }
        }
    }
    if let (Some(props), Some(o)) = (
        obj.get("properties").and_then(Value::as_object),
        v.as_object(),
    ) {
        for (k, s) in props {
            if let Some(x) = o.get(k) {
                validate(root, s, x, &format!("{at}/{k}"), errs);
            }
        }
    }
    if let (Some(items), Some(a)) = (obj.get("items"), v.as_array()) {
        for (i, x) in a.iter().enumerate() {
            validate(root, items, x, &format!("{at}/{i}"), errs);
        }
    }
    if let Some(any) = obj.get("anyOf").and_then(Value::as_array) {
        let ok = any.iter().any(|s| {
            let mut e = vec![];
            validate(root, s, v, at, &mut e);
            e.is_empty()
        });
        if !ok {
            errs.push(format!("{at}: {v} matches no alternative"));
        }
    }
}

fn schema() -> Value {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/docs/schema/hitch-1.json"
    ))
    .expect("the schema file");
    serde_json::from_str(&text).expect("the schema is JSON")
}

fn run(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_hitch"))
        .args(args)
        .output()
        .expect("run the hitch binary");
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8")
}

fn check(command: &str, v: &Value) {
    let root = schema();
    let mut errs = vec![];
    validate(&root, &root, v, "", &mut errs);
    assert!(errs.is_empty(), "{command}: {errs:#?}");
    assert_eq!(v["schema"], "hitch/1");
    assert_eq!(v["command"], command);
    // Never a silent null: non-finite numbers are strings.
    fn no_null(v: &Value, at: &str) {
        match v {
            Value::Null => panic!("null at {at}"),
            Value::Array(a) => a
                .iter()
                .enumerate()
                .for_each(|(i, x)| no_null(x, &format!("{at}/{i}"))),
            Value::Object(o) => o.iter().for_each(|(k, x)| no_null(x, &format!("{at}/{k}"))),
            _ => {}
        }
    }
    if command != "se2" && command != "elastica" && command != "engel" && command != "simulate" {
        no_null(v, command);
    }
}

fn json_of(command: &str, args: &[&str]) -> Value {
    let mut a = vec![command];
    a.extend_from_slice(args);
    a.push("--json");
    let v: Value = serde_json::from_str(&run(&a)).expect("JSON on stdout");
    check(command, &v);
    v
}

#[test]
fn every_subcommand_json_follows_the_schema() {
    json_of("elliptic", &["--mc", "0.5", "--u", "0,1"]);
    json_of("dubins", &["--to", "3,1,pi/2"]);
    json_of("markov", &["--to", "3,1"]);
    let rs = json_of("reeds-shepp", &["--to", "-1,2,pi/3", "--all"]);
    assert!(
        rs["trajectory"]["rows"]
            .as_array()
            .is_some_and(|r| r.len() > 10)
    );
    json_of("engel", &["--to", "1,0.5,0.3,0.2"]);
    json_of("se2", &["--to", "0,1,0"]);
    json_of("elastica", &["--to", "0.5,0,0", "--length", "1"]);
    json_of(
        "time-optimal",
        &["--from", "0,0,0,0", "--to", "0.6,0.3,0.2,0.1"],
    );
    json_of(
        "park",
        &[
            "--lr",
            "0",
            "--lt",
            "2",
            "--from",
            "0,0,0,0",
            "--to",
            "-0.2,0.1,0.1,0",
            "--steer",
            "sinusoidal",
        ],
    );
    let rp = json_of(
        "repark",
        &[
            "--lr",
            "0",
            "--lt",
            "2",
            "--from-phi",
            "pi/4",
            "--to-phi",
            "pi/2",
        ],
    );
    assert!(
        rp.get("path").is_none(),
        "the dense table only with --dense"
    );
    let pk = json_of(
        "park",
        &[
            "--lr",
            "1",
            "--lt",
            "4",
            "--from",
            "0,0,0,0.3",
            "--to",
            "-1,0.5,0.4,0",
        ],
    );
    assert_eq!(
        pk["trajectory"]["columns"].as_array().map(Vec::len),
        Some(13)
    );
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("schema_simulate");
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    let table = dir.join("table.csv");
    std::fs::write(&table, "t,u1,u2\n0,1,0\n1,1,0.5\n").expect("write the table");
    let v: Value = serde_json::from_str(&run(&[
        "simulate",
        table.to_str().unwrap_or(""),
        "--lr",
        "1",
        "--lt",
        "2",
        "--json",
    ]))
    .expect("JSON");
    check("simulate", &v);
    let scen = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/parallel_parking.toml"
    );
    let plan = json_of("plan", &[scen]);
    assert_eq!(plan["vehicle"], "car");
    let truck = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/caravan_pull_out.toml"
    );
    let plan = json_of("plan", &[truck]);
    assert_eq!(plan["vehicle"], "truck");
    assert_eq!(
        plan["trajectory"]["columns"]
            .as_array()
            .and_then(|c| c.last()),
        Some(&Value::from("delta"))
    );
}

#[test]
fn csv_rows_mirror_the_json_trajectory() {
    let args = ["reeds-shepp", "--to", "1,2,3", "--ds", "0.25"];
    let v: Value =
        serde_json::from_str(&run(&[&args[..], &["--format", "json"]].concat())).expect("JSON");
    let csv = run(&[&args[..], &["--format", "csv"]].concat());
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("s [m],x [m],y [m],theta [rad],kappa [1/m],gear [1],t [s],v [m/s],a [m/s^2]")
    );
    let rows = v["trajectory"]["rows"].as_array().expect("rows");
    let body: Vec<&str> = lines.collect();
    assert_eq!(body.len(), rows.len());
    for (line, row) in body.iter().zip(rows) {
        let a: Vec<f64> = line
            .split(',')
            .map(|x| x.parse().expect("a number"))
            .collect();
        let b: Vec<f64> = row
            .as_array()
            .expect("row")
            .iter()
            .map(|x| x.as_f64().expect("finite"))
            .collect();
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() <= 1e-15 * (1.0 + y.abs()), "{line}");
        }
    }
    // Interior samples at multiples of ds.
    let bp: Vec<u64> = v["trajectory"]["breakpoints"]
        .as_array()
        .expect("breakpoints")
        .iter()
        .filter_map(Value::as_u64)
        .collect();
    for (i, row) in rows.iter().enumerate() {
        if !bp.contains(&(i as u64)) {
            let s = row[0].as_f64().expect("s");
            assert!(
                (s / 0.25 - (s / 0.25).round()).abs() < 1e-12,
                "row {i}: s = {s}"
            );
        }
    }
}

/// `hitch plan`'s text lists the manoeuvres and one waypoint per cusp (as
/// many as the JSON's `cusps`), headings in degrees and radians.
#[test]
fn plan_text_lists_manoeuvres_and_cusp_waypoints() {
    let scen = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/parallel_parking.toml"
    );
    let text = run(&["plan", scen]);
    assert!(text.contains("manoeuvres (gear, length, turn)"), "{text}");
    assert!(!text.contains("pendulum piece"), "{text}");
    assert!(text.contains("° (") && text.contains(" rad)"), "{text}");
    let v: Value = serde_json::from_str(&run(&["plan", scen, "--json"])).expect("JSON");
    let cusps = v["cusps"].as_u64().expect("cusps");
    assert_eq!(text.matches("cusp  at").count() as u64, cusps, "{text}");
    assert_eq!(
        v["trajectory"]["cusps"].as_array().map(|c| c.len() as u64),
        Some(cusps)
    );
}

/// Every subcommand's `--help` ends with an example, and the trajectory
/// flags name their units.
#[test]
fn every_help_has_an_example() {
    for c in [
        "elliptic",
        "simulate",
        "dubins",
        "markov",
        "reeds-shepp",
        "engel",
        "paper",
        "park",
        "repark",
        "se2",
        "elastica",
        "plan",
        "time-optimal",
    ] {
        let h = run(&[c, "--help"]);
        assert!(h.contains("Example:\n  hitch "), "{c}: {h}");
    }
    let h = run(&["reeds-shepp", "--help"]);
    for unit in ["--ds <METRES>", "--v-max <M_PER_S>", "--a-max <M_PER_S2>"] {
        assert!(h.contains(unit), "{unit}: {h}");
    }
}

/// The rows of a JSON trajectory as numbers (non-finite strings as such).
fn rows_of(v: &Value) -> Vec<Vec<f64>> {
    v["trajectory"]["rows"]
        .as_array()
        .expect("rows")
        .iter()
        .map(|r| {
            r.as_array()
                .expect("row")
                .iter()
                .map(|x| match x {
                    Value::String(s) => s.parse().expect("inf or nan"),
                    x => x.as_f64().expect("a number"),
                })
                .collect()
        })
        .collect()
}

fn indices(v: &Value, key: &str) -> Vec<usize> {
    v["trajectory"][key]
        .as_array()
        .expect(key)
        .iter()
        .filter_map(Value::as_u64)
        .map(|i| i as usize)
        .collect()
}

/// `--dt`: rows at multiples of dt in time except at breakpoints, the
/// cusps kept at rest, the schema's `dt`, and the car's sampled controls
/// (speed with the row's acceleration, curvature) re-integrated by RK4
/// from each row reproduce the next row (within the profile's bound
/// a_max Δt²/4, default a_max = 0.5) and the path's end.
#[test]
fn dt_rows_are_a_fixed_time_step_and_reintegrate() {
    let dt = 0.15;
    let to = ["-1,2,pi/3", "0.5,-0.3,2.5", "2,1,0"];
    let mut worst: f64 = 0.0;
    for goal in to {
        let v = json_of(
            "reeds-shepp",
            &[
                "--to", goal, "--ds", "0.3", "--dt", "0.15", "--v-max", "0.8",
            ],
        );
        let tr = &v["trajectory"];
        assert_eq!(tr["dt"].as_f64(), Some(dt));
        let rows = rows_of(&v);
        let bp = indices(&v, "breakpoints");
        let (t_col, v_col, a_col) = (6, 7, 8);
        for (i, r) in rows.iter().enumerate() {
            if !bp.contains(&i) {
                let k = (r[t_col] / dt).round();
                assert!(
                    (r[t_col] - k * dt).abs() < 1e-9,
                    "{goal}: row {i} t = {}",
                    r[t_col]
                );
            }
        }
        for &c in &indices(&v, "cusps") {
            assert!(rows[c][v_col] == 0.0 && rows[c - 1][v_col] == 0.0, "{goal}");
        }
        for w in rows.windows(2) {
            let (p, q) = (&w[0], &w[1]);
            let h_all = q[t_col] - p[t_col];
            assert!(h_all >= 0.0 && h_all <= dt * (1.0 + 1e-9), "{goal}");
            let n = 32;
            let h = h_all / f64::from(n);
            let f = |tau: f64, z: [f64; 3]| {
                let sp = p[v_col] + p[a_col] * tau;
                [sp * z[2].cos(), sp * z[2].sin(), sp * p[4]]
            };
            let mut z = [p[1], p[2], p[3]];
            for j in 0..n {
                let tau = f64::from(j) * h;
                let k1 = f(tau, z);
                let k2 = f(
                    tau + h / 2.0,
                    std::array::from_fn(|c| z[c] + h / 2.0 * k1[c]),
                );
                let k3 = f(
                    tau + h / 2.0,
                    std::array::from_fn(|c| z[c] + h / 2.0 * k2[c]),
                );
                let k4 = f(tau + h, std::array::from_fn(|c| z[c] + h * k3[c]));
                z = std::array::from_fn(|c| {
                    z[c] + h / 6.0 * (k1[c] + 2.0 * k2[c] + 2.0 * k3[c] + k4[c])
                });
            }
            // Within the bound of the rows' speed profile, a_max Δt²/4 of
            // arc length (`docs/output.md`), times 1 + |κ| for the heading.
            assert!(
                (p[v_col] + p[a_col] * h_all - q[v_col]).abs() < 1e-9,
                "{goal}"
            );
            let err = (z[0] - q[1]).hypot(z[1] - q[2]) + (z[2] - q[3]).abs();
            let bound = 0.5 * h_all * h_all / 4.0 * (1.0 + p[4].abs()) + 1e-9;
            assert!(
                err <= bound,
                "{goal}: re-integration error {err} > {bound} at t = {}",
                p[t_col]
            );
            worst = worst.max(err);
        }
        let end = &v["path"]["end"];
        let last = rows.last().expect("rows");
        for (k, c) in [("x", 1), ("y", 2), ("theta", 3)] {
            assert!(
                (end[k].as_f64().expect(k) - last[c]).abs() < 1e-12,
                "{goal}"
            );
        }
        // The CSV has the same rows.
        let csv = run(&[
            "reeds-shepp",
            "--to",
            goal,
            "--ds",
            "0.3",
            "--dt",
            "0.15",
            "--v-max",
            "0.8",
            "--format",
            "csv",
        ]);
        assert_eq!(csv.lines().count(), rows.len() + 1, "{goal}");
    }
    println!("worst re-integration error between --dt rows: {worst:.2e}");
    // A trailer plan (park): the same time grid, the robot's cusps at rest.
    let pk = json_of(
        "park",
        &[
            "--lr",
            "1",
            "--lt",
            "4",
            "--from",
            "0,0,0,0.3",
            "--to",
            "-1,0.5,0.4,0",
            "--ds",
            "0.02",
            "--dt",
            "0.1",
        ],
    );
    let rows = rows_of(&pk);
    let bp = indices(&pk, "breakpoints");
    assert!(rows.len() > 10);
    for (i, r) in rows.iter().enumerate() {
        if !bp.contains(&i) {
            assert!(
                (r[6] / 0.1 - (r[6] / 0.1).round()).abs() < 1e-9,
                "park row {i}"
            );
        }
        assert_eq!(r.len(), 13);
    }
    let dur = pk["trajectory"]["duration"].as_f64().expect("duration");
    assert!((rows.last().expect("rows")[6] - dur).abs() < 1e-12);
    // A bad step is a typed error naming the flag.
    let out = Command::new(env!("CARGO_BIN_EXE_hitch"))
        .args(["reeds-shepp", "--to", "1,1,0", "--dt", "-1", "--json"])
        .output()
        .expect("run hitch");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--dt -1") && err.contains("dt = -1"), "{err}");
}

/// `park --dense`: the dense tables at `--dense-dt`, or (until hitch/2) at
/// a `--dt` of at most 1e-3 given without it.
#[test]
fn park_dense_step_flags() {
    let base = [
        "repark",
        "--lr",
        "0",
        "--lt",
        "2",
        "--from-phi",
        "pi/4",
        "--to-phi",
        "pi/2",
        "--dense",
    ];
    let len = |extra: &[&str]| {
        let v = json_of(&base[0..1].concat(), &[&base[1..], extra].concat());
        v["path"].as_array().map_or(0, Vec::len)
    };
    let fine = len(&["--dense-dt", "5e-4"]);
    let default = len(&[]);
    let legacy = len(&["--dt", "5e-4"]);
    assert!(fine > default * 3 / 2, "{fine} vs {default}");
    assert_eq!(legacy, fine);
    let out = Command::new(env!("CARGO_BIN_EXE_hitch"))
        .args([&base[..], &["--dense-dt", "0.1", "--json"]].concat())
        .output()
        .expect("run hitch");
    assert!(String::from_utf8_lossy(&out.stderr).contains("--dense-dt 0.1"));
}
