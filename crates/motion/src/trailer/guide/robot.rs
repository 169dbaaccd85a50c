//! Robot guides: the car planner plans the robot's reference point on the
//! envelope of the straight rig; the trailer angle follows in its stable
//! direction (module docs of [`super`]).

use super::super::rig::Rig;
use super::path::{Guide, car_options, free_guide, gear_stops, rectangles, sample};
use crate::car::{self, CarPlan};
use crate::options::Options;
use hitch_car::Pose;
use hitch_trailer::{TrailerPose, wrap_angle};
use hitch_world::{Footprint, World};

/// `(R, pad)` pairs of the guides, in the order tried (metres): the first
/// is the cheapest on the loading bay from afar; the second fits the yard
/// next to the bay (from `[21, 9, 0, 0]` the first guide's states collide).
pub(crate) const GUIDES: [(f64, f64); 4] = [(4.0, 0.3), (2.5, 0.2), (3.0, 0.2), (3.0, 0.35)];

/// The envelope rectangle of the straight rig (module docs), or `None` if
/// a body is not a rectangle.
pub fn envelope(rig: &Rig, pad: f64) -> Option<Footprint> {
    let ([lr_len, wr, or], [lt_len, wt, ot]) = rectangles(rig)?;
    let axle = rig.robot.l_r() + rig.robot.l_t();
    let front = (lr_len - or).max(lt_len - ot - axle);
    let rear = or.max(axle + ot);
    Some(Footprint::Rectangle {
        length: front + rear,
        width: wr.max(wt) + 2.0 * pad,
        rear_overhang: rear,
    })
}

/// Steady joint angle of an arc of curvature `kappa` (module docs). A rest
/// point exists for `|κ| l_t ≤ √(1 + κ²l_r²)`, i.e. `|κ| ≤ 1/√(l_t² − l_r²)`
/// when `l_t > l_r`; beyond it the `asin` argument is clamped to `±1` (no
/// steady state: the angle runs to the joint limit).
pub fn steady_phi(rig: &Rig, kappa: f64) -> f64 {
    let (l_r, l_t) = (rig.robot.l_r(), rig.robot.l_t());
    let s = (kappa * l_t / (1.0 + kappa * kappa * l_r * l_r).sqrt()).clamp(-1.0, 1.0);
    -s.asin() - (kappa * l_r).atan()
}

fn rate(rig: &Rig, phi: f64, kappa: f64) -> f64 {
    let (l_r, l_t) = (rig.robot.l_r(), rig.robot.l_t());
    -phi.sin() / l_t - kappa * (1.0 + l_r * phi.cos() / l_t)
}

/// One RK4 step of `dφ/dσ = f(φ, κ)` over `h`.
fn rk4(rig: &Rig, phi: f64, kappa: f64, h: f64) -> f64 {
    let k1 = rate(rig, phi, kappa);
    let k2 = rate(rig, phi + 0.5 * h * k1, kappa);
    let k3 = rate(rig, phi + 0.5 * h * k2, kappa);
    let k4 = rate(rig, phi + h * k3, kappa);
    phi + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
}

/// Plans the guide for `(radius, pad)` (module docs); `None` if the car
/// planner finds no path for the envelope.
pub fn guide(
    world: &World,
    rig: &Rig,
    start: &TrailerPose,
    goal: &TrailerPose,
    (radius, pad): (f64, f64),
    options: &Options,
) -> Option<Guide> {
    let fp = envelope(rig, pad)?;
    let car = car::plan_car(
        world,
        &fp,
        radius,
        Pose::new(start.x, start.y, start.theta),
        Pose::new(goal.x, goal.y, goal.theta),
        &car_options(options),
    )
    .ok()?;
    free_guide(
        world,
        rig,
        states(rig, &car, start, goal, (radius, pad)),
        options,
    )
}

/// The states along a car path (module docs).
pub fn states(
    rig: &Rig,
    car: &CarPlan,
    start: &TrailerPose,
    goal: &TrailerPose,
    params: (f64, f64),
) -> Guide {
    let pts = sample(car, Pose::new(start.x, start.y, start.theta));
    let n = pts.len();
    let stops = gear_stops(&pts);
    // φ per section, natural (integrated in the stable direction from its
    // anchor); junctions where the natural values do not meet.
    let mut phi = vec![0.0; n];
    phi[0] = start.phi;
    let mut junctions = Vec::new();
    let last = stops.len() - 2;
    for (si, w) in stops.windows(2).enumerate() {
        let (a, b) = (w[0], w[1]);
        if b <= a {
            continue;
        }
        let gear = pts[b].gear;
        if gear > 0.0 {
            // From the previous section's end value (or the start's φ).
            for k in a + 1..=b {
                phi[k] = rk4(rig, phi[k - 1], pts[k].kappa, pts[k].h);
            }
            if si == last && (phi[b] - goal.phi).abs() > 1e-9 {
                junctions.push(b);
            }
        } else {
            let from = phi[a];
            phi[b] = if si == last {
                goal.phi
            } else {
                steady_phi(rig, pts[b].kappa)
            };
            for k in (a..b).rev() {
                // Against the motion: the step k → k+1 has the curvature of k+1.
                phi[k] = rk4(rig, phi[k + 1], pts[k + 1].kappa, pts[k + 1].h);
            }
            if (phi[a] - from).abs() > 1e-9 {
                junctions.push(a);
            }
            // The state at the gear change keeps the arriving angle: the
            // piece that leaves it reversing makes up the difference.
            phi[a] = from;
        }
    }
    let mut s = vec![0.0; n];
    for k in 1..n {
        s[k] = s[k - 1] + pts[k].h;
    }
    // Headings unwrapped along the path (continuous from the start's θ).
    let mut states: Vec<TrailerPose> = Vec::with_capacity(n);
    let mut th = start.theta;
    for (p, &f) in pts.iter().zip(&phi) {
        th += wrap_angle(p.pose.theta - th);
        states.push(TrailerPose::new(p.pose.x, p.pose.y, th, f));
    }
    Guide::closed(
        states,
        start,
        goal,
        (s, junctions, stops),
        car,
        params,
        false,
    )
}
