//! Footprint geometry, the trailer-angle convention, and the SVG drawing.

use hitch_trailer::footprint::Footprint;
use hitch_trailer::svg::{SvgOptions, trajectory_svg};
use hitch_trailer::{ControlFn, TrailerPose, TrailerRobot};

#[test]
fn hitch_and_axle_positions() {
    let r = TrailerRobot::new(1.5, 2.0).unwrap();
    let q = TrailerPose::new(1.0, 2.0, 0.3, -0.8);
    let (h, a) = r.hitch_and_axle(&q);
    let dist = |p: [f64; 2], s: [f64; 2]| ((p[0] - s[0]).powi(2) + (p[1] - s[1]).powi(2)).sqrt();
    assert!((dist(h, [q.x, q.y]) - 1.5).abs() < 1e-14);
    assert!((dist(a, h) - 2.0).abs() < 1e-14);
    // The trailer heading, axle → hitch, is θ + φ.
    assert!(((h[1] - a[1]).atan2(h[0] - a[0]) - (q.theta + q.phi)).abs() < 1e-14);
    let fp = Footprint::for_robot(&r);
    let c = fp.corners(&r, &q);
    // Rectangle sides have the right lengths.
    assert!((dist(c.robot[0], c.robot[1]) - fp.robot.length).abs() < 1e-14);
    assert!((dist(c.robot[1], c.robot[2]) - fp.robot.width).abs() < 1e-14);
    assert!((dist(c.trailer[0], c.trailer[1]) - fp.trailer.length).abs() < 1e-14);
    // Serde round trip validates.
    let back: Footprint = serde_json::from_str(&serde_json::to_string(&fp).unwrap()).unwrap();
    assert_eq!(back, fp);
    let mut bad = fp;
    bad.robot.width = -1.0;
    assert!(serde_json::from_str::<Footprint>(&serde_json::to_string(&bad).unwrap()).is_err());
    assert!(Footprint::new(bad.robot, bad.trailer).is_err());
}

/// The convention `trailer heading = θ + φ` with the hitch `l_r` behind the
/// reference point is the one for which the paper's X₁, X₂ are the rolling
/// constraint of the trailer wheels: the axle moves along the trailer's
/// heading (no side slip).
#[test]
fn trailer_axle_does_not_slip() {
    let r = TrailerRobot::new(1.2, 2.0).unwrap();
    let u = ControlFn::new(0.0, 5.0, |t| (1.0 - 0.4 * t, 0.7 * (1.1 * t).sin())).unwrap();
    let traj = r
        .simulate(TrailerPose::new(0.0, 0.0, 0.0, 0.4), &u)
        .unwrap();
    let h = 1e-5;
    let mut worst: f64 = 0.0;
    for i in 1..50 {
        let t = 0.1 * i as f64;
        let a = r.hitch_and_axle(&traj.pose_at(t + h).unwrap()).1;
        let b = r.hitch_and_axle(&traj.pose_at(t - h).unwrap()).1;
        let v = [(a[0] - b[0]) / (2.0 * h), (a[1] - b[1]) / (2.0 * h)];
        let q = traj.pose_at(t).unwrap();
        let (s, c) = (q.theta + q.phi).sin_cos();
        worst = worst.max((-s * v[0] + c * v[1]).abs());
    }
    assert!(worst < 1e-6, "side slip {worst}");
}

#[test]
fn svg_is_well_formed() {
    let r = TrailerRobot::new(1.0, 4.0).unwrap();
    let u = ControlFn::new(0.0, 6.0, |t| (-1.0, 0.4 * (t - 3.0))).unwrap();
    let traj = r
        .simulate(TrailerPose::new(0.0, 0.0, 0.0, 1.047), &u)
        .unwrap();
    let opts = SvgOptions {
        goal: Some(TrailerPose::new(-1.0, 1.0, 1.571, 0.0)),
        title: Some("test <a&b>".into()),
        poses: 5,
        ..SvgOptions::default()
    };
    let s = trajectory_svg(&traj, &opts);
    assert!(s.starts_with("<svg") && s.trim_end().ends_with("</svg>"));
    // 5 poses + goal, each a robot, a trailer and a heading mark.
    assert_eq!(s.matches("<polygon").count(), 6 * 3);
    assert!(!s.contains("NaN") && !s.contains("inf"));
    assert!(s.contains("test &lt;a&amp;b&gt;"));
    // Start and goal labelled, in different colours, axes in metres.
    let label = |t: &str| {
        s.lines()
            .find(|l| l.starts_with("<text") && l.ends_with(&format!(">{t}</text>")))
            .and_then(|l| l.split("fill=\"").nth(1))
            .and_then(|r| r.split('"').next())
            .map(str::to_string)
    };
    let (start, goal) = (label("start"), label("goal"));
    assert!(start.is_some() && goal.is_some(), "{s}");
    assert_ne!(start, goal, "start and goal in one colour");
    assert!(s.contains(">x (m)<") && s.contains(">y (m)<"));

    // A trajectory that ends on its goal draws the goal, not both bodies.
    let end = traj.sample(2)[1].1;
    let reached = SvgOptions {
        goal: Some(end),
        ..opts
    };
    let s = trajectory_svg(&traj, &reached);
    assert_eq!(s.matches("<polygon").count(), 5 * 3);
}

#[test]
fn jackknife_overlap() {
    use hitch_trailer::footprint::convex_polygons_overlap;
    let sq = |x: f64, y: f64| [[x, y], [x + 1.0, y], [x + 1.0, y + 1.0], [x, y + 1.0]];
    assert!(convex_polygons_overlap(&sq(0.0, 0.0), &sq(0.5, 0.5)));
    assert!(!convex_polygons_overlap(&sq(0.0, 0.0), &sq(1.5, 0.0)));
    // A diamond near a square's corner: separated only along a diagonal axis.
    let diamond = [[2.2, 1.0], [2.7, 1.5], [2.2, 2.0], [1.7, 1.5]];
    assert!(!convex_polygons_overlap(&sq(0.0, 0.0), &diamond));
    let r = TrailerRobot::new(1.0, 2.0).unwrap();
    let fp = Footprint::for_robot(&r);
    // Straight: apart; folded back onto the robot: overlapping.
    assert!(
        !fp.corners(&r, &TrailerPose::new(0.0, 0.0, 0.3, 0.0))
            .bodies_overlap()
    );
    assert!(
        fp.corners(&r, &TrailerPose::new(0.0, 0.0, 0.3, 2.8))
            .bodies_overlap()
    );
    // The first angle of contact lies strictly between.
    let first = (0..=300).map(|i| i as f64 * 0.01).find(|&ph| {
        fp.corners(&r, &TrailerPose::new(0.0, 0.0, 0.0, ph))
            .bodies_overlap()
    });
    let first = first.unwrap();
    assert!(first > 0.5 && first < 2.8, "{first}");
}
