//! Targets next to the abnormal lines (0, ±T, 0, ±T³/6) that are not made
//! by Exp: every answer must reach the target (certificate residual, and
//! its controls integrated independently by RK4 + Richardson), be at least
//! as long as the planar distance √(x² + y²), and every target must be
//! solved. Two probes: ε/|T| ∈ [1e-3, 1e-1] and, next to the line, where
//! the answers are glued-chart arcs (σℓ in the hundreds to thousands),
//! ε/|T| ∈ [1e-4.3, 1e-3].

use crate::common::{Rng, integrate_controls_richardson, scaled_dist};

struct Stats {
    solved: usize,
    arcs: usize,
    checked: usize,
    worst: f64,
    /// Targets per sign class (s₁ < 0, s₂ < 0) (`docs/math/engel.md#abnormal-lines`):
    /// s₁ = sign(T)(v − T³/6)/ε², s₂ = s₁ − sign(T) x z/ε².
    classes: [usize; 4],
}

/// `n` seeded targets (0, T, 0, T³/6) + (εa, ε²b/|T|, εc, ε²dT),
/// T ∈ ±[0.5, 2], log₁₀(ε/|T|) ∈ [lo, hi]; the controls of every
/// near-separatrix answer and of every `every`-th other are integrated.
fn probe(seed: u64, n: usize, lo: f64, hi: f64, every: usize, tol: f64) -> Stats {
    let mut rng = Rng(seed);
    let mut st = Stats {
        solved: 0,
        arcs: 0,
        checked: 0,
        worst: 0.0,
        classes: [0; 4],
    };
    for i in 0..n {
        let t = rng.uniform(0.5, 2.0) * rng.sign();
        let e = 10f64.powf(rng.uniform(lo, hi)) * t.abs();
        let (a, b, c, d) = (
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        );
        let q = [
            e * a,
            t + e * e * b / t.abs(),
            e * c,
            t * t * t / 6.0 + e * e * d * t,
        ];
        let s1 = t.signum() * (q[3] - q[1].powi(3) / 6.0) / (e * e);
        let s2 = s1 - t.signum() * q[0] * q[2] / (e * e);
        st.classes[usize::from(s1 < 0.0) * 2 + usize::from(s2 < 0.0)] += 1;
        let Ok(g) = hitch_engel::solve(q) else {
            continue;
        };
        st.solved += 1;
        let len = g.length();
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
            scaled_dist(p, q, len) <= 1e-10,
            "#{i}: point_at {p:?} vs {q:?}"
        );
        let sep = g.certificate().modulus.is_some_and(|k| k > 1.0 - 1e-12);
        st.arcs += usize::from(sep);
        if sep || i % every == 0 {
            st.checked += 1;
            // Enough RK4 steps to resolve the swings (width 1/σ).
            let sl = g.midpoint_state().alpha.abs().sqrt() * len;
            let steps = (4000.0_f64).max(40.0 * sl).min(4e5) as usize;
            let u = |t: f64| g.controls_at(t);
            let r = integrate_controls_richardson(&u, len, steps);
            let dq = scaled_dist(r, q, len);
            st.worst = st.worst.max(dq);
            assert!(
                dq <= tol,
                "#{i}: controls reach {r:?}, target {q:?} ({dq:e}, σℓ = {sl})"
            );
        }
    }
    st
}

#[test]
fn near_line_targets_not_made_by_exp() {
    let n = 40;
    let st = probe(2026, n, -3.0, -1.0, 4, 1e-9);
    println!(
        "near-line targets: {}/{n} solved ({} with 1 − k < 1e-12), controls of {} checked, worst {:e}; sign classes {:?}",
        st.solved, st.arcs, st.checked, st.worst, st.classes
    );
    assert_eq!(st.solved, n, "near-line targets unsolved");
}

#[test]
fn near_line_targets_very_close() {
    let n = 24;
    let st = probe(4242, n, -4.3, -3.0, 1, 1e-9);
    println!(
        "very close near-line targets: {}/{n} solved ({} with 1 − k < 1e-12), controls of {} checked, worst {:e}; sign classes {:?}",
        st.solved, st.arcs, st.checked, st.worst, st.classes
    );
    assert_eq!(st.solved, n, "near-line targets unsolved");
    assert!(
        st.classes.iter().all(|&c| c > 0),
        "a sign class is not probed: {:?}",
        st.classes
    );
}

/// Maxwell points next to the line (x = 0: ε₂; z = 0: ε₁) answered by
/// near-separatrix arcs: `solve_all` returns two distinct minimizers of
/// equal length, both reaching the target (controls integrated).
#[test]
fn near_line_maxwell_points() {
    let mut rng = Rng(31);
    let mut pairs = 0;
    for i in 0..8 {
        let t = rng.uniform(0.7, 1.5) * rng.sign();
        let e = 10f64.powf(rng.uniform(-3.5, -2.5)) * t.abs();
        let (a, c, d) = (
            rng.uniform(0.3, 1.0) * rng.sign(),
            rng.uniform(0.3, 1.0) * rng.sign(),
            rng.uniform(-1.0, -0.3),
        );
        let (x, z) = if i % 2 == 0 {
            (0.0, e * c)
        } else {
            (e * a, 0.0)
        };
        let q = [x, t, z, t * t * t / 6.0 + e * e * d * t];
        let all = hitch_engel::solve_all(q).expect("solved");
        if all.len() < 2 {
            // Answered by another stage with a unique minimizer.
            continue;
        }
        pairs += 1;
        assert_eq!(all.len(), 2, "#{i}: {} minimizers", all.len());
        let (l0, l1) = (all[0].length(), all[1].length());
        assert!((l0 - l1).abs() <= 1e-9 * l0, "#{i}: lengths {l0} {l1}");
        let c0 = all[0].covector();
        let c1 = all[1].covector();
        assert!(
            (c0.theta - c1.theta).abs() + (c0.c - c1.c).abs() * l0 > 1e-6,
            "#{i}: the two minimizers coincide"
        );
        for g in &all {
            assert!(g.certificate().t_over_tcut <= 1.0 + 1e-9);
            let len = g.length();
            let sl = g.midpoint_state().alpha.abs().sqrt() * len;
            let steps = (4000.0_f64).max(40.0 * sl).min(4e5) as usize;
            let u = |s: f64| g.controls_at(s);
            let r = integrate_controls_richardson(&u, len, steps);
            let dq = scaled_dist(r, q, len);
            assert!(
                dq <= 1e-9,
                "#{i}: controls reach {r:?}, target {q:?} ({dq:e})"
            );
        }
    }
    println!("near-line Maxwell points: {pairs} of 8 with two minimizers");
    assert!(pairs >= 4, "only {pairs} Maxwell pairs");
}
