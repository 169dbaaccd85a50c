//! The Levenberg–Marquardt of both solvers: their boundary equations in
//! three unknowns as a [`hitch_core::lm::damped::Damped`] problem
//! ([`Lm3`], run by [`solve`] on `hitch_core::lm::damped::iterate`), with
//! the 3 × 3 linear algebra (normal equations, a damped step by Cramer's
//! rule).
//!
//! Each solver states its equations as an [`Equations`]: the residual at
//! z, the Jacobian, its own step limit and clamps, and when an accepted
//! iterate abandons the solve; the damping schedule (`μ` from `1e-8`,
//! `μ·10 + 1e-6` on a refusal, `max(μ·0.1, 1e-12)` on acceptance) and the
//! loop are the core's.

use hitch_core::Deadline;
use hitch_core::lm::Stop;
use hitch_core::lm::damped::{self, Damped, Schedule, Trial};

/// A point of [`Lm3`]: the unknowns, what the equations cache there, the
/// residual and its squared norm.
pub(crate) struct At<E> {
    pub(crate) z: [f64; 3],
    pub(crate) e: E,
    pub(crate) r: [f64; 3],
    pub(crate) nr: f64,
}

/// Boundary equations in three unknowns z.
pub(crate) trait Equations {
    /// What the equations cache at a point (the extremal, its end state).
    type Ext;
    /// The cache and the residual at z, or `None` outside the domain.
    fn eval(&self, z: [f64; 3]) -> Option<(Self::Ext, [f64; 3])>;
    /// The Jacobian ∂r/∂z (rows: residual, columns: unknowns) at `p`, or
    /// `None` when it cannot be evaluated (the solve fails).
    fn jacobian(&self, p: &At<Self::Ext>) -> Option<[[f64; 3]; 3]>;
    /// The trial unknowns from z and the damped step d (step limit, clamps).
    fn next(&self, z: [f64; 3], d: [f64; 3]) -> [f64; 3];
    /// `true` if the trial `q`, which lowers the residual, abandons the
    /// solve (it is beyond where an answer could be accepted).
    fn abandon(&self, q: &At<Self::Ext>) -> bool {
        let _ = q;
        false
    }
    /// `true` if the solve gives up at the start of iteration `it` (after
    /// the convergence test); `nr0` is the start's squared residual.
    fn give_up(&self, it: usize, p: &At<Self::Ext>, nr0: f64) -> bool {
        let _ = (it, p, nr0);
        false
    }
}

/// [`Equations`] with a tolerance as a [`Damped`] problem: converged when
/// |r| < tol/100, a trial accepted when it lowers |r|.
pub(crate) struct Lm3<'a, Q> {
    eq: &'a Q,
    tol: f64,
}

impl<Q: Equations> Damped for Lm3<'_, Q> {
    type Point = At<Q::Ext>;
    type Linear = ([[f64; 3]; 3], [f64; 3]);

    fn merit(&self, p: &Self::Point) -> f64 {
        p.nr
    }

    fn converged(&self, p: &Self::Point) -> bool {
        p.nr.sqrt() < 0.01 * self.tol
    }

    fn linearize(&mut self, p: &Self::Point) -> Result<Self::Linear, Stop> {
        let j = self.eq.jacobian(p).ok_or(Stop::NotEvaluable)?;
        Ok(normal_equations(&j, &p.r))
    }

    fn trial(&mut self, p: &Self::Point, lin: &Self::Linear, mu: f64) -> Trial<Self::Point> {
        let Some(d) = damped_step(&lin.0, lin.1, mu) else {
            return Trial::Unsolvable;
        };
        let Some(q) = at(self.eq, self.eq.next(p.z, d)) else {
            return Trial::NotEvaluable;
        };
        if q.nr < p.nr && self.eq.abandon(&q) {
            return Trial::Abandon;
        }
        Trial::Point(q)
    }

    fn check(&self, it: usize, p: &Self::Point, nr0: f64) -> Option<Stop> {
        self.eq.give_up(it, p, nr0).then_some(Stop::Abandoned)
    }
}

fn at<Q: Equations>(eq: &Q, z: [f64; 3]) -> Option<At<Q::Ext>> {
    let (e, r) = eq.eval(z)?;
    let nr = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    Some(At { z, e, r, nr })
}

/// Levenberg–Marquardt on `eq` from z0: at most `max_iterations`
/// linearizations and `max_trials` damping values per iteration; the last
/// accepted point if its max |residual| ≤ tol, else the reason it is none
/// ([`Stop::Abandoned`], [`Stop::NotEvaluable`] for a start or Jacobian
/// outside the domain, or the stop of a run that ended short of tol).
pub(crate) fn solve<Q: Equations>(
    eq: &Q,
    z0: [f64; 3],
    tol: f64,
    max_iterations: usize,
    max_trials: usize,
) -> Result<At<Q::Ext>, Stop> {
    let start = at(eq, z0).ok_or(Stop::NotEvaluable)?;
    let schedule = Schedule {
        max_iterations,
        max_trials,
        lambda: 1e-8,
        restart: None,
        up: 10.0,
        up_add: 1e-6,
        from_zero: 1e-6,
        down: 0.1,
        lambda_min: 1e-12,
        lambda_max: f64::INFINITY,
        deadline: Deadline::none(),
    };
    let out = damped::iterate(&mut Lm3 { eq, tol }, start, &schedule);
    if matches!(out.stop, Stop::Abandoned | Stop::NotEvaluable) {
        return Err(out.stop);
    }
    let worst = out.point.r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if worst <= tol {
        Ok(out.point)
    } else {
        Err(out.stop)
    }
}

/// Gauss–Newton normal equations of a 3 × 3 system: `A = JᵀJ`, `g = −Jᵀr`.
fn normal_equations(j: &[[f64; 3]; 3], r: &[f64; 3]) -> ([[f64; 3]; 3], [f64; 3]) {
    let mut a = [[0.0; 3]; 3];
    let mut g = [0.0; 3];
    for i in 0..3 {
        for k in 0..3 {
            a[i][k] = j[0][i] * j[0][k] + j[1][i] * j[1][k] + j[2][i] * j[2][k];
        }
        g[i] = -(j[0][i] * r[0] + j[1][i] * r[1] + j[2][i] * r[2]);
    }
    (a, g)
}

/// One Levenberg–Marquardt step: solves `(A + μ diag A + 1e-30 I) d = g`
/// (Marquardt's scaling of the damping); `None` when singular.
fn damped_step(a: &[[f64; 3]; 3], g: [f64; 3], mu: f64) -> Option<[f64; 3]> {
    let mut m = *a;
    for (i, row) in m.iter_mut().enumerate() {
        row[i] += mu * a[i][i] + 1e-30;
    }
    solve3(&m, g)
}

fn solve3(j: &[[f64; 3]; 3], r: [f64; 3]) -> Option<[f64; 3]> {
    let det = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(j);
    if !(d.abs() > 0.0) || !d.is_finite() {
        return None;
    }
    let mut out = [0.0; 3];
    for (c, o) in out.iter_mut().enumerate() {
        let mut m = *j;
        for row in 0..3 {
            m[row][c] = r[row];
        }
        *o = det(&m) / d;
    }
    out.iter().all(|v| v.is_finite()).then_some(out)
}

/// The forward-difference Jacobian at z with residual r: column c steps
/// `z[c]` by `step(c, z[c])` and evaluates the residual by `eval(c, z')`;
/// `None` if an evaluation fails.
pub(crate) fn forward_jacobian(
    z: [f64; 3],
    r: &[f64; 3],
    step: impl Fn(usize, f64) -> f64,
    mut eval: impl FnMut(usize, [f64; 3]) -> Option<[f64; 3]>,
) -> Option<[[f64; 3]; 3]> {
    let mut j = [[0.0; 3]; 3];
    for c in 0..3 {
        let h = step(c, z[c]);
        let mut zp = z;
        zp[c] += h;
        let rp = eval(c, zp)?;
        for row in 0..3 {
            j[row][c] = (rp[row] - r[row]) / h;
        }
    }
    Some(j)
}

/// The step d scaled down (direction kept) so that `|d[i]| ≤ bound[i]`.
pub(crate) fn limit_step(mut d: [f64; 3], bound: [f64; 3]) -> [f64; 3] {
    let lim = (d[0].abs() / bound[0])
        .max(d[1].abs() / bound[1])
        .max(d[2].abs() / bound[2]);
    if lim > 1.0 {
        d.iter_mut().for_each(|v| *v /= lim);
    }
    d
}
