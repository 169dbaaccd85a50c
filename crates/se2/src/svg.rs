//! A minimal SVG drawing of planar paths: curves, start and goal poses
//! (arrows), cusps (red dots), a grid and a scale bar.

use crate::Pose;
use std::fmt::Write;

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
    "#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#17becf",
];

/// Render the curves with the start and goal poses as an SVG document
/// (600 × 600 px plus a title line).
pub fn render(curves: &[Curve], start: Pose, goal: Pose, title: &str) -> String {
    let mut xs: Vec<f64> = vec![start.x, goal.x];
    let mut ys: Vec<f64> = vec![start.y, goal.y];
    for c in curves {
        xs.extend(c.points.iter().map(|p| p.x));
        ys.extend(c.points.iter().map(|p| p.y));
    }
    let fin = |v: &Vec<f64>, f: fn(f64, f64) -> f64, init: f64| {
        v.iter().copied().filter(|x| x.is_finite()).fold(init, f)
    };
    let (x0, x1) = (
        fin(&xs, f64::min, f64::INFINITY),
        fin(&xs, f64::max, f64::NEG_INFINITY),
    );
    let (y0, y1) = (
        fin(&ys, f64::min, f64::INFINITY),
        fin(&ys, f64::max, f64::NEG_INFINITY),
    );
    let span = (x1 - x0).max(y1 - y0).max(0.5);
    let pad = 0.12 * span;
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let half = 0.5 * span + pad;
    let size = 600.0;
    let s = size / (2.0 * half);
    let top = 30.0;
    let px = |x: f64| (x - (cx - half)) * s;
    let py = |y: f64| top + ((cy + half) - y) * s;
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif">"#,
        w = size,
        h = size + top + 40.0
    );
    let _ = writeln!(out, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        out,
        r#"<text x="10" y="20" font-size="14">{}</text>"#,
        escape(title)
    );
    // Grid with a "nice" step.
    let raw = span / 6.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|v| *v >= raw)
        .unwrap_or(mag);
    let mut g = ((cx - half) / step).ceil() * step;
    while g <= cx + half {
        let _ = writeln!(
            out,
            r##"<line x1="{0:.2}" y1="{1:.2}" x2="{0:.2}" y2="{2:.2}" stroke="#ddd" stroke-width="1"/>"##,
            px(g),
            top,
            top + size
        );
        g += step;
    }
    let mut g = ((cy - half) / step).ceil() * step;
    while g <= cy + half {
        let _ = writeln!(
            out,
            r##"<line x1="0" y1="{0:.2}" x2="{1:.2}" y2="{0:.2}" stroke="#ddd" stroke-width="1"/>"##,
            py(g),
            size
        );
        g += step;
    }
    // Scale bar.
    let _ = writeln!(
        out,
        r##"<line x1="20" y1="{y:.2}" x2="{x2:.2}" y2="{y:.2}" stroke="black" stroke-width="3"/><text x="20" y="{ty:.2}" font-size="13">{step} (grid step)</text>"##,
        y = top + size + 15.0,
        x2 = 20.0 + step * s,
        ty = top + size + 33.0
    );
    for (i, c) in curves.iter().enumerate() {
        let col = COLORS[i % COLORS.len()];
        let mut d = String::new();
        for (j, p) in c.points.iter().enumerate() {
            let _ = write!(
                d,
                "{}{:.2},{:.2} ",
                if j == 0 { "M" } else { "L" },
                px(p.x),
                py(p.y)
            );
        }
        let _ = writeln!(
            out,
            r#"<path d="{d}" fill="none" stroke="{col}" stroke-width="2.5"/>"#
        );
        for q in &c.cusps {
            let _ = writeln!(
                out,
                r##"<circle cx="{:.2}" cy="{:.2}" r="5" fill="#d62728"/>"##,
                px(q.x),
                py(q.y)
            );
        }
        let _ = writeln!(
            out,
            r#"<text x="{:.0}" y="{:.0}" font-size="13" fill="{col}">{}</text>"#,
            10.0,
            top + 18.0 + 16.0 * i as f64,
            escape(&c.label)
        );
    }
    for (p, col, name) in [(start, "#000", "start"), (goal, "#2ca02c", "goal")] {
        let l = 0.09 * span;
        let (sn, cs) = p.theta.sin_cos();
        let tip = (px(p.x + l * cs), py(p.y + l * sn));
        let b1 = (px(p.x - 0.35 * l * sn), py(p.y + 0.35 * l * cs));
        let b2 = (px(p.x + 0.35 * l * sn), py(p.y - 0.35 * l * cs));
        let _ = writeln!(
            out,
            r#"<polygon points="{:.2},{:.2} {:.2},{:.2} {:.2},{:.2}" fill="{col}" fill-opacity="0.6" stroke="{col}"/><text x="{:.2}" y="{:.2}" font-size="12">{name}</text>"#,
            tip.0,
            tip.1,
            b1.0,
            b1.1,
            b2.0,
            b2.1,
            px(p.x) + 6.0,
            py(p.y) + 16.0
        );
    }
    let any_cusp = curves.iter().any(|c| !c.cusps.is_empty());
    let _ = any_cusp
        && writeln!(
        out,
        r##"<text x="{:.0}" y="{:.0}" font-size="12" fill="#d62728">● cusp (u₁ changes sign)</text>"##,
        size - 200.0,
        top + size + 33.0
    )
        .is_ok();
    out.push_str("</svg>\n");
    out
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
