//! One damped least-squares solver for the workspace: Levenberg–Marquardt
//! and damped Newton, with a report that says why it stopped.
//!
//! Every inverse problem of hitch (Engel, SE(2) and elastica end points,
//! exact steering of the trailer, optimal refinement, coordinate charts) is
//! "find `x` with `r(x) = 0`" for a residual `r: ℝⁿ → ℝᵐ` whose Jacobian
//! `J` is known. A caller states the problem as a [`Problem`] (or two
//! closures through [`FnProblem`]), picks [`Options`], and gets a [`Report`]
//! whose [`Stop`] is an enum, in the manner of argmin's
//! `TerminationReason`: a caller that needs to know *why* a solve ended
//! (converged, out of iterations, stalled next to a singular root, a
//! singular linear system, the user's deadline) is told, never handed a
//! bare `Option`.
//!
//! # Method
//!
//! Each iteration solves `(JᵀJ + λD) δ = −Jᵀr` by Cholesky (`D` the
//! identity, or `diag(JᵀJ)` for Marquardt's scaling) and accepts the trial
//! point if the residual norm drops; otherwise `λ` grows by
//! [`Options::lambda_up`] and the trial is repeated. With
//! [`Options::lambda`] `= 0` and a square system the first trial of each
//! iteration is the plain Newton step `J δ = −r` (LU), so a well-posed
//! problem converges quadratically, and damping only enters where Newton
//! would increase the residual. Sizes are nalgebra dimensions, so small
//! fixed-size problems (`SVector`) never touch the heap and large ones use
//! `DVector`/`DMatrix`.
//!
//! ```
//! use hitch_core::lm::{self, FnProblem, Options, Stop};
//! use nalgebra::{Matrix2, Vector2};
//! // x² + y² = 4, x = y: the root (√2, √2).
//! let mut p = FnProblem::new(
//!     |v: &Vector2<f64>| Some(Vector2::new(v.x * v.x + v.y * v.y - 4.0, v.x - v.y)),
//!     |v: &Vector2<f64>, _r: &Vector2<f64>| Some(Matrix2::new(2.0 * v.x, 2.0 * v.y, 1.0, -1.0)),
//! );
//! let report = lm::solve(&mut p, Vector2::new(1.0, 0.5), &Options::default());
//! assert_eq!(report.stop, Stop::Converged);
//! assert!((report.x.x - 2f64.sqrt()).abs() < 1e-12);
//! ```

pub mod damped;

use crate::Deadline;
use damped::{Damped, Schedule, Trial};
use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OMatrix, OVector};

/// Why a solve stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[non_exhaustive]
pub enum Stop {
    /// The residual norm reached [`Options::tolerance`].
    Converged,
    /// [`Options::max_iterations`] iterations without convergence.
    MaxIterations,
    /// No step lowers the residual any more (damping at
    /// [`Options::lambda_max`], or steps below [`Options::step_tolerance`]):
    /// a local minimum of ‖r‖ that is no root, or a root so ill-conditioned
    /// that rounding hides the descent.
    Stalled,
    /// The linear system of a step could not be solved at any damping.
    Singular,
    /// The caller's [`Options::deadline`] passed.
    Deadline,
    /// The residual or Jacobian could not be evaluated at the start point.
    NotEvaluable,
    /// The problem itself ended the solve (a start in the wrong basin, an
    /// iterate beyond the region where an answer could be accepted).
    Abandoned,
}

impl Stop {
    /// `true` for [`Stop::Converged`].
    pub fn converged(self) -> bool {
        self == Stop::Converged
    }
}

/// How the damping term `λD` is scaled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Scaling {
    /// `D = I` (Levenberg).
    Identity,
    /// `D = diag(JᵀJ)`, floored at `1e-300` (Marquardt; invariant under a
    /// rescaling of the unknowns).
    #[default]
    Marquardt,
}

/// Which norm of the residual is compared with [`Options::tolerance`] and
/// decides whether a step is accepted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Norm {
    /// The Euclidean norm.
    #[default]
    Two,
    /// The largest absolute component.
    Max,
}

/// Solver options; [`Options::default`] suits a well-scaled problem of
/// unit size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Converged when the residual norm is at most this.
    pub tolerance: f64,
    /// Iterations (Jacobian evaluations) at most.
    pub max_iterations: usize,
    /// Initial damping `λ`; `0` tries the undamped step first.
    pub lambda: f64,
    /// Factor on `λ` after a rejected trial.
    pub lambda_up: f64,
    /// Factor on `λ` after an accepted step.
    pub lambda_down: f64,
    /// Damping at which a rejected trial ends the solve ([`Stop::Stalled`]).
    pub lambda_max: f64,
    /// The value `λ` takes when it must grow from `0`.
    pub lambda_restart: f64,
    /// Damping scaling.
    pub scaling: Scaling,
    /// Residual norm.
    pub norm: Norm,
    /// Stalled when an accepted step has `‖δ‖ ≤ step_tolerance·(1 + ‖x‖)`.
    pub step_tolerance: f64,
    /// The caller's wall-clock limit, checked once per iteration.
    pub deadline: Deadline,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            tolerance: 1e-12,
            max_iterations: 100,
            lambda: 0.0,
            lambda_up: 10.0,
            lambda_down: 0.1,
            lambda_max: 1e16,
            lambda_restart: 1e-6,
            scaling: Scaling::Marquardt,
            norm: Norm::Two,
            step_tolerance: 1e-15,
            deadline: Deadline::none(),
        }
    }
}

/// The result of [`solve`]: the best point found and why the solve ended.
#[derive(Debug, Clone)]
pub struct Report<N: Dim>
where
    DefaultAllocator: Allocator<N>,
{
    /// The last accepted point (the start point if none was).
    pub x: OVector<f64, N>,
    /// Its residual norm (in [`Options::norm`]); `+∞` if not evaluable.
    pub residual_norm: f64,
    /// Iterations (Jacobian evaluations).
    pub iterations: usize,
    /// Residual evaluations, the start point's included.
    pub evaluations: usize,
    /// The damping at the end.
    pub lambda: f64,
    /// Why the solve ended.
    pub stop: Stop,
}

impl<N: Dim> Report<N>
where
    DefaultAllocator: Allocator<N>,
{
    /// `true` if the solve converged.
    pub fn converged(&self) -> bool {
        self.stop.converged()
    }
}

/// A residual `r: ℝⁿ → ℝᵐ` and its Jacobian. Either may return `None` where
/// it cannot be evaluated (a trial point off the domain); a trial point
/// whose residual is `None` or not finite is rejected like one that
/// increases the residual.
pub trait Problem<M: Dim, N: Dim>
where
    DefaultAllocator: Allocator<M> + Allocator<N> + Allocator<M, N>,
{
    /// `r(x)`.
    fn residual(&mut self, x: &OVector<f64, N>) -> Option<OVector<f64, M>>;
    /// `J(x) = ∂r/∂x`, given `r = r(x)` (which some problems reuse).
    fn jacobian(&mut self, x: &OVector<f64, N>, r: &OVector<f64, M>) -> Option<OMatrix<f64, M, N>>;
}

/// A [`Problem`] made of two closures.
#[derive(Debug, Clone)]
pub struct FnProblem<R, J> {
    residual: R,
    jacobian: J,
}

impl<R, J> FnProblem<R, J> {
    /// The problem with residual `residual(x)` and Jacobian
    /// `jacobian(x, r(x))`.
    pub fn new(residual: R, jacobian: J) -> Self {
        FnProblem { residual, jacobian }
    }
}

impl<M: Dim, N: Dim, R, J> Problem<M, N> for FnProblem<R, J>
where
    DefaultAllocator: Allocator<M> + Allocator<N> + Allocator<M, N>,
    R: FnMut(&OVector<f64, N>) -> Option<OVector<f64, M>>,
    J: FnMut(&OVector<f64, N>, &OVector<f64, M>) -> Option<OMatrix<f64, M, N>>,
{
    fn residual(&mut self, x: &OVector<f64, N>) -> Option<OVector<f64, M>> {
        (self.residual)(x)
    }
    fn jacobian(&mut self, x: &OVector<f64, N>, r: &OVector<f64, M>) -> Option<OMatrix<f64, M, N>> {
        (self.jacobian)(x, r)
    }
}

fn norm_of<M: Dim>(r: &OVector<f64, M>, norm: Norm) -> f64
where
    DefaultAllocator: Allocator<M>,
{
    let v = match norm {
        Norm::Two => r.norm(),
        Norm::Max => r.amax(),
    };
    if r.iter().all(|c| c.is_finite()) {
        v
    } else {
        f64::INFINITY
    }
}

/// The undamped step `J δ = −r` of a square system, by LU with partial
/// pivoting (through a dynamic copy, as nalgebra's LU wants a square type).
fn newton_step<M: Dim, N: Dim>(
    jac: &OMatrix<f64, M, N>,
    r: &OVector<f64, M>,
) -> Option<OVector<f64, N>>
where
    DefaultAllocator: Allocator<M> + Allocator<N> + Allocator<M, N>,
{
    let n = jac.ncols();
    let j = nalgebra::DMatrix::from_iterator(n, n, jac.iter().copied());
    let rhs = nalgebra::DVector::from_iterator(n, r.iter().map(|v| -v));
    let d = j.lu().solve(&rhs)?;
    Some(OVector::<f64, N>::from_iterator_generic(
        N::from_usize(n),
        nalgebra::U1,
        d.iter().copied(),
    ))
}

/// A point of the standard problem: `x`, its residual and its norm, and
/// whether the step that reached it was below the step tolerance.
struct At<M: Dim, N: Dim>
where
    DefaultAllocator: Allocator<M> + Allocator<N>,
{
    x: OVector<f64, N>,
    r: OVector<f64, M>,
    f: f64,
    small_step: bool,
}

/// The linearization of the standard problem.
struct Lin<M: Dim, N: Dim>
where
    DefaultAllocator: Allocator<M> + Allocator<N> + Allocator<M, N> + Allocator<N, N>,
{
    jac: OMatrix<f64, M, N>,
    a: OMatrix<f64, N, N>,
    g: OVector<f64, N>,
}

/// A [`Problem`] with [`Options`] as a [`Damped`] problem for the one
/// iteration of [`damped::iterate`].
struct Standard<'a, M, N, P: ?Sized> {
    problem: &'a mut P,
    opts: &'a Options,
    evaluations: usize,
    dims: std::marker::PhantomData<(M, N)>,
}

impl<M, N, P> Damped for Standard<'_, M, N, P>
where
    M: Dim,
    N: Dim,
    P: Problem<M, N> + ?Sized,
    DefaultAllocator:
        Allocator<M> + Allocator<N> + Allocator<M, N> + Allocator<N, N> + Allocator<N, M>,
{
    type Point = At<M, N>;
    type Linear = Lin<M, N>;

    fn merit(&self, p: &At<M, N>) -> f64 {
        p.f
    }

    fn converged(&self, p: &At<M, N>) -> bool {
        p.f <= self.opts.tolerance
    }

    fn check(&self, _iteration: usize, p: &At<M, N>, _start: f64) -> Option<Stop> {
        p.small_step.then_some(Stop::Stalled)
    }

    fn linearize(&mut self, p: &At<M, N>) -> Result<Lin<M, N>, Stop> {
        let jac = self.problem.jacobian(&p.x, &p.r).ok_or(Stop::Stalled)?;
        let jt = jac.transpose();
        let a = &jt * &jac;
        let g = &jt * &p.r;
        if g.iter().all(|v| *v == 0.0) {
            // A stationary point of ‖r‖² that is no root: no direction
            // descends. A zero Jacobian is singular; otherwise stalled.
            return Err(if jac.iter().all(|v| *v == 0.0) {
                Stop::Singular
            } else {
                Stop::Stalled
            });
        }
        Ok(Lin { jac, a, g })
    }

    fn trial(&mut self, p: &At<M, N>, lin: &Lin<M, N>, lambda: f64) -> Trial<At<M, N>> {
        let delta = if lambda == 0.0 && p.x.nrows() == p.r.nrows() {
            newton_step(&lin.jac, &p.r)
        } else {
            let mut m = lin.a.clone();
            for i in 0..m.nrows() {
                let d = match self.opts.scaling {
                    Scaling::Identity => 1.0,
                    Scaling::Marquardt => m[(i, i)].max(1e-300),
                };
                m[(i, i)] += lambda * d;
            }
            m.cholesky().map(|c| c.solve(&(-&lin.g)))
        };
        let Some(delta) = delta.filter(|d| d.iter().all(|c| c.is_finite())) else {
            return Trial::Unsolvable;
        };
        let x = &p.x + &delta;
        self.evaluations += 1;
        let Some(r) = self.problem.residual(&x) else {
            return Trial::NotEvaluable;
        };
        let f = norm_of(&r, self.opts.norm);
        let small_step = delta.norm() <= self.opts.step_tolerance * (1.0 + p.x.norm());
        Trial::Point(At {
            x,
            r,
            f,
            small_step,
        })
    }

    fn accept(&self, current: &At<M, N>, trial: &At<M, N>) -> bool {
        trial.f < current.f
    }
}

/// Solve `r(x) = 0` (or minimize ‖r‖²) from `x0`; see the module docs.
/// This is [`damped::iterate`] on the problem's residual and Jacobian with
/// the damping schedule of `opts`.
pub fn solve<M, N, P>(problem: &mut P, x0: OVector<f64, N>, opts: &Options) -> Report<N>
where
    M: Dim,
    N: Dim,
    P: Problem<M, N> + ?Sized,
    DefaultAllocator:
        Allocator<M> + Allocator<N> + Allocator<M, N> + Allocator<N, N> + Allocator<N, M>,
{
    let lambda = opts.lambda.max(0.0);
    let start = problem
        .residual(&x0)
        .map(|r| (norm_of(&r, opts.norm), r))
        .filter(|(f, _)| f.is_finite());
    let Some((f, r)) = start else {
        return Report {
            x: x0,
            residual_norm: f64::INFINITY,
            iterations: 0,
            evaluations: 1,
            lambda,
            stop: Stop::NotEvaluable,
        };
    };
    let schedule = Schedule {
        max_iterations: opts.max_iterations,
        max_trials: usize::MAX,
        lambda,
        restart: None,
        up: opts.lambda_up,
        up_add: 0.0,
        from_zero: opts.lambda_restart,
        down: opts.lambda_down,
        lambda_min: 0.0,
        lambda_max: opts.lambda_max,
        deadline: opts.deadline,
    };
    let mut standard = Standard {
        problem,
        opts,
        evaluations: 1,
        dims: std::marker::PhantomData,
    };
    let start = At {
        x: x0,
        r,
        f,
        small_step: false,
    };
    let out = damped::iterate(&mut standard, start, &schedule);
    // A first linearization that fails means the start is not evaluable.
    let stop = if out.iterations == 0 && out.stop == Stop::Stalled && out.trials == 0 {
        Stop::NotEvaluable
    } else {
        out.stop
    };
    Report {
        residual_norm: out.point.f,
        x: out.point.x,
        iterations: out.iterations,
        evaluations: standard.evaluations,
        lambda: out.lambda,
        stop,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector, Matrix1, Matrix2, Vector1, Vector2};

    fn circle_line() -> impl Problem<nalgebra::U2, nalgebra::U2> {
        FnProblem::new(
            |v: &Vector2<f64>| Some(Vector2::new(v.x * v.x + v.y * v.y - 4.0, v.x - v.y)),
            |v: &Vector2<f64>, _: &Vector2<f64>| {
                Some(Matrix2::new(2.0 * v.x, 2.0 * v.y, 1.0, -1.0))
            },
        )
    }

    #[test]
    fn newton_converges_quadratically() {
        let rep = solve(
            &mut circle_line(),
            Vector2::new(3.0, 0.1),
            &Options::default(),
        );
        assert_eq!(rep.stop, Stop::Converged);
        assert!(rep.iterations < 10, "{rep:?}");
        assert!((rep.x - Vector2::repeat(2f64.sqrt())).norm() < 1e-12);
    }

    #[test]
    fn damped_start_and_dynamic_sizes_agree() {
        let opts = Options {
            lambda: 1e-3,
            ..Options::default()
        };
        let a = solve(&mut circle_line(), Vector2::new(3.0, 0.1), &opts);
        let mut dynp = FnProblem::new(
            |v: &DVector<f64>| {
                Some(DVector::from_vec(vec![
                    v[0] * v[0] + v[1] * v[1] - 4.0,
                    v[0] - v[1],
                ]))
            },
            |v: &DVector<f64>, _: &DVector<f64>| {
                Some(DMatrix::from_row_slice(
                    2,
                    2,
                    &[2.0 * v[0], 2.0 * v[1], 1.0, -1.0],
                ))
            },
        );
        let b = solve(&mut dynp, DVector::from_vec(vec![3.0, 0.1]), &opts);
        assert!(a.converged() && b.converged());
        assert!((a.x[0] - b.x[0]).abs() < 1e-14 && (a.x[1] - b.x[1]).abs() < 1e-14);
    }

    #[test]
    fn a_minimum_that_is_no_root_stalls() {
        // r(x) = x² + 1 has its least |r| at x = 0 and no root.
        let mut p = FnProblem::new(
            |v: &Vector1<f64>| Some(Vector1::new(v.x * v.x + 1.0)),
            |v: &Vector1<f64>, _: &Vector1<f64>| Some(Matrix1::new(2.0 * v.x)),
        );
        let rep = solve(&mut p, Vector1::new(1.0), &Options::default());
        assert!(
            matches!(
                rep.stop,
                Stop::Stalled | Stop::MaxIterations | Stop::Singular
            ),
            "{rep:?}"
        );
        assert!(rep.residual_norm >= 1.0 && rep.x.x.abs() < 1e-3);
    }

    #[test]
    fn not_evaluable_and_deadline() {
        let mut p = FnProblem::new(
            |_: &Vector1<f64>| None::<Vector1<f64>>,
            |_: &Vector1<f64>, _: &Vector1<f64>| None::<Matrix1<f64>>,
        );
        assert_eq!(
            solve(&mut p, Vector1::new(1.0), &Options::default()).stop,
            Stop::NotEvaluable
        );
        let opts = Options {
            deadline: Deadline::after_secs(Some(0.0)),
            ..Options::default()
        };
        assert_eq!(
            solve(&mut circle_line(), Vector2::new(3.0, 0.1), &opts).stop,
            Stop::Deadline
        );
    }

    #[test]
    fn singular_jacobian_is_reported() {
        let mut p = FnProblem::new(
            |v: &Vector2<f64>| Some(Vector2::new(v.x + v.y - 1.0, v.x + v.y - 3.0)),
            |_: &Vector2<f64>, _: &Vector2<f64>| Some(Matrix2::new(0.0, 0.0, 0.0, 0.0)),
        );
        let rep = solve(&mut p, Vector2::new(0.0, 0.0), &Options::default());
        assert_eq!(rep.stop, Stop::Singular);
    }
}
