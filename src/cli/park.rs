//! `hitch park` and `hitch repark`: plan a motion of the robot with a
//! trailer between two poses (nilpotent approximation, the paper's improved
//! algorithm, or exact steering) and print it, as text or JSON.

use std::path::PathBuf;

use anyhow::{Context, bail};
use hitch_planner::{Method, Plan, PlanOptions, plan, repark_plan};
use hitch_trailer::coords::Coords;
use hitch_trailer::{TrailerPose, TrailerRobot};
use serde_json::json;

use crate::cli::common::{ANGLE_MAX, COORD_MAX, check_abs, check_range, parse_number, parse_tuple};
use crate::cli::simulate::check_lengths;

/// The goal's offset from the start is at most this many robot lengths
/// `l_r + l_t` (the planner is a local steering method; far goals are for
/// `hitch plan`).
pub(crate) const OFFSET_MAX_LENGTHS: f64 = 1e3;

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
    /// Distance from the robot's reference point back to the hitch, l_r in
    /// [0, 1e6].
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) lr: f64,
    /// Distance from the hitch back to the trailer axle, l_t in [1e-6, 1e6]
    /// and at least 1e-3 (l_r + l_t).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) lt: f64,
    /// Algorithm.
    #[arg(long, value_enum, default_value = "exact")]
    pub(crate) method: MethodArg,
    /// Chart of the nilpotent steps.
    #[arg(long, value_enum, default_value = "privileged")]
    pub(crate) coords: CoordsArg,
    /// Weight α of the cost ∫√(u₁² + α²u₂²) (the paper's dilation trick),
    /// in [1e-3, 1e3].
    #[arg(long, default_value = "1", allow_hyphen_values = true)]
    pub(crate) alpha: String,
    /// Joint limit |φ| ≤ P, P in (0, π], along the whole path (exact
    /// steering rejects violating plans).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) phi_max: Option<String>,
    /// Seed of the multi-start stage of exact steering.
    #[arg(long, default_value_t = 0)]
    pub(crate) seed: u64,
    /// Print JSON (schema hitch/1: trajectory, robot, start, goal, reached,
    /// error, cost, method, coords, seconds; with --dense also controls
    /// {t,u1,u2} and path [[t,x,y,θ,φ]…]).
    #[arg(long)]
    pub(crate) json: bool,
    /// Control-time step of the dense `controls` and `path` tables of the
    /// JSON, in (0, 1e-3] (default 1e-3; at most 1e6 samples in all;
    /// written only with --dense). Before hitch/2, a --dt of at most 1e-3
    /// given with --dense and without --dense-dt also sets this step.
    #[arg(long, value_name = "CONTROL_TIME")]
    pub(crate) dense_dt: Option<f64>,
    /// Also write the dense tables `controls` and `path` (at --dense-dt)
    /// into the JSON (large: about 9,000 rows per unit of control time).
    #[arg(long)]
    pub(crate) dense: bool,
    #[command(flatten)]
    pub(crate) traj: crate::cli::output::TrajArgs,
    /// Wall-clock limit of the search in seconds, in (0, 1e6]; a search
    /// that has not reached the goal by then ends with an error. The
    /// one-off table build of the Engel solver before the search is not
    /// counted.
    #[arg(long, value_name = "SECONDS", allow_hyphen_values = true)]
    pub(crate) time_limit: Option<String>,
    /// Write an SVG drawing to FILE.
    #[arg(long, value_name = "FILE")]
    pub(crate) svg: Option<PathBuf>,
    /// Also write the drawing as a PNG to FILE (the SVG rendered by resvg,
    /// one pixel per SVG unit, on white).
    #[arg(long, value_name = "FILE")]
    pub(crate) png: Option<PathBuf>,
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
    if let Some(p) = phi_max
        && !(p > 0.0 && p <= std::f64::consts::PI)
    {
        bail!("--phi-max {p}: outside the domain (0, π]");
    }
    if let Some(d) = c.dense_dt
        && !(d.is_finite() && d > 0.0 && d <= 1e-3)
    {
        bail!("--dense-dt {d}: outside the domain (0, 1e-3]");
    }
    check_lengths(c.lr, c.lt)?;
    if c.lt < 1e-3 * (c.lr + c.lt) {
        bail!(
            "--lt {}: outside the domain l_t >= 1e-3 (l_r + l_t) = {:e}",
            c.lt,
            1e-3 * (c.lr + c.lt)
        );
    }
    // Checked here; the clock starts in `start_clock`.
    let _ = time_limit(c)?;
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
        alpha: check_range("--alpha", parse_number(&c.alpha)?, 1e-3, 1e3)?,
        phi_max,
        seed: c.seed,
        ..PlanOptions::default()
    })
}

/// The control-time step of the dense tables: `--dense-dt`, else (the
/// meaning of `--dt` before hitch/2) a `--dt` of at most 1e-3, else 1e-3.
pub(crate) fn dense_step(c: &Common) -> f64 {
    c.dense_dt
        .or(c.traj.dt.filter(|d| *d > 0.0 && *d <= 1e-3))
        .unwrap_or(1e-3)
}

/// `--time-limit` in seconds, checked.
fn time_limit(c: &Common) -> anyhow::Result<Option<f64>> {
    c.time_limit
        .as_deref()
        .map(|s| {
            let secs = parse_number(s)?;
            if !(secs > 0.0 && secs <= 1e6) {
                bail!("--time-limit {s}: outside the domain (0, 1e6] seconds");
            }
            Ok(secs)
        })
        .transpose()
}

/// The one-off table build of the Engel solver, then the clock of
/// `--time-limit` (the build is not search time).
fn start_clock(c: &Common, o: &mut PlanOptions) -> anyhow::Result<()> {
    hitch_planner::warm_up();
    o.deadline = hitch_core::Deadline::after_secs(time_limit(c)?);
    Ok(())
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
    if c.svg.is_some() || c.png.is_some() {
        let title = format!(
            "l_r = {}, l_t = {}: {} ({:?}), error {:.1e}, cost {:.4}",
            p.robot.l_r(),
            p.robot.l_t(),
            p.method.name(),
            p.coords,
            p.error,
            p.cost
        );
        crate::cli::figure::write(&p.svg(Some(title))?, c.svg.as_deref(), c.png.as_deref())?;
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
            let s = p.sample(dense_step(c))?;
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
    let scale = a.common.lr + a.common.lt;
    for (flag, v) in [("--from", [x0, y0, t0, p0]), ("--to", [x1, y1, t1, p1])] {
        check_abs(&format!("{flag} x"), v[0], COORD_MAX)?;
        check_abs(&format!("{flag} y"), v[1], COORD_MAX)?;
        check_abs(&format!("{flag} θ"), v[2], ANGLE_MAX)?;
        check_abs(&format!("{flag} φ"), v[3], ANGLE_MAX)?;
    }
    let offset = (x1 - x0).abs().max((y1 - y0).abs());
    if offset > OFFSET_MAX_LENGTHS * scale && scale.is_finite() {
        bail!(
            "--to: the goal is {offset:e} from the start, outside the domain of at most 1e3 (l_r + l_t) = {:e}",
            OFFSET_MAX_LENGTHS * scale
        );
    }
    let mut o = options(&a.common)?;
    let r = robot(&a.common)?;
    start_clock(&a.common, &mut o)?;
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
    let f = check_abs("--from-phi", parse_number(&a.from_phi)?, ANGLE_MAX)?;
    let t = check_abs("--to-phi", parse_number(&a.to_phi)?, ANGLE_MAX)?;
    let mut o = options(&a.common)?;
    let r = robot(&a.common)?;
    start_clock(&a.common, &mut o)?;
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
