//! Targets next to the abnormal lines (0, ±T, 0, ±T³/6) that are not made
//! by Exp: every answer must reach the target (certificate residual, and
//! its controls integrated independently by RK4 + Richardson), be at least
//! as long as the planar distance √(x² + y²), and every target must be
//! solved.

use crate::common::{Rng, integrate_controls_richardson, scaled_dist};

#[test]
fn near_line_targets_not_made_by_exp() {
    let mut rng = Rng(2026);
    let n = 40;
    let (mut solved, mut arcs, mut checked) = (0, 0, 0);
    let mut worst = 0.0_f64;
    for i in 0..n {
        let t = rng.range(0.5, 2.0) * rng.sign();
        let e = 10f64.powf(rng.range(-3.0, -1.0)) * t.abs();
        let (a, b, c, d) = (
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
        );
        let q = [
            e * a,
            t + e * e * b / t.abs(),
            e * c,
            t * t * t / 6.0 + e * e * d * t,
        ];
        let Ok(g) = hitch_engel::solve(q) else {
            continue;
        };
        solved += 1;
        let len = g.length();
        let s: hitch_engel::Point = q;
        let scale = (q[0] * q[0] + q[1] * q[1]).sqrt();
        assert!(len >= scale * (1.0 - 1e-12), "#{i}: {len} < planar {scale}");
        assert!(
            g.certificate().residual <= 1e-10,
            "#{i}: {:?}",
            g.certificate()
        );
        assert!(g.certificate().t_over_tcut <= 1.0 + 1e-9, "#{i}");
        let p = g.point_at(len);
        assert!(
            scaled_dist(p, s, len) <= 1e-10,
            "#{i}: point_at {p:?} vs {q:?}"
        );
        let sep = g.certificate().modulus.is_some_and(|k| k > 1.0 - 1e-12);
        arcs += usize::from(sep);
        // Every near-separatrix answer and every 4th other: the controls,
        // integrated independently.
        if sep || i % 4 == 0 {
            checked += 1;
            let u = |t: f64| g.controls_at(t);
            let r = integrate_controls_richardson(&u, len, 4000);
            let dq = scaled_dist(r, s, len);
            worst = worst.max(dq);
            assert!(
                dq <= 1e-8,
                "#{i}: controls reach {r:?}, target {q:?} ({dq:e})"
            );
        }
    }
    println!(
        "near-line targets: {solved}/{n} solved ({arcs} with 1 − k < 1e-12), controls of {checked} checked, worst {worst:e}"
    );
    assert_eq!(solved, n, "near-line targets unsolved");
}
