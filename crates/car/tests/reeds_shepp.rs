//! Reeds–Shepp: contract checks on random, degenerate and adversarial queries.

use crate::common::{RandomPose, Rng, TEST_LEN_TOL, assert_reaches, random_path};
use hitch_car::reeds_shepp::{self, Cost};
use hitch_car::{Gear, Pose, dubins};
use std::collections::BTreeSet;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

#[test]
fn identity_is_zero() {
    // `reeds_shepp` (crate) returns π here, PythonRobotics 2π.
    let mut rng = Rng::new(21);
    for _ in 0..1000 {
        let s = rng.pose(100.0);
        let p = reeds_shepp::shortest(s, s, rng.uniform(0.01, 100.0)).unwrap();
        assert_eq!(p.length(), 0.0, "{p}");
        assert_eq!(p.cusps(), 0);
    }
}

#[test]
fn goals_made_by_driving_random_words_are_never_beaten() {
    let mut rng = Rng::new(22);
    let mut words = BTreeSet::new();
    for i in 0..40_000 {
        let s = rng.pose(10.0);
        let r = if i % 2 == 0 {
            1.0
        } else {
            rng.uniform(0.2, 5.0)
        };
        let gen_path = random_path(&mut rng, s, r, true, PI);
        let g = gen_path.end_pose();
        let p = reeds_shepp::shortest(s, g, r).unwrap();
        assert_reaches(&p, g, "random word");
        assert!(
            p.length() <= gen_path.length() + TEST_LEN_TOL * r,
            "{p} is longer than the generating path {gen_path}"
        );
        assert!(p.cusps() <= 2 && p.segments().len() <= 5);
        words.insert(p.word().to_string());
    }
    // Many different words are used (not all 48 are hit by this generator).
    assert!(words.len() >= 30, "only {} words: {words:?}", words.len());
}

#[test]
fn every_word_family_is_reachable_and_optimal_for_itself() {
    // Goals made by driving the canonical short words of each family with
    // small random lengths: the answer is never longer.
    let mut rng = Rng::new(23);
    use hitch_car::Steer::{Left as L, Right as R, Straight as S};
    let fams: &[&[(hitch_car::Steer, f64)]] = &[
        &[(L, 1.0), (R, -1.0), (L, 1.0)],
        &[(L, 1.0), (R, -1.0), (L, -1.0)],
        &[(L, 1.0), (R, 1.0), (L, -1.0)],
        &[(L, 1.0), (S, 1.0), (L, 1.0)],
        &[(L, 1.0), (S, 1.0), (R, 1.0)],
        &[(L, 1.0), (R, 1.0), (L, -1.0), (R, -1.0)],
        &[(L, 1.0), (R, -1.0), (L, -1.0), (R, 1.0)],
        &[(L, 1.0), (R, -1.0), (S, -1.0), (L, -1.0)],
        &[(L, 1.0), (S, 1.0), (R, 1.0), (L, -1.0)],
        &[(L, 1.0), (R, -1.0), (S, -1.0), (L, -1.0), (R, 1.0)],
    ];
    for _ in 0..20_000 {
        let fam = fams[rng.below(fams.len())];
        let flip = if rng.below(2) == 0 { 1.0 } else { -1.0 };
        let mirror = rng.below(2) == 0;
        let u = rng.uniform(0.0, 1.2);
        let segs: Vec<hitch_car::Segment> = fam
            .iter()
            .enumerate()
            .map(|(i, &(st, g))| {
                let steer = if mirror { st.mirrored() } else { st };
                let gear = if g * flip > 0.0 {
                    Gear::Forward
                } else {
                    Gear::Backward
                };
                let len = match (fam.len(), i) {
                    (4, 1 | 2) if fam[2].0 != S && fam[1].0 != S => u,
                    (4 | 5, 1) if fam[2].0 == S => FRAC_PI_2,
                    (4, 2) if fam[1].0 == S => FRAC_PI_2,
                    (5, 3) => FRAC_PI_2,
                    _ => rng.uniform(0.0, 1.5),
                };
                hitch_car::Segment {
                    steer,
                    gear,
                    length: len,
                }
            })
            .collect();
        let s = rng.pose(5.0);
        let gen_path = hitch_car::Path::from_segments(s, 1.0, hitch_car::Model::ReedsShepp, &segs);
        let g = gen_path.end_pose();
        let p = reeds_shepp::shortest(s, g, 1.0).unwrap();
        assert_reaches(&p, g, "family word");
        assert!(
            p.length() <= gen_path.length() + TEST_LEN_TOL,
            "{p} longer than generating {gen_path}"
        );
    }
}

#[test]
fn goals_on_the_turning_circles_forward_and_back() {
    for i in 0..=400 {
        let t = i as f64 / 400.0 * TAU;
        for k in [1.0, -1.0] {
            for gear in [1.0, -1.0] {
                let a = gear * t;
                let g = Pose::new(k * 0.0 + a.sin(), k * (1.0 - a.cos()), k * a);
                let p = reeds_shepp::shortest(Pose::ORIGIN, g, 1.0).unwrap();
                assert_reaches(&p, g, "on circle");
                assert!(p.length() <= t.min(TAU - t) + 1e-9, "t = {t}: {p}");
            }
        }
    }
}

#[test]
fn goals_a_rounding_error_away() {
    let mut rng = Rng::new(24);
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
            let p = reeds_shepp::shortest(s, g, 1.0).unwrap();
            assert_reaches(&p, g, "rounding error away");
            assert!(p.length() < 1e-3, "small-time controllable: {p}");
        }
    }
}

#[test]
fn never_longer_than_dubins() {
    let mut rng = Rng::new(25);
    for _ in 0..5000 {
        let s = rng.pose(10.0);
        let g = rng.pose(10.0);
        let d = dubins::shortest(s, g, 1.0).unwrap();
        let r = reeds_shepp::shortest(s, g, 1.0).unwrap();
        assert!(r.length() <= d.length() + 1e-12);
        assert_reaches(&r, g, "random");
    }
}

#[test]
fn candidates_sorted_distinct_and_reach() {
    let mut rng = Rng::new(26);
    for _ in 0..1000 {
        let s = rng.pose(3.0);
        let g = rng.pose(3.0);
        let c = reeds_shepp::candidates(s, g, 1.0).unwrap();
        assert!(!c.is_empty());
        let mut words = BTreeSet::new();
        for w in c.windows(2) {
            assert!(w[0].length() <= w[1].length());
        }
        for p in c.iter() {
            assert_reaches(p, g, "candidate");
            assert!(words.insert(p.word().to_string()), "duplicate word");
        }
        let best = reeds_shepp::shortest(s, g, 1.0).unwrap();
        assert!((best.length() - c[0].length()).abs() < 1e-12);
    }
}

#[test]
fn penalized_cost() {
    let mut rng = Rng::new(27);
    let cost = Cost {
        reverse_factor: 2.0,
        gear_change: 1.5,
    };
    for _ in 0..2000 {
        let s = rng.pose(5.0);
        let g = rng.pose(5.0);
        let p = reeds_shepp::shortest_with_cost(s, g, 1.0, cost).unwrap();
        assert_reaches(&p, g, "cost");
        let plain = reeds_shepp::shortest(s, g, 1.0).unwrap();
        let pc = p.cost(cost.reverse_factor, cost.gear_change);
        assert!(pc <= plain.cost(cost.reverse_factor, cost.gear_change) + 1e-12);
        assert!(p.length() >= plain.length() - 1e-12);
        for c in reeds_shepp::candidates(s, g, 1.0).unwrap().iter() {
            assert!(pc <= c.cost(cost.reverse_factor, cost.gear_change) + 1e-9);
        }
        let same = reeds_shepp::shortest_with_cost(s, g, 1.0, Cost::default()).unwrap();
        assert!((same.length() - plain.length()).abs() < 1e-12);
    }
}

#[test]
fn gears_and_words_are_consistent() {
    let mut rng = Rng::new(28);
    for _ in 0..2000 {
        let s = rng.pose(5.0);
        let g = rng.pose(5.0);
        let p = reeds_shepp::shortest(s, g, 1.0).unwrap();
        let w = p.word().to_string();
        assert_eq!(w.len(), 2 * p.segments().len());
        for (seg, ch) in p.segments().iter().zip(w.as_bytes().chunks(2)) {
            assert_eq!(seg.steer.letter() as u8, ch[0]);
            assert_eq!(
                if seg.gear == Gear::Forward {
                    b'+'
                } else {
                    b'-'
                },
                ch[1]
            );
        }
        assert!((p.forward_length() + p.reverse_length() - p.length()).abs() < 1e-12);
    }
}
