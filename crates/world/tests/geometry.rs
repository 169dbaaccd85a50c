//! Property tests of the geometry against the `geo` crate.
//!
//! Strategies (fixed ranges): star-shaped simple polygons with 3–10
//! vertices, one per angular sector of `2π/n` (so simple, usually
//! non-convex), centres in `[−5, 5]²`, radii in `[0.3, 3]`; points in
//! `[−9, 9]²`; segments with endpoints on the integer lattice `[−4, 4]²`
//! (exact arithmetic: collinear, touching and overlapping cases are
//! frequent) and in continuous `[−5, 5]²`.

use geo::{Contains, Distance, Euclidean, Intersects, Line, LineString, Polygon, coord};
use hitch_world::geom;
use proptest::prelude::*;

fn star() -> impl Strategy<Value = Vec<[f64; 2]>> {
    (3usize..=10, -5.0..5.0f64, -5.0..5.0f64).prop_flat_map(|(n, cx, cy)| {
        (
            proptest::collection::vec(0.0..0.8f64, n),
            proptest::collection::vec(0.3..3.0f64, n),
        )
            .prop_map(move |(jit, rad)| {
                (0..n)
                    .map(|k| {
                        let a = std::f64::consts::TAU * (k as f64 + jit[k]) / n as f64;
                        [cx + rad[k] * a.cos(), cy + rad[k] * a.sin()]
                    })
                    .collect()
            })
    })
}

fn to_geo(p: &[[f64; 2]]) -> Polygon<f64> {
    Polygon::new(
        LineString::from(p.iter().map(|q| (q[0], q[1])).collect::<Vec<_>>()),
        vec![],
    )
}

fn lattice() -> impl Strategy<Value = [f64; 2]> {
    (-4i32..=4, -4i32..=4).prop_map(|(x, y)| [x as f64, y as f64])
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 2000,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(8),
        ..ProptestConfig::default()
    })]

    #[test]
    fn stars_are_simple(p in star()) {
        prop_assert!(geom::is_simple(&p));
    }

    #[test]
    fn point_in_polygon_matches_geo(p in star(), x in -9.0..9.0f64, y in -9.0..9.0f64) {
        let g = to_geo(&p);
        let pt = geo::Point::new(x, y);
        // geo: `contains` is the interior, `intersects` the closed set.
        let closed = g.intersects(&pt);
        prop_assert_eq!(geom::point_in_polygon([x, y], &p), closed);
        if !closed {
            let d = Euclidean.distance(&pt, &g);
            prop_assert!((geom::point_polygon_distance([x, y], &p) - d).abs() <= 1e-12 * (1.0 + d));
        } else {
            prop_assert!(g.contains(&pt) || geom::point_polygon_distance([x, y], &p) == 0.0);
        }
    }

    #[test]
    fn lattice_segments_match_geo(a in lattice(), b in lattice(), c in lattice(), d in lattice()) {
        let l1 = Line::new(coord! { x: a[0], y: a[1] }, coord! { x: b[0], y: b[1] });
        let l2 = Line::new(coord! { x: c[0], y: c[1] }, coord! { x: d[0], y: d[1] });
        prop_assert_eq!(geom::segments_intersect(a, b, c, d), l1.intersects(&l2));
        let dist = Euclidean.distance(&l1, &l2);
        prop_assert!((geom::segment_distance(a, b, c, d) - dist).abs() <= 1e-12);
    }

    #[test]
    fn continuous_segments_match_geo(a in (-5.0..5.0f64, -5.0..5.0f64), b in (-5.0..5.0f64, -5.0..5.0f64), c in (-5.0..5.0f64, -5.0..5.0f64), d in (-5.0..5.0f64, -5.0..5.0f64)) {
        let (a, b, c, d) = ([a.0, a.1], [b.0, b.1], [c.0, c.1], [d.0, d.1]);
        let l1 = Line::new(coord! { x: a[0], y: a[1] }, coord! { x: b[0], y: b[1] });
        let l2 = Line::new(coord! { x: c[0], y: c[1] }, coord! { x: d[0], y: d[1] });
        prop_assert_eq!(geom::segments_intersect(a, b, c, d), l1.intersects(&l2));
        let dist = Euclidean.distance(&l1, &l2);
        prop_assert!((geom::segment_distance(a, b, c, d) - dist).abs() <= 1e-12);
    }

    #[test]
    fn polygon_overlap_and_distance_match_geo(p in star(), q in star()) {
        let (gp, gq) = (to_geo(&p), to_geo(&q));
        prop_assert_eq!(geom::polygons_overlap(&p, &q), gp.intersects(&gq));
        let d = Euclidean.distance(&gp, &gq);
        prop_assert!((geom::polygon_distance(&p, &q) - d).abs() <= 1e-12 * (1.0 + d));
    }
}
