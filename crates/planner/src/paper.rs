//! The eight examples of the seed paper (§5, Figs. reparking1–3 and
//! parking1–5) and hitch's results for them (`hitch paper`).

use hitch_trailer::coords::Coords;
use hitch_trailer::{TrailerPose, TrailerRobot};
use serde::Serialize;
use std::f64::consts::PI;
use std::time::Instant;

use crate::PlannerError;
use crate::plan::{Method, Plan, PlanOptions, plan, repark_plan};
use crate::repark::repark;
use crate::step::nilpotent_step;

/// One example of the paper.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Example {
    /// The figure's label, e.g. `"parking 2"`.
    pub figure: &'static str,
    /// `(l_r, l_t)`.
    pub lengths: (f64, f64),
    /// Start `q₀`.
    pub start: TrailerPose,
    /// Goal `q₁`.
    pub goal: TrailerPose,
    /// Weight `α` of `∫√(u₁² + α²u₂²)` (1 unless stated).
    pub alpha: f64,
    /// Reparking (figure-eight search) or parking.
    pub reparking: bool,
    /// The paper's algorithm for the figure: the single nilpotent step
    /// (`false`) or the improved one with restarts (`true`).
    pub improved: bool,
    /// The paper's reported ε, as printed.
    pub paper_eps: &'static str,
}

const fn pose(x: f64, y: f64, t: f64, p: f64) -> TrailerPose {
    TrailerPose::new(x, y, t, p)
}

/// The eight examples (the table of issue 7).
pub fn examples() -> [Example; 8] {
    let e = |figure, lengths, start, goal, alpha, reparking, improved, paper_eps| Example {
        figure,
        lengths,
        start,
        goal,
        alpha,
        reparking,
        improved,
        paper_eps,
    };
    [
        e(
            "reparking 1",
            (0.0, 2.0),
            pose(0.0, 0.0, 0.0, PI / 4.0),
            pose(0.0, 0.0, 0.0, PI / 2.0),
            1.0,
            true,
            false,
            "< 0.001",
        ),
        e(
            "reparking 2",
            (1.0, 5.0),
            pose(0.0, 0.0, 0.0, PI / 2.0),
            pose(0.0, 0.0, 0.0, -PI / 3.0),
            1.0,
            true,
            false,
            "> 0.7",
        ),
        e(
            "reparking 3",
            (1.0, 5.0),
            pose(0.0, 0.0, 0.0, PI / 2.0),
            pose(0.0, 0.0, 0.0, -PI / 3.0),
            1.76113,
            true,
            false,
            "improved",
        ),
        e(
            "parking 1",
            (1.0, 4.0),
            pose(0.0, 0.0, 0.0, PI / 3.0),
            pose(-1.0, 1.0, PI / 2.0, 0.0),
            1.0,
            false,
            false,
            "> 0.72",
        ),
        e(
            "parking 2",
            (1.0, 4.0),
            pose(0.0, 0.0, 0.0, PI / 3.0),
            pose(-1.0, 1.0, PI / 2.0, 0.0),
            1.0,
            false,
            true,
            "< 0.022",
        ),
        e(
            "parking 3",
            (2.0, 3.0),
            pose(0.0, 0.0, 0.0, 0.0),
            pose(1.0, 0.5, PI, 0.0),
            1.0,
            false,
            true,
            "≈ 0.935 (first step > 4.1)",
        ),
        e(
            "parking 4",
            (3.0, 2.0),
            pose(0.0, 0.0, 0.0, PI / 2.0),
            pose(1.0, 3.0, PI, 0.0),
            1.0,
            false,
            true,
            "≈ 0.53 (first step > 6.11)",
        ),
        e(
            "parking 5",
            (0.0, 4.0),
            pose(0.0, 0.0, 0.0, PI / 2.0),
            pose(-3.0, 0.1, PI / 3.0, PI / 2.0),
            1.0,
            false,
            true,
            "≈ 1 (first step > 3.8)",
        ),
    ]
}

/// hitch's results for one example.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Row {
    /// The example.
    pub example: Example,
    /// ε of the first nilpotent step, paper's chart (for reparking: the
    /// best phase of the figure-eight family).
    pub first_step_paper: f64,
    /// ε of the first step as printed in the paper, i.e. with the frame
    /// `Γ(q₀)` at the **start** (§5.2's formula) and measured in the
    /// Euclidean norm of `(x, y, θ, φ)` with wrapped angles; `None` for
    /// reparking (the same as `first_step_paper` there).
    pub first_step_printed: Option<f64>,
    /// ε of the paper's algorithm for the figure (first step, or improved
    /// with restarts), paper's chart.
    pub eps_paper: f64,
    /// Restarts (via points) used by the improved algorithm, paper's chart.
    pub restarts_paper: usize,
    /// ε of the first nilpotent step, corrected chart.
    pub first_step_privileged: f64,
    /// ε of the same algorithm with the corrected chart.
    pub eps_privileged: f64,
    /// Restarts used, corrected chart.
    pub restarts_privileged: usize,
    /// ε after exact steering.
    pub eps_exact: f64,
    /// Cost `∫√(u₁² + u₂²)` of the exact plan.
    pub cost_exact: f64,
    /// Cost of the paper's algorithm's plan (paper's chart).
    pub cost_paper: f64,
    /// Cost of the normal extremal of the true system ([`Method::Optimal`]:
    /// started from the exact plan(s) and the nilpotent steps), if the
    /// shooting converged.
    pub cost_optimal: Option<f64>,
    /// Its verified end error.
    pub eps_optimal: Option<f64>,
    /// Wall time of the optimal refinement (s).
    pub seconds_optimal: f64,
    /// Pieces of the exact plan.
    pub pieces_exact: usize,
    /// Cusps (sign changes of `u₁`) of the exact plan.
    pub cusps: usize,
    /// `max |φ|` along the exact plan.
    pub max_phi: f64,
    /// Wall time of the exact plan (s).
    pub seconds_exact: f64,
    /// Wall time of the whole row (s).
    pub seconds: f64,
    /// The exact plan.
    pub plan: Plan,
    /// The paper's algorithm's plan (paper's chart), for the figure.
    pub paper_plan: Plan,
}

fn algo(ex: &Example, robot: &TrailerRobot, coords: Coords) -> Result<(f64, Plan), PlannerError> {
    let opts = PlanOptions {
        method: if ex.improved {
            Method::Improved
        } else {
            Method::Nilpotent
        },
        coords,
        alpha: ex.alpha,
        ..PlanOptions::default()
    };
    if ex.reparking {
        let first = repark(robot, ex.start.phi, ex.goal.phi, coords, ex.alpha)?.error;
        let p = repark_plan(robot, ex.start.phi, ex.goal.phi, &opts)?;
        Ok((first, p))
    } else {
        let first = nilpotent_step(robot, &ex.start, &ex.goal, coords, ex.alpha)?.error;
        let p = plan(robot, &ex.start, &ex.goal, &opts)?;
        Ok((first, p))
    }
}

/// The first step with the paper's printed formula: frame at the start,
/// Euclidean norm (see [`Row::first_step_printed`]).
fn printed_first_step(robot: &TrailerRobot, ex: &Example) -> Result<f64, PlannerError> {
    let p = robot.frame_solve(&ex.start, &ex.start.difference(&ex.goal))?;
    let g = hitch_engel::solve([p[0], p[1], p[2], p[3]])?;
    let piece = crate::piece::Piece::from_geodesic(&g, 0.0, 1.0)?;
    let end = crate::piece::chain_end(robot, ex.start, &[piece], crate::prec::SIM_TOL)?;
    Ok(end.difference(&ex.goal).norm())
}

/// Run one example: the paper's algorithm in both charts, then exact
/// steering.
///
/// # Errors
/// As [`plan`] (exact steering that does not reach is an error).
pub fn run(ex: &Example) -> Result<Row, PlannerError> {
    let t0 = Instant::now();
    let robot = TrailerRobot::new(ex.lengths.0, ex.lengths.1)?;
    let (fp, pp) = algo(ex, &robot, Coords::Paper)?;
    let (fq, pq) = algo(ex, &robot, Coords::Privileged)?;
    let opts = PlanOptions {
        alpha: ex.alpha,
        ..PlanOptions::default()
    };
    let ex_plan = if ex.reparking {
        repark_plan(&robot, ex.start.phi, ex.goal.phi, &opts)?
    } else {
        plan(&robot, &ex.start, &ex.goal, &opts)?
    };
    // Optimal refinement ([`Method::Optimal`]: direct method on the exact
    // plan(s), multiple and single shooting, nilpotent covectors).
    let t_opt = Instant::now();
    let o = PlanOptions {
        method: Method::Optimal,
        alpha: ex.alpha,
        ..PlanOptions::default()
    };
    let opt = if ex.reparking {
        repark_plan(&robot, ex.start.phi, ex.goal.phi, &o)
    } else {
        plan(&robot, &ex.start, &ex.goal, &o)
    }
    .ok()
    .and_then(|p| p.extremal)
    .filter(|e| e.error <= crate::prec::TARGET_ERROR);
    let seconds_optimal = t_opt.elapsed().as_secs_f64();
    Ok(Row {
        cost_optimal: opt.as_ref().map(|e| e.cost),
        eps_optimal: opt.as_ref().map(|e| e.error),
        seconds_optimal,
        example: *ex,
        first_step_paper: fp,
        first_step_printed: if ex.reparking {
            None
        } else {
            Some(printed_first_step(&robot, ex)?)
        },
        eps_paper: pp.error,
        restarts_paper: pp.via.len(),
        first_step_privileged: fq,
        eps_privileged: pq.error,
        restarts_privileged: pq.via.len(),
        eps_exact: ex_plan.error,
        cost_exact: ex_plan.cost,
        cost_paper: pp.cost,
        pieces_exact: ex_plan.pieces.len(),
        cusps: ex_plan.cusps()?,
        max_phi: ex_plan.max_abs_phi()?,
        seconds_exact: ex_plan.seconds,
        seconds: t0.elapsed().as_secs_f64(),
        plan: ex_plan,
        paper_plan: pp,
    })
}

/// Run all eight examples (in parallel with rayon; rows in the paper's
/// order).
///
/// # Errors
/// As [`run`].
pub fn run_all() -> Result<Vec<Row>, PlannerError> {
    crate::par::warm_up();
    crate::par::par_map(&examples(), run).into_iter().collect()
}

/// The Markdown table of the rows.
pub fn markdown(rows: &[Row]) -> String {
    let mut s = String::from(
        "| figure | (l_r, l_t) | α | paper's ε | ε paper chart (first step) [printed, Euclid.] | ε corrected chart (first step) | ε exact | cost exact (paper alg.) | optimal cost (extremal, ε) | pieces | cusps | max abs(φ) | time exact / optimal (s) |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let e = &r.example;
        s.push_str(&format!(
            "| {} | ({}, {}) | {} | {} | {:.3e} ({:.3e}){} | {:.3e} ({:.3e}){} | {:.1e} | {:.4} ({:.4}) | {} | {} | {} | {:.4} | {:.3} / {:.2} |\n",
            e.figure,
            e.lengths.0,
            e.lengths.1,
            e.alpha,
            e.paper_eps,
            r.eps_paper,
            r.first_step_paper,
            r.first_step_printed
                .map_or(String::new(), |v| format!(" [{v:.3}]"))
                + &if e.improved {
                    format!(", {} restarts", r.restarts_paper)
                } else {
                    String::new()
                },
            r.eps_privileged,
            r.first_step_privileged,
            if e.improved {
                format!(", {} restarts", r.restarts_privileged)
            } else {
                String::new()
            },
            r.eps_exact,
            r.cost_exact,
            r.cost_paper,
            r.cost_optimal
                .zip(r.eps_optimal)
                .map_or("—".to_string(), |(c, e)| format!("{c:.4} (ε {e:.0e})")),
            r.pieces_exact,
            r.cusps,
            r.max_phi,
            r.seconds_exact,
            r.seconds_optimal
        ));
    }
    s
}
