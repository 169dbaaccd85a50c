//! Maxwell points: two distinct geodesics of equal length meeting at the cut
//! time (ε₂ in C1 for k ≤ k₀ and in C2, ε₁ in C1 for k > k₀, C6); the solver
//! returns both.

use crate::common::from_elliptic;
use crate::common::*;
use hitch_elliptic::ellip_k_mc;
use hitch_engel::{Covector, Multiplicity, cut_time, exp_map, p1_of_mc, solve_all};

fn check_pair(l: Covector, t: f64, what: &str) {
    let tc = cut_time(l);
    assert!(
        (t / tc - 1.0).abs() < 1e-12,
        "{what}: t = {t} is not t_cut = {tc}"
    );
    let q = exp_map(l, t).unwrap();
    let all = solve_all(q).unwrap();
    assert!(
        all.len() >= 2,
        "{what}: only {} minimizer(s) for {q:?}",
        all.len()
    );
    for g in &all {
        assert!(
            (g.length() - t).abs() < 1e-9 * t,
            "{what}: length {} vs {t}",
            g.length()
        );
        assert!(
            g.certificate().residual < 1e-9,
            "{what}: residual {}",
            g.certificate().residual
        );
        assert!(matches!(g.certificate().multiplicity, Multiplicity::Finite(n) if n == all.len()));
        // Independent check: the controls reach q.
        let end = integrate_controls(&|s| g.controls_at(s), g.length(), 20_000);
        assert!(
            scaled_dist(end, q, t) < 1e-8,
            "{what}: controls miss {:e}",
            scaled_dist(end, q, t)
        );
    }
    // The two curves are different (far apart somewhere).
    let sep = (1..50)
        .map(|i| {
            let s = t * i as f64 / 50.0;
            scaled_dist(all[0].point_at(s), all[1].point_at(s), t)
        })
        .fold(0.0, f64::max);
    assert!(
        sep > 0.05,
        "{what}: the minimizers coincide (separation {sep})"
    );
    println!(
        "Maxwell {what}: {} minimizers of length {t:.12}, separation {sep:.2}",
        all.len()
    );
}

#[test]
fn maxwell_points_have_two_minimizers() {
    let mut rng = Rng(99);
    // ε₂ in C1, k ≤ k₀: t = 4K/σ (x = 0).
    for &k in &[0.5, 0.8, 0.9] {
        let mc = (1.0 - k) * (1.0 + k);
        let kk = ellip_k_mc(mc);
        let (l, t) = from_elliptic(
            true,
            k,
            rng.uniform(0.2, 0.8) * kk,
            2.0 * kk,
            rng.uniform(0.5, 2.0),
            1.0,
            false,
        );
        check_pair(l, t, &format!("C1 k={k} (eps2)"));
    }
    // ε₁ in C1, k > k₀: t = 2p_z/σ (z = 0), both signs of α.
    for &(k, neg) in &[(0.92, false), (0.95, true), (0.99, false)] {
        let mc = (1.0 - k) * (1.0 + k);
        let kk = ellip_k_mc(mc);
        let (l, t) = from_elliptic(
            true,
            k,
            rng.uniform(0.2, 0.8) * kk,
            p1_of_mc(mc),
            rng.uniform(0.5, 2.0),
            1.0,
            neg,
        );
        check_pair(l, t, &format!("C1 k={k} (eps1)"));
    }
    // C2: t = 2kK/σ (x = 0).
    for &k in &[0.3, 0.8] {
        let mc = (1.0 - k) * (1.0 + k);
        let kk = ellip_k_mc(mc);
        let (l, t) = from_elliptic(
            false,
            k,
            rng.uniform(0.2, 0.8) * kk,
            kk,
            rng.uniform(0.5, 2.0),
            1.0,
            false,
        );
        check_pair(l, t, &format!("C2 k={k}"));
    }
    // C6: t = 2π/|c|.
    let c = 1.3;
    check_pair(
        Covector::new(0.7, c, 0.0),
        2.0 * std::f64::consts::PI / c,
        "C6",
    );
}
