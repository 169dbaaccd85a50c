//! The direct method: the energy of piecewise-constant controls minimized on
//! the end-point constraint by gradient projection; its fixed point gives a
//! discrete covector, the start of multiple shooting.

use hitch_core::Deadline;
use hitch_core::lm::Stop;
use hitch_core::lm::damped::{self, Damped, Schedule, Trial};
use hitch_trailer::{ControlLaw, TrailerPose};
use nalgebra::{Matrix4, Vector4};
use std::cell::RefCell;

use super::shooting::SEGMENTS;
use crate::PlannerError;
use crate::query::Plan;

/// Intervals of the direct method (piecewise-constant controls on `[0, 1]`;
/// a multiple of `SEGMENTS`).
pub(crate) const DIRECT_INTERVALS: usize = 240;

/// The direct method stops when the relative stationarity residual
/// `‖(I − P)u‖/‖u‖` falls below this.
pub(crate) const DIRECT_STATIONARITY: f64 = 1e-6;

/// Iteration cap of the direct method's gradient projection.
pub(crate) const DIRECT_MAX_ITERATIONS: usize = 150;

/// Outcome of the direct method.
#[derive(Debug, Clone, PartialEq)]
pub struct Direct {
    /// The initial covector `p(0) = Λ₀ᵀν` of the discrete extremal.
    pub p0: [f64; 4],
    /// Its length `h Σ|u_k|`.
    pub cost: f64,
    /// Relative stationarity residual `‖u − Jᵀν/h‖/‖u‖` (0 at a discrete
    /// normal extremal).
    pub stationarity: f64,
    /// `λ_min/λ_max` of the Gram matrix `M = Σ J_kJ_kᵀ/h` of the end-point
    /// map at the result (near 0: the controls are close to an abnormal
    /// one, where the differential of the end-point map is not onto).
    pub gram_condition: f64,
    /// The stationarity residual of the (restored) starting controls.
    pub initial_stationarity: f64,
    /// Gradient-projection iterations.
    pub iterations: usize,
    /// `(q, p)` of the discrete extremal at the times `j/``SEGMENTS`,
    /// `j = 0…SEGMENTS` (the start of the multiple shooting).
    pub nodes: Vec<[f64; 8]>,
}

/// The direct method: minimize the energy `½h Σ|u_k|²` of `N =`
/// `DIRECT_INTERVALS` piecewise-constant controls on `[0, 1]` subject to
/// the end condition `q_N(u) = q₁` (RK4 per interval), by gradient
/// projection with restoration, started from the controls of `plan`
/// rescaled to `[0, 1]` (so its energy is `½·cost²` and, by
/// Cauchy–Schwarz, the result is no longer than the plan up to the
/// discretization).
///
/// With `J_k = ∂q_N/∂u_k` (backward products of the RK4 step Jacobians,
/// central differences), `M = Σ J_kJ_kᵀ/h` and `ν = M⁻¹Σ J_k u_k`, the
/// tangent step is `d_k = −u_k + J_kᵀν/h` and the restoration step
/// `δ_k = −J_kᵀM⁻¹r/h` (minimum `L²` norm). At a fixed point
/// `u_k = J_kᵀν/h ≈ (⟨p_k, X₁⟩, ⟨p_k, X₂⟩)` with `p_k = (∂q_N/∂q_k)ᵀν`:
/// the discrete Pontryagin condition, and `p(0) = (∂q_N/∂q_0)ᵀν` is the
/// initial covector handed to the shooting.
///
/// # Errors
/// An empty or non-finite plan; [`PlannerError::Unreached`] when the
/// restoration fails.
pub fn direct_covector(plan: &Plan) -> Result<Direct, PlannerError> {
    direct_covector_until(plan, Deadline::none())
}

/// [`direct_covector`] under a deadline (checked before every restoration
/// and search iteration; [`PlannerError::TimeLimit`] once it has passed).
pub(crate) fn direct_covector_until(
    plan: &Plan,
    deadline: Deadline,
) -> Result<Direct, PlannerError> {
    let time_limit = || PlannerError::TimeLimit {
        best_error: plan.error,
    };
    if deadline.expired() {
        return Err(time_limit());
    }
    let law = plan.law()?;
    let t_end = law.knots().last().copied().unwrap_or(0.0);
    if !(t_end.is_finite() && t_end > 0.0) {
        return Err(PlannerError::InvalidInput {
            name: "plan duration",
            value: t_end,
            reason: "must be finite and > 0",
        });
    }
    let n = DIRECT_INTERVALS;
    let u: Vec<(f64, f64)> = (0..n)
        .map(|k| {
            let t = t_end * (k as f64 + 0.5) / n as f64;
            let (a, b) = law_at(&law, t);
            (t_end * a, t_end * b)
        })
        .collect();
    let d = DirectProblem {
        lr: plan.robot.l_r(),
        lt: plan.robot.l_t(),
        q0: plan.start.to_array(),
        q1: plan.goal,
        n,
    };
    let out = d.solve(u, DIRECT_MAX_ITERATIONS, deadline);
    if deadline.expired() {
        return Err(time_limit());
    }
    out.ok_or(PlannerError::Unreached {
        goal: plan.goal,
        best_error: f64::INFINITY,
        attempts: 1,
        reason: "the direct method's restoration failed",
    })
}

/// `u(t)` of a concatenated law (segment by time).
fn law_at(law: &crate::piece::PlanLaw, t: f64) -> (f64, f64) {
    let k = law.knots();
    let mut i = 0;
    while i + 2 < k.len() && t >= k[i + 1] {
        i += 1;
    }
    law.control(i, t)
}

type M42 = nalgebra::SMatrix<f64, 4, 2>;

struct DirectProblem {
    lr: f64,
    lt: f64,
    q0: [f64; 4],
    q1: TrailerPose,
    n: usize,
}

impl DirectProblem {
    #[inline]
    fn vel(&self, q: &[f64; 4], u: (f64, f64)) -> [f64; 4] {
        let (st, ct) = q[2].sin_cos();
        let (sp, cp) = q[3].sin_cos();
        [
            u.0 * ct,
            u.0 * st,
            u.1,
            -u.0 * sp / self.lt - u.1 * (self.lr * cp / self.lt + 1.0),
        ]
    }

    /// One RK4 step of length `h` with the constant control `u`.
    fn step(&self, q: &[f64; 4], u: (f64, f64), h: f64) -> [f64; 4] {
        let add = |a: &[f64; 4], k: &[f64; 4], s: f64| {
            [
                a[0] + s * k[0],
                a[1] + s * k[1],
                a[2] + s * k[2],
                a[3] + s * k[3],
            ]
        };
        let k1 = self.vel(q, u);
        let k2 = self.vel(&add(q, &k1, 0.5 * h), u);
        let k3 = self.vel(&add(q, &k2, 0.5 * h), u);
        let k4 = self.vel(&add(q, &k3, h), u);
        let mut o = *q;
        for i in 0..4 {
            o[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        o
    }

    fn forward(&self, u: &[(f64, f64)]) -> Vec<[f64; 4]> {
        let h = 1.0 / self.n as f64;
        let mut qs = Vec::with_capacity(self.n + 1);
        qs.push(self.q0);
        for (k, &uk) in u.iter().enumerate() {
            let q = self.step(&qs[k], uk, h);
            qs.push(q);
        }
        qs
    }

    fn residual(&self, q: &[f64; 4]) -> Vector4<f64> {
        TrailerPose::new(q[0], q[1], q[2], q[3]).difference(&self.q1)
    }

    /// `J_k = ∂q_N/∂u_k` and `Λ_k = ∂q_N/∂q_k`, `k = 0…N`.
    fn jacobian(&self, u: &[(f64, f64)], qs: &[[f64; 4]]) -> (Vec<M42>, Vec<Matrix4<f64>>) {
        let h = 1.0 / self.n as f64;
        let e = 1e-6;
        let mut lam = Matrix4::<f64>::identity();
        let mut lams = vec![lam; self.n + 1];
        let mut js = vec![M42::zeros(); self.n];
        for k in (0..self.n).rev() {
            let q = qs[k];
            let mut a = Matrix4::zeros();
            for j in 0..4 {
                let (mut qa, mut qb) = (q, q);
                qa[j] += e;
                qb[j] -= e;
                let (fa, fb) = (self.step(&qa, u[k], h), self.step(&qb, u[k], h));
                for i in 0..4 {
                    a[(i, j)] = (fa[i] - fb[i]) / (2.0 * e);
                }
            }
            let mut b = M42::zeros();
            for j in 0..2 {
                let (mut ua, mut ub) = (u[k], u[k]);
                if j == 0 {
                    ua.0 += e;
                    ub.0 -= e;
                } else {
                    ua.1 += e;
                    ub.1 -= e;
                }
                let (fa, fb) = (self.step(&q, ua, h), self.step(&q, ub, h));
                for i in 0..4 {
                    b[(i, j)] = (fa[i] - fb[i]) / (2.0 * e);
                }
            }
            js[k] = lam * b;
            lam *= a;
            lams[k] = lam;
        }
        (js, lams)
    }

    fn gram(&self, js: &[M42]) -> Option<Matrix4<f64>> {
        let h = 1.0 / self.n as f64;
        let m: Matrix4<f64> = js.iter().map(|j| j * j.transpose()).sum::<Matrix4<f64>>() / h;
        m.try_inverse()
    }

    fn energy(&self, u: &[(f64, f64)]) -> f64 {
        0.5 * u.iter().map(|v| v.0 * v.0 + v.1 * v.1).sum::<f64>() / self.n as f64
    }

    /// Minimum-norm Newton corrections onto `q_N(u) = q₁` (discrete model).
    fn restore(
        &self,
        mut u: Vec<(f64, f64)>,
        max_it: usize,
        deadline: Deadline,
    ) -> Option<Vec<(f64, f64)>> {
        let h = 1.0 / self.n as f64;
        let mut last = f64::INFINITY;
        for _ in 0..=max_it {
            if deadline.expired() {
                return None;
            }
            let qs = self.forward(&u);
            let r = self.residual(&qs[self.n]);
            let e = r.amax();
            if !e.is_finite() || e > 2.0 * last.max(1e-3) {
                return None;
            }
            if e < 1e-12 {
                return Some(u);
            }
            last = e;
            let (js, _) = self.jacobian(&u, &qs);
            let y = self.gram(&js)? * r;
            for (uk, jk) in u.iter_mut().zip(&js) {
                let d = jk.transpose() * y / h;
                uk.0 -= d[0];
                uk.1 -= d[1];
            }
        }
        let qs = self.forward(&u);
        (self.residual(&qs[self.n]).amax() < 1e-10).then_some(u)
    }

    fn solve(&self, u: Vec<(f64, f64)>, max_it: usize, deadline: Deadline) -> Option<Direct> {
        let u = self.restore(u, 30, deadline)?;
        let mut search = GradientProjection {
            problem: self,
            beta: 1.0,
            stepped: false,
            state: RefCell::new(SearchState {
                iteration: 0,
                initial: f64::NAN,
                singular: false,
                out: None,
                tangent: None,
            }),
        };
        let schedule = Schedule {
            max_iterations: max_it,
            max_trials: 12,
            lambda: 1.0,
            restart: Some(1.0),
            up: 1.0,
            up_add: 1.0,
            down: 1.0,
            lambda_max: f64::INFINITY,
            deadline,
            ..Schedule::line_search(max_it)
        };
        damped::iterate(&mut search, u, &schedule);
        let state = search.state.into_inner();
        if state.singular { None } else { state.out }
    }
}

/// What [`GradientProjection::converged`] finds at a point: the result
/// there, and the tangent step for the trials.
struct SearchState {
    /// Points examined so far (the iteration of the next one).
    iteration: usize,
    /// The stationarity of the first point.
    initial: f64,
    /// The Gram matrix of a point was singular: the method fails.
    singular: bool,
    /// The result at the last point examined.
    out: Option<Direct>,
    /// The tangent step `d` at it.
    tangent: Option<Vec<(f64, f64)>>,
}

/// The gradient projection of [`DirectProblem::solve`] as a [`Damped`]
/// problem on `hitch_core::lm::damped`: the point is the controls `u`, the
/// merit their energy. The stationarity test needs the Jacobian, so
/// `converged` computes the linearization (the result [`Direct`] at the
/// point and its tangent step) and `linearize` takes it; the trial number
/// `k` of the schedule is the `k`-th step length of the problem's own `β`
/// (halved per refusal, `min(2β, 1)` after an accepted step, kept across
/// iterations); a trial is `u + βd` restored onto the end condition,
/// accepted when its energy drops.
struct GradientProjection<'a> {
    problem: &'a DirectProblem,
    beta: f64,
    /// A trial has been formed since the last linearization (so, at the
    /// next one, a step was accepted).
    stepped: bool,
    state: RefCell<SearchState>,
}

impl Damped for GradientProjection<'_> {
    type Point = Vec<(f64, f64)>;
    type Linear = Vec<(f64, f64)>;

    fn merit(&self, u: &Self::Point) -> f64 {
        self.problem.energy(u)
    }

    fn converged(&self, u: &Self::Point) -> bool {
        let this = self.problem;
        let h = 1.0 / this.n as f64;
        let mut state = self.state.borrow_mut();
        let it = state.iteration;
        state.iteration += 1;
        let qs = this.forward(u);
        let (js, lams) = this.jacobian(u, &qs);
        let gm: Matrix4<f64> = js.iter().map(|j| j * j.transpose()).sum::<Matrix4<f64>>() / h;
        let ev = gm.symmetric_eigenvalues();
        let gram_condition = ev.min() / ev.max().max(1e-300);
        let Some(mi) = this.gram(&js) else {
            state.singular = true;
            return false;
        };
        let g: Vector4<f64> = js
            .iter()
            .zip(u)
            .map(|(j, uk)| j * nalgebra::Vector2::new(uk.0, uk.1))
            .sum();
        let nu = mi * g;
        let d: Vec<(f64, f64)> = js
            .iter()
            .zip(u)
            .map(|(j, uk)| {
                let v = j.transpose() * nu / h;
                (v[0] - uk.0, v[1] - uk.1)
            })
            .collect();
        let dn = d.iter().map(|v| v.0 * v.0 + v.1 * v.1).sum::<f64>().sqrt();
        let un = u.iter().map(|v| v.0 * v.0 + v.1 * v.1).sum::<f64>().sqrt();
        let stationarity = dn / un.max(1e-300);
        if it == 0 {
            state.initial = stationarity;
        }
        let p = lams[0].transpose() * nu;
        let nodes = (0..=SEGMENTS)
            .map(|j| {
                let k = j * this.n / SEGMENTS;
                let pk = lams[k].transpose() * nu;
                let q = qs[k];
                [q[0], q[1], q[2], q[3], pk[0], pk[1], pk[2], pk[3]]
            })
            .collect();
        state.out = Some(Direct {
            p0: [p[0], p[1], p[2], p[3]],
            nodes,
            cost: h * u.iter().map(|v| v.0.hypot(v.1)).sum::<f64>(),
            stationarity,
            initial_stationarity: state.initial,
            gram_condition,
            iterations: it,
        });
        state.tangent = Some(d);
        stationarity < DIRECT_STATIONARITY
    }

    fn check(&self, _: usize, _: &Self::Point, _: f64) -> Option<Stop> {
        self.state.borrow().singular.then_some(Stop::Singular)
    }

    fn linearize(&mut self, _: &Self::Point) -> Result<Vec<(f64, f64)>, Stop> {
        if std::mem::take(&mut self.stepped) {
            self.beta = (2.0 * self.beta).min(1.0);
        }
        self.state.get_mut().tangent.take().ok_or(Stop::Singular)
    }

    fn trial(&mut self, u: &Self::Point, d: &Vec<(f64, f64)>, k: f64) -> Trial<Self::Point> {
        if k > 1.0 {
            self.beta *= 0.5;
        }
        self.stepped = true;
        let beta = self.beta;
        let trial: Vec<(f64, f64)> = u
            .iter()
            .zip(d)
            .map(|(a, b)| (a.0 + beta * b.0, a.1 + beta * b.1))
            .collect();
        // At most 8 corrections; the search's schedule checks the deadline
        // before every iteration.
        match self.problem.restore(trial, 8, Deadline::none()) {
            Some(t) => Trial::Point(t),
            None => Trial::NotEvaluable,
        }
    }
}
