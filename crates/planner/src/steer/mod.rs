//! Laumond's steering methods for nilpotent systems (the seed paper's
//! survey, §1 and §3): **piecewise-constant controls** (Lafferriere–Sussmann)
//! and **sinusoidal controls** (Murray–Sastry), with the paper's iteration
//! (apply, simulate the true system, measure `ε`, restart from the reached
//! pose).
//!
//! Both answer a [`Query`] with a [`SteerPlan`]: a control law
//! ([`SteerLaw`]) applied to the true system from the start and the end
//! error of its re-simulation at `rtol = atol = 1e-12`. They are
//! alternatives to hitch's exact sub-Riemannian steering
//! ([`Query::plan`]) in step "(b) replace each piece" of a planner.
//!
//! * [`SteerMethod::Piecewise`]: the start in the corrected privileged chart
//!   at the goal ([`hitch_trailer::coords::PrivilegedFrame`]) is steered to
//!   the origin of the Engel group exactly by flows of the P. Hall basis
//!   `X₁, X₂, [X₁,X₂], [X₁,[X₁,X₂]]` (bracket flows by commutators of
//!   piecewise-constant controls); the Engel controls drive the trailer
//!   through the chart's rotation `u = R(β)û`.
//! * [`SteerMethod::Sinusoidal`]: for `l_r = 0` through the **chained
//!   form** ([`ChainedChart`]; exact for the true system, the iteration only
//!   removes integration error); for `l_r > 0`, where the system has no
//!   chained form, the same sinusoids on the Engel system of the privileged
//!   chart (not exact: the chart is an approximation, so the iteration must
//!   contract the error, and far from the goal it need not).
//!
//! `docs/math/steering.md` in the repository derives the controls and the
//! chained form.
//!
//! ## Example
//!
//! ```
//! use hitch_planner::Query;
//! use hitch_planner::steer::{SteerMethod, SteerOptions, SteerStop, steer};
//! use hitch_trailer::{TrailerPose, TrailerRobot};
//!
//! let q = Query::new(
//!     TrailerRobot::new(0.0, 2.0)?,
//!     TrailerPose::new(0.0, 0.0, 0.0, 0.0),
//!     TrailerPose::new(-0.3, 0.2, 0.1, 0.2),
//! );
//! for m in [SteerMethod::Piecewise, SteerMethod::Sinusoidal] {
//!     let p = steer(&q, m, &SteerOptions::default())?;
//!     assert_eq!(p.stop, SteerStop::Converged);
//!     assert!(p.error <= 1e-9);
//! }
//! # Ok::<(), hitch_planner::PlannerError>(())
//! ```

mod chained;
mod engel;
mod law;

pub use chained::ChainedChart;
pub use law::{SteerLaw, Wave};

use hitch_core::Deadline;
use hitch_trailer::coords::PrivilegedFrame;
use hitch_trailer::{ControlLaw, SimOptions, TrailerPose, TrailerRobot, Trajectory};
use serde::{Deserialize, Serialize};

use crate::prec::{SIM_TOL, TARGET_ERROR};
use crate::{PlannerError, Query};
use law::{Map, Segment};

/// Which of Laumond's steering methods.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SteerMethod {
    /// Piecewise-constant controls (Lafferriere–Sussmann) on the nilpotent
    /// approximation in the corrected privileged chart.
    Piecewise,
    /// Sinusoidal controls (Murray–Sastry): the chained form for `l_r = 0`,
    /// the privileged chart's Engel system for `l_r > 0`.
    Sinusoidal,
}

impl SteerMethod {
    /// "piecewise", "sinusoidal".
    pub fn name(self) -> &'static str {
        match self {
            SteerMethod::Piecewise => "piecewise",
            SteerMethod::Sinusoidal => "sinusoidal",
        }
    }
}

/// Options of [`steer`]. `Default`: `ε ≤ 1e-9`, at most 12 rounds, no
/// joint limit, no deadline.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SteerOptions {
    /// Stop when the end error is at most this.
    pub tolerance: f64,
    /// Cap on the rounds (apply, simulate, measure, restart).
    pub max_iterations: usize,
    /// Joint limit `|φ| ≤ φ_max`, checked on the final re-simulation
    /// (reported in [`SteerPlan::phi_violation`]; it does not change the
    /// controls).
    pub phi_max: Option<f64>,
    /// The caller's time limit (the one the exact steering takes,
    /// [`crate::exact::RefineOptions::deadline`]): checked before every
    /// round, between a round's controls and its simulation, and before the
    /// final re-simulation; once passed, [`steer`] returns
    /// [`PlannerError::TimeLimit`] with the smallest error so far. It
    /// never changes the controls of a call that finishes in time. Not
    /// serialized (an instant of this process).
    #[serde(skip)]
    pub deadline: Deadline,
}

impl Default for SteerOptions {
    fn default() -> Self {
        Self {
            tolerance: TARGET_ERROR,
            max_iterations: 12,
            phi_max: None,
            deadline: Deadline::none(),
        }
    }
}

impl SteerOptions {
    /// These options with the given deadline.
    pub fn with_deadline(mut self, deadline: Deadline) -> Self {
        self.deadline = deadline;
        self
    }
}

/// Why the iteration stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SteerStop {
    /// The end error is within the tolerance.
    Converged,
    /// The cap on rounds was reached first.
    MaxIterations,
    /// A round did not decrease the error (the plan keeps the rounds before
    /// it).
    Diverged,
    /// The chained form is not defined at the reached pose
    /// (`|ψ − ψ_goal| ≥ π/2` or `|φ| ≥ π/2`).
    OutOfDomain,
    /// The frame is singular (`l_t + l_r cos φ = 0` at the goal) or a
    /// round's controls or simulation were not finite.
    Failed,
}

/// The answer of [`steer`].
#[derive(Debug, Clone)]
pub struct SteerPlan {
    /// The robot.
    pub robot: TrailerRobot,
    /// The start pose.
    pub start: TrailerPose,
    /// The goal pose.
    pub goal: TrailerPose,
    /// The method.
    pub method: SteerMethod,
    /// The controls of all kept rounds, one after the other.
    pub law: SteerLaw,
    /// The pose reached by a re-simulation of [`SteerPlan::law`] from the
    /// start (`rtol = atol = 1e-12`).
    pub reached: TrailerPose,
    /// `ε = reached.error_to(goal)`.
    pub error: f64,
    /// The end error after each kept round.
    pub history: Vec<f64>,
    /// Rounds kept.
    pub iterations: usize,
    /// Why the iteration stopped.
    pub stop: SteerStop,
    /// First time the joint limit is violated, if one was given.
    pub phi_violation: Option<f64>,
}

impl SteerPlan {
    /// `ε ≤ tolerance`.
    pub fn reached_goal(&self, tolerance: f64) -> bool {
        self.error <= tolerance
    }

    /// The re-simulated trajectory (`None` for an empty law: start = goal).
    ///
    /// # Errors
    /// Simulation failure.
    pub fn trajectory(&self) -> Result<Option<Trajectory>, PlannerError> {
        if self.law.is_empty() {
            return Ok(None);
        }
        let o = SimOptions::default().with_tolerance(SIM_TOL);
        Ok(Some(self.robot.simulate_with(self.start, &self.law, &o)?))
    }
}

/// Figures of a control law that the comparison tables report.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LawFigures {
    /// `∫√(u₁² + u₂²) dt`.
    pub cost: f64,
    /// `∫ max(|u₁|, |u₂|) dt`: the time of the same path reparametrized to
    /// `|u|∞ = 1` (the fastest under `|u₁|, |u₂| ≤ 1`).
    pub box_time: f64,
    /// Sign changes of `u₁` (zeros skipped).
    pub cusps: usize,
}

/// Cost, box time and cusps of a law (composite Gauss–Legendre, 5 points
/// on 32 pieces of every segment; the cusps from the same nodes and the
/// segment ends).
pub fn law_figures<C: ControlLaw + ?Sized>(law: &C) -> LawFigures {
    const X: [f64; 5] = [
        -0.906_179_845_938_664,
        -0.538_469_310_105_683,
        0.0,
        0.538_469_310_105_683,
        0.906_179_845_938_664,
    ];
    const W: [f64; 5] = [
        0.236_926_885_056_189,
        0.478_628_670_499_366,
        0.568_888_888_888_889,
        0.478_628_670_499_366,
        0.236_926_885_056_189,
    ];
    let (mut cost, mut box_time, mut cusps, mut last) = (0.0, 0.0, 0, 0.0f64);
    let see = |u1: f64, last: &mut f64, cusps: &mut usize| {
        if u1.abs() > 1e-12 {
            if *last != 0.0 && u1.signum() != last.signum() {
                *cusps += 1;
            }
            *last = u1;
        }
    };
    for k in 0..law.segments() {
        let (a, b) = law.segment(k);
        let h = (b - a) / 32.0;
        see(law.control(k, a).0, &mut last, &mut cusps);
        for j in 0..32 {
            let m = a + (j as f64 + 0.5) * h;
            for (x, w) in X.iter().zip(W) {
                let (u1, u2) = law.control(k, m + 0.5 * h * x);
                cost += 0.5 * h * w * u1.hypot(u2);
                box_time += 0.5 * h * w * u1.abs().max(u2.abs());
                see(u1, &mut last, &mut cusps);
            }
        }
        see(law.control(k, b).0, &mut last, &mut cusps);
    }
    LawFigures {
        cost,
        box_time,
        cusps,
    }
}

/// The largest `|φ|` (wrapped) of a trajectory at 64 samples per step
/// interval of its dense output (at least 2 000 samples).
pub fn max_abs_phi(traj: &Trajectory) -> f64 {
    let n = (traj.step_times().len() * 64).max(2000);
    traj.sample(n).iter().fold(0.0f64, |m, (_, q)| {
        m.max(hitch_trailer::wrap_angle(q.phi).abs())
    })
}

/// One round's controls from `q` towards the goal, or a stop reason.
fn round(
    query: &Query,
    method: SteerMethod,
    q: &TrailerPose,
) -> Result<Result<SteerLaw, SteerStop>, PlannerError> {
    let mut law = SteerLaw::default();
    if method == SteerMethod::Sinusoidal
        && let Some(chart) = ChainedChart::new(&query.robot, &query.goal)
    {
        let (Some(z0), Some(zg)) = (chart.to_chained(q), chart.to_chained(&query.goal)) else {
            return Ok(Err(SteerStop::OutOfDomain));
        };
        let Some((segments, _)) = chained::steer(&chart, &z0, &zg) else {
            return Ok(Err(SteerStop::OutOfDomain));
        };
        for s in segments {
            law.push(s);
        }
        return Ok(Ok(law));
    }
    let frame = match PrivilegedFrame::new(&query.robot, &query.goal) {
        Ok(f) => f,
        Err(hitch_trailer::TrailerError::SingularFrame { .. }) => {
            return Ok(Err(SteerStop::Failed));
        }
        Err(e) => return Err(e.into()),
    };
    let p = frame.to_engel(q);
    if !p.iter().all(|v| v.is_finite()) {
        return Ok(Err(SteerStop::Failed));
    }
    let waves = match method {
        SteerMethod::Piecewise => engel::piecewise(&p),
        SteerMethod::Sinusoidal => engel::sinusoidal(&p),
    };
    for w in waves {
        law.push(Segment {
            wave: w,
            map: Map::Rotation(frame.beta()),
        });
    }
    Ok(Ok(law))
}

/// `max(|p₁|, |p₂|, |p₃|^½, |p₄|^⅓)` of Engel coordinates (weights 1, 1,
/// 2, 3).
pub fn homogeneous_norm(p: &nalgebra::Vector4<f64>) -> f64 {
    p[0].abs()
        .max(p[1].abs())
        .max(p[2].abs().sqrt())
        .max(p[3].abs().cbrt())
}

/// [`PlannerError::TimeLimit`] (with the smallest error so far) once the
/// caller's deadline has passed.
fn time_left(opts: &SteerOptions, best_error: f64) -> Result<(), PlannerError> {
    if opts.deadline.expired() {
        return Err(PlannerError::TimeLimit { best_error });
    }
    Ok(())
}

fn finite_law(law: &SteerLaw) -> bool {
    law.waves().iter().all(|w| {
        [w.c1, w.c2, w.a, w.b, w.duration]
            .iter()
            .all(|v| v.is_finite())
    })
}

/// Steer `query` with `method`, iterating as the paper does: apply the
/// round's controls to the true system, measure `ε`, restart from the
/// reached pose, until `ε ≤ tolerance`, a round fails to decrease `ε`, or
/// the cap on rounds. The returned law is re-simulated from the start.
///
/// # Errors
/// [`PlannerError::InvalidInput`] for non-finite poses, a tolerance that is
/// not finite and `> 0`, or `max_iterations = 0`;
/// [`PlannerError::TimeLimit`] once [`SteerOptions::deadline`] has passed
/// before the goal is reached; a simulation failure of the final
/// re-simulation.
pub fn steer(
    query: &Query,
    method: SteerMethod,
    opts: &SteerOptions,
) -> Result<SteerPlan, PlannerError> {
    query.start.validate()?;
    query.goal.validate()?;
    if !(opts.tolerance.is_finite() && opts.tolerance > 0.0) {
        return Err(PlannerError::InvalidInput {
            name: "tolerance",
            value: opts.tolerance,
            reason: "must be finite and > 0",
        });
    }
    if opts.max_iterations == 0 {
        return Err(PlannerError::InvalidInput {
            name: "max_iterations",
            value: 0.0,
            reason: "must be at least 1",
        });
    }
    let sim = SimOptions::default().with_tolerance(SIM_TOL);
    let mut law = SteerLaw::default();
    let mut q = query.start;
    let mut err = query.error_of(&q);
    // The chart methods contract the homogeneous norm of the privileged
    // chart at the goal, not the max-norm error (docs/math/steering.md,
    // "l_r > 0 with φ_goal ≠ 0"): a round is kept when either decreases.
    let frame = PrivilegedFrame::new(&query.robot, &query.goal).ok();
    let hom = |q: &TrailerPose| {
        frame
            .as_ref()
            .map_or(f64::NAN, |f| homogeneous_norm(&f.to_engel(q)))
    };
    let mut h = hom(&q);
    let mut history = vec![];
    let stop = loop {
        if err <= opts.tolerance {
            break SteerStop::Converged;
        }
        if history.len() >= opts.max_iterations {
            break SteerStop::MaxIterations;
        }
        time_left(opts, err)?;
        let step = match round(query, method, &q)? {
            Ok(l) => l,
            Err(s) => break s,
        };
        if step.is_empty() || !finite_law(&step) {
            break SteerStop::Failed;
        }
        time_left(opts, err)?;
        let reached = match query.robot.simulate_with(q, &step, &sim) {
            Ok(t) => t.end(),
            Err(_) => break SteerStop::Failed,
        };
        let e = query.error_of(&reached);
        let hr = hom(&reached);
        if !(e.is_finite() && (e < err || hr < h)) {
            break SteerStop::Diverged;
        }
        law.extend(&step);
        q = reached;
        err = e;
        h = hr;
        history.push(e);
    };
    let (reached, phi_violation) = if law.is_empty() {
        (query.start, None)
    } else {
        time_left(opts, err)?;
        let o = match opts.phi_max {
            Some(p) => sim.with_phi_max(p),
            None => sim,
        };
        let t = query.robot.simulate_with(query.start, &law, &o)?;
        (t.end(), t.phi_violation())
    };
    let error = query.error_of(&reached);
    let stop = match stop {
        SteerStop::Converged if error > opts.tolerance => SteerStop::Failed,
        s => s,
    };
    Ok(SteerPlan {
        robot: query.robot,
        start: query.start,
        goal: query.goal,
        method,
        iterations: history.len(),
        history,
        law,
        reached,
        error,
        stop,
        phi_violation,
    })
}
