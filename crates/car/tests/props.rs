//! Metric properties of the Reeds–Shepp distance (proptest).
//!
//! Ranges: positions in `[−5, 5]²`, headings in `[−π, π]`, radius 1 (and
//! radii in `[0.25, 4]` for the scaling law); rigid motions with translations
//! in `[−20, 20]²` and any rotation.

use hitch_car::{Pose, reeds_shepp};
use proptest::prelude::*;
use std::f64::consts::PI;

fn pose() -> impl Strategy<Value = Pose> {
    (-5.0..5.0f64, -5.0..5.0f64, -PI..PI).prop_map(|(x, y, t)| Pose::new(x, y, t))
}

fn d(a: Pose, b: Pose) -> f64 {
    reeds_shepp::distance(a, b, 1.0).unwrap()
}

proptest! {
    // A fixed seed and no failure file: every run checks the same 2,000
    // cases and writes nothing.
    #![proptest_config(ProptestConfig {
        cases: 2000,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20_261_224),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn symmetric(a in pose(), b in pose()) {
        let (ab, ba) = (d(a, b), d(b, a));
        prop_assert!((ab - ba).abs() <= 1e-9 * (1.0 + ab), "{} vs {}", ab, ba);
    }

    #[test]
    fn triangle_inequality(a in pose(), b in pose(), c in pose()) {
        let (ac, ab, bc) = (d(a, c), d(a, b), d(b, c));
        prop_assert!(ac <= ab + bc + 1e-9 * (1.0 + ac), "{} > {} + {}", ac, ab, bc);
    }

    #[test]
    fn invariant_under_plane_motions(a in pose(), b in pose(), tx in -20.0..20.0f64, ty in -20.0..20.0f64, rot in -PI..PI) {
        let m = Pose::new(tx, ty, rot);
        let (ab, mab) = (d(a, b), d(m.compose(a), m.compose(b)));
        prop_assert!((ab - mab).abs() <= 1e-9 * (1.0 + ab), "{} vs {}", ab, mab);
    }

    #[test]
    fn scales_with_the_radius(a in pose(), b in pose(), r in 0.25..4.0f64) {
        let ab = d(a, b);
        let scaled = reeds_shepp::distance(a.scaled(r), b.scaled(r), r).unwrap();
        prop_assert!((scaled - r * ab).abs() <= 1e-9 * r * (1.0 + ab), "{} vs {}", scaled, r * ab);
    }

    #[test]
    fn positive_definite(a in pose(), b in pose()) {
        let ab = d(a, b);
        prop_assert!(ab >= 0.0);
        prop_assert!(ab >= a.distance(b) - 1e-12, "no shorter than the straight line");
        prop_assert!(ab >= a.heading_distance(b) - 1e-12, "no faster than turning at full curvature");
    }

    /// Goals within `1e-6 R` of the start (the CLI refuses them; the
    /// library answers to its absolute tolerance, crate docs "Domain"):
    /// the answer is the least of the verified candidates and ends on the
    /// goal to the absolute tolerance.
    #[test]
    fn tiny_offsets_are_answered_by_the_shortest_verified_word(
        log_e in -10.0..-6.0f64,
        dir in -PI..PI,
        log_t in -8.0..-2.0f64,
        sign in prop::bool::ANY,
    ) {
        let e = 10f64.powf(log_e);
        let dth = if sign { 1.0 } else { -1.0 } * 10f64.powf(log_t);
        let (s, g) = (Pose::new(0.0, 0.0, 0.0), Pose::new(e * dir.cos(), e * dir.sin(), dth));
        let p = reeds_shepp::shortest(s, g, 1.0).unwrap();
        let least = reeds_shepp::candidates(s, g, 1.0)
            .unwrap()
            .iter()
            .map(|c| c.length())
            .fold(f64::INFINITY, f64::min);
        prop_assert!(p.length() <= least * (1.0 + 1e-12), "{} vs {}", p.length(), least);
        prop_assert!(p.end_pose().distance(g) <= 1e-10 * (1.0 + p.length()));
    }
}
