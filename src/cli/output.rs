//! The one output schema of the CLI (`"schema": "hitch/1"`, documented in
//! `docs/output.md` and `docs/schema/hitch-1.json`): the envelope every
//! `--json` carries, the encoding of poses, segments and trajectories, and
//! the trajectory flags (`--ds`, `--format`, speed limits).

use std::fmt::Write as _;

use hitch_core::trajectory::{Limits, Trajectory};
use serde_json::{Value, json};

/// The schema name every JSON output carries.
pub(crate) const SCHEMA: &str = "hitch/1";

/// Output format.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Format {
    /// Human-readable text.
    Text,
    /// One JSON document (schema `hitch/1`).
    Json,
    /// The trajectory as CSV, one row per sample, a header with units.
    Csv,
}

/// The trajectory flags shared by the commands that output a path.
#[derive(clap::Args, Debug, Clone)]
pub(crate) struct TrajArgs {
    /// Output format: text, json (same as --json) or csv (the trajectory,
    /// one row per sample).
    #[arg(long, value_enum, value_name = "FORMAT")]
    pub(crate) format: Option<Format>,
    /// Arc-length spacing of the trajectory samples, metres (segment ends
    /// and cusps are always sampled).
    #[arg(long, default_value_t = 0.1, value_name = "METRES")]
    pub(crate) ds: f64,
    /// Sample the trajectory at this fixed time step instead, seconds, of
    /// the speed profile computed on the --ds grid (segment ends, cusps
    /// and both ends are always sampled).
    #[arg(long, value_name = "SECONDS")]
    pub(crate) dt: Option<f64>,
    /// Largest forward speed of the speed profile, m/s.
    #[arg(long, default_value_t = 1.0, value_name = "M_PER_S")]
    pub(crate) v_max: f64,
    /// Largest reverse speed of the speed profile, m/s.
    #[arg(long, default_value_t = 0.5, value_name = "M_PER_S")]
    pub(crate) v_reverse: f64,
    /// Largest acceleration and deceleration, m/s².
    #[arg(long, default_value_t = 0.5, value_name = "M_PER_S2")]
    pub(crate) a_max: f64,
    /// Largest lateral acceleration v²|κ|, m/s² (default: no limit).
    #[arg(long, value_name = "M_PER_S2")]
    pub(crate) a_lat: Option<f64>,
    /// Largest steering rate |dκ/dt|, 1/(m·s) (default: no limit; with a
    /// limit a car stops where its curvature jumps).
    #[arg(long, value_name = "PER_M_S")]
    pub(crate) steer_rate: Option<f64>,
}

impl TrajArgs {
    /// The format, with the legacy `--json` flag.
    pub(crate) fn format(&self, json: bool) -> Format {
        match (self.format, json) {
            (Some(f), _) => f,
            (None, true) => Format::Json,
            (None, false) => Format::Text,
        }
    }

    /// The speed limits.
    pub(crate) fn limits(&self) -> Limits {
        Limits {
            v_forward: self.v_max,
            v_reverse: self.v_reverse,
            a_max: self.a_max,
            a_lateral: self.a_lat.unwrap_or(f64::INFINITY),
            steer_rate: self.steer_rate.unwrap_or(f64::INFINITY),
            yaw_rate: f64::INFINITY,
        }
    }

    /// Time-parametrize `tr` with the limits, and resample it at `--dt`
    /// if given.
    pub(crate) fn timed(&self, mut tr: Trajectory) -> anyhow::Result<Trajectory> {
        tr.time_parametrize(&self.limits())?;
        match self.dt {
            Some(dt) => Ok(tr
                .resample_time(dt)
                .map_err(|e| anyhow::anyhow!("--dt {dt}: {e}"))?),
            None => Ok(tr),
        }
    }
}

/// A number; non-finite values as the strings `"inf"`, `"-inf"`, `"nan"`.
pub(crate) fn num(v: f64) -> Value {
    if v.is_finite() {
        json!(v)
    } else if v.is_nan() {
        json!("nan")
    } else if v > 0.0 {
        json!("inf")
    } else {
        json!("-inf")
    }
}

/// A pose `{x, y, theta}` (metres, radians).
pub(crate) fn pose(x: f64, y: f64, theta: f64) -> Value {
    json!({"x": num(x), "y": num(y), "theta": num(theta)})
}

/// A trailer state `{x, y, theta, phi}` (metres, radians).
pub(crate) fn trailer_pose(x: f64, y: f64, theta: f64, phi: f64) -> Value {
    json!({"x": num(x), "y": num(y), "theta": num(theta), "phi": num(phi)})
}

/// A car path's segments: `{steer: "L"|"S"|"R", gear: 1|-1, length, turn}`.
pub(crate) fn car_segments(p: &hitch_car::Path) -> Value {
    p.segments()
        .iter()
        .map(|s| {
            json!({
                "steer": s.steer.letter().to_string(),
                "gear": if s.gear == hitch_car::Gear::Forward { 1 } else { -1 },
                "length": num(s.length),
                "turn": num(s.turn(p.radius())),
            })
        })
        .collect()
}

/// The trajectory columns and their units.
const COLUMNS: [(&str, &str); 10] = [
    ("s", "m"),
    ("x", "m"),
    ("y", "m"),
    ("theta", "rad"),
    ("kappa", "1/m"),
    ("gear", "1"),
    ("t", "s"),
    ("v", "m/s"),
    ("a", "m/s^2"),
    ("phi", "rad"),
];
const TRAILER_COLUMNS: [(&str, &str); 3] = [
    ("trailer_x", "m"),
    ("trailer_y", "m"),
    ("trailer_theta", "rad"),
];

fn has_trailer(tr: &Trajectory) -> bool {
    tr.samples().first().is_some_and(|p| p.trailer.is_some())
}

fn row(p: &hitch_core::trajectory::Sample, trailer: bool) -> Vec<f64> {
    let mut r = vec![
        p.s,
        p.x,
        p.y,
        p.theta,
        p.kappa,
        f64::from(p.gear),
        p.t,
        p.v,
        p.a,
    ];
    if trailer {
        let t = p.trailer.unwrap_or(hitch_core::trajectory::TrailerSample {
            phi: f64::NAN,
            x: f64::NAN,
            y: f64::NAN,
            theta: f64::NAN,
        });
        r.extend([t.phi, t.x, t.y, t.theta]);
    }
    r
}

fn columns(trailer: bool) -> Vec<(&'static str, &'static str)> {
    let n = if trailer {
        COLUMNS.len()
    } else {
        COLUMNS.len() - 1
    };
    let mut c: Vec<_> = COLUMNS[..n].to_vec();
    if trailer {
        c.extend(TRAILER_COLUMNS);
    }
    c
}

/// The trajectory object: spacing (`ds`, and `dt` for a time-sampled
/// one), limits, columns with units, rows, breakpoints, cusps, length and
/// duration.
pub(crate) fn trajectory(tr: &Trajectory, limits: &Limits) -> Value {
    let trailer = has_trailer(tr);
    let cols = columns(trailer);
    let mut v = json!({
        "ds": num(tr.ds()),
        "limits": {
            "v_forward": num(limits.v_forward), "v_reverse": num(limits.v_reverse),
            "a_max": num(limits.a_max), "a_lateral": num(limits.a_lateral),
            "steer_rate": num(limits.steer_rate),
        },
        "length": num(tr.length()),
        "duration": num(tr.duration()),
        "columns": cols.iter().map(|c| c.0).collect::<Vec<_>>(),
        "units": cols.iter().map(|c| c.1).collect::<Vec<_>>(),
        "rows": tr.samples().iter().map(|p| row(p, trailer).into_iter().map(num).collect::<Vec<_>>()).collect::<Vec<_>>(),
        "breakpoints": tr.breakpoints(),
        "cusps": tr.cusps(),
    });
    if let Some(dt) = tr.dt() {
        v["dt"] = num(dt);
    }
    v
}

/// The trajectory as CSV: a header `name [unit]`, one row per sample.
pub(crate) fn trajectory_csv(tr: &Trajectory) -> String {
    let trailer = has_trailer(tr);
    let mut o = String::new();
    let head: Vec<String> = columns(trailer)
        .iter()
        .map(|(n, u)| format!("{n} [{u}]"))
        .collect();
    let _ = writeln!(o, "{}", head.join(","));
    for p in tr.samples() {
        let r: Vec<String> = row(p, trailer)
            .into_iter()
            .map(|v| {
                if v.is_finite() {
                    format!("{v}")
                } else {
                    num(v).as_str().unwrap_or("nan").to_string()
                }
            })
            .collect();
        let _ = writeln!(o, "{}", r.join(","));
    }
    o
}

/// The envelope: `{"schema": "hitch/1", "command": command, …body}`.
pub(crate) fn envelope(command: &str, body: Value) -> Value {
    let mut m = serde_json::Map::new();
    m.insert("schema".into(), json!(SCHEMA));
    m.insert("command".into(), json!(command));
    match body {
        Value::Object(b) => {
            for (k, v) in b {
                m.insert(k, v);
            }
        }
        other => {
            m.insert("result".into(), other);
        }
    }
    Value::Object(m)
}

/// A heading in degrees and radians, e.g. `+45.0° (+0.7854 rad)`.
pub(crate) fn heading(theta: f64) -> String {
    let d = theta.to_degrees();
    // No "-0.0°" for a heading that rounds to zero.
    let d = if d.abs() < 0.05 { 0.0 } else { d };
    let r = if theta.abs() < 5e-5 { 0.0 } else { theta };
    format!("{d:+.1}° ({r:+.4} rad)")
}

/// The manoeuvres of a trajectory (one per gear run: gear, length, turn)
/// and the waypoints at the cusps, as text lines.
pub(crate) fn manoeuvres(tr: &Trajectory) -> String {
    let s = tr.samples();
    let mut o = String::new();
    let (Some(first), Some(last)) = (s.first(), s.last()) else {
        return o;
    };
    let _ = writeln!(
        o,
        "  start     ({:.3}, {:.3}) m, heading {}",
        first.x,
        first.y,
        heading(first.theta)
    );
    let mut bounds: Vec<usize> = vec![0];
    bounds.extend(tr.cusps().iter().copied());
    bounds.push(s.len());
    for (k, w) in bounds.windows(2).enumerate() {
        let (a, b) = (&s[w[0]], &s[w[1] - 1]);
        let gear = if a.gear > 0 { "forward" } else { "reverse" };
        let _ = writeln!(
            o,
            "  {:>2}  {gear:<8} {:>9.3} m  turn {}",
            k + 1,
            b.s - a.s,
            heading(b.theta - a.theta)
        );
        if w[1] < s.len() {
            let _ = writeln!(
                o,
                "      cusp  at ({:.3}, {:.3}) m, heading {}",
                b.x,
                b.y,
                heading(b.theta)
            );
        }
    }
    let _ = writeln!(
        o,
        "  end       ({:.3}, {:.3}) m, heading {}",
        last.x,
        last.y,
        heading(last.theta)
    );
    o
}
