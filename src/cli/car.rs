//! `hitch dubins`, `hitch markov`, `hitch reeds-shepp`: shortest paths of the
//! kinematic car, printed as word, segments and length, as JSON, or drawn as
//! SVG.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;

use anyhow::{Context, bail};
use hitch_car::reeds_shepp::Cost;
use hitch_car::{Gear, Model, Path, Pose, dubins, reeds_shepp, svg};

use crate::cli::common::{parse_number, parse_tuple};
use crate::cli::output::{self, Format, TrajArgs};

/// Arguments shared by the three car commands.
#[derive(clap::Args, Debug)]
pub(crate) struct Args {
    /// Start pose `x,y,θ` (radians; `pi/2` accepted).
    #[arg(long, default_value = "0,0,0", allow_hyphen_values = true)]
    pub(crate) from: String,
    /// Goal pose `x,y,θ` (for `markov`: a point `x,y`; a θ given is ignored).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) to: String,
    /// Minimal turning radius R > 0.
    #[arg(long, default_value = "1", allow_hyphen_values = true)]
    pub(crate) radius: String,
    /// Print JSON instead of text.
    #[arg(long)]
    pub(crate) json: bool,
    /// Also write an SVG drawing of the path (start and goal cars, arcs, grid).
    #[arg(long)]
    pub(crate) svg: Option<PathBuf>,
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
    /// Cost factor on reverse length (1 = plain length).
    #[arg(long, default_value = "1", allow_hyphen_values = true)]
    pub(crate) reverse_factor: String,
    /// Cost penalty per gear change (cusp), in length units.
    #[arg(long, default_value = "0", allow_hyphen_values = true)]
    pub(crate) gear_change: String,
}

fn pose(s: &str) -> anyhow::Result<Pose> {
    let [x, y, t] = parse_tuple::<3>(s)?;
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

fn report(
    command: &str,
    title: &str,
    args: &Args,
    goal: Option<Pose>,
    best: &Path,
    all: &[Path],
) -> anyhow::Result<()> {
    if let Some(file) = &args.svg {
        let text = svg::path_svg(best, goal, title);
        std::fs::write(file, text).with_context(|| format!("writing {}", file.display()))?;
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
        pose(&args.from)?,
        pose(&args.to)?,
        parse_number(&args.radius)?,
    );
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
    let s = pose(&args.from)?;
    let r = parse_number(&args.radius)?;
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
    let (s, g, r) = (pose(&a.from)?, pose(&a.to)?, parse_number(&a.radius)?);
    let cost = Cost {
        reverse_factor: parse_number(&args.reverse_factor)?,
        gear_change: parse_number(&args.gear_change)?,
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
