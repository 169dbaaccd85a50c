//! Asymptotic seeds near the reachable boundary |q₁| → L.

use super::domain::Dom;
use super::lm::W_MAX;
use crate::Pose;
use crate::pose::wrap_pi;
use crate::se2::exp::param_of_logit;
use std::f64::consts::PI;
/// Asymptotic seeds near the reachable boundary |q₁| → 1 (unit length):
/// k → 1, the elastica is a bend, a long straight run through the saddle
/// of the pendulum (γ = ±π) in the direction ψ = arg q₁, and a bend. With
/// sn ≈ tanh, dn ≈ sech, am ≈ gd near the loop centres, the start phase is
/// φ₀ = n₀K + o₀ and the end phase φ₁ = n₁K + o₁ with o₀, o₁ fixed by
/// γ₀ = π − ψ and γ₁ = θ₁ + γ₀; the length deficit of the two bends,
/// 1 − |q₁| ≈ D/Δφ with D = 2(1 − tanh o₀) + 2(1 + tanh o₁), fixes
/// Δφ = φ₁ − φ₀ and so K, and m_c = 16e^{−2K}, w ≈ 2K − ln 16.
pub(super) fn boundary_seeds(q: Pose) -> Vec<(Dom, [f64; 3])> {
    let rho = q.x.hypot(q.y);
    let psi = q.y.atan2(q.x);
    let g0 = wrap_pi(PI - psi);
    let mut out = Vec::new();
    let at = |v: f64| v.sin().clamp(-0.999_999, 0.999_999).atanh();
    // (domain, n₀, o₀, n₁, o₁)
    let g1 = wrap_pi(q.theta + g0);
    let mut types = vec![
        (Dom(0), 0.0, at(0.5 * g0), 2.0, -at(0.5 * g1)),
        (Dom(0), 2.0, -at(0.5 * g0), 4.0, at(0.5 * g1)),
    ];
    for (d, s2) in [(Dom(1), 1.0), (Dom(2), -1.0)] {
        let v = 0.5 * wrap_pi(s2 * (q.theta + g0));
        types.push((d, 0.0, s2 * at(0.5 * g0), 2.0, at(v)));
    }
    for (dom, n0, o0, n1, o1) in types {
        let d = 2.0 * (1.0 - o0.tanh()) + 2.0 * (1.0 + o1.tanh());
        let dphi = d / (1.0 - rho).max(1e-300);
        let kk = (dphi - o1 + o0) / (n1 - n0);
        if !(kk > 3.0) {
            continue;
        }
        let w = (2.0 * kk - 16f64.ln()).min(W_MAX);
        let kk = param_of_logit(w).complete_k();
        let phi0 = n0 * kk + o0;
        let dphi = n1 * kk + o1 - phi0;
        if dphi > 0.0 {
            out.push((dom, [w, phi0, dphi]));
        }
    }
    out
}
