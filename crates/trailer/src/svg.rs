//! SVG drawings of trajectories in the style of the paper's figures: the
//! path of the robot (solid) and of the trailer axle (dashed), the robot
//! and trailer drawn at several poses along it, the goal pose in grey.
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

use std::fmt::Write as _;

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
    /// Caption under the picture.
    pub title: Option<String>,
    /// Draw a unit grid.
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

fn polygon(out: &mut String, pts: &[[f64; 2]], style: &str) {
    let mut p = String::new();
    for q in pts {
        let _ = write!(p, "{:.5},{:.5} ", q[0], q[1]);
    }
    let _ = writeln!(out, r#"<polygon points="{}" {style}/>"#, p.trim_end());
}

fn polyline(out: &mut String, pts: &[[f64; 2]], style: &str) {
    let mut p = String::new();
    for q in pts {
        let _ = write!(p, "{:.5},{:.5} ", q[0], q[1]);
    }
    let _ = writeln!(
        out,
        r#"<polyline points="{}" fill="none" {style}/>"#,
        p.trim_end()
    );
}

/// Draw robot + trailer at one pose.
fn draw_pose(
    out: &mut String,
    c: &FootprintCorners,
    q: &TrailerPose,
    sw: f64,
    colors: (&str, &str, &str),
    opacity: f64,
) {
    let (robot_fill, trailer_fill, stroke) = colors;
    let style_t = format!(
        r#"fill="{trailer_fill}" stroke="{stroke}" stroke-width="{sw:.5}" fill-opacity="{opacity}""#
    );
    let style_r = format!(
        r#"fill="{robot_fill}" stroke="{stroke}" stroke-width="{sw:.5}" fill-opacity="{opacity}""#
    );
    // Drawbar from the trailer axle to the hitch, and from the hitch to the
    // robot's reference point.
    polyline(
        out,
        &[c.axle, c.hitch, [q.x, q.y]],
        &format!(r#"stroke="{stroke}" stroke-width="{sw:.5}""#),
    );
    polygon(out, &c.trailer, &style_t);
    polygon(out, &c.robot, &style_r);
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
    polygon(
        out,
        &[tip, l, r],
        &format!(r#"fill="{stroke}" fill-opacity="{opacity}""#),
    );
    let _ = writeln!(
        out,
        r#"<circle cx="{:.5}" cy="{:.5}" r="{:.5}" fill="{stroke}"/>"#,
        c.hitch[0],
        c.hitch[1],
        1.5 * sw
    );
}

/// Render a trajectory as a standalone SVG document.
pub fn trajectory_svg(traj: &Trajectory, opts: &SvgOptions) -> String {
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

    // Bounding box of everything drawn.
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    let mut grow = |p: &[f64; 2]| {
        for i in 0..2 {
            if p[i].is_finite() {
                lo[i] = lo[i].min(p[i]);
                hi[i] = hi[i].max(p[i]);
            }
        }
    };
    path.iter().chain(&axle).for_each(&mut grow);
    for (_, c) in drawn.iter().chain(goal.iter()) {
        c.robot.iter().chain(&c.trailer).for_each(&mut grow);
    }
    if !(lo[0].is_finite() && lo[1].is_finite()) {
        lo = [-1.0, -1.0];
        hi = [1.0, 1.0];
    }
    let diag = ((hi[0] - lo[0]).powi(2) + (hi[1] - lo[1]).powi(2))
        .sqrt()
        .max(1e-9);
    let margin = 0.06 * diag;
    let (x0, y0) = (lo[0] - margin, lo[1] - margin);
    let (w, h) = (hi[0] - lo[0] + 2.0 * margin, hi[1] - lo[1] + 2.0 * margin);
    let caption_h = if opts.title.is_some() {
        0.06 * diag
    } else {
        0.0
    };
    let sw = 0.0025 * diag;
    let px_h = opts.width_px * (h + caption_h) / w;

    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{:.0}" height="{:.0}" viewBox="{x0:.5} {:.5} {w:.5} {:.5}">"#,
        opts.width_px,
        px_h,
        -(y0 + h),
        h + caption_h
    );
    let _ = writeln!(
        s,
        r#"<rect x="{x0:.5}" y="{:.5}" width="{w:.5}" height="{:.5}" fill="white"/>"#,
        -(y0 + h),
        h + caption_h
    );
    // World coordinates: y up. The group maps (x, y) to (x, −y).
    let _ = writeln!(s, r#"<g transform="scale(1,-1)">"#);
    if opts.grid {
        let step = 10f64.powf((diag / 2.0).log10().floor()).max(1e-9);
        if (w / step) < 80.0 && (h / step) < 80.0 {
            let style = format!(r##"stroke="#e4e4e4" stroke-width="{:.5}""##, 0.5 * sw);
            let mut gx = (x0 / step).ceil() * step;
            while gx < x0 + w {
                let _ = writeln!(
                    s,
                    r#"<line x1="{gx:.5}" y1="{y0:.5}" x2="{gx:.5}" y2="{:.5}" {style}/>"#,
                    y0 + h
                );
                gx += step;
            }
            let mut gy = (y0 / step).ceil() * step;
            while gy < y0 + h {
                let _ = writeln!(
                    s,
                    r#"<line x1="{x0:.5}" y1="{gy:.5}" x2="{:.5}" y2="{gy:.5}" {style}/>"#,
                    x0 + w
                );
                gy += step;
            }
        }
    }
    if let Some((g, c)) = &goal {
        draw_pose(&mut s, c, g, sw, ("#c8c8c8", "#dcdcdc", "#8c8c8c"), 1.0);
    }
    polyline(
        &mut s,
        &axle,
        &format!(
            r##"stroke="#d9822b" stroke-width="{sw:.5}" stroke-dasharray="{:.5},{:.5}""##,
            4.0 * sw,
            2.5 * sw
        ),
    );
    polyline(
        &mut s,
        &path,
        &format!(r##"stroke="#1f5fa8" stroke-width="{:.5}""##, 1.4 * sw),
    );
    let n = drawn.len();
    for (i, (q, c)) in drawn.iter().enumerate() {
        let ends = i == 0 || i + 1 == n;
        let opacity = if ends { 0.9 } else { 0.35 };
        draw_pose(
            &mut s,
            c,
            q,
            if ends { sw } else { 0.7 * sw },
            ("#9cc3ea", "#f3c99a", "#222222"),
            opacity,
        );
    }
    let _ = writeln!(s, "</g>");
    if let Some(t) = &opts.title {
        let esc = t
            .replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;");
        let _ = writeln!(
            s,
            r##"<text x="{:.5}" y="{:.5}" font-family="sans-serif" font-size="{:.5}" fill="#333333">{esc}</text>"##,
            x0 + margin * 0.5,
            -y0 + 0.7 * caption_h,
            (0.45 * caption_h).min(1.8 * w / (t.chars().count() as f64 + 4.0))
        );
    }
    let _ = writeln!(s, "</svg>");
    s
}
