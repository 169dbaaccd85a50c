//! Normal extremals of the true problem: the Hamiltonian system, its RK4
//! model on `[0, 1]` and the controls interpolated from its nodes.
//!
//! With `h_i = ⟨p, X_i(q)⟩`, `H = ½(h₁² + h₂²)` and the time normalized to
//! `[0, 1]` (then `|h| ≡ L`, the length), a normal extremal solves
//!
//! ```text
//! q̇ = h₁X₁ + h₂X₂,     ṗ = −(h₁ DX₁ᵀ + h₂ DX₂ᵀ) p,     u = (h₁, h₂).
//! ```
//!
//! This module is the bottom of the optimal refinement: the type of its
//! answer ([`Extremal`]) and the flow that every shooting method of
//! [`crate::optimal`] integrates.

use hitch_trailer::{ControlLaw, SimOptions, TrailerPose, TrailerRobot};
use serde::{Deserialize, Serialize};

use crate::PlannerError;
use crate::prec::SIM_TOL;
use crate::samples::Samples;

/// RK4 nodes on `[0, 1]`.
pub(crate) const NODES: usize = 2000;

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
    /// Cost of the cheapest exact plan among the starts (`None` if no
    /// start reached the goal).
    pub start_cost: Option<f64>,
    /// Hamiltonian residual: `max_t | |u(t)| − L | / L` over the RK4 nodes
    /// (`H = ½|u|²` is a first integral of the normal Hamiltonian system).
    pub speed_deviation: f64,
}

impl Extremal {
    /// The controls `u = (h₁, h₂)(t)`, `t ∈ [0, 1]` (speed `L`),
    /// interpolated from the RK4 nodes.
    pub fn law(&self) -> impl ControlLaw + use<> {
        NodeLaw::of(self)
    }

    /// The simulated path (adaptive simulator, `rtol = atol = 1e-12`).
    ///
    /// # Errors
    /// Simulation failure.
    pub fn trajectory(&self) -> Result<hitch_trailer::Trajectory, PlannerError> {
        let o = SimOptions::default().with_tolerance(SIM_TOL);
        Ok(self.robot.simulate_with(self.start, &self.law(), &o)?)
    }

    /// Controls and path sampled at a step `≤ dt` (as [`crate::Plan::sample`]).
    ///
    /// # Errors
    /// `dt` not positive; simulation failure.
    pub fn sample(&self, dt: f64) -> Result<Samples, PlannerError> {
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
        let mut s = Samples {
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

/// One classical RK4 step of length `h` of the Hamiltonian system.
fn rk4_step(lr: f64, lt: f64, mut z: [f64; 8], h: f64) -> [f64; 8] {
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
    z
}

/// RK4 flow of the Hamiltonian system over `steps` steps of `1/NODES`.
pub(crate) fn flow(lr: f64, lt: f64, mut z: [f64; 8], steps: usize) -> [f64; 8] {
    let h = 1.0 / NODES as f64;
    for _ in 0..steps {
        z = rk4_step(lr, lt, z, h);
    }
    z
}

/// RK4 on `[0, 1]`: the nodes' controls and the end pose.
pub(crate) fn shoot(
    robot: &TrailerRobot,
    q0: &TrailerPose,
    p0: &[f64; 4],
    keep: bool,
) -> (TrailerPose, Vec<(f64, f64)>) {
    shoot_n(robot, q0, p0, keep, NODES)
}

/// [`shoot`] with `nodes` RK4 steps.
pub(crate) fn shoot_n(
    robot: &TrailerRobot,
    q0: &TrailerPose,
    p0: &[f64; 4],
    keep: bool,
    nodes: usize,
) -> (TrailerPose, Vec<(f64, f64)>) {
    let (lr, lt) = (robot.l_r(), robot.l_t());
    let mut z = [q0.x, q0.y, q0.theta, q0.phi, p0[0], p0[1], p0[2], p0[3]];
    let h = 1.0 / nodes as f64;
    let mut us = Vec::with_capacity(if keep { nodes + 1 } else { 0 });
    if keep {
        us.push(controls_of(lr, lt, &z));
    }
    for _ in 0..nodes {
        z = rk4_step(lr, lt, z, h);
        if keep {
            us.push(controls_of(lr, lt, &z));
        }
    }
    (TrailerPose::new(z[0], z[1], z[2], z[3]), us)
}

/// End point `q(1)` of the normal extremal with `p(0) = p0` from `start`
/// (`NODES` RK4 steps of the Hamiltonian system on `[0, 1]`).
pub fn endpoint(robot: &TrailerRobot, start: &TrailerPose, p0: &[f64; 4]) -> TrailerPose {
    shoot(robot, start, p0, false).0
}

/// The interpolated controls of the RK4 nodes (4-point Lagrange).
#[derive(Debug, Clone)]
pub(crate) struct NodeLaw {
    pub(crate) u: Vec<(f64, f64)>,
}

impl NodeLaw {
    /// The node law of an extremal.
    pub(crate) fn of(e: &Extremal) -> Self {
        NodeLaw {
            u: shoot(&e.robot, &e.start, &e.p0, true).1,
        }
    }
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
