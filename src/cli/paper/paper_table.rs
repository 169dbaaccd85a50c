//! hitch's results for the seed paper's eight examples
//! ([`super::paper_examples`]): the paper's algorithm in the paper's and the
//! corrected chart, exact steering and the optimal refinement, and the
//! Markdown table of `hitch paper`.
//!
//! Not part of the hitch-planner library: the runner of the `hitch paper`
//! command, shared with the planner's tests, which include this file as a
//! module beside `paper_examples` (`#[path = …] mod paper_table;`).

#![allow(dead_code)]

use hitch_planner::piece::{Piece, chain_end};
use hitch_planner::prec::{SIM_TOL, TARGET_ERROR};
use hitch_planner::repark::repark;
use hitch_planner::step::nilpotent_step;
use hitch_planner::{Method, Plan, PlanOptions, PlannerError, plan, repark_plan};
use hitch_trailer::TrailerRobot;
use hitch_trailer::coords::Coords;
use serde::Serialize;
use serde::ser::SerializeStruct;
use std::time::Instant;

use super::paper_examples::{Example, examples};

/// The example as it appears in `paper.json` (its fields in order).
struct ExampleJson<'a>(&'a Example);

impl Serialize for ExampleJson<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let e = self.0;
        let mut st = s.serialize_struct("Example", 8)?;
        st.serialize_field("figure", e.figure)?;
        st.serialize_field("lengths", &e.lengths)?;
        st.serialize_field("start", &e.start)?;
        st.serialize_field("goal", &e.goal)?;
        st.serialize_field("alpha", &e.alpha)?;
        st.serialize_field("reparking", &e.reparking)?;
        st.serialize_field("improved", &e.improved)?;
        st.serialize_field("paper_eps", e.paper_eps)?;
        st.end()
    }
}

fn example_json<S: serde::Serializer>(e: &Example, s: S) -> Result<S::Ok, S::Error> {
    ExampleJson(e).serialize(s)
}

/// hitch's results for one example.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub(crate) struct Row {
    /// The example.
    #[serde(serialize_with = "example_json")]
    pub(crate) example: Example,
    /// ε of the first nilpotent step, paper's chart (for reparking: the
    /// best phase of the figure-eight family).
    pub(crate) first_step_paper: f64,
    /// ε of the first step as printed in the paper, i.e. with the frame
    /// `Γ(q₀)` at the **start** (§5.2's formula) and measured in the
    /// Euclidean norm of `(x, y, θ, φ)` with wrapped angles; `None` for
    /// reparking (the same as `first_step_paper` there).
    pub(crate) first_step_printed: Option<f64>,
    /// ε of the paper's algorithm for the figure (first step, or improved
    /// with restarts), paper's chart.
    pub(crate) eps_paper: f64,
    /// Restarts (via points) used by the improved algorithm, paper's chart.
    pub(crate) restarts_paper: usize,
    /// ε of the first nilpotent step, corrected chart.
    pub(crate) first_step_privileged: f64,
    /// ε of the same algorithm with the corrected chart.
    pub(crate) eps_privileged: f64,
    /// Restarts used, corrected chart.
    pub(crate) restarts_privileged: usize,
    /// ε after exact steering.
    pub(crate) eps_exact: f64,
    /// Cost `∫√(u₁² + u₂²)` of the exact plan.
    pub(crate) cost_exact: f64,
    /// Cost of the paper's algorithm's plan (paper's chart).
    pub(crate) cost_paper: f64,
    /// Cost of the normal extremal of the true system ([`Method::Optimal`]:
    /// started from the exact plan(s) and the nilpotent steps), if the
    /// shooting converged.
    pub(crate) cost_optimal: Option<f64>,
    /// Its verified end error.
    pub(crate) eps_optimal: Option<f64>,
    /// Wall time of the optimal refinement (s).
    pub(crate) seconds_optimal: f64,
    /// Pieces of the exact plan.
    pub(crate) pieces_exact: usize,
    /// Cusps (sign changes of `u₁`) of the exact plan.
    pub(crate) cusps: usize,
    /// `max |φ|` along the exact plan.
    pub(crate) max_phi: f64,
    /// Wall time of the exact plan (s).
    pub(crate) seconds_exact: f64,
    /// Wall time of the whole row (s).
    pub(crate) seconds: f64,
    /// The exact plan.
    pub(crate) plan: Plan,
    /// The paper's algorithm's plan (paper's chart), for the figure.
    pub(crate) paper_plan: Plan,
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
    let piece = Piece::from_geodesic(&g, 0.0, 1.0)?;
    let end = chain_end(robot, ex.start, &[piece], SIM_TOL)?;
    Ok(end.difference(&ex.goal).norm())
}

/// Run one example: the paper's algorithm in both charts, then exact
/// steering.
///
/// # Errors
/// As [`plan`] (exact steering that does not reach is an error).
pub(crate) fn run(ex: &Example) -> Result<Row, PlannerError> {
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
    .filter(|e| e.error <= TARGET_ERROR);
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

/// Run all eight examples (in parallel; rows in the paper's order).
///
/// # Errors
/// As [`run`].
pub(crate) fn run_all() -> Result<Vec<Row>, PlannerError> {
    hitch_planner::warm_up();
    let exs = examples();
    // As many rows at a time as there are cores, each row's own work on
    // rayon's pool; rows in the paper's order.
    let workers = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .clamp(1, exs.len());
    let next = std::sync::atomic::AtomicUsize::new(0);
    let mut rows: Vec<Option<Result<Row, PlannerError>>> = (0..exs.len()).map(|_| None).collect();
    std::thread::scope(|sc| {
        let handles: Vec<_> = (0..workers)
            .map(|_| {
                sc.spawn(|| {
                    let mut done = vec![];
                    loop {
                        let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        let Some(ex) = exs.get(i) else { break done };
                        done.push((i, run(ex)));
                    }
                })
            })
            .collect();
        for h in handles {
            let done = h.join().unwrap_or_else(|e| std::panic::resume_unwind(e));
            for (i, r) in done {
                rows[i] = Some(r);
            }
        }
    });
    rows.into_iter().flatten().collect()
}

/// The Markdown table of the rows.
pub(crate) fn markdown(rows: &[Row]) -> String {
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
