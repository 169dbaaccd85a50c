//! One drawing module for every figure of hitch: a [`Scene`] in world
//! coordinates, written as one self-contained SVG.
//!
//! A scene collects items in world coordinates (x right, y up, metres or
//! the problem's unit) and writes an SVG with a grid of labelled
//! coordinates, a scale bar, the items, a title and a legend. Arcs are
//! drawn exactly, as SVG elliptic-arc commands (pieces of at most a quarter
//! turn); reverse motion is dashed; vehicles are oriented rectangles with an
//! arrow in the driving direction. The crates above add their own items
//! (car paths in `hitch-car`, trailer robots in `hitch-trailer`) on top of
//! these primitives.
//!
//! ```
//! use hitch_core::{Pose, draw::Scene};
//! let mut scene = Scene::new();
//! scene.title("two cars");
//! scene.line((0.0, 0.0), (2.0, 1.0), "#1f77b4", 0.05, false);
//! scene.car(Pose::new(0.0, 0.0, 0.0), 1.0, hitch_core::draw::palette::START, "start");
//! scene.car(Pose::new(2.0, 1.0, 0.5), 1.0, hitch_core::draw::palette::GOAL, "goal");
//! let svg = scene.to_svg(800.0);
//! assert!(svg.starts_with("<svg") && svg.contains("</svg>"));
//! ```

use crate::Pose;
use std::fmt::Write;

/// The colours every figure of hitch shares: start green, goal red,
/// forward blue, reverse orange.
pub mod palette {
    /// Start pose (outline and label).
    pub const START: &str = "#2a9d3a";
    /// Start body fill.
    pub const START_FILL: &str = "#7fcf8a";
    /// Goal pose (outline).
    pub const GOAL: &str = "#c0392b";
    /// Goal label (a darker red, readable on white).
    pub const GOAL_TEXT: &str = "#a93226";
    /// Goal body fill.
    pub const GOAL_FILL: &str = "#f1b0a8";
    /// A path driven forward.
    pub const FORWARD: &str = "#1f6fd1";
    /// A path driven in reverse.
    pub const REVERSE: &str = "#e07b00";
}

#[derive(Debug, Clone)]
enum Item {
    /// One segment: start point, end point, arc (radius, sweep ccw) or
    /// line, dashed.
    Piece {
        pts: Vec<(f64, f64)>,
        arc: Option<(f64, bool)>,
        dashed: bool,
        color: String,
        width: f64,
    },
    Dot {
        x: f64,
        y: f64,
        r: f64,
        color: String,
    },
    Circle {
        x: f64,
        y: f64,
        r: f64,
        color: String,
        dashed: bool,
    },
    Polygon {
        pts: Vec<(f64, f64)>,
        fill: String,
        stroke: String,
    },
    Polyline {
        pts: Vec<(f64, f64)>,
        color: String,
        width: f64,
    },
    Text {
        x: f64,
        y: f64,
        text: String,
        color: String,
    },
}

/// A drawing in world coordinates; see the module docs.
#[derive(Debug, Clone, Default)]
pub struct Scene {
    items: Vec<Item>,
    legend: Vec<(String, String)>,
    title: Option<String>,
    bbox: Option<[f64; 4]>,
    unit: Option<String>,
}

/// A tick label with `digits` decimals; a value that rounds to zero is
/// written without sign (never "-0").
fn tick(v: f64, digits: usize) -> String {
    let t = format!("{v:.digits$}");
    if t.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        t.trim_start_matches('-').to_string()
    } else {
        t
    }
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

impl Scene {
    /// An empty scene.
    pub fn new() -> Self {
        Scene::default()
    }

    fn grow(&mut self, x: f64, y: f64) {
        if !(x.is_finite() && y.is_finite()) {
            return;
        }
        let b = self.bbox.get_or_insert([x, y, x, y]);
        b[0] = b[0].min(x);
        b[1] = b[1].min(y);
        b[2] = b[2].max(x);
        b[3] = b[3].max(y);
    }

    /// A title line at the top.
    pub fn title(&mut self, text: &str) -> &mut Self {
        self.title = Some(text.to_string());
        self
    }

    /// The unit of the world coordinates (e.g. `"m"`): the axes are titled
    /// `x (m)` and `y (m)` and the scale bar reads `1 m`. Without a unit the
    /// axes are untitled and the scale bar reads `1 (grid step)`.
    pub fn unit(&mut self, unit: &str) -> &mut Self {
        self.unit = Some(unit.to_string());
        self
    }

    /// A line of the legend, drawn with a swatch of `color`.
    pub fn legend(&mut self, color: &str, text: &str) -> &mut Self {
        self.legend.push((color.to_string(), text.to_string()));
        self
    }

    /// A straight piece from `a` to `b`, solid or dashed.
    pub fn line(
        &mut self,
        a: (f64, f64),
        b: (f64, f64),
        color: &str,
        width: f64,
        dashed: bool,
    ) -> &mut Self {
        self.grow(a.0, a.1);
        self.grow(b.0, b.1);
        self.items.push(Item::Piece {
            pts: vec![a, b],
            arc: None,
            dashed,
            color: color.into(),
            width,
        });
        self
    }

    /// An exact circular arc of `radius` through `pts` (its start, the ends
    /// of its pieces of at most a quarter turn each, its end), turning
    /// counter-clockwise if `ccw`.
    pub fn arc(
        &mut self,
        pts: &[(f64, f64)],
        radius: f64,
        ccw: bool,
        color: &str,
        width: f64,
        dashed: bool,
    ) -> &mut Self {
        for &(x, y) in pts {
            self.grow(x, y);
        }
        self.items.push(Item::Piece {
            pts: pts.to_vec(),
            arc: Some((radius, ccw)),
            dashed,
            color: color.into(),
            width,
        });
        self
    }

    /// A filled dot of radius `r` (world units), e.g. a cusp.
    pub fn dot(&mut self, x: f64, y: f64, r: f64, color: &str) -> &mut Self {
        self.grow(x, y);
        self.items.push(Item::Dot {
            x,
            y,
            r,
            color: color.into(),
        });
        self
    }

    /// Grow the drawn area to include `(x, y)` without drawing anything.
    pub fn include(&mut self, x: f64, y: f64) -> &mut Self {
        self.grow(x, y);
        self
    }

    /// A car at `pose`: a rectangle of length `1.6·size` and width
    /// `0.8·size` from `0.3·size` behind the rear axle, with an arrow to the
    /// front, and a label.
    pub fn car(&mut self, pose: Pose, size: f64, color: &str, label: &str) -> &mut Self {
        let (s, c) = pose.theta.sin_cos();
        let at = |a: f64, b: f64| (pose.x + a * c - b * s, pose.y + a * s + b * c);
        let (l, w, back) = (1.6 * size, 0.8 * size, 0.3 * size);
        let rect = vec![
            at(-back, -w / 2.0),
            at(l - back, -w / 2.0),
            at(l - back, w / 2.0),
            at(-back, w / 2.0),
        ];
        for &(x, y) in &rect {
            self.grow(x, y);
        }
        self.items.push(Item::Polygon {
            pts: rect,
            fill: format!("{color}33"),
            stroke: color.into(),
        });
        let arrow = vec![at(0.0, 0.0), at(l - back - 0.15 * size, 0.0)];
        self.items.push(Item::Polyline {
            pts: arrow,
            color: color.into(),
            width: 0.06 * size,
        });
        let head = vec![
            at(l - back, 0.0),
            at(l - back - 0.35 * size, 0.22 * size),
            at(l - back - 0.35 * size, -0.22 * size),
        ];
        self.items.push(Item::Polygon {
            pts: head,
            fill: color.into(),
            stroke: color.into(),
        });
        self.items.push(Item::Dot {
            x: pose.x,
            y: pose.y,
            r: 0.07 * size,
            color: color.into(),
        });
        if !label.is_empty() {
            let (tx, ty) = at(-back, -w / 2.0 - 0.35 * size);
            self.items.push(Item::Text {
                x: tx,
                y: ty,
                text: label.into(),
                color: color.into(),
            });
            self.grow(tx, ty);
        }
        self
    }

    /// A filled polygon (e.g. an obstacle).
    pub fn polygon(&mut self, pts: &[(f64, f64)], fill: &str, stroke: &str) -> &mut Self {
        for &(x, y) in pts {
            self.grow(x, y);
        }
        self.items.push(Item::Polygon {
            pts: pts.to_vec(),
            fill: fill.into(),
            stroke: stroke.into(),
        });
        self
    }

    /// A polyline (e.g. a sampled trajectory of another model).
    pub fn polyline(&mut self, pts: &[(f64, f64)], color: &str, width: f64) -> &mut Self {
        for &(x, y) in pts {
            self.grow(x, y);
        }
        self.items.push(Item::Polyline {
            pts: pts.to_vec(),
            color: color.into(),
            width,
        });
        self
    }

    /// A circle outline.
    pub fn circle(&mut self, x: f64, y: f64, r: f64, color: &str, dashed: bool) -> &mut Self {
        self.grow(x - r, y - r);
        self.grow(x + r, y + r);
        self.items.push(Item::Circle {
            x,
            y,
            r,
            color: color.into(),
            dashed,
        });
        self
    }

    /// A text label at a world point.
    pub fn text(&mut self, x: f64, y: f64, text: &str, color: &str) -> &mut Self {
        self.grow(x, y);
        self.items.push(Item::Text {
            x,
            y,
            text: text.into(),
            color: color.into(),
        });
        self
    }

    /// The SVG document, `width_px` wide (height from the aspect ratio).
    pub fn to_svg(&self, width_px: f64) -> String {
        let [x0, y0, x1, y1] = self.bbox.unwrap_or([-1.0, -1.0, 1.0, 1.0]);
        let span = (x1 - x0).max(y1 - y0).max(1e-9);
        let pad = 0.08 * span;
        let (x0, y0, x1, y1) = (x0 - pad, y0 - pad, x1 + pad, y1 + pad);
        let width_px = if width_px.is_finite() && width_px > 50.0 {
            width_px
        } else {
            800.0
        };
        let k = width_px / (x1 - x0);
        let top = 30.0 + 18.0 * (self.legend.len() as f64 + self.title.is_some() as u8 as f64);
        let bottom = if self.unit.is_some() { 38.0 } else { 30.0 };
        let h = (y1 - y0) * k + top + bottom;
        let sx = |x: f64| (x - x0) * k;
        let sy = |y: f64| top + (y1 - y) * k;
        let mut o = String::new();
        let _ = writeln!(
            o,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.1} {h:.1}" font-family="sans-serif" font-size="13">"#,
            w = width_px,
        );
        let _ = writeln!(o, r#"<rect width="100%" height="100%" fill="white"/>"#);
        // Grid: a 1-2-5 step giving about 10 lines.
        let raw = span / 10.0;
        let mag = 10f64.powf(raw.log10().floor());
        let step = [1.0, 2.0, 5.0, 10.0]
            .iter()
            .map(|m| m * mag)
            .find(|s| *s >= raw)
            .unwrap_or(10.0 * mag);
        let mut gx = (x0 / step).ceil() * step;
        let _ = writeln!(o, r##"<g stroke="#e4e4e4" stroke-width="1">"##);
        let mut labels = String::new();
        let digits = if step >= 1.0 {
            0
        } else {
            (-step.log10().floor()) as usize
        };
        while gx <= x1 {
            let _ = writeln!(
                o,
                r#"<line x1="{a:.2}" y1="{t:.2}" x2="{a:.2}" y2="{b:.2}"/>"#,
                a = sx(gx),
                t = top,
                b = sy(y0)
            );
            let _ = writeln!(
                labels,
                r##"<text x="{:.2}" y="{:.2}" fill="#888" text-anchor="middle">{}</text>"##,
                sx(gx),
                sy(y0) + 15.0,
                tick(gx, digits)
            );
            gx += step;
        }
        let mut gy = (y0 / step).ceil() * step;
        while gy <= y1 {
            let _ = writeln!(
                o,
                r#"<line x1="0" y1="{a:.2}" x2="{w:.2}" y2="{a:.2}"/>"#,
                a = sy(gy),
                w = width_px
            );
            let _ = writeln!(
                labels,
                r##"<text x="3" y="{:.2}" fill="#888">{}</text>"##,
                sy(gy) - 3.0,
                tick(gy, digits)
            );
            gy += step;
        }
        let _ = writeln!(o, "</g>");
        if x0 <= 0.0 && 0.0 <= x1 {
            let _ = writeln!(
                o,
                r##"<line x1="{a:.2}" y1="{t:.2}" x2="{a:.2}" y2="{b:.2}" stroke="#bbb" stroke-width="1.5"/>"##,
                a = sx(0.0),
                t = top,
                b = sy(y0)
            );
        }
        if y0 <= 0.0 && 0.0 <= y1 {
            let _ = writeln!(
                o,
                r##"<line x1="0" y1="{a:.2}" x2="{w:.2}" y2="{a:.2}" stroke="#bbb" stroke-width="1.5"/>"##,
                a = sy(0.0),
                w = width_px
            );
        }
        o.push_str(&labels);
        if let Some(u) = &self.unit {
            let _ = writeln!(
                o,
                r##"<text x="{:.2}" y="{:.2}" fill="#555" text-anchor="end">x ({})</text>"##,
                width_px - 6.0,
                sy(y0) + 31.0,
                esc(u)
            );
            let _ = writeln!(
                o,
                r##"<text x="3" y="{:.2}" fill="#555">y ({})</text>"##,
                top - 6.0,
                esc(u)
            );
        }
        for it in &self.items {
            match it {
                Item::Piece {
                    pts,
                    arc,
                    dashed,
                    color,
                    width,
                } => {
                    let mut d = format!("M {:.3} {:.3}", sx(pts[0].0), sy(pts[0].1));
                    for &(x, y) in &pts[1..] {
                        match arc {
                            // y is flipped on screen, so a counter-clockwise
                            // world arc has SVG sweep-flag 0.
                            Some((r, ccw)) => {
                                let _ = write!(
                                    d,
                                    " A {rr:.3} {rr:.3} 0 0 {sw} {:.3} {:.3}",
                                    sx(x),
                                    sy(y),
                                    rr = r * k,
                                    sw = if *ccw { 0 } else { 1 }
                                );
                            }
                            None => {
                                let _ = write!(d, " L {:.3} {:.3}", sx(x), sy(y));
                            }
                        }
                    }
                    let dash = if *dashed {
                        r#" stroke-dasharray="8 5""#
                    } else {
                        ""
                    };
                    let _ = writeln!(
                        o,
                        r#"<path d="{d}" fill="none" stroke="{}" stroke-width="{:.2}" stroke-linecap="round"{dash}/>"#,
                        esc(color),
                        (width * k).clamp(1.5, 4.0)
                    );
                }
                Item::Dot { x, y, r, color } => {
                    let _ = writeln!(
                        o,
                        r#"<circle cx="{:.3}" cy="{:.3}" r="{:.2}" fill="{}"/>"#,
                        sx(*x),
                        sy(*y),
                        (r * k).clamp(2.0, 6.0),
                        esc(color)
                    );
                }
                Item::Circle {
                    x,
                    y,
                    r,
                    color,
                    dashed,
                } => {
                    let dash = if *dashed {
                        r#" stroke-dasharray="3 4""#
                    } else {
                        ""
                    };
                    let _ = writeln!(
                        o,
                        r#"<circle cx="{:.3}" cy="{:.3}" r="{:.3}" fill="none" stroke="{}" stroke-width="1"{dash}/>"#,
                        sx(*x),
                        sy(*y),
                        r * k,
                        esc(color)
                    );
                }
                Item::Polygon { pts, fill, stroke } => {
                    let p: Vec<String> = pts
                        .iter()
                        .map(|&(x, y)| format!("{:.3},{:.3}", sx(x), sy(y)))
                        .collect();
                    let _ = writeln!(
                        o,
                        r#"<polygon points="{}" fill="{}" stroke="{}" stroke-width="1.5"/>"#,
                        p.join(" "),
                        esc(fill),
                        esc(stroke)
                    );
                }
                Item::Polyline { pts, color, width } => {
                    let p: Vec<String> = pts
                        .iter()
                        .map(|&(x, y)| format!("{:.3},{:.3}", sx(x), sy(y)))
                        .collect();
                    let _ = writeln!(
                        o,
                        r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="{:.2}"/>"#,
                        p.join(" "),
                        esc(color),
                        (width * k).clamp(1.0, 4.0)
                    );
                }
                Item::Text { x, y, text, color } => {
                    let _ = writeln!(
                        o,
                        r#"<text x="{:.2}" y="{:.2}" fill="{}">{}</text>"#,
                        sx(*x),
                        sy(*y),
                        esc(color),
                        esc(text)
                    );
                }
            }
        }
        // Header: title, legend, scale bar.
        let mut ty = 20.0;
        if let Some(t) = &self.title {
            let _ = writeln!(
                o,
                r#"<text x="10" y="{ty:.1}" font-weight="bold">{}</text>"#,
                esc(t)
            );
            ty += 18.0;
        }
        for (c, t) in &self.legend {
            let _ = writeln!(
                o,
                r#"<rect x="10" y="{:.1}" width="14" height="4" fill="{}"/><text x="30" y="{ty:.1}">{}</text>"#,
                ty - 6.0,
                esc(c),
                esc(t)
            );
            ty += 18.0;
        }
        let bar = step * k;
        let (bx, by) = (width_px - bar - 20.0, 20.0);
        let _ = writeln!(
            o,
            r#"<line x1="{bx:.1}" y1="{by:.1}" x2="{:.1}" y2="{by:.1}" stroke="black" stroke-width="3"/>"#,
            bx + bar
        );
        let _ = writeln!(
            o,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
            bx + bar / 2.0,
            by + 16.0,
            match &self.unit {
                Some(u) => format!("{step} {} (grid step)", esc(u)),
                None => format!("{step} (grid step)"),
            }
        );
        o.push_str("</svg>\n");
        o
    }
}

/// Several drawings of [`Scene::to_svg`] side by side in one SVG document
/// (e.g. a path and its controls), top-aligned, in the given order.
pub fn side_by_side(panels: &[String]) -> String {
    let size = |svg: &str, key: &str| -> f64 {
        let head = svg.lines().next().unwrap_or("");
        head.split(&format!(" {key}=\""))
            .nth(1)
            .and_then(|r| r.split('"').next())
            .and_then(|v| v.parse().ok())
            .unwrap_or(0.0)
    };
    let width: f64 = panels.iter().map(|p| size(p, "width")).sum();
    let height = panels.iter().map(|p| size(p, "height")).fold(0.0, f64::max);
    let mut o = String::new();
    let _ = writeln!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.1} {height:.1}">"#
    );
    let _ = writeln!(o, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let mut x = 0.0;
    for p in panels {
        let w = size(p, "width");
        // The panel's own root element becomes a nested, positioned one.
        let nested = p.replacen("<svg ", &format!(r#"<svg x="{x:.1}" y="0" "#), 1);
        o.push_str(&nested);
        x += w;
    }
    o.push_str("</svg>\n");
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn panels_sit_side_by_side() {
        let mut a = Scene::new();
        a.title("left")
            .line((0.0, 0.0), (1.0, 1.0), "#000", 0.01, false);
        let mut b = Scene::new();
        b.title("right")
            .polyline(&[(0.0, 0.0), (2.0, 1.0)], "#f00", 0.01);
        let svg = side_by_side(&[a.to_svg(300.0), b.to_svg(200.0)]);
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        assert!(svg.contains(r#"width="500""#), "{}", &svg[..200]);
        assert!(svg.contains(r#"<svg x="0.0" y="0" "#));
        assert!(svg.contains(r#"<svg x="300.0" y="0" "#));
        assert_eq!(svg.matches("<svg").count(), 3);
        assert_eq!(svg.matches("</svg>").count(), 3);
    }
}

#[cfg(test)]
mod tick_tests {
    use super::*;

    #[test]
    fn a_unit_titles_the_axes_and_the_scale_bar() {
        let mut scene = Scene::new();
        scene.line((0.0, 0.0), (3.0, 2.0), "#000000", 0.05, false);
        let plain = scene.to_svg(600.0);
        assert!(!plain.contains("x (m)") && plain.contains(" (grid step)<"));
        scene.unit("m");
        let svg = scene.to_svg(600.0);
        assert!(svg.contains(">x (m)<") && svg.contains(">y (m)<"), "{svg}");
        // Grid step of a 3 × 2 drawing (padded): 0.5 m.
        assert!(svg.contains(">0.5 m (grid step)<"), "{svg}");
    }

    #[test]
    fn no_negative_zero_tick_labels() {
        assert_eq!(tick(-1e-17, 1), "0.0");
        assert_eq!(tick(-0.0, 0), "0");
        assert_eq!(tick(-0.5, 1), "-0.5");
        let mut scene = Scene::new();
        scene.line((-1.3, -0.7), (2.1, 1.9), "#000000", 0.05, false);
        let svg = scene.to_svg(600.0);
        assert!(
            !svg.contains(">-0<") && !svg.contains(">-0.0<") && !svg.contains(">-0.00<"),
            "{svg}"
        );
    }
}
