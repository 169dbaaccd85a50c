//! End points not made by Exp, at every scale and on every coordinate
//! subspace: each coordinate is 0 (probability 0.15) or ±10^U(−7, 1.5),
//! independently, so the targets mix scales (the dilation only removes one
//! of them), sit on the planes x = 0, z = 0, z = v = 0, on the axes, next to
//! the abnormal lines and the figure-eight points by chance. Every target
//! must be solved, its certificate
//! must hold (residual, t ≤ t_cut), `point_at(length)` must be the target
//! and, for every `every`-th target, the controls integrated independently
//! (RK4 + Richardson of the horizontal system) must reach it within 1e-9
//! in the scaled distance.
//!
//! Size and seed: `MULTISCALE_N` (default 400), `MULTISCALE_SEED`
//! (default 11); e.g. `MULTISCALE_N=20000 cargo test --release -p
//! hitch-engel --test main multiscale -- --nocapture`.

use crate::common::{Rng, integrate_controls_richardson, scaled_dist};

fn env_or(key: &str, default: u64) -> u64 {
    std::env::var(key)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

#[test]
fn every_scale_and_subspace() {
    let n = env_or("MULTISCALE_N", 400) as usize;
    let seed = env_or("MULTISCALE_SEED", 11);
    let every = 8;
    let mut rng = Rng(seed);
    let (mut solved, mut checked, mut worst) = (0usize, 0usize, 0.0_f64);
    let mut failures = Vec::new();
    for i in 0..n {
        let mut q = [0.0; 4];
        for c in &mut q {
            if rng.unit() >= 0.15 {
                *c = rng.sign() * 10f64.powf(rng.uniform(-7.0, 1.5));
            }
        }
        let g = match hitch_engel::solve(q) {
            Ok(g) => g,
            Err(e) => {
                failures.push(format!("#{i} {q:?}: {e}"));
                continue;
            }
        };
        solved += 1;
        let len = g.length();
        if q.iter().all(|&c| c == 0.0) {
            assert_eq!(len, 0.0);
            continue;
        }
        let cert = g.certificate();
        assert!(cert.residual <= 1e-10, "#{i} {q:?}: {cert:?}");
        assert!(cert.t_over_tcut <= 1.0 + 1e-5, "#{i} {q:?}: {cert:?}");
        let p = g.point_at(len);
        assert!(
            scaled_dist(p, q, len) <= 1e-9,
            "#{i}: point_at {p:?} vs {q:?}"
        );
        if i % every == 0 {
            checked += 1;
            // Enough RK4 steps to resolve the swings (width 1/σ).
            let sl = g.midpoint_state().alpha.abs().sqrt() * len;
            let steps = (2000.0_f64).max(40.0 * sl).min(4e5) as usize;
            let u = |t: f64| g.controls_at(t);
            let r = integrate_controls_richardson(&u, len, steps);
            let dq = scaled_dist(r, q, len);
            worst = worst.max(dq);
            assert!(
                dq <= 1e-9,
                "#{i}: controls reach {r:?}, target {q:?} ({dq:e})"
            );
        }
    }
    println!(
        "multi-scale targets (seed {seed}): {solved}/{n} solved, controls of {checked} integrated, worst scaled miss {worst:e}"
    );
    assert!(failures.is_empty(), "unsolved:\n{}", failures.join("\n"));
}
