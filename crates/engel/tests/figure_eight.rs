//! Targets next to the figure-eight points δ_ρ(0, 0, 0, ±1) (`docs/math/engel.md#figure-eight-points`:
//! a one-parameter family of minimizers, k = k₀, where f_z has a double
//! root and t_cut is ill-conditioned), in every direction and at every
//! scale: the solver must return a certified geodesic for all of them,
//! its controls (integrated independently) must reach the target, its
//! length must tend to the figure-eight length like the quasi-norm
//! distance, and a brute-force multi-start around the figure-eight family
//! must find nothing shorter.

use crate::common::*;
use crate::optimality::brute_lm;
use hitch_engel::group::{homogeneous_norm, inverse, product};
use hitch_engel::solve;
use rayon::prelude::*;

/// Sub-Riemannian distance vs quasi-norm: |ℓ(q) − ℓ(q₈)| ≤ d(q₈, q) ≤
/// C_N N(q₈⁻¹q) with C_N = max of the distance on the unit quasi-sphere
/// N = 1; the v-axis point (0, 0, 0, 1) alone has distance 6.37, so the
/// bound is asserted with C = 8 (the planner's locality constant).
const C_LOCAL: f64 = 8.0;

/// Targets once reported as failures, and a seeded sweep:
/// all 15 masks of perturbed components × Euclidean / homogeneous
/// perturbation × ε = 10⁻¹ … 10⁻⁸ (240 targets).
fn targets() -> Vec<([f64; 4], [f64; 4])> {
    let mut out = vec![
        ([0.001, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 1.0]),
        ([1e-4, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 1.0]),
        ([0.001, 0.0, 0.001, 1.0], [0.0, 0.0, 0.0, 1.0]),
        ([0.001, 0.001, 0.0, 1.0], [0.0, 0.0, 0.0, 1.0]),
        ([1e-8, 0.0, 0.0, -1.0], [0.0, 0.0, 0.0, -1.0]),
        ([0.0, 1e-8, 0.0, 1.0], [0.0, 0.0, 0.0, 1.0]),
        ([0.0, 0.0, 1e-8, 1.0], [0.0, 0.0, 0.0, 1.0]),
    ];
    let mut rng = Rng(2026);
    for mask in 1..16u8 {
        for weighted in [false, true] {
            for e in 1..=8 {
                let eps = 10f64.powi(-e) * rng.uniform(0.5, 1.0);
                out.push(near_eight_target(&mut rng, eps, mask, weighted));
            }
        }
    }
    out
}

#[test]
fn every_target_next_to_the_figure_eights_is_solved() {
    let ts = targets();
    // Each answer with the end point of its controls, integrated by RK4
    // (+ Richardson) of q' = u₁X₁ + u₂X₂, independent of the crate.
    let results: Vec<_> = ts
        .par_iter()
        .map(|(q, _)| {
            solve(*q).map(|g| {
                let end = integrate_controls_richardson(&|s| g.controls_at(s), g.length(), 1500);
                (g, end)
            })
        })
        .collect();
    let (mut worst_ode, mut worst_c, mut checked) = (0.0_f64, 0.0_f64, 0);
    for (i, ((q, q8), r)) in ts.iter().zip(results).enumerate() {
        let (g, end) = r.unwrap_or_else(|e| panic!("#{i} {q:?}: {e}"));
        let l = g.length();
        let c = g.certificate();
        assert!(c.residual <= 1e-10, "#{i} {q:?}: residual {}", c.residual);
        assert!(
            scaled_dist(g.point_at(l), *q, l) < 1e-9,
            "#{i} {q:?}: point_at"
        );
        let miss = scaled_dist(end, *q, l);
        worst_ode = worst_ode.max(miss);
        checked += 1;
        assert!(miss < 1e-9, "#{i} {q:?}: controls miss {miss:e}");
        // Continuity at the figure-eight point in the quasi-norm distance.
        let d = homogeneous_norm(product(inverse(*q8), *q));
        let l8 = eight_length(q8[3]);
        assert!(
            (l - l8).abs() <= C_LOCAL * d + 1e-13 * l8,
            "#{i} {q:?}: |l - l8| = {:e} > {C_LOCAL} d = {:e}",
            (l - l8).abs(),
            C_LOCAL * d
        );
        if d > 0.0 {
            worst_c = worst_c.max((l - l8).abs() / d);
        }
    }
    println!(
        "figure-eight neighbourhood: {} / {} solved; controls of {checked} integrated: worst miss {worst_ode:.1e}; max |l - l8| / d = {worst_c:.3}",
        ts.len(),
        ts.len()
    );
}

/// Brute force (plain LM with forward differences from starts on and
/// around the k₀ family at every phase, no cut filter) on a few targets of
/// the sweep, including exact-axis ones (z = 0: the optimal geodesics sit
/// exactly at the cut time): nothing shorter than the solver's geodesic
/// (120 starts per target; measured: 100, 49, 24, 21, 2, 19 converged
/// starts, none shorter).
#[test]
fn brute_force_around_the_figure_eight_family() {
    let pi = std::f64::consts::PI;
    let ts = [
        [0.01, 0.0, 0.0, 1.0],
        [-3e-3, 0.0, 0.0, -1.0],
        [0.0, 2e-3, 0.0, 1.0],
        [0.0, 0.0, 1e-2, 1.0],
        [0.0, 0.0, 3e-3, -1.0],
        [2e-3, -1e-3, 3e-4, 1.0],
    ];
    let mut rng = Rng(31);
    let mut report = Vec::new();
    for q in ts {
        let n = homogeneous_norm(q);
        let best = solve(q).unwrap().length();
        let sig = (8.0 * 1.160_524_866_265_211 / (3.0 * q[3].abs())).cbrt();
        let starts: Vec<[f64; 4]> = (0..120)
            .map(|_| {
                let k = 0.908_908_557_548_541 * rng.uniform(0.99, 1.01);
                let par = hitch_elliptic::Parameter::from_mc((1.0 - k) * (1.0 + k)).unwrap();
                let kk = par.complete_k();
                let t = 4.0 * kk / sig * rng.uniform(0.995, 1.005);
                let (sn, cn, dn) = par.sn_cn_dn(rng.uniform(0.0, 4.0 * kk));
                let (th, c) = (2.0 * (k * sn).atan2(dn), 2.0 * k * sig * cn);
                if q[3] > 0.0 {
                    [th, c * t, sig * sig * t * t, t]
                } else {
                    [th + pi, c * t, -sig * sig * t * t, t]
                }
            })
            .collect();
        let ends: Vec<_> = starts.par_iter().map(|w| brute_lm(*w, q, n)).collect();
        let (mut found, mut shortest) = (0, f64::INFINITY);
        for (len, res) in ends.into_iter().flatten() {
            if res < 1e-9 {
                found += 1;
                shortest = shortest.min(len);
                assert!(
                    len >= best * (1.0 - 1e-9),
                    "{q:?}: brute force found length {len} < solver {best}"
                );
            }
        }
        report.push((found, shortest / best));
    }
    println!(
        "brute force around the figure-eights (converged starts, shortest/solver): {report:?}"
    );
    // The hardest: the ψ image of (0, 0, 3e-3, 1), whose minimizer is the
    // ε₂-fixed geodesic sn τ = 0 (phase direction nearly degenerate): 2 of
    // the 120 starts converge; with 48 starts none did.
    assert!(
        report.iter().all(|r| r.0 > 0),
        "the search is too weak to mean anything: {report:?}"
    );
}
