//! A numerical time-optimal solver for the trailer with `l_r = 0`,
//! `l_t = 1` and box controls `(u₁, u₂) ∈ [−1, 1]²` (Chitsaz's problem,
//! the seed paper's survey §1, §3).
//!
//! **Direct method**: `N` equal intervals of piecewise-constant controls
//! `u_k = sin s_k` (the box built in) on a final time `T`; for a fixed `T`
//! the end condition is solved by Levenberg–Marquardt
//! ([`hitch_core::lm`], the workspace's one damped solver: 4 equations in
//! `2N` unknowns), and `T` is bisected between the lower bound and the
//! feasible time of hitch's exact sub-Riemannian plan reparametrized to
//! `|u|∞ = 1`. The model is the closed-form flow of a constant control
//! (`x, y, θ` an arc, `φ` by the linear form of its Riccati equation;
//! exact up to rounding), and the controls are polished on the true
//! simulator (`rtol = atol = 1e-12`).
//!
//! **Refinement on the switching structure**: the direct solution becomes
//! phases (bangs `±1`, switches placed inside the intervals that straddle
//! them, interior runs of `u₂` beside a bang `u₁` as **singular arcs**
//! with the singular control `u₂ = −λ₄`, i.e. `u̇₂ = u₁u₂ cos φ` from
//! `h₂ = ḣ₂ = ḧ₂ = 0`, or as free constant values); the phase durations
//! (switching times, `T = Σ dⱼ` free), the free values and the singular
//! arcs' entry values are solved by Newton on the KKT system of `min T`
//! s.t. `q(T) = goal` (at most 60 iterations, a count). Where the result
//! is not an extremal, indirect shooting on its structure solves the
//! maximum principle's conditions directly, and the stretches whose
//! switching functions contradict the controls take the controls they
//! demand and are refined again (at most [`STRUCTURE_ROUNDS`] rounds, each
//! kept only if it lowers `T` or the gap). The refined phases are the
//! answer ([`TimeOptimal::phases`], [`TimeOptimal::law`],
//! [`TimeOptimal::word`] e.g. `u1: B+ B- B+; u2: B- S B+`) when they reach
//! the goal within `1e-9` on the true simulator.
//!
//! **Checks**: on the direct solution ([`Pontryagin`], per interval) and
//! along the refined phases ([`RefinedCheck`]): the costate integrated
//! backward in closed form from the end multiplier, the Hamiltonian
//! (constant `−1`), the minimum condition, the switching signs, `|hᵢ|` on
//! interior and singular arcs.
//!
//! **Lower bound** ([`lower_bound`]): `max(|Δp|, |Δθ|, d_SE(2))`, with
//! `d_SE(2)` the sub-Riemannian distance (`α = 1`) between the trailer's
//! axle poses ([`trailer_distance`]): the trailer is a unicycle with
//! `v² + ω² = u₁² ≤ 1` (`docs/math/time-optimal.md`).
//!
//! ## Example
//!
//! ```
//! use hitch_planner::time_optimal::{TimeOptimalOptions, lower_bound, time_optimal};
//! use hitch_trailer::TrailerPose;
//!
//! let (a, b) = (
//!     TrailerPose::new(0.0, 0.0, 0.0, 0.0),
//!     TrailerPose::new(0.5, 0.3, 0.4, -0.2),
//! );
//! let r = time_optimal(&a, &b, &TimeOptimalOptions::default())?;
//! assert!(r.error <= 1e-9 && r.time >= lower_bound(&a, &b));
//! if let Some(c) = &r.check {
//!     assert!(c.hamiltonian_spread < 1e-6);
//! }
//! # Ok::<(), hitch_planner::PlannerError>(())
//! ```

use hitch_core::Deadline;
use hitch_core::lm::{self, FnProblem, Options, Scaling};
use hitch_trailer::{ControlLaw, ControlTable, SimOptions, TrailerPose, TrailerRobot};
use nalgebra::{DMatrix, DVector, Vector4};
use serde::{Deserialize, Serialize};

use crate::prec::{SIM_TOL, TARGET_ERROR};
use crate::{PlanOptions, PlannerError, Query};

/// Options of [`time_optimal`]. `Default`: 24 intervals, 24 bisections,
/// a work budget of [`DEFAULT_WORK`] units, no deadline.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TimeOptimalOptions {
    /// Intervals `N` of the direct method.
    pub intervals: usize,
    /// Bisection steps on `T`.
    pub bisections: usize,
    /// The work budget, in units of model integration (one phase of the
    /// closed-form flow, one RK4 step of a singular arc, a true-simulator
    /// run at its vector-field evaluations / 4): a count, so the answer is
    /// the same on any machine and load. The direct method's bisection,
    /// Newton on the structure, the shooting and the structure rounds spend
    /// it; when it is spent the best answer so far is returned
    /// ([`Termination::BudgetExhausted`]). At least [`MIN_WORK`].
    #[serde(default = "default_work")]
    pub work: u64,
    /// The caller's wall-clock limit (the only clock the solver reads):
    /// checked with every unit of work, by the exact planner of the upper
    /// bound and by the polish; once passed the best answer so far is
    /// returned ([`Termination::TimeLimit`]), or
    /// [`PlannerError::TimeLimit`] if there is none yet.
    #[serde(skip)]
    pub deadline: Deadline,
}

fn default_work() -> u64 {
    DEFAULT_WORK
}

/// The default work budget of [`time_optimal`] (units of
/// [`TimeOptimalOptions::work`]): on the measured query sets it leaves the
/// median query untouched and ends the slowest after a few seconds
/// (`crates/planner/RESULTS.md`).
pub const DEFAULT_WORK: u64 = 20_000_000;

/// The smallest work budget [`time_optimal`] accepts: enough for the
/// direct method to find its first feasible time.
pub const MIN_WORK: u64 = 1_000_000;

impl Default for TimeOptimalOptions {
    fn default() -> Self {
        Self {
            intervals: 24,
            bisections: 24,
            work: DEFAULT_WORK,
            deadline: Deadline::none(),
        }
    }
}

/// Why [`time_optimal`] ended (in the manner of argmin's
/// `TerminationReason`). Every answer reaches the goal within `1e-9` on
/// the true simulator, whatever the reason; whether it passed the maximum
/// principle's check is [`TimeOptimal::extremal`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Termination {
    /// The search ran its course and the answer is a Pontryagin extremal
    /// ([`RefinedCheck::passed`]), or the start is the goal.
    Extremal,
    /// The search ran its course; the answer reaches the goal but is not
    /// certified an extremal (not refined, or its check failed): its time
    /// is an upper bound of the optimum.
    NotCertified,
    /// The work budget ([`TimeOptimalOptions::work`]) ran out: the best
    /// answer found by then.
    BudgetExhausted,
    /// The caller's deadline ([`TimeOptimalOptions::deadline`]) passed: the
    /// best answer found by then.
    TimeLimit,
}

impl Termination {
    /// The name in the CLI's JSON: `extremal`, `not-certified`,
    /// `budget-exhausted`, `time-limit`.
    pub fn name(self) -> &'static str {
        match self {
            Termination::Extremal => "extremal",
            Termination::NotCertified => "not-certified",
            Termination::BudgetExhausted => "budget-exhausted",
            Termination::TimeLimit => "time-limit",
        }
    }
}

/// The kind of one control on one interval.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Arc {
    /// `u = +1`.
    Plus,
    /// `u = −1`.
    Minus,
    /// `|u| < 1` (singular or a transition).
    Interior,
}

impl Arc {
    fn of(u: f64) -> Self {
        if u >= 1.0 - SATURATED {
            Arc::Plus
        } else if u <= -1.0 + SATURATED {
            Arc::Minus
        } else {
            Arc::Interior
        }
    }
    fn letter(self) -> char {
        match self {
            Arc::Plus => '+',
            Arc::Minus => '-',
            Arc::Interior => 's',
        }
    }
}

/// A control counts as saturated within this of `±1`.
pub const SATURATED: f64 = 1e-3;

/// The Pontryagin checks of a direct solution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Pontryagin {
    /// The end multiplier `ν`.
    pub nu: [f64; 4],
    /// Residual of the KKT stationarity (free controls and `T`), relative.
    pub stationarity: f64,
    /// Saturated controls whose switching function has the sign the
    /// maximum principle demands, over those with `|σ| > 1e-6·max|σ|`.
    pub sign_agreement: (usize, usize),
    /// `H_k` per interval (`−1` at an extremal).
    pub hamiltonian: Vec<f64>,
    /// `max_k |H_k − mean H|`.
    pub hamiltonian_spread: f64,
}

/// The answer of [`time_optimal`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TimeOptimal {
    /// The start.
    pub start: TrailerPose,
    /// The goal.
    pub goal: TrailerPose,
    /// The final time `T`: of the refined phases when the refinement
    /// succeeded ([`TimeOptimal::refined`]), else of the direct method.
    pub time: f64,
    /// The direct method's final time.
    pub direct_time: f64,
    /// The direct method's controls on `N` equal intervals of length
    /// `direct_time / N`.
    pub controls: Vec<(f64, f64)>,
    /// The answer's controls: the refined phases, or the direct intervals
    /// when the refinement did not converge.
    pub phases: Vec<Phase>,
    /// `true` when the switching-time refinement converged and its phases
    /// reach the goal within `1e-9` on the true simulator.
    pub refined: bool,
    /// The structure of [`TimeOptimal::phases`] as words, e.g.
    /// `u1: B+ B- B+; u2: B- S B+`.
    pub word: String,
    /// Newton iterations of the refinement.
    pub newton_iterations: usize,
    /// The maximum principle checked along the refined phases (`None`
    /// when not refined).
    pub check: Option<RefinedCheck>,
    /// The reached pose (true simulator, `rtol = atol = 1e-12`).
    pub reached: TrailerPose,
    /// `ε`.
    pub error: f64,
    /// [`lower_bound`].
    pub lower_bound: f64,
    /// The time of hitch's exact sub-Riemannian plan at `|u|∞ = 1` (the
    /// bisection's upper end).
    pub sr_time: f64,
    /// `(u₁, u₂)` arcs per interval.
    pub structure: Vec<(Arc, Arc)>,
    /// The checks.
    pub pontryagin: Pontryagin,
    /// Why the solve ended.
    pub termination: Termination,
    /// `true` when the answer passed the maximum principle's check
    /// ([`RefinedCheck::passed`]; its residuals are in
    /// [`TimeOptimal::check`]), or is the motionless answer.
    pub extremal: bool,
    /// Work units spent ([`TimeOptimalOptions::work`]).
    pub work: u64,
}

impl TimeOptimal {
    /// The answer's controls ([`TimeOptimal::phases`]) as a
    /// piecewise-constant table.
    ///
    /// # Errors
    /// [`PlannerError::Trailer`] for the motionless answer (start = goal:
    /// no phase); [`PlannerError::InvalidInput`] (field `phases`) when a
    /// phase is a singular arc, whose `u₂` varies: use
    /// [`TimeOptimal::law`].
    pub fn table(&self) -> Result<ControlTable, PlannerError> {
        if self.phases.iter().any(|p| p.singular) {
            return Err(PlannerError::InvalidInput {
                name: "phases",
                value: self.phases.iter().filter(|p| p.singular).count() as f64,
                reason: "singular arcs have a varying u2: use TimeOptimal::law",
            });
        }
        table_of(&self.phases)
    }

    /// The answer's controls ([`TimeOptimal::phases`], singular arcs
    /// included) as a control law from [`TimeOptimal::start`]: the law the
    /// solver verified on the true simulator.
    ///
    /// # Errors
    /// [`PlannerError::InvalidInput`] (field `phases`) for the motionless
    /// answer (start = goal: no phase).
    pub fn law(&self) -> Result<PhaseLaw, PlannerError> {
        if self.phases.iter().all(|p| p.duration <= 0.0) {
            return Err(PlannerError::InvalidInput {
                name: "phases",
                value: 0.0,
                reason: "the motionless answer has no phase",
            });
        }
        Ok(PhaseLaw::new(&self.start, &self.phases))
    }

    /// The structure as a word, runs merged: e.g. `u1: +(12) -(28)`.
    pub fn structure_text(&self) -> String {
        let word = |f: &dyn Fn(&(Arc, Arc)) -> Arc| {
            let mut out: Vec<(char, usize)> = vec![];
            for a in &self.structure {
                let c = f(a).letter();
                match out.last_mut() {
                    Some((d, n)) if *d == c => *n += 1,
                    _ => out.push((c, 1)),
                }
            }
            out.iter()
                .map(|(c, n)| format!("{c}({n})"))
                .collect::<Vec<_>>()
                .join(" ")
        };
        format!("u1: {}; u2: {}", word(&|a| a.0), word(&|a| a.1))
    }
}

fn table_of(phases: &[Phase]) -> Result<ControlTable, PlannerError> {
    let ph: Vec<&Phase> = phases.iter().filter(|p| p.duration > 0.0).collect();
    let d: Vec<f64> = ph.iter().map(|p| p.duration).collect();
    let u: Vec<(f64, f64)> = ph.iter().map(|p| (p.u1, p.u2)).collect();
    Ok(ControlTable::piecewise_constant(&d, &u)?)
}

/// The robot of the problem: `l_r = 0`, `l_t = 1`.
///
/// # Errors
/// Never (kept fallible for the robot's checks).
pub fn robot() -> Result<TrailerRobot, PlannerError> {
    Ok(TrailerRobot::new(0.0, 1.0)?)
}

/// `max(|Δp|, |Δθ|, |Δψ|, |Δp_t|)`, angles mod 2π, `ψ = θ + φ` the
/// trailer's heading and `p_t = p − (cos ψ, sin ψ)` its axle: the robot's
/// point moves at `|u₁| ≤ 1`, turns at `|u₂| ≤ 1`, and the trailer's axle
/// moves at `|u₁ cos φ| ≤ 1` and turns at `|u₁ sin φ| ≤ 1`
/// (`docs/math/time-optimal.md`, "Lower bounds").
pub fn elementary_lower_bound(start: &TrailerPose, goal: &TrailerPose) -> f64 {
    let w = hitch_trailer::wrap_angle;
    let dp = (goal.x - start.x).hypot(goal.y - start.y);
    let dth = w(goal.theta - start.theta).abs();
    let dpsi = w(goal.theta + goal.phi - start.theta - start.phi).abs();
    let (a, b) = (axle(start), axle(goal));
    let dpt = (b.0 - a.0).hypot(b.1 - a.1);
    dp.max(dth).max(dpsi).max(dpt)
}

/// The trailer's axle `(x_t, y_t, ψ)` for `l_r = 0`, `l_t = 1`.
fn axle(q: &TrailerPose) -> (f64, f64, f64) {
    let psi = q.theta + q.phi;
    (q.x - psi.cos(), q.y - psi.sin(), psi)
}

/// The sub-Riemannian distance on SE(2) with `α = 1` between the trailer's
/// axle poses `(x_t, y_t, ψ)` of `start` and `goal` ([`hitch_se2::se2::solve`];
/// `None` if that solver fails). The trailer is a unicycle with speed
/// `v = u₁ cos φ` and turning rate `ω = −u₁ sin φ`, so `v² + ω² = u₁² ≤ 1`
/// under the box: its path is a horizontal curve of SE(2) of length at
/// most `T`, and no path is shorter than the distance.
pub fn trailer_distance(start: &TrailerPose, goal: &TrailerPose) -> Option<f64> {
    let (a, b) = (axle(start), axle(goal));
    let (s, c) = a.2.sin_cos();
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let target = hitch_se2::Pose::new(
        c * dx + s * dy,
        -s * dx + c * dy,
        hitch_trailer::wrap_angle(b.2 - a.2),
    );
    if target.x.hypot(target.y) + target.theta.abs() == 0.0 {
        return Some(0.0);
    }
    let d = hitch_se2::se2::solve(target, 1.0).ok()?.distance();
    d.is_finite().then_some(d)
}

/// The lower bound on `T`: the larger of [`elementary_lower_bound`] and
/// [`trailer_distance`] (less `1e-9` relative, the SE(2) solver's
/// accuracy).
pub fn lower_bound(start: &TrailerPose, goal: &TrailerPose) -> f64 {
    let e = elementary_lower_bound(start, goal);
    match trailer_distance(start, goal) {
        Some(d) => e.max(d * (1.0 - 1e-9) - 1e-12),
        None => e,
    }
}

/// Rounds of structure correction after the first refinement (module
/// docs).
pub const STRUCTURE_ROUNDS: usize = 8;

/// Most intervals [`time_optimal`] accepts.
pub const MAX_INTERVALS: usize = 400;
/// Most bisection steps [`time_optimal`] accepts.
pub const MAX_BISECTIONS: usize = 60;

mod flow;
mod refine;
mod work;

pub use refine::{EXTREMAL_TOL, Phase, PhaseLaw, RefinedCheck};
use work::{Halt, Work};

/// The model's end point from `q` under the constant `(u₁, u₂)` for `h`
/// (the closed-form flow: exact up to rounding).
fn interval(q: &Vector4<f64>, u1: f64, u2: f64, h: f64) -> Vector4<f64> {
    flow::flow(q, u1, u2, h)
}

fn model_end(start: &TrailerPose, u: &[(f64, f64)], h: &[f64]) -> Vector4<f64> {
    let mut q = start.to_vector();
    for (k, &(u1, u2)) in u.iter().enumerate() {
        q = interval(&q, u1, u2, h[k]);
    }
    q
}

fn residual_of(q: &Vector4<f64>, goal: &TrailerPose) -> Vector4<f64> {
    TrailerPose::from_vector(q).difference(goal)
}

fn controls_of(s: &DVector<f64>) -> Vec<(f64, f64)> {
    (0..s.len() / 2)
        .map(|k| (s[2 * k].sin(), s[2 * k + 1].sin()))
        .collect()
}

/// Solve the end condition at fixed `T` from `s0`; `Some(s)` on success.
fn feasible(
    start: &TrailerPose,
    goal: &TrailerPose,
    t: f64,
    s0: &DVector<f64>,
    tol: f64,
    work: &Work,
) -> Option<DVector<f64>> {
    let n = s0.len() / 2;
    let h = vec![t / n as f64; n];
    let res = |s: &DVector<f64>| {
        if !work.spend(n as u64) {
            return None;
        }
        let r = residual_of(&model_end(start, &controls_of(s), &h), goal);
        Some(DVector::from_column_slice(r.as_slice()))
    };
    let jac = |s: &DVector<f64>, _r: &DVector<f64>| {
        if !work.spend(2 * (s.len() * n) as u64) {
            return None;
        }
        let mut j = DMatrix::zeros(4, s.len());
        let e = 1e-7;
        for i in 0..s.len() {
            let mut a = s.clone();
            let mut b = s.clone();
            a[i] += e;
            b[i] -= e;
            let ra = residual_of(&model_end(start, &controls_of(&a), &h), goal);
            let rb = residual_of(&model_end(start, &controls_of(&b), &h), goal);
            j.set_column(
                i,
                &DVector::from_column_slice(((ra - rb) / (2.0 * e)).as_slice()),
            );
        }
        Some(j)
    };
    let mut p = FnProblem::new(res, jac);
    let o = Options {
        tolerance: tol,
        max_iterations: 30,
        lambda: 1e-3,
        scaling: Scaling::Identity,
        deadline: work.deadline(),
        ..Options::default()
    };
    let rep = lm::solve(&mut p, s0.clone(), &o);
    rep.converged().then_some(rep.x)
}

/// The start controls: hitch's exact plan reparametrized to `|u|∞ = 1`,
/// averaged over `N` equal intervals of the new time; and that time.
fn sr_start(
    start: &TrailerPose,
    goal: &TrailerPose,
    n: usize,
    deadline: Deadline,
) -> Result<(DVector<f64>, f64), PlannerError> {
    let p = Query::new(robot()?, *start, *goal).plan(&PlanOptions {
        deadline,
        ..PlanOptions::default()
    })?;
    let law = p.law()?;
    // Fine samples of (dt, u) in the original time.
    let mut samples = vec![];
    for k in 0..law.segments() {
        let (a, b) = law.segment(k);
        let m = 200;
        for i in 0..m {
            let t = a + (b - a) * (i as f64 + 0.5) / m as f64;
            samples.push(((b - a) / m as f64, law.control(k, t)));
        }
    }
    let total: f64 = samples
        .iter()
        .map(|(dt, u)| dt * u.0.abs().max(u.1.abs()))
        .sum();
    let h = total / n as f64;
    let mut s = DVector::zeros(2 * n);
    let mut acc = vec![(0.0, 0.0, 0.0); n];
    let mut tau = 0.0;
    for (dt, u) in samples {
        let m = u.0.abs().max(u.1.abs());
        if m <= 0.0 {
            continue;
        }
        let k = ((tau / h) as usize).min(n - 1);
        let d = dt * m;
        acc[k].0 += d * u.0 / m;
        acc[k].1 += d * u.1 / m;
        acc[k].2 += d;
        tau += d;
    }
    for (k, a) in acc.iter().enumerate() {
        let (u1, u2) = if a.2 > 0.0 {
            (a.0 / a.2, a.1 / a.2)
        } else {
            (0.0, 0.0)
        };
        s[2 * k] = (u1.clamp(-0.999, 0.999)).asin();
        s[2 * k + 1] = (u2.clamp(-0.999, 0.999)).asin();
    }
    Ok((s, total))
}

/// Polish the controls on the true simulator (Levenberg–Marquardt in the
/// `s` parameters, finite differences).
fn polish(
    robot: &TrailerRobot,
    start: &TrailerPose,
    goal: &TrailerPose,
    t: f64,
    s0: &DVector<f64>,
    work: &Work,
) -> Result<DVector<f64>, PlannerError> {
    let n = s0.len() / 2;
    let h = vec![t / n as f64; n];
    let sim = SimOptions::default().with_tolerance(SIM_TOL);
    let end = |s: &DVector<f64>| -> Option<Vector4<f64>> {
        let u = controls_of(s);
        let table = ControlTable::piecewise_constant(&h, &u).ok()?;
        let tr = robot.simulate_with(*start, &table, &sim).ok()?;
        work.charge(tr.stats().evals as u64 / 4);
        Some(tr.end().difference(goal))
    };
    let res = |s: &DVector<f64>| end(s).map(|r| DVector::from_column_slice(r.as_slice()));
    let jac = |s: &DVector<f64>, _r: &DVector<f64>| {
        let mut j = DMatrix::zeros(4, s.len());
        let e = 1e-6;
        for i in 0..s.len() {
            let mut a = s.clone();
            let mut b = s.clone();
            a[i] += e;
            b[i] -= e;
            let d = (end(&a)? - end(&b)?) / (2.0 * e);
            j.set_column(i, &DVector::from_column_slice(d.as_slice()));
        }
        Some(j)
    };
    let mut p = FnProblem::new(res, jac);
    let o = Options {
        tolerance: 0.1 * TARGET_ERROR,
        max_iterations: 12,
        lambda: 1e-6,
        scaling: Scaling::Identity,
        deadline: work.deadline(),
        ..Options::default()
    };
    Ok(lm::solve(&mut p, s0.clone(), &o).x)
}

fn pontryagin(start: &TrailerPose, goal: &TrailerPose, t: f64, u: &[(f64, f64)]) -> Pontryagin {
    let n = u.len();
    let h = vec![t / n as f64; n];
    let e = 1e-6;
    let end = |u: &[(f64, f64)], h: &[f64]| residual_of(&model_end(start, u, h), goal);
    // ∂q(T)/∂u_{k,i} and ∂q(T)/∂h_k.
    let mut ju = vec![];
    for k in 0..n {
        for i in 0..2 {
            let (mut a, mut b) = (u.to_vec(), u.to_vec());
            if i == 0 {
                a[k].0 += e;
                b[k].0 -= e;
            } else {
                a[k].1 += e;
                b[k].1 -= e;
            }
            ju.push((end(&a, &h) - end(&b, &h)) / (2.0 * e));
        }
    }
    let mut jh = vec![];
    for k in 0..n {
        let (mut a, mut b) = (h.clone(), h.clone());
        a[k] += e;
        b[k] -= e;
        jh.push((end(u, &a) - end(u, &b)) / (2.0 * e));
    }
    let jt: Vector4<f64> = jh.iter().sum::<Vector4<f64>>() / n as f64;
    // Stationarity: ν·∂q/∂u = 0 for the interior controls, 1 + ν·∂q/∂T = 0.
    let free: Vec<usize> = (0..2 * n)
        .filter(|&j| {
            let v = if j % 2 == 0 { u[j / 2].0 } else { u[j / 2].1 };
            Arc::of(v) == Arc::Interior
        })
        .collect();
    let mut a = DMatrix::zeros(free.len() + 1, 4);
    let mut b = DVector::zeros(free.len() + 1);
    for (r, &j) in free.iter().enumerate() {
        a.row_mut(r).copy_from(&ju[j].transpose());
    }
    a.row_mut(free.len()).copy_from(&jt.transpose());
    b[free.len()] = -1.0;
    let nu = a
        .clone()
        .svd(true, true)
        .solve(&b, 1e-12)
        .unwrap_or_else(|_| DVector::zeros(4));
    let nu4 = Vector4::new(nu[0], nu[1], nu[2], nu[3]);
    let stationarity = (&a * &nu - &b).amax();
    let sigma: Vec<f64> = ju.iter().map(|d| nu4.dot(d)).collect();
    let smax = sigma.iter().fold(0.0f64, |m, s| m.max(s.abs()));
    let (mut agree, mut total) = (0, 0);
    for (j, s) in sigma.iter().enumerate() {
        let v = if j % 2 == 0 { u[j / 2].0 } else { u[j / 2].1 };
        let arc = Arc::of(v);
        if arc == Arc::Interior || s.abs() <= 1e-6 * smax {
            continue;
        }
        total += 1;
        if (arc == Arc::Plus && *s < 0.0) || (arc == Arc::Minus && *s > 0.0) {
            agree += 1;
        }
    }
    let hamiltonian: Vec<f64> = jh.iter().map(|d| nu4.dot(d)).collect();
    let mean = hamiltonian.iter().sum::<f64>() / n as f64;
    let spread = hamiltonian
        .iter()
        .fold(0.0f64, |m, x| m.max((x - mean).abs()));
    Pontryagin {
        nu: [nu[0], nu[1], nu[2], nu[3]],
        stationarity,
        sign_agreement: (agree, total),
        hamiltonian,
        hamiltonian_spread: spread,
    }
}

/// One answer: phases, the reached pose, refined, Newton iterations, the
/// check.
type Answer = (Vec<Phase>, TrailerPose, bool, usize, Option<RefinedCheck>);

/// The true simulator on phases: the reached pose, `None` if the law
/// leaves the box.
type Simulate<'a> = &'a dyn Fn(&[Phase]) -> Result<Option<TrailerPose>, PlannerError>;

/// `a` before `b`: the shorter time (by more than `1e-9` relative), at
/// equal times an extremal ([`RefinedCheck::passed`]) before a
/// non-extremal, then the shorter.
fn better_answer(a: &Answer, b: &Answer) -> bool {
    let ext = |x: &Answer| x.4.as_ref().is_some_and(RefinedCheck::passed);
    let t = |x: &Answer| x.0.iter().map(|p| p.duration).sum::<f64>();
    let (ta, tb) = (t(a), t(b));
    if ta < tb * (1.0 - 1e-9) {
        return true;
    }
    if tb < ta * (1.0 - 1e-9) {
        return false;
    }
    match (ext(a), ext(b)) {
        (true, false) => true,
        (false, true) => false,
        _ => ta < tb,
    }
}

/// The structure rounds from a first refinement (see [`time_optimal`]):
/// the best answer and the Newton iterations spent.
fn rounds(
    start: &TrailerPose,
    goal: &TrailerPose,
    first: refine::Refined,
    mut answer: Answer,
    simulate: Simulate<'_>,
    interior: bool,
    work: &Work,
) -> Result<(Answer, usize), PlannerError> {
    let mut next = Some(first);
    let mut its = 0;
    let mut best_gap = f64::INFINITY;
    // Where the refined phases violate the minimum condition the structure
    // is wrong there: the stretches whose switching functions contradict
    // the controls take the controls they demand and are refined again (at
    // most STRUCTURE_ROUNDS times). A round is kept only if it reaches the
    // goal and lowers T (or, at the same T within 1e-9, the gap), so T never
    // rises from round to round.
    for _ in 0..=STRUCTURE_ROUNDS {
        let Some(mut r) = next.take() else { break };
        its += r.iterations;
        let Some(mut reached) = simulate(&r.phases)? else {
            break;
        };
        let mut check = refine::check(start, &r.phases, &r.nu, r.kkt);
        // Not an extremal of its structure: shoot on the structure with the
        // costate's conditions (singular arcs with u2 = −λ4), from the
        // KKT point's phases and multiplier; taken if it is an extremal
        // closer to the minimum condition and not slower.
        if !check.passed()
            && let Some(s) = refine::shoot(start, goal, &r.phases, &r.nu, work)
            && let Some(rs) = simulate(&s.phases)?
        {
            let cs = refine::check(start, &s.phases, &s.nu, s.kkt);
            let (ts, tr): (f64, f64) = (
                s.phases.iter().map(|p| p.duration).sum(),
                r.phases.iter().map(|p| p.duration).sum(),
            );
            if rs.error_to(goal) <= TARGET_ERROR
                && cs.minimum_gap < check.minimum_gap
                && ts <= tr * (1.0 + 1e-9)
            {
                its += s.iterations;
                (r, reached, check) = (s, rs, cs);
            }
        }
        let tr: f64 = r.phases.iter().map(|p| p.duration).sum();
        let best_t: f64 = answer.0.iter().map(|p| p.duration).sum();
        let gap = check.minimum_gap;
        let better = tr < best_t * (1.0 - 1e-12) || (tr <= best_t * (1.0 + 1e-9) && gap < best_gap);
        if !(reached.error_to(goal) <= TARGET_ERROR && better) {
            break;
        }
        best_gap = gap;
        let flipped = refine::flip_violations(start, &r.phases, &check, interior);
        answer = (r.phases, reached, true, its, Some(check));
        if answer.4.as_ref().is_some_and(RefinedCheck::passed) || work.halted().is_some() {
            break;
        }
        next = refine::refine_phases(start, goal, &flipped, work);
    }
    Ok((answer, its))
}

/// Solve the time-optimal problem `start → goal` for `l_r = 0`, `l_t = 1`,
/// `|u₁|, |u₂| ≤ 1` by the direct method (module docs).
///
/// The work is bounded by [`TimeOptimalOptions::work`] (a count) and the
/// caller's [`TimeOptimalOptions::deadline`]; [`TimeOptimal::termination`]
/// says which ended the solve, and every returned answer reaches the goal
/// within `1e-9` on the true simulator.
///
/// # Errors
/// [`PlannerError::InvalidInput`] for non-finite poses, intervals outside
/// `4..=400`, more than 60 bisections or a work budget below
/// [`MIN_WORK`]; [`PlannerError::TimeLimit`] if the deadline passes before
/// the direct method has a feasible answer; [`PlannerError::Unreached`] if
/// the polished controls miss the goal by more than `1e-9` (or the budget
/// ran out before a feasible start); the exact planner's errors (its plan
/// gives the upper bound).
pub fn time_optimal(
    start: &TrailerPose,
    goal: &TrailerPose,
    opts: &TimeOptimalOptions,
) -> Result<TimeOptimal, PlannerError> {
    start.validate()?;
    goal.validate()?;
    if !(4..=MAX_INTERVALS).contains(&opts.intervals) {
        return Err(PlannerError::InvalidInput {
            name: "intervals",
            value: opts.intervals as f64,
            reason: "the direct method needs 4 to 400 intervals",
        });
    }
    if opts.bisections > MAX_BISECTIONS {
        return Err(PlannerError::InvalidInput {
            name: "bisections",
            value: opts.bisections as f64,
            reason: "at most 60 bisections (2^-60 of the bracket is below rounding)",
        });
    }
    if opts.work < MIN_WORK {
        return Err(PlannerError::InvalidInput {
            name: "work",
            value: opts.work as f64,
            reason: "the work budget must be at least MIN_WORK = 1e6 units",
        });
    }
    let work = Work::new(opts.work, opts.deadline);
    let robot = robot()?;
    let n = opts.intervals;
    let lb = lower_bound(start, goal);
    if start.error_to(goal) <= TARGET_ERROR {
        // Already there: no motion.
        return Ok(TimeOptimal {
            start: *start,
            goal: *goal,
            time: 0.0,
            direct_time: 0.0,
            controls: vec![],
            phases: vec![],
            refined: false,
            word: String::new(),
            newton_iterations: 0,
            check: None,
            reached: *start,
            error: start.error_to(goal),
            lower_bound: lb,
            sr_time: 0.0,
            structure: vec![],
            pontryagin: Pontryagin {
                nu: [0.0; 4],
                stationarity: 0.0,
                sign_agreement: (0, 0),
                hamiltonian: vec![],
                hamiltonian_spread: 0.0,
            },
            termination: Termination::Extremal,
            extremal: true,
            work: 0,
        });
    }
    let (s_sr, sr_time) = sr_start(start, goal, n, opts.deadline)?;
    // The first feasible point: the SR plan's own time, then 5 % more if needed.
    let mut hi = sr_time;
    let mut best = None;
    for _ in 0..6 {
        if let Some(s) = feasible(start, goal, hi, &s_sr, 1e-11, &work) {
            best = Some(s);
            break;
        }
        if work.halted().is_some() {
            break;
        }
        hi *= 1.05;
    }
    let Some(mut s_best) = best else {
        if work.halted() == Some(Halt::Deadline) || work.expired() {
            return Err(PlannerError::TimeLimit {
                best_error: f64::INFINITY,
            });
        }
        return Err(PlannerError::Unreached {
            goal: *goal,
            best_error: f64::INFINITY,
            attempts: 6,
            reason: "the direct method found no feasible start near the SR plan's time",
        });
    };
    let mut lo = lb;
    for _ in 0..opts.bisections {
        let mid = 0.5 * (lo + hi);
        match feasible(start, goal, mid, &s_best, 1e-11, &work) {
            Some(s) => {
                hi = mid;
                s_best = s;
            }
            // A refused solve says nothing about `mid`: the bracket stays.
            None if work.halted().is_some() => break,
            None => lo = mid,
        }
    }
    let t = hi;
    let s = polish(&robot, start, goal, t, &s_best, &work)?;
    let controls = controls_of(&s);
    let h = vec![t / n as f64; n];
    let sim = SimOptions::default().with_tolerance(SIM_TOL);
    let direct: Vec<Phase> = controls
        .iter()
        .map(|&(u1, u2)| Phase::constant(h[0], u1, u2))
        .collect();
    // The true simulator on the phases' law; `None` where a singular arc
    // leaves the box (not admissible).
    let simulate = |ph: &[Phase]| -> Result<Option<TrailerPose>, PlannerError> {
        let law = PhaseLaw::new(start, ph);
        if law.max_control() > 1.0 + 1e-12 {
            return Ok(None);
        }
        let tr = robot.simulate_with(*start, &law, &sim)?;
        work.charge(tr.stats().evals as u64 / 4);
        Ok(Some(tr.end()))
    };
    // The refinement on the structure, kept when it reaches the goal on
    // the true simulator and is not slower than the direct answer.
    let Some(reached_direct) = simulate(&direct)? else {
        return Err(PlannerError::Unreached {
            goal: *goal,
            best_error: f64::INFINITY,
            attempts: opts.bisections,
            reason: "the direct controls left the box",
        });
    };
    let direct_answer: Answer = (direct.clone(), reached_direct, false, 0, None);
    // Every start layout's refinement, improved by rounds; the answer is
    // the best: the shortest, at equal times an extremal first.
    let mut answer = direct_answer.clone();
    let mut total_its = 0;
    for first in refine::refine(start, goal, &controls, h[0], &work) {
        // Rounds that restructure interior arcs too, and rounds that flip
        // only bangs (they reach different structures).
        for interior in [true, false] {
            let (a, its) = rounds(
                start,
                goal,
                first.clone(),
                direct_answer.clone(),
                &simulate,
                interior,
                &work,
            )?;
            total_its += its;
            if a.2 && better_answer(&a, &answer) {
                answer = a;
            }
        }
    }
    answer.3 = total_its;
    let (phases, reached, refined, newton_iterations, check) = answer;
    let time: f64 = phases.iter().map(|p| p.duration).sum();
    let error = reached.error_to(goal);
    if error.is_nan() || error > TARGET_ERROR {
        if work.halted() == Some(Halt::Deadline) {
            return Err(PlannerError::TimeLimit { best_error: error });
        }
        return Err(PlannerError::Unreached {
            goal: *goal,
            best_error: error,
            attempts: opts.bisections,
            reason: "the polish on the true simulator did not reach 1e-9",
        });
    }
    let structure = controls
        .iter()
        .map(|&(a, b)| (Arc::of(a), Arc::of(b)))
        .collect();
    let pontryagin = pontryagin(start, goal, t, &controls);
    let extremal = check.as_ref().is_some_and(RefinedCheck::passed);
    let termination = match work.halted() {
        Some(Halt::Deadline) => Termination::TimeLimit,
        Some(Halt::Budget) => Termination::BudgetExhausted,
        None if extremal => Termination::Extremal,
        None => Termination::NotCertified,
    };
    Ok(TimeOptimal {
        start: *start,
        goal: *goal,
        time,
        direct_time: t,
        controls,
        word: refine::words(&phases),
        phases,
        refined,
        newton_iterations,
        check,
        reached,
        error,
        lower_bound: lb,
        sr_time,
        structure,
        pontryagin,
        termination,
        extremal,
        work: work.used(),
    })
}
