//! The holonomic stage of the trailer's Laumond scheme ([`crate::trailer`],
//! [`crate::trailer::TrailerMethod::Laumond`]): a guide path with headings
//! along the motion and cusps placed, and the states `(x, y, θ, φ)` of the
//! true system along it. Two kinds: the *robot guide* below (the car
//! planner plans the robot's reference point, the trailer angle follows),
//! and the *axle guide* ([`axle_guide`]: the car planner plans the
//! trailer's axle, the robot's heading follows, so the robot swings wide at
//! corners and the trailer keeps the guide's clearance — on the corridor
//! the robot guide's trailer cuts the inner corner, ≈ 1.2 m of off-tracking
//! at `R = 3`, more than any pad that fits). Then [`crate::trailer::subdivide`].
//!
//! ## The guide
//!
//! The rig driven straight (`φ = 0`) is covered by one rectangle, the
//! *envelope*: from the robot's front to the trailer's rear, as wide as the
//! wider body plus `2·pad` (the pad absorbs the trailer's off-tracking on
//! arcs). The car planner of this crate ([`crate::car::plan_car`]:
//! holonomic path of a disk or of the footprint in `(x, y, θ)`, recursive
//! subdivision with Reeds–Shepp steering, shortcuts) plans the envelope
//! with a turning radius `R` from the start to the goal pose of the robot:
//! a holonomic path smoothed into lines and arcs of curvature `κ = k/R`,
//! `k ∈ {−1, 0, 1}`, tangent headings along the motion and its cusps
//! placed. The `(R, pad)` pairs (4, 0.3), (2.5, 0.2), (3, 0.2), (3, 0.35) are
//! tried in order.
//!
//! ## The trailer angle along it
//!
//! On a segment driven with `u₁ = g = ±1`, `u₂ = gκ` (arc length `s` =
//! time), the true system's joint angle obeys
//! `dφ/ds = g·f(φ, κ)`, `f(φ, κ) = −sin φ/l_t − κ(1 + l_r cos φ/l_t)`,
//! whose rest point is the steady angle of the arc,
//! `sin φ + κ l_r cos φ = −κ l_t`, i.e.
//! `φ*(κ) = −asin(κ l_t/√(1 + κ²l_r²)) − atan(κ l_r)` (`0` on straights).
//! `φ` relaxes to `φ*` when integrated along the motion forward and against
//! the motion in reverse (the stable direction: `∂f/∂φ = −cos φ/l_t + … < 0`
//! near `φ*`), with length scale `l_t`. So each section (maximal run of one
//! gear) is integrated (RK4, step ≤ 0.05 m) in its stable direction from an
//! anchor — a forward section from its start (the start's `φ`, or the
//! previous section's end), a reverse section from its end (the goal's `φ`
//! if it is the last section, else `φ*` of its last segment) — and the
//! mismatch at the other end (the previous section's value, or the goal's)
//! is blended in with weight `e^{−Δs/l_t}`. The resulting states
//! `(x, y, θ, φ)(s)` are continuous, start at the start and end at the
//! goal, and consecutive states differ (to first order) along the motion:
//! the steering pieces between them are near-straight, cheap and local.

use super::rig::Rig;
use crate::car::{self, CarPlan};
use crate::options::Options;
use hitch_car::Pose;
use hitch_trailer::{TrailerPose, wrap_angle};
use hitch_world::{Footprint, World};

/// Integration step of the joint angle along the guide (metres), and the
/// spacing of its stored states.
pub(crate) const DS: f64 = 0.05;

/// `(R, pad)` pairs of the guides, in the order tried (metres): the first
/// is the cheapest on the loading bay from afar; the second fits the yard
/// next to the bay (from `[21, 9, 0, 0]` the first guide's states collide).
pub(crate) const GUIDES: [(f64, f64); 4] = [(4.0, 0.3), (2.5, 0.2), (3.0, 0.2), (3.0, 0.35)];

/// A guide: states of the rig every ≤ 0.05 m of arc length, and the indices
/// of the cusps.
#[derive(Debug, Clone)]
pub struct Guide {
    /// The states, from the start to the goal (both exact).
    pub states: Vec<TrailerPose>,
    /// Arc length of each state along the car path.
    pub s: Vec<f64>,
    /// Indices where the natural joint angles of two sections (or of a
    /// section and the start's or goal's `φ`) do not meet.
    pub junctions: Vec<usize>,
    /// Indices into `states` where the gear changes (and the two ends).
    pub stops: Vec<usize>,
    /// Length of the car path (metres).
    pub length: f64,
    /// Its cusps.
    pub cusps: usize,
    /// `(R, pad)` of the guide.
    pub params: (f64, f64),
    /// `true` for an axle guide ([`axle_guide`]).
    pub axle: bool,
}

impl Guide {
    /// The guide with its end states set to the exact `start` and `goal`
    /// (the goal's heading unwrapped next to the last state's, so the
    /// states stay continuous in `θ`).
    fn closed(
        mut states: Vec<TrailerPose>,
        start: &TrailerPose,
        goal: &TrailerPose,
        (s, junctions, stops): (Vec<f64>, Vec<usize>, Vec<usize>),
        car: &CarPlan,
        params: (f64, f64),
        axle: bool,
    ) -> Guide {
        if let Some(first) = states.first_mut() {
            *first = *start;
        }
        if let Some(last) = states.last_mut() {
            let prev = last.theta;
            *last = TrailerPose {
                theta: prev + wrap_angle(goal.theta - prev),
                ..*goal
            };
        }
        Guide {
            states,
            s,
            junctions,
            stops,
            length: car.length,
            cusps: car.cusps,
            params,
            axle,
        }
    }
}

/// `([length, width, rear overhang] of the robot, … of the trailer)`, or
/// `None` if a body is not a rectangle (shared by [`envelope`] and
/// [`axle_envelope`]).
fn rectangles(rig: &Rig) -> Option<([f64; 3], [f64; 3])> {
    let dims = |f: Footprint| match f {
        Footprint::Rectangle {
            length,
            width,
            rear_overhang,
        } => Some([length, width, rear_overhang]),
        _ => None,
    };
    Some((dims(rig.body)?, dims(rig.trailer)?))
}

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

/// The car planner's options for a guide: the planner's, with the margin
/// at most [`GUIDE_MARGIN`] (the guide only guides: its states are checked
/// against the planner's margin, and every piece is certified with it).
fn car_options(options: &Options) -> Options {
    Options {
        margin: options.margin.min(GUIDE_MARGIN),
        ..*options
    }
}

/// Largest clearance margin of the car planner for a guide (metres).
pub(crate) const GUIDE_MARGIN: f64 = 0.02;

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

/// `g` if its states are free (every clearance ≥ the margin) except at
/// junctions: a guide whose own states collide (the trailer off-tracking
/// beyond the pad, or the joint limit) cannot be subdivided into
/// certified pieces.
fn free_guide(world: &World, rig: &Rig, g: Guide, options: &Options) -> Option<Guide> {
    let free = g.states.iter().enumerate().all(|(k, q)| {
        g.junctions.contains(&k)
            || rig
                .clearances(world, q)
                .iter()
                .all(|c| *c >= options.margin)
    });
    free.then_some(g)
}

/// A sample of a car path: pose, gear `±1`, curvature `k/R` and length
/// of the step that arrives at it.
struct P {
    pose: Pose,
    gear: f64,
    kappa: f64,
    h: f64,
}

/// The car path sampled at `≤ DS` on every segment, from `start`.
fn sample(car: &CarPlan, start: Pose) -> Vec<P> {
    let mut pts = vec![P {
        pose: start,
        gear: 0.0,
        kappa: 0.0,
        h: 0.0,
    }];
    for path in &car.pieces {
        let r = path.radius();
        let mut from = path.start();
        for seg in path.segments() {
            if seg.length <= 0.0 {
                continue;
            }
            let n = (seg.length / DS).ceil().max(1.0) as usize;
            for i in 1..=n {
                let s = seg.length * i as f64 / n as f64;
                pts.push(P {
                    pose: seg.advance(from, r, s),
                    gear: seg.gear.sign(),
                    kappa: seg.steer.sign() / r,
                    h: seg.length / n as f64,
                });
            }
            from = seg.end(from, r);
        }
    }
    if pts.len() > 1 {
        pts[0].gear = pts[1].gear;
    }
    pts
}

/// Sections: maximal runs of one gear, as the indices where the gear
/// changes, with the two ends (the arriving step of state `k` is
/// `k − 1 → k`).
fn gear_stops(pts: &[P]) -> Vec<usize> {
    let n = pts.len();
    let mut stops = vec![0];
    for k in 1..n.saturating_sub(1) {
        if (pts[k + 1].gear > 0.0) != (pts[k].gear > 0.0) {
            stops.push(k);
        }
    }
    stops.push(n - 1);
    stops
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
/// are junctions as in [`states`]. `None` if `l_r ≈ 0`, the car planner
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

#[cfg(test)]
mod tests {
    use super::*;
    use hitch_trailer::{ControlTable, SimOptions, TrailerRobot};

    fn rig() -> Rig {
        Rig {
            robot: TrailerRobot::new(0.6, 2.5).unwrap(),
            body: Footprint::Rectangle {
                length: 2.0,
                width: 1.2,
                rear_overhang: 0.4,
            },
            trailer: Footprint::Rectangle {
                length: 3.0,
                width: 1.4,
                rear_overhang: 1.0,
            },
            phi_max: 1.2,
        }
    }

    /// `φ*(κ)` is the rest point of the joint angle of hitch-trailer's
    /// vector fields on an arc, `(X₁ + κX₂)_φ = 0`, wherever one exists
    /// (`|κ| ≤ 1/√(l_t² − l_r²) ≈ 0.41`; sampled up to 0.4).
    #[test]
    fn steady_angle_is_the_rest_point() {
        let rig = rig();
        for k in -8..=8 {
            let kappa = 0.05 * k as f64;
            let phi = steady_phi(&rig, kappa);
            let q = TrailerPose::new(0.0, 0.0, 0.3, phi);
            let v = rig.robot.velocity(&q, 1.0, kappa);
            assert!(v[3].abs() < 1e-12, "κ = {kappa}: φ̇ = {}", v[3]);
        }
    }

    /// Between consecutive states of a robot guide (away from junctions)
    /// the true system driven by the guide's own controls (`u₁ = g`,
    /// `u₂ = gκ`, simulated by hitch-trailer at 1e-12) lands on the next
    /// state to `1e-8`: the states are a trajectory. On an axle guide the
    /// trailer's axle is on the car path (to `1e-9`) and the robot rolls
    /// without slip (the step's direction within `1e-3` rad of its
    /// heading).
    #[test]
    // Steps k − 1 → k index the states, the samples and the junctions alike.
    #[allow(clippy::needless_range_loop)]
    fn guide_states_are_trajectories_of_the_true_system() {
        let rig = rig();
        let world = World::new([0.0, 0.0, 60.0, 60.0]).unwrap();
        let a = TrailerPose::new(10.0, 30.0, 0.0, 0.0);
        let b = TrailerPose::new(22.0, 34.0, 0.5, 0.0);
        let o = Options::default();
        let g = guide(&world, &rig, &a, &b, (4.0, 0.3), &o).expect("robot guide");
        let car = car::plan_car(
            &world,
            &envelope(&rig, 0.3).unwrap(),
            4.0,
            Pose::new(a.x, a.y, a.theta),
            Pose::new(b.x, b.y, b.theta),
            &o,
        )
        .unwrap();
        let pts = sample(&car, Pose::new(a.x, a.y, a.theta));
        assert_eq!(pts.len(), g.states.len());
        let near_junction = |k: usize| g.junctions.iter().any(|&j| j.abs_diff(k) <= 1);
        let mut worst = 0.0f64;
        let mut steps = 0;
        for k in 1..g.states.len() {
            if near_junction(k) || near_junction(k - 1) {
                continue;
            }
            steps += 1;
            let u = (pts[k].gear, pts[k].gear * pts[k].kappa);
            let c = ControlTable::piecewise_constant(&[pts[k].h], &[u]).unwrap();
            let tr = rig
                .robot
                .simulate_with(
                    g.states[k - 1],
                    &c,
                    &SimOptions::default().with_tolerance(1e-12),
                )
                .unwrap();
            worst = worst.max(hitch_planner::piece::pose_error(&tr.end(), &g.states[k]));
        }
        eprintln!("robot guide: {steps} steps, worst error {worst:.1e}");
        assert!(
            steps > 100 && worst < 1e-8,
            "robot guide: worst step error {worst:e} over {steps}"
        );

        let g = axle_guide(&world, &rig, &a, &b, (4.0, 0.2), &o).expect("axle guide");
        let (_, a0) = rig.poses(&a);
        let (_, a1) = rig.poses(&b);
        let car =
            car::plan_car(&world, &axle_envelope(&rig, 0.2).unwrap(), 4.0, a0, a1, &o).unwrap();
        let pts = sample(&car, a0);
        assert_eq!(pts.len(), g.states.len());
        let (mut on_path, mut slip, mut steps) = (0.0f64, 0.0f64, 0);
        for k in 1..g.states.len() - 1 {
            let (_, axle) = rig.poses(&g.states[k]);
            on_path = on_path
                .max((axle.x - pts[k].pose.x).hypot(axle.y - pts[k].pose.y))
                .max(wrap_angle(axle.theta - pts[k].pose.theta).abs());
            if near_junction(k) || near_junction(k + 1) {
                continue;
            }
            steps += 1;
            let (p, q) = (&g.states[k], &g.states[k + 1]);
            let (dx, dy) = (q.x - p.x, q.y - p.y);
            let mid = 0.5 * (p.theta + q.theta);
            // The step's direction against the mean heading (either gear).
            let cross = (dx * mid.sin() - dy * mid.cos()) / dx.hypot(dy);
            slip = slip.max(cross.abs());
        }
        eprintln!(
            "axle guide: {steps} steps, axle off the path ≤ {on_path:.1e}, slip ≤ {slip:.1e}"
        );
        assert!(steps > 100);
        assert!(on_path < 1e-9, "axle off the car path by {on_path:e}");
        assert!(slip < 1e-3, "robot slips: {slip:e}");
    }
}
