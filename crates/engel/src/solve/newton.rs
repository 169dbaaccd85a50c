//! The local solvers of the covector chart: Levenberg–Marquardt with a
//! step-size limit and a positivity constraint ([`lm_core`]), and full
//! Newton steps with column equilibration ([`scaled_newton_step`],
//! [`newton_polish`], and the step-halving Newton of the other charts,
//! [`newton_halving`]).
//!
//! Both run on the one damped iteration of the workspace,
//! [`hitch_core::lm::damped::iterate`]: [`lm_core`] as the [`Marquardt`]
//! problem, the Newton methods as the [`Halving`] problem (a line search
//! `h = 1, ½, ¼, …` on the column-equilibrated Newton step). They keep
//! their own arithmetic inside `linearize`/`trial`: the max norm of the
//! *unweighted* rows as the convergence test while stepping on the
//! weighted ones, the damping μ(diag JᵀJ + 1e-12) with an LU solve, a step
//! radius that grows with |ĉ| and √|α̂|, halving a coordinate that would
//! turn non-positive, and (Newton) the relative length change of the last
//! step computed — the length-convergence test of the certificate. The
//! Marquardt damping μ is owned by the problem, not by the driver's λ: it
//! moves by μ/5 on an accepted step (a division, which no multiplicative
//! schedule reproduces bit for bit) and by ×10 after a singular solve but
//! ×8 after a refused trial.

use super::normal::{W, norm_inf, residual_w, unweighted};
use crate::covector::wrap;
use crate::group::Point;
use hitch_core::lm::Stop;
use hitch_core::lm::damped::{self, Damped, Outcome, Schedule, Trial};

/// A residual with its Jacobian columns.
pub(super) type ResidualFn<'a> = dyn Fn(&W) -> Option<(Point, [Point; 4])> + 'a;

/// One Newton step `d` solving `J d = −r` for a 4 × 4 Jacobian given by its
/// columns `j[k] = ∂r/∂w_k`, with column equilibration (each column scaled
/// by 1/‖column‖∞ before the LU solve, the step scaled back after): the
/// columns of the blown-up Jacobians differ by many orders of magnitude.
/// `None` when the scaled matrix is singular.
pub(super) fn scaled_newton_step(j: &[Point; 4], r: &Point) -> Option<[f64; 4]> {
    use nalgebra::{Matrix4, Vector4};
    let mut cs = [1.0; 4];
    for (k, col) in j.iter().enumerate() {
        let n = norm_inf(col);
        if n > 0.0 && n.is_finite() {
            cs[k] = 1.0 / n;
        }
    }
    let jm = Matrix4::from_fn(|i, k| j[k][i] * cs[k]);
    let d = jm.lu().solve(&Vector4::from_fn(|i, _| -r[i]))?;
    Some([d[0] * cs[0], d[1] * cs[1], d[2] * cs[2], d[3] * cs[3]])
}

pub(super) struct Lm {
    pub(super) w: W,
    pub(super) res: f64,
    pub(super) iterations: usize,
}

/// Levenberg–Marquardt on r(w) = δ_T G(θ, ĉ, α̂) − q.
pub(super) fn lm(w0: W, q: Point, max_it: usize) -> Option<Lm> {
    lm_weighted(w0, q, max_it, [1.0; 4])
}
/// Levenberg–Marquardt on diag(rw) r(w); the returned `res` is unweighted.
pub(super) fn lm_weighted(w0: W, q: Point, max_it: usize, rw: [f64; 4]) -> Option<Lm> {
    lm_core(w0, max_it, rw, |w| residual_w(*w, q, rw), 3, true)
}

/// A point of the chart solvers: the unknowns, the (weighted) residual and
/// its Jacobian columns there, and the residual's max norm.
pub(super) struct At {
    pub(super) w: W,
    pub(super) r: Point,
    j: [Point; 4],
    pub(super) cost: f64,
}

impl At {
    fn of<F: Fn(&W) -> Option<(Point, [Point; 4])>>(f: &F, w: W) -> Option<At> {
        let (r, j) = f(&w)?;
        Some(At {
            w,
            r,
            j,
            cost: norm_inf(&r),
        })
    }
}

/// A point of [`Marquardt`]: whether the trial that reached it is accepted
/// (decided where the damping moves), and whether its step was below
/// rounding (which ends the solve).
struct LmPoint {
    at: At,
    ok: bool,
    small: bool,
}

/// [`lm_core`] as a [`Damped`] problem; `mu` is its damping (module docs).
struct Marquardt<F> {
    f: F,
    rw: [f64; 4],
    pos: usize,
    mu: f64,
}

impl<F: Fn(&W) -> Option<(Point, [Point; 4])>> Damped for Marquardt<F> {
    type Point = LmPoint;
    /// JᵀJ and Jᵀr.
    type Linear = (nalgebra::Matrix4<f64>, nalgebra::Vector4<f64>);

    fn merit(&self, p: &LmPoint) -> f64 {
        p.at.cost
    }

    fn converged(&self, p: &LmPoint) -> bool {
        !p.small && unweighted(&p.at.r, self.rw) <= 1e-15
    }

    fn check(&self, _iteration: usize, p: &LmPoint, _start: f64) -> Option<Stop> {
        p.small.then_some(Stop::Stalled)
    }

    fn linearize(&mut self, p: &LmPoint) -> Result<Self::Linear, Stop> {
        use nalgebra::{Matrix4, Vector4};
        let (r, j) = (&p.at.r, &p.at.j);
        let jm = Matrix4::from_fn(|i, k| j[k][i]);
        let rv = Vector4::from_fn(|i, _| r[i]);
        Ok((jm.transpose() * jm, jm.transpose() * rv))
    }

    fn trial(&mut self, p: &LmPoint, (jtj, g): &Self::Linear, _lambda: f64) -> Trial<LmPoint> {
        let w = p.at.w;
        let mut a = *jtj;
        for d in 0..4 {
            a[(d, d)] += self.mu * (jtj[(d, d)] + 1e-12);
        }
        let Some(step) = a.lu().solve(&(-g)) else {
            self.mu *= 10.0;
            return Trial::Unsolvable;
        };
        // Trust region on the step, and T > 0.
        let mut sc = 1.0_f64;
        let size = step.amax();
        let lim = 2.0 + 0.5 * w[1].abs().max(w[2].abs().sqrt());
        if size > lim {
            sc = lim / size;
        }
        let mut nw = [
            w[0] + sc * step[0],
            w[1] + sc * step[1],
            w[2] + sc * step[2],
            w[3] + sc * step[3],
        ];
        if nw[self.pos] <= 0.0 {
            nw[self.pos] = 0.5 * w[self.pos];
        }
        let Some(at) = At::of(&self.f, nw) else {
            self.mu *= 8.0;
            return Trial::NotEvaluable;
        };
        let ok = at.cost < p.at.cost || unweighted(&at.r, self.rw) <= 1e-15;
        let small = ok && (0..4).all(|i| (nw[i] - w[i]).abs() <= 1e-15 * (1.0 + w[i].abs()));
        if ok {
            self.mu = (self.mu / 5.0).max(1e-12);
        } else {
            self.mu *= 8.0;
        }
        Trial::Point(LmPoint { at, ok, small })
    }

    fn accept(&self, _current: &LmPoint, trial: &LmPoint) -> bool {
        trial.ok
    }
}

/// Levenberg–Marquardt on a residual function `f` (already weighted by
/// `rw`); unknown `pos` must stay positive; `wrap0` wraps `w[0]` at the end.
/// Converged when the unweighted residual is ≤ 1e-15, at most `max_it`
/// iterations (the convergence test counts as one) of at most 12 trials;
/// an accepted step below rounding ends it. `None` if `f(w0)` is not
/// evaluable.
pub(super) fn lm_core<F>(
    w0: W,
    max_it: usize,
    rw: [f64; 4],
    f: F,
    pos: usize,
    wrap0: bool,
) -> Option<Lm>
where
    F: Fn(&W) -> Option<(Point, [Point; 4])>,
{
    let at = At::of(&f, w0)?;
    let mut problem = Marquardt {
        f,
        rw,
        pos,
        mu: 1e-6,
    };
    // The driver's λ is unused (μ is the problem's), so it stays at 0.
    let schedule = Schedule {
        max_iterations: max_it,
        max_trials: 12,
        lambda: 0.0,
        restart: None,
        up: 1.0,
        up_add: 0.0,
        from_zero: 0.0,
        down: 1.0,
        lambda_min: 0.0,
        lambda_max: f64::INFINITY,
        deadline: hitch_core::Deadline::none(),
    };
    let start = LmPoint {
        at,
        ok: true,
        small: false,
    };
    let out = damped::iterate(&mut problem, start, &schedule);
    // The convergence test at the start of an iteration counts as one.
    let iterations = if out.stop == Stop::Converged && out.iterations < max_it {
        out.iterations + 1
    } else {
        out.iterations
    };
    let mut w = out.point.at.w;
    if wrap0 {
        w[0] = wrap(w[0]);
    }
    Some(Lm {
        w,
        res: unweighted(&out.point.at.r, rw),
        iterations,
    })
}

/// Newton with step halving as a [`Damped`] problem ([`newton_halving`]):
/// `λ` is the step fraction h.
struct Halving<F, S> {
    f: F,
    inside: fn(&W) -> bool,
    at_step: S,
    est: f64,
}

impl<F, S> Damped for Halving<F, S>
where
    F: Fn(&W) -> Option<(Point, [Point; 4])>,
    S: FnMut(&At, &[f64; 4]) -> (f64, Option<Stop>),
{
    type Point = At;
    type Linear = [f64; 4];

    fn merit(&self, p: &At) -> f64 {
        p.cost
    }

    fn converged(&self, _p: &At) -> bool {
        false
    }

    fn linearize(&mut self, p: &At) -> Result<[f64; 4], Stop> {
        let d = scaled_newton_step(&p.j, &p.r).ok_or(Stop::Singular)?;
        let (est, stop) = (self.at_step)(p, &d);
        self.est = est;
        stop.map_or(Ok(d), Err)
    }

    fn trial(&mut self, p: &At, d: &[f64; 4], h: f64) -> Trial<At> {
        let w = p.w;
        let nw = [
            w[0] + h * d[0],
            w[1] + h * d[1],
            w[2] + h * d[2],
            w[3] + h * d[3],
        ];
        if !(self.inside)(&nw) {
            return Trial::NotEvaluable;
        }
        At::of(&self.f, nw).map_or(Trial::NotEvaluable, Trial::Point)
    }
}

/// Column-equilibrated Newton ([`scaled_newton_step`]) on `f` from `w0`:
/// at most `max_it` steps, each accepted when its max-norm residual is
/// below the current one, trying h = 1, ½, ¼, … (`trials` of them) inside
/// the domain `inside`. `at_step(point, step)` runs on every step computed,
/// before it is tried: it returns the step's estimate (kept: the estimate
/// of the last step computed is returned) and, if the solve must stop
/// there, why. `None` if `f(w0)` is not evaluable.
pub(super) fn newton_halving<F, S>(
    w0: W,
    (max_it, trials): (usize, usize),
    f: F,
    inside: fn(&W) -> bool,
    at_step: S,
) -> Option<(Outcome<At>, f64)>
where
    F: Fn(&W) -> Option<(Point, [Point; 4])>,
    S: FnMut(&At, &[f64; 4]) -> (f64, Option<Stop>),
{
    let start = At::of(&f, w0)?;
    let mut problem = Halving {
        f,
        inside,
        at_step,
        est: f64::INFINITY,
    };
    let schedule = Schedule {
        max_trials: trials,
        ..Schedule::line_search(max_it)
    };
    let out = damped::iterate(&mut problem, start, &schedule);
    Some((out, problem.est))
}

/// Full Newton steps on the row-weighted residual from w₀ while the weighted
/// residual falls. Returns the final point, its unweighted residual and the
/// relative length correction |δT|/T of the Newton step computed there (a
/// first-order estimate of the remaining length error: the length is only
/// accepted as converged when this is ≤ [`crate::prec::LENGTH_CONVERGED`]).
pub(super) fn newton_polish(w0: W, q: Point, rw: [f64; 4], steps: usize) -> Option<(W, f64, f64)> {
    let (out, est) = newton_halving(
        w0,
        (steps, 1),
        |w: &W| residual_w(*w, q, rw),
        |w| w[3] > 0.0,
        |p, d| {
            let est = (d[3] / p.w[3]).abs();
            if !est.is_finite() {
                (f64::INFINITY, Some(Stop::Stalled))
            } else if est <= 1e-15 {
                (est, Some(Stop::Converged))
            } else {
                (est, None)
            }
        },
    )?;
    let mut w = out.point.w;
    w[0] = wrap(w[0]);
    Some((w, unweighted(&out.point.r, rw), est))
}

/// A point of [`fit`]: the unknowns, the residual and its Jacobian columns
/// there, the norm of the fitted rows, and that of the previous iterate
/// (`+∞` at the start).
pub(super) struct Fit {
    pub(super) w: W,
    pub(super) r: Point,
    pub(super) j: [Point; 4],
    pub(super) m: f64,
    last: f64,
}

/// Plain Newton on some rows of a residual ([`fit`]): every step is taken,
/// and the solve ends on the problem's tests.
pub(super) struct Fitting<'a> {
    /// The residual and its Jacobian columns.
    pub(super) f: &'a ResidualFn<'a>,
    /// The norm of the fitted rows of a residual.
    pub(super) norm: &'a dyn Fn(&Point) -> f64,
    /// Converged, from the norm `m` and the previous one `last`.
    pub(super) converged: &'a dyn Fn(f64, f64) -> bool,
    /// Give up at iteration `it` with norms `m`, `last` (after the
    /// convergence test).
    pub(super) give_up: &'a dyn Fn(usize, f64, f64) -> bool,
    /// The next iterate, or why there is none ([`Stop::Singular`]: the
    /// linear solve failed; [`Stop::Abandoned`]: it left the domain).
    pub(super) step: &'a dyn Fn(&Fit) -> Result<W, Stop>,
}

impl Damped for Fitting<'_> {
    type Point = Fit;
    type Linear = W;

    fn merit(&self, p: &Fit) -> f64 {
        p.m
    }

    fn converged(&self, p: &Fit) -> bool {
        (self.converged)(p.m, p.last)
    }

    fn check(&self, iteration: usize, p: &Fit, _start: f64) -> Option<Stop> {
        (self.give_up)(iteration, p.m, p.last).then_some(Stop::Abandoned)
    }

    fn linearize(&mut self, p: &Fit) -> Result<W, Stop> {
        (self.step)(p)
    }

    fn trial(&mut self, p: &Fit, next: &W, _lambda: f64) -> Trial<Fit> {
        match (self.f)(next) {
            Some((r, j)) => Trial::Point(Fit {
                w: *next,
                r,
                j,
                m: (self.norm)(&r),
                last: p.m,
            }),
            None => Trial::Abandon,
        }
    }

    fn accept(&self, _current: &Fit, _trial: &Fit) -> bool {
        true
    }
}

/// Run the plain Newton of `problem` from `w0` for at most `max_it`
/// iterations on `hitch_core::lm::damped`; `None` if `f(w0)` is not
/// evaluable.
pub(super) fn fit(w0: W, max_it: usize, problem: &mut Fitting<'_>) -> Option<Outcome<Fit>> {
    let (r, j) = (problem.f)(&w0)?;
    let start = Fit {
        w: w0,
        r,
        j,
        m: (problem.norm)(&r),
        last: f64::INFINITY,
    };
    let schedule = Schedule {
        max_trials: 1,
        ..Schedule::line_search(max_it)
    };
    Some(damped::iterate(problem, start, &schedule))
}
