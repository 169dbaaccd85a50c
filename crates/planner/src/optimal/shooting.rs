//! Multiple and single shooting on the normal Hamiltonian system, and the
//! verification of a shot extremal by the adaptive simulator.

use hitch_trailer::{SimOptions, TrailerPose, TrailerRobot};
use nalgebra::Matrix4;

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
    let mut r = res(&x, &ends_of(&x));
    let mut lambda = 1e-8;
    for _ in 0..40 {
        let rn = r.amax();
        if !rn.is_finite() {
            return None;
        }
        if rn <= 1e-11 {
            return Some([x[0], x[1], x[2], x[3]]);
        }
        // Jacobian: block structure, by central differences per segment.
        let mut jm = nalgebra::DMatrix::zeros(nx, nx);
        for j in 0..m {
            let z = start(&x, j);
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
        // Newton on the square system (LU of J, not of JᵀJ, whose
        // condition number is squared), backtracking on the step length.
        let mut accepted = false;
        if let Some(dn) = jm.clone().lu().solve(&(-&r)) {
            let mut t = 1.0;
            for _ in 0..6 {
                let xn = &x + &dn * t;
                let rn2 = res(&xn, &ends_of(&xn));
                if rn2.iter().all(|v| v.is_finite()) && rn2.norm() < r.norm() {
                    x = xn;
                    r = rn2;
                    accepted = true;
                    break;
                }
                t *= 0.5;
            }
        }
        if accepted {
            continue;
        }
        let jt = jm.transpose();
        let jtj = &jt * &jm;
        let g = &jt * &r;
        let scale = jtj.diagonal().amax().max(1e-300);
        for _ in 0..10 {
            let mut a = jtj.clone();
            for i in 0..nx {
                a[(i, i)] += lambda * scale;
            }
            let Some(d) = a.lu().solve(&(-&g)) else {
                lambda *= 10.0;
                continue;
            };
            let xn = &x + d;
            let rn2 = res(&xn, &ends_of(&xn));
            if rn2.iter().all(|v| v.is_finite()) && rn2.norm() < r.norm() {
                x = xn;
                r = rn2;
                lambda = (lambda / 10.0).max(1e-15);
                accepted = true;
                break;
            }
            lambda *= 10.0;
        }
        if !accepted {
            break;
        }
    }
    (r.amax() <= 1e-9).then(|| [x[0], x[1], x[2], x[3]])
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

fn newton(
    robot: &TrailerRobot,
    q0: &TrailerPose,
    q1: &TrailerPose,
    mut p0: [f64; 4],
    max_it: usize,
    nodes: usize,
    tol: f64,
) -> ([f64; 4], f64, usize) {
    let mut e = shoot_n(robot, q0, &p0, false, nodes).0;
    let mut r = e.difference(q1);
    let mut lambda = 1e-6;
    let mut it = 0;
    while r.amax() > tol && it < max_it {
        it += 1;
        // Give up on starts that are not approaching the goal.
        if (it > 10 && r.amax() > 0.05) || (it > 20 && r.amax() > 1e-4) {
            break;
        }
        let j = fd_jacobian(robot, q0, &p0, nodes);
        let mut ok = false;
        for _ in 0..10 {
            let m = j.transpose() * j
                + Matrix4::identity() * lambda * (j.transpose() * j).diagonal().amax();
            let Some(d) = m.lu().solve(&(-(j.transpose() * r))) else {
                lambda *= 10.0;
                continue;
            };
            let s = if d.amax() > 1.0 { 1.0 / d.amax() } else { 1.0 };
            let np = [
                p0[0] + s * d[0],
                p0[1] + s * d[1],
                p0[2] + s * d[2],
                p0[3] + s * d[3],
            ];
            let ne = shoot_n(robot, q0, &np, false, nodes).0;
            let nr = ne.difference(q1);
            if nr.iter().all(|v| v.is_finite()) && nr.norm() < r.norm() {
                p0 = np;
                e = ne;
                r = nr;
                lambda = (lambda / 10.0).max(1e-14);
                ok = true;
                break;
            }
            lambda *= 10.0;
        }
        if !ok {
            break;
        }
    }
    let _ = e;
    (p0, r.amax(), it)
}

pub(super) fn finish_shooting(
    robot: &TrailerRobot,
    q0: &TrailerPose,
    q1: &TrailerPose,
    starts: &[[f64; 4]],
) -> Result<Extremal, PlannerError> {
    let (q0, q1) = (*q0, *q1);
    // Coarse search on NODES/4 RK4 steps, then the full model from the
    // coarse solutions.
    let runs = crate::par::par_map(starts, |p| {
        let c = newton(robot, &q0, &q1, *p, 40, NODES / 4, 1e-7);
        if c.1 > 1e-6 {
            return c;
        }
        let f = newton(robot, &q0, &q1, c.0, 20, NODES, 1e-11);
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
