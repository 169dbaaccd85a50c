//! Exact steering: Levenberg–Marquardt on the true system over the
//! parameters `(ψ₀, ω₀, α, T)` of every piece (see [`crate::piece`]).
//!
//! With pieces `1…n`, piece `i` from `q_{i−1}` to `q_i`, the end-point
//! Jacobian is assembled from the variational equations of each piece
//! (`Φ_i = ∂q_i/∂q_{i−1}`, `S_i = ∂q_i/∂p_i`, from
//! `TrailerRobot::simulate_with_sensitivity`; the derivatives of the
//! pendulum controls by central differences, step
//! `PENDULUM_FD_STEP`):
//!
//! ```text
//! ∂q_n/∂p_i = Φ_n ⋯ Φ_{i+1} S_i,     J = [∂q_n/∂p_1 … ∂q_n/∂p_n]   (4 × 4n)
//! ```
//!
//! and the step is the minimum-norm damped Gauss–Newton step
//! `δ = −D⁻¹Jᵀ(J D⁻¹ Jᵀ + λ I)⁻¹ r` (`D` the column norms, `r` the end
//! residual with wrapped angles), `λ` adapted by acceptance (Marquardt).
//! For one piece and `λ → 0` this is Newton's method. Iterations use
//! Jacobians at `JAC_TOL`; the residual that decides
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
//! damped steps stall at ε ≈ 7e-8. When Newton stops above `NEWTON_TOL`,
//! [`refine`] tries, in this order and only while still above it,
//! 1. the same controls split into 2, then 3 times as many pieces (more
//!    unknowns: the weak direction of the Jacobian spreads over more
//!    columns, and the failures of one split are mostly not those of
//!    another);
//! 2. if the constant control along the arc through the two states ends
//!    within `ARC_GATE` of the goal (RK4 model; general queries skip
//!    this): that constant control (`steady_arc`: exact on a steady arc,
//!    to the simulator's 1e-12), followed by Newton; its cost is the
//!    arc's sub-Riemannian length `|s|√(1 + κ²)` (`μ = 1`);
//! 3. the arc followed by the nilpotent step from its end to the goal (a
//!    small figure-eight for a goal whose joint angle is off its rest
//!    angle), refined together in all phases;
//! 4. the arc cut short by `d = N(q̃)`, then by `N(q̃)/2` (`q̃` the arc's
//!    end in the corrected chart at the goal, `N` the homogeneous norm; run
//!    backwards when `d > |s|`), then the nilpotent step from there: a
//!    normal geodesic of length ≈ 2d, away from both the abnormal line and the pure-`φ`
//!    figure-eight, whose end is its cut time (the one-parameter family of
//!    the reparking phase, [`crate::repark`]: start 3 stalls at ≈ 3.5e-9
//!    for `Δφ = 1e-6`);
//!
//! and keeps the best. Newton itself (see `lm`) also accepts a step that
//! lowers the natural level `‖J⁺r‖` (affine-invariant test): next to the
//! abnormal curve the scaled Jacobian has singular values ≈ 3 … 2e-5, the
//! full step gains in the weak row but raises the 2-norm through the
//! strong ones by its second-order terms, and the 2-norm test alone kept
//! `λ` large and crawled (3.1e-9 → 3.0e-9 in 12 iterations for a 0.01 m
//! piece with `Δφ = 1e-6`; exact finite-difference Jacobians crawl the
//! same, so the RK4 Jacobian is not the cause).
//!
//! Each ingredient is needed; the success counts on steady and near-steady
//! arcs, with and without each, are in the crate's `RESULTS.md`
//! (`hitch-probe planner short-arcs`).
//!
//! ## On `hitch_core::lm::damped`
//!
//! The loop runs on the workspace's damped iteration as a `Steering`
//! problem, not on the plain `lm::solve`, whose step is that of the normal
//! equations `(JᵀJ + λD)δ = −Jᵀr`: this one is under-determined (4
//! equations, `4n` unknowns) and takes the minimum-norm step above,
//! accepts a step also on the natural-level test, reuses the Jacobian for
//! chord steps near the solution (and retries with a fresh one when a
//! reused one gives no step), and keeps its own `λ`. Why it stopped is in
//! [`Refined::stop`] (a [`hitch_core::lm::Stop`]).
//!
//! A deadline ([`RefineOptions::deadline`], [`refine_with`]) is checked
//! before every iteration and every start; past it the refinement returns
//! [`PlannerError::TimeLimit`].

use hitch_core::Deadline;
use hitch_core::lm::Stop;
use hitch_core::lm::damped::{self, Damped, Schedule, Trial};
use hitch_engel::Covector;
use hitch_trailer::coords::{Coords, EngelChart};
use hitch_trailer::{TrailerPose, TrailerRobot};
use nalgebra::{DMatrix, DVector, Matrix4, Vector4};
use std::f64::consts::PI;
use std::time::Instant;

use crate::PlannerError;
use crate::piece::{
    Piece, chain_end_until, piece_end_until, piece_sensitivity, pose_error, residual,
};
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
    /// Why the refinement stopped: [`Stop::Converged`] when the verified
    /// end error is at most `1e-10`, else [`Stop::Stalled`] (the best
    /// iterate after every retry; the iteration caps and the step tests
    /// of the loop both end there). A passed deadline is the error
    /// [`PlannerError::TimeLimit`] instead.
    pub stop: Stop,
}

impl Refined {
    /// `true` when [`Refined::stop`] is [`Stop::Converged`].
    pub fn converged(&self) -> bool {
        self.stop.converged()
    }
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

/// End pose and Jacobian (4 × 4n) of a chain; [`PlannerError::TimeLimit`]
/// once `deadline` has passed (checked inside the integration).
fn jacobian(
    robot: &TrailerRobot,
    start: TrailerPose,
    pieces: &[Piece],
    deadline: Deadline,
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
            crate::fast::piece_sensitivity_rk4(robot, q, p, deadline)?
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

/// Options of [`refine_with`].
///
/// `RefineOptions::default()` is what [`refine`] uses: no deadline.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RefineOptions {
    /// Wall-clock deadline. Checked before every Levenberg–Marquardt
    /// iteration and before every start of the refinement; once it has
    /// passed while the end error is still above `NEWTON_TOL`,
    /// [`refine_with`] returns [`PlannerError::TimeLimit`] (a chain
    /// already at the goal is returned as usual). One
    /// iteration (a Jacobian and at most 8 trial simulations of the chain)
    /// is not interrupted, so the overrun is at most one iteration (well
    /// under a millisecond for the short pieces of a subdivision, a few ms
    /// for long ones). `None` (default): no limit, and the results are
    /// exactly those without the option. (A `hitch_core::Deadline`;
    /// from an `Option<Instant>` `d`: `d.map_or(Deadline::none(), Deadline::at)`.)
    pub deadline: Deadline,
    /// Plain Newton only: no stall handling (no natural-level test, no
    /// retries on 2× / 3× finer pieces, no off-cut-time correction
    /// starts; the steady-arc starts stay, with plain Newton). [`plan()`](crate::plan())'s
    /// staged search uses it: there a start that converges only through
    /// the stall handling would end the search early with a worse plan,
    /// and the later stages reach the near-steady queries anyway (the
    /// costs of both choices are in the crate's `RESULTS.md`). The quick
    /// steering ([`refine`]) keeps the stall handling. Default `false`
    /// (what [`refine`] and hitch-world's steering use).
    pub plain: bool,
}

impl RefineOptions {
    /// These options with the given deadline.
    pub fn with_deadline(mut self, deadline: Instant) -> Self {
        self.deadline = Deadline::at(deadline);
        self
    }
}

/// Refine `pieces` from `start` so that the chain ends at `goal`
/// (Levenberg–Marquardt, module doc). Returns the best iterate even when it
/// does not converge (its `error` tells). Same as [`refine_with`] with
/// [`RefineOptions::default()`] (no deadline).
///
/// # Errors
/// Simulation failures of the initial chain.
pub fn refine(
    robot: &TrailerRobot,
    start: TrailerPose,
    goal: TrailerPose,
    pieces: &[Piece],
) -> Result<Refined, PlannerError> {
    refine_with(robot, start, goal, pieces, &RefineOptions::default())
}

/// [`refine`] with options (a deadline).
///
/// Three phases: on a fixed-step RK4 model with variational equations
/// (cheap, ≈ 1e-4 accurate) down to `FAST_PHASE_TOL`, then on the
/// adaptive simulator at `NEWTON_SIM_TOL` down to `100 ×`
/// `NEWTON_TOL`, then at [`SIM_TOL`] down to `NEWTON_TOL`, reusing RK4
/// Jacobians (chord steps) while the residual falls fast. When the given
/// pieces stop above `NEWTON_TOL` the same controls split into 2 and
/// then 3 times as many pieces are refined again (more unknowns: the
/// near-steady stalls, module doc), then the steady-arc starts; the
/// retries' last phase runs up to `STEADY_ITERATIONS` iterations when
/// it starts within `STALL_GATE`.
///
/// # Errors
/// Simulation failures of the initial chain; [`PlannerError::TimeLimit`]
/// once `opts.deadline` has passed (checked between iterations and starts).
pub fn refine_with(
    robot: &TrailerRobot,
    start: TrailerPose,
    goal: TrailerPose,
    pieces: &[Piece],
    opts: &RefineOptions,
) -> Result<Refined, PlannerError> {
    let deadline = opts.deadline;
    let robust = !opts.plain;
    // Phase 1: the RK4 model.
    let fast_end = |p: &[Piece]| -> Result<TrailerPose, PlannerError> {
        let e = crate::fast::chain_end_rk4(robot, start, p, deadline)?;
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
    let mid_end = |p: &[Piece]| chain_end_until(robot, start, p, NEWTON_SIM_TOL, deadline);
    // Phase 2b: at SIM_TOL (every reported error), recording the via poses
    // of every evaluation (the accepted one is looked up at the end).
    let seen: std::cell::RefCell<Vec<(Vec<Piece>, Vec<TrailerPose>)>> = Default::default();
    let acc_end = |p: &[Piece]| -> Result<TrailerPose, PlannerError> {
        let mut q = start;
        let mut via = Vec::with_capacity(p.len().saturating_sub(1));
        for (i, pc) in p.iter().enumerate() {
            q = piece_end_until(robot, q, pc, SIM_TOL, deadline)?;
            if i + 1 < p.len() {
                via.push(q);
            }
        }
        seen.borrow_mut().push((p.to_vec(), via));
        Ok(q)
    };
    // `robust`: the natural-level test and the rest of the stall
    // handling of [`lm`]; off for the first try, so that queries Newton
    // solves plainly get the same chain as without it (measured: with it
    // on for every query the exact plans of three paper examples moved to
    // other, longer solutions).
    let lm_ = |cur: Vec<Piece>, tol: f64, max_it: usize, end_of: &EndFn<'_>, robust: bool| {
        lm(
            robot, start, goal, cur, tol, max_it, end_of, deadline, robust,
        )
    };
    // The three phases; `last`: iterations of the last one.
    let phases_n = |cur: Vec<Piece>, last: usize, robust: bool| -> Result<Chain, PlannerError> {
        let (c1, _, i1) = lm_(
            cur,
            FAST_PHASE_TOL,
            MAX_NEWTON_ITERATIONS,
            &fast_end,
            robust,
        )?;
        let (c2, e2, i2) = lm_(c1, 100.0 * NEWTON_TOL, 12, &mid_end, robust)?;
        // More iterations only for a stall next to the goal.
        let last = if pose_error(&e2, &goal) <= STALL_GATE {
            last
        } else {
            12
        };
        let (c3, end, i3) = lm_(c2, NEWTON_TOL, last, &acc_end, robust)?;
        Ok((c3, end, i1 + i2 + i3))
    };
    let phases = |cur: Vec<Piece>| phases_n(cur, 12, false);
    // Still above the tolerance (and within the time limit)?
    let open = |best: &Chain| -> Result<bool, PlannerError> {
        let e = pose_error(&best.1, &goal);
        if e > NEWTON_TOL && deadline.expired() {
            return Err(PlannerError::TimeLimit { best_error: e });
        }
        Ok(e > NEWTON_TOL)
    };
    let mut best = phases(pieces.to_vec())?;
    // Newton stalls next to an abnormal curve (module doc): the same
    // controls as 2, then 3 times as many pieces (more unknowns).
    for k in [2usize, 3] {
        if !robust || !open(&best)? {
            break;
        }
        let finer = pieces
            .iter()
            .map(|p| p.split(k))
            .collect::<Result<Vec<_>, _>>()
            .map(|v| v.concat());
        if let Ok(f) = finer {
            keep(&mut best, &goal, phases_n(f, STEADY_ITERATIONS, true))?;
        }
    }
    if open(&best)?
        && let Some(t) = pieces.first()
        && let Some(arc) = steady_arc(start, goal, t, pieces.len())
        && pose_error(
            &crate::fast::chain_end_rk4(robot, start, &arc, deadline)
                .map_err(|e| with_best(e, pose_error(&best.1, &goal)))?,
            &goal,
        ) <= ARC_GATE
    {
        // The constant control along the arc, then Newton from it. Failing
        // simulations of these extra starts keep the best iterate.
        keep(
            &mut best,
            &goal,
            lm_(arc.clone(), NEWTON_TOL, 12, &acc_end, robust),
        )?;
        // Off the arc (a goal joint angle off its rest angle): the arc,
        // then the nilpotent step from its end to the goal (a small
        // figure-eight), refined together.
        if open(&best)?
            && let Ok(e) = chain_end_until(robot, start, &arc, SIM_TOL, deadline)
            && let Ok(corr) =
                crate::step::nilpotent_piece(robot, &e, &goal, Coords::Privileged, t.mu)
            && let Ok(corr) = corr.split(2)
        {
            keep(
                &mut best,
                &goal,
                phases_n(
                    [arc.clone(), corr].concat(),
                    if robust { STEADY_ITERATIONS } else { 12 },
                    robust,
                ),
            )?;
        }
        // The same, with the correction moved off its cut time: the arc
        // cut short by `d = c·N(q̃)`, `c = 1, then 1/2` (`N(q̃)` the
        // homogeneous norm of the arc end in the chart at the goal, ≈ the
        // correction's length; run backwards when the arc is shorter),
        // then the nilpotent step to the goal, now a normal geodesic away
        // from both the abnormal line and the figure-eight's cut time.
        for c in [1.0, 0.5] {
            if robust
                && open(&best)?
                && let Ok(e) = chain_end_until(robot, start, &arc, SIM_TOL, deadline)
                && let Ok(chart) = EngelChart::new(robot, &goal, Coords::Privileged)
                && let Ok(w) = chart.to_engel(&e)
                && let s_len = arc_signed_length(start, goal)
                && s_len != 0.0
                && let d = c * hitch_engel::group::homogeneous_norm([w[0], w[1], w[2], w[3]])
                && let Some(short) =
                    steady_arc_scaled(start, goal, t, 2, (s_len - s_len.signum() * d) / s_len)
                && let Ok(m) = chain_end_until(robot, start, &short, SIM_TOL, deadline)
                && let Ok(corr) =
                    crate::step::nilpotent_piece(robot, &m, &goal, Coords::Privileged, t.mu)
                && let Ok(corr) = corr.split(2)
            {
                keep(
                    &mut best,
                    &goal,
                    phases_n([short, corr].concat(), STEADY_ITERATIONS, true),
                )?;
            }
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
    let error = pose_error(&end, &goal);
    Ok(Refined {
        error,
        stop: if error <= NEWTON_TOL {
            Stop::Converged
        } else {
            Stop::Stalled
        },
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
    steady_arc_scaled(start, goal, template, n, 1.0)
}

/// Signed arc length `s` of the unicycle arc from `start` through `goal`
/// (see [`steady_arc`]).
fn arc_signed_length(start: TrailerPose, goal: TrailerPose) -> f64 {
    let dth = hitch_trailer::wrap_angle(goal.theta - start.theta);
    let (dx, dy) = (goal.x - start.x, goal.y - start.y);
    let h = 0.5 * dth;
    let (sm, cm) = (start.theta + h).sin_cos();
    let sinc = if h.abs() < 1e-8 { 1.0 } else { h.sin() / h };
    (dx * cm + dy * sm) / sinc
}

/// [`steady_arc`] for the fraction `f` of the arc (signed: `f < 0` runs
/// the arc backwards from `start`).
fn steady_arc_scaled(
    start: TrailerPose,
    goal: TrailerPose,
    template: &Piece,
    n: usize,
    f: f64,
) -> Option<Vec<Piece>> {
    let dth = hitch_trailer::wrap_angle(goal.theta - start.theta);
    let (dx, dy) = (goal.x - start.x, goal.y - start.y);
    let h = 0.5 * dth;
    let (sm, cm) = (start.theta + h).sin_cos();
    let sinc = if h.abs() < 1e-8 { 1.0 } else { h.sin() / h };
    let s = f * (dx * cm + dy * sm) / sinc;
    let dth = f * dth;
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
pub(crate) const ARC_GATE: f64 = 1e-3;

type Chain = (Vec<Piece>, TrailerPose, usize);

/// A [`PlannerError::TimeLimit`] with the smaller of its best error and
/// `best` (other errors unchanged).
fn with_best(e: PlannerError, best: f64) -> PlannerError {
    match e {
        PlannerError::TimeLimit { best_error } => PlannerError::TimeLimit {
            best_error: best_error.min(best),
        },
        e => e,
    }
}

/// Keep `r` in `best` if it ends closer to `goal` (iterations add up).
/// Failures of `r` are dropped, except the time limit, which is passed on
/// (with the best error so far).
fn keep(
    best: &mut Chain,
    goal: &TrailerPose,
    r: Result<Chain, PlannerError>,
) -> Result<(), PlannerError> {
    match r {
        Ok((c, e, i)) => {
            let n = best.2 + i;
            if pose_error(&e, goal) < pose_error(&best.1, goal) {
                *best = (c, e, n);
            } else {
                best.2 = n;
            }
            Ok(())
        }
        Err(PlannerError::TimeLimit { best_error }) => Err(PlannerError::TimeLimit {
            best_error: best_error.min(pose_error(&best.1, goal)),
        }),
        Err(_) => Ok(()),
    }
}

/// Iterations of the last phase of the retries of [`refine`] (the finer
/// splits and the steady-arc correction starts; 12 for the first try),
/// when the phase before ended within `STALL_GATE`: next to the abnormal
/// curve Newton converges only linearly (the root is nearly singular), and
/// 12 left 3 of 2352 near-steady sweep queries (`Δφ = 1e-5`) at ≈ 3e-8.
pub(crate) const STEADY_ITERATIONS: usize = 24;

/// The last phase of the retries gets `STEADY_ITERATIONS` only when the
/// phase before it ended this close to the goal (max-norm; a stall, not a
/// failing start).
pub(crate) const STALL_GATE: f64 = 1e-6;

/// Tolerance of the simulations of phase 2a (the reported error always
/// comes from a simulation at [`SIM_TOL`]).
pub(crate) const NEWTON_SIM_TOL: f64 = 1e-10;

/// The RK4 phase stops at this end error (max-norm).
pub(crate) const FAST_PHASE_TOL: f64 = 1e-5;

type EndFn<'a> = dyn Fn(&[Piece]) -> Result<TrailerPose, PlannerError> + 'a;

/// Levenberg–Marquardt on the end map `end_of`, Jacobians by RK4.
///
/// A trial step is accepted when it lowers the residual's 2-norm, or its
/// natural level `‖J⁺r‖ = √(rᵀ(J D⁻¹Jᵀ)⁻¹r)` (the size of the simplified
/// Newton correction with the current Jacobian; Deuflhard's affine
/// invariant monotonicity test). Near an abnormal curve the end-point map
/// is badly scaled (singular values of the column-scaled Jacobian ≈ 3 and
/// 2e-5 for a 0.01 m piece with a 1e-6 joint-angle offset): the full
/// Newton step raises the 2-norm through the strong rows while it gains
/// in the weak one, so the 2-norm test alone keeps `λ` large and crawls.
/// The Jacobian is recomputed after a step that lowered the 2-norm by less
/// than half (else reused: chord steps). Returns the iterate with the
/// smallest max-norm residual.
#[allow(clippy::too_many_arguments)]
fn lm(
    robot: &TrailerRobot,
    start: TrailerPose,
    goal: TrailerPose,
    cur: Vec<Piece>,
    tol: f64,
    max_it: usize,
    end_of: &EndFn<'_>,
    deadline: Deadline,
    robust: bool,
) -> Result<(Vec<Piece>, TrailerPose, usize), PlannerError> {
    let end = end_of(&cur)?;
    let r = residual(&end, &goal);
    let err = r.amax();
    let mut problem = Steering {
        robot,
        start,
        goal,
        tol,
        end_of,
        robust,
        best: (cur.clone(), end, err),
        lambda: 1e-6,
        jac: None,
        fresh: true,
        deadline,
        timed_out: false,
    };
    let point = SteeringPoint {
        pieces: cur,
        r,
        err,
        accepted: false,
    };
    // Trials 1…8: damped steps; trial 9 only retries a reused Jacobian.
    let schedule = Schedule {
        max_iterations: max_it,
        max_trials: 9,
        lambda: 1.0,
        restart: Some(1.0),
        up: 1.0,
        up_add: 1.0,
        down: 1.0,
        lambda_max: f64::INFINITY,
        deadline,
        ..Schedule::line_search(max_it)
    };
    let out = damped::iterate(&mut problem, point, &schedule);
    if problem.timed_out {
        // An integration inside the iteration was stopped by the deadline.
        return Err(PlannerError::TimeLimit {
            best_error: problem.best.2,
        });
    }
    let it = match out.stop {
        Stop::Deadline => {
            return Err(PlannerError::TimeLimit {
                best_error: problem.best.2,
            });
        }
        // A Jacobian that could not be computed counts its iteration.
        Stop::NotEvaluable => out.iterations + 1,
        _ => out.iterations,
    };
    let (pieces, end, _) = problem.best;
    Ok((pieces, end, it))
}

/// The Levenberg–Marquardt iteration of [`lm`] as a [`Damped`] problem on
/// `hitch_core::lm::damped`. Trial `k ≤ 8` of an iteration is the damped
/// minimum-norm step with the problem's own `λ` (×10 per refusal,
/// `max(λ/10, floor)` after an accepted step, kept across iterations);
/// `trial` itself decides acceptance (the natural-level test needs the
/// linearization) and records it in the point, updates the best iterate,
/// and whether the next Jacobian is reused (chord steps). When all eight
/// fail on a reused Jacobian, trial 9 returns the current point again
/// (accepted) with the next Jacobian fresh: the retry of the old loop,
/// which spends an iteration.
struct Steering<'a, 'e> {
    robot: &'a TrailerRobot,
    start: TrailerPose,
    goal: TrailerPose,
    tol: f64,
    end_of: &'a EndFn<'e>,
    robust: bool,
    /// The iterate with the smallest max-norm residual (the last accepted
    /// one if not `robust`).
    best: (Vec<Piece>, TrailerPose, f64),
    lambda: f64,
    /// The Jacobian of the last accepted step.
    jac: Option<DMatrix<f64>>,
    /// The next linearization computes a fresh Jacobian.
    fresh: bool,
    /// The caller's time limit, passed into every integration.
    deadline: Deadline,
    /// Set when an integration was stopped by `deadline` (the iteration
    /// then ends with [`PlannerError::TimeLimit`]).
    timed_out: bool,
}

/// An iterate of [`Steering`].
#[derive(Clone)]
struct SteeringPoint {
    pieces: Vec<Piece>,
    r: Vector4<f64>,
    err: f64,
    /// Set by [`Steering::trial`]: the trial is accepted.
    accepted: bool,
}

/// The linearization of [`Steering`].
struct SteeringLinear {
    j: DMatrix<f64>,
    /// `J D⁻¹`.
    jd: DMatrix<f64>,
    /// `J D⁻¹ Jᵀ`.
    mm: DMatrix<f64>,
    /// Its LU, for the natural level.
    m0: nalgebra::LU<f64, nalgebra::U4, nalgebra::U4>,
    /// The natural level of the current residual.
    r_level: Option<f64>,
    /// Whether the Jacobian was fresh (else a retry is possible).
    fresh: bool,
}

impl SteeringLinear {
    /// The natural level √(vᵀ(J D⁻¹Jᵀ)⁻¹v) (None if singular).
    fn level(&self, v: &Vector4<f64>) -> Option<f64> {
        self.m0.solve(v).map(|y| v.dot(&y).abs().sqrt())
    }
}

impl Damped for Steering<'_, '_> {
    type Point = SteeringPoint;
    type Linear = SteeringLinear;

    fn merit(&self, p: &SteeringPoint) -> f64 {
        p.r.norm()
    }

    fn converged(&self, p: &SteeringPoint) -> bool {
        // As `while err > tol`: a NaN error also ends the loop.
        p.err <= self.tol || p.err.is_nan()
    }

    fn linearize(&mut self, p: &SteeringPoint) -> Result<SteeringLinear, Stop> {
        let fresh = self.fresh;
        let j = match (&self.jac, fresh) {
            (Some(j), false) => j.clone(),
            _ => match jacobian(self.robot, self.start, &p.pieces, self.deadline) {
                Ok((_, j)) => j,
                Err(PlannerError::TimeLimit { .. }) => {
                    self.timed_out = true;
                    return Err(Stop::Deadline);
                }
                Err(_) => return Err(Stop::NotEvaluable),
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
        let m0 = Matrix4::from_fn(|a, b| mm[(a, b)]).lu();
        let mut lin = SteeringLinear {
            j,
            jd,
            mm,
            m0,
            r_level: None,
            fresh,
        };
        lin.r_level = lin.level(&p.r);
        Ok(lin)
    }

    fn trial(&mut self, p: &SteeringPoint, lin: &SteeringLinear, k: f64) -> Trial<SteeringPoint> {
        if k > 8.0 {
            if lin.fresh {
                return Trial::Unsolvable;
            }
            // The reused Jacobian was stale: retry with a fresh one.
            self.lambda *= 10.0;
            self.fresh = true;
            return Trial::Point(SteeringPoint {
                accepted: true,
                ..p.clone()
            });
        }
        if k > 1.0 {
            self.lambda *= 10.0;
        }
        let (mm, lambda) = (&lin.mm, self.lambda);
        // (J D⁻¹ Jᵀ + λ I) y = r,  δ = −D⁻¹ Jᵀ y.
        let m = Matrix4::from_fn(|a, b| mm[(a, b)] + if a == b { lambda } else { 0.0 });
        let Some(y) = m.lu().solve(&p.r) else {
            return Trial::Unsolvable;
        };
        let delta = -(lin.jd.transpose() * DVector::from_column_slice(y.as_slice()));
        // Limit the step (trust region in parameter space).
        let dmax = delta.amax();
        let scale = if dmax > 1.0 { 1.0 / dmax } else { 1.0 };
        let trial: Vec<Piece> = p
            .pieces
            .iter()
            .enumerate()
            .map(|(i, q)| {
                let x = params(q);
                let nx: Vec<f64> = (0..4).map(|k| x[k] + scale * delta[4 * i + k]).collect();
                with_params(q, &nx)
            })
            .collect();
        let e = match (self.end_of)(&trial) {
            Ok(e) => e,
            Err(PlannerError::TimeLimit { .. }) => {
                self.timed_out = true;
                return Trial::Abandon;
            }
            Err(_) => return Trial::NotEvaluable,
        };
        let nr = residual(&e, &self.goal);
        let natural = self.robust
            && match (lin.level(&nr), lin.r_level) {
                (Some(a), Some(b)) => a < b,
                _ => false,
            };
        let accepted = nr.norm() < p.r.norm() || natural;
        let err = nr.amax();
        if accepted {
            let slow = self.robust && nr.norm() > 0.5 * p.r.norm();
            if err < self.best.2 || !self.robust {
                self.best = (trial.clone(), e, err);
            }
            self.lambda = (self.lambda / 10.0).max(if self.robust { 1e-24 } else { 1e-12 });
            self.jac = Some(lin.j.clone());
            // Near the solution keep the Jacobian (chord steps) while the
            // residual falls fast.
            self.fresh = err >= 1e-4 || slow;
        }
        Trial::Point(SteeringPoint {
            pieces: trial,
            r: nr,
            err,
            accepted,
        })
    }

    fn accept(&self, _: &SteeringPoint, trial: &SteeringPoint) -> bool {
        trial.accepted
    }
}

impl crate::query::Query {
    /// Exact steering of `pieces` from the start to the goal
    /// ([`refine_with`]).
    ///
    /// # Errors
    /// As [`refine_with`].
    pub fn refine(&self, pieces: &[Piece], opts: &RefineOptions) -> Result<Refined, PlannerError> {
        refine_with(&self.robot, self.start, self.goal, pieces, opts)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::piece::chain_end;

    /// A deadline already passed ends exact steering of a very long chain
    /// (1e6 m, ≈ 10⁷ RK4 steps per evaluation, which before the check
    /// inside the integration ran to its end first) with the time-limit
    /// error before any evaluation of the chain completes (best error
    /// `+∞`), in both the robust and the plain refinement; a short query
    /// with the same deadline evaluates its start (a finite best error).
    #[test]
    fn a_passed_deadline_interrupts_the_integration_of_a_long_chain() {
        let robot = TrailerRobot::new(0.6, 2.5).unwrap();
        let a = TrailerPose::new(0.0, 0.0, 0.0, 0.0);
        let b = TrailerPose::new(1e6, 1e6, 0.0, 0.0);
        let long = Piece {
            kappa: Covector::new(0.3, 0.1, 0.2),
            length: 1e6,
            beta: 0.0,
            mu: 1.0,
        };
        let gone = Deadline::at(Instant::now());
        for plain in [false, true] {
            let o = RefineOptions {
                deadline: gone,
                plain,
            };
            match refine_with(&robot, a, b, &long.split(3).unwrap(), &o) {
                Err(PlannerError::TimeLimit { best_error }) => {
                    assert!(best_error.is_infinite() && best_error > 0.0, "{best_error}")
                }
                other => panic!("plain {plain}: {other:?}"),
            }
        }
        let near = TrailerPose::new(0.3, 0.1, 0.05, 0.0);
        let short = Piece {
            length: 0.4,
            ..long
        };
        match refine_with(
            &robot,
            a,
            near,
            &[short],
            &RefineOptions {
                deadline: gone,
                plain: false,
            },
        ) {
            Err(PlannerError::TimeLimit { best_error }) => assert!(best_error.is_finite()),
            other => panic!("{other:?}"),
        }
    }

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
