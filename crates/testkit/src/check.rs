//! The independent checks of a plan, written apart from the planners and
//! their certificates, shared by the integration tests of hitch-motion and
//! the probes (`hitch-probe motion trailer-random`).
//!
//! * [`check_car_plan`]: the exact Reeds–Shepp pieces re-sampled every
//!   1 mm.
//! * [`check_plan`] (trailer): the controls re-simulated by hitch-trailer's
//!   adaptive integrator and sampled every 2 ms of control time (≤ 6 mm of
//!   body motion); at every sample both bodies, placed by the scenario's
//!   own geometry ([`Vehicle::bodies`]), are tested against every obstacle
//!   and against each other, the bounds and the joint limit are checked.
//!
//! Both use the exact polygon overlap predicate (disks as circumscribed
//! 256-gons: conservative) and check that the path starts at the start and
//! ends at the goal to 1e-6 in every coordinate.

use hitch_core::angle::wrap_pi;
use hitch_motion::{CarPlan, TrailerPlan};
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

/// The independent check of a car plan: the exact pieces re-sampled every
/// 1 mm against the exact polygon overlap predicate (disks as
/// circumscribed 256-gons) and the bounds; pieces continuous, of the
/// scenario's turning radius, their lengths summing to the plan's; the
/// path starts at the start and ends at the goal to 1e-6 (heading too);
/// the certificate a lower bound of the dense clearance. `Ok(least dense
/// clearance)`, else the first failure.
pub fn check_car_plan(sc: &Scenario, p: &CarPlan) -> Result<f64, String> {
    let Vehicle::Car {
        turning_radius,
        footprint,
    } = sc.vehicle
    else {
        return Err("car scenario expected".into());
    };
    let (Some(first), Some(last)) = (p.pieces.first(), p.pieces.last()) else {
        return Err("no pieces".into());
    };
    if first.start().distance(sc.start.pose) >= 1e-12 {
        return Err("does not start at the start".into());
    }
    let end = last.end_pose();
    let miss = end.distance(sc.goal.pose);
    if miss.is_nan() || miss >= 1e-6 {
        return Err(format!("goal error {miss}"));
    }
    if wrap_pi(end.theta - sc.goal.pose.theta).abs() >= 1e-6 {
        return Err("goal heading".into());
    }
    for w in p.pieces.windows(2) {
        if w[0].end_pose().distance(w[1].start()) >= 1e-8
            || wrap_pi(w[0].end_pose().theta - w[1].start().theta).abs() >= 1e-8
        {
            return Err("pieces are not continuous".into());
        }
    }
    let b = sc.world.bounds();
    let polys: Vec<_> = sc.world.obstacles().iter().map(polygon_of).collect();
    let mut least = f64::INFINITY;
    let mut total = 0.0;
    for piece in &p.pieces {
        // Reeds–Shepp pieces of the scenario's radius: curvature ≤ 1/R.
        if (piece.radius() - turning_radius).abs() >= 1e-15 {
            return Err(format!("a piece of radius {}", piece.radius()));
        }
        total += piece.length();
        let poses = piece.sample(1e-3).map_err(|e| format!("sampling: {e}"))?;
        for q in poses {
            let corners = footprint
                .corners(q)
                .ok_or("rectangle footprints expected")?;
            if corners
                .iter()
                .any(|c| !(c[0] > b[0] && c[0] < b[2] && c[1] > b[1] && c[1] < b[3]))
            {
                return Err(format!("outside the bounds at {q:?}"));
            }
            for (i, poly) in polys.iter().enumerate() {
                if hitch_world::geom::polygons_overlap(&corners, poly) {
                    return Err(format!("collides with {} at {q:?}", sc.world.name(i)));
                }
            }
            least = least.min(sc.world.clearance(&footprint, q));
        }
    }
    if (total - p.length).abs() >= 1e-9 * (1.0 + total) {
        return Err(format!("pieces sum to {total}, the plan says {}", p.length));
    }
    if least < p.clearance.certified - 1e-12 {
        return Err(format!(
            "the certificate is not a lower bound: {least} vs {}",
            p.clearance.certified
        ));
    }
    Ok(least)
}
