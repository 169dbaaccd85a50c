//! The homotopies of both solvers (from a seed's own end point to the
//! target, along a ray of targets): a parameter f from 0 to 1 in adaptive
//! steps, a [`Homotopy`] problem run on `hitch_core::lm::damped` with the
//! step Δf as its `λ` (from ¼, ×1.5 after a solved step, ½ after a failed
//! one, abandoned below a least step).

use hitch_core::Deadline;
use hitch_core::lm::Stop;
use hitch_core::lm::damped::{self, Damped, Schedule, Trial};

/// A point of [`Homotopy`]: the parameter reached and the solution there.
struct Along<T> {
    f: f64,
    at: T,
}

/// The homotopy of `step` (the solution at f from the one before, or
/// `None`) with its least step.
struct Homotopy<'a, T> {
    step: &'a mut dyn FnMut(&T, f64) -> Option<T>,
    min_step: f64,
}

impl<T> Damped for Homotopy<'_, T> {
    type Point = Along<T>;
    type Linear = ();

    fn merit(&self, p: &Along<T>) -> f64 {
        1.0 - p.f
    }

    fn converged(&self, p: &Along<T>) -> bool {
        p.f >= 1.0
    }

    fn linearize(&mut self, _: &Along<T>) -> Result<(), Stop> {
        Ok(())
    }

    fn trial(&mut self, p: &Along<T>, _: &(), df: f64) -> Trial<Along<T>> {
        let f = (p.f + df).min(1.0);
        match (self.step)(&p.at, f) {
            Some(at) => Trial::Point(Along { f, at }),
            None if df * 0.5 < self.min_step => Trial::Abandon,
            None => Trial::NotEvaluable,
        }
    }

    fn accept(&self, _: &Along<T>, _: &Along<T>) -> bool {
        true
    }
}

/// Follow `step` (the solution at parameter f from the solution at the
/// last f reached, or `None`) from `start` at f = 0 to f = 1: the solution
/// at 1, or `None` once a step below `min_step` fails.
pub(crate) fn follow<T>(
    start: T,
    min_step: f64,
    mut step: impl FnMut(&T, f64) -> Option<T>,
) -> Option<T> {
    let schedule = Schedule {
        max_iterations: usize::MAX,
        max_trials: usize::MAX,
        lambda: 0.25,
        restart: None,
        up: 0.5,
        up_add: 0.0,
        from_zero: 0.0,
        down: 1.5,
        lambda_min: 0.0,
        lambda_max: f64::INFINITY,
        deadline: Deadline::none(),
    };
    let start = Along { f: 0.0, at: start };
    let out = damped::iterate(
        &mut Homotopy {
            step: &mut step,
            min_step,
        },
        start,
        &schedule,
    );
    out.stop.converged().then_some(out.point.at)
}
