//! Markov's problem: shortest path to a point, final heading free.

use crate::common::{RandomPose, Rng};
use hitch_car::{Pose, dubins};
use std::f64::consts::{PI, TAU};

#[test]
fn never_longer_than_dubins_and_close_to_the_best_heading() {
    let mut rng = Rng::new(11);
    for _ in 0..500 {
        let s = rng.pose(4.0);
        let (x, y) = (rng.uniform(-4.0, 4.0), rng.uniform(-4.0, 4.0));
        let m = dubins::shortest_to_point(s, x, y, 1.0).unwrap();
        let e = m.end_pose();
        assert!((e.x - x).abs() < 1e-9 && (e.y - y).abs() < 1e-9, "{m}");
        // Dubins to the end pose of the Markov path is at most as long (it is that path).
        let d_end = dubins::shortest(s, e, 1.0).unwrap().length();
        assert!(d_end <= m.length() + 1e-9);
        // Markov is the minimum over headings: a fine scan never beats it and
        // comes close to it.
        let mut best = f64::INFINITY;
        for i in 0..720 {
            let th = -PI + i as f64 * TAU / 720.0;
            let d = dubins::shortest(s, Pose::new(x, y, th), 1.0)
                .unwrap()
                .length();
            assert!(d >= m.length() - 1e-9, "heading {th}: {d} < markov {m}");
            best = best.min(d);
        }
        assert!(best - m.length() < 0.02, "scan {best} vs markov {m}");
    }
}

#[test]
fn candidates_sorted_and_reach() {
    let mut rng = Rng::new(12);
    for _ in 0..2000 {
        let s = rng.pose(3.0);
        let (x, y) = (rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0));
        let c = hitch_car::markov::candidates(s, x, y, 1.0).unwrap();
        assert!(!c.is_empty());
        for w in c.windows(2) {
            assert!(w[0].length() <= w[1].length());
        }
        for p in c.iter() {
            let e = p.end_pose();
            assert!((e.x - x).abs() < 1e-9 && (e.y - y).abs() < 1e-9, "{p}");
        }
    }
}

#[test]
fn points_on_the_circles_and_at_the_start() {
    for i in 0..=200 {
        let t = i as f64 / 200.0 * TAU;
        for k in [1.0, -1.0] {
            let (x, y) = (t.sin(), k * (1.0 - t.cos()));
            let p = dubins::shortest_to_point(Pose::ORIGIN, x, y, 1.0).unwrap();
            let e = p.end_pose();
            assert!((e.x - x).abs() < 1e-9 && (e.y - y).abs() < 1e-9, "{p}");
            assert!(p.length() <= t + 1e-9, "{p}");
        }
    }
    let p = dubins::shortest_to_point(Pose::new(2.0, 3.0, 1.0), 2.0, 3.0, 1.0).unwrap();
    assert_eq!(p.length(), 0.0);
}
