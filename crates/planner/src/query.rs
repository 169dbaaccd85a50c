//! The planning query and its answer: the [`Query`], the methods and their
//! options, and the plan.

use hitch_trailer::coords::Coords;
use hitch_trailer::svg::{SvgOptions, trajectory_scene};
use hitch_trailer::{ControlLaw, SimOptions, TrailerPose, TrailerRobot, Trajectory, wrap_angle};
use serde::{Deserialize, Serialize};

use crate::PlannerError;
use crate::extremal::Extremal;
use crate::piece::{Piece, PlanLaw};
use crate::prec::SIM_TOL;
use crate::samples::Samples;

/// A steering query: drive `robot` from `start` to `goal`.
///
/// The entry points of the crate are methods of the query (the free
/// functions with positional arguments, e.g. [`crate::plan()`], remain for
/// existing callers and do the same):
///
/// | method | what it does | module |
/// |---|---|---|
/// | [`Query::plan`] | the staged multi-start planner ([`Method`]) | [`crate::plan`](mod@crate::plan) |
/// | [`Query::nilpotent_step`] | one nilpotent step | [`crate::step`] |
/// | [`Query::iterate`], [`Query::improved`] | the parking iterations | [`crate::park`] |
/// | [`Query::refine`] | exact steering of given pieces | [`crate::exact`] |
/// | [`Query::repark_plan`] | a reparking (`x = y = θ = 0` at both ends) | [`crate::plan`](mod@crate::plan) |
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Query {
    /// The robot.
    pub robot: TrailerRobot,
    /// The start pose.
    pub start: TrailerPose,
    /// The goal pose.
    pub goal: TrailerPose,
}

impl Query {
    /// The query `start → goal` for `robot`.
    pub fn new(robot: TrailerRobot, start: TrailerPose, goal: TrailerPose) -> Self {
        Self { robot, start, goal }
    }

    /// The reparking query `(0, 0, 0, φ₀) → (0, 0, 0, φ₁)` (paper §5.1).
    pub fn reparking(robot: TrailerRobot, phi0: f64, phi1: f64) -> Self {
        Self::new(
            robot,
            TrailerPose::new(0.0, 0.0, 0.0, phi0),
            TrailerPose::new(0.0, 0.0, 0.0, phi1),
        )
    }

    /// `true` when both ends have `x = y = θ = 0` (a reparking).
    pub fn is_reparking(&self) -> bool {
        [self.start, self.goal]
            .iter()
            .all(|q| q.x == 0.0 && q.y == 0.0 && q.theta == 0.0)
    }

    /// The end error of a reached pose: `reached.error_to(&goal)`
    /// ([`TrailerPose::error_to`]).
    pub fn error_of(&self, reached: &TrailerPose) -> f64 {
        reached.error_to(&self.goal)
    }
}

/// Options of a nilpotent step and of the parking iterations built on it.
/// `Default`: the corrected chart, `μ = 1`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StepOptions {
    /// The chart at the goal.
    pub coords: Coords,
    /// The dilation `μ` (`μ = 1`: the plain sub-Riemannian length; the
    /// weight `α` of `∫√(u₁² + α²u₂²)` is `μ = α`).
    pub mu: f64,
}

impl Default for StepOptions {
    fn default() -> Self {
        Self {
            coords: Coords::Privileged,
            mu: 1.0,
        }
    }
}

/// Which algorithm plans.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// One nilpotent step (paper §4); reaches the goal only approximately.
    Nilpotent,
    /// The paper's improved parking: restarts along the curve (§5.2).
    Improved,
    /// Exact steering: Levenberg–Marquardt on the true system from
    /// several nilpotent starts, `ε ≤ 1e-9` or an error.
    #[default]
    Exact,
    /// Optimal refinement: a normal extremal of the true sub-Riemannian
    /// problem (length `∫√(u₁² + u₂²)`), shot from the direct method on
    /// the exact plan and from the nilpotent covectors
    /// ([`crate::optimal`]), `ε ≤ 1e-9` or an error. The plan's
    /// [`Plan::extremal`] drives the robot.
    Optimal,
}

impl Method {
    /// "nilpotent", "improved", "exact", "optimal".
    pub fn name(self) -> &'static str {
        match self {
            Method::Nilpotent => "nilpotent",
            Method::Improved => "improved",
            Method::Exact => "exact",
            Method::Optimal => "optimal",
        }
    }
}

/// The most samples [`Plan::sample`] returns (its step is refused beyond).
pub const MAX_SAMPLES: usize = 1_000_000;

/// Options of [`plan()`](crate::plan()). `Default`: exact steering, corrected chart, weight 1,
/// no joint limit, seed 0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlanOptions {
    /// The algorithm.
    pub method: Method,
    /// The chart of the nilpotent steps.
    pub coords: Coords,
    /// The weight `α` of `∫√(u₁² + α²u₂²)` (dilation trick, §5.1).
    pub alpha: f64,
    /// Joint limit `|φ| ≤ φ_max` along the whole path (exact steering
    /// rejects violating candidates).
    pub phi_max: Option<f64>,
    /// Seed of the random via points of the last multi-start stage.
    pub seed: u64,
    /// Restarts of [`Method::Improved`].
    pub rounds: usize,
    /// The caller's wall-clock limit on the whole search (none by default):
    /// checked before every start and stage of the search and between the
    /// Newton iterations of exact steering; a passed deadline is
    /// [`PlannerError::TimeLimit`](crate::PlannerError::TimeLimit). Never
    /// serialized.
    #[serde(skip)]
    pub deadline: hitch_core::Deadline,
}

impl Default for PlanOptions {
    fn default() -> Self {
        Self {
            method: Method::Exact,
            coords: Coords::Privileged,
            alpha: 1.0,
            phi_max: None,
            seed: 0,
            rounds: 8,
            deadline: hitch_core::Deadline::none(),
        }
    }
}

/// A plan: pieces of controls from `start`, and what they achieve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// The robot.
    pub robot: TrailerRobot,
    /// The start pose.
    pub start: TrailerPose,
    /// The goal pose.
    pub goal: TrailerPose,
    /// The pieces, applied one after the other. For [`Method::Optimal`]
    /// the pieces of the exact plan the extremal was refined from (the
    /// motion is [`Plan::extremal`]).
    pub pieces: Vec<Piece>,
    /// The via points (starts of pieces 2…n).
    pub via: Vec<TrailerPose>,
    /// The reached pose (simulated at `rtol = atol = 1e-12`).
    pub reached: TrailerPose,
    /// `ε = |reached − goal|`, max-norm, angles mod 2π.
    pub error: f64,
    /// `∫√(u₁² + u₂²) dt`.
    pub cost: f64,
    /// `∫√(u₁² + α²u₂²) dt` with the weight of the options.
    pub weighted_cost: f64,
    /// The method that produced the plan.
    pub method: Method,
    /// The chart of the nilpotent steps.
    pub coords: Coords,
    /// The weight `α`.
    pub alpha: f64,
    /// Wall time of planning (without the one-off [`crate::warm_up`]).
    pub seconds: f64,
    /// Candidate plans tried (exact steering).
    pub attempts: usize,
    /// Index of the winning candidate (exact steering).
    pub candidate: usize,
    /// Newton iterations of the winning candidate.
    pub iterations: usize,
    /// The stage of exact steering's search that produced the plan (an
    /// index into [`crate::plan::EXACT_STAGES`]); `None` for the other
    /// methods and for reparkings. Not serialized.
    #[serde(skip)]
    pub stage: Option<usize>,
    /// [`Method::Optimal`]: the normal extremal that drives the robot, at
    /// unit speed on `[0, cost]` (then [`Plan::law`], [`Plan::trajectory`],
    /// [`Plan::sample`] and the other methods use it instead of `pieces`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub extremal: Option<Extremal>,
}

impl Plan {
    /// Total duration.
    pub fn duration(&self) -> f64 {
        if let Some(e) = &self.extremal {
            return e.cost;
        }
        self.pieces.iter().map(|p| p.length).sum()
    }

    /// The concatenated control law.
    ///
    /// # Errors
    /// Non-finite piece data.
    pub fn law(&self) -> Result<PlanLaw, PlannerError> {
        match &self.extremal {
            Some(e) => PlanLaw::extremal(e),
            None => PlanLaw::new(&self.pieces),
        }
    }

    /// The simulated path (dense output, `rtol = atol = 1e-12`).
    ///
    /// # Errors
    /// Simulation failure.
    pub fn trajectory(&self) -> Result<Trajectory, PlannerError> {
        let o = SimOptions::default().with_tolerance(SIM_TOL);
        Ok(self.robot.simulate_with(self.start, &self.law()?, &o)?)
    }

    /// Sample controls and path at a step `≤ dt` on every piece (and
    /// `≤ 0.02/rate` on a piece whose pendulum turns at up to
    /// `rate = √(ω₀² + 4|α|)`, so that cubic interpolation of the samples
    /// reproduces the path); piece boundaries appear twice.
    ///
    /// # Errors
    /// `dt` not positive, more than [`MAX_SAMPLES`] samples in all,
    /// simulation failure.
    pub fn sample(&self, dt: f64) -> Result<Samples, PlannerError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(PlannerError::InvalidInput {
                name: "dt",
                value: dt,
                reason: "must be finite and > 0",
            });
        }
        let law = self.law()?;
        let traj = self.trajectory()?;
        let mut s = Samples {
            t: vec![],
            u1: vec![],
            u2: vec![],
            path: vec![],
        };
        let knots = law.knots().to_vec();
        // The number of samples of piece k (0 for an empty piece).
        let count = |k: usize| -> f64 {
            let len = knots[k + 1] - knots[k];
            if len == 0.0 {
                return 0.0;
            }
            // Finer where the controls turn fast (short pieces of a fast
            // pendulum, |ψ'| ≤ √(ω₀² + 4|α|)), so that cubic interpolation
            // of the samples stays accurate: step ≤ 0.02/rate.
            let rate = match (&self.extremal, self.pieces.get(k)) {
                (None, Some(p)) => (p.kappa.c * p.kappa.c + 4.0 * p.kappa.alpha.abs())
                    .sqrt()
                    .max(1.0),
                _ => 1.0,
            };
            (len / dt).ceil().max((len * rate / 0.02).ceil()).max(1.0)
        };
        // Memory proportional to the request, and the request bounded.
        let total: f64 = (0..knots.len().saturating_sub(1))
            .map(|k| count(k) + 1.0)
            .sum();
        if total.is_nan() || total > MAX_SAMPLES as f64 {
            return Err(PlannerError::InvalidInput {
                name: "dt",
                value: dt,
                reason: "gives more than 1e6 samples of the plan (choose a larger step)",
            });
        }
        for k in 0..knots.len() - 1 {
            let len = knots[k + 1] - knots[k];
            if len == 0.0 {
                continue;
            }
            let n = count(k) as usize;
            for i in 0..=n {
                let tau = if i == n {
                    len
                } else {
                    len * i as f64 / n as f64
                };
                let t = knots[k] + tau;
                let (u1, u2) = law.control(k, t);
                let q = traj.pose_at(t.min(knots[knots.len() - 1]))?;
                s.t.push(t);
                s.u1.push(u1);
                s.u2.push(u2);
                s.path.push([t, q.x, q.y, q.theta, q.phi]);
            }
        }
        Ok(s)
    }

    /// Cusps: sign changes of `u₁` (sampled at step 1e-3).
    ///
    /// # Errors
    /// Non-finite piece data.
    pub fn cusps(&self) -> Result<usize, PlannerError> {
        let mut last = 0.0f64;
        let mut n = 0;
        let law = self.law()?;
        let knots = law.knots();
        for k in 0..knots.len() - 1 {
            let len = knots[k + 1] - knots[k];
            let m = (len / 1e-3).ceil() as usize;
            for i in 0..=m {
                let u1 = law
                    .control(k, knots[k] + len * i as f64 / m.max(1) as f64)
                    .0;
                if u1 != 0.0 {
                    if last != 0.0 && u1.signum() != last.signum() {
                        n += 1;
                    }
                    last = u1;
                }
            }
        }
        Ok(n)
    }

    /// `max |φ|` along the path (φ wrapped to `(−π, π]`).
    ///
    /// # Errors
    /// Simulation failure.
    pub fn max_abs_phi(&self) -> Result<f64, PlannerError> {
        let tr = self.trajectory()?;
        let n = ((self.duration() / 1e-2).ceil() as usize).max(2);
        Ok(tr
            .sample(n)
            .iter()
            .map(|(_, q)| wrap_angle(q.phi).abs())
            .fold(0.0, f64::max))
    }

    /// An SVG drawing in the style of the paper's figures (robot blue,
    /// trailer orange, start green and goal red, labelled, via points as
    /// black dots, axes in metres).
    ///
    /// # Errors
    /// Simulation failure.
    pub fn svg(&self, title: Option<String>) -> Result<String, PlannerError> {
        let tr = self.trajectory()?;
        let opts = SvgOptions {
            goal: Some(self.goal),
            title,
            poses: 7,
            path_samples: 800,
            ..SvgOptions::default()
        };
        let mut scene = trajectory_scene(&tr, &opts);
        // Via points as black dots, sized from the drawing.
        let pts = tr.sample(200);
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for (_, q) in &pts {
            lo = [lo[0].min(q.x), lo[1].min(q.y)];
            hi = [hi[0].max(q.x), hi[1].max(q.y)];
        }
        let diag = ((hi[0] - lo[0]).powi(2) + (hi[1] - lo[1]).powi(2))
            .sqrt()
            .max(1.0);
        if !self.via.is_empty() {
            scene.legend("#000000", "via points");
        }
        for v in &self.via {
            scene.dot(v.x, v.y, 0.012 * diag, "#000000");
        }
        Ok(scene.to_svg(opts.width_px))
    }
}
