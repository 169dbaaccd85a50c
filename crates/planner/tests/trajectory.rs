//! The trailer robot's plans as trajectories (`Plan::resample`): fixed
//! spacing, and the sampled path re-driven on the true system.

use crate::common::random_queries::random_query;
use hitch_core::trajectory::{Limits, Trajectory};
use hitch_planner::{PlanOptions, plan};
use hitch_trailer::{ControlTable, TrailerPose, TrailerRobot};

/// Spacing exactly `ds` between consecutive samples except next to a
/// breakpoint; interior samples on the grid `k · ds`.
fn check_spacing(tr: &Trajectory, ds: f64) {
    let b = tr.breakpoints();
    let s = tr.samples();
    for i in 0..s.len() - 1 {
        if b.contains(&i) || b.contains(&(i + 1)) {
            assert!(s[i + 1].s >= s[i].s && s[i + 1].s - s[i].s <= ds * (1.0 + 1e-12));
            continue;
        }
        let k = (s[i].s / ds).round();
        assert!(
            (s[i].s - k * ds).abs() <= 1e-12 * (1.0 + s[i].s),
            "sample {i} off grid"
        );
        assert!(
            ((s[i + 1].s - s[i].s) - ds).abs() <= 1e-12 * (1.0 + s[i].s),
            "spacing at {i}"
        );
    }
}

/// Drive the true system (hitch-trailer's simulation) with the controls
/// read from the samples: on each interval `u₁ = gear`, `u₂ = Δθ/Δs`
/// for the time `Δs` (a turn on the spot, `u₁ = 0`, where `Δs = 0` and
/// the heading changes), and return the largest distance of the
/// simulated robot, joint angle and trailer axle to the samples.
fn redrive(robot: &TrailerRobot, tr: &Trajectory) -> f64 {
    let s = tr.samples();
    let mut durations = vec![];
    let mut values = vec![];
    let mut at = vec![0usize]; // interval count before each sample
    for w in s.windows(2) {
        let ds = w[1].s - w[0].s;
        let dth = w[1].theta - w[0].theta;
        if ds > 0.0 {
            durations.push(ds);
            values.push((f64::from(w[0].gear), dth / ds));
        } else if dth != 0.0 {
            durations.push(dth.abs());
            values.push((0.0, dth.signum()));
        }
        at.push(durations.len());
    }
    let law = ControlTable::piecewise_constant(&durations, &values).unwrap();
    let p0 = s[0].trailer.unwrap();
    let q0 = TrailerPose::new(s[0].x, s[0].y, s[0].theta, p0.phi);
    let sim = robot.simulate(q0, &law).unwrap();
    let mut times = vec![0.0];
    for d in &durations {
        times.push(times[times.len() - 1] + d);
    }
    let mut worst = 0.0f64;
    for (i, p) in s.iter().enumerate() {
        let q = sim.pose_at(times[at[i]].min(sim.span().1)).unwrap();
        let (_, axle) = robot.hitch_and_axle(&q);
        let tp = p.trailer.unwrap();
        worst = worst
            .max((q.x - p.x).hypot(q.y - p.y))
            .max((q.phi - tp.phi).abs())
            .max((axle[0] - tp.x).hypot(axle[1] - tp.y));
    }
    worst
}

#[test]
fn trailer_plans_resample_at_a_fixed_spacing_and_redrive_on_the_true_system() {
    let limits = Limits {
        v_forward: 1.5,
        v_reverse: 0.5,
        a_max: 0.8,
        a_lateral: 0.6,
        steer_rate: f64::INFINITY,
        yaw_rate: 1.0,
    };
    let mut worst = [0.0f64; 2];
    let mut checked = 0;
    for i in 0..12 {
        let (r, q0, q1) = random_query(21, i);
        let Ok(p) = plan(&r, &q0, &q1, &PlanOptions::default()) else {
            continue;
        };
        checked += 1;
        for (j, ds) in [0.02, 0.005].into_iter().enumerate() {
            let mut tr = p.resample(ds).unwrap();
            check_spacing(&tr, ds);
            let first = &tr.samples()[0];
            let last = tr.samples().last().unwrap();
            assert!((first.x - q0.x).hypot(first.y - q0.y) <= 1e-12);
            assert!((last.x - p.reached.x).hypot(last.y - p.reached.y) <= 1e-9);
            // Gear changes only at the listed cusps.
            for w in 1..tr.samples().len() {
                let changed = tr.samples()[w].gear != tr.samples()[w - 1].gear;
                assert_eq!(changed, tr.cusps().contains(&w));
            }
            assert_eq!(tr.cusps().len(), p.cusps().unwrap(), "query {i}");
            worst[j] = worst[j].max(redrive(&r, &tr));
            tr.time_parametrize(&limits).unwrap();
            assert!(tr.limit_violation(&limits) <= 0.0, "query {i}");
            for w in tr.samples().windows(2) {
                assert!(w[1].t >= w[0].t);
            }
        }
    }
    eprintln!(
        "{checked} plans; re-driven error at ds = 0.02: {:.2e}, at 0.005: {:.2e}",
        worst[0], worst[1]
    );
    assert!(checked >= 10);
    // Piecewise-constant controls read from the samples converge faster
    // than first order in ds (measured: 2.2e-2 at ds = 0.02, 2.3e-3 at
    // 0.005; θ(s) ~ √s near the cusps, the reverse trailer unstable).
    assert!(worst[0] <= 4e-2, "{worst:?}");
    assert!(worst[1] <= 0.25 * worst[0], "{worst:?}");
}
