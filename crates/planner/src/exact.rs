//! Exact steering: Levenberg–Marquardt on the true system over the
//! parameters `(ψ₀, ω₀, α, T)` of every piece (see [`crate::piece`]).
//!
//! With pieces `1…n`, piece `i` from `q_{i−1}` to `q_i`, the end-point
//! Jacobian is assembled from the variational equations of each piece
//! (`Φ_i = ∂q_i/∂q_{i−1}`, `S_i = ∂q_i/∂p_i`, from
//! `TrailerRobot::simulate_with_sensitivity`; the derivatives of the
//! pendulum controls by central differences, step
//! [`crate::prec::PENDULUM_FD_STEP`]):
//!
//! ```text
//! ∂q_n/∂p_i = Φ_n ⋯ Φ_{i+1} S_i,     J = [∂q_n/∂p_1 … ∂q_n/∂p_n]   (4 × 4n)
//! ```
//!
//! and the step is the minimum-norm damped Gauss–Newton step
//! `δ = −D⁻¹Jᵀ(J D⁻¹ Jᵀ + λ I)⁻¹ r` (`D` the column norms, `r` the end
//! residual with wrapped angles), `λ` adapted by acceptance (Marquardt).
//! For one piece and `λ → 0` this is Newton's method. Iterations use
//! Jacobians at [`crate::prec::JAC_TOL`]; the residual that decides
//! convergence is always recomputed at [`crate::prec::SIM_TOL`].
//!
//! ## Steady arcs (abnormal curves)
//!
//! A query whose two states lie on one circular arc (or segment) of
//! curvature `κ` with the joint at its rest angle `φ*(κ)` (where
//! `(X₁ + κX₂)_φ = 0`) is joined by the constant control `u ∝ (1, κ)`: a
//! steady motion, an abnormal curve of the trailer distribution. There the
//! end-point map is singular (its differential has rank 3 for every family
//! of control variations), so Newton from the nilpotent step, which starts
//! next to it (1.1e-7 from the end of a 0.2 m arc), only crawls: the
//! smallest singular value of the Jacobian of one 0.2 m piece at `κ = 0.25`
//! (`l_r = 1, l_t = 4`) is 2e-8 against 7e-4 for the next one, and the
//! damped steps stall at ε ≈ 7e-8 (the short-arc bug: 2e-9 … 1.7e-6 on
//! 0.05–0.5 m pieces). When Newton stops
//! above [`NEWTON_TOL`] and the constant control along the arc through the
//! two states ends within [`ARC_GATE`] of the goal (RK4 model; general
//! queries skip this), [`refine`] therefore also tries
//! 1. that constant control (`steady_arc`: exact on a steady arc, to the
//!    simulator's 1e-12), followed by Newton; its cost is the arc's
//!    sub-Riemannian length `|s|√(1 + κ²)` (`μ = 1`);
//! 2. if still above, the arc followed by the nilpotent step from its end
//!    to the goal (a small figure-eight for a goal whose joint angle is off
//!    its rest angle), refined together in all phases;
//!
//! and keeps the best. Measured (`cargo run --release -p hitch-planner
//! --example short_arcs` with `OFFSETS=0,1e-8,1e-6,1e-4`; 4 robots,
//! `|κ| ≤ 0.25`, pieces 0.01–1 m, both gears and turns, the 3-piece
//! nilpotent start of hitch-world's `quick_steer`): exact arcs 280/280 reach
//! `ε ≤ 1e-9` (before: 208/280), goal joint angle off by 1e-8: 280/280
//! (208); off by 1e-6 and 1e-4: 149 and 150 of 280 (121 and 133)
//! (Newton still crawls next to the abnormal curve; the whole exact
//! steering of [`crate::plan()`] reaches all 840 of them, in 1–250 ms).
//! Refining only the correction from the arc's end (the arc kept) does not
//! help either (tried: the same counts): that query is a pure change of
//! `φ`, whose figure-eight geodesic ends at its cut time (the one-parameter
//! family of the reparking phase, [`crate::repark`]), so its Jacobian is
//! nearly singular too (the residual stays at ≈ 3.5e-9 for `Δφ = 1e-6`).

use hitch_engel::Covector;
use hitch_trailer::coords::Coords;
use hitch_trailer::{TrailerPose, TrailerRobot};
use nalgebra::{DMatrix, DVector, Matrix4, Vector4};
use std::f64::consts::PI;

use crate::PlannerError;
use crate::piece::{Piece, chain_end, piece_end, piece_sensitivity, pose_error, residual};
use crate::prec::{JAC_TOL, MAX_NEWTON_ITERATIONS, NEWTON_TOL, SIM_TOL};

/// Outcome of a refinement.
#[derive(Debug, Clone, PartialEq)]
pub struct Refined {
    /// The refined pieces.
    pub pieces: Vec<Piece>,
    /// End pose (simulated at [`SIM_TOL`]).
    pub reached: TrailerPose,
    /// End error (max-norm, angles mod 2π).
    pub error: f64,
    /// Iterations used.
    pub iterations: usize,
    /// The poses between the pieces (ends of pieces `1…n−1`), from the
    /// same [`SIM_TOL`] simulation as `reached`.
    pub via: Vec<TrailerPose>,
}

/// Use the RK4 Jacobian of [`crate::fast`] (else the adaptive variational
/// equations with finite-difference control derivatives).
const FAST_JACOBIAN: bool = true;

fn params(p: &Piece) -> [f64; 4] {
    [p.kappa.theta, p.kappa.c, p.kappa.alpha, p.length]
}

fn with_params(p: &Piece, x: &[f64]) -> Piece {
    let mut q = *p;
    q.kappa.theta = x[0];
    q.kappa.c = x[1];
    q.kappa.alpha = x[2];
    q.length = x[3].max(0.0);
    q
}

/// End pose and Jacobian (4 × 4n) of a chain.
fn jacobian(
    robot: &TrailerRobot,
    start: TrailerPose,
    pieces: &[Piece],
) -> Result<(TrailerPose, DMatrix<f64>), PlannerError> {
    let n = pieces.len();
    let mut q = start;
    let mut phis = Vec::with_capacity(n);
    let mut ss = Vec::with_capacity(n);
    for p in pieces {
        if p.length == 0.0 {
            // A collapsed piece: only its length acts (velocity at q).
            let law = p.law()?;
            let (u1, u2) = law.u(0.0);
            let mut s = Matrix4::zeros();
            s.set_column(3, &robot.velocity(&q, u1, u2));
            phis.push(Matrix4::identity());
            ss.push(s);
            continue;
        }
        let (e, phi, s) = if FAST_JACOBIAN {
            crate::fast::piece_sensitivity_rk4(robot, q, p)
        } else {
            piece_sensitivity(robot, q, p, JAC_TOL)?
        };
        q = e;
        phis.push(phi);
        ss.push(s);
    }
    let mut j = DMatrix::zeros(4, 4 * n);
    let mut acc = Matrix4::<f64>::identity();
    for i in (0..n).rev() {
        let block: Matrix4<f64> = acc * ss[i];
        j.view_mut((0, 4 * i), (4, 4)).copy_from(&block);
        acc *= phis[i];
    }
    Ok((q, j))
}

/// Refine `pieces` from `start` so that the chain ends at `goal`
/// (Levenberg–Marquardt, module doc). Returns the best iterate even when it
/// does not converge (its `error` tells).
///
/// Two phases: on a fixed-step RK4 model with variational equations (cheap, ≈ 1e-4
/// accurate) down to [`FAST_PHASE_TOL`], then on the adaptive simulator at
/// [`SIM_TOL`] down to [`NEWTON_TOL`], reusing RK4 Jacobians (chord steps).
///
/// # Errors
/// Simulation failures of the initial chain.
pub fn refine(
    robot: &TrailerRobot,
    start: TrailerPose,
    goal: TrailerPose,
    pieces: &[Piece],
) -> Result<Refined, PlannerError> {
    // Phase 1: the RK4 model.
    let fast_end = |p: &[Piece]| -> Result<TrailerPose, PlannerError> {
        let e = crate::fast::chain_end_rk4(robot, start, p);
        if e.to_array().iter().all(|v| v.is_finite()) {
            Ok(e)
        } else {
            Err(PlannerError::InvalidInput {
                name: "rk4 end",
                value: f64::NAN,
                reason: "non-finite",
            })
        }
    };
    // Phase 2a: the adaptive simulator at the cheaper NEWTON_SIM_TOL down
    // to 100 × NEWTON_TOL.
    let mid_end = |p: &[Piece]| chain_end(robot, start, p, NEWTON_SIM_TOL);
    // Phase 2b: at SIM_TOL (every reported error), recording the via poses
    // of every evaluation (the accepted one is looked up at the end).
    let seen: std::cell::RefCell<Vec<(Vec<Piece>, Vec<TrailerPose>)>> = Default::default();
    let acc_end = |p: &[Piece]| -> Result<TrailerPose, PlannerError> {
        let mut q = start;
        let mut via = Vec::with_capacity(p.len().saturating_sub(1));
        for (i, pc) in p.iter().enumerate() {
            q = piece_end(robot, q, pc, SIM_TOL)?;
            if i + 1 < p.len() {
                via.push(q);
            }
        }
        seen.borrow_mut().push((p.to_vec(), via));
        Ok(q)
    };
    let phases = |cur: Vec<Piece>| -> Result<Chain, PlannerError> {
        let (c1, _, i1) = lm(
            robot,
            start,
            goal,
            cur,
            FAST_PHASE_TOL,
            MAX_NEWTON_ITERATIONS,
            &fast_end,
        )?;
        let (c2, _, i2) = lm(robot, start, goal, c1, 100.0 * NEWTON_TOL, 12, &mid_end)?;
        let (c3, end, i3) = lm(robot, start, goal, c2, NEWTON_TOL, 12, &acc_end)?;
        Ok((c3, end, i1 + i2 + i3))
    };
    let mut best = phases(pieces.to_vec())?;
    if pose_error(&best.1, &goal) > NEWTON_TOL
        && let Some(t) = pieces.first()
        && let Some(arc) = steady_arc(start, goal, t, pieces.len())
        && pose_error(&crate::fast::chain_end_rk4(robot, start, &arc), &goal) <= ARC_GATE
    {
        // Newton stalls next to an abnormal curve (module doc): try the
        // constant control along the arc, then Newton from it. Failing
        // simulations of these extra starts keep the best iterate.
        keep(
            &mut best,
            &goal,
            lm(robot, start, goal, arc.clone(), NEWTON_TOL, 12, &acc_end),
        );
        // Off the arc (a goal joint angle off its rest angle): the arc,
        // then the nilpotent step from its end to the goal (a small
        // figure-eight), refined together.
        if pose_error(&best.1, &goal) > NEWTON_TOL
            && let Ok(e) = chain_end(robot, start, &arc, SIM_TOL)
            && let Ok(corr) =
                crate::step::nilpotent_piece(robot, &e, &goal, Coords::Privileged, t.mu)
            && let Ok(corr) = corr.split(2)
        {
            keep(&mut best, &goal, phases([arc, corr].concat()));
        }
    }
    let (c3, end, iterations) = best;
    let via = seen
        .into_inner()
        .into_iter()
        .rev()
        .find(|(p, _)| *p == c3)
        .map(|(_, v)| v)
        .unwrap_or_default();
    Ok(Refined {
        error: pose_error(&end, &goal),
        pieces: c3,
        reached: end,
        iterations,
        via,
    })
}

/// The constant control from `start` along the circular arc (or segment)
/// through `start` and `goal`, as `n` pieces with the chart rotation `β`
/// and dilation `μ` of `template` (`α = 0`, `ψ'(0) = 0`: `ψ` constant).
///
/// The arc of the unicycle part: with `Δθ = θ₁ − θ₀` wrapped to
/// `(−π, π]`, the chord `d = (x₁ − x₀, y₁ − y₀)` and the mid heading
/// `m = θ₀ + Δθ/2`, the signed arc length is
/// `s = ⟨d, (cos m, sin m)⟩ · (Δθ/2)/sin(Δθ/2)`, and the controls
/// `(u₁, u₂) = (s, Δθ)/T` over `T = |(s/μ, Δθ)|` (unit speed in the
/// dilated metric). On a steady arc (`φ` at its rest angle `φ*(κ)`, the
/// abnormal curves of the trailer system, where the end-point map is
/// singular and Newton converges slowly) this is the exact solution;
/// elsewhere it is only a start. `None` for degenerate data (`T = 0`, a
/// non-finite value, `|Δθ| ≥ π`).
fn steady_arc(
    start: TrailerPose,
    goal: TrailerPose,
    template: &Piece,
    n: usize,
) -> Option<Vec<Piece>> {
    let dth = hitch_trailer::wrap_angle(goal.theta - start.theta);
    let (dx, dy) = (goal.x - start.x, goal.y - start.y);
    let h = 0.5 * dth;
    let (sm, cm) = (start.theta + h).sin_cos();
    let sinc = if h.abs() < 1e-8 { 1.0 } else { h.sin() / h };
    let s = (dx * cm + dy * sm) / sinc;
    let mu = template.mu;
    let t = (s / mu).hypot(dth);
    if !(t.is_finite() && t > 0.0 && mu.is_finite() && mu > 0.0 && dth.abs() < PI) {
        return None;
    }
    // u = (μ a₁', a₂') with a' = R(β)(sin ψ, −cos ψ) (crate::piece):
    // (sin ψ, −cos ψ) = R(−β)(u₁/μ, u₂), a unit vector.
    let (a1, a2) = (s / mu / t, dth / t);
    let (sb, cb) = template.beta.sin_cos();
    let (b1, b2) = (cb * a1 + sb * a2, -sb * a1 + cb * a2);
    let psi = b1.atan2(-b2);
    let one = Piece {
        kappa: Covector::new(psi, 0.0, 0.0),
        length: t,
        ..*template
    };
    one.split(n).ok()
}

/// The steady-arc starts of [`refine`] are tried only when the constant
/// control along the arc ends this close to the goal (max-norm, by the RK4
/// model): on or next to a steady arc, not for general queries.
pub const ARC_GATE: f64 = 1e-3;

type Chain = (Vec<Piece>, TrailerPose, usize);

/// Keep `r` in `best` if it ends closer to `goal` (iterations add up).
fn keep(best: &mut Chain, goal: &TrailerPose, r: Result<Chain, PlannerError>) {
    if let Ok((c, e, i)) = r {
        let n = best.2 + i;
        if pose_error(&e, goal) < pose_error(&best.1, goal) {
            *best = (c, e, n);
        } else {
            best.2 = n;
        }
    }
}

/// Tolerance of the simulations of phase 2a (the reported error always
/// comes from a simulation at [`SIM_TOL`]).
pub const NEWTON_SIM_TOL: f64 = 1e-10;

/// The RK4 phase stops at this end error (max-norm).
pub const FAST_PHASE_TOL: f64 = 1e-5;

type EndFn<'a> = dyn Fn(&[Piece]) -> Result<TrailerPose, PlannerError> + 'a;

/// Levenberg–Marquardt on the end map `end_of`, Jacobians by RK4.
fn lm(
    robot: &TrailerRobot,
    start: TrailerPose,
    goal: TrailerPose,
    mut cur: Vec<Piece>,
    tol: f64,
    max_it: usize,
    end_of: &EndFn<'_>,
) -> Result<(Vec<Piece>, TrailerPose, usize), PlannerError> {
    let mut end = end_of(&cur)?;
    let mut r = residual(&end, &goal);
    let mut err = r.amax();
    let mut lambda = 1e-6;
    let mut it = 0;
    let mut jac: Option<DMatrix<f64>> = None;
    let mut fresh = true;
    while err > tol && it < max_it {
        it += 1;
        let j = match (&jac, fresh) {
            (Some(j), false) => j.clone(),
            _ => match jacobian(robot, start, &cur) {
                Ok((_, j)) => j,
                Err(_) => break,
            },
        };
        let np = j.ncols();
        let mut dcol = DVector::zeros(np);
        for c in 0..np {
            dcol[c] = j.column(c).norm_squared().max(1e-12);
        }
        let mut jd = j.clone();
        for c in 0..np {
            let s = 1.0 / dcol[c];
            jd.column_mut(c).scale_mut(s);
        }
        let mm = &jd * j.transpose();
        let mut accepted = false;
        for _ in 0..8 {
            // (J D⁻¹ Jᵀ + λ I) y = r,  δ = −D⁻¹ Jᵀ y.
            let m = Matrix4::from_fn(|a, b| mm[(a, b)] + if a == b { lambda } else { 0.0 });
            let Some(y) = m.lu().solve(&Vector4::from(r)) else {
                lambda *= 10.0;
                continue;
            };
            let delta = -(jd.transpose() * DVector::from_column_slice(y.as_slice()));
            // Limit the step (trust region in parameter space).
            let dmax = delta.amax();
            let scale = if dmax > 1.0 { 1.0 / dmax } else { 1.0 };
            let trial: Vec<Piece> = cur
                .iter()
                .enumerate()
                .map(|(i, p)| {
                    let x = params(p);
                    let nx: Vec<f64> = (0..4).map(|k| x[k] + scale * delta[4 * i + k]).collect();
                    with_params(p, &nx)
                })
                .collect();
            let Ok(e) = end_of(&trial) else {
                lambda *= 10.0;
                continue;
            };
            let nr = residual(&e, &goal);
            if nr.norm() < r.norm() {
                cur = trial;
                end = e;
                r = nr;
                err = r.amax();
                lambda = (lambda / 10.0).max(1e-12);
                accepted = true;
                break;
            }
            lambda *= 10.0;
        }
        if !accepted {
            if !fresh {
                // The reused Jacobian was stale: retry with a fresh one.
                fresh = true;
                continue;
            }
            break;
        }
        jac = Some(j);
        // Near the solution keep the Jacobian (chord steps).
        fresh = err >= 1e-4;
    }
    Ok((cur, end, it))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The constant control of [`steady_arc`] drives the true system
    /// (adaptive simulator at 1e-12) from a steady state to the state `s`
    /// further along its arc, in both gears, for chart rotations `β ≠ 0`
    /// and dilations `μ ≠ 1`, up to heading changes near `π`; its cost is
    /// the arc's length in the dilated metric, `√((s/μ)² + (κs)²)`.
    #[test]
    fn steady_arc_is_the_exact_constant_control() {
        let robot = TrailerRobot::new(0.6, 2.5).unwrap();
        let kmax = 1.0 / (2.5f64 * 2.5 - 0.6 * 0.6).sqrt();
        for (kappa, s) in [
            (0.0f64, 0.3f64),
            (0.2, 0.05),
            (-0.35, 1.0),
            (0.3, 10.0),
            (-0.1, -30.0),
        ] {
            assert!(kappa.abs() < kmax);
            let (l_r, l_t) = (robot.l_r(), robot.l_t());
            let phi = -(kappa * l_t / (1.0 + kappa * kappa * l_r * l_r).sqrt()).asin()
                - (kappa * l_r).atan();
            let a = TrailerPose::new(0.3, -1.2, 2.0, phi);
            let b = if kappa == 0.0 {
                TrailerPose::new(
                    a.x + s * a.theta.cos(),
                    a.y + s * a.theta.sin(),
                    a.theta,
                    phi,
                )
            } else {
                let th = a.theta + kappa * s;
                TrailerPose::new(
                    a.x + (th.sin() - a.theta.sin()) / kappa,
                    a.y - (th.cos() - a.theta.cos()) / kappa,
                    th,
                    phi,
                )
            };
            for (beta, mu) in [(0.0, 1.0), (0.7, 1.0), (-2.0, 0.5)] {
                let template = Piece {
                    kappa: Covector::new(0.1, 0.2, 0.3),
                    length: 1.0,
                    beta,
                    mu,
                };
                let arc = steady_arc(a, b, &template, 3).unwrap();
                let end = chain_end(&robot, a, &arc, SIM_TOL).unwrap();
                let e = pose_error(&end, &b);
                assert!(e < 1e-10, "κ {kappa} s {s} β {beta} μ {mu}: ε {e:e}");
                let t: f64 = arc.iter().map(|p| p.length).sum();
                let want = (s / mu).hypot(kappa * s);
                assert!((t - want).abs() < 1e-12 * want.max(1.0), "{t} vs {want}");
            }
        }
    }
}
