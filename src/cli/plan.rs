//! `hitch plan SCENARIO.toml`: plan a collision-free path among obstacles
//! (a car: Laumond's scheme with Reeds–Shepp steering, `hitch_motion::car`;
//! a robot with a trailer: exact steering, RRT-Connect and a primitive search,
//! `hitch_motion::trailer`; a truck: `hitch_motion::truck`, its trajectory
//! with the steering angle) and print it as text or JSON, optionally drawn
//! as SVG.

use std::io::Write as _;
use std::path::PathBuf;

use anyhow::Context;
use hitch_car::{Gear, Pose, svg::Scene};
use hitch_core::draw::palette;
use hitch_motion::trailer::Motion;
use hitch_motion::{CarMethod, CarPlan, Options, Plan, TrailerMethod, TrailerPlan};
use hitch_world::{Footprint, Obstacle, Scenario, Vehicle};
use serde_json::json;

/// Arguments of `hitch plan` (a progress bar is drawn on stderr for runs
/// over a second).
#[derive(clap::Args, Debug)]
pub(crate) struct Args {
    /// Scenario file (TOML; see `scenarios/` and `hitch_world::scenario`).
    pub(crate) scenario: PathBuf,
    /// Write an SVG drawing (obstacles, path, the vehicle at intervals, the
    /// start in green and the goal in red, both labelled) to FILE.
    #[arg(long, value_name = "FILE")]
    pub(crate) svg: Option<PathBuf>,
    /// Also write the drawing as a PNG to FILE (the SVG rendered by resvg,
    /// one pixel per SVG unit, on white).
    #[arg(long, value_name = "FILE")]
    pub(crate) png: Option<PathBuf>,
    /// Print JSON (schema hitch/1, docs/output.md): the trajectory, and car:
    /// scenario, method, length, cusps, clearance, seconds, pieces, poses
    /// `{x, y, theta}` every 0.05 m; trailer: scenario, method, cost, cusps,
    /// clearance, joint_clearance, goal_error, seconds, motions, poses
    /// `{t, x, y, theta, phi}` every 0.05 of control time (the arrays of
    /// before as `legacy_poses`, until hitch/2).
    #[arg(long)]
    pub(crate) json: bool,
    /// Seed of the shortcut optimization and of RRT-Connect's sampling.
    #[arg(long, default_value_t = 0)]
    pub(crate) seed: u64,
    /// Time limit in seconds (the best path so far is returned).
    #[arg(long, value_name = "S")]
    pub(crate) time_limit: Option<f64>,
    /// Clearance margin in metres (samples keep ≥ m, the path is certified ≥ m/2).
    #[arg(long, default_value_t = 0.02)]
    pub(crate) margin: f64,
    /// Planner. Car: `auto` (the default: Hybrid A* on a budget of
    /// expansions, else `laumond`, else `rrt-connect`, else Hybrid A*
    /// without a budget; counts, never clocks), `laumond` (holonomic path,
    /// subdivision with Reeds–Shepp steering, shortcuts) or `rrt-connect`
    /// (RRT-Connect with Reeds–Shepp steering, shortcuts). Trailer: `auto`
    /// (the default: Hybrid A* on a budget of expansions, else
    /// `rrt-connect`, else `laumond`, else direct exact steering, else
    /// `lattice`; counts, never clocks), `laumond` (guide path, subdivision with exact steering,
    /// shortcuts), `lattice` (bidirectional search over motion
    /// primitives joined by exact steering, shortcuts) or `rrt-connect`
    /// (RRT-Connect over motion primitives, trees joined by exact
    /// steering, shortcuts). Both vehicles: `hybrid-a*` (or `hybrid`),
    /// the resolution-complete Hybrid A* with analytic expansion by exact
    /// steering (Reeds–Shepp for a car), then shortcuts. Truck
    /// (`kind = "truck"`): `hybrid-a*`, the only one (steering-limited
    /// primitives, analytic expansion by hitch-tractor's local planner).
    #[arg(long, value_name = "METHOD")]
    pub(crate) method: Option<String>,
    /// Trailer: the local steering, `sr` (hitch's exact sub-Riemannian
    /// steering, the default), `piecewise` or `sinusoidal` (Laumond's
    /// methods iterated to ε ≤ 1e-9; `hitch_motion::trailer::Steering`).
    #[arg(long, value_name = "METHOD", default_value = "sr", value_parser = ["sr", "piecewise", "sinusoidal"])]
    pub(crate) steer: String,
    #[command(flatten)]
    pub(crate) traj: crate::cli::output::TrajArgs,
}

/// Run `hitch plan`.
pub(crate) fn run(args: Args) -> anyhow::Result<()> {
    let sc = Scenario::from_file(&args.scenario)?;
    if let Some(t) = args.time_limit
        && !(t.is_finite() && t > 0.0)
    {
        anyhow::bail!("--time-limit {t} is not a positive number of seconds");
    }
    let trailer = matches!(sc.vehicle, Vehicle::Trailer { .. });
    if let (Vehicle::Truck { .. }, Some(m)) = (&sc.vehicle, args.method.as_deref())
        && !matches!(m, "hybrid-a*" | "hybrid")
    {
        anyhow::bail!("--method {m}: expected hybrid-a* (or hybrid) for a truck scenario");
    }
    let names = |all: &[&str]| all.join(", ");
    let (method, trailer_method) = match (trailer, args.method.as_deref()) {
        (false, None) => (Options::default().method, TrailerMethod::Auto),
        (false, Some(m)) => match CarMethod::from_name(m) {
            Some(c) => (c, TrailerMethod::Auto),
            None => anyhow::bail!(
                "--method {m}: expected {} for a car scenario",
                names(&CarMethod::ALL.iter().map(|c| c.name()).collect::<Vec<_>>())
            ),
        },
        (true, None) => (CarMethod::Laumond, Options::default().trailer_method),
        (true, Some(m)) => match TrailerMethod::from_name(m) {
            Some(t) => (CarMethod::Laumond, t),
            None => anyhow::bail!(
                "--method {m}: expected {} for a trailer scenario",
                names(
                    &TrailerMethod::ALL
                        .iter()
                        .map(|t| t.name())
                        .collect::<Vec<_>>()
                )
            ),
        },
    };
    let options = Options {
        seed: args.seed,
        time_limit: args.time_limit,
        margin: args.margin,
        method,
        trailer_method,
        steering: hitch_motion::trailer::Steering::from_name(&args.steer).unwrap_or_default(),
        ..Options::default()
    };
    let bar = crate::cli::progress::Bar::new();
    let planned =
        hitch_motion::plan_with_progress(&sc, &options, Some(&|stage, f| bar.report(stage, f)));
    bar.done();
    let planned = match planned {
        Ok(p) => p,
        Err(e) => {
            // The scenario is still drawn (obstacles, start and goal bodies),
            // so a file that cannot be planned yet can be checked by eye.
            if args.svg.is_some() || args.png.is_some() {
                let mut scene = scenario_scene(&sc);
                label_start_goal(&mut scene, &sc);
                scene.title(&format!(
                    "{}: start green, goal red (not planned, see the error)",
                    sc.name
                ));
                crate::cli::figure::write(
                    &scene.to_svg(1000.0),
                    args.svg.as_deref(),
                    args.png.as_deref(),
                )?;
            }
            return Err(e).with_context(|| format!("planning {}", args.scenario.display()));
        }
    };
    match planned {
        Plan::Car(p) => print_car(&args, &sc, method, &p),
        Plan::Trailer(p) => print_trailer(&args, &sc, &p),
        Plan::Truck(p) => print_truck(&args, &sc, &p),
    }
}

/// Prints (and draws) a car plan.
fn print_car(args: &Args, sc: &Scenario, method: CarMethod, p: &CarPlan) -> anyhow::Result<()> {
    if args.svg.is_some() || args.png.is_some() {
        crate::cli::figure::write(&draw(sc, p), args.svg.as_deref(), args.png.as_deref())?;
    }
    let format = args.traj.format(args.json);
    let tr = args.traj.timed(p.resample(args.traj.ds)?)?;
    if format == crate::cli::output::Format::Csv {
        return write_out(&crate::cli::output::trajectory_csv(&tr));
    }
    let text = if format == crate::cli::output::Format::Json {
        let sampled = p.sample(0.05)?;
        let poses: Vec<_> = sampled
            .iter()
            .map(|q| crate::cli::output::pose(q.x, q.y, q.theta))
            .collect();
        let legacy_poses: Vec<[f64; 3]> = sampled.iter().map(|q| [q.x, q.y, q.theta]).collect();
        let pieces: Vec<_> = p
            .pieces
            .iter()
            .map(|x| {
                json!({
                    "start": [x.start().x, x.start().y, x.start().theta],
                    "word": x.word().as_str(),
                    "length": x.length(),
                    "segments": crate::cli::output::car_segments(x),
                })
            })
            .collect();
        let end = p.end_pose();
        let goal = sc.goal.pose;
        serde_json::to_string_pretty(&crate::cli::output::envelope(
            "plan",
            json!({
                "vehicle": "car",
                "trajectory": crate::cli::output::trajectory(&tr, &args.traj.limits()),
                "scenario": sc.name,
                "seed": args.seed,
                "method": method.name(),
                "length": p.length,
                "initial_length": p.initial_length,
                "cusps": tr.cusps().len(),
                "clearance": { "sampled": p.clearance.sampled, "certified": p.clearance.certified },
                "goal_error": end.distance(goal),
                "seconds": p.seconds,
                "timed_out": p.timed_out,
                "steer_calls": p.steer_calls,
                "shortcuts": p.shortcuts,
                "holonomic": p.holonomic,
                "pieces": pieces,
                "poses": poses,
                "legacy_poses": legacy_poses,
            }),
        ))? + "\n"
    } else {
        let mut s = format!(
            "{}: length {:.3} m (before shortcuts {:.3}), {} cusps, clearance {:.3} m sampled / ≥ {:.3} m certified, goal error {:.1e}, {:.1} ms{}\n",
            sc.name,
            p.length,
            p.initial_length,
            tr.cusps().len(),
            p.clearance.sampled,
            p.clearance.certified,
            p.end_pose().distance(sc.goal.pose),
            p.seconds * 1e3,
            if p.timed_out { " (time limit)" } else { "" }
        );
        s += "manoeuvres (gear, length, turn) and waypoints at the cusps:\n";
        s += &crate::cli::output::manoeuvres(&tr);
        s += "pieces (start x, y in m, heading in rad; word; length in m):\n";
        for x in &p.pieces {
            s += &format!(
                "  from ({:.3}, {:.3}, {:.4})  {:<12} {:.3}\n",
                x.start().x,
                x.start().y,
                x.start().theta,
                x.word().as_str(),
                x.length()
            );
        }
        s
    };
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        r => Ok(r?),
    }
}

fn body_polygon(fp: &Footprint, q: Pose) -> Vec<(f64, f64)> {
    match fp.corners(q) {
        Some(c) => c.iter().map(|p| (p[0], p[1])).collect(),
        None => {
            let r = fp.inner_radius();
            (0..24)
                .map(|k| {
                    let a = k as f64 * std::f64::consts::TAU / 24.0;
                    (q.x + r * a.cos(), q.y + r * a.sin())
                })
                .collect()
        }
    }
}

/// Bounds, obstacles, every body at the goal (red) and at the start
/// (green), each labelled on the figure.
fn scenario_scene(sc: &Scenario) -> Scene {
    use hitch_core::draw::palette::{GOAL, GOAL_FILL, START, START_FILL};
    let mut scene = Scene::new();
    scene.unit("m");
    let b = sc.world.bounds();
    scene.polygon(
        &[(b[0], b[1]), (b[2], b[1]), (b[2], b[3]), (b[0], b[3])],
        "none",
        "#000",
    );
    for o in sc.world.obstacles() {
        let pts: Vec<_> = match o {
            Obstacle::Polygon { points } => points.iter().map(|q| (q[0], q[1])).collect(),
            Obstacle::Disk { center, radius } => (0..48)
                .map(|k| {
                    let a = k as f64 * std::f64::consts::TAU / 48.0;
                    (center[0] + radius * a.cos(), center[1] + radius * a.sin())
                })
                .collect(),
        };
        scene.polygon(&pts, "#9aa3ad", "#4a525a");
    }
    for (fp, q) in sc.vehicle.bodies(sc.goal) {
        scene.polygon(&body_polygon(&fp, q), &format!("{GOAL_FILL}99"), GOAL);
    }
    for (fp, q) in sc.vehicle.bodies(sc.start) {
        scene.polygon(&body_polygon(&fp, q), &format!("{START_FILL}66"), START);
    }
    scene
}

/// The labels `start` (above the start's bodies) and `goal` (below the
/// goal's), drawn last so that nothing covers them.
fn label_start_goal(scene: &mut Scene, sc: &Scenario) {
    use hitch_core::draw::palette::{GOAL_TEXT, START};
    let b = sc.world.bounds();
    let gap = 0.025 * (b[2] - b[0]).hypot(b[3] - b[1]);
    let extent = |st| {
        let pts: Vec<(f64, f64)> = sc
            .vehicle
            .bodies(st)
            .into_iter()
            .flat_map(|(fp, q)| body_polygon(&fp, q))
            .collect();
        let n = pts.len().max(1) as f64;
        let cx = pts.iter().map(|p| p.0).sum::<f64>() / n;
        let hi = pts.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
        let lo = pts.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
        (cx, hi, lo)
    };
    let (sx, shi, _) = extent(sc.start);
    let (gx, _, glo) = extent(sc.goal);
    scene.text(sx, shi + 0.5 * gap, "start", START);
    scene.text(gx, glo - gap, "goal", GOAL_TEXT);
}

/// The drawing: bounds, obstacles, the holonomic path (thin grey), the path
/// (forward blue, reverse orange), the car every ~length/14, the start in
/// green, the goal in red.
fn draw(sc: &Scenario, p: &CarPlan) -> String {
    let mut scene = scenario_scene(sc);
    let fp = match sc.vehicle {
        Vehicle::Car { footprint, .. } => footprint,
        Vehicle::Trailer { robot, .. } => robot,
        Vehicle::Truck { tractor, .. } => tractor,
    };
    let holo: Vec<_> = p.holonomic.iter().map(|q| (q[0], q[1])).collect();
    scene.polyline(&holo, "#c8c8c8", 0.04);
    // Path by gear runs, from the exact pieces sampled every 2 cm.
    let step = 0.02;
    for piece in &p.pieces {
        let mut s0 = 0.0;
        for seg in piece.segments() {
            if seg.length <= 0.0 {
                continue;
            }
            let n = (seg.length / step).ceil().max(1.0) as usize;
            let pts: Vec<_> = (0..=n)
                .map(|k| {
                    let q = piece.pose_at(s0 + seg.length * k as f64 / n as f64);
                    (q.x, q.y)
                })
                .collect();
            let color = if seg.gear == Gear::Forward {
                palette::FORWARD
            } else {
                palette::REVERSE
            };
            scene.polyline(&pts, color, 0.06);
            s0 += seg.length;
        }
    }
    let n = 14;
    for k in 1..n {
        let q = p.pose_at(p.length * k as f64 / n as f64);
        scene.polygon(&body_polygon(&fp, q), "none", "#5b7fa8");
    }
    label_start_goal(&mut scene, sc);
    scene
        .title(&format!(
            "{}: {:.2} m, {} cusps, clearance ≥ {:.3} m",
            sc.name, p.length, p.cusps, p.clearance.certified
        ))
        .legend(palette::FORWARD, "forward")
        .legend(palette::REVERSE, "reverse")
        .legend(palette::START, "start")
        .legend(palette::GOAL, "goal")
        .legend("#c8c8c8", "holonomic path");
    scene.to_svg(1000.0)
}

/// Prints (and draws) a trailer plan.
fn print_trailer(args: &Args, sc: &Scenario, p: &TrailerPlan) -> anyhow::Result<()> {
    let samples = p.sample(0.05)?;
    if args.svg.is_some() || args.png.is_some() {
        crate::cli::figure::write(
            &draw_trailer(sc, p, &samples)?,
            args.svg.as_deref(),
            args.png.as_deref(),
        )?;
    }
    let format = args.traj.format(args.json);
    let tr = args.traj.timed(p.resample(args.traj.ds)?)?;
    if format == crate::cli::output::Format::Csv {
        return write_out(&crate::cli::output::trajectory_csv(&tr));
    }
    let text = if format == crate::cli::output::Format::Json {
        let motions: Vec<_> = p
            .motions
            .iter()
            .map(|m| match m {
                Motion::Constant { u1, u2, duration } => json!({
                    "kind": "constant", "u1": u1, "u2": u2, "duration": duration,
                }),
                Motion::Steered(x) => json!({
                    "kind": "steered",
                    "psi0": x.kappa.theta, "omega0": x.kappa.c, "alpha": x.kappa.alpha,
                    "duration": x.length, "beta": x.beta, "mu": x.mu,
                }),
            })
            .collect();
        let poses: Vec<_> = samples
            .iter()
            .map(|(t, q)| {
                let mut o = crate::cli::output::trailer_pose(q.x, q.y, q.theta, q.phi);
                o["t"] = crate::cli::output::num(*t);
                o
            })
            .collect();
        let legacy_poses: Vec<[f64; 5]> = samples
            .iter()
            .map(|(t, q)| [*t, q.x, q.y, q.theta, q.phi])
            .collect();
        serde_json::to_string_pretty(&crate::cli::output::envelope(
            "plan",
            json!({
                "vehicle": "trailer",
                "trajectory": crate::cli::output::trajectory(&tr, &args.traj.limits()),
                "scenario": sc.name,
                "seed": args.seed,
                "method": p.method,
                "steering": p.rig.steering.name(),
                "cost": p.cost,
                "initial_cost": p.initial_cost,
                "cusps": tr.cusps().len(),
                "clearance": { "sampled": p.clearance.sampled, "certified": p.clearance.certified },
                "joint_clearance": p.joint_clearance,
                "goal_error": p.goal_error,
                "seconds": p.seconds,
                "timed_out": p.timed_out,
                "steer_calls": p.steer_calls,
                "expansions": p.expansions,
                "shortcuts": p.shortcuts,
                "motions": motions,
                "poses": poses,
                "legacy_poses": legacy_poses,
            }),
        ))? + "\n"
    } else {
        let mut s = format!(
            "{}: {}, cost {:.3} (before shortcuts {:.3}), {} cusps, clearance {:.3} m sampled / ≥ {:.3} m certified, joint ≥ {:.3} rad from the limit, goal error {:.1e}, {:.1} ms{}\n",
            sc.name,
            p.method,
            p.cost,
            p.initial_cost,
            tr.cusps().len(),
            p.clearance.sampled,
            p.clearance.certified,
            p.joint_clearance,
            p.goal_error,
            p.seconds * 1e3,
            if p.timed_out { " (time limit)" } else { "" }
        );
        s += &format!(
            "manoeuvres (gear, length, turn) and waypoints at the cusps ({} motions):\n",
            p.motions.len()
        );
        s += &crate::cli::output::manoeuvres(&tr);
        s
    };
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        r => Ok(r?),
    }
}

/// The trailer drawing: the robot's reference path (forward blue, reverse
/// orange), robot and trailer every ~cost/16, start green, goal grey.
fn draw_trailer(
    sc: &Scenario,
    p: &TrailerPlan,
    samples: &[(f64, hitch_trailer::TrailerPose)],
) -> anyhow::Result<String> {
    let mut scene = scenario_scene(sc);
    let law = hitch_motion::trailer::MotionLaw::new(&p.motions)?;
    let t_end = law.knots().last().copied().unwrap_or(0.0);
    // Runs of equal sign of u1 (sampled at the drawing's poses).
    let mut run: Vec<(f64, f64)> = Vec::new();
    let mut fwd = true;
    for (i, (t, q)) in samples.iter().enumerate() {
        let tm = if i + 1 < samples.len() {
            0.5 * (t + samples[i + 1].0)
        } else {
            *t
        };
        let u1 = hitch_trailer::ControlLaw::at(&law, tm.min(t_end)).0;
        let f = u1 >= 0.0;
        run.push((q.x, q.y));
        if f != fwd && run.len() > 1 {
            let color = if fwd {
                palette::FORWARD
            } else {
                palette::REVERSE
            };
            scene.polyline(&run, color, 0.06);
            run = vec![(q.x, q.y)];
        }
        fwd = f;
    }
    let color = if fwd {
        palette::FORWARD
    } else {
        palette::REVERSE
    };
    scene.polyline(&run, color, 0.06);
    let n = 16;
    for k in 1..n {
        let t = t_end * k as f64 / n as f64;
        let i = samples
            .partition_point(|(s, _)| *s < t)
            .min(samples.len() - 1);
        let q = samples[i].1;
        let st = hitch_world::State {
            pose: Pose::new(q.x, q.y, q.theta),
            phi: Some(q.phi),
        };
        for (j, (fp, pose)) in sc.vehicle.bodies(st).into_iter().enumerate() {
            let c = if j == 0 { "#5b7fa8" } else { "#b07a3a" };
            scene.polygon(&body_polygon(&fp, pose), "none", c);
        }
    }
    label_start_goal(&mut scene, sc);
    scene
        .title(&format!(
            "{}: cost {:.2}, {} cusps, clearance ≥ {:.3} m",
            sc.name, p.cost, p.cusps, p.clearance.certified
        ))
        .legend(palette::FORWARD, "forward")
        .legend(palette::REVERSE, "reverse")
        .legend("#5b7fa8", "robot")
        .legend("#b07a3a", "trailer")
        .legend(palette::START, "start")
        .legend(palette::GOAL, "goal");
    Ok(scene.to_svg(1000.0))
}

/// Write to stdout; a closed pipe (`| head`) is not an error.
fn write_out(text: &str) -> anyhow::Result<()> {
    use std::io::Write as _;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        r => Ok(r?),
    }
}

/// The truck's trajectory object: the shared one (`output::trajectory`)
/// with the steering angle `delta` (rad) as the last column and the
/// vehicle's `max_steer_rate` (rad/s, `"inf"` for none) in `limits`.
fn truck_trajectory(
    tr: &hitch_core::trajectory::Trajectory,
    limits: &hitch_core::trajectory::Limits,
    max_steer_rate: f64,
) -> serde_json::Value {
    let mut v = crate::cli::output::trajectory(tr, limits);
    if let Some(l) = v.get_mut("limits").and_then(|l| l.as_object_mut()) {
        l.insert(
            "max_steer_rate".into(),
            crate::cli::output::num(max_steer_rate),
        );
    }
    for (key, value) in [("columns", "delta"), ("units", "rad")] {
        if let Some(a) = v.get_mut(key).and_then(|c| c.as_array_mut()) {
            a.push(json!(value));
        }
    }
    if let Some(rows) = v.get_mut("rows").and_then(|r| r.as_array_mut()) {
        for (row, p) in rows.iter_mut().zip(tr.samples()) {
            if let Some(r) = row.as_array_mut() {
                r.push(crate::cli::output::num(p.delta.unwrap_or(f64::NAN)));
            }
        }
    }
    v
}

/// The truck's trajectory as CSV: the shared columns and `delta [rad]`.
fn truck_csv(tr: &hitch_core::trajectory::Trajectory) -> String {
    let csv = crate::cli::output::trajectory_csv(tr);
    let mut out = String::with_capacity(csv.len() + 24 * tr.samples().len());
    for (k, line) in csv.lines().enumerate() {
        out += line;
        if k == 0 {
            out += ",delta [rad]";
        } else if let Some(d) = tr.samples().get(k - 1).and_then(|p| p.delta) {
            out += &format!(",{d}");
        }
        out.push('\n');
    }
    out
}

/// The truck drawing: the tractor's rear-axle path (forward blue, reverse
/// orange), the trailer axle's path (thin brown), both bodies every ~1/14
/// of the path and at every cusp, start (green) and goal (red) labelled.
fn draw_truck(
    sc: &Scenario,
    v: &hitch_tractor::Tractor,
    path: &hitch_tractor::TractorPath,
    title: &str,
) -> anyhow::Result<String> {
    const START: &str = "#2a9d3a";
    const GOAL: &str = "#c0392b";
    let mut scene = scenario_scene(sc);
    let fine = path.resample(v, 0.05)?;
    let s = fine.samples();
    let mut run: Vec<(f64, f64)> = Vec::new();
    let mut axle: Vec<(f64, f64)> = Vec::new();
    for (i, p) in s.iter().enumerate() {
        run.push((p.x, p.y));
        if let Some(t) = p.trailer {
            axle.push((t.x, t.y));
        }
        let end = i + 1 == s.len() || s[i + 1].gear != p.gear;
        if end {
            let color = if p.gear > 0 { "#1f6fd1" } else { "#e07b00" };
            scene.polyline(&run, color, 0.08);
            run = vec![(p.x, p.y)];
        }
    }
    scene.polyline(&axle, "#b07a3a", 0.04);
    let state = |p: &hitch_core::trajectory::Sample| hitch_world::State {
        pose: Pose::new(p.x, p.y, p.theta),
        phi: p.trailer.map(|t| t.phi),
    };
    let mut drawn: Vec<usize> = (1..14).map(|k| k * (s.len() - 1) / 14).collect();
    drawn.extend(fine.cusps().iter().copied());
    drawn.sort_unstable();
    drawn.dedup();
    for i in drawn {
        for (j, (fp, pose)) in sc.vehicle.bodies(state(&s[i])).into_iter().enumerate() {
            let c = if j == 0 { "#5b7fa8" } else { "#b07a3a" };
            scene.polygon(&body_polygon(&fp, pose), "none", c);
        }
    }
    for (fp, q) in sc.vehicle.bodies(sc.goal) {
        scene.polygon(&body_polygon(&fp, q), "none", GOAL);
    }
    for (fp, q) in sc.vehicle.bodies(sc.start) {
        scene.polygon(&body_polygon(&fp, q), "none", START);
    }
    // Labels beside the tractor's front at start and goal.
    let front = |st: hitch_world::State| {
        let (sn, cs) = st.pose.theta.sin_cos();
        let reach = match v.tractor_body {
            Footprint::Rectangle {
                length,
                rear_overhang,
                ..
            } => length - rear_overhang,
            Footprint::Disk { radius } => radius,
        } + 0.6;
        (st.pose.x + reach * cs, st.pose.y + reach * sn)
    };
    let (x, y) = front(sc.start);
    scene.text(x, y, "start", START);
    let (x, y) = front(sc.goal);
    scene.text(x, y, "goal", GOAL);
    scene
        .title(title)
        .legend("#1f6fd1", "forward")
        .legend("#e07b00", "reverse")
        .legend("#5b7fa8", "tractor")
        .legend("#b07a3a", "trailer and its axle's path")
        .legend(START, "start")
        .legend(GOAL, "goal");
    Ok(scene.to_svg(1000.0))
}

/// Prints (and draws) a truck plan: text (manoeuvres with the steering
/// angle), `--json` (the hitch/1 envelope, the trajectory with `delta`), or
/// `--format csv`; `--svg` draws both bodies along the path.
fn print_truck(args: &Args, sc: &Scenario, p: &hitch_motion::TruckPlan) -> anyhow::Result<()> {
    let v = &p.vehicle;
    let path = p.path();
    if let Some(file) = &args.svg {
        let title = format!(
            "{}: {:.2} m, {} cusps, clearance ≥ {:.3} m, goal error {:.1e}",
            sc.name, p.length, p.cusps, p.clearance.certified, p.goal_error
        );
        std::fs::write(file, draw_truck(sc, v, &path, &title)?)
            .with_context(|| format!("writing {}", file.display()))?;
    }
    let format = args.traj.format(args.json);
    let limits = args.traj.limits();
    let rate = v.max_steer_rate.unwrap_or(f64::INFINITY);
    let tr = path.trajectory(v, args.traj.ds, &limits)?;
    if format == crate::cli::output::Format::Csv {
        return write_out(&truck_csv(&tr));
    }
    let text = if format == crate::cli::output::Format::Json {
        let pieces: Vec<_> = p
            .pieces
            .iter()
            .map(|x| {
                json!({
                    "gear": x.gear(),
                    "length": x.length.abs(),
                    "curvature": x.curvature,
                    "delta": v.steer_for(x.curvature),
                })
            })
            .collect();
        let st =
            |q: hitch_tractor::State| crate::cli::output::trailer_pose(q.x, q.y, q.theta, q.phi);
        serde_json::to_string_pretty(&crate::cli::output::envelope(
            "plan",
            json!({
                "vehicle": "truck",
                "trajectory": truck_trajectory(&tr, &limits, rate),
                "scenario": sc.name,
                "seed": args.seed,
                "method": "hybrid-a*",
                "truck": {
                    "wheelbase": v.wheelbase, "max_steer": v.max_steer,
                    "min_radius": v.min_radius(),
                    "max_steer_rate": crate::cli::output::num(rate),
                    "hitch_offset": v.hitch_offset, "trailer_length": v.trailer_length,
                    "phi_max": v.phi_max,
                },
                "start": st(p.start),
                "goal": st(p.goal),
                "reached": st(p.reached),
                "goal_error": p.goal_error,
                "length": p.length,
                "cost": p.cost,
                "cusps": tr.cusps().len(),
                "clearance": { "sampled": p.clearance.sampled, "certified": p.clearance.certified },
                "joint_clearance": p.joint_clearance,
                "seconds": p.seconds,
                "expansions": p.expansions,
                "resolution": p.resolution,
                "pieces": pieces,
            }),
        ))? + "\n"
    } else {
        let mut s = format!(
            "{}: truck (L {:.2} m, R_min {:.2} m, l_r {:.2} m, l_t {:.2} m), length {:.3} m, {} cusps, clearance {:.3} m sampled / ≥ {:.3} m certified, joint ≥ {:.3} rad from the limit, goal error {:.1e}, {:.1} ms\n",
            sc.name,
            v.wheelbase,
            v.min_radius(),
            v.hitch_offset,
            v.trailer_length,
            p.length,
            tr.cusps().len(),
            p.clearance.sampled,
            p.clearance.certified,
            p.joint_clearance,
            p.goal_error,
            p.seconds * 1e3,
        );
        s += "manoeuvres (gear, length, turn) and waypoints at the cusps:\n";
        s += &crate::cli::output::manoeuvres(&tr);
        s += "pieces (gear, length in m, steering angle δ):\n";
        for x in &p.pieces {
            s += &format!(
                "  {:<8} {:>9.3}  δ {}\n",
                if x.gear() > 0 { "forward" } else { "reverse" },
                x.length.abs(),
                crate::cli::output::heading(v.steer_for(x.curvature))
            );
        }
        s += &format!(
            "duration {:.1} s at ≤ {} m/s forward, ≤ {} m/s reverse{}\n",
            tr.duration(),
            limits.v_forward,
            limits.v_reverse,
            if rate.is_finite() {
                format!(", steering ≤ {rate} rad/s (re-steers at rest between pieces)")
            } else {
                String::new()
            }
        );
        s
    };
    write_out(&text)
}
