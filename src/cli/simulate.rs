//! `hitch simulate`: integrate a control table for the robot with a
//! trailer and print (or draw) the result.

use std::io::Read;
use std::path::PathBuf;

use anyhow::{Context, bail};
use hitch_trailer::coords::{Coords, engel_end_point};
use hitch_trailer::svg::{SvgOptions, trajectory_svg};
use hitch_trailer::{ControlTable, Interpolation, SimOptions, TrailerPose, TrailerRobot};

use crate::cli::common::{
    ANGLE_MAX, COORD_MAX, LENGTH_MIN, check_abs, check_range, parse_number, parse_tuple,
};

/// Most samples `--samples` prints (memory proportional to the request).
pub(crate) const SAMPLES_MAX: usize = 1_000_000;
/// Most poses `--poses` draws in the SVG.
pub(crate) const POSES_MAX: usize = 1_000;

/// Check the trailer's lengths: `l_r ∈ [0, 1e6]`, `l_t ∈ [1e-6, 1e6]`.
pub(crate) fn check_lengths(lr: f64, lt: f64) -> anyhow::Result<()> {
    check_range("--lr", lr, 0.0, COORD_MAX)?;
    check_range("--lt", lt, LENGTH_MIN, COORD_MAX)?;
    Ok(())
}

/// Check a pose `x,y,θ,φ` given with `flag` (|x|, |y| ≤ 1e6, |θ|, |φ| ≤ 1e6).
pub(crate) fn check_pose4(flag: &str, q: [f64; 4]) -> anyhow::Result<[f64; 4]> {
    check_abs(&format!("{flag} x"), q[0], COORD_MAX)?;
    check_abs(&format!("{flag} y"), q[1], COORD_MAX)?;
    check_abs(&format!("{flag} θ"), q[2], ANGLE_MAX)?;
    check_abs(&format!("{flag} φ"), q[3], ANGLE_MAX)?;
    Ok(q)
}

/// How the table is read between its rows.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub(crate) enum Interp {
    /// Linear interpolation between rows.
    Linear,
    /// Piecewise constant: row i holds on [t_i, t_{i+1}).
    Constant,
}

/// Arguments of `hitch simulate`.
#[derive(clap::Args, Debug)]
pub(crate) struct Args {
    /// Control table: JSON `{"t":[...],"u1":[...],"u2":[...]}` (optional
    /// `"interpolation": "linear"|"constant"`) or CSV rows `t,u1,u2` (a
    /// header line and `#` comments are skipped); `-` reads stdin.
    pub(crate) controls: String,
    /// Distance from the robot's reference point back to the hitch, l_r in [0, 1e6].
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) lr: f64,
    /// Distance from the hitch back to the trailer axle, l_t in [1e-6, 1e6].
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) lt: f64,
    /// Start pose `x,y,θ,φ` (angles in radians; `pi/2` accepted).
    #[arg(long, default_value = "0,0,0,0", allow_hyphen_values = true)]
    pub(crate) from: String,
    /// Joint limit |φ| ≤ P, P in (0, π]: report the first violation time.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) phi_max: Option<String>,
    /// Interpolation of the table (overrides the JSON field).
    #[arg(long, value_enum)]
    pub(crate) interp: Option<Interp>,
    /// Relative and absolute tolerance of the integrator, in [1e-15, 1e-3].
    #[arg(long, default_value_t = 1e-12)]
    pub(crate) tol: f64,
    /// Print JSON instead of text.
    #[arg(long)]
    pub(crate) json: bool,
    /// Write an SVG drawing of the trajectory to FILE.
    #[arg(long, value_name = "FILE")]
    pub(crate) svg: Option<PathBuf>,
    /// Also write the drawing as a PNG to FILE (the SVG rendered by resvg,
    /// one pixel per SVG unit, on white).
    #[arg(long, value_name = "FILE")]
    pub(crate) png: Option<PathBuf>,
    /// Goal pose `x,y,θ,φ`, drawn in grey in the SVG.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) goal: Option<String>,
    /// Also print N equally spaced samples `t,x,y,θ,φ` of the path (dense
    /// output), N in [1, 1e6].
    #[arg(long, value_name = "N")]
    pub(crate) samples: Option<usize>,
    /// Number of poses drawn along the path in the SVG, at most 1000.
    #[arg(long, default_value_t = 6)]
    pub(crate) poses: usize,
}

#[derive(serde::Deserialize)]
struct JsonTable {
    t: Vec<f64>,
    u1: Vec<f64>,
    u2: Vec<f64>,
    #[serde(default)]
    interpolation: Option<Interpolation>,
}

fn parse_csv(text: &str) -> anyhow::Result<(Vec<f64>, Vec<f64>, Vec<f64>)> {
    let (mut t, mut u1, mut u2) = (Vec::new(), Vec::new(), Vec::new());
    for (no, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let cols: Vec<&str> = line
            .split(|c: char| c == ',' || c == ';' || c.is_whitespace())
            .filter(|s| !s.is_empty())
            .collect();
        if cols.len() != 3 {
            bail!(
                "line {}: expected 3 columns t,u1,u2, got {}",
                no + 1,
                cols.len()
            );
        }
        let nums: Result<Vec<f64>, _> = cols.iter().map(|c| c.parse::<f64>()).collect();
        match nums {
            Ok(v) => {
                t.push(v[0]);
                u1.push(v[1]);
                u2.push(v[2]);
            }
            // A header line is allowed before the first row.
            Err(_) if t.is_empty() => continue,
            Err(e) => bail!("line {}: {e}", no + 1),
        }
    }
    Ok((t, u1, u2))
}

fn read_table(src: &str, interp: Option<Interp>) -> anyhow::Result<ControlTable> {
    let text = if src == "-" {
        let mut s = String::new();
        std::io::stdin()
            .read_to_string(&mut s)
            .context("reading the control table from stdin")?;
        s
    } else {
        std::fs::read_to_string(src)
            .with_context(|| format!("reading the control table {src:?}"))?
    };
    let (t, u1, u2, file_interp) = if text.trim_start().starts_with('{') {
        let j: JsonTable = serde_json::from_str(&text).context("parsing the JSON control table")?;
        (j.t, j.u1, j.u2, j.interpolation)
    } else {
        let (t, u1, u2) = parse_csv(&text).context("parsing the CSV control table")?;
        (t, u1, u2, None)
    };
    let interpolation = match interp {
        Some(Interp::Linear) => Interpolation::Linear,
        Some(Interp::Constant) => Interpolation::Constant,
        None => file_interp.unwrap_or_default(),
    };
    Ok(ControlTable::new(t, u1, u2, interpolation)?)
}

fn fmt4(v: &[f64; 4]) -> String {
    format!("({:.6e}, {:.6e}, {:.6e}, {:.6e})", v[0], v[1], v[2], v[3])
}

fn pose(s: &str) -> anyhow::Result<TrailerPose> {
    let [x, y, th, ph] = check_pose4("pose", parse_tuple::<4>(s)?)?;
    Ok(TrailerPose::new(x, y, th, ph))
}

/// Run the simulation and report.
pub(crate) fn run(args: Args) -> anyhow::Result<()> {
    check_lengths(args.lr, args.lt)?;
    let robot = TrailerRobot::new(args.lr, args.lt)?;
    let start = pose(&args.from).context("--from")?;
    check_range("--tol", args.tol, 1e-15, 1e-3)?;
    if let Some(n) = args.samples {
        check_range("--samples", n as f64, 1.0, SAMPLES_MAX as f64)?;
    }
    check_range("--poses", args.poses as f64, 0.0, POSES_MAX as f64)?;
    let table = read_table(&args.controls, args.interp)?;
    let mut opts = SimOptions::default().with_tolerance(args.tol);
    if let Some(p) = &args.phi_max {
        let p = parse_number(p).context("--phi-max")?;
        if !(p > 0.0 && p <= std::f64::consts::PI) {
            bail!("--phi-max {p}: outside the domain (0, π]");
        }
        opts = opts.with_phi_max(p);
    }
    let goal = args
        .goal
        .as_deref()
        .map(pose)
        .transpose()
        .context("--goal")?;
    let traj = robot.simulate_with(start, &table, &opts)?;
    // The Engel end points of the query (start → goal) in both charts.
    let engel = |coords: Coords| {
        goal.and_then(|g| engel_end_point(&robot, &start, &g, coords).ok())
            .map(|v| [v[0], v[1], v[2], v[3]])
    };
    let (engel_priv, engel_paper) = (engel(Coords::Privileged), engel(Coords::Paper));
    let end = traj.end();
    let (t0, t1) = traj.span();
    if args.svg.is_some() || args.png.is_some() {
        let title = format!(
            "l_r = {}, l_t = {}, t in [{t0}, {t1}]{}",
            args.lr,
            args.lt,
            if goal.is_some() { "; goal in grey" } else { "" }
        );
        let svg = trajectory_svg(
            &traj,
            &SvgOptions {
                goal,
                poses: args.poses,
                title: Some(title),
                ..SvgOptions::default()
            },
        );
        crate::cli::figure::write(&svg, args.svg.as_deref(), args.png.as_deref())?;
    }
    if args.json {
        let out = serde_json::json!({
            "final": end,
            "t0": t0,
            "t1": t1,
            "phi_violation": traj.phi_violation(),
            "goal_distance": goal.map(|g| end.distance(&g)),
            "engel_end_point": { "privileged": engel_priv, "paper": engel_paper },
            "stats": traj.stats(),
            "samples": args.samples.map(|n| traj.sample(n).into_iter().map(|(t, q)| serde_json::json!({"t": t, "pose": q})).collect::<Vec<_>>()),
        });
        println!(
            "{}",
            serde_json::to_string_pretty(&crate::cli::output::envelope("simulate", out))?
        );
    } else {
        println!("final pose at t = {t1}: {end:.12}");
        match (opts.phi_max, traj.phi_violation()) {
            (Some(p), Some(t)) => println!("joint limit |phi| <= {p}: first violated at t = {t}"),
            (Some(p), None) => println!("joint limit |phi| <= {p}: respected"),
            _ => {}
        }
        if let Some(g) = goal {
            println!("distance to goal: {:.3e}", end.distance(&g));
            if let Some(v) = engel_priv {
                println!(
                    "Engel end point of the query (privileged chart at the goal): {}",
                    fmt4(&v)
                );
            }
            if let Some(v) = engel_paper {
                println!(
                    "Engel end point of the query (paper's chart at the goal):    {}",
                    fmt4(&v)
                );
            }
        }
        if let Some(n) = args.samples {
            println!("t,x,y,theta,phi");
            for (t, q) in traj.sample(n) {
                println!("{t},{},{},{},{}", q.x, q.y, q.theta, q.phi);
            }
        }
        let s = traj.stats();
        println!(
            "integrator: {} steps, {} rejected, {} evaluations (tol {:e})",
            s.steps, s.rejected, s.evals, args.tol
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_with_header_and_comments() {
        let (t, u1, u2) = parse_csv("# comment\nt,u1,u2\n0,1,0\n1 2 3\n\n2;-1;0.5\n").unwrap();
        assert_eq!(t, vec![0.0, 1.0, 2.0]);
        assert_eq!(u1, vec![1.0, 2.0, -1.0]);
        assert_eq!(u2, vec![0.0, 3.0, 0.5]);
        assert!(parse_csv("0,1\n").is_err());
        assert!(parse_csv("0,1,2\nx,y,z\n").is_err());
    }

    #[test]
    fn json_table_end_to_end() {
        let dir = std::env::temp_dir().join(format!("hitch-simulate-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let table = dir.join("u.json");
        std::fs::write(
            &table,
            r#"{"t":[0,1,2],"u1":[1,1,1],"u2":[0,0,0],"interpolation":"constant"}"#,
        )
        .unwrap();
        let t = read_table(table.to_str().unwrap(), None).unwrap();
        assert_eq!(t.interpolation(), Interpolation::Constant);
        let svg = dir.join("t.svg");
        let args = Args {
            controls: table.to_string_lossy().into_owned(),
            lr: 1.0,
            lt: 2.0,
            from: "0,0,0,pi/4".into(),
            phi_max: Some("pi/2".into()),
            interp: Some(Interp::Linear),
            tol: 1e-12,
            json: true,
            svg: Some(svg.clone()),
            png: None,
            goal: Some("2,0,0,0".into()),
            samples: Some(5),
            poses: 4,
        };
        run(args).unwrap();
        assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
        let bad = Args {
            controls: table.to_string_lossy().into_owned(),
            lr: 1.0,
            lt: 0.0,
            from: "0,0,0,0".into(),
            phi_max: None,
            interp: None,
            tol: 1e-12,
            json: false,
            svg: None,
            png: None,
            goal: None,
            samples: None,
            poses: 4,
        };
        let e = run(bad).unwrap_err().to_string();
        assert!(e.contains("--lt") && e.contains('0'), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
