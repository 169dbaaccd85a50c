//! Dubins: contract checks on random, degenerate and adversarial queries.

use crate::common::{RandomPose, Rng, TEST_LEN_TOL, assert_reaches, random_path};
use hitch_car::{Pose, dubins};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

#[test]
fn walker_loop_case_is_a_quarter_turn() {
    // Walker's C library and its ports return 7.854 here.
    let g = Pose::new(1.0, 1.0, FRAC_PI_2);
    let p = dubins::shortest(Pose::ORIGIN, g, 1.0).unwrap();
    assert!((p.length() - FRAC_PI_2).abs() < 1e-12, "{p}");
    assert_reaches(&p, g, "quarter turn");
}

#[test]
fn identity_is_zero_for_any_start_and_radius() {
    let mut rng = Rng::new(1);
    for _ in 0..1000 {
        let s = rng.pose(100.0);
        let r = rng.uniform(0.01, 100.0);
        let p = dubins::shortest(s, s, r).unwrap();
        assert_eq!(p.length(), 0.0, "{p}");
    }
    // Unnormalized headings that differ by whole turns are the same pose.
    let p = dubins::shortest(
        Pose::new(1.0, 2.0, 0.5),
        Pose::new(1.0, 2.0, 0.5 + 4.0 * TAU),
        1.0,
    )
    .unwrap();
    assert!(p.length() < 1e-12, "{p}");
}

#[test]
fn goals_made_by_driving_random_words_are_never_beaten() {
    let mut rng = Rng::new(2);
    let mut strictly_shorter = 0;
    for i in 0..20_000 {
        let s = rng.pose(10.0);
        let r = if i % 2 == 0 {
            1.0
        } else {
            rng.uniform(0.2, 5.0)
        };
        let gen_path = random_path(&mut rng, s, r, false, 2.0 * PI);
        let g = gen_path.end_pose();
        let p = dubins::shortest(s, g, r).unwrap();
        assert_reaches(&p, g, "random word");
        assert!(
            p.length() <= gen_path.length() + TEST_LEN_TOL * r,
            "{p} is longer than the generating path {gen_path}"
        );
        if p.length() < gen_path.length() - 1e-9 {
            strictly_shorter += 1;
        }
    }
    assert!(
        strictly_shorter > 1000,
        "the generator should often be suboptimal"
    );
}

#[test]
fn goals_on_the_turning_circles() {
    for i in 0..=400 {
        let t = i as f64 / 400.0 * TAU;
        for k in [1.0, -1.0] {
            // Driving an arc of length t on the left (k = 1) or right circle.
            let g = Pose::new(t.sin(), k * (1.0 - t.cos()), k * t);
            let p = dubins::shortest(Pose::ORIGIN, g, 1.0).unwrap();
            assert_reaches(&p, g, "on circle");
            let expect = if i == 400 { 0.0 } else { t };
            assert!(p.length() <= expect + 1e-9, "t = {t}: {p}");
            // Positions on the circle with other headings: must not panic, must reach.
            for h in [0.0, 1.0, PI, -2.0] {
                let g2 = Pose::new(g.x, g.y, h);
                let p = dubins::shortest(Pose::ORIGIN, g2, 1.0).unwrap();
                assert_reaches(&p, g2, "on circle, other heading");
            }
        }
    }
}

#[test]
fn goals_a_rounding_error_away() {
    let mut rng = Rng::new(3);
    for _ in 0..2000 {
        let s = rng.pose(10.0);
        for (dx, dy, dth) in [
            (1e-15, 0.0, 0.0),
            (0.0, 1e-15, 0.0),
            (0.0, 0.0, 1e-15),
            (0.0, 0.0, -1e-16),
            (-1e-15, 1e-15, -1e-15),
        ] {
            let g = Pose::new(s.x + dx, s.y + dy, s.theta + dth);
            let p = dubins::shortest(s, g, 1.0).unwrap();
            assert_reaches(&p, g, "rounding error away");
            // Either essentially nothing or a loop; never more than a loop and a bit.
            assert!(p.length() < 1e-9 || p.length() < TAU + 1e-6, "{p}");
        }
        // Straight ahead by a rounding error: no loop.
        let (sn, cs) = s.theta.sin_cos();
        let g = Pose::new(s.x + 1e-14 * cs, s.y + 1e-14 * sn, s.theta);
        let p = dubins::shortest(s, g, 1.0).unwrap();
        assert!(p.length() < 1e-12, "{p}");
    }
}

#[test]
fn candidates_are_sorted_and_all_reach() {
    let mut rng = Rng::new(4);
    for _ in 0..3000 {
        let s = rng.pose(5.0);
        let g = rng.pose(5.0);
        let c = dubins::candidates(s, g, 1.0).unwrap();
        assert!(
            c.len() >= 4,
            "CSC words with distinct circles: at least LSL, RSR"
        );
        for w in c.windows(2) {
            assert!(w[0].length() <= w[1].length());
        }
        let mut words = Vec::new();
        for p in c.iter() {
            assert_reaches(p, g, "candidate");
            let w = p.word().to_string();
            assert!(dubins::WORDS.contains(&w.as_str()));
            assert!(!words.contains(&w));
            words.push(w);
        }
        let best = dubins::shortest(s, g, 1.0).unwrap();
        assert!((best.length() - c[0].length()).abs() < 1e-12);
    }
}

#[test]
fn scaling_the_radius_scales_the_length() {
    let mut rng = Rng::new(5);
    for _ in 0..2000 {
        let s = rng.pose(5.0);
        let g = rng.pose(5.0);
        let k = rng.uniform(0.1, 10.0);
        let a = dubins::shortest(s, g, 1.0).unwrap().length();
        let b = dubins::shortest(s.scaled(k), g.scaled(k), k)
            .unwrap()
            .length();
        assert!((b - k * a).abs() <= 1e-9 * k * (1.0 + a), "{a} {b} {k}");
    }
}

#[test]
fn sampling_matches_pose_at_and_ends_at_goal() {
    let mut rng = Rng::new(6);
    for _ in 0..200 {
        let s = rng.pose(5.0);
        let g = rng.pose(5.0);
        let p = dubins::shortest(s, g, 0.7).unwrap();
        let poses = p.sample(0.05).unwrap();
        assert_eq!(poses[0], s.normalized());
        assert_eq!(*poses.last().unwrap(), p.end_pose());
        for w in poses.windows(2) {
            // Unit speed: consecutive samples at most one step apart.
            assert!(w[0].distance(w[1]) <= 0.05 + 1e-12);
        }
    }
}

#[test]
fn pruned_shortest_equals_the_best_of_all_candidates() {
    // `shortest` prunes with a polynomial atan2; `candidates` evaluates every
    // word exactly. They must agree on every query, at every scale.
    let mut rng = Rng::new(7);
    for i in 0..60_000 {
        let half = [0.5, 2.0, 4.0, 10.0, 100.0][i % 5];
        let s = rng.pose(half);
        let g = rng.pose(half);
        let best = dubins::shortest(s, g, 1.0).unwrap();
        let all = dubins::candidates(s, g, 1.0).unwrap();
        assert!(
            (best.length() - all[0].length()).abs() <= 1e-12 * (1.0 + best.length()),
            "{best} vs {}",
            all[0]
        );
    }
}
