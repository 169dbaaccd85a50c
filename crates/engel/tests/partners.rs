//! Maxwell partners on x = 0 and z = 0 for the answers of every stage:
//! ε₁ (z = 0) and ε₂ (x = 0) map a geodesic to the target onto a geodesic
//! of the same length to the same target (`docs/math/engel.md#maxwell-strata`), so when the image
//! differs from the answer both are minimizers and `solve_all` must
//! return both. The image is built here from the answer's controls alone
//! (ε₁: u(ℓ − t); ε₂: (−u₁, u₂)(ℓ − t); ε₃: (−u₁, u₂)(t)), checked to reach
//! the target by RK4, and looked up among the returned geodesics.

use crate::common::*;
use hitch_engel::{Geodesic, Multiplicity, solve_all};

/// The image controls of `g` under ε₁ (1), ε₂ (2), ε₃ (3).
fn image(g: &Geodesic, s: u8, t: f64) -> (f64, f64) {
    let l = g.length();
    match s {
        1 => g.controls_at(l - t),
        2 => {
            let (u1, u2) = g.controls_at(l - t);
            (-u1, u2)
        }
        _ => {
            let (u1, u2) = g.controls_at(t);
            (-u1, u2)
        }
    }
}

/// max over a grid of |u − v| between two control functions on [0, ℓ].
fn control_gap(a: &dyn Fn(f64) -> (f64, f64), b: &dyn Fn(f64) -> (f64, f64), l: f64) -> f64 {
    (0..=64)
        .map(|i| {
            let t = l * i as f64 / 64.0;
            let (p, q) = (a(t), b(t));
            (p.0 - q.0).abs().max((p.1 - q.1).abs())
        })
        .fold(0.0, f64::max)
}

fn check(q: [f64; 4], what: &str) -> usize {
    let all = solve_all(q).unwrap_or_else(|e| panic!("{what} {q:?}: {e}"));
    let l = all[0].length();
    let mut syms = Vec::new();
    if q[2] == 0.0 {
        syms.push(1u8);
    }
    if q[0] == 0.0 {
        syms.push(2);
    }
    if q[0] == 0.0 && q[2] == 0.0 {
        syms.push(3);
    }
    for g in &all {
        assert!((g.length() - l).abs() <= 1e-9 * l, "{what}: lengths differ");
        for &s in &syms {
            let img = |t: f64| image(g, s, t);
            let end = integrate_controls_richardson(&img, l, 1500);
            assert!(
                scaled_dist(end, q, l) < 1e-9,
                "{what} {q:?}: the ε{s} image misses the target by {:e}",
                scaled_dist(end, q, l)
            );
            let gap = all
                .iter()
                .map(|h| control_gap(&img, &|t| h.controls_at(t), l))
                .fold(f64::INFINITY, f64::min);
            assert!(
                gap < 1e-6,
                "{what} {q:?}: the ε{s} image of a minimizer (a minimizer too) is not returned (gap {gap:e}, {} returned)",
                all.len()
            );
        }
    }
    if all.len() > 1 {
        assert!(
            all.iter()
                .all(|g| g.certificate().multiplicity == Multiplicity::Finite(all.len()))
        );
    }
    all.len()
}

#[test]
fn maxwell_partners_of_every_stage() {
    let v6 = 1.0 / 6.0;
    let cases: [(&str, [f64; 4]); 14] = [
        // figure-eight phase shooting (z = 0: the ε₁ Maxwell set near k₀)
        ("fig8 z=0", [0.01, 0.0, 0.0, 1.0]),
        ("fig8 z=0", [-1e-6, 0.0, 0.0, -2.0]),
        ("fig8 z=0", [0.003, -0.002, 0.0, 1.0]),
        ("fig8 x=0", [0.0, 0.002, 0.001, 1.0]),
        ("fig8 x=z=0", [0.0, 1e-4, 0.0, 1.0]),
        // the table of starts
        ("table x=0", [0.0, 0.5, 0.3, 0.2]),
        ("table z=0", [0.4, 0.3, 0.0, 0.1]),
        ("table z=0", [0.7, -0.2, 0.0, -0.5]),
        ("table x=0", [0.0, -0.6, 0.2, -0.3]),
        ("table x=z=0", [0.0, 0.4, 0.0, 0.05]),
        // next to the abnormal line (0, 1, 0, 1/6)
        ("line x=0", [0.0, 1.0, 0.02, v6 + 1e-3]),
        ("line z=0", [0.02, 1.0, 0.0, v6 + 1e-4]),
        ("line x=z=0", [0.0, 1.0, 0.0, v6 + 1e-3]),
        ("line x=0", [0.0, 1.0, 1e-3, v6 - 2e-6]),
    ];
    let mut report = Vec::new();
    for (what, q) in cases {
        report.push((what, check(q, what)));
    }
    println!("Maxwell partners (case, minimizers returned): {report:?}");
}
