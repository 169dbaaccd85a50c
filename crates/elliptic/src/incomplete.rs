//! Incomplete elliptic integrals F(φ|m), E(φ|m), the amplitude form of the
//! Jacobi zeta function, and the inverse of E(φ|m) in φ.
//!
//! φ is reduced modulo π with a two-part π (F(φ + nπ) = F(φ) + 2nK,
//! E(φ + nπ) = E(φ) + 2nE); on [0, π/2] the integrals are Carlson forms whose
//! arguments never cancel: x = cos²φ, y = cos²φ + m_c sin²φ (= 1 − m sin²φ),
//! and near π/2 cos φ is computed as sin(π/2 − φ) with π/2 in two parts.

use crate::carlson::{rf, rf_rd_swapped, rj};
use crate::complete::{e_from, k_from};
use crate::fp::{madd, round_parity};
use std::f64::consts::FRAC_PI_2;

const PI_HI: f64 = std::f64::consts::PI;
const PI_LO: f64 = 1.224_646_799_147_353_2e-16;
/// π = P1 + P2 + P3 with P1, P2 of 26 significant bits.
const P1: f64 = 3.141_592_681_407_928_5;
const P2: f64 = -2.781_813_535_079_891e-8;
const P3: f64 = 1.224_646_799_147_353_2e-16;
const PIO2_HI: f64 = std::f64::consts::FRAC_PI_2;
const PIO2_LO: f64 = 6.123_233_995_736_766e-17;

/// φ = nπ + sign·r with 0 ≤ r ≤ π/2; returns (n, sign, sin r, cos r).
#[inline]
pub(crate) fn reduce_phi(phi: f64) -> (f64, f64, f64, f64) {
    let (n, _) = round_parity(phi * (1.0 / PI_HI));
    // φ − nπ with π in three parts (Cody–Waite): n·P1 and n·P2 are exact for
    // |n| < 2²⁷, so the reduction is exact near the multiples of π.
    let r = ((phi - n * P1) - n * P2) - n * P3;
    let sign = if r < 0.0 { -1.0 } else { 1.0 };
    let a = r.abs();
    let (s, c) = if a <= std::f64::consts::FRAC_PI_4 {
        a.sin_cos()
    } else {
        // cos a = sin(π/2 − a) with the complement in two parts.
        let delta = (PIO2_HI - a) + PIO2_LO;
        let (sd, cd) = delta.sin_cos();
        (cd, sd.max(0.0))
    };
    (n, sign, s, c)
}

/// Validity of (m, m_c) for the φ-integrals: m ≤ 1.
#[inline]
fn bad(phi: f64, m: f64, mc: f64) -> bool {
    !phi.is_finite() || m.is_nan() || mc.is_nan() || mc < 0.0 || m.is_infinite() || mc.is_infinite()
}

/// y = 1 − m sin²φ = cos²φ + m_c sin²φ (no cancellation for 0 ≤ m ≤ 1).
#[inline]
fn delta2(s: f64, c: f64, mc: f64) -> f64 {
    madd(mc * s, s, c * c)
}

/// F(φ|m) = ∫₀^φ dθ/√(1 − m sin²θ) = sin φ R_F(cos²φ, 1 − m sin²φ, 1) on [0, π/2].
pub(crate) fn f(phi: f64, m: f64, mc: f64) -> f64 {
    if bad(phi, m, mc) {
        return f64::NAN;
    }
    let (n, sign, s, c) = reduce_phi(phi);
    if mc == 0.0 {
        // F(φ|1) = atanh(sin φ) = gd⁻¹ φ for |φ| < π/2; infinite beyond.
        if n != 0.0 || c == 0.0 {
            return f64::INFINITY.copysign(phi);
        }
        return sign * s.atanh();
    }
    let fr = s * rf(c * c, delta2(s, c, mc), 1.0);
    if n == 0.0 {
        sign * fr
    } else {
        madd(2.0 * n, k_from(m, mc), sign * fr)
    }
}

/// E(φ|m) = ∫₀^φ √(1 − m sin²θ) dθ.
///
/// For 0 ≤ m ≤ 1 the all-positive form DLMF 19.25.10 (scaled by sin φ):
/// E = m_c s R_F(c², y, 1) + (m m_c/3) s³ R_D(c², 1, y) + m s c/√y;
/// for m < 0: E = s R_F(c², y, 1) − (m/3) s³ R_D(c², y, 1) (both terms ≥ 0).
pub(crate) fn e_inc(phi: f64, m: f64, mc: f64) -> f64 {
    if bad(phi, m, mc) {
        return f64::NAN;
    }
    let (n, sign, s, c) = reduce_phi(phi);
    let er = e_reduced(s, c, m, mc);
    if n == 0.0 {
        sign * er
    } else {
        madd(2.0 * n, e_from(m, mc), sign * er)
    }
}

#[inline]
fn e_reduced(s: f64, c: f64, m: f64, mc: f64) -> f64 {
    if m == 0.0 || s == 0.0 {
        return if m == 0.0 { s.atan2(c) } else { 0.0 };
    }
    let y = delta2(s, c, mc);
    let c2 = c * c;
    if mc == 0.0 {
        return s;
    }
    if m > 0.0 {
        let (rfv, rdv) = rf_rd_swapped(c2, y, 1.0);
        let s3 = s * s * s;
        madd(mc * s, rfv, (m * mc / 3.0) * s3 * rdv) + m * s * c / y.sqrt()
    } else {
        let (rfv, rdv) = rf_rd_swapped(c2, 1.0, y);
        madd(s, rfv, (-m / 3.0) * s * s * s * rdv)
    }
}

/// Z(φ|m) = E(φ|m) − (E/K) F(φ|m) = (m/(3K)) sin φ cos φ Δ R_J(0, m_c, 1, Δ²),
/// Δ = √(1 − m sin²φ); π-periodic and odd.
pub(crate) fn zeta_phi(phi: f64, m: f64, mc: f64) -> f64 {
    if bad(phi, m, mc) || mc > 1.0 {
        return f64::NAN;
    }
    if m == 0.0 {
        return 0.0;
    }
    let (_, sign, s, c) = reduce_phi(phi);
    if mc == 0.0 {
        // Z(φ|1) = sin φ sign(cos φ); on the reduced range cos ≥ 0.
        return sign * s;
    }
    let y = delta2(s, c, mc);
    sign * (m / (3.0 * k_from(m, mc))) * s * c * y.sqrt() * rj(0.0, mc, 1.0, y)
}

/// φ with E(φ|m) = e (0 ≤ m ≤ 1). E is strictly increasing with slope
/// Δ ∈ [k′, 1], so the root is unique. Safeguarded Newton on [0, π/2] after
/// removing the quasi-period 2E.
pub(crate) fn e_inc_inv(e: f64, m: f64, mc: f64) -> f64 {
    if !e.is_finite() || m.is_nan() || mc.is_nan() || !(0.0..=1.0).contains(&mc) {
        return f64::NAN;
    }
    if m == 0.0 {
        return e;
    }
    let ecomp = e_from(m, mc);
    let n = (e / (2.0 * ecomp)).round();
    let er = madd(-2.0 * n, ecomp, e);
    let sign = if er < 0.0 { -1.0 } else { 1.0 };
    let target = er.abs().min(ecomp);
    if mc == 0.0 {
        // E(φ|1) = sin φ on [0, π/2]; here e ∈ [-1, 1] after reduction.
        return madd(n, PI_HI, sign * target.asin());
    }
    // Initial guess: blend of the m = 0 and m = 1 inverses.
    let mut lo = 0.0f64;
    let mut hi = FRAC_PI_2;
    let mut x = (mc * target * FRAC_PI_2 / ecomp + m * target.min(1.0).asin()).clamp(lo, hi);
    for _ in 0..60 {
        let (s, c) = x.sin_cos();
        let val = e_reduced(s, c, m, mc) - target;
        if val > 0.0 {
            hi = x;
        } else {
            lo = x;
        }
        let slope = delta2(s, c, mc).sqrt();
        let mut nx = x - val / slope;
        if !(nx > lo && nx < hi) {
            nx = 0.5 * (lo + hi);
        }
        if (nx - x).abs() <= 2e-16 * x.max(1e-300) {
            x = nx;
            break;
        }
        x = nx;
    }
    madd(n, PI_HI, madd(n, PI_LO, sign * x))
}
