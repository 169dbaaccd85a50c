//! `hitch time-optimal`: the numerical time-optimal motion of the robot
//! with a trailer for `l_r = 0`, `l_t = 1`, `(u₁, u₂) ∈ [−1, 1]²`
//! (`hitch_planner::time_optimal`).

use std::path::PathBuf;

use hitch_planner::time_optimal::{TimeOptimalOptions, robot, time_optimal};
use hitch_trailer::TrailerPose;
use hitch_trailer::svg::{SvgOptions, trajectory_svg};
use serde_json::json;

use crate::cli::common::parse_tuple;

/// Arguments of `hitch time-optimal`.
#[derive(clap::Args, Debug)]
pub(crate) struct Args {
    /// Start pose `x,y,θ,φ` (angles in radians; `pi/2` accepted).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) from: String,
    /// Goal pose `x,y,θ,φ`.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) to: String,
    /// Intervals of the direct method.
    #[arg(long, default_value_t = 24)]
    pub(crate) intervals: usize,
    /// Work budget in units of model integration (a count: the same answer
    /// on any machine), at least 1e6; when spent, the best answer so far
    /// (termination `budget-exhausted`).
    #[arg(long, value_name = "UNITS", default_value_t = hitch_planner::time_optimal::DEFAULT_WORK as f64)]
    pub(crate) work: f64,
    /// Wall-clock limit in seconds, in (0, 1e6]: once passed, the best
    /// answer so far (termination `time-limit`), or an error if there is
    /// none yet. The one-off table build of the Engel solver is not counted.
    #[arg(long, value_name = "SECONDS", allow_hyphen_values = true)]
    pub(crate) time_limit: Option<f64>,
    /// Print JSON (start, goal, reached, error, time, direct_time,
    /// lower_bound, sr_time, refined, word, phases, check, extremal,
    /// termination, work, structure, controls, pontryagin).
    #[arg(long)]
    pub(crate) json: bool,
    /// Write an SVG drawing to FILE.
    #[arg(long, value_name = "FILE")]
    pub(crate) svg: Option<PathBuf>,
    /// Also write the drawing as a PNG to FILE (the SVG rendered by resvg,
    /// one pixel per SVG unit, on white).
    #[arg(long, value_name = "FILE")]
    pub(crate) png: Option<PathBuf>,
}

fn pose_json(q: &TrailerPose) -> serde_json::Value {
    super::output::trailer_pose(q.x, q.y, q.theta, q.phi)
}

/// Run `hitch time-optimal`.
pub(crate) fn run(a: Args) -> anyhow::Result<()> {
    let [x0, y0, t0, p0] = parse_tuple::<4>(&a.from)?;
    let [x1, y1, t1, p1] = parse_tuple::<4>(&a.to)?;
    let (q0, q1) = (
        TrailerPose::new(x0, y0, t0, p0),
        TrailerPose::new(x1, y1, t1, p1),
    );
    if let Some(t) = a.time_limit
        && !(t > 0.0 && t <= 1e6)
    {
        anyhow::bail!("--time-limit {t}: outside the domain (0, 1e6] seconds");
    }
    if !(a.work.is_finite() && a.work >= 1.0 && a.work <= u64::MAX as f64) {
        anyhow::bail!("--work {}: not a positive count of work units", a.work);
    }
    hitch_planner::warm_up();
    let r = time_optimal(
        &q0,
        &q1,
        &TimeOptimalOptions {
            intervals: a.intervals,
            work: a.work as u64,
            deadline: hitch_core::Deadline::after_secs(a.time_limit),
            ..TimeOptimalOptions::default()
        },
    )?;
    if a.svg.is_some() || a.png.is_some() {
        let tr = robot()?.simulate(q0, &r.law()?)?;
        let title = format!(
            "time-optimal (l_r = 0, l_t = 1, |u| ≤ 1): T = {:.4}, bound {:.4}, error {:.1e}; {}",
            r.time, r.lower_bound, r.error, r.word
        );
        let svg = trajectory_svg(
            &tr,
            &SvgOptions {
                goal: Some(q1),
                title: Some(title),
                poses: 7,
                path_samples: 800,
                ..SvgOptions::default()
            },
        );
        crate::cli::figure::write(&svg, a.svg.as_deref(), a.png.as_deref())?;
    }
    let p = &r.pontryagin;
    if a.json {
        let v = super::output::envelope(
            "time-optimal",
            json!({
                "robot": {"l_r": 0.0, "l_t": 1.0},
                "start": pose_json(&q0),
                "goal": pose_json(&q1),
                "reached": pose_json(&r.reached),
                "error": r.error,
                "time": r.time,
                "direct_time": r.direct_time,
                "refined": r.refined,
                "word": r.word,
                "phases": r.phases,
                "newton_iterations": r.newton_iterations,
                "check": r.check,
                "extremal": r.extremal,
                "termination": r.termination.name(),
                "work": r.work,
                "lower_bound": r.lower_bound,
                "sr_time": r.sr_time,
                "structure": r.structure_text(),
                "controls": {"dt": r.direct_time / r.controls.len() as f64,
                    "u1": r.controls.iter().map(|u| u.0).collect::<Vec<_>>(),
                    "u2": r.controls.iter().map(|u| u.1).collect::<Vec<_>>()},
                "pontryagin": p,
            }),
        );
        println!("{}", serde_json::to_string(&v)?);
    } else {
        println!("robot      l_r = 0, l_t = 1, (u1, u2) in [-1, 1]^2");
        println!("start      {q0}");
        println!("goal       {q1}");
        println!("reached    {}", r.reached);
        println!("error      {:.3e} (max-norm, angles mod 2π)", r.error);
        println!(
            "time       {:.9} ({}); direct method {:.6} ({} intervals); lower bound {:.6}; SR plan at |u|∞ = 1: {:.6}",
            r.time,
            if r.refined {
                format!(
                    "refined, {} phases, {} Newton iterations",
                    r.phases.len(),
                    r.newton_iterations
                )
            } else {
                "not refined: the direct answer".to_string()
            },
            r.direct_time,
            r.controls.len(),
            r.lower_bound,
            r.sr_time
        );
        println!("structure  {}", r.word);
        println!(
            "ended      {} ({}; {:.2e} work units)",
            r.termination.name(),
            if r.extremal {
                "passed the maximum principle's check"
            } else {
                "not certified an extremal: T is an upper bound"
            },
            r.work as f64
        );
        for (k, ph) in r.phases.iter().enumerate().filter(|_| r.refined) {
            println!(
                "phase {k:2}   duration {:.9}  u1 {:+.6}  u2 {:+.6}{}",
                ph.duration,
                ph.u1,
                ph.u2,
                if ph.singular {
                    " at its start (singular arc: u2' = u1 u2 cos φ)"
                } else {
                    ""
                }
            );
        }
        if let Some(c) = &r.check {
            println!(
                "pontryagin (refined) H in [{:.9}, {:.9}] (spread {:.1e}); minimum-condition gap {:.1e}; switching signs {}/{} agree; max |h| on interior arcs {:.1e}; KKT residual {:.1e}",
                c.hamiltonian.0,
                c.hamiltonian.1,
                c.hamiltonian_spread,
                c.minimum_gap,
                c.sign_agreement.0,
                c.sign_agreement.1,
                c.singular_h,
                c.kkt
            );
        }
        println!("direct     {}", r.structure_text());
        println!(
            "pontryagin (direct) switching signs {}/{} agree; H per interval in [{:.4}, {:.4}] (spread {:.2e}); KKT residual {:.1e}",
            p.sign_agreement.0,
            p.sign_agreement.1,
            p.hamiltonian.iter().copied().fold(f64::INFINITY, f64::min),
            p.hamiltonian
                .iter()
                .copied()
                .fold(f64::NEG_INFINITY, f64::max),
            p.hamiltonian_spread,
            p.stationarity
        );
    }
    Ok(())
}
