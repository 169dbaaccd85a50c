//! `hitch park --steer piecewise|sinusoidal`: Laumond's steering methods
//! (`hitch_planner::steer`) with the paper's iteration, printed as text or
//! JSON and drawn as SVG.

use hitch_planner::PlanOptions;
use hitch_planner::Query;
use hitch_planner::steer::{SteerMethod, SteerOptions, law_figures, max_abs_phi, steer};
use hitch_trailer::svg::{SvgOptions, trajectory_svg};
use hitch_trailer::{ControlLaw, TrailerPose, TrailerRobot};
use serde_json::json;

use crate::cli::park::{Common, SteerArg};

fn pose_json(q: &TrailerPose) -> serde_json::Value {
    super::output::trailer_pose(q.x, q.y, q.theta, q.phi)
}

/// Steer with Laumond's method `arg` and print the plan (the same JSON keys
/// as `hitch park` where they apply, plus `iterations`, `stop`, `history`,
/// `box_time`, `max_abs_phi`).
pub(crate) fn run(
    arg: SteerArg,
    robot: &TrailerRobot,
    q0: TrailerPose,
    q1: TrailerPose,
    o: &PlanOptions,
    c: &Common,
) -> anyhow::Result<()> {
    let method = match arg {
        SteerArg::Piecewise => SteerMethod::Piecewise,
        _ => SteerMethod::Sinusoidal,
    };
    let opts = SteerOptions {
        phi_max: o.phi_max,
        deadline: o.deadline,
        ..SteerOptions::default()
    };
    let p = steer(&Query::new(*robot, q0, q1), method, &opts)?;
    let f = law_figures(&p.law);
    let traj = p.trajectory()?;
    let max_phi = traj.as_ref().map(max_abs_phi);
    if let (true, Some(tr)) = (c.svg.is_some() || c.png.is_some(), &traj) {
        let title = format!(
            "l_r = {}, l_t = {}: {} steering, error {:.1e}, cost {:.4}",
            robot.l_r(),
            robot.l_t(),
            method.name(),
            p.error,
            f.cost
        );
        let svg = trajectory_svg(
            tr,
            &SvgOptions {
                goal: Some(q1),
                title: Some(title),
                poses: 7,
                path_samples: 800,
                ..SvgOptions::default()
            },
        );
        crate::cli::figure::write(&svg, c.svg.as_deref(), c.png.as_deref())?;
    }
    if c.json {
        let (mut t, mut u1, mut u2, mut path) = (vec![], vec![], vec![], vec![]);
        if let Some(tr) = &traj {
            for k in 0..p.law.segments() {
                let (a, b) = p.law.segment(k);
                let m = ((b - a) / super::park::dense_step(c)).ceil().max(1.0) as usize;
                for i in 0..=m {
                    let s = a + (b - a) * i as f64 / m as f64;
                    let (v1, v2) = p.law.control(k, s);
                    let q = tr.pose_at(s)?;
                    t.push(s);
                    u1.push(v1);
                    u2.push(v2);
                    path.push([s, q.x, q.y, q.theta, q.phi]);
                }
            }
        }
        let v = super::output::envelope(
            "park",
            json!({
                "robot": {"l_r": robot.l_r(), "l_t": robot.l_t()},
                "start": pose_json(&q0),
                "goal": pose_json(&q1),
                "reached": pose_json(&p.reached),
                "error": p.error,
                "cost": f.cost,
                "box_time": f.box_time,
                "method": method.name(),
                "iterations": p.iterations,
                "stop": p.stop,
                "history": p.history,
                "pieces": p.law.len(),
                "cusps": f.cusps,
                "max_abs_phi": max_phi,
                "controls": {"t": t, "u1": u1, "u2": u2},
                "samples": {"columns": ["t", "x", "y", "theta", "phi"], "rows": path},
            }),
        );
        println!("{}", serde_json::to_string(&v)?);
    } else {
        println!("robot      l_r = {}, l_t = {}", robot.l_r(), robot.l_t());
        println!("start      {q0}");
        println!("goal       {q1}");
        println!("reached    {}", p.reached);
        println!("error      {:.3e} (max-norm, angles mod 2π)", p.error);
        println!(
            "method     {} steering, {} round(s), stop: {:?}",
            method.name(),
            p.iterations,
            p.stop
        );
        println!(
            "cost       {:.6} (∫√(u1²+u2²)); time at |u|∞ ≤ 1: {:.6}",
            f.cost, f.box_time
        );
        println!("segments   {}, {} cusp(s)", p.law.len(), f.cusps);
        if let Some(m) = max_phi {
            println!("max |phi|  {m:.6}");
        }
        if let Some(t) = p.phi_violation {
            println!("joint limit violated first at t = {t:.6}");
        }
    }
    Ok(())
}
