//! `hitch park` and `hitch repark`: plan a motion of the robot with a
//! trailer between two poses (nilpotent approximation, the paper's improved
//! algorithm, or exact steering) and print it, as text or JSON.

use std::path::PathBuf;

use anyhow::{Context, bail};
use hitch_planner::{Method, Plan, PlanOptions, plan, repark_plan};
use hitch_trailer::coords::Coords;
use hitch_trailer::{TrailerPose, TrailerRobot};
use serde_json::json;

use crate::cli::common::{parse_number, parse_tuple};

/// Planning algorithm.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub(crate) enum MethodArg {
    /// One nilpotent step (the paper's §4).
    Nilpotent,
    /// The paper's improved algorithm: restarts along the curve (§5.2).
    Improved,
    /// Exact steering: Newton (Levenberg–Marquardt) on the true system.
    Exact,
    /// A normal extremal of the true system (shooting on its Hamiltonian
    /// system from the nilpotent and exact plans); an error if the shooting
    /// does not converge.
    Optimal,
}

/// Nilpotent coordinates.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub(crate) enum CoordsArg {
    /// The paper's linear chart Γ(q₁)⁻¹(q − q₁).
    Paper,
    /// The corrected privileged chart (`docs/math/trailer.md#the-corrected-privileged-chart`).
    Privileged,
}

/// Steering method of `hitch park`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum SteerArg {
    /// hitch's sub-Riemannian steering (`--method`).
    Sr,
    /// Laumond: piecewise-constant controls (Lafferriere–Sussmann), iterated.
    Piecewise,
    /// Laumond: sinusoidal controls (Murray–Sastry; chained form for l_r = 0), iterated.
    Sinusoidal,
}

/// Options shared by `park` and `repark`.
#[derive(clap::Args, Debug)]
pub(crate) struct Common {
    /// Distance from the robot's reference point back to the hitch (l_r ≥ 0).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) lr: f64,
    /// Distance from the hitch back to the trailer axle (l_t > 0).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) lt: f64,
    /// Algorithm.
    #[arg(long, value_enum, default_value = "exact")]
    pub(crate) method: MethodArg,
    /// Chart of the nilpotent steps.
    #[arg(long, value_enum, default_value = "privileged")]
    pub(crate) coords: CoordsArg,
    /// Weight α of the cost ∫√(u₁² + α²u₂²) (the paper's dilation trick).
    #[arg(long, default_value = "1", allow_hyphen_values = true)]
    pub(crate) alpha: String,
    /// Joint limit |φ| ≤ P along the whole path (exact steering rejects
    /// violating plans).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) phi_max: Option<String>,
    /// Seed of the multi-start stage of exact steering.
    #[arg(long, default_value_t = 0)]
    pub(crate) seed: u64,
    /// Print JSON (robot, start, goal, reached, error, cost, method, coords,
    /// seconds, controls {t,u1,u2}, path [[t,x,y,θ,φ]…]).
    #[arg(long)]
    pub(crate) json: bool,
    /// Control-time step of the dense `controls` and `path` tables of the
    /// JSON (≤ 1e-3; written only with --dense).
    #[arg(long, default_value_t = 1e-3)]
    pub(crate) dt: f64,
    /// Also write the dense tables `controls` and `path` (at --dt) into
    /// the JSON (large: about 9,000 rows per unit of control time).
    #[arg(long)]
    pub(crate) dense: bool,
    #[command(flatten)]
    pub(crate) traj: crate::cli::output::TrajArgs,
    /// Write an SVG drawing to FILE.
    #[arg(long, value_name = "FILE")]
    pub(crate) svg: Option<PathBuf>,
}

/// Arguments of `hitch park`.
#[derive(clap::Args, Debug)]
pub(crate) struct Args {
    /// Start pose `x,y,θ,φ` (angles in radians; `pi/2` accepted).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) from: String,
    /// Goal pose `x,y,θ,φ`.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) to: String,
    /// Steering method: sr (hitch's, with --method), piecewise or sinusoidal.
    #[arg(long, value_enum, default_value = "sr")]
    pub(crate) steer: SteerArg,
    #[command(flatten)]
    pub(crate) common: Common,
}

/// Arguments of `hitch repark` (x = y = θ = 0 at both ends).
#[derive(clap::Args, Debug)]
pub(crate) struct RepArgs {
    /// Start trailer angle φ₀.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) from_phi: String,
    /// Goal trailer angle φ₁.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) to_phi: String,
    #[command(flatten)]
    pub(crate) common: Common,
}

fn options(c: &Common) -> anyhow::Result<PlanOptions> {
    let phi_max = c.phi_max.as_deref().map(parse_number).transpose()?;
    if !(c.dt.is_finite() && c.dt > 0.0 && c.dt <= 1e-3) {
        bail!("--dt must be in (0, 1e-3], got {}", c.dt);
    }
    Ok(PlanOptions {
        method: match c.method {
            MethodArg::Nilpotent => Method::Nilpotent,
            MethodArg::Improved => Method::Improved,
            MethodArg::Exact => Method::Exact,
            MethodArg::Optimal => Method::Optimal,
        },
        coords: match c.coords {
            CoordsArg::Paper => Coords::Paper,
            CoordsArg::Privileged => Coords::Privileged,
        },
        alpha: parse_number(&c.alpha)?,
        phi_max,
        seed: c.seed,
        ..PlanOptions::default()
    })
}

fn pose_json(q: &TrailerPose) -> serde_json::Value {
    crate::cli::output::trailer_pose(q.x, q.y, q.theta, q.phi)
}

/// Pieces of the motion (an optimal plan is one normal extremal).
fn pieces(p: &Plan) -> usize {
    if p.extremal.is_some() {
        1
    } else {
        p.pieces.len()
    }
}

fn output(command: &str, p: &Plan, c: &Common) -> anyhow::Result<()> {
    if let Some(f) = &c.svg {
        let title = format!(
            "l_r = {}, l_t = {}: {} ({:?}), error {:.1e}, cost {:.4}",
            p.robot.l_r(),
            p.robot.l_t(),
            p.method.name(),
            p.coords,
            p.error,
            p.cost
        );
        std::fs::write(f, p.svg(Some(title))?)
            .with_context(|| format!("writing {}", f.display()))?;
    }
    let format = c.traj.format(c.json);
    if format == crate::cli::output::Format::Csv {
        let tr = c.traj.timed(p.resample(c.traj.ds)?)?;
        print!("{}", crate::cli::output::trajectory_csv(&tr));
        return Ok(());
    }
    if format == crate::cli::output::Format::Json {
        let tr = c.traj.timed(p.resample(c.traj.ds)?)?;
        let mut v = json!({
            "trajectory": crate::cli::output::trajectory(&tr, &c.traj.limits()),
            "robot": {"l_r": p.robot.l_r(), "l_t": p.robot.l_t()},
            "start": pose_json(&p.start),
            "goal": pose_json(&p.goal),
            "reached": pose_json(&p.reached),
            "error": p.error,
            "cost": p.cost,
            "weighted_cost": p.weighted_cost,
            "alpha": p.alpha,
            "method": p.method.name(),
            "coords": match p.coords { Coords::Paper => "paper", _ => "privileged" },
            "seconds": p.seconds,
            "pieces": pieces(p),
            "via": p.via.iter().map(pose_json).collect::<Vec<_>>(),
            "cusps": p.cusps()?,
        });
        if c.dense {
            let s = p.sample(c.dt)?;
            v["controls"] = json!({"t": s.t, "u1": s.u1, "u2": s.u2});
            v["path"] = json!(s.path);
        }
        println!(
            "{}",
            serde_json::to_string(&crate::cli::output::envelope(command, v))?
        );
    } else {
        println!(
            "robot      l_r = {}, l_t = {}",
            p.robot.l_r(),
            p.robot.l_t()
        );
        println!("start      {}", p.start);
        println!("goal       {}", p.goal);
        println!("reached    {}", p.reached);
        println!("error      {:.3e} (max-norm, angles mod 2π)", p.error);
        println!(
            "cost       {:.6} (∫√(u1²+u2²)); weighted (α = {}) {:.6}",
            p.cost, p.alpha, p.weighted_cost
        );
        println!(
            "method     {} ({:?} chart), {} piece(s), {} cusp(s)",
            p.method.name(),
            p.coords,
            pieces(p),
            p.cusps()?
        );
        for v in &p.via {
            println!("via        {v}");
        }
        println!("time       {:.2} ms", p.seconds * 1e3);
    }
    Ok(())
}

/// The optimal method: [`Method::Optimal`] of the library (direct method on
/// the exact plan, multiple and single shooting, multi-start from the
/// nilpotent covectors).
fn optimal(
    command: &str,
    make: impl Fn(Method) -> anyhow::Result<Plan>,
    c: &Common,
) -> anyhow::Result<()> {
    let p = make(Method::Optimal)
        .context("optimal refinement failed (use --method exact for an exact, non-optimal plan)")?;
    output(command, &p, c)?;
    if c.traj.format(c.json) == crate::cli::output::Format::Text
        && let Some(e) = &p.extremal
    {
        println!(
            "extremal   normal extremal of the true system, p(0) = {:?}",
            e.p0
        );
        if let Some(sc) = e.start_cost {
            println!("           cheapest exact plan among its starts: cost {sc:.6}");
        }
        println!(
            "           |u| deviation (Hamiltonian residual) {:.1e}",
            e.speed_deviation
        );
    }
    Ok(())
}

fn robot(c: &Common) -> anyhow::Result<TrailerRobot> {
    Ok(TrailerRobot::new(c.lr, c.lt)?)
}

/// Run `hitch park`.
pub(crate) fn run(a: Args) -> anyhow::Result<()> {
    let [x0, y0, t0, p0] = parse_tuple::<4>(&a.from)?;
    let [x1, y1, t1, p1] = parse_tuple::<4>(&a.to)?;
    let o = options(&a.common)?;
    let r = robot(&a.common)?;
    let (q0, q1) = (
        TrailerPose::new(x0, y0, t0, p0),
        TrailerPose::new(x1, y1, t1, p1),
    );
    if a.steer != SteerArg::Sr {
        return crate::cli::steer::run(a.steer, &r, q0, q1, &o, &a.common);
    }
    if matches!(a.common.method, MethodArg::Optimal) {
        hitch_planner::warm_up();
        return optimal(
            "park",
            |m| Ok(plan(&r, &q0, &q1, &PlanOptions { method: m, ..o })?),
            &a.common,
        );
    }
    let p = plan(&r, &q0, &q1, &o)?;
    output("park", &p, &a.common)
}

/// Run `hitch repark`.
pub(crate) fn run_repark(a: RepArgs) -> anyhow::Result<()> {
    let f = parse_number(&a.from_phi)?;
    let t = parse_number(&a.to_phi)?;
    let o = options(&a.common)?;
    let r = robot(&a.common)?;
    if matches!(a.common.method, MethodArg::Optimal) {
        hitch_planner::warm_up();
        return optimal(
            "repark",
            |m| Ok(repark_plan(&r, f, t, &PlanOptions { method: m, ..o })?),
            &a.common,
        );
    }
    let p = repark_plan(&r, f, t, &o)?;
    output("repark", &p, &a.common)
}
