//! The independent check of a trailer plan, shared by the integration
//! tests of hitch-motion and the probe `hitch-probe motion trailer-random`:
//! the controls are
//! re-simulated by hitch-trailer's adaptive integrator and sampled every
//! 2 ms of control time (≤ 6 mm of body motion); at every sample both
//! bodies, placed by the scenario's own geometry ([`Vehicle::bodies`]), are
//! tested with the exact polygon overlap predicate against every obstacle
//! (disks as circumscribed 256-gons: conservative) and against each other,
//! the bounds and the joint limit are checked, and the path starts at the
//! start and ends at the goal to 1e-6 in all four coordinates.

use hitch_core::angle::wrap_pi;
use hitch_motion::TrailerPlan;
use hitch_trailer::TrailerPose;
use hitch_world::{Scenario, State, Vehicle};

/// The obstacle as a polygon (disks as a circumscribed 256-gon, which
/// contains the disk: a conservative independent check).
pub fn polygon_of(o: &hitch_world::Obstacle) -> Vec<[f64; 2]> {
    match o {
        hitch_world::Obstacle::Polygon { points } => points.clone(),
        hitch_world::Obstacle::Disk { center, radius } => {
            // A circumscribed 256-gon contains the disk: conservative.
            let n = 256;
            let r = radius / (std::f64::consts::PI / n as f64).cos();
            (0..n)
                .map(|k| {
                    let a = k as f64 * std::f64::consts::TAU / n as f64;
                    [center[0] + r * a.cos(), center[1] + r * a.sin()]
                })
                .collect()
        }
    }
}

/// The scenario's start and goal as trailer states.
pub fn ends(sc: &Scenario) -> (TrailerPose, TrailerPose) {
    let q = |s: &State| TrailerPose::new(s.pose.x, s.pose.y, s.pose.theta, s.phi.unwrap_or(0.0));
    (q(&sc.start), q(&sc.goal))
}

/// `Ok(least sampled body clearance)` if `p` passes every check from the
/// scenario's start to its goal, else the first failure.
pub fn check_plan(sc: &Scenario, p: &TrailerPlan) -> Result<f64, String> {
    let Vehicle::Trailer { phi_max, .. } = sc.vehicle else {
        return Err("trailer scenario expected".into());
    };
    let (start, goal) = ends(sc);
    let samples = p.sample(2e-3).map_err(|e| format!("sampling: {e}"))?;
    let (Some(&(_, first)), Some(&(_, last))) = (samples.first(), samples.last()) else {
        return Err("no samples".into());
    };
    for (a, b, what, tol) in [
        (first.x, start.x, "start x", 1e-12),
        (first.y, start.y, "start y", 1e-12),
        (wrap_pi(first.theta - start.theta), 0.0, "start θ", 1e-12),
        (wrap_pi(first.phi - start.phi), 0.0, "start φ", 1e-12),
        (last.x, goal.x, "goal x", 1e-6),
        (last.y, goal.y, "goal y", 1e-6),
        (wrap_pi(last.theta - goal.theta), 0.0, "goal θ", 1e-6),
        (wrap_pi(last.phi - goal.phi), 0.0, "goal φ", 1e-6),
    ] {
        let d = (a - b).abs();
        if d.is_nan() || d >= tol {
            return Err(format!("{what}: {a} vs {b}"));
        }
    }
    let b = sc.world.bounds();
    let polys: Vec<_> = sc.world.obstacles().iter().map(polygon_of).collect();
    let mut least = f64::INFINITY;
    for (t, q) in &samples {
        if wrap_pi(q.phi).abs() > phi_max {
            return Err(format!("joint limit at t = {t}: φ = {}", q.phi));
        }
        let st = State {
            pose: hitch_car::Pose::new(q.x, q.y, q.theta),
            phi: Some(q.phi),
        };
        let bodies = sc.vehicle.bodies(st);
        let mut corners = Vec::with_capacity(bodies.len());
        for (fp, pose) in &bodies {
            corners.push(fp.corners(*pose).ok_or("rectangular bodies expected")?);
        }
        for c in &corners {
            if c.iter()
                .any(|v| !(v[0] > b[0] && v[0] < b[2] && v[1] > b[1] && v[1] < b[3]))
            {
                return Err(format!("outside the bounds at t = {t}"));
            }
            for (i, poly) in polys.iter().enumerate() {
                if hitch_world::geom::polygons_overlap(c, poly) {
                    return Err(format!("collides with {} at t = {t}", sc.world.name(i)));
                }
            }
        }
        if corners.len() == 2 && hitch_world::geom::polygons_overlap(&corners[0], &corners[1]) {
            return Err(format!("robot and trailer overlap at t = {t}"));
        }
        for (fp, pose) in &bodies {
            least = least.min(sc.world.clearance(fp, *pose));
        }
    }
    if least < p.clearance.certified - 1e-9 {
        return Err(format!(
            "the certificate is not a lower bound: {least} vs {}",
            p.clearance.certified
        ));
    }
    if !(p.goal_error < 1e-6 && p.cost > 0.0) {
        return Err(format!("goal error {:e}, cost {}", p.goal_error, p.cost));
    }
    Ok(least)
}
