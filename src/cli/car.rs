//! `hitch dubins`, `hitch markov`, `hitch reeds-shepp`: shortest paths of the
//! kinematic car, printed as word, segments and length, as JSON, or drawn as
//! SVG.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;

use anyhow::bail;
use hitch_car::reeds_shepp::Cost;
use hitch_car::{Gear, Model, Path, Pose, dubins, reeds_shepp, svg};

use crate::cli::common::{
    COORD_MAX, LENGTH_MIN, check_abs, check_pose, check_range, parse_number, parse_tuple,
};
use crate::cli::output::{self, Format, TrajArgs};

/// Arguments shared by the three car commands.
#[derive(clap::Args, Debug)]
pub(crate) struct Args {
    /// Start pose `x,y,θ` (radians; `pi/2` accepted); |x|, |y| ≤ 1e6, |θ| ≤ 1e6.
    #[arg(long, default_value = "0,0,0", allow_hyphen_values = true)]
    pub(crate) from: String,
    /// Goal pose `x,y,θ` (for `markov`: a point `x,y`; a θ given is ignored).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) to: String,
    /// Minimal turning radius R in [1e-6, 1e6] (the goal's offset from the
    /// start 0 or at least 1e-6 R).
    #[arg(long, default_value = "1", allow_hyphen_values = true)]
    pub(crate) radius: String,
    /// Print JSON instead of text.
    #[arg(long)]
    pub(crate) json: bool,
    /// Also write an SVG drawing of the path (start and goal cars, arcs, grid).
    #[arg(long)]
    pub(crate) svg: Option<PathBuf>,
    /// Also write the drawing as a PNG to FILE (the SVG rendered by resvg,
    /// one pixel per SVG unit, on white).
    #[arg(long, value_name = "FILE")]
    pub(crate) png: Option<PathBuf>,
    /// Print every candidate word (sorted by length), not only the shortest.
    #[arg(long)]
    pub(crate) all: bool,
    #[command(flatten)]
    pub(crate) traj: TrajArgs,
}

/// Extra arguments of `hitch reeds-shepp`.
#[derive(clap::Args, Debug)]
pub(crate) struct RsArgs {
    #[command(flatten)]
    pub(crate) common: Args,
    /// Cost factor on reverse length (1 = plain length), in [1e-6, 1e6].
    #[arg(long, default_value = "1", allow_hyphen_values = true)]
    pub(crate) reverse_factor: String,
    /// Cost penalty per gear change (cusp), in length units, in [0, 1e6].
    #[arg(long, default_value = "0", allow_hyphen_values = true)]
    pub(crate) gear_change: String,
}

/// Parse a pose given with `flag` and check it is in the domain.
fn pose_of(flag: &str, s: &str) -> anyhow::Result<Pose> {
    let [x, y, t] = check_pose(flag, parse_tuple::<3>(s)?)?;
    Ok(Pose::new(x, y, t))
}

/// A car path in the schema's encoding.
fn path_json(p: &Path) -> serde_json::Value {
    let (s, e) = (p.start(), p.end_pose());
    serde_json::json!({
        "model": p.model(),
        "word": p.word().as_str(),
        "length": output::num(p.length()),
        "radius": output::num(p.radius()),
        "start": output::pose(s.x, s.y, s.theta),
        "end": output::pose(e.x, e.y, e.theta),
        "cusps": p.cusps(),
        "segments": output::car_segments(p),
    })
}

/// The radius, in `[1e-6, 1e6]`.
fn radius(s: &str) -> anyhow::Result<f64> {
    check_range("--radius", parse_number(s)?, LENGTH_MIN, COORD_MAX)
}

/// The goal's offset from the start is 0 or at least `1e-6 R`: below that
/// the query is at the crate's tolerance (`1e-10 R`), and a shortest path
/// there would be decided by rounding.
fn check_offset(dx: f64, dy: f64, r: f64) -> anyhow::Result<()> {
    let d = dx.hypot(dy);
    if d > 0.0 && d < LENGTH_MIN * r {
        bail!(
            "--to: the goal is {d:e} from the start, below the domain's 1e-6 R = {:e} (0 or at least 1e-6 R)",
            LENGTH_MIN * r
        );
    }
    Ok(())
}

fn report(
    command: &str,
    title: &str,
    args: &Args,
    goal: Option<Pose>,
    best: &Path,
    all: &[Path],
) -> anyhow::Result<()> {
    if args.svg.is_some() || args.png.is_some() {
        let text = svg::path_svg(best, goal, title);
        crate::cli::figure::write(&text, args.svg.as_deref(), args.png.as_deref())?;
    }
    let format = args.traj.format(args.json);
    if format != Format::Text {
        let tr = args.traj.timed(best.resample(args.traj.ds)?)?;
        if format == Format::Csv {
            return emit(&output::trajectory_csv(&tr));
        }
        let st = best.start();
        let to = match goal {
            Some(g) => output::pose(g.x, g.y, g.theta),
            None => {
                let e = best.end_pose();
                serde_json::json!({"x": output::num(e.x), "y": output::num(e.y)})
            }
        };
        let mut body = serde_json::json!({
            "query": { "from": output::pose(st.x, st.y, st.theta), "to": to,
                "radius": output::num(best.radius()) },
            "path": path_json(best),
            "trajectory": output::trajectory(&tr, &args.traj.limits()),
        });
        if args.all {
            body["candidates"] = all.iter().map(path_json).collect();
        }
        let v = output::envelope(command, body);
        return emit(&(serde_json::to_string_pretty(&v)? + "\n"));
    }
    let mut o = format!("{title}\n");
    print_path(&mut o, best, goal);
    if args.all {
        let _ = writeln!(o, "candidates ({}):", all.len());
        for p in all {
            let _ = writeln!(o, "  {:<12} {:.9}", p.word().to_string(), p.length());
        }
    }
    emit(&o)
}

/// Write to stdout; a closed pipe (`| head`) is not an error.
fn emit(text: &str) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        r => Ok(r?),
    }
}

fn print_path(o: &mut String, p: &Path, goal: Option<Pose>) {
    let _ = writeln!(o, "word      {}", p.word());
    let _ = writeln!(o, "length    {:.12}", p.length());
    if p.model() == Model::ReedsShepp {
        let _ = writeln!(
            o,
            "cusps     {}   (reverse length {:.9})",
            p.cusps(),
            p.reverse_length()
        );
    }
    let _ = writeln!(o, "segments");
    for (i, s) in p.segments().iter().enumerate() {
        let gear = if s.gear == Gear::Forward {
            "forward"
        } else {
            "reverse"
        };
        let _ = writeln!(
            o,
            "  {}  {}  {:<8} length {:>14.9}  turn {:>+9.4}°",
            i + 1,
            s.steer.letter(),
            gear,
            s.length,
            s.turn(p.radius()).to_degrees()
        );
    }
    let e = p.end_pose();
    let _ = match goal {
        Some(g) => writeln!(
            o,
            "end       {e:.9}   (|Δpos| {:.1e}, |Δθ| {:.1e})",
            e.distance(g),
            e.heading_distance(g)
        ),
        None => writeln!(o, "end       {e:.9}"),
    };
}

/// `hitch dubins`.
pub(crate) fn run_dubins(args: Args) -> anyhow::Result<()> {
    let (s, g, r) = (
        pose_of("--from", &args.from)?,
        pose_of("--to", &args.to)?,
        radius(&args.radius)?,
    );
    check_offset(g.x - s.x, g.y - s.y, r)?;
    let best = dubins::shortest(s, g, r)?;
    let all = if args.all {
        dubins::candidates(s, g, r)?.to_vec()
    } else {
        Vec::new()
    };
    let title = format!("Dubins  {s:.4} → {g:.4}  R = {r}");
    report("dubins", &title, &args, Some(g), &best, &all)
}

/// `hitch markov`.
pub(crate) fn run_markov(args: Args) -> anyhow::Result<()> {
    let s = pose_of("--from", &args.from)?;
    let r = radius(&args.radius)?;
    let (x, y) = match parse_tuple::<2>(&args.to) {
        Ok([x, y]) => (x, y),
        Err(_) => match parse_tuple::<3>(&args.to) {
            Ok([x, y, _]) => (x, y),
            Err(_) => bail!(
                "--to must be x,y (or x,y,θ with θ ignored), got {:?}",
                args.to
            ),
        },
    };
    check_abs("--to x", x, COORD_MAX)?;
    check_abs("--to y", y, COORD_MAX)?;
    check_offset(x - s.x, y - s.y, r)?;
    let best = dubins::shortest_to_point(s, x, y, r)?;
    let all = if args.all {
        hitch_car::markov::candidates(s, x, y, r)?.to_vec()
    } else {
        Vec::new()
    };
    let title = format!("Markov (free final heading)  {s:.4} → ({x:.4}, {y:.4})  R = {r}");
    report("markov", &title, &args, None, &best, &all)
}

/// `hitch reeds-shepp`.
pub(crate) fn run_reeds_shepp(args: RsArgs) -> anyhow::Result<()> {
    let a = &args.common;
    let (s, g, r) = (
        pose_of("--from", &a.from)?,
        pose_of("--to", &a.to)?,
        radius(&a.radius)?,
    );
    check_offset(g.x - s.x, g.y - s.y, r)?;
    let cost = Cost {
        reverse_factor: check_range(
            "--reverse-factor",
            parse_number(&args.reverse_factor)?,
            LENGTH_MIN,
            COORD_MAX,
        )?,
        gear_change: check_range(
            "--gear-change",
            parse_number(&args.gear_change)?,
            0.0,
            COORD_MAX,
        )?,
    };
    let best = reeds_shepp::shortest_with_cost(s, g, r, cost)?;
    let all = if a.all {
        reeds_shepp::candidates(s, g, r)?.to_vec()
    } else {
        Vec::new()
    };
    let mut title = format!("Reeds–Shepp  {s:.4} → {g:.4}  R = {r}");
    if cost != Cost::default() {
        title.push_str(&format!(
            "  cost: reverse ×{}, +{} per cusp",
            cost.reverse_factor, cost.gear_change
        ));
    }
    report("reeds-shepp", &title, a, Some(g), &best, &all)
}
