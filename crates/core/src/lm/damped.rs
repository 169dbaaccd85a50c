//! The iteration every damped solver of hitch runs: linearize, try damped
//! steps until one is accepted, stop for a typed reason.
//!
//! A solver states its problem as a [`Damped`] implementation — how to
//! measure a point, how to linearize at it, how to form a trial point for a
//! damping value `λ`, when a trial is accepted — and [`iterate`] runs the
//! one control flow around it, in the manner of argmin's `Solver` /
//! `Executor` split. The meaning of `λ` is the problem's: the
//! Levenberg–Marquardt damping of [`solve`](super::solve), a step length
//! of a backtracking line search (`λ = 1, ½, ¼, …` with
//! [`Schedule::restart`]), or a trust-region radius. So a solver keeps its
//! own arithmetic (its linear algebra, step limits, clamps, domain checks)
//! and the core owns the loop, the damping schedule, the deadline and the
//! stop reasons.
//!
//! ```
//! use hitch_core::lm::damped::{self, Damped, Schedule, Trial};
//! use hitch_core::lm::Stop;
//! // Newton with step halving on x³ = 2 (unknown x, residual x³ − 2).
//! struct Cube;
//! impl Damped for Cube {
//!     type Point = f64;
//!     type Linear = f64; // the Newton step
//!     fn merit(&self, x: &f64) -> f64 { (x * x * x - 2.0).abs() }
//!     fn converged(&self, x: &f64) -> bool { self.merit(x) <= 1e-14 }
//!     fn linearize(&mut self, x: &f64) -> Result<f64, Stop> {
//!         Ok(-(x * x * x - 2.0) / (3.0 * x * x))
//!     }
//!     fn trial(&mut self, x: &f64, step: &f64, t: f64) -> Trial<f64> {
//!         Trial::Point(x + t * step)
//!     }
//! }
//! let out = damped::iterate(&mut Cube, 5.0, &Schedule::line_search(50));
//! assert_eq!(out.stop, Stop::Converged);
//! assert!((out.point - 2f64.cbrt()).abs() < 1e-14);
//! ```

use super::Stop;
use crate::Deadline;

/// What a trial for one value of `λ` gave.
#[derive(Debug, Clone, PartialEq)]
pub enum Trial<P> {
    /// A trial point; [`Damped::accept`] decides whether it replaces the
    /// current one.
    Point(P),
    /// The damped linear system had no solution at this `λ`.
    Unsolvable,
    /// The trial point is outside the problem's domain or its residual
    /// could not be evaluated.
    NotEvaluable,
    /// The problem abandons the solve (e.g. the iterate left the region
    /// where an answer could be accepted): [`Stop::Abandoned`].
    Abandon,
}

/// A problem for [`iterate`]; see the module docs.
pub trait Damped {
    /// A point with whatever the problem caches at it (residual, derived
    /// data).
    type Point;
    /// What a linearization at a point holds (Jacobian, normal equations).
    type Linear;

    /// The merit of a point (a residual norm); smaller is better.
    fn merit(&self, p: &Self::Point) -> f64;

    /// `true` if `p` is an answer (checked at the start of every
    /// iteration).
    fn converged(&self, p: &Self::Point) -> bool;

    /// The linearization at `p`, or the reason the solve must stop
    /// ([`Stop::Singular`], [`Stop::Stalled`], …).
    fn linearize(&mut self, p: &Self::Point) -> Result<Self::Linear, Stop>;

    /// The trial point for damping `lambda`.
    fn trial(&mut self, p: &Self::Point, lin: &Self::Linear, lambda: f64) -> Trial<Self::Point>;

    /// Whether `trial` replaces `current`; by default when its merit is
    /// strictly smaller.
    fn accept(&self, current: &Self::Point, trial: &Self::Point) -> bool {
        self.merit(trial) < self.merit(current)
    }

    /// Checked at the start of iteration `iteration` (after the convergence
    /// test): `Some(stop)` ends the solve, e.g. a run that has gained too
    /// little after many iterations ([`Stop::Abandoned`]). `start_merit`
    /// is the merit of the start point. By default never.
    fn check(&self, iteration: usize, p: &Self::Point, start_merit: f64) -> Option<Stop> {
        let _ = (iteration, p, start_merit);
        None
    }
}

/// How `λ` moves and how long the iteration may run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Schedule {
    /// Iterations (linearizations) at most.
    pub max_iterations: usize,
    /// Trials per iteration at most; an iteration without an accepted trial
    /// ends the solve ([`Stop::Stalled`]).
    pub max_trials: usize,
    /// `λ` of the first trial.
    pub lambda: f64,
    /// If set, `λ` takes this value at the start of every iteration (line
    /// searches start from the full step).
    pub restart: Option<f64>,
    /// After a refused trial: `λ ← λ·up + up_add` …
    pub up: f64,
    /// … (see `up`).
    pub up_add: f64,
    /// … except from `λ = 0`, which moves to this value.
    pub from_zero: f64,
    /// After an accepted step: `λ ← max(λ·down, lambda_min)`.
    pub down: f64,
    /// See `down`.
    pub lambda_min: f64,
    /// A refused trial that takes `λ` above this ends the solve
    /// ([`Stop::Stalled`]).
    pub lambda_max: f64,
    /// The caller's wall-clock limit, checked once per iteration.
    pub deadline: Deadline,
}

impl Schedule {
    /// Levenberg–Marquardt: `λ` from `lambda`, ×10 on a refusal (from 0 to
    /// `1e-6`), ×0.1 on acceptance, at most 64 trials per iteration.
    pub fn levenberg_marquardt(max_iterations: usize, lambda: f64) -> Self {
        Schedule {
            max_iterations,
            max_trials: 64,
            lambda,
            restart: None,
            up: 10.0,
            up_add: 0.0,
            from_zero: 1e-6,
            down: 0.1,
            lambda_min: 0.0,
            lambda_max: 1e16,
            deadline: Deadline::none(),
        }
    }

    /// A backtracking line search on the full step: `λ = 1, ½, ¼, …` at
    /// most 40 halvings per iteration.
    pub fn line_search(max_iterations: usize) -> Self {
        Schedule {
            max_iterations,
            max_trials: 40,
            lambda: 1.0,
            restart: Some(1.0),
            up: 0.5,
            up_add: 0.0,
            from_zero: 0.0,
            down: 1.0,
            lambda_min: 0.0,
            lambda_max: f64::INFINITY,
            deadline: Deadline::none(),
        }
    }
}

/// The end of [`iterate`]: the last accepted point and why it stopped.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome<P> {
    /// The last accepted point (the start point if none was).
    pub point: P,
    /// Why the iteration ended.
    pub stop: Stop,
    /// Iterations run (linearizations).
    pub iterations: usize,
    /// Trials run, over all iterations.
    pub trials: usize,
    /// `λ` at the end.
    pub lambda: f64,
}

/// Run the damped iteration of `problem` from `start`; see the module docs.
pub fn iterate<D: Damped + ?Sized>(
    problem: &mut D,
    start: D::Point,
    schedule: &Schedule,
) -> Outcome<D::Point> {
    let mut p = start;
    let start_merit = problem.merit(&p);
    let mut lambda = schedule.lambda;
    let mut trials = 0;
    let end = |point, stop, iterations, trials, lambda| Outcome {
        point,
        stop,
        iterations,
        trials,
        lambda,
    };
    for it in 0..schedule.max_iterations {
        if problem.converged(&p) {
            return end(p, Stop::Converged, it, trials, lambda);
        }
        if schedule.deadline.expired() {
            return end(p, Stop::Deadline, it, trials, lambda);
        }
        if let Some(stop) = problem.check(it, &p, start_merit) {
            return end(p, stop, it, trials, lambda);
        }
        if let Some(r) = schedule.restart {
            lambda = r;
        }
        let lin = match problem.linearize(&p) {
            Ok(lin) => lin,
            Err(stop) => return end(p, stop, it, trials, lambda),
        };
        let mut accepted = false;
        for _ in 0..schedule.max_trials {
            trials += 1;
            match problem.trial(&p, &lin, lambda) {
                Trial::Point(q) if problem.accept(&p, &q) => {
                    p = q;
                    lambda = (lambda * schedule.down).max(schedule.lambda_min);
                    accepted = true;
                    break;
                }
                Trial::Abandon => return end(p, Stop::Abandoned, it + 1, trials, lambda),
                _ => {
                    lambda = if lambda == 0.0 {
                        schedule.from_zero
                    } else {
                        lambda * schedule.up + schedule.up_add
                    };
                    if lambda > schedule.lambda_max {
                        return end(p, Stop::Stalled, it + 1, trials, lambda);
                    }
                }
            }
        }
        if !accepted {
            return end(p, Stop::Stalled, it + 1, trials, lambda);
        }
    }
    let stop = if problem.converged(&p) {
        Stop::Converged
    } else {
        Stop::MaxIterations
    };
    end(p, stop, schedule.max_iterations, trials, lambda)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Newton with halving on atan(x) = 0, which diverges undamped from
    /// |x| > 1.39.
    struct Atan;
    impl Damped for Atan {
        type Point = f64;
        type Linear = f64;
        fn merit(&self, x: &f64) -> f64 {
            x.atan().abs()
        }
        fn converged(&self, x: &f64) -> bool {
            self.merit(x) <= 1e-15
        }
        fn linearize(&mut self, x: &f64) -> Result<f64, Stop> {
            Ok(-x.atan() * (1.0 + x * x))
        }
        fn trial(&mut self, x: &f64, step: &f64, t: f64) -> Trial<f64> {
            Trial::Point(x + t * step)
        }
    }

    #[test]
    fn line_search_rescues_a_divergent_newton() {
        let out = iterate(&mut Atan, 10.0, &Schedule::line_search(100));
        assert_eq!(out.stop, Stop::Converged);
        assert!(out.point.abs() < 1e-15);
        let mut plain = Schedule::line_search(100);
        plain.max_trials = 1;
        assert_eq!(iterate(&mut Atan, 10.0, &plain).stop, Stop::Stalled);
    }

    #[test]
    fn deadline_and_iteration_cap() {
        let mut s = Schedule::line_search(2);
        assert_eq!(iterate(&mut Atan, 10.0, &s).stop, Stop::MaxIterations);
        s.deadline = Deadline::after_secs(Some(0.0));
        assert_eq!(iterate(&mut Atan, 10.0, &s).stop, Stop::Deadline);
    }
}
