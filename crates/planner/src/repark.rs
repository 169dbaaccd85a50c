//! Reparking (paper §5.1): `x = y = θ = 0` at both ends, only the trailer
//! angle changes, `φ₀ → φ₁`.
//!
//! The Engel end point is `q̃₁ = (0, 0, 0, v₁)` with
//! `v₁ = l_t³(φ₁ − φ₀)/(l_t + l_r cos φ₁)` (paper eq. (v), frame at the goal;
//! the corrected chart gives `v₁ cos β`, `docs/math/trailer.md#the-corrected-privileged-chart`). Its minimizers are the
//! figure-eight family (paper (cont1)–(cont2), `docs/math/trailer.md#reparking-the-figure-eight-family`)
//!
//! ```text
//! û₁(t) = sgn σ · 2k₀ sn(|σ|(ϕ + t_cut − t)) dn(|σ|(ϕ + t_cut − t)),
//! û₂(t) = −sgn σ · (2 dn²(|σ|(ϕ + t_cut − t)) − 1),
//! σ = ∛(8E(k₀)/(3v₁)),  t_cut = 4K(k₀)/|σ|,  ϕ ∈ [0, t_cut),
//! ```
//!
//! with `k₀ = 0.9089…` the root of `2E(k) = K(k)`. On the true system the
//! robot returns to `(0, 0, 0)` for every phase `ϕ` and the trailer ends at
//! a phase-dependent `φ̃₁(ϕ)`; a 1-D search over `ϕ` (a grid of
//! `PHASE_GRID` phases, then bisection on every sign change of
//! `φ̃₁ − φ₁`) finds the best phase. Where `φ̃₁ − φ₁` has a root, the
//! reparking is exact up to the bisection and integration tolerances.
//!
//! The dilation trick (§5.1, Fig. reparking3): the plan for the weight `α`
//! of `∫√(u₁² + α²u₂²)` is made for the lengths divided by `α` and its
//! controls are mapped back by `δ_α`, `(u₁, u₂) ↦ (αu₁, u₂)`.
//!
//! In this crate the figure-eight is a [`Piece`]: `(cont1)–(cont2)` is the
//! forward pendulum with `α = sgn σ · σ²` started at the state of argument
//! `u₀ = |σ|(ϕ + t_cut)` run backwards (tested against the formula).

use hitch_elliptic::Parameter;
use hitch_engel::Covector;
use hitch_trailer::coords::{Coords, EngelChart};
use hitch_trailer::symmetry::Dilation;
use hitch_trailer::{TrailerPose, TrailerRobot};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

use crate::PlannerError;
use crate::piece::{Piece, piece_end, pose_error};
use crate::prec::{PHASE_TOL, SIM_TOL};
use crate::step::{chart_beta, check_mu, map_singular};

/// Phases of the grid of the 1-D search.
pub(crate) const PHASE_GRID: usize = 96;

/// The figure-eight data of a target `(0, 0, 0, v₁)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FigureEight {
    /// `σ = ∛(8E(k₀)/(3v₁))` (real cube root, sign of `v₁`).
    pub sigma: f64,
    /// `k₀`, the root of `2E(k) = K(k)` (modulus).
    pub k0: f64,
    /// `m_c = 1 − k₀²` (computed without cancellation).
    pub mc0: f64,
    /// `K(k₀)`.
    pub big_k: f64,
    /// `t_cut = 4K(k₀)/|σ|`, the length of every member.
    pub t_cut: f64,
}

impl FigureEight {
    /// The family ending at `(0, 0, 0, v₁)`, `v₁ ≠ 0`.
    ///
    /// # Errors
    /// `v₁` zero or not finite.
    pub fn new(v1: f64) -> Result<Self, PlannerError> {
        if !(v1.is_finite() && v1 != 0.0) {
            return Err(PlannerError::InvalidInput {
                name: "v1",
                value: v1,
                reason: "the reparking target must be finite and non-zero",
            });
        }
        let (k0, mc0) = hitch_engel::k0();
        let par = Parameter::from_mc(mc0).map_err(|_| PlannerError::InvalidInput {
            name: "m_c(k0)",
            value: mc0,
            reason: "invalid elliptic parameter",
        })?;
        let big_k = par.complete_k();
        let big_e = par.complete_e();
        let sigma = (8.0 * big_e / (3.0 * v1)).cbrt();
        Ok(Self {
            sigma,
            k0,
            mc0,
            big_k,
            t_cut: 4.0 * big_k / sigma.abs(),
        })
    }

    fn sn_cn_dn(&self, u: f64) -> (f64, f64, f64) {
        hitch_elliptic::jacobi_sn_cn_dn_mc(u, self.mc0)
    }

    /// The paper's controls (cont1)–(cont2) at time `t` for the phase `ϕ`.
    pub fn controls(&self, phase: f64, t: f64) -> (f64, f64) {
        let (sg, sa) = (self.sigma.signum(), self.sigma.abs());
        let (sn, _cn, dn) = self.sn_cn_dn(sa * (phase + self.t_cut - t));
        (sg * 2.0 * self.k0 * sn * dn, -sg * (2.0 * dn * dn - 1.0))
    }

    /// The member of phase `ϕ` as a [`Piece`] (rotated by `β`, dilated by `μ`).
    pub fn piece(&self, phase: f64, beta: f64, mu: f64) -> Piece {
        let (sg, sa) = (self.sigma.signum(), self.sigma.abs());
        let u0 = sa * (phase + self.t_cut);
        let (sn, cn, dn) = self.sn_cn_dn(u0);
        let psi = 2.0 * (self.k0 * sn).atan2(dn);
        let omega = -2.0 * self.k0 * sa * cn;
        let (psi, alpha) = if sg > 0.0 {
            (psi, sa * sa)
        } else {
            (psi + PI, -sa * sa)
        };
        Piece {
            kappa: Covector::new(psi, omega, alpha),
            length: self.t_cut,
            beta,
            mu,
        }
    }
}

/// The result of a reparking search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Reparking {
    /// The figure-eight family used.
    pub family: FigureEight,
    /// The best phase `ϕ̂`.
    pub phase: f64,
    /// The controls.
    pub piece: Piece,
    /// The reached pose.
    pub reached: TrailerPose,
    /// `ε` (max-norm over the pose, angles mod 2π).
    pub error: f64,
    /// `∫√(u₁² + u₂²)`.
    pub cost: f64,
    /// `∫√(u₁² + α²u₂²)` with the weight of the search.
    pub weighted_cost: f64,
    /// The weight `α` (dilation `μ = α`).
    pub alpha: f64,
}

/// The figure-eight pieces at `n` equally spaced phases `ϕ_i = i·t_cut/n`
/// (the same chart and dilation as [`repark`]); starts for the optimal
/// refinement of a reparking.
///
/// # Errors
/// As [`repark`].
pub fn figure_eight_pieces(
    robot: &TrailerRobot,
    phi0: f64,
    phi1: f64,
    coords: Coords,
    alpha: f64,
    n: usize,
) -> Result<Vec<Piece>, PlannerError> {
    check_mu(alpha)?;
    let q0 = TrailerPose::new(0.0, 0.0, 0.0, phi0);
    let q1 = TrailerPose::new(0.0, 0.0, 0.0, phi1);
    let d = Dilation::new(1.0 / alpha)?;
    let r = d.apply_robot(robot)?;
    let chart = EngelChart::new(&r, &q1, coords).map_err(|e| map_singular(robot, phi1, e))?;
    let v1 = chart.to_engel(&q0)?[3];
    let fam = FigureEight::new(v1)?;
    let beta = chart_beta(&chart);
    Ok((0..n.max(1))
        .map(|i| fam.piece(fam.t_cut * i as f64 / n.max(1) as f64, beta, alpha))
        .collect())
}

/// The paper's reparking by the figure-eight family and a 1-D phase search
/// (module doc), in the chart `coords`, for the weight `alpha`
/// (`1`: the sub-Riemannian length).
///
/// # Errors
/// Non-finite or singular input (`l_t + l_r cos φ₁ = 0`), `φ₀ = φ₁`.
pub fn repark(
    robot: &TrailerRobot,
    phi0: f64,
    phi1: f64,
    coords: Coords,
    alpha: f64,
) -> Result<Reparking, PlannerError> {
    crate::par::warm_up();
    check_mu(alpha)?;
    for (name, v) in [("phi0", phi0), ("phi1", phi1)] {
        if !v.is_finite() {
            return Err(PlannerError::InvalidInput {
                name,
                value: v,
                reason: "must be finite",
            });
        }
    }
    let q0 = TrailerPose::new(0.0, 0.0, 0.0, phi0);
    let q1 = TrailerPose::new(0.0, 0.0, 0.0, phi1);
    let d = Dilation::new(1.0 / alpha)?;
    let r = d.apply_robot(robot)?;
    let chart = EngelChart::new(&r, &q1, coords).map_err(|e| map_singular(robot, phi1, e))?;
    let v1 = chart.to_engel(&q0)?[3];
    let fam = FigureEight::new(v1)?;
    let beta = chart_beta(&chart);
    let g = |phase: f64| -> Result<(f64, Piece, TrailerPose), PlannerError> {
        let p = fam.piece(phase, beta, alpha);
        let e = piece_end(robot, q0, &p, SIM_TOL)?;
        Ok((hitch_trailer::wrap_angle(e.phi - phi1), p, e))
    };
    let grid: Vec<f64> = (0..=PHASE_GRID)
        .map(|i| fam.t_cut * i as f64 / PHASE_GRID as f64)
        .collect();
    let vals = crate::par::par_map(&grid, |&s| g(s).map(|v| v.0))
        .into_iter()
        .collect::<Result<Vec<f64>, _>>()?;
    let mut best_phase = grid[0];
    let mut best = f64::INFINITY;
    for (s, v) in grid.iter().zip(&vals) {
        if v.abs() < best {
            best = v.abs();
            best_phase = *s;
        }
    }
    // Bisection on sign changes (not on jumps of the wrapped angle).
    let brackets: Vec<(f64, f64, f64)> = (0..PHASE_GRID)
        .filter(|&i| vals[i].signum() != vals[i + 1].signum() && (vals[i] - vals[i + 1]).abs() < PI)
        .map(|i| (grid[i], grid[i + 1], vals[i]))
        .collect();
    let roots = crate::par::par_map(&brackets, |&(mut a, mut b, ga)| {
        while b - a > PHASE_TOL * (1.0 + b.abs()) {
            let m = 0.5 * (a + b);
            let gm = g(m)?.0;
            if gm == 0.0 {
                return Ok(m);
            }
            if gm.signum() == ga.signum() {
                a = m;
            } else {
                b = m;
            }
        }
        Ok(0.5 * (a + b))
    })
    .into_iter()
    .collect::<Result<Vec<f64>, PlannerError>>()?;
    let mut cands = vec![best_phase];
    cands.extend(roots);
    let evals = crate::par::par_map(&cands, |&s| {
        g(s).map(|(_, p, e)| (s, p, e, pose_error(&e, &q1)))
    })
    .into_iter()
    .collect::<Result<Vec<_>, _>>()?;
    // Best by (error, cost = t_cut (equal for all phases), index).
    let mut bi = 0;
    for (i, c) in evals.iter().enumerate() {
        if c.3 < evals[bi].3 {
            bi = i;
        }
    }
    let (phase, piece, reached, error) = evals[bi];
    Ok(Reparking {
        family: fam,
        phase,
        piece,
        reached,
        error,
        cost: piece.weighted_cost(1.0),
        weighted_cost: piece.weighted_cost(alpha),
        alpha,
    })
}
