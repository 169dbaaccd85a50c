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
//!
//! Files: `path.rs` (the [`Guide`] and what both kinds share), `robot.rs`
//! (robot guides), `axle.rs` (axle guides).

mod axle;
mod path;
mod robot;

pub(crate) use axle::AXLE_GUIDES;
pub use axle::{axle_envelope, axle_guide, axle_states};
pub(crate) use path::DS;
pub use path::Guide;
pub(crate) use robot::GUIDES;
pub use robot::{envelope, guide, states, steady_phi};

#[cfg(test)]
#[cfg(test)]
mod tests {
    use super::super::rig::Rig;
    use super::path::sample;
    use super::*;
    use crate::car;
    use crate::options::Options;
    use hitch_car::Pose;
    use hitch_trailer::{ControlTable, SimOptions, TrailerRobot};
    use hitch_trailer::{TrailerPose, wrap_angle};
    use hitch_world::{Footprint, World};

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
            steering: Default::default(),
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
