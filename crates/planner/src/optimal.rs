//! Optimal refinement: shooting on the normal Hamiltonian system of the
//! true trailer sub-Riemannian problem, started from a nilpotent/exact
//! plan.
//!
//! With `h_i = ⟨p, X_i(q)⟩`, `H = ½(h₁² + h₂²)` and the time normalized to
//! `[0, 1]` (then `|h| ≡ L`, the length), a normal extremal solves
//!
//! ```text
//! q̇ = h₁X₁ + h₂X₂,     ṗ = −(h₁ DX₁ᵀ + h₂ DX₂ᵀ) p,     u = (h₁, h₂).
//! ```
//!
//! The unknown is `p(0) ∈ R⁴`; the equations `q(1) = q₁` (4). The initial
//! covector is read off the first piece of a plan: `h₁, h₂` from `u(0)`,
//! `h₃ = ⟨p, X₃⟩` from the turning rate of `u` and `h₄` from its second
//! derivative (both signs tried, since only `|h₃|`-consistent data are
//! certain), then `p = Γ(q₀)⁻ᵀ h`. The shooting runs on a fixed-step RK4
//! model with finite-difference Jacobians; the result is verified by the
//! adaptive simulator applied to the interpolated controls (4-point
//! Lagrange on the RK4 nodes) and corrected by chord steps.
//!
//! The result is a normal extremal (a geodesic candidate: locally optimal
//! when short enough; its global optimality is not certified).
//!
//! The shooting loops keep their own Newton / Levenberg–Marquardt
//! iterations rather than `hitch_core::lm`: single shooting caps each step
//! at max-norm 1 and abandons starts that do not approach the goal after
//! 10 and 20 iterations, and multiple shooting tries the square Newton step
//! (LU of `J`) with backtracking before damping; the core solver expresses
//! neither, and other iterates would change which extremal wins. See
//! `docs/math/trailer.md#optimal-refinement`.

use hitch_trailer::{ControlLaw, SimOptions, TrailerPose, TrailerRobot};
use nalgebra::{Matrix4, Vector4};

use crate::PlannerError;
use crate::extremal::{NODES, NodeLaw, flow, shoot, shoot_n};
use crate::query::Plan;

pub use crate::extremal::{Extremal, endpoint};
use crate::prec::{NEWTON_TOL, SIM_TOL};

/// Multiple shooting on `SEGMENTS` segments of the normal Hamiltonian
/// system (same RK4 steps as [`endpoint`]): unknowns `p(0)` and `(q, p)` at
/// the inner nodes, equations continuity at the inner nodes and
/// `q(1) = q₁`; Newton on the square system (LU of the central-difference
/// block Jacobian, backtracking), Levenberg–Marquardt where Newton does not
/// decrease the residual; started from `nodes` (e.g. [`Direct::nodes`]). Returns the
/// converged `p(0)` (continuity and end residual `≤ 1e-11`).
pub fn multiple_shooting(
    robot: &TrailerRobot,
    q0: &TrailerPose,
    q1: &TrailerPose,
    nodes: &[[f64; 8]],
) -> Option<[f64; 4]> {
    let m = SEGMENTS;
    if nodes.len() != m + 1 {
        return None;
    }
    let (lr, lt) = (robot.l_r(), robot.l_t());
    let steps = NODES / m;
    let nx = 8 * (m - 1) + 4;
    // x = (p(0), z_1, …, z_{m−1}).
    let mut x = nalgebra::DVector::zeros(nx);
    for i in 0..4 {
        x[i] = nodes[0][4 + i];
    }
    for j in 1..m {
        for i in 0..8 {
            x[4 + 8 * (j - 1) + i] = nodes[j][i];
        }
    }
    let q0a = q0.to_array();
    let start = |x: &nalgebra::DVector<f64>, j: usize| -> [f64; 8] {
        if j == 0 {
            [q0a[0], q0a[1], q0a[2], q0a[3], x[0], x[1], x[2], x[3]]
        } else {
            let o = 4 + 8 * (j - 1);
            std::array::from_fn(|i| x[o + i])
        }
    };
    let res = |x: &nalgebra::DVector<f64>, ends: &[[f64; 8]]| {
        let mut r = nalgebra::DVector::zeros(nx);
        for j in 0..m - 1 {
            let z = start(x, j + 1);
            for i in 0..8 {
                r[8 * j + i] = ends[j][i] - z[i];
            }
        }
        let e = ends[m - 1];
        let d = TrailerPose::new(e[0], e[1], e[2], e[3]).difference(q1);
        for i in 0..4 {
            r[8 * (m - 1) + i] = d[i];
        }
        r
    };
    let ends_of = |x: &nalgebra::DVector<f64>| -> Vec<[f64; 8]> {
        (0..m).map(|j| flow(lr, lt, start(x, j), steps)).collect()
    };
    let mut r = res(&x, &ends_of(&x));
    let mut lambda = 1e-8;
    for _ in 0..40 {
        let rn = r.amax();
        if !rn.is_finite() {
            return None;
        }
        if rn <= 1e-11 {
            return Some([x[0], x[1], x[2], x[3]]);
        }
        // Jacobian: block structure, by central differences per segment.
        let mut jm = nalgebra::DMatrix::zeros(nx, nx);
        for j in 0..m {
            let z = start(&x, j);
            let (cols, off) = if j == 0 { (4, 0) } else { (8, 4 + 8 * (j - 1)) };
            for c in 0..cols {
                let k = if j == 0 { 4 + c } else { c };
                let e = 1e-7 * (1.0 + z[k].abs());
                let (mut za, mut zb) = (z, z);
                za[k] += e;
                zb[k] -= e;
                let (fa, fb) = (flow(lr, lt, za, steps), flow(lr, lt, zb, steps));
                let rows = if j < m - 1 { 8 } else { 4 };
                for i in 0..rows {
                    jm[(8 * j + i, off + c)] = (fa[i] - fb[i]) / (2.0 * e);
                }
            }
            if j >= 1 {
                // −I for the node itself in the previous segment's equations.
                for i in 0..8 {
                    jm[(8 * (j - 1) + i, off + i)] -= 1.0;
                }
            }
        }
        // Newton on the square system (LU of J, not of JᵀJ, whose
        // condition number is squared), backtracking on the step length.
        let mut accepted = false;
        if let Some(dn) = jm.clone().lu().solve(&(-&r)) {
            let mut t = 1.0;
            for _ in 0..6 {
                let xn = &x + &dn * t;
                let rn2 = res(&xn, &ends_of(&xn));
                if rn2.iter().all(|v| v.is_finite()) && rn2.norm() < r.norm() {
                    x = xn;
                    r = rn2;
                    accepted = true;
                    break;
                }
                t *= 0.5;
            }
        }
        if accepted {
            continue;
        }
        let jt = jm.transpose();
        let jtj = &jt * &jm;
        let g = &jt * &r;
        let scale = jtj.diagonal().amax().max(1e-300);
        for _ in 0..10 {
            let mut a = jtj.clone();
            for i in 0..nx {
                a[(i, i)] += lambda * scale;
            }
            let Some(d) = a.lu().solve(&(-&g)) else {
                lambda *= 10.0;
                continue;
            };
            let xn = &x + d;
            let rn2 = res(&xn, &ends_of(&xn));
            if rn2.iter().all(|v| v.is_finite()) && rn2.norm() < r.norm() {
                x = xn;
                r = rn2;
                lambda = (lambda / 10.0).max(1e-15);
                accepted = true;
                break;
            }
            lambda *= 10.0;
        }
        if !accepted {
            break;
        }
    }
    (r.amax() <= 1e-9).then(|| [x[0], x[1], x[2], x[3]])
}

fn fd_jacobian(
    robot: &TrailerRobot,
    q0: &TrailerPose,
    p0: &[f64; 4],
    nodes: usize,
) -> Matrix4<f64> {
    let mut j = Matrix4::zeros();
    for k in 0..4 {
        let h = 1e-6 * (1.0 + p0[k].abs());
        let (mut a, mut b) = (*p0, *p0);
        a[k] += h;
        b[k] -= h;
        let ea = shoot_n(robot, q0, &a, false, nodes).0;
        let eb = shoot_n(robot, q0, &b, false, nodes).0;
        let d = ea.difference(&eb) / (2.0 * h);
        j.set_column(k, &d);
    }
    j
}

fn newton(
    robot: &TrailerRobot,
    q0: &TrailerPose,
    q1: &TrailerPose,
    mut p0: [f64; 4],
    max_it: usize,
    nodes: usize,
    tol: f64,
) -> ([f64; 4], f64, usize) {
    let mut e = shoot_n(robot, q0, &p0, false, nodes).0;
    let mut r = e.difference(q1);
    let mut lambda = 1e-6;
    let mut it = 0;
    while r.amax() > tol && it < max_it {
        it += 1;
        // Give up on starts that are not approaching the goal.
        if (it > 10 && r.amax() > 0.05) || (it > 20 && r.amax() > 1e-4) {
            break;
        }
        let j = fd_jacobian(robot, q0, &p0, nodes);
        let mut ok = false;
        for _ in 0..10 {
            let m = j.transpose() * j
                + Matrix4::identity() * lambda * (j.transpose() * j).diagonal().amax();
            let Some(d) = m.lu().solve(&(-(j.transpose() * r))) else {
                lambda *= 10.0;
                continue;
            };
            let s = if d.amax() > 1.0 { 1.0 / d.amax() } else { 1.0 };
            let np = [
                p0[0] + s * d[0],
                p0[1] + s * d[1],
                p0[2] + s * d[2],
                p0[3] + s * d[3],
            ];
            let ne = shoot_n(robot, q0, &np, false, nodes).0;
            let nr = ne.difference(q1);
            if nr.iter().all(|v| v.is_finite()) && nr.norm() < r.norm() {
                p0 = np;
                e = ne;
                r = nr;
                lambda = (lambda / 10.0).max(1e-14);
                ok = true;
                break;
            }
            lambda *= 10.0;
        }
        if !ok {
            break;
        }
    }
    let _ = e;
    (p0, r.amax(), it)
}

/// Shoot a normal extremal from `plan` (module doc): the direct method
/// started from its controls, and the covectors read off its first piece.
///
/// # Errors
/// Simulation failures; [`PlannerError::Unreached`] when no start
/// converges.
pub fn refine_optimal(plan: &Plan) -> Result<Extremal, PlannerError> {
    refine_optimal_from(std::slice::from_ref(plan))
}

/// [`refine_optimal`] from several plans of the same query: every plan
/// that ends within `DIRECT_START_ERROR` of the goal seeds the direct
/// method ([`direct_covector`]), every plan seeds the covectors of its first
/// piece; all shooting runs go through the crate's pool and the cheapest
/// converged extremal wins (ties by start index), so the result does not
/// depend on the number of threads.
///
/// # Errors
/// As [`refine_optimal`]; an empty list.
pub fn refine_optimal_from(plans: &[Plan]) -> Result<Extremal, PlannerError> {
    let first = plans.first().ok_or(PlannerError::InvalidInput {
        name: "plans",
        value: 0.0,
        reason: "no plan to start from",
    })?;
    let robot = first.robot;
    let (q0, q1) = (first.start, first.goal);
    // Direct-method starts first (in plan order), then the covectors.
    let direct_plans: Vec<&Plan> = plans
        .iter()
        .filter(|p| p.error <= DIRECT_START_ERROR && p.extremal.is_none())
        .collect();
    let direct = crate::par::par_map(&direct_plans, |p| {
        let d = direct_covector(p).ok()?;
        let ms = multiple_shooting(&robot, &q0, &q1, &d.nodes);
        Some((d, ms))
    });
    let mut starts: Vec<[f64; 4]> = vec![];
    for (d, ms) in direct.iter().flatten() {
        if let Some(p) = ms {
            starts.push(*p);
        }
        starts.push(d.p0);
    }
    let start_cost = plans
        .iter()
        .filter(|p| p.error <= crate::prec::TARGET_ERROR)
        .map(|p| p.cost)
        .fold(f64::INFINITY, f64::min);
    for p in plans {
        if p.extremal.is_none() {
            starts.extend(covector_starts(p)?);
        }
    }
    let mut e = finish_shooting(&robot, &q0, &q1, &starts)?;
    e.start_cost = start_cost.is_finite().then_some(start_cost);
    Ok(e)
}

/// Plans ending within this end error of the goal seed the direct method.
pub(crate) const DIRECT_START_ERROR: f64 = 1e-3;

/// Intervals of the direct method (piecewise-constant controls on `[0, 1]`;
/// a multiple of `SEGMENTS`).
pub(crate) const DIRECT_INTERVALS: usize = 240;

/// Segments of the multiple shooting (a divisor of `NODES` and of
/// `DIRECT_INTERVALS`).
pub(crate) const SEGMENTS: usize = 8;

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
    d.solve(u, DIRECT_MAX_ITERATIONS)
        .ok_or(PlannerError::Unreached {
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
    fn restore(&self, mut u: Vec<(f64, f64)>, max_it: usize) -> Option<Vec<(f64, f64)>> {
        let h = 1.0 / self.n as f64;
        let mut last = f64::INFINITY;
        for _ in 0..=max_it {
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

    fn solve(&self, u: Vec<(f64, f64)>, max_it: usize) -> Option<Direct> {
        let h = 1.0 / self.n as f64;
        let mut u = self.restore(u, 30)?;
        let mut beta = 1.0f64;
        let mut out: Option<Direct> = None;
        let mut initial = f64::NAN;
        for it in 0..=max_it {
            let qs = self.forward(&u);
            let (js, lams) = self.jacobian(&u, &qs);
            let gm: Matrix4<f64> = js.iter().map(|j| j * j.transpose()).sum::<Matrix4<f64>>() / h;
            let ev = gm.symmetric_eigenvalues();
            let gram_condition = ev.min() / ev.max().max(1e-300);
            let mi = self.gram(&js)?;
            let g: Vector4<f64> = js
                .iter()
                .zip(&u)
                .map(|(j, uk)| j * nalgebra::Vector2::new(uk.0, uk.1))
                .sum();
            let nu = mi * g;
            let d: Vec<(f64, f64)> = js
                .iter()
                .zip(&u)
                .map(|(j, uk)| {
                    let v = j.transpose() * nu / h;
                    (v[0] - uk.0, v[1] - uk.1)
                })
                .collect();
            let dn = d.iter().map(|v| v.0 * v.0 + v.1 * v.1).sum::<f64>().sqrt();
            let un = u.iter().map(|v| v.0 * v.0 + v.1 * v.1).sum::<f64>().sqrt();
            let stationarity = dn / un.max(1e-300);
            if it == 0 {
                initial = stationarity;
            }
            let p = lams[0].transpose() * nu;
            let nodes = (0..=SEGMENTS)
                .map(|j| {
                    let k = j * self.n / SEGMENTS;
                    let pk = lams[k].transpose() * nu;
                    let q = qs[k];
                    [q[0], q[1], q[2], q[3], pk[0], pk[1], pk[2], pk[3]]
                })
                .collect();
            out = Some(Direct {
                p0: [p[0], p[1], p[2], p[3]],
                nodes,
                cost: h * u.iter().map(|v| v.0.hypot(v.1)).sum::<f64>(),
                stationarity,
                initial_stationarity: initial,
                gram_condition,
                iterations: it,
            });
            if stationarity < DIRECT_STATIONARITY || it == max_it {
                break;
            }
            let e0 = self.energy(&u);
            let mut accepted = false;
            for _ in 0..12 {
                let trial: Vec<(f64, f64)> = u
                    .iter()
                    .zip(&d)
                    .map(|(a, b)| (a.0 + beta * b.0, a.1 + beta * b.1))
                    .collect();
                if let Some(t) = self.restore(trial, 8)
                    && self.energy(&t) < e0
                {
                    u = t;
                    accepted = true;
                    beta = (2.0 * beta).min(1.0);
                    break;
                }
                beta *= 0.5;
            }
            if !accepted {
                break;
            }
        }
        out
    }
}

fn covector_starts(plan: &Plan) -> Result<Vec<[f64; 4]>, PlannerError> {
    let robot = &plan.robot;
    let q0 = plan.start;
    let piece = plan.pieces.first().ok_or(PlannerError::InvalidInput {
        name: "pieces",
        value: 0.0,
        reason: "an empty plan has no initial covector",
    })?;
    let l = plan.cost;
    let law = piece.law()?;
    let (u1, u2) = law.u(0.0);
    let ev = crate::piece::PendulumEval::new(piece.kappa)?;
    let (psi, omega) = ev.state(0.0);
    let c = robot.bracket_c(q0.phi)?;
    let gamma = robot.frame(&q0);
    let gt_inv = gamma
        .transpose()
        .try_inverse()
        .ok_or(PlannerError::Singular {
            phi: q0.phi,
            denominator: robot.l_t() + robot.l_r() * q0.phi.cos(),
        })?;
    let (h1, h2) = (l * u1, l * u2);
    let mut starts = vec![];
    for s3 in [1.0, -1.0, 0.0] {
        for s4 in [1.0, -1.0, 0.0] {
            let h3 = s3 * l * omega;
            let den = h1 + c * h2;
            let h4 = if den.abs() > 1e-9 {
                s4 * (-l * l * piece.kappa.alpha * psi.sin() - h1 * h2) / den
            } else {
                0.0
            };
            let p = gt_inv * Vector4::new(h1, h2, h3, h4);
            starts.push([p[0], p[1], p[2], p[3]]);
        }
    }
    Ok(starts)
}

fn finish_shooting(
    robot: &TrailerRobot,
    q0: &TrailerPose,
    q1: &TrailerPose,
    starts: &[[f64; 4]],
) -> Result<Extremal, PlannerError> {
    let (q0, q1) = (*q0, *q1);
    // Coarse search on NODES/4 RK4 steps, then the full model from the
    // coarse solutions.
    let runs = crate::par::par_map(starts, |p| {
        let c = newton(robot, &q0, &q1, *p, 40, NODES / 4, 1e-7);
        if c.1 > 1e-6 {
            return c;
        }
        let f = newton(robot, &q0, &q1, c.0, 20, NODES, 1e-11);
        (f.0, f.1, c.2 + f.2)
    });
    let mut best: Option<([f64; 4], f64, usize)> = None;
    for r in runs {
        if r.1 < 1e-8 {
            let cost = shoot(robot, &q0, &r.0, true).1[0];
            let cost = (cost.0 * cost.0 + cost.1 * cost.1).sqrt();
            let better = match &best {
                None => true,
                Some(b) => {
                    let cb = shoot(robot, &q0, &b.0, true).1[0];
                    cost < (cb.0 * cb.0 + cb.1 * cb.1).sqrt()
                }
            };
            if better {
                best = Some(r);
            }
        }
    }
    let (mut p0, _, mut it) = best.ok_or(PlannerError::Unreached {
        goal: q1,
        best_error: f64::INFINITY,
        attempts: starts.len(),
        reason: "shooting on the Hamiltonian system did not converge",
    })?;
    // Verify with the adaptive simulator on the interpolated controls;
    // chord corrections with the RK4 Jacobian.
    let o = SimOptions::default().with_tolerance(SIM_TOL);
    let j = fd_jacobian(robot, &q0, &p0, NODES);
    let mut ji = j.try_inverse();
    let mut out = None;
    for k in 0..10 {
        if k == 4 {
            // Slow chord steps: refresh the Jacobian once.
            ji = fd_jacobian(robot, &q0, &p0, NODES).try_inverse();
        }
        let (_, us) = shoot(robot, &q0, &p0, true);
        let cost = (us[0].0 * us[0].0 + us[0].1 * us[0].1).sqrt();
        let speed_deviation = us
            .iter()
            .map(|u| ((u.0 * u.0 + u.1 * u.1).sqrt() - cost).abs() / cost.max(1e-300))
            .fold(0.0, f64::max);
        let e = robot.simulate_with(q0, &NodeLaw { u: us }, &o)?.end();
        let r = e.difference(&q1);
        out = Some(Extremal {
            robot: *robot,
            start: q0,
            goal: q1,
            p0,
            cost,
            error: r.amax(),
            reached: e,
            iterations: it,
            start_cost: None,
            speed_deviation,
        });
        if r.amax() <= NEWTON_TOL {
            break;
        }
        let Some(ji) = ji else { break };
        let d = -(ji * r);
        p0 = [p0[0] + d[0], p0[1] + d[1], p0[2] + d[2], p0[3] + d[3]];
        it += 1;
    }
    out.ok_or(PlannerError::Unreached {
        goal: q1,
        best_error: f64::INFINITY,
        attempts: 4,
        reason: "verification failed",
    })
}
