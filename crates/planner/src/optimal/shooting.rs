//! Multiple and single shooting on the normal Hamiltonian system, and the
//! verification of a shot extremal by the adaptive simulator.

use hitch_core::Deadline;
use hitch_core::lm::Stop;
use hitch_core::lm::damped::{self, Damped, Schedule, Trial};
use hitch_trailer::{SimOptions, TrailerPose, TrailerRobot};
use nalgebra::{DMatrix, DVector, Matrix4};

use crate::PlannerError;
use crate::extremal::{Extremal, NODES, NodeLaw, flow, shoot, shoot_n};
use crate::prec::{NEWTON_TOL, SIM_TOL};

/// Segments of the multiple shooting (a divisor of `NODES` and of
/// `DIRECT_INTERVALS`).
pub(crate) const SEGMENTS: usize = 8;

/// Multiple shooting on `SEGMENTS` segments of the normal Hamiltonian
/// system (same RK4 steps as [`endpoint`](crate::optimal::endpoint)): unknowns `p(0)` and `(q, p)` at
/// the inner nodes, equations continuity at the inner nodes and
/// `q(1) = q₁`; Newton on the square system (LU of the central-difference
/// block Jacobian, backtracking), Levenberg–Marquardt where Newton does not
/// decrease the residual; started from `nodes` (e.g. [`Direct::nodes`](crate::optimal::Direct::nodes)). Returns the
/// converged `p(0)` (continuity and end residual `≤ 1e-11`).
pub fn multiple_shooting(
    robot: &TrailerRobot,
    q0: &TrailerPose,
    q1: &TrailerPose,
    nodes: &[[f64; 8]],
) -> Option<[f64; 4]> {
    multiple_shooting_until(robot, q0, q1, nodes, Deadline::none())
}

/// [`multiple_shooting`] under a deadline (checked before every
/// iteration; `None` once it has passed).
pub(crate) fn multiple_shooting_until(
    robot: &TrailerRobot,
    q0: &TrailerPose,
    q1: &TrailerPose,
    nodes: &[[f64; 8]],
    deadline: Deadline,
) -> Option<[f64; 4]> {
    if deadline.expired() {
        return None;
    }
    let m = SEGMENTS;
    if nodes.len() != m + 1 {
        return None;
    }
    let (lr, lt) = (robot.l_r(), robot.l_t());
    let steps = NODES / m;
    let nx = 8 * (m - 1) + 4;
    // x = (p(0), z_1, …, z_{m−1}).
    let mut x = nalgebra::DVector::zeros(nx);
    for i in 0..4 {
        x[i] = nodes[0][4 + i];
    }
    for j in 1..m {
        for i in 0..8 {
            x[4 + 8 * (j - 1) + i] = nodes[j][i];
        }
    }
    let q0a = q0.to_array();
    let start = |x: &nalgebra::DVector<f64>, j: usize| -> [f64; 8] {
        if j == 0 {
            [q0a[0], q0a[1], q0a[2], q0a[3], x[0], x[1], x[2], x[3]]
        } else {
            let o = 4 + 8 * (j - 1);
            std::array::from_fn(|i| x[o + i])
        }
    };
    let res = |x: &nalgebra::DVector<f64>, ends: &[[f64; 8]]| {
        let mut r = nalgebra::DVector::zeros(nx);
        for j in 0..m - 1 {
            let z = start(x, j + 1);
            for i in 0..8 {
                r[8 * j + i] = ends[j][i] - z[i];
            }
        }
        let e = ends[m - 1];
        let d = TrailerPose::new(e[0], e[1], e[2], e[3]).difference(q1);
        for i in 0..4 {
            r[8 * (m - 1) + i] = d[i];
        }
        r
    };
    let ends_of = |x: &nalgebra::DVector<f64>| -> Vec<[f64; 8]> {
        (0..m).map(|j| flow(lr, lt, start(x, j), steps)).collect()
    };
    let r = res(&x, &ends_of(&x));
    let mut problem = MultipleShooting {
        nx,
        res: |x: &DVector<f64>| res(x, &ends_of(x)),
        jacobian: |x: &DVector<f64>| {
            // Block structure, by central differences per segment.
            let mut jm = DMatrix::zeros(nx, nx);
            for j in 0..m {
                let z = start(x, j);
                let (cols, off) = if j == 0 { (4, 0) } else { (8, 4 + 8 * (j - 1)) };
                for c in 0..cols {
                    let k = if j == 0 { 4 + c } else { c };
                    let e = 1e-7 * (1.0 + z[k].abs());
                    let (mut za, mut zb) = (z, z);
                    za[k] += e;
                    zb[k] -= e;
                    let (fa, fb) = (flow(lr, lt, za, steps), flow(lr, lt, zb, steps));
                    let rows = if j < m - 1 { 8 } else { 4 };
                    for i in 0..rows {
                        jm[(8 * j + i, off + c)] = (fa[i] - fb[i]) / (2.0 * e);
                    }
                }
                if j >= 1 {
                    // −I for the node itself in the previous segment's equations.
                    for i in 0..8 {
                        jm[(8 * (j - 1) + i, off + i)] -= 1.0;
                    }
                }
            }
            jm
        },
        lambda: 1e-8,
        damped_last: false,
        normal: None,
    };
    let schedule = Schedule {
        deadline,
        ..indexed_trials(40, 6 + 10)
    };
    let out = damped::iterate(&mut problem, (x, r), &schedule);
    let (x, r) = out.point;
    match out.stop {
        Stop::NotEvaluable | Stop::Deadline => None,
        _ => (r.amax() <= 1e-9).then(|| [x[0], x[1], x[2], x[3]]),
    }
}

/// A schedule whose `λ` is the number of the trial in its iteration
/// (`1, 2, …, max_trials`): for problems that keep their own step length or
/// damping (a Newton phase, then Levenberg–Marquardt with `λ/10` on
/// acceptance, which `λ·down` cannot reproduce bit for bit).
fn indexed_trials(max_iterations: usize, max_trials: usize) -> Schedule {
    Schedule {
        max_iterations,
        max_trials,
        lambda: 1.0,
        restart: Some(1.0),
        up: 1.0,
        up_add: 1.0,
        down: 1.0,
        lambda_max: f64::INFINITY,
        ..Schedule::line_search(max_iterations)
    }
}

/// `true` for a finite residual of smaller norm.
fn decreases<D: nalgebra::Dim, S: nalgebra::storage::Storage<f64, D>>(
    trial: &nalgebra::Vector<f64, D, S>,
    current: &nalgebra::Vector<f64, D, S>,
) -> bool {
    trial.iter().all(|v| v.is_finite()) && trial.norm() < current.norm()
}

/// Multiple shooting as a [`Damped`] problem (see [`multiple_shooting`]):
/// the point is `(x, r(x))`; trials `1…6` of an iteration are the Newton
/// step of the square system (LU of `J`) at lengths `1, ½, …, 1/32`, trials
/// `7…16` Levenberg–Marquardt steps `(JᵀJ + λ·max diag(JᵀJ)) δ = −Jᵀr`
/// with the problem's own `λ` (×10 per refusal, `max(λ/10, 1e-15)` after
/// an accepted damped step, kept across iterations).
struct MultipleShooting<R, J> {
    nx: usize,
    res: R,
    jacobian: J,
    lambda: f64,
    /// The last trial formed was damped (so, at the next linearization,
    /// the accepted one was).
    damped_last: bool,
    /// `(JᵀJ, Jᵀr, max diag(JᵀJ))` at the current point, formed at the first
    /// damped trial.
    normal: Option<(DMatrix<f64>, DVector<f64>, f64)>,
}

/// The linearization of [`MultipleShooting`]: `J` and the Newton step.
struct ShootingLinear {
    jm: DMatrix<f64>,
    newton: Option<DVector<f64>>,
}

impl<R, J> Damped for MultipleShooting<R, J>
where
    R: Fn(&DVector<f64>) -> DVector<f64>,
    J: Fn(&DVector<f64>) -> DMatrix<f64>,
{
    type Point = (DVector<f64>, DVector<f64>);
    type Linear = ShootingLinear;

    fn merit(&self, p: &Self::Point) -> f64 {
        p.1.norm()
    }

    fn converged(&self, p: &Self::Point) -> bool {
        p.1.amax() <= 1e-11
    }

    fn check(&self, _: usize, p: &Self::Point, _: f64) -> Option<Stop> {
        (!p.1.amax().is_finite()).then_some(Stop::NotEvaluable)
    }

    fn linearize(&mut self, p: &Self::Point) -> Result<ShootingLinear, Stop> {
        if std::mem::take(&mut self.damped_last) {
            self.lambda = (self.lambda / 10.0).max(1e-15);
        }
        self.normal = None;
        let jm = (self.jacobian)(&p.0);
        // Newton on the square system (LU of J, not of JᵀJ, whose
        // condition number is squared), backtracking on the step length.
        let newton = jm.clone().lu().solve(&(-&p.1));
        Ok(ShootingLinear { jm, newton })
    }

    fn trial(&mut self, p: &Self::Point, lin: &ShootingLinear, k: f64) -> Trial<Self::Point> {
        let (x, r) = p;
        let k = k as usize;
        if k <= 6 {
            let Some(dn) = &lin.newton else {
                return Trial::Unsolvable;
            };
            let t = 0.5f64.powi(k as i32 - 1);
            let xn = x + dn * t;
            let rn = (self.res)(&xn);
            return Trial::Point((xn, rn));
        }
        if k > 7 {
            self.lambda *= 10.0;
        }
        self.damped_last = true;
        let (jtj, g, scale) = self.normal.get_or_insert_with(|| {
            let jt = lin.jm.transpose();
            let jtj = &jt * &lin.jm;
            let g = &jt * r;
            let scale = jtj.diagonal().amax().max(1e-300);
            (jtj, g, scale)
        });
        let mut a = jtj.clone();
        for i in 0..self.nx {
            a[(i, i)] += self.lambda * *scale;
        }
        let Some(d) = a.lu().solve(&(-&*g)) else {
            return Trial::Unsolvable;
        };
        let xn = x + d;
        let rn = (self.res)(&xn);
        Trial::Point((xn, rn))
    }

    fn accept(&self, current: &Self::Point, trial: &Self::Point) -> bool {
        decreases(&trial.1, &current.1)
    }
}

fn fd_jacobian(
    robot: &TrailerRobot,
    q0: &TrailerPose,
    p0: &[f64; 4],
    nodes: usize,
) -> Matrix4<f64> {
    let mut j = Matrix4::zeros();
    for k in 0..4 {
        let h = 1e-6 * (1.0 + p0[k].abs());
        let (mut a, mut b) = (*p0, *p0);
        a[k] += h;
        b[k] -= h;
        let ea = shoot_n(robot, q0, &a, false, nodes).0;
        let eb = shoot_n(robot, q0, &b, false, nodes).0;
        let d = ea.difference(&eb) / (2.0 * h);
        j.set_column(k, &d);
    }
    j
}

/// Single shooting from `p0`: Levenberg–Marquardt on the end point of
/// `nodes` RK4 steps, run as a [`SingleShooting`] problem; returns the last
/// covector, its end error and the iterations.
#[allow(clippy::too_many_arguments)] // the query, the start and the schedule's four numbers
fn newton(
    robot: &TrailerRobot,
    q0: &TrailerPose,
    q1: &TrailerPose,
    p0: [f64; 4],
    max_it: usize,
    nodes: usize,
    tol: f64,
    deadline: Deadline,
) -> ([f64; 4], f64, usize) {
    let r = shoot_n(robot, q0, &p0, false, nodes).0.difference(q1);
    let mut problem = SingleShooting {
        robot,
        q0,
        q1,
        nodes,
        tol,
        lambda: 1e-6,
        damped: false,
    };
    let schedule = Schedule {
        deadline,
        ..indexed_trials(max_it, 10)
    };
    let out = damped::iterate(&mut problem, (p0, r), &schedule);
    let (p0, r) = out.point;
    // A start given up on counts the iteration that gave up.
    let it = out.iterations + usize::from(out.stop == Stop::Abandoned);
    (p0, r.amax(), it)
}

/// Single shooting as a [`Damped`] problem: the point is `(p(0), q(1) −
/// q₁)`; the trials of an iteration are Levenberg–Marquardt steps
/// `(JᵀJ + λ·max diag(JᵀJ)) δ = −Jᵀr` capped at max-norm 1, with the
/// problem's own `λ` (×10 per refusal, `max(λ/10, 1e-14)` after an
/// accepted step, kept across iterations); starts that are not approaching
/// the goal are abandoned (end error above `0.05` after 10 iterations,
/// above `1e-4` after 20).
struct SingleShooting<'a> {
    robot: &'a TrailerRobot,
    q0: &'a TrailerPose,
    q1: &'a TrailerPose,
    nodes: usize,
    tol: f64,
    lambda: f64,
    /// A trial has been formed since the last linearization (so, at the
    /// next one, a step was accepted).
    damped: bool,
}

impl Damped for SingleShooting<'_> {
    type Point = ([f64; 4], nalgebra::Vector4<f64>);
    type Linear = Matrix4<f64>;

    fn merit(&self, p: &Self::Point) -> f64 {
        p.1.norm()
    }

    fn converged(&self, p: &Self::Point) -> bool {
        // Also a NaN end error ends the solve, as the old `while amax > tol`.
        let e = p.1.amax();
        e <= self.tol || e.is_nan()
    }

    fn check(&self, iteration: usize, p: &Self::Point, _: f64) -> Option<Stop> {
        let (it, e) = (iteration + 1, p.1.amax());
        ((it > 10 && e > 0.05) || (it > 20 && e > 1e-4)).then_some(Stop::Abandoned)
    }

    fn linearize(&mut self, p: &Self::Point) -> Result<Matrix4<f64>, Stop> {
        if std::mem::take(&mut self.damped) {
            self.lambda = (self.lambda / 10.0).max(1e-14);
        }
        Ok(fd_jacobian(self.robot, self.q0, &p.0, self.nodes))
    }

    fn trial(&mut self, p: &Self::Point, j: &Matrix4<f64>, k: f64) -> Trial<Self::Point> {
        let (p0, r) = p;
        if k > 1.0 {
            self.lambda *= 10.0;
        }
        self.damped = true;
        let lambda = self.lambda;
        let m = j.transpose() * j
            + Matrix4::identity() * lambda * (j.transpose() * j).diagonal().amax();
        let Some(d) = m.lu().solve(&(-(j.transpose() * r))) else {
            return Trial::Unsolvable;
        };
        let s = if d.amax() > 1.0 { 1.0 / d.amax() } else { 1.0 };
        let np = [
            p0[0] + s * d[0],
            p0[1] + s * d[1],
            p0[2] + s * d[2],
            p0[3] + s * d[3],
        ];
        let nr = shoot_n(self.robot, self.q0, &np, false, self.nodes)
            .0
            .difference(self.q1);
        Trial::Point((np, nr))
    }

    fn accept(&self, current: &Self::Point, trial: &Self::Point) -> bool {
        decreases(&trial.1, &current.1)
    }
}

pub(super) fn finish_shooting(
    robot: &TrailerRobot,
    q0: &TrailerPose,
    q1: &TrailerPose,
    starts: &[[f64; 4]],
    deadline: Deadline,
) -> Result<Extremal, PlannerError> {
    let time_limit = || PlannerError::TimeLimit {
        best_error: f64::INFINITY,
    };
    if deadline.expired() {
        return Err(time_limit());
    }
    let (q0, q1) = (*q0, *q1);
    // Coarse search on NODES/4 RK4 steps, then the full model from the
    // coarse solutions.
    let runs = crate::par::par_map(starts, |p| {
        let c = newton(robot, &q0, &q1, *p, 40, NODES / 4, 1e-7, deadline);
        if c.1 > 1e-6 {
            return c;
        }
        let f = newton(robot, &q0, &q1, c.0, 20, NODES, 1e-11, deadline);
        (f.0, f.1, c.2 + f.2)
    });
    let mut best: Option<([f64; 4], f64, usize)> = None;
    for r in runs {
        if r.1 < 1e-8 {
            let cost = shoot(robot, &q0, &r.0, true).1[0];
            let cost = (cost.0 * cost.0 + cost.1 * cost.1).sqrt();
            let better = match &best {
                None => true,
                Some(b) => {
                    let cb = shoot(robot, &q0, &b.0, true).1[0];
                    cost < (cb.0 * cb.0 + cb.1 * cb.1).sqrt()
                }
            };
            if better {
                best = Some(r);
            }
        }
    }
    // Runs cut short by the deadline decide nothing.
    if deadline.expired() {
        return Err(time_limit());
    }
    let (mut p0, _, mut it) = best.ok_or(PlannerError::Unreached {
        goal: q1,
        best_error: f64::INFINITY,
        attempts: starts.len(),
        reason: "shooting on the Hamiltonian system did not converge",
    })?;
    // Verify with the adaptive simulator on the interpolated controls;
    // chord corrections with the RK4 Jacobian.
    let o = SimOptions::default().with_tolerance(SIM_TOL);
    let j = fd_jacobian(robot, &q0, &p0, NODES);
    let mut ji = j.try_inverse();
    let mut out = None;
    for k in 0..10 {
        if deadline.expired() {
            return Err(time_limit());
        }
        if k == 4 {
            // Slow chord steps: refresh the Jacobian once.
            ji = fd_jacobian(robot, &q0, &p0, NODES).try_inverse();
        }
        let (_, us) = shoot(robot, &q0, &p0, true);
        let cost = (us[0].0 * us[0].0 + us[0].1 * us[0].1).sqrt();
        let speed_deviation = us
            .iter()
            .map(|u| ((u.0 * u.0 + u.1 * u.1).sqrt() - cost).abs() / cost.max(1e-300))
            .fold(0.0, f64::max);
        let e = robot.simulate_with(q0, &NodeLaw { u: us }, &o)?.end();
        let r = e.difference(&q1);
        out = Some(Extremal {
            robot: *robot,
            start: q0,
            goal: q1,
            p0,
            cost,
            error: r.amax(),
            reached: e,
            iterations: it,
            start_cost: None,
            speed_deviation,
        });
        if r.amax() <= NEWTON_TOL {
            break;
        }
        let Some(ji) = ji else { break };
        let d = -(ji * r);
        p0 = [p0[0] + d[0], p0[1] + d[1], p0[2] + d[2], p0[3] + d[3]];
        it += 1;
    }
    out.ok_or(PlannerError::Unreached {
        goal: q1,
        best_error: f64::INFINITY,
        attempts: 4,
        reason: "verification failed",
    })
}
