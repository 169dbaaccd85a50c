//! SVG drawings of planar paths on [`hitch_core::draw::Scene`]: curves,
//! start and goal poses (as oriented cars), cusps (red dots), a grid and a
//! scale bar.

use crate::Pose;
use hitch_core::draw::Scene;

/// One curve to draw: sampled poses and the cusp points on it.
#[derive(Clone, Debug, Default)]
pub struct Curve {
    /// Sampled poses along the curve (θ is used only for the arrows).
    pub points: Vec<Pose>,
    /// Cusps (drawn as red dots).
    pub cusps: Vec<Pose>,
    /// Legend text.
    pub label: String,
}

const COLORS: [&str; 6] = [
    "#1f77b4", "#ff7f0e", "#9467bd", "#8c564b", "#17becf", "#e377c2",
];

/// The curves with the start and goal poses as an SVG document, 600 px
/// wide: one colour and one legend line per curve.
pub fn render(curves: &[Curve], start: Pose, goal: Pose, title: &str) -> String {
    let mut scene = Scene::new();
    scene.title(title);
    // The size of the drawn robots: a tenth of the drawing's extent.
    let mut lo = [start.x.min(goal.x), start.y.min(goal.y)];
    let mut hi = [start.x.max(goal.x), start.y.max(goal.y)];
    for p in curves.iter().flat_map(|c| &c.points) {
        if p.x.is_finite() && p.y.is_finite() {
            lo = [lo[0].min(p.x), lo[1].min(p.y)];
            hi = [hi[0].max(p.x), hi[1].max(p.y)];
        }
    }
    let span = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(0.5);
    let size = 0.06 * span;
    for (i, c) in curves.iter().enumerate() {
        let col = COLORS[i % COLORS.len()];
        let pts: Vec<(f64, f64)> = c.points.iter().map(|p| (p.x, p.y)).collect();
        scene.polyline(&pts, col, 0.005 * span);
        for q in &c.cusps {
            scene.dot(q.x, q.y, 0.012 * span, "#d62728");
        }
        scene.legend(col, &c.label);
    }
    if curves.iter().any(|c| !c.cusps.is_empty()) {
        scene.legend("#d62728", "dot: cusp (u₁ changes sign)");
    }
    scene.car(start, size, hitch_core::draw::palette::START, "start");
    scene.car(goal, size, hitch_core::draw::palette::GOAL, "goal");
    scene.to_svg(600.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_curves_cusps_and_poses() {
        let c = Curve {
            points: (0..=10)
                .map(|k| Pose::new(0.1 * k as f64, 0.0, 0.0))
                .collect(),
            cusps: vec![Pose::new(0.5, 0.0, 0.0)],
            label: "a <line>".into(),
        };
        let svg = render(&[c], Pose::ORIGIN, Pose::new(1.0, 0.0, 0.0), "t");
        assert!(svg.starts_with("<svg") && svg.ends_with("</svg>\n"));
        assert!(svg.contains("<polyline") && svg.contains("a &lt;line&gt;"));
        assert!(svg.contains("cusp") && svg.contains("goal"));
    }
}
