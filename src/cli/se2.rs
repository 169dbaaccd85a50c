//! `hitch se2` (optimal differential-drive path, sub-Riemannian on SE(2)) and
//! `hitch elastica` (optimal Euler elastica of a given length), both from
//! (0, 0, 0): text, JSON, or an SVG drawing.

use std::path::PathBuf;

use hitch_se2::svg::{Curve, render};
use hitch_se2::{Pose, se2};

use crate::cli::common::{
    COORD_MAX, LENGTH_MIN, check_pose, check_range, parse_number, parse_tuple,
};

/// The answer must end on the goal: `|Δpos| ≤ 1e-6 (1 + |goal|)` and
/// `|Δθ| ≤ 1e-6`; an answer that misses is an error, never printed.
fn certify(what: &str, end: Pose, goal: Pose) -> anyhow::Result<()> {
    let (dp, dth) = (end.distance(goal), end.heading_distance(goal));
    let scale = 1.0 + goal.x.hypot(goal.y);
    if !(dp <= 1e-6 * scale && dth <= 1e-6) {
        anyhow::bail!(
            "the {what} found ends {dp:e} (position) and {dth:e} rad (heading) from the goal ({}, {}, {}): not an answer (outside the solver's reliable domain)",
            goal.x,
            goal.y,
            goal.theta
        );
    }
    Ok(())
}

/// Arguments of `hitch se2`.
#[derive(clap::Args, Debug)]
pub(crate) struct Se2Args {
    /// Goal pose `x,y,θ` (radians; `pi/2` accepted), from (0, 0, 0);
    /// |x|, |y| ≤ 1e6, |θ| ≤ 1e6.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) to: String,
    /// Weight α of the length ∫√(u₁² + α²u₂²), in [1e-3, 1e3].
    #[arg(long, default_value = "1", allow_hyphen_values = true)]
    pub(crate) alpha: String,
    /// Print JSON instead of text.
    #[arg(long)]
    pub(crate) json: bool,
    /// Also write an SVG drawing (every minimiser, cusps, start and goal).
    #[arg(long)]
    pub(crate) svg: Option<PathBuf>,
    /// Also write the drawing as a PNG to FILE (the SVG rendered by resvg,
    /// one pixel per SVG unit, on white).
    #[arg(long, value_name = "FILE")]
    pub(crate) png: Option<PathBuf>,
}

/// `hitch se2`.
pub(crate) fn run_se2(args: Se2Args) -> anyhow::Result<()> {
    let [x, y, th] = check_pose("--to", parse_tuple::<3>(&args.to)?)?;
    let alpha = check_range("--alpha", parse_number(&args.alpha)?, 1e-3, 1e3)?;
    let goal = Pose::new(x, y, th);
    let sol = se2::solve(goal, alpha)?;
    let best = sol.best();
    let end = best.end();
    certify("geodesic", end, goal)?;
    let mins: Vec<serde_json::Value> = sol
        .minimizers()
        .iter()
        .map(|g| {
            let e = g.end();
            serde_json::json!({
                "length": g.length(),
                "class": g.class(),
                "modulus": g.modulus(),
                "covector": g.covector().h(),
                "cut_length": g.cut_length(),
                "cusps": g.cusps(),
                "end": crate::cli::output::pose(e.x, e.y, e.theta),
                "legacy_end": [e.x, e.y, e.theta],
            })
        })
        .collect();
    if args.svg.is_some() || args.png.is_some() {
        let curves: Vec<Curve> = sol
            .minimizers()
            .iter()
            .enumerate()
            .map(|(i, g)| Curve {
                points: g.sample(400),
                cusps: g.cusps().iter().map(|&s| g.point_at(s)).collect(),
                label: format!(
                    "minimiser {} ({:?}), length {:.6}",
                    i + 1,
                    g.class(),
                    g.length()
                ),
            })
            .collect();
        let title = format!(
            "SE(2) sub-Riemannian: (0,0,0) → ({x:.3}, {y:.3}, {th:.3}), α = {alpha}, d = {:.9}",
            sol.distance()
        );
        crate::cli::figure::write(
            &render(&curves, Pose::new(0.0, 0.0, 0.0), goal, &title),
            args.svg.as_deref(),
            args.png.as_deref(),
        )?;
    }
    if args.json {
        let v = serde_json::json!({
            "to": crate::cli::output::pose(x, y, th),
            "legacy_to": [x, y, th],
            "alpha": alpha,
            "length": sol.distance(),
            "end": crate::cli::output::pose(end.x, end.y, end.theta),
            "legacy_end": [end.x, end.y, end.theta],
            "minimizers": sol.minimizers().len(),
            "cusps": best.cusps().len(),
            "geodesics": mins,
        });
        println!(
            "{}",
            serde_json::to_string_pretty(&crate::cli::output::envelope("se2", v))?
        );
        return Ok(());
    }
    println!("SE(2) sub-Riemannian distance from (0,0,0) to ({x}, {y}, {th}), alpha = {alpha}");
    println!("length      {:.12}", sol.distance());
    println!("minimizers  {}", sol.minimizers().len());
    for (i, g) in sol.minimizers().iter().enumerate() {
        let e = g.end();
        let h = g.covector().h();
        println!(
            "  {}: {:?}, k = {}, h(0) = ({:.9}, {:.9}, {:.9}), cut length {:.9}",
            i + 1,
            g.class(),
            g.modulus().map_or("-".to_string(), |k| format!("{k:.12}")),
            h[0],
            h[1],
            h[2],
            g.cut_length()
        );
        println!("     cusps at s = {:?}", g.cusps());
        println!("     end ({:.12}, {:.12}, {:.12})", e.x, e.y, e.theta);
    }
    Ok(())
}

/// Arguments of `hitch elastica`.
#[derive(clap::Args, Debug)]
pub(crate) struct ElasticaArgs {
    /// Goal pose `x,y,θ` (radians; `pi/2` accepted), from (0, 0, 0);
    /// |x|, |y| ≤ 1e6, |θ| ≤ 1e6.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) to: String,
    /// Length L of the elastica (> |(x, y)|), in [1e-6, 1e6].
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) length: String,
    /// Print JSON instead of text.
    #[arg(long)]
    pub(crate) json: bool,
    /// Also write an SVG drawing (every optimum, start and goal).
    #[arg(long)]
    pub(crate) svg: Option<PathBuf>,
    /// Also write the drawing as a PNG to FILE (the SVG rendered by resvg,
    /// one pixel per SVG unit, on white).
    #[arg(long, value_name = "FILE")]
    pub(crate) png: Option<PathBuf>,
}

/// `hitch elastica`.
pub(crate) fn run_elastica(args: ElasticaArgs) -> anyhow::Result<()> {
    let [x, y, th] = check_pose("--to", parse_tuple::<3>(&args.to)?)?;
    let length = check_range(
        "--length",
        parse_number(&args.length)?,
        LENGTH_MIN,
        COORD_MAX,
    )?;
    let goal = Pose::new(x, y, th);
    let sol = hitch_se2::elastica::solve(goal, length)?;
    let best = sol.best();
    let end = best.end();
    certify("elastica", end, goal)?;
    let optima: Vec<serde_json::Value> = sol
        .optima()
        .iter()
        .map(|e| {
            let p = e.end();
            serde_json::json!({
                "energy": e.energy(),
                "class": e.class(),
                "modulus": e.modulus(),
                "initial_curvature": e.curvature_at(0.0),
                "final_curvature": e.curvature_at(e.length()),
                "max_length": e.max_length(),
                "stable": e.is_stable(),
                "end": crate::cli::output::pose(p.x, p.y, p.theta),
                "legacy_end": [p.x, p.y, p.theta],
            })
        })
        .collect();
    if args.svg.is_some() || args.png.is_some() {
        let curves: Vec<Curve> = sol
            .optima()
            .iter()
            .enumerate()
            .map(|(i, e)| Curve {
                points: e.sample(400),
                cusps: Vec::new(),
                label: format!(
                    "optimum {} ({:?}), energy {:.6}",
                    i + 1,
                    e.class(),
                    e.energy()
                ),
            })
            .collect();
        let title = format!(
            "Euler elastica: (0,0,0) → ({x:.3}, {y:.3}, {th:.3}), L = {length}, ∫u² = {:.9}",
            sol.energy()
        );
        crate::cli::figure::write(
            &render(&curves, Pose::new(0.0, 0.0, 0.0), goal, &title),
            args.svg.as_deref(),
            args.png.as_deref(),
        )?;
    }
    if args.json {
        let v = serde_json::json!({
            "to": crate::cli::output::pose(x, y, th),
            "legacy_to": [x, y, th],
            "length": length,
            "energy": sol.energy(),
            "end": crate::cli::output::pose(end.x, end.y, end.theta),
            "legacy_end": [end.x, end.y, end.theta],
            "optima": sol.optima().len(),
            "candidates": sol.candidates(),
            "elasticae": optima,
        });
        println!(
            "{}",
            serde_json::to_string_pretty(&crate::cli::output::envelope("elastica", v))?
        );
        return Ok(());
    }
    println!("Optimal Euler elastica from (0,0,0) to ({x}, {y}, {th}), length {length}");
    println!("energy      {:.12}   (∫u², no factor 1/2)", sol.energy());
    println!(
        "optima      {}   ({} stable candidates compared)",
        sol.optima().len(),
        sol.candidates()
    );
    for (i, e) in sol.optima().iter().enumerate() {
        let p = e.end();
        println!(
            "  {}: {:?}, k = {}, u(0) = {:.9}, Maxwell bound {:.9}",
            i + 1,
            e.class(),
            e.modulus().map_or("-".to_string(), |k| format!("{k:.12}")),
            e.curvature_at(0.0),
            e.max_length()
        );
        println!("     end ({:.12}, {:.12}, {:.12})", p.x, p.y, p.theta);
    }
    Ok(())
}
