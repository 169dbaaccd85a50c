//! The cut time t_cut(λ) = the first Maxwell time of the discrete symmetries
//! (`docs/math/engel.md#cut-time`; Ardentov & Sachkov, ESAIM COCV 2015):
//!
//! | class | t_cut |
//! |---|---|
//! | C1 | 2 p₁(k)/σ, p₁ = min(2K, p_z(k)) (= 4K/σ for k ≤ k₀, 2p_z/σ for k ≥ k₀) |
//! | C2 | 2kK/σ |
//! | C6 | 2π/\|c\| |
//! | C3, C4, C5, C7 | +∞ |
//!
//! with σ = √|α|, k₀ the root of 2E(k) = K(k) and p_z(k) the root of
//! f_z(p) = sn p dn p − (2E(p) − p) cn p in (K, 3K) (for k > k₀ it lies in
//! (K, 2K), where f_z(K) = k′ > 0 > f_z(2K) = 4E − 2K).

use crate::Covector;
use crate::exp::{Class, classify};
use hitch_elliptic::{Parameter, ellip_e_mc, ellip_k_mc};
use std::f64::consts::PI;
use std::sync::OnceLock;

/// f_z(p) = sn p dn p − (2E(p) − p) cn p, and f_z'(p) = (2E(p) − p) sn p dn p.
fn fz(par: &Parameter, p: f64) -> (f64, f64) {
    let (s, c, d) = par.sn_cn_dn(p);
    let g = 2.0 * par.epsilon(p) - p;
    (s * d - g * c, g * s * d)
}

/// k₀ = 0.908908557548541…, the root of 2E(k) = K(k) (modulus): the modulus
/// of the figure-eight geodesics to (0, 0, 0, v). Returned as (k₀, m_c(k₀)).
pub fn k0() -> (f64, f64) {
    static K0: OnceLock<(f64, f64)> = OnceLock::new();
    *K0.get_or_init(|| {
        // Bisection on m_c ∈ [0.1, 0.3] for g(m_c) = 2E − K (increasing in m_c).
        let (mut lo, mut hi) = (0.1_f64, 0.3_f64);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if 2.0 * ellip_e_mc(mid) - ellip_k_mc(mid) > 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
            if hi - lo <= f64::EPSILON * hi {
                break;
            }
        }
        let mc = 0.5 * (lo + hi);
        ((1.0 - mc).sqrt(), mc)
    })
}

/// p₁(k) = min(2K, p_z(k)) for the modulus given by m_c ∈ (0, 1]: the
/// half-time (in σt/2) of the C1 cut. For k > k₀ (m_c < m_c(k₀)) this is the
/// root p_z ∈ (K, 2K) of f_z(p) = sn dn − (2E(p) − p) cn, by Newton
/// safeguarded by bisection (f_z > 0 on (K, p_z), < 0 on (p_z, 2K)).
///
/// Next to the separatrix (K > 4) Newton starts from the separatrix limit
/// p = K + ξ, tanh ξ = 1/(K + ξ − 2) (there sn ≈ 1, cn ≈ −k′ sinh ξ,
/// dn ≈ k′ cosh ξ): from the middle of the bracket its steps shrink to ≈ 1
/// (f_z/f_z′ → (3 − p)/(2 − p) once cosh ≈ sinh), which does not reach the
/// root within the iteration budget once K ≳ 170 (m_c ≲ 1e-150). Accuracy:
/// a few ulp of p wherever the bracket holds.
pub fn p1_of_mc(mc: f64) -> f64 {
    let Ok(par) = Parameter::from_mc(mc) else {
        return f64::NAN;
    };
    let kk = par.complete_k();
    if mc >= k0().1 {
        return 2.0 * kk;
    }
    let (mut lo, mut hi) = (kk, 2.0 * kk);
    let mut p = if kk > 4.0 {
        // Two fixed-point steps of ξ = atanh(1/(K + ξ − 2)) from ξ = 0
        // (1/(K − 2) < 1/2 here, so atanh is finite).
        let xi = (1.0 / (kk - 2.0)).atanh();
        kk + (1.0 / (kk + xi - 2.0)).atanh()
    } else {
        1.5 * kk
    };
    for it in 0..200 {
        let (f, df) = fz(&par, p);
        if f > 0.0 {
            lo = p;
        } else {
            hi = p;
        }
        let mut np = p - f / df;
        // Bisection when Newton leaves the bracket, or is slow (after 20
        // steps): guarantees convergence on the bracket.
        if !(np > lo && np < hi && np.is_finite()) || it >= 20 {
            np = 0.5 * (lo + hi);
        }
        if (np - p).abs() <= 4.0 * f64::EPSILON * p || hi - lo <= 4.0 * f64::EPSILON * hi {
            p = np;
            break;
        }
        p = np;
    }
    p
}

/// The cut time t_cut(λ) (module table). +∞ for C3, C4, C5, C7; NaN for
/// non-finite λ.
pub fn cut_time(lambda: Covector) -> f64 {
    if !(lambda.theta.is_finite() && lambda.c.is_finite() && lambda.alpha.is_finite()) {
        return f64::NAN;
    }
    let (class, km) = classify(lambda);
    let sigma = lambda.alpha.abs().sqrt();
    match (class, km) {
        (Class::C1, Some((_, mc))) => 2.0 * p1_of_mc(mc) / sigma,
        (Class::C2, Some((k, mc))) => 2.0 * k * ellip_k_mc(mc) / sigma,
        (Class::C6, _) => 2.0 * PI / lambda.c.abs(),
        _ => f64::INFINITY,
    }
}

/// Whether the C1 geodesic of complementary parameter m_c and half
/// elliptic time p = σt/2 is within its cut time, p ≤ p₁(m_c), decided
/// without computing p_z: p₁ = min(2K, p_z) and f_z > 0 on (0, p_z) (its
/// first positive root; f_z ≈ p³(1/3 + k²/2) near 0, no root in (0, K]),
/// f_z strictly decreasing on (K, 2K) for k > k₀, so for p ≤ 2K:
/// p ≤ p₁ ⟺ p ≤ K or f_z(p) ≥ 0. Accepts p ≤ 2K(1 + [`crate::prec::CUT_SLACK`])
/// and f_z(p) ≥ −tol, tol = 64 ε_mach (1 + p + |∂f_z/∂m_c| + |∂f_z/∂p| p):
/// the bound of the rounding of f_z from a few ulps in m_c and p and in
/// the elliptic functions. This stays well-conditioned at the double root
/// of f_z (p = 2K, k = k₀: the figure-eight points), where p_z(m_c) moves
/// like (2E − K)^{1/3} and the ratio p/p_z cannot be computed to better
/// than ≈ ε_mach^{1/3}.
pub(crate) fn c1_within_cut(mc: f64, p: f64) -> bool {
    let Ok(par) = Parameter::from_mc(mc) else {
        return false;
    };
    let kk = par.complete_k();
    if p.is_nan() || p <= 0.0 || p > 2.0 * kk * (1.0 + crate::prec::CUT_SLACK) {
        return false;
    }
    if p <= kk {
        return true;
    }
    let (f, fp) = fz(&par, p);
    let h = 1e-6 * mc;
    let (Ok(pa), Ok(pb)) = (Parameter::from_mc(mc + h), Parameter::from_mc(mc - h)) else {
        return false;
    };
    let fm = (fz(&pa, p).0 - fz(&pb, p).0) / (2.0 * h);
    let tol = 64.0 * f64::EPSILON * (1.0 + p + fm.abs() + fp.abs() * p);
    f >= -tol
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The conditioned test agrees with p ≤ p₁(m_c) wherever p₁ is
    /// well-conditioned (k from 0.3 to 1 − 1e-6, p = p₁(1 ± 1e-7), p = K,
    /// 0.5 p₁), and accepts the figure-eights (k = k₀, p = 2K) exactly.
    #[test]
    fn c1_within_cut_matches_p1() {
        for &k in &[0.3, 0.6, 0.85, 0.9, 0.92, 0.95, 0.99, 0.999_999] {
            let mc = (1.0 - k) * (1.0 + k);
            let p1 = p1_of_mc(mc);
            let kk = ellip_k_mc(mc);
            for (p, inside) in [
                (p1 * (1.0 - 1e-7), true),
                (p1 * (1.0 + 1e-7), false),
                (0.5 * p1, true),
                (kk, true),
            ] {
                assert_eq!(c1_within_cut(mc, p), inside, "k = {k}, p/p1 = {}", p / p1);
            }
        }
        let (_, mc0) = k0();
        let kk0 = ellip_k_mc(mc0);
        assert!(c1_within_cut(mc0, 2.0 * kk0));
        assert!(!c1_within_cut(mc0, 2.0 * kk0 * (1.0 + 1e-8)));
        assert!(!c1_within_cut(f64::NAN, 1.0) && !c1_within_cut(mc0, f64::NAN));
    }

    /// Next to the separatrix p₁ is the root of f_z, between K and 2K, and
    /// tends to the separatrix limit K + ξ, tanh ξ = 1/(K + ξ − 2), with
    /// error O(m_c); down to m_c = 1e-300 (it ran to 1.5K − 100 before).
    #[test]
    fn p1_next_to_the_separatrix() {
        for e in [6, 10, 20, 40, 80, 120, 150, 200, 250, 280, 300] {
            let mc = 10f64.powi(-e);
            let kk = ellip_k_mc(mc);
            let p = p1_of_mc(mc);
            assert!(p > kk && p < 2.0 * kk, "m_c 1e-{e}: p1 {p}, K {kk}");
            let par = Parameter::from_mc(mc).unwrap();
            let (s, c, d) = par.sn_cn_dn(p);
            let g = 2.0 * par.epsilon(p) - p;
            let (f, df) = fz(&par, p);
            // f_z vanishes to a few ulp of p (its slope times 16 ulp, plus
            // rounding of its two terms, both ≈ k′ here).
            let tol = 16.0 * f64::EPSILON * p * df.abs() + 1e-13 * (s * d).abs().max((g * c).abs());
            assert!(f.abs() <= tol, "m_c 1e-{e}: f {f}, tol {tol}");
            let mut xi = 0.0_f64;
            for _ in 0..60 {
                xi = (1.0 / (kk + xi - 2.0)).atanh();
            }
            if e >= 20 {
                assert!(
                    (p - kk - xi).abs() <= 1e-12 * p,
                    "m_c 1e-{e}: {p} vs {}",
                    kk + xi
                );
            }
        }
    }

    #[test]
    fn k0_value() {
        let (k, mc) = k0();
        assert!((k - 0.908_908_557_548_541).abs() < 1e-14);
        assert!((2.0 * ellip_e_mc(mc) - ellip_k_mc(mc)).abs() < 1e-14);
    }

    /// p_z/K against tabulated values.
    #[test]
    fn pz_table() {
        for &(k, r) in &[(0.95, 1.412), (0.99, 1.177), (0.92, f64::NAN)] {
            let mc = (1.0 - k) * (1.0 + k);
            let p = p1_of_mc(mc);
            let kk = ellip_k_mc(mc);
            if r.is_finite() {
                assert!((p / kk - r).abs() < 1e-3, "k={k}: {}", p / kk);
            }
            let par = Parameter::from_mc(mc).unwrap();
            assert!(fz(&par, p).0.abs() < 1e-13);
        }
        let mc = (1.0 - 0.5_f64) * 1.5;
        assert!(p1_of_mc(mc).to_bits() == (2.0 * ellip_k_mc(mc)).to_bits());
    }
}
