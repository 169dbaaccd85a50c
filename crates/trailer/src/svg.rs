//! SVG drawings of trajectories in the style of the paper's figures: the
//! path of the robot (blue) and of the trailer axle (orange), the robot and
//! trailer drawn at several poses along it, start (green) and goal (red) labelled,
//! axes in metres. Drawn
//! with the workspace's one drawing module, `hitch_core::draw::Scene`
//! (grid with labelled coordinates, title and legend come with it);
//! [`trajectory_scene`] returns the scene for further items.
//!
//! ```
//! use hitch_trailer::{ControlFn, TrailerPose, TrailerRobot};
//! use hitch_trailer::svg::{SvgOptions, trajectory_svg};
//! let robot = TrailerRobot::new(1.0, 2.0)?;
//! let u = ControlFn::new(0.0, 4.0, |t| (1.0, 0.3 * t.sin()))?;
//! let traj = robot.simulate(TrailerPose::new(0.0, 0.0, 0.0, 0.2), &u)?;
//! let svg = trajectory_svg(&traj, &SvgOptions::default());
//! assert!(svg.starts_with("<svg"));
//! # Ok::<(), hitch_trailer::TrailerError>(())
//! ```

use hitch_core::draw::Scene;

use crate::footprint::{Footprint, FootprintCorners};
use crate::{TrailerPose, Trajectory};

/// Options of [`trajectory_svg`].
#[derive(Debug, Clone, PartialEq)]
pub struct SvgOptions {
    /// Width of the picture in pixels (the height follows the aspect ratio).
    pub width_px: f64,
    /// Number of poses drawn along the path (including start and end).
    pub poses: usize,
    /// Number of samples of the dense output for the path curves.
    pub path_samples: usize,
    /// Footprint; `None`: [`Footprint::for_robot`].
    pub footprint: Option<Footprint>,
    /// Goal pose, drawn in grey.
    pub goal: Option<TrailerPose>,
    /// Title above the picture.
    pub title: Option<String>,
    /// Kept for existing callers: the scene always draws its grid.
    pub grid: bool,
}

impl Default for SvgOptions {
    fn default() -> Self {
        Self {
            width_px: 800.0,
            poses: 6,
            path_samples: 400,
            footprint: None,
            goal: None,
            title: None,
            grid: true,
        }
    }
}

const ROBOT_PATH: &str = "#1f5fa8";
const AXLE_PATH: &str = "#d9822b";
use hitch_core::draw::palette::{GOAL, GOAL_TEXT, START, START_FILL};

/// Where a pose's label goes: just outside the robot's body, on the side
/// away from the trailer.
fn label_at(c: &FootprintCorners, q: &TrailerPose) -> (f64, f64) {
    let (cx, cy) = c
        .robot
        .iter()
        .fold((0.0, 0.0), |(x, y), p| (x + p[0] / 4.0, y + p[1] / 4.0));
    // Away from the hitch, at one body length.
    let (dx, dy) = (cx - c.hitch[0], cy - c.hitch[1]);
    let d = (dx * dx + dy * dy).sqrt();
    let (ux, uy) = if d > 1e-9 && d.is_finite() {
        (dx / d, dy / d)
    } else {
        (q.theta.cos(), q.theta.sin())
    };
    let len = ((c.robot[1][0] - c.robot[0][0]).powi(2) + (c.robot[1][1] - c.robot[0][1]).powi(2))
        .sqrt()
        .max(1e-9);
    (cx + 0.75 * len * ux, cy + 0.75 * len * uy)
}

fn pts(p: &[[f64; 2]]) -> Vec<(f64, f64)> {
    p.iter().map(|q| (q[0], q[1])).collect()
}

/// Draw robot + trailer at one pose; `alpha` is the two-digit hex opacity
/// of the fills.
fn draw_pose(
    sc: &mut Scene,
    c: &FootprintCorners,
    q: &TrailerPose,
    sw: f64,
    colors: (&str, &str, &str),
    alpha: &str,
) {
    let (robot_fill, trailer_fill, stroke) = colors;
    // Drawbar from the trailer axle to the hitch, and from the hitch to the
    // robot's reference point.
    sc.polyline(&pts(&[c.axle, c.hitch, [q.x, q.y]]), stroke, sw);
    sc.polygon(&pts(&c.trailer), &format!("{trailer_fill}{alpha}"), stroke);
    sc.polygon(&pts(&c.robot), &format!("{robot_fill}{alpha}"), stroke);
    // Heading mark: a small triangle pointing forward, near the front.
    let lerp =
        |a: [f64; 2], b: [f64; 2], t: f64| [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
    let front = lerp(c.robot[1], c.robot[2], 0.5);
    let back = lerp(c.robot[0], c.robot[3], 0.5);
    let tip = lerp(back, front, 0.92);
    let base = lerp(back, front, 0.62);
    let half = [
        0.22 * (c.robot[2][0] - c.robot[1][0]),
        0.22 * (c.robot[2][1] - c.robot[1][1]),
    ];
    let l = [base[0] - half[0], base[1] - half[1]];
    let r = [base[0] + half[0], base[1] + half[1]];
    sc.polygon(&pts(&[tip, l, r]), &format!("{stroke}{alpha}"), stroke);
    sc.dot(c.hitch[0], c.hitch[1], 1.5 * sw, stroke);
}

/// The drawing of a trajectory as a [`Scene`] (see [`trajectory_svg`]), to
/// which a caller may add items before writing it.
pub fn trajectory_scene(traj: &Trajectory, opts: &SvgOptions) -> Scene {
    let robot = traj.robot();
    let fp = opts
        .footprint
        .unwrap_or_else(|| Footprint::for_robot(robot));
    let samples = traj.sample(opts.path_samples.max(2));
    let path: Vec<[f64; 2]> = samples.iter().map(|(_, q)| [q.x, q.y]).collect();
    let axle: Vec<[f64; 2]> = samples
        .iter()
        .map(|(_, q)| robot.hitch_and_axle(q).1)
        .collect();
    let poses = traj.sample(opts.poses.max(2));
    let drawn: Vec<(TrailerPose, FootprintCorners)> = poses
        .iter()
        .map(|(_, q)| (*q, fp.corners(robot, q)))
        .collect();
    let goal = opts.goal.map(|g| (g, fp.corners(robot, &g)));
    // Line widths in world units, from the size of the drawing.
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in path.iter().chain(&axle) {
        for i in 0..2 {
            if p[i].is_finite() {
                lo[i] = lo[i].min(p[i]);
                hi[i] = hi[i].max(p[i]);
            }
        }
    }
    let diag = if lo[0].is_finite() && lo[1].is_finite() {
        ((hi[0] - lo[0]).powi(2) + (hi[1] - lo[1]).powi(2)).sqrt()
    } else {
        1.0
    }
    .max(1e-9);
    let sw = 0.0025 * diag;

    let mut sc = Scene::new();
    sc.unit("m");
    if let Some(t) = &opts.title {
        sc.title(t);
    }
    sc.legend(ROBOT_PATH, "robot (rear-axle midpoint)");
    sc.legend(AXLE_PATH, "trailer axle");
    sc.legend(START, "start");
    if goal.is_some() {
        sc.legend(GOAL, "goal");
    }
    sc.polyline(&pts(&axle), AXLE_PATH, sw);
    sc.polyline(&pts(&path), ROBOT_PATH, 1.4 * sw);
    // A final pose on the goal (to 1 % of the drawing) is drawn as the goal
    // only, so that the two fills do not mix.
    let near = |a: &FootprintCorners, b: &FootprintCorners| {
        a.robot
            .iter()
            .chain(&a.trailer)
            .zip(b.robot.iter().chain(&b.trailer))
            .all(|(p, q)| (p[0] - q[0]).hypot(p[1] - q[1]) <= 0.01 * diag)
    };
    let reached = match (&goal, drawn.last()) {
        (Some((_, g)), Some((_, c))) => near(g, c),
        _ => false,
    };
    let n = drawn.len() - usize::from(reached && drawn.len() > 1);
    for (i, (q, c)) in drawn.iter().take(n).enumerate() {
        let (width, colors, alpha) = if i == 0 {
            (sw, (START_FILL, START_FILL, START), "59")
        } else if i + 1 == drawn.len() {
            (sw, ("#9cc3ea", "#f3c99a", "#222222"), "b3")
        } else {
            (0.7 * sw, ("#9cc3ea", "#f3c99a", "#222222"), "40")
        };
        draw_pose(&mut sc, c, q, width, colors, alpha);
    }
    // The goal on top, outlined, so that a reached goal stays visible.
    if let Some((g, c)) = &goal {
        draw_pose(&mut sc, c, g, 1.2 * sw, (GOAL, GOAL, GOAL), "40");
    }
    // Labels beside the robot's body, in the colour of the pose.
    // Where start and goal share the robot's pose (reparking), the goal's
    // label goes one line lower.
    let at_start = drawn.first().map(|(q, c)| label_at(c, q));
    if let Some((x, y)) = at_start {
        sc.text(x, y, "start", START);
    }
    if let Some((g, c)) = &goal {
        let (x, y) = label_at(c, g);
        let clash = at_start.is_some_and(|(a, b)| (a - x).hypot(b - y) < 0.05 * diag);
        let dy = if clash { 0.035 * diag } else { 0.0 };
        sc.text(x, y - dy, "goal", GOAL_TEXT);
    }
    sc
}

/// Render a trajectory as a standalone SVG document.
pub fn trajectory_svg(traj: &Trajectory, opts: &SvgOptions) -> String {
    trajectory_scene(traj, opts).to_svg(opts.width_px)
}
