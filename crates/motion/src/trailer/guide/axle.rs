//! Axle guides: the car planner plans the trailer's axle; the robot's
//! heading follows from its no-slip condition, integrated in its stable
//! direction (module docs of [`super`]).

use super::super::rig::Rig;
use super::path::{Guide, car_options, free_guide, gear_stops, rectangles, sample};
use crate::car::{self, CarPlan};
use crate::options::Options;
use hitch_trailer::{TrailerPose, wrap_angle};
use hitch_world::{Footprint, World};

/// `(R, pad)` pairs of the axle guides ([`axle_guide`]), tried after
/// [`GUIDES`].
pub(crate) const AXLE_GUIDES: [(f64, f64); 3] = [(4.0, 0.2), (3.0, 0.2), (5.0, 0.1)];

/// The envelope of the straight rig in the frame of the trailer's axle
/// (heading `θ + φ`), or `None` if a body is not a rectangle.
pub fn axle_envelope(rig: &Rig, pad: f64) -> Option<Footprint> {
    let ([lr_len, wr, or], [lt_len, wt, ot]) = rectangles(rig)?;
    let ahead = rig.robot.l_r() + rig.robot.l_t();
    let front = (lt_len - ot).max(ahead + lr_len - or);
    let rear = ot.max(or - ahead);
    Some(Footprint::Rectangle {
        length: front + rear,
        width: wr.max(wt) + 2.0 * pad,
        rear_overhang: rear,
    })
}

/// An axle guide: the car planner plans the *trailer's axle* (pose
/// `(x_a, y_a, ψ)`, `ψ = θ + φ`, body [`axle_envelope`]) with turning
/// radius `R`; the hitch is then `h = a + l_t u(ψ)` and the robot's heading
/// follows from its no-slip condition, `l_r θ' = h'·(sin θ, −cos θ)` (`'`
/// = d/ds along the axle's path, `h' = g(u(ψ) + l_t κ u(ψ)^⊥)`), integrated
/// (RK4) in its stable direction — against `s` on forward sections (from
/// `φ = 0` at a following cusp, or the goal), along `s` on reverse ones
/// (from `φ = 0` at a preceding cusp, or the start); the robot is at
/// `h + l_r u(θ)`, `φ = ψ − θ`. The states are then a trajectory of the
/// true system (up to the integration error), the trailer — not the robot
/// — keeps to the guide's clearance, and the robot swings wide at corners
/// as a driver does. Mismatches (start, goal, reverse-to-forward cusps)
/// are junctions as in [`super::states`]. `None` if `l_r ≈ 0`, the car planner
/// fails, or the states collide.
pub fn axle_guide(
    world: &World,
    rig: &Rig,
    start: &TrailerPose,
    goal: &TrailerPose,
    (radius, pad): (f64, f64),
    options: &Options,
) -> Option<Guide> {
    let l_r = rig.robot.l_r();
    if l_r < 1e-6 {
        return None;
    }
    let fp = axle_envelope(rig, pad)?;
    let (_, a0) = rig.poses(start);
    let (_, a1) = rig.poses(goal);
    let car = car::plan_car(world, &fp, radius, a0, a1, &car_options(options)).ok()?;
    free_guide(
        world,
        rig,
        axle_states(rig, &car, start, goal, (radius, pad)),
        options,
    )
}

/// The robot's states along an axle path (see [`axle_guide`]).
pub fn axle_states(
    rig: &Rig,
    car: &CarPlan,
    start: &TrailerPose,
    goal: &TrailerPose,
    params: (f64, f64),
) -> Guide {
    let (l_r, l_t) = (rig.robot.l_r(), rig.robot.l_t());
    let (_, a0) = rig.poses(start);
    let pts = sample(car, a0);
    let n = pts.len();
    let stops = gear_stops(&pts);
    // Unwrapped axle headings.
    let mut psi = vec![a0.theta; n];
    for k in 1..n {
        psi[k] = psi[k - 1] + wrap_angle(pts[k].pose.theta - psi[k - 1]);
    }
    // dθ/ds at arc length σ into step k (from state k − 1).
    let rate = |k: usize, sigma: f64, th: f64| {
        let (g, kap) = (pts[k].gear, pts[k].kappa);
        let p = psi[k - 1] + g * kap * sigma;
        let (sp, cp) = p.sin_cos();
        let hx = g * (cp - l_t * kap * sp);
        let hy = g * (sp + l_t * kap * cp);
        (hx * th.sin() - hy * th.cos()) / l_r
    };
    // One RK4 step over step k, forward (from state k − 1) or backward.
    let step = |k: usize, th: f64, forward: bool| {
        let h = pts[k].h;
        let (s0, d) = if forward { (0.0, h) } else { (h, -h) };
        let k1 = rate(k, s0, th);
        let k2 = rate(k, s0 + 0.5 * d, th + 0.5 * d * k1);
        let k3 = rate(k, s0 + 0.5 * d, th + 0.5 * d * k2);
        let k4 = rate(k, s0 + d, th + d * k3);
        th + d / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    };
    let mut th = vec![0.0; n];
    let mut junctions = Vec::new();
    // The value arriving at a reverse-to-forward cusp from the reverse side.
    let mut arriving: Option<(usize, f64)> = None;
    for w in stops.windows(2) {
        let (a, b) = (w[0], w[1]);
        if b <= a {
            continue;
        }
        if pts[b].gear > 0.0 {
            // Against s from the end: the goal, or φ = 0 at a cusp.
            th[b] = if b + 1 == n { goal.theta } else { psi[b] };
            for k in (a + 1..=b).rev() {
                th[k - 1] = step(k, th[k], false);
            }
            let want = match arriving {
                Some((i, v)) if i == a => Some(v),
                _ if a == 0 => Some(start.theta),
                _ => None,
            };
            if let Some(v) = want
                && wrap_angle(th[a] - v).abs() > 1e-9
            {
                junctions.push(a);
                th[a] = v;
            }
        } else {
            // Along s from the start: the start, or φ = 0 at a cusp.
            th[a] = if a == 0 { start.theta } else { psi[a] };
            for k in a + 1..=b {
                th[k] = step(k, th[k - 1], true);
            }
            if b + 1 == n {
                if wrap_angle(th[b] - goal.theta).abs() > 1e-9 {
                    junctions.push(b);
                }
            } else {
                arriving = Some((b, th[b]));
            }
        }
    }
    let mut s = vec![0.0; n];
    for k in 1..n {
        s[k] = s[k - 1] + pts[k].h;
    }
    let mut states: Vec<TrailerPose> = Vec::with_capacity(n);
    let mut prev = start.theta;
    for k in 0..n {
        let t = prev + wrap_angle(th[k] - prev);
        prev = t;
        let (sp, cp) = psi[k].sin_cos();
        let (st, ct) = t.sin_cos();
        let hx = pts[k].pose.x + l_t * cp;
        let hy = pts[k].pose.y + l_t * sp;
        states.push(TrailerPose::new(
            hx + l_r * ct,
            hy + l_r * st,
            t,
            wrap_angle(psi[k] - t),
        ));
    }
    Guide::closed(
        states,
        start,
        goal,
        (s, junctions, stops),
        car,
        params,
        true,
    )
}
