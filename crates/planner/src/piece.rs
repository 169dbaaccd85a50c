//! One piece of a plan: a (rotated, time-reversed, possibly dilated) Engel
//! geodesic applied to the true trailer system, and the concatenation of
//! pieces into one control law.
//!
//! ## Parametrization
//!
//! A unit-speed Engel geodesic `w(s) = (−sin θ_s, cos θ_s)`, `s ∈ [0, T]`,
//! with the pendulum `θ'' = −α sin θ`, `θ(0) = θ₀`, `θ'(0) = c`, is turned
//! round for the query (time reversal and sign, paper §4) and rotated by the
//! chart's angle `β` (`docs/math/trailer.md#the-corrected-privileged-chart`): `u(t) = R(β)(−w(T − t))`. Writing
//! `ψ(t) = θ_{T−t}`, this is again a pendulum, `ψ'' = −α sin ψ`, with
//! `ψ(0) = θ_T`, `ψ'(0) = −c_T`, and
//!
//! ```text
//! u(t) = (μ a₁, a₂),   a = R(β) (sin ψ(t), −cos ψ(t)),   t ∈ [0, T],
//! ```
//!
//! where `μ` is the dilation factor of a plan made for the lengths divided
//! by `μ` (paper eq. (sym); `μ = 1` otherwise). A piece is therefore the four
//! numbers `κ = (ψ₀, ω₀, α)` and `T` (plus the fixed `β`, `μ`), and these are
//! the unknowns of exact steering: changing `T` only moves the end time.
//! The sub-Riemannian cost of a piece with `μ = 1` is `T` (unit speed).

use hitch_core::Deadline;
use hitch_elliptic::Pendulum;
use hitch_elliptic::pendulum::Motion;
use hitch_engel::{Covector, Geodesic};
use hitch_trailer::{ControlLaw, SimOptions, TrailerPose, TrailerRobot};
use nalgebra::{Matrix4, Vector4};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

use crate::PlannerError;
use crate::extremal::{Extremal, NodeLaw};
use crate::prec::PENDULUM_FD_STEP;

/// One piece: the forward pendulum `κ = (ψ₀, ω₀, α)` driving the robot for
/// time `T`, rotated by `β`, dilated by `μ` (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Piece {
    /// Initial pendulum state and constant: `ψ(0) = κ.theta`,
    /// `ψ'(0) = κ.c`, `ψ'' = −κ.alpha sin ψ`.
    pub kappa: Covector,
    /// Duration `T ≥ 0` (the Engel length of the geodesic).
    pub length: f64,
    /// Frame rotation `β` of the chart (`tan β = c`, `docs/math/trailer.md#the-corrected-privileged-chart`; 0 for the
    /// paper's chart).
    pub beta: f64,
    /// Dilation factor `μ` applied to `u₁` (1: no dilation).
    pub mu: f64,
}

/// Pendulum state `(ψ(t), ψ'(t))` for `ψ'' = −α sin ψ`, any sign of `α`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PendulumEval {
    motion: Motion,
    shift: f64,
}

impl PendulumEval {
    pub(crate) fn new(k: Covector) -> Result<Self, PlannerError> {
        let (a, shift) = if k.alpha >= 0.0 {
            (k.alpha, 0.0)
        } else {
            (-k.alpha, PI)
        };
        let bad = |_| PlannerError::InvalidInput {
            name: "pendulum",
            value: k.alpha,
            reason: "pendulum data must be finite",
        };
        let motion = Pendulum::new(a)
            .map_err(bad)?
            .motion(k.theta + shift, k.c)
            .map_err(bad)?;
        Ok(Self { motion, shift })
    }

    #[inline]
    pub(crate) fn state(&self, t: f64) -> (f64, f64) {
        let (th, c) = self.motion.state_at(t);
        (th - self.shift, c)
    }
}

impl Piece {
    /// The piece that applies the Engel geodesic `g` (from 0 to the chart
    /// image of the start) reversed in time, rotated by `beta`, dilated by
    /// `mu`.
    ///
    /// # Errors
    /// Non-finite geodesic data.
    pub fn from_geodesic(g: &Geodesic, beta: f64, mu: f64) -> Result<Self, PlannerError> {
        let lambda = g.covector();
        let t = g.length();
        let (th, c) = PendulumEval::new(lambda)?.state(t);
        Ok(Self {
            kappa: Covector::new(th, -c, lambda.alpha),
            length: t,
            beta,
            mu,
        })
    }

    /// The same controls as `n ≥ 1` consecutive pieces of equal duration
    /// (each starts at the pendulum state where the previous one ends):
    /// more unknowns for exact steering at no change of the path.
    ///
    /// # Errors
    /// Non-finite data.
    pub fn split(&self, n: usize) -> Result<Vec<Piece>, PlannerError> {
        let n = n.max(1);
        let p = PendulumEval::new(self.kappa)?;
        let h = self.length / n as f64;
        Ok((0..n)
            .map(|i| {
                let (th, c) = p.state(h * i as f64);
                Piece {
                    kappa: Covector::new(th, c, self.kappa.alpha),
                    length: h,
                    ..*self
                }
            })
            .collect())
    }

    /// The controls of the piece: an evaluator (precomputes the pendulum
    /// motion).
    ///
    /// # Errors
    /// Non-finite data.
    pub fn law(&self) -> Result<PieceLaw, PlannerError> {
        if !(self.length.is_finite() && self.length >= 0.0) {
            return Err(PlannerError::InvalidInput {
                name: "piece length",
                value: self.length,
                reason: "must be finite and >= 0",
            });
        }
        Ok(PieceLaw {
            p: PendulumEval::new(self.kappa)?,
            cb: self.beta.cos(),
            sb: self.beta.sin(),
            mu: self.mu,
            t1: self.length,
        })
    }

    /// Cost `∫ √(u₁² + a² u₂²) dt` of the piece (`a = 1`: the
    /// sub-Riemannian length; for `μ = 1, a = 1` exactly `T`).
    pub fn weighted_cost(&self, a: f64) -> f64 {
        #[allow(clippy::float_cmp)] // the unweighted case, exactly
        if self.mu == 1.0 && a == 1.0 {
            return self.length;
        }
        match self.law() {
            Ok(l) => hitch_trailer::control::weighted_length(&l, a).unwrap_or(f64::NAN),
            Err(_) => f64::NAN,
        }
    }
}

/// The control law of one [`Piece`] on `[0, T]`.
#[derive(Debug, Clone, Copy)]
pub struct PieceLaw {
    p: PendulumEval,
    cb: f64,
    sb: f64,
    mu: f64,
    t1: f64,
}

impl PieceLaw {
    #[inline]
    fn u_of_psi(&self, psi: f64) -> (f64, f64) {
        let (s, c) = psi.sin_cos();
        let (a1, a2) = (s, -c);
        (
            self.mu * (self.cb * a1 - self.sb * a2),
            self.sb * a1 + self.cb * a2,
        )
    }
    /// `u(t)`.
    #[inline]
    pub fn u(&self, t: f64) -> (f64, f64) {
        self.u_of_psi(self.p.state(t).0)
    }
}

impl ControlLaw for PieceLaw {
    fn segments(&self) -> usize {
        1
    }
    fn segment(&self, _k: usize) -> (f64, f64) {
        (0.0, self.t1)
    }
    fn control(&self, _k: usize, t: f64) -> (f64, f64) {
        self.u(t)
    }
}

/// Several pieces one after the other: segment `k` is piece `k`, shifted to
/// start where piece `k − 1` ends.
#[derive(Debug, Clone)]
pub struct PlanLaw {
    laws: Vec<PieceLaw>,
    knots: Vec<f64>,
    /// A normal extremal instead of pieces: its node law on `[0, 1]` and
    /// its length `L` (the law runs it at unit speed on `[0, L]`).
    ext: Option<(NodeLaw, f64)>,
}

impl PlanLaw {
    /// The concatenation of `pieces` (empty pieces are kept as zero-length
    /// segments).
    ///
    /// # Errors
    /// Non-finite piece data, or no pieces.
    pub fn new(pieces: &[Piece]) -> Result<Self, PlannerError> {
        if pieces.is_empty() {
            return Err(PlannerError::InvalidInput {
                name: "pieces",
                value: 0.0,
                reason: "a plan needs at least one piece",
            });
        }
        let mut knots = vec![0.0];
        let mut laws = Vec::with_capacity(pieces.len());
        for p in pieces {
            laws.push(p.law()?);
            knots.push(knots[knots.len() - 1] + p.length);
        }
        Ok(Self {
            laws,
            knots,
            ext: None,
        })
    }

    /// The extremal `e` at unit speed on `[0, L]`:
    /// `u(t) = u_e(t/L)/L`.
    ///
    /// # Errors
    /// A non-finite or non-positive length.
    pub fn extremal(e: &Extremal) -> Result<Self, PlannerError> {
        if !(e.cost.is_finite() && e.cost > 0.0) {
            return Err(PlannerError::InvalidInput {
                name: "extremal length",
                value: e.cost,
                reason: "must be finite and > 0",
            });
        }
        Ok(Self {
            laws: vec![],
            knots: vec![0.0, e.cost],
            ext: Some((NodeLaw::of(e), e.cost)),
        })
    }
    /// Start times of the pieces and the total duration (`n + 1` knots).
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }
}

impl ControlLaw for PlanLaw {
    fn segments(&self) -> usize {
        self.knots.len() - 1
    }
    fn segment(&self, k: usize) -> (f64, f64) {
        (self.knots[k], self.knots[k + 1])
    }
    fn control(&self, k: usize, t: f64) -> (f64, f64) {
        if let Some((n, l)) = &self.ext {
            let (a, b) = n.control(0, t / l);
            return (a / l, b / l);
        }
        self.laws[k].u(t - self.knots[k])
    }
}

/// End pose of one piece from `start` (tolerance `tol`).
pub fn piece_end(
    robot: &TrailerRobot,
    start: TrailerPose,
    piece: &Piece,
    tol: f64,
) -> Result<TrailerPose, PlannerError> {
    piece_end_until(robot, start, piece, tol, Deadline::none())
}

/// [`piece_end`] stopped by `deadline` ([`SimOptions::deadline`]:
/// [`PlannerError::TimeLimit`] once it has passed).
pub(crate) fn piece_end_until(
    robot: &TrailerRobot,
    start: TrailerPose,
    piece: &Piece,
    tol: f64,
    deadline: Deadline,
) -> Result<TrailerPose, PlannerError> {
    if piece.length == 0.0 {
        return Ok(start);
    }
    let law = piece.law()?;
    let o = SimOptions::default()
        .with_tolerance(tol)
        .with_deadline(deadline);
    Ok(robot.simulate_with(start, &law, &o)?.end())
}

/// End pose of a chain of pieces from `start`.
pub fn chain_end(
    robot: &TrailerRobot,
    start: TrailerPose,
    pieces: &[Piece],
    tol: f64,
) -> Result<TrailerPose, PlannerError> {
    chain_end_until(robot, start, pieces, tol, Deadline::none())
}

/// [`chain_end`] stopped by `deadline` (as [`piece_end_until`]).
pub(crate) fn chain_end_until(
    robot: &TrailerRobot,
    start: TrailerPose,
    pieces: &[Piece],
    tol: f64,
    deadline: Deadline,
) -> Result<TrailerPose, PlannerError> {
    let mut q = start;
    for p in pieces {
        q = piece_end_until(robot, q, p, tol, deadline)?;
    }
    Ok(q)
}

/// End pose of one piece with `Φ = ∂q(T)/∂q(0)` and `S = ∂q(T)/∂(ψ₀, ω₀, α, T)`.
pub(crate) fn piece_sensitivity(
    robot: &TrailerRobot,
    start: TrailerPose,
    piece: &Piece,
    tol: f64,
) -> Result<(TrailerPose, Matrix4<f64>, Matrix4<f64>), PlannerError> {
    let law = piece.law()?;
    let h = PENDULUM_FD_STEP;
    let k = piece.kappa;
    // ψ(t) at perturbed initial data, for central differences.
    let mut pert = Vec::with_capacity(6);
    for j in 0..3 {
        for s in [1.0, -1.0] {
            let mut kk = k;
            match j {
                0 => kk.theta += s * h,
                1 => kk.c += s * h,
                _ => kk.alpha += s * h,
            }
            pert.push(PendulumEval::new(kk)?);
        }
    }
    let (cb, sb, mu) = (piece.beta.cos(), piece.beta.sin(), piece.mu);
    let du = |_k: usize, t: f64, d1: &mut [f64], d2: &mut [f64]| {
        let psi = law.p.state(t).0;
        let (s, c) = psi.sin_cos();
        // ∂a/∂ψ = R(β)(cos ψ, sin ψ).
        let (g1, g2) = (mu * (cb * c - sb * s), sb * c + cb * s);
        for j in 0..3 {
            let dpsi = (pert[2 * j].state(t).0 - pert[2 * j + 1].state(t).0) / (2.0 * h);
            d1[j] = g1 * dpsi;
            d2[j] = g2 * dpsi;
        }
    };
    let o = SimOptions::default().with_tolerance(tol);
    let sens = robot.simulate_with_sensitivity(start, &law, 3, du, &o)?;
    let mut s = Matrix4::zeros();
    for j in 0..3 {
        for i in 0..4 {
            s[(i, j)] = sens.d_end_d_params[(i, j)];
        }
    }
    s.set_column(3, &sens.d_end_d_time);
    Ok((sens.end, sens.d_end_d_start, s))
}

/// Max-norm end error with the angles compared mod 2π: `a.error_to(b)`
/// ([`TrailerPose::error_to`]; kept as a free function for existing
/// callers).
pub fn pose_error(a: &TrailerPose, b: &TrailerPose) -> f64 {
    a.error_to(b)
}

/// `a − b` with the angle differences wrapped to `(−π, π]`.
pub(crate) fn residual(a: &TrailerPose, b: &TrailerPose) -> Vector4<f64> {
    a.difference(b)
}
