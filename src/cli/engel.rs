//! `hitch engel --to x,y,z,v`: the optimal geodesic of the nilpotent
//! sub-Riemannian problem on the Engel group from 0 to a point, printed as
//! text or JSON, and drawn as SVG (the (x, y) projection — an Euler elastica —
//! and the two controls).

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::Context;
use hitch_engel::{Geodesic, Multiplicity, solve_all};

use crate::cli::common::parse_tuple;

/// Arguments of `hitch engel`.
#[derive(clap::Args, Debug)]
pub(crate) struct Args {
    /// End point `x,y,z,v` (the start is the identity 0).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) to: String,
    /// Print JSON instead of text.
    #[arg(long)]
    pub(crate) json: bool,
    /// Also write an SVG drawing (elastica in the plane, controls u1, u2).
    #[arg(long)]
    pub(crate) svg: Option<PathBuf>,
}

/// Run `hitch engel`.
pub(crate) fn run(args: Args) -> anyhow::Result<()> {
    let target = parse_tuple::<4>(&args.to)?;
    let all =
        solve_all(target).with_context(|| format!("solving the Engel problem to {target:?}"))?;
    let g = &all[0];
    // Output is collected and written once; a closed pipe (`| head`) ends
    // the command quietly instead of panicking in `println!`.
    let mut out = String::new();
    macro_rules! line {
        ($($t:tt)*) => {{
            // Writing into a String cannot fail.
            let _ = writeln!(out, $($t)*);
        }};
    }
    if args.json {
        // The certificate with every field, the solver stage that
        // answered included.
        let certificate = serde_json::to_value(g.certificate())?;
        let v = serde_json::json!({
            "target": target,
            "length": g.length(),
            "covector": g.covector(),
            "certificate": certificate,
            "minimizers": all.iter().map(|h| serde_json::json!({
                "covector": h.covector(), "length": h.length(),
            })).collect::<Vec<_>>(),
        });
        line!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        let c = g.certificate();
        line!(
            "target     ({}, {}, {}, {})",
            target[0],
            target[1],
            target[2],
            target[3]
        );
        line!("length     {:.15}", g.length());
        line!(
            "class      {}{}",
            c.class.name(),
            c.modulus
                .map(|k| format!("  k = {k:.15}"))
                .unwrap_or_default()
        );
        line!(
            "covector   theta = {:.15}, c = {:.15}, alpha = {:.15}",
            g.covector().theta,
            g.covector().c,
            g.covector().alpha
        );
        line!("t/t_cut    {:.12} (t_cut = {})", c.t_over_tcut, c.cut_time);
        line!("stage      {}", c.stage);
        line!(
            "residual   {:.2e} ({} LM iterations, {} starts)",
            c.residual,
            c.iterations,
            c.starts
        );
        match c.multiplicity {
            Multiplicity::Unique => line!("minimizers 1"),
            Multiplicity::Finite(n) => line!("minimizers {n} (Maxwell point; all listed below)"),
            Multiplicity::Continuum => {
                line!("minimizers a one-parameter family (figure-eights; phase u0 = 0 shown)")
            }
        }
        if all.len() > 1 {
            for h in &all {
                let l = h.covector();
                line!(
                    "  theta = {:.12}, c = {:.12}, alpha = {:.12}, length {:.15}",
                    l.theta,
                    l.c,
                    l.alpha,
                    h.length()
                );
            }
        }
        line!("controls   t, u1, u2:");
        for i in 0..=8 {
            let t = g.length() * i as f64 / 8.0;
            let (u1, u2) = g.controls_at(t);
            line!("  {t:>12.6} {u1:>10.6} {u2:>10.6}");
        }
    }
    if let Err(e) = std::io::Write::write_all(&mut std::io::stdout().lock(), out.as_bytes())
        && e.kind() != std::io::ErrorKind::BrokenPipe
    {
        return Err(e.into());
    }
    if let Some(path) = &args.svg {
        std::fs::write(path, svg(&all)).with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(())
}

/// The SVG: left, the (x, y) projection of every minimizer with the start
/// and end marked; right, u₁(t) and u₂(t) of the first one.
fn svg(all: &[Geodesic]) -> String {
    const N: usize = 600;
    let g = &all[0];
    let len = g.length();
    let curves: Vec<Vec<[f64; 4]>> = all
        .iter()
        .map(|h| {
            (0..=N)
                .map(|i| h.point_at(len * i as f64 / N as f64))
                .collect()
        })
        .collect();
    let (mut x0, mut x1, mut y0, mut y1) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for c in &curves {
        for p in c {
            x0 = x0.min(p[0]);
            x1 = x1.max(p[0]);
            y0 = y0.min(p[1]);
            y1 = y1.max(p[1]);
        }
    }
    let span = (x1 - x0).max(y1 - y0).max(1e-12) * 1.1;
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let map = |p: &[f64; 4]| -> (f64, f64) {
        (
            20.0 + 360.0 * ((p[0] - cx) / span + 0.5),
            40.0 + 360.0 * (0.5 - (p[1] - cy) / span),
        )
    };
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="840" height="440" viewBox="0 0 840 440" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="840" height="440" fill="white"/>"#);
    let c = g.certificate();
    let _ = writeln!(
        s,
        r#"<text x="20" y="22">Engel geodesic to ({:.4}, {:.4}, {:.4}, {:.4}): length {:.6}, class {}, t/t_cut {:.4}</text>"#,
        g.target()[0],
        g.target()[1],
        g.target()[2],
        g.target()[3],
        len,
        c.class.name(),
        c.t_over_tcut
    );
    let _ = writeln!(
        s,
        r##"<rect x="20" y="40" width="360" height="360" fill="none" stroke="#ccc"/>"##
    );
    // Axes through the origin if visible.
    let o = map(&[0.0; 4]);
    let _ = writeln!(
        s,
        r##"<line x1="20" y1="{:.1}" x2="380" y2="{:.1}" stroke="#eee"/><line x1="{:.1}" y1="40" x2="{:.1}" y2="400" stroke="#eee"/>"##,
        o.1, o.1, o.0, o.0
    );
    let colors = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd"];
    for (k, cv) in curves.iter().enumerate() {
        let mut d = String::new();
        for (i, p) in cv.iter().enumerate() {
            let (a, b) = map(p);
            let _ = write!(d, "{}{a:.2},{b:.2} ", if i == 0 { "M" } else { "L" });
        }
        let _ = writeln!(
            s,
            r#"<path d="{d}" fill="none" stroke="{}" stroke-width="2"/>"#,
            colors[k % 4]
        );
    }
    let e = map(&g.target());
    let _ = writeln!(
        s,
        r#"<circle cx="{:.1}" cy="{:.1}" r="4" fill="black"/><circle cx="{:.1}" cy="{:.1}" r="4" fill="none" stroke="black"/>"#,
        o.0, o.1, e.0, e.1
    );
    let _ = writeln!(
        s,
        r#"<text x="24" y="416">(x, y) projection (Euler elastica); filled dot: start 0, ring: end</text>"#
    );
    // Controls.
    let (px, py, pw, ph) = (440.0, 40.0, 380.0, 360.0);
    let _ = writeln!(
        s,
        r##"<rect x="{px}" y="{py}" width="{pw}" height="{ph}" fill="none" stroke="#ccc"/>"##
    );
    let ymap = |u: f64| py + ph * (0.5 - 0.45 * u);
    let _ = writeln!(
        s,
        r##"<line x1="{px}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#eee"/>"##,
        ymap(0.0),
        px + pw,
        ymap(0.0)
    );
    for (which, col, name) in [(0usize, "#ff7f0e", "u1"), (1, "#17becf", "u2")] {
        let mut d = String::new();
        for i in 0..=N {
            let t = len * i as f64 / N as f64;
            let (u1, u2) = g.controls_at(t);
            let u = if which == 0 { u1 } else { u2 };
            let _ = write!(
                d,
                "{}{:.2},{:.2} ",
                if i == 0 { "M" } else { "L" },
                px + pw * i as f64 / N as f64,
                ymap(u)
            );
        }
        let _ = writeln!(
            s,
            r#"<path d="{d}" fill="none" stroke="{col}" stroke-width="2"/>"#
        );
        let _ = writeln!(
            s,
            r#"<text x="{:.0}" y="{:.0}" fill="{col}">{name}</text>"#,
            px + 8.0 + 30.0 * which as f64,
            py + 16.0
        );
    }
    let _ = writeln!(
        s,
        r#"<text x="{px}" y="416">controls on [0, {len:.4}] (range −1 … 1)</text>"#
    );
    s.push_str("</svg>\n");
    s
}
