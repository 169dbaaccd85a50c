//! Parking by repeated nilpotent steps.
//!
//! * [`improved`] — the paper's improvement (§5.2, Fig. parking2): after a
//!   step from `q₀` that ends at `q̂₁ ≠ q₁`, restart the nilpotent
//!   approximation from a point `q̂₀` of the current curve, i.e. keep the
//!   curve up to `q̂₀` and replace the rest by the nilpotent step
//!   `q̂₀ → q₁`; repeat while the end error decreases. The paper leaves the
//!   choice of `q̂₀` open; here it is the best (smallest resulting error) of
//!   `RESTART_FRACTIONS` equally spaced points along the last piece
//!   (fraction 1 is the reached point itself, i.e. the classical
//!   Bellaïche / Lafferriere–Sussmann iteration). The restart points are the
//!   plan's via points.
//! * [`iterate`] — only fraction 1: the classical iteration, continued
//!   while it contracts.

use hitch_trailer::coords::Coords;
use hitch_trailer::{SimOptions, TrailerPose, TrailerRobot};

use crate::PlannerError;
use crate::piece::{Piece, chain_end, pose_error};
use crate::prec::{NEWTON_TOL, SIM_TOL};
use crate::step::nilpotent_step;

/// Number of candidate restart points per round of [`improved`].
pub(crate) const RESTART_FRACTIONS: usize = 16;

/// A chain of pieces with its via points.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    /// The pieces.
    pub pieces: Vec<Piece>,
    /// Start poses of pieces 2…n (the restart points `q̂₀`).
    pub via: Vec<TrailerPose>,
    /// The end pose.
    pub reached: TrailerPose,
    /// End error.
    pub error: f64,
    /// End error of the first step alone.
    pub first_error: f64,
}

/// The classical iteration: nilpotent steps from the reached point while
/// the error decreases (at most `max_steps` steps).
///
/// # Errors
/// As [`nilpotent_step`] for the first step.
pub fn iterate(
    robot: &TrailerRobot,
    q0: &TrailerPose,
    q1: &TrailerPose,
    coords: Coords,
    mu: f64,
    max_steps: usize,
) -> Result<Chain, PlannerError> {
    let s = nilpotent_step(robot, q0, q1, coords, mu)?;
    let mut c = Chain {
        pieces: vec![s.piece],
        via: vec![],
        reached: s.reached,
        error: s.error,
        first_error: s.error,
    };
    while c.pieces.len() < max_steps && c.error > NEWTON_TOL {
        let Ok(n) = nilpotent_step(robot, &c.reached, q1, coords, mu) else {
            break;
        };
        if n.error.is_nan() || n.error >= c.error {
            break;
        }
        c.via.push(c.reached);
        c.pieces.push(n.piece);
        c.reached = n.reached;
        c.error = n.error;
    }
    Ok(c)
}

/// The paper's improved parking (module doc), at most `rounds` restarts.
///
/// # Errors
/// As [`nilpotent_step`] for the first step.
pub fn improved(
    robot: &TrailerRobot,
    q0: &TrailerPose,
    q1: &TrailerPose,
    coords: Coords,
    mu: f64,
    rounds: usize,
) -> Result<Chain, PlannerError> {
    let s = nilpotent_step(robot, q0, q1, coords, mu)?;
    let mut c = Chain {
        pieces: vec![s.piece],
        via: vec![],
        reached: s.reached,
        error: s.error,
        first_error: s.error,
    };
    let opts = SimOptions::default().with_tolerance(SIM_TOL);
    for _ in 0..rounds {
        if c.error <= NEWTON_TOL {
            break;
        }
        let n = c.pieces.len();
        let last = c.pieces[n - 1];
        let start_last = chain_end(robot, *q0, &c.pieces[..n - 1], SIM_TOL)?;
        let traj = robot.simulate_with(start_last, &last.law()?, &opts)?;
        let idx: Vec<usize> = (1..=RESTART_FRACTIONS).collect();
        let cands: Vec<Option<(f64, TrailerPose, crate::step::Step)>> =
            crate::par::par_map(&idx, |&i| {
                let f = i as f64 / RESTART_FRACTIONS as f64;
                let qh = if i == RESTART_FRACTIONS {
                    traj.end()
                } else {
                    traj.pose_at(f * last.length).ok()?
                };
                let st = nilpotent_step(robot, &qh, q1, coords, mu).ok()?;
                Some((f, qh, st))
            });
        // Best by (error, index).
        let mut best: Option<(f64, TrailerPose, crate::step::Step)> = None;
        for (f, qh, st) in cands.into_iter().flatten() {
            if best.as_ref().is_none_or(|b| st.error < b.2.error) {
                best = Some((f, qh, st));
            }
        }
        let Some((f, _, st)) = best else { break };
        if st.error.is_nan() || st.error >= c.error {
            break;
        }
        let mut pieces = c.pieces.clone();
        pieces[n - 1].length = f * last.length;
        // The exact restart point (end of the truncated chain).
        let qh = chain_end(robot, start_last, &pieces[n - 1..], SIM_TOL)?;
        let st2 = nilpotent_step(robot, &qh, q1, coords, mu)?;
        pieces.push(st2.piece);
        c.via.push(qh);
        c.pieces = pieces;
        c.reached = st2.reached;
        c.error = pose_error(&st2.reached, q1);
    }
    Ok(c)
}

impl crate::query::Query {
    /// The classical iteration ([`iterate`]), at most `max_steps` steps.
    ///
    /// # Errors
    /// As [`iterate`].
    pub fn iterate(
        &self,
        opts: &crate::query::StepOptions,
        max_steps: usize,
    ) -> Result<Chain, PlannerError> {
        iterate(
            &self.robot,
            &self.start,
            &self.goal,
            opts.coords,
            opts.mu,
            max_steps,
        )
    }

    /// The paper's improved parking ([`improved`]), `rounds` restarts.
    ///
    /// # Errors
    /// As [`improved`].
    pub fn improved(
        &self,
        opts: &crate::query::StepOptions,
        rounds: usize,
    ) -> Result<Chain, PlannerError> {
        improved(
            &self.robot,
            &self.start,
            &self.goal,
            opts.coords,
            opts.mu,
            rounds,
        )
    }
}
