//! Simulation of the true system `q̇ = u₁X₁(q) + u₂X₂(q)` under a control
//! law, with dense output, the joint limit, and the variational equations.

use hitch_core::Deadline;
use nalgebra::{DMatrix, Matrix4, Vector4};
use serde::{Deserialize, Serialize};

use crate::control::ControlLaw;
use crate::ode::{Dense, OdeOptions, OdeStats, Work, integrate};
use crate::prec::{CROSSING_TOL, SIM_ATOL, SIM_MAX_STEPS, SIM_RTOL};
use crate::robot::wrap_angle;
use crate::{TrailerError, TrailerPose, TrailerRobot};

/// Options of the simulator. `Default`: `rtol = atol = 1e-12`, no joint
/// limit, a budget of 2 000 000 steps.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SimOptions {
    /// Relative tolerance of the local error (per component, RMS norm).
    pub rtol: f64,
    /// Absolute tolerance of the local error.
    pub atol: f64,
    /// Step budget.
    pub max_steps: usize,
    /// Joint limit `|φ| ≤ φ_max` (φ wrapped to `(−π, π]`); the first
    /// violation time is reported (to `1e-13`), the simulation is not
    /// stopped. The dense output is checked at 8 points per step, so an
    /// excursion shorter than 1/8 of a step (milliseconds at the default
    /// tolerance) can be missed.
    pub phi_max: Option<f64>,
    /// The caller's time limit (default none): once it has passed the
    /// simulation stops with [`TrailerError::TimeLimit`] (checked every
    /// [`crate::prec::DEADLINE_CHECK_STEPS`] attempted steps).
    /// Not serialized (an instant of this process).
    #[serde(skip)]
    pub deadline: Deadline,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self {
            rtol: SIM_RTOL,
            atol: SIM_ATOL,
            max_steps: SIM_MAX_STEPS,
            phi_max: None,
            deadline: Deadline::none(),
        }
    }
}

impl SimOptions {
    /// Set both tolerances.
    pub fn with_tolerance(mut self, tol: f64) -> Self {
        self.rtol = tol;
        self.atol = tol;
        self
    }

    /// Set the time limit.
    pub fn with_deadline(mut self, deadline: Deadline) -> Self {
        self.deadline = deadline;
        self
    }

    /// Set the joint limit.
    pub fn with_phi_max(mut self, phi_max: f64) -> Self {
        self.phi_max = Some(phi_max);
        self
    }

    fn validate(&self) -> Result<OdeOptions, TrailerError> {
        for (name, v) in [("rtol", self.rtol), ("atol", self.atol)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(TrailerError::InvalidInput {
                    name,
                    value: v,
                    reason: "a tolerance must be finite and > 0",
                });
            }
        }
        if let Some(p) = self.phi_max
            && !(p.is_finite() && p >= 0.0)
        {
            return Err(TrailerError::InvalidInput {
                name: "phi_max",
                value: p,
                reason: "must be finite and >= 0",
            });
        }
        Ok(OdeOptions {
            rtol: self.rtol,
            atol: self.atol,
            max_steps: self.max_steps,
            deadline: self.deadline,
        })
    }
}

/// Work counters of a simulation.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct SimStats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Evaluations of the vector field.
    pub evals: usize,
}

impl From<OdeStats> for SimStats {
    fn from(s: OdeStats) -> Self {
        Self {
            steps: s.accepted,
            rejected: s.rejected,
            evals: s.evals,
        }
    }
}

/// A simulated path with dense output (4th-order Dormand–Prince
/// interpolant, error comparable to the tolerance).
#[derive(Debug, Clone)]
pub struct Trajectory {
    robot: TrailerRobot,
    start: TrailerPose,
    end: TrailerPose,
    t0: f64,
    t1: f64,
    dense: Dense,
    phi_violation: Option<f64>,
    stats: SimStats,
}

impl Trajectory {
    /// The robot that was simulated.
    pub fn robot(&self) -> &TrailerRobot {
        &self.robot
    }
    /// The start pose at `t₀`.
    pub fn start(&self) -> TrailerPose {
        self.start
    }
    /// The final pose at `t₁` (the integrator's node, not interpolated).
    pub fn end(&self) -> TrailerPose {
        self.end
    }
    /// The time interval `[t₀, t₁]`.
    pub fn span(&self) -> (f64, f64) {
        (self.t0, self.t1)
    }
    /// The first time with `|φ| > φ_max` (wrapped φ), if a limit was given
    /// and is violated.
    pub fn phi_violation(&self) -> Option<f64> {
        self.phi_violation
    }
    /// Work counters.
    pub fn stats(&self) -> SimStats {
        self.stats
    }
    /// Start times of the accepted steps (the integrator's nodes).
    pub fn step_times(&self) -> &[f64] {
        &self.dense.t
    }

    /// The pose at any `t ∈ [t₀, t₁]` from the dense output.
    ///
    /// # Errors
    /// [`TrailerError::TimeOutOfRange`] outside the interval (or NaN).
    pub fn pose_at(&self, t: f64) -> Result<TrailerPose, TrailerError> {
        if !(t >= self.t0 && t <= self.t1) {
            return Err(TrailerError::TimeOutOfRange {
                t,
                t0: self.t0,
                t1: self.t1,
            });
        }
        if self.dense.t.is_empty() {
            return Ok(self.start);
        }
        if t >= self.t1 {
            return Ok(self.end);
        }
        let k = self.dense.locate(t);
        let mut out = [0.0; 4];
        self.dense.eval_step(k, t, &mut out);
        Ok(TrailerPose::new(out[0], out[1], out[2], out[3]))
    }

    /// `n ≥ 2` poses at equally spaced times (including both ends).
    pub fn sample(&self, n: usize) -> Vec<(f64, TrailerPose)> {
        let n = n.max(2);
        (0..n)
            .map(|i| {
                let t = if i + 1 == n {
                    self.t1
                } else {
                    self.t0 + (self.t1 - self.t0) * i as f64 / (n - 1) as f64
                };
                // t is inside [t0, t1] by construction.
                (t, self.pose_at(t).unwrap_or(self.end))
            })
            .collect()
    }
}

fn control_checked<C: ControlLaw + ?Sized>(
    c: &C,
    k: usize,
    t: f64,
) -> Result<(f64, f64), TrailerError> {
    let (u1, u2) = c.control(k, t);
    if !(u1.is_finite() && u2.is_finite()) {
        return Err(TrailerError::NonFiniteControl { t, u1, u2 });
    }
    Ok((u1, u2))
}

fn check_controls<C: ControlLaw + ?Sized>(c: &C) -> Result<(), TrailerError> {
    if c.segments() == 0 {
        return Err(TrailerError::InvalidControlTable {
            reason: "a control law needs at least one segment",
            index: 0,
        });
    }
    for k in 0..c.segments() {
        let (a, b) = c.segment(k);
        if !(a.is_finite() && b.is_finite() && b >= a) {
            return Err(TrailerError::InvalidInput {
                name: "segment end",
                value: b,
                reason: "segments must be finite and ordered",
            });
        }
    }
    Ok(())
}

/// First crossing of `|wrap φ| = φ_max` inside step `k`, if any (sampled at
/// 8 points, then bisection to `CROSSING_TOL`).
fn first_crossing(d: &Dense, k: usize, phi_max: f64) -> Option<f64> {
    let g = |t: f64| {
        let mut out = [0.0; 4];
        d.eval_step(k, t, &mut out);
        wrap_angle(out[3]).abs() - phi_max
    };
    let (t0, h) = (d.t[k], d.h[k]);
    let mut prev = t0;
    const N: usize = 8;
    for j in 1..=N {
        let t = t0 + h * j as f64 / N as f64;
        if g(t) > 0.0 {
            let (mut a, mut b) = (prev, t);
            while b - a > CROSSING_TOL * (1.0 + b.abs()) {
                let m = 0.5 * (a + b);
                if g(m) > 0.0 { b = m } else { a = m }
            }
            return Some(b);
        }
        prev = t;
    }
    None
}

impl TrailerRobot {
    /// Simulate from `start` under `controls` with [`SimOptions::default`]
    /// (Dormand–Prince 5(4), `rtol = atol = 1e-12`).
    ///
    /// # Errors
    /// Non-finite start pose or control values, a malformed control law, or
    /// an integration failure.
    pub fn simulate<C: ControlLaw + ?Sized>(
        &self,
        start: TrailerPose,
        controls: &C,
    ) -> Result<Trajectory, TrailerError> {
        self.simulate_with(start, controls, &SimOptions::default())
    }

    /// Simulate with explicit options (tolerances, joint limit).
    ///
    /// The interval of every segment of `controls` is integrated
    /// separately, landing exactly on the segment ends.
    ///
    /// # Errors
    /// As [`TrailerRobot::simulate`], plus invalid options.
    pub fn simulate_with<C: ControlLaw + ?Sized>(
        &self,
        start: TrailerPose,
        controls: &C,
        opts: &SimOptions,
    ) -> Result<Trajectory, TrailerError> {
        start.validate()?;
        check_controls(controls)?;
        let o = opts.validate()?;
        let (t0, t1) = controls.span();
        let mut y = start.to_array();
        let mut dense = Dense::new(4);
        let mut work = Work::new(4);
        let mut stats = OdeStats::default();
        let mut h = 0.0;
        let mut violation = match opts.phi_max {
            Some(p) if wrap_angle(start.phi).abs() > p => Some(t0),
            _ => None,
        };
        let (lr, lt) = (self.l_r(), self.l_t());
        for k in 0..controls.segments() {
            let (a, b) = controls.segment(k);
            let mut f = |t: f64, q: &[f64], dq: &mut [f64]| {
                let (u1, u2) = control_checked(controls, k, t)?;
                let (s, c) = q[2].sin_cos();
                let (sp, cp) = q[3].sin_cos();
                dq[0] = u1 * c;
                dq[1] = u1 * s;
                dq[2] = u2;
                dq[3] = -u1 * sp / lt - u2 * (lr * cp / lt + 1.0);
                Ok(())
            };
            let on_step = |d: &Dense, idx: usize| {
                if violation.is_none()
                    && let Some(p) = opts.phi_max
                {
                    violation = first_crossing(d, idx, p);
                }
                Ok(false)
            };
            integrate(
                &mut f,
                a,
                b,
                &mut y,
                &mut h,
                &o,
                &mut work,
                Some(&mut dense),
                &mut stats,
                on_step,
            )?;
        }
        Ok(Trajectory {
            robot: *self,
            start,
            end: TrailerPose::new(y[0], y[1], y[2], y[3]),
            t0,
            t1,
            dense,
            phi_violation: violation,
            stats: stats.into(),
        })
    }

    /// Simulate together with the variational equations.
    ///
    /// For a control law `u(t; p)` with `P = n_params` parameters, `du_dp(k,
    /// t, d1, d2)` must write `∂u₁/∂p` into `d1` and `∂u₂/∂p` into `d2`
    /// (both of length `P`) on segment `k`. Integrated alongside `q`:
    ///
    /// ```text
    /// Φ̇ = A(t) Φ,  Φ(t₀) = I,              A = u₁ DX₁(q) + u₂ DX₂(q)
    /// Ṡ = A(t) S + X₁(q) ∂u₁/∂p + X₂(q) ∂u₂/∂p,   S(t₀) = 0
    /// ```
    ///
    /// so `Φ(t₁) = ∂q(t₁)/∂q(t₀)` and `S(t₁) = ∂q(t₁)/∂p`. The error control
    /// covers `q`, `Φ` and `S`.
    ///
    /// # Errors
    /// As [`TrailerRobot::simulate_with`]; the joint limit is ignored.
    pub fn simulate_with_sensitivity<C, G>(
        &self,
        start: TrailerPose,
        controls: &C,
        n_params: usize,
        du_dp: G,
        opts: &SimOptions,
    ) -> Result<Sensitivity, TrailerError>
    where
        C: ControlLaw + ?Sized,
        G: Fn(usize, f64, &mut [f64], &mut [f64]),
    {
        start.validate()?;
        check_controls(controls)?;
        let o = opts.validate()?;
        let np = n_params;
        let n = 4 + 16 + 4 * np;
        let mut y = vec![0.0; n];
        y[..4].copy_from_slice(&start.to_array());
        for i in 0..4 {
            y[4 + 5 * i] = 1.0;
        }
        let mut work = Work::new(n);
        let mut stats = OdeStats::default();
        let mut h = 0.0;
        let (lr, lt) = (self.l_r(), self.l_t());
        let mut g1 = vec![0.0; np];
        let mut g2 = vec![0.0; np];
        for k in 0..controls.segments() {
            let (a, b) = controls.segment(k);
            let mut f = |t: f64, s: &[f64], ds: &mut [f64]| {
                let (u1, u2) = control_checked(controls, k, t)?;
                let (st, ct) = s[2].sin_cos();
                let (sp, cp) = s[3].sin_cos();
                ds[0] = u1 * ct;
                ds[1] = u1 * st;
                ds[2] = u2;
                ds[3] = -u1 * sp / lt - u2 * (lr * cp / lt + 1.0);
                let a44 = (-u1 * cp + u2 * lr * sp) / lt;
                let x1 = [ct, st, 0.0, -sp / lt];
                let x2 = [0.0, 0.0, 1.0, -lr * cp / lt - 1.0];
                // Φ columns (4 of them), then S columns.
                for j in 0..4 + np {
                    let m = &s[4 + 4 * j..8 + 4 * j];
                    let (mt, mp) = (m[2], m[3]);
                    let out = &mut ds[4 + 4 * j..8 + 4 * j];
                    out[0] = -u1 * st * mt;
                    out[1] = u1 * ct * mt;
                    out[2] = 0.0;
                    out[3] = a44 * mp;
                }
                if np > 0 {
                    du_dp(k, t, &mut g1, &mut g2);
                    for j in 0..np {
                        let out = &mut ds[20 + 4 * j..24 + 4 * j];
                        for i in 0..4 {
                            out[i] += x1[i] * g1[j] + x2[i] * g2[j];
                        }
                    }
                }
                Ok(())
            };
            integrate(
                &mut f,
                a,
                b,
                &mut y,
                &mut h,
                &o,
                &mut work,
                None,
                &mut stats,
                |_, _| Ok(false),
            )?;
        }
        let phi = Matrix4::from_column_slice(&y[4..20]);
        let s = DMatrix::from_column_slice(4, np, &y[20..]);
        let end = TrailerPose::new(y[0], y[1], y[2], y[3]);
        // ∂q(t₁)/∂t₁ = q̇(t₁), with the control of the last segment.
        let last = controls.segments() - 1;
        let (u1, u2) = control_checked(controls, last, controls.segment(last).1)?;
        let d_end_d_time = self.velocity(&end, u1, u2);
        Ok(Sensitivity {
            end,
            d_end_d_start: phi,
            d_end_d_params: s,
            d_end_d_time,
            stats: stats.into(),
        })
    }
}

/// The end point of a simulation and its derivatives (for Newton steps).
#[derive(Debug, Clone, PartialEq)]
pub struct Sensitivity {
    /// `q(t₁)`.
    pub end: TrailerPose,
    /// `∂q(t₁)/∂q(t₀)` (the state-transition matrix `Φ(t₁)`).
    pub d_end_d_start: Matrix4<f64>,
    /// `∂q(t₁)/∂p`, 4 × `n_params`.
    pub d_end_d_params: DMatrix<f64>,
    /// `∂q(t₁)/∂t₁ = u₁X₁ + u₂X₂` at the end (extending the last segment).
    pub d_end_d_time: Vector4<f64>,
    /// Work counters.
    pub stats: SimStats,
}
