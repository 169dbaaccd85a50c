//! `hitch engel --to x,y,z,v`: the optimal geodesic of the nilpotent
//! sub-Riemannian problem on the Engel group from 0 to a point, printed as
//! text or JSON, and drawn as SVG (the (x, y) projection — an Euler elastica —
//! and the two controls).

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::Context;
use hitch_engel::{Geodesic, Multiplicity, solve_all};

use crate::cli::common::{COORD_MAX, LENGTH_MIN, parse_tuple};

/// Arguments of `hitch engel`.
#[derive(clap::Args, Debug)]
pub(crate) struct Args {
    /// End point `x,y,z,v` (the start is the identity 0); its homogeneous
    /// size max(|x|, |y|, |z|^½, |v|^⅓) is 0 or in [1e-6, 1e6].
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) to: String,
    /// Print JSON instead of text.
    #[arg(long)]
    pub(crate) json: bool,
    /// Also write an SVG drawing (elastica in the plane, controls u1, u2).
    #[arg(long)]
    pub(crate) svg: Option<PathBuf>,
    /// Also write the drawing as a PNG to FILE (the SVG rendered by resvg,
    /// one pixel per SVG unit, on white).
    #[arg(long, value_name = "FILE")]
    pub(crate) png: Option<PathBuf>,
}

/// Run `hitch engel`.
pub(crate) fn run(args: Args) -> anyhow::Result<()> {
    let target = parse_tuple::<4>(&args.to)?;
    // The dilation δ_ε(x, y, z, v) = (εx, εy, ε²z, ε³v) scales lengths by ε:
    // the domain is stated on the homogeneous size.
    let size = target[0]
        .abs()
        .max(target[1].abs())
        .max(target[2].abs().sqrt())
        .max(target[3].abs().cbrt());
    if size != 0.0 && !(LENGTH_MIN..=COORD_MAX).contains(&size) {
        anyhow::bail!(
            "--to {}: its homogeneous size max(|x|, |y|, |z|^1/2, |v|^1/3) = {size:e} is outside the domain [1e-6, 1e6] (or 0)",
            args.to
        );
    }
    let all =
        solve_all(target).with_context(|| format!("solving the Engel problem to {target:?}"))?;
    let g = &all[0];
    // The answer is certified by its residual (the solver's acceptance
    // test); never print an unaccepted one.
    let residual = g.certificate().residual;
    if !(g.length().is_finite() && residual <= hitch_engel::prec::SOLVE_RESIDUAL) {
        anyhow::bail!(
            "the Engel solve to {target:?} was not certified: length {}, residual {residual:e} (accepted at most {:e})",
            g.length(),
            hitch_engel::prec::SOLVE_RESIDUAL
        );
    }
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
        line!(
            "{}",
            serde_json::to_string_pretty(&crate::cli::output::envelope("engel", v))?
        );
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
    if args.svg.is_some() || args.png.is_some() {
        crate::cli::figure::write(&svg(&all), args.svg.as_deref(), args.png.as_deref())?;
    }
    Ok(())
}

/// The SVG, drawn with `hitch_core::draw`: left, the (x, y) projection of
/// every minimizer with its start and end marked; right, u₁(t) and u₂(t)
/// of the first one.
fn svg(all: &[Geodesic]) -> String {
    use hitch_core::draw::{Scene, side_by_side};
    const N: usize = 600;
    const COLORS: [&str; 4] = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd"];
    let g = &all[0];
    let len = g.length();
    let c = g.certificate();
    let t = g.target();
    let mut path = Scene::new();
    path.title(&format!(
        "Engel geodesic to ({:.4}, {:.4}, {:.4}, {:.4}): length {len:.6}, class {}, t/t_cut {:.4}",
        t[0],
        t[1],
        t[2],
        t[3],
        c.class.name(),
        c.t_over_tcut
    ));
    let mut span = 0.0f64;
    for (k, h) in all.iter().enumerate() {
        let pts: Vec<(f64, f64)> = (0..=N)
            .map(|i| {
                let p = h.point_at(len * i as f64 / N as f64);
                (p[0], p[1])
            })
            .collect();
        for &(x, y) in &pts {
            span = span.max(x.abs()).max(y.abs());
        }
        let color = COLORS[k % COLORS.len()];
        path.legend(
            color,
            &format!("minimizer {}: (x, y) projection (an Euler elastica)", k + 1),
        );
        path.polyline(&pts, color, 0.006 * span.max(1e-9));
    }
    let r = 0.02 * span.max(1e-9);
    path.dot(0.0, 0.0, r, "#2ca02c")
        .text(0.0, 0.0, " start 0", "#2ca02c");
    path.circle(t[0], t[1], r, "#d62728", false)
        .text(t[0], t[1], " end", "#d62728");
    let mut controls = Scene::new();
    controls.title(&format!("controls of minimizer 1 on t ∈ [0, {len:.4}]"));
    for (which, color, name) in [(0usize, "#ff7f0e", "u₁(t)"), (1, "#17becf", "u₂(t)")] {
        let pts: Vec<(f64, f64)> = (0..=N)
            .map(|i| {
                let tt = len * i as f64 / N as f64;
                let (u1, u2) = g.controls_at(tt);
                (tt, if which == 0 { u1 } else { u2 })
            })
            .collect();
        controls.legend(color, name);
        controls.polyline(&pts, color, 0.01 * len.max(1e-9));
    }
    controls.include(0.0, -1.0).include(0.0, 1.0);
    side_by_side(&[path.to_svg(520.0), controls.to_svg(520.0)])
}
