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

use hitch_core::Deadline;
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
    iterate_until(robot, q0, q1, coords, mu, max_steps, Deadline::none()).map(|(c, _)| c)
}

/// [`iterate`] under a deadline, with the number of nilpotent steps
/// computed (the work). The deadline is checked before every step: passed
/// before the first, the result is [`PlannerError::TimeLimit`] and no step
/// is computed; passed later, the chain so far (its error is what it
/// reaches).
///
/// # Errors
/// As [`iterate`]; [`PlannerError::TimeLimit`] as above.
pub fn iterate_until(
    robot: &TrailerRobot,
    q0: &TrailerPose,
    q1: &TrailerPose,
    coords: Coords,
    mu: f64,
    max_steps: usize,
    deadline: Deadline,
) -> Result<(Chain, usize), PlannerError> {
    if deadline.expired() {
        return Err(PlannerError::TimeLimit {
            best_error: f64::INFINITY,
        });
    }
    let s = nilpotent_step(robot, q0, q1, coords, mu)?;
    let mut steps = 1;
    let mut c = Chain {
        pieces: vec![s.piece],
        via: vec![],
        reached: s.reached,
        error: s.error,
        first_error: s.error,
    };
    while c.pieces.len() < max_steps && c.error > NEWTON_TOL && !deadline.expired() {
        steps += 1;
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
    Ok((c, steps))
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
    improved_until(robot, q0, q1, coords, mu, rounds, Deadline::none()).map(|(c, _)| c)
}

/// [`improved`] under a deadline, with the number of nilpotent steps
/// computed (the work). The deadline is checked before the first step,
/// before every round and before every restart candidate: passed before
/// the first step, the result is [`PlannerError::TimeLimit`] and no step is
/// computed; passed later, the chain of the rounds completed so far.
///
/// # Errors
/// As [`improved`]; [`PlannerError::TimeLimit`] as above.
pub fn improved_until(
    robot: &TrailerRobot,
    q0: &TrailerPose,
    q1: &TrailerPose,
    coords: Coords,
    mu: f64,
    rounds: usize,
    deadline: Deadline,
) -> Result<(Chain, usize), PlannerError> {
    if deadline.expired() {
        return Err(PlannerError::TimeLimit {
            best_error: f64::INFINITY,
        });
    }
    let s = nilpotent_step(robot, q0, q1, coords, mu)?;
    let steps = std::sync::atomic::AtomicUsize::new(1);
    let count = || steps.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let mut c = Chain {
        pieces: vec![s.piece],
        via: vec![],
        reached: s.reached,
        error: s.error,
        first_error: s.error,
    };
    let opts = SimOptions::default().with_tolerance(SIM_TOL);
    for _ in 0..rounds {
        if c.error <= NEWTON_TOL || deadline.expired() {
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
                if deadline.expired() {
                    return None;
                }
                count();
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
        // A round cut short by the deadline is not taken (its best
        // candidate would depend on the clock).
        let Some((f, _, st)) = best.filter(|_| !deadline.expired()) else {
            break;
        };
        if st.error.is_nan() || st.error >= c.error {
            break;
        }
        let mut pieces = c.pieces.clone();
        pieces[n - 1].length = f * last.length;
        // The exact restart point (end of the truncated chain).
        let qh = chain_end(robot, start_last, &pieces[n - 1..], SIM_TOL)?;
        count();
        let st2 = nilpotent_step(robot, &qh, q1, coords, mu)?;
        pieces.push(st2.piece);
        c.via.push(qh);
        c.pieces = pieces;
        c.reached = st2.reached;
        c.error = pose_error(&st2.reached, q1);
    }
    Ok((c, steps.into_inner()))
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Method, PlanOptions, plan};

    /// The query of `park --to 1,1,0,0` (Fig. parking1's robot).
    fn query() -> (TrailerRobot, TrailerPose, TrailerPose) {
        (
            TrailerRobot::new(1.0, 4.0).unwrap(),
            TrailerPose::new(0.0, 0.0, 0.0, 0.3),
            TrailerPose::new(1.0, 1.0, 0.0, 0.0),
        )
    }

    /// A deadline that has already passed.
    fn passed() -> Deadline {
        Deadline::after_secs(Some(0.0))
    }

    #[test]
    fn a_passed_deadline_computes_no_step() {
        let (r, q0, q1) = query();
        let c = Coords::Privileged;
        for res in [
            improved_until(&r, &q0, &q1, c, 1.0, 4, passed()),
            iterate_until(&r, &q0, &q1, c, 1.0, 6, passed()),
        ] {
            assert!(
                matches!(res, Err(PlannerError::TimeLimit { .. })),
                "{res:?}"
            );
        }
        // Without a deadline the same calls do the work, counted, and give
        // what the plain functions give.
        let (ci, ni) = improved_until(&r, &q0, &q1, c, 1.0, 4, Deadline::none()).unwrap();
        assert!(
            ni >= ci.pieces.len() && ni > 1,
            "{ni} steps, {} pieces",
            ci.pieces.len()
        );
        assert_eq!(ci, improved(&r, &q0, &q1, c, 1.0, 4).unwrap());
        let (ct, nt) = iterate_until(&r, &q0, &q1, c, 1.0, 6, Deadline::none()).unwrap();
        assert!(
            nt >= ct.pieces.len(),
            "{nt} steps, {} pieces",
            ct.pieces.len()
        );
        assert_eq!(ct, iterate(&r, &q0, &q1, c, 1.0, 6).unwrap());
    }

    /// Every searching method of `plan` returns `TimeLimit` for a deadline
    /// that has passed (exact: before the first stage; improved: before the
    /// first step; optimal: before the exact search and the shooting).
    #[test]
    fn searching_methods_honour_a_passed_deadline() {
        let (r, q0, q1) = query();
        for method in [Method::Improved, Method::Exact, Method::Optimal] {
            let o = PlanOptions {
                method,
                alpha: 1e-3,
                deadline: passed(),
                ..PlanOptions::default()
            };
            let res = plan(&r, &q0, &q1, &o);
            assert!(
                matches!(res, Err(PlannerError::TimeLimit { .. })),
                "{method:?}: {res:?}"
            );
            let res = crate::repark_plan(&r, 0.3, -0.2, &o);
            assert!(
                matches!(res, Err(PlannerError::TimeLimit { .. })),
                "repark {method:?}: {res:?}"
            );
        }
    }

    /// The optimal refinement from a finished plan: a passed deadline is
    /// `TimeLimit` carrying the plan's error, without shooting.
    #[test]
    fn optimal_refinement_honours_a_passed_deadline() {
        let (r, q0, q1) = query();
        let p = plan(
            &r,
            &q0,
            &q1,
            &PlanOptions {
                method: Method::Nilpotent,
                ..PlanOptions::default()
            },
        )
        .unwrap();
        match crate::optimal::refine_optimal_until(std::slice::from_ref(&p), passed()) {
            Err(PlannerError::TimeLimit { best_error }) => {
                assert!((best_error - p.error).abs() <= 1e-15 * p.error.max(1.0));
            }
            other => panic!("{other:?}"),
        }
    }
}
