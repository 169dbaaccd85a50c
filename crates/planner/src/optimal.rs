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

use hitch_trailer::{ControlLaw, SimOptions, TrailerPose, TrailerRobot};
use nalgebra::{Matrix4, Vector4};
use serde::{Deserialize, Serialize};

use crate::PlannerError;
use crate::plan::Plan;
use crate::prec::{NEWTON_TOL, SIM_TOL};

/// RK4 nodes on `[0, 1]`.
pub const NODES: usize = 2000;

/// A normal extremal of the true system.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Extremal {
    /// The robot.
    pub robot: TrailerRobot,
    /// The start pose.
    pub start: TrailerPose,
    /// The goal pose.
    pub goal: TrailerPose,
    /// Initial covector `p(0)`.
    pub p0: [f64; 4],
    /// Length `L = |h(0)|` (the cost `∫√(u₁² + u₂²)` over `[0, 1]`).
    pub cost: f64,
    /// End error of the verified simulation (max-norm, angles mod 2π).
    pub error: f64,
    /// Reached pose.
    pub reached: TrailerPose,
    /// Shooting iterations.
    pub iterations: usize,
}

impl Extremal {
    /// The controls `u = (h₁, h₂)(t)`, `t ∈ [0, 1]` (speed `L`),
    /// interpolated from the RK4 nodes.
    pub fn law(&self) -> impl ControlLaw + use<> {
        NodeLaw {
            u: shoot(&self.robot, &self.start, &self.p0, true).1,
        }
    }

    /// The simulated path (adaptive simulator, `rtol = atol = 1e-12`).
    ///
    /// # Errors
    /// Simulation failure.
    pub fn trajectory(&self) -> Result<hitch_trailer::Trajectory, PlannerError> {
        let o = SimOptions::default().with_tolerance(SIM_TOL);
        Ok(self.robot.simulate_with(self.start, &self.law(), &o)?)
    }

    /// Controls and path sampled at a step `≤ dt` (as [`Plan::sample`]).
    ///
    /// # Errors
    /// `dt` not positive; simulation failure.
    pub fn sample(&self, dt: f64) -> Result<crate::plan::Samples, PlannerError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(PlannerError::InvalidInput {
                name: "dt",
                value: dt,
                reason: "must be finite and > 0",
            });
        }
        let law = self.law();
        let tr = self.trajectory()?;
        let n = (1.0 / dt).ceil().max(1.0) as usize;
        let mut s = crate::plan::Samples {
            t: vec![],
            u1: vec![],
            u2: vec![],
            path: vec![],
        };
        for i in 0..=n {
            let t = i as f64 / n as f64;
            let (u1, u2) = law.at(t);
            let q = tr.pose_at(t)?;
            s.t.push(t);
            s.u1.push(u1);
            s.u2.push(u2);
            s.path.push([t, q.x, q.y, q.theta, q.phi]);
        }
        Ok(s)
    }
}

fn rhs(lr: f64, lt: f64, z: &[f64; 8]) -> [f64; 8] {
    let (st, ct) = z[2].sin_cos();
    let (sp, cp) = z[3].sin_cos();
    let p = [z[4], z[5], z[6], z[7]];
    let x1 = [ct, st, 0.0, -sp / lt];
    let x2 = [0.0, 0.0, 1.0, -lr * cp / lt - 1.0];
    let h1: f64 = (0..4).map(|i| p[i] * x1[i]).sum();
    let h2: f64 = (0..4).map(|i| p[i] * x2[i]).sum();
    let mut d = [0.0; 8];
    for i in 0..4 {
        d[i] = h1 * x1[i] + h2 * x2[i];
    }
    // ṗ = −(h₁ DX₁ᵀ + h₂ DX₂ᵀ) p; only ∂/∂θ and ∂/∂φ are non-zero.
    d[6] = -h1 * (-p[0] * st + p[1] * ct);
    d[7] = -(h1 * (-p[3] * cp / lt) + h2 * (p[3] * lr * sp / lt));
    d
}

fn controls_of(lr: f64, lt: f64, z: &[f64; 8]) -> (f64, f64) {
    let (st, ct) = z[2].sin_cos();
    let (sp, cp) = z[3].sin_cos();
    let h1 = z[4] * ct + z[5] * st - z[7] * sp / lt;
    let h2 = z[6] + z[7] * (-lr * cp / lt - 1.0);
    (h1, h2)
}

/// RK4 on `[0, 1]`: the nodes' controls and the end pose.
fn shoot(
    robot: &TrailerRobot,
    q0: &TrailerPose,
    p0: &[f64; 4],
    keep: bool,
) -> (TrailerPose, Vec<(f64, f64)>) {
    let (lr, lt) = (robot.l_r(), robot.l_t());
    let mut z = [q0.x, q0.y, q0.theta, q0.phi, p0[0], p0[1], p0[2], p0[3]];
    let h = 1.0 / NODES as f64;
    let mut us = Vec::with_capacity(if keep { NODES + 1 } else { 0 });
    if keep {
        us.push(controls_of(lr, lt, &z));
    }
    for _ in 0..NODES {
        let k1 = rhs(lr, lt, &z);
        let mut t = z;
        for i in 0..8 {
            t[i] = z[i] + 0.5 * h * k1[i];
        }
        let k2 = rhs(lr, lt, &t);
        for i in 0..8 {
            t[i] = z[i] + 0.5 * h * k2[i];
        }
        let k3 = rhs(lr, lt, &t);
        for i in 0..8 {
            t[i] = z[i] + h * k3[i];
        }
        let k4 = rhs(lr, lt, &t);
        for i in 0..8 {
            z[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        if keep {
            us.push(controls_of(lr, lt, &z));
        }
    }
    (TrailerPose::new(z[0], z[1], z[2], z[3]), us)
}

/// The interpolated controls of the RK4 nodes (4-point Lagrange).
struct NodeLaw {
    u: Vec<(f64, f64)>,
}

impl ControlLaw for NodeLaw {
    fn segments(&self) -> usize {
        1
    }
    fn segment(&self, _k: usize) -> (f64, f64) {
        (0.0, 1.0)
    }
    fn control(&self, _k: usize, t: f64) -> (f64, f64) {
        let n = self.u.len() - 1;
        let x = (t * n as f64).clamp(0.0, n as f64);
        let i = (x.floor() as usize)
            .saturating_sub(1)
            .min(n.saturating_sub(3));
        let (mut a, mut b) = (0.0, 0.0);
        for j in i..i + 4 {
            let mut w = 1.0;
            for m in i..i + 4 {
                if m != j {
                    w *= (x - m as f64) / (j as f64 - m as f64);
                }
            }
            a += w * self.u[j].0;
            b += w * self.u[j].1;
        }
        (a, b)
    }
}

fn fd_jacobian(robot: &TrailerRobot, q0: &TrailerPose, p0: &[f64; 4]) -> Matrix4<f64> {
    let mut j = Matrix4::zeros();
    for k in 0..4 {
        let h = 1e-6 * (1.0 + p0[k].abs());
        let (mut a, mut b) = (*p0, *p0);
        a[k] += h;
        b[k] -= h;
        let ea = shoot(robot, q0, &a, false).0;
        let eb = shoot(robot, q0, &b, false).0;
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
) -> ([f64; 4], f64, usize) {
    let mut e = shoot(robot, q0, &p0, false).0;
    let mut r = e.difference(q1);
    let mut lambda = 1e-6;
    let mut it = 0;
    while r.amax() > 1e-11 && it < max_it {
        it += 1;
        // Give up on starts that are not approaching the goal.
        if it > 25 && r.amax() > 0.5 {
            break;
        }
        let j = fd_jacobian(robot, q0, &p0);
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
            let ne = shoot(robot, q0, &np, false).0;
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

/// Shoot a normal extremal from the first piece of `plan` (module doc).
///
/// # Errors
/// Simulation failures; [`PlannerError::Unreached`] when no start
/// converges.
pub fn refine_optimal(plan: &Plan) -> Result<Extremal, PlannerError> {
    refine_optimal_from(std::slice::from_ref(plan))
}

/// [`refine_optimal`] from the first pieces of several plans of the same
/// query (all starts in the crate's pool; the cheapest converged extremal,
/// ties by start index).
///
/// # Errors
/// As [`refine_optimal`]; an empty list.
pub fn refine_optimal_from(plans: &[Plan]) -> Result<Extremal, PlannerError> {
    let first = plans.first().ok_or(PlannerError::InvalidInput {
        name: "plans",
        value: 0.0,
        reason: "no plan to start from",
    })?;
    let robot = &first.robot;
    let (q0, q1) = (first.start, first.goal);
    let mut starts = vec![];
    for p in plans {
        starts.extend(covector_starts(p)?);
    }
    finish_shooting(robot, &q0, &q1, &starts)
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
    let runs = crate::par_map(starts, |p| newton(robot, &q0, &q1, *p, 40));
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
    let j = fd_jacobian(robot, &q0, &p0);
    let ji = j.try_inverse();
    let mut out = None;
    for _ in 0..6 {
        let (_, us) = shoot(robot, &q0, &p0, true);
        let cost = (us[0].0 * us[0].0 + us[0].1 * us[0].1).sqrt();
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
