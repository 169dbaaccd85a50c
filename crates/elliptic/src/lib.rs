//! # hitch-elliptic
//!
//! Jacobi elliptic functions, Legendre's elliptic integrals and the
//! mathematical pendulum, for real arguments in `f64`, accurate to a few
//! units in the last place up to the separatrix k → 1, with no allocation and
//! no panic on any input.
//!
//! It is the bottom layer of hitch: the Euler elastica, the sub-Riemannian
//! problem on SE(2) and the nilpotent problem on the Engel group all write
//! their extremals in these functions, evaluated at thousands of points of
//! one modulus (use [`Parameter`] for that).
//!
//! ## Conventions (kept throughout the crate)
//! * The **parameter** `m = k²` (DLMF, scipy, mpmath), not the modulus k.
//!   Every function also has a `_mc` entry point taking the **complementary
//!   parameter** `m_c = 1 − m`, so that k → 1 keeps full precision: m_c is
//!   carried through every formula and `1 − k·k` is never formed. Use
//!   [`Parameter::from_k`] when you hold the modulus: it forms
//!   m_c = (1 − k)(1 + k).
//! * Angles (the amplitude φ) in radians, any real value.
//! * `E(u|m)` written with `u` is the Jacobi **epsilon** function
//!   ∫₀ᵘ dn²(t|m) dt = E(am u | m) ([`jacobi_epsilon`]); `E(φ|m)` is the
//!   incomplete integral of the second kind ([`ellip_e_inc`]).
//! * Invalid input returns NaN (NaN in, NaN out); the domain of each function
//!   is stated on it. The [`Parameter`] constructors return a typed
//!   [`EllipticError`].
//!
//! ## Domain
//! * Parameters: `m ∈ [0, 1]` and `m_c ∈ [0, 1]` for [`Parameter`] (an
//!   [`EllipticError::ParameterOutOfRange`] naming both otherwise); the free
//!   functions of sn, cn, dn also take any real m (table below).
//! * Arguments of the u-functions (sn, cn, dn, am, E(u), Z(u), ∫sn²):
//!   `|u| ≤ 2⁴⁷ K(m)` (about 1.4e14 K). Beyond it the rounding of K alone
//!   moves the reduced argument by more than K/32, so no value would mean
//!   anything: they return NaN there (never a |sn| or |cn| above 1). Inside
//!   it the error grows like `|u|/K · ε`, the condition number of the
//!   reduction; the accuracy figures below are for `|u| ≤ 8K`.
//!
//! ## Functions
//! | function | math | domain |
//! |---|---|---|
//! | [`ellip_k`] | K(m) = ∫₀^{π/2} (1 − m sin²θ)^{−½} dθ | m < 1 (+∞ at 1) |
//! | [`ellip_e`] | E(m) = ∫₀^{π/2} (1 − m sin²θ)^{½} dθ | m ≤ 1 |
//! | [`ellip_f`] | F(φ\|m), the inverse of am | m ≤ 1, φ ∈ ℝ |
//! | [`ellip_e_inc`] | E(φ\|m) | m ≤ 1, φ ∈ ℝ |
//! | [`ellip_e_inc_inv`] | φ with E(φ\|m) = e | 0 ≤ m ≤ 1 |
//! | [`ellip_zeta`] | Z(φ\|m) = E(φ\|m) − (E/K) F(φ\|m) | 0 ≤ m ≤ 1 |
//! | [`jacobi_sn_cn_dn`] | sn, cn, dn | m ∈ ℝ (m > 1 by DLMF 22.17, m < 0 by 22.17.6) |
//! | [`jacobi_am`] | am(u\|m), continuous, am(u + 2K) = am(u) + π | 0 ≤ m ≤ 1 |
//! | [`jacobi_epsilon`] | E(u\|m) = ∫₀ᵘ dn² | 0 ≤ m ≤ 1 |
//! | [`jacobi_zeta`] | Z(u\|m) = E(u\|m) − (E/K) u | 0 ≤ m ≤ 1 |
//! | [`jacobi_sn2_integral`] | ∫₀ᵘ sn² = (u − E(u\|m))/m, without the cancellation | 0 ≤ m ≤ 1 |
//! | [`jacobi_derivatives`] | sn, cn, dn and ∂/∂u, ∂/∂m | 0 ≤ m < 1 |
//! | [`ellip_k_dm`], [`ellip_e_dm`] | dK/dm, dE/dm | 0 ≤ m < 1 |
//!
//! ## Algorithms
//! * K, E: polynomial fits of 13 coefficients on nineteen intervals of
//!   m ∈ [0, 7/8), narrower towards m = 1 (Estrin's scheme), and the
//!   logarithmic forms K = P(m_c) − ln(m_c) Q(m_c),
//!   E = 1 + m_c (P̂ − ln(m_c) Q̂) for m_c ≤ 1/8, which keep full relative precision down to m_c = 1e-300
//!   (coefficients generated at 60 digits by `tools/gen_coeffs.py`).
//! * F, E(φ), Z(φ): Carlson R_F, R_D, R_J by duplication (Carlson 1995) with
//!   arguments that never cancel (`y = cos²φ + m_c sin²φ`), E(φ) by the
//!   all-positive form DLMF 19.25.10, Z(φ) by (m/3K) sin φ cos φ Δ R_J(0, m_c, 1, Δ²);
//!   φ reduced modulo π with a three-part π (Cody–Waite).
//! * sn, cn, dn: reduction modulo 2K (2K split in two parts), Maclaurin
//!   series at r/2ᴺ ≤ 1/4 (regrouped in (1 + m)u², m u⁴ for the free
//!   functions, coefficients cached in a [`Parameter`]) and duplication on
//!   [0, 0.7 K] carrying the complements 1 − cn, 1 − dn while they are small
//!   (dn = √(m_c + m cn²) on (K/2, 0.7 K]), the shift t = K − r on (0.7 K, K]
//!   (sn = cd t = 1 − m_c sn²/(dn (cn + dn)), cn = k′ sd t, dn = k′ nd t), and
//!   the larger of |sn|, |cn| derived from the smaller; no K at all when
//!   |u|(1 + k′) ≤ π/2 (then |u| ≤ K/2). For m_c ≤ 0.15 and
//!   0.9 ≤ r ≤ K − 0.35, cn and dn are sums of sech pulses in the
//!   complementary nome, dn = (π/2K′) Σₙ sech(π(r − 2nK)/(2K′)) (and cn
//!   with (−1)ⁿ and 1/k), which round a bounded number of times where the
//!   doubling of sech-like functions doubles its errors at every step.
//! * am by atan2 on the reduced argument; E(u) without any quadrature
//!   (E(r) = m_c r + (m m_c/3) sn³ R_D(cn², 1, dn²) + m sn cd, and
//!   E(K − t) = E − E(t) + m sn t cd t on (K/2, K]); Z(u) by R_J for m < 0.9
//!   and by E(r) − (E/K) r above; ∂am/∂m = −(dn/2) ∫₀ᵘ sd².
//!
//! ## Accuracy
//! Every function is accurate to a few ε (K and E within 2 ε; the others
//! within 4 ε of excess error, error / max(1, κ) for the condition number
//! κ, and 0.5 ε median) — the promises of [`prec`], which the reference
//! tests assert against 22,000 mpmath points. The measured tables per
//! function, and the speed against the `ellip` crate, are in
//! `crates/elliptic/RESULTS.md`.
//!
//! ## Example
//! ```
//! use hitch_elliptic::{Parameter, ellip_k, jacobi_sn_cn_dn};
//!
//! let m = 0.7;
//! let (sn, cn, dn) = jacobi_sn_cn_dn(0.4, m);
//! assert!((sn * sn + cn * cn - 1.0).abs() < 1e-15);
//! assert!((dn * dn + m * sn * sn - 1.0).abs() < 1e-15);
//!
//! // Near the separatrix, give m_c: K(1 − 1e-20) is finite and accurate.
//! let k = hitch_elliptic::ellip_k_mc(1e-20);
//! assert!((k - 24.412_145_291_060_347).abs() < 1e-13); // mpmath at 60 digits: 24.41214529106034745…
//!
//! // Many evaluations at one modulus:
//! let p = Parameter::from_k(0.9).unwrap();
//! let quarter = p.complete_k();
//! let (s, c, d) = p.sn_cn_dn(quarter);
//! assert!((s - 1.0).abs() < 1e-15 && c.abs() < 1e-15 && (d - p.kp()).abs() < 1e-15);
//! # let _ = ellip_k(m);
//! ```
//!
//! ## Where to go next
//! * [`Parameter`] for many evaluations at one modulus, [`pendulum`] for the
//!   pendulum θ̈ = −α sin θ in these functions;
//! * `examples/pendulum.rs` (`cargo run --release -p hitch-elliptic
//!   --example pendulum`);
//! * the crates that use it: `hitch-se2` (SE(2) geodesics and elasticae,
//!   math in `docs/math/se2-elastica.md`) and `hitch-engel`.

mod carlson;
mod coeffs;
mod complete;
mod error;
mod fp;
mod incomplete;
mod jacobi;
pub mod pendulum;
pub mod prec;
mod series;

pub use error::EllipticError;

/// The domain of the u-functions in units of K: `|u| ≤ ARGUMENT_MAX_K · K(m)`
/// (2⁴⁷); see the crate's "Domain" section. Beyond it they return NaN.
pub const ARGUMENT_MAX_K: f64 = 2.0 * jacobi::U_PERIODS_MAX;
pub use jacobi::JacobiDerivatives;
pub use pendulum::{Motion, Pendulum};

/// m_c from m: exact for m ∈ [0.5, 2] (Sterbenz), correctly rounded otherwise.
#[inline]
fn mc_of(m: f64) -> f64 {
    1.0 - m
}

macro_rules! pair {
    ($(#[$doc:meta])* $name:ident, $name_mc:ident, ($($a:ident),*), $body:path) => {
        $(#[$doc])*
        #[inline]
        pub fn $name($($a: f64,)* m: f64) -> f64 {
            $body($($a,)* m, mc_of(m))
        }
        #[doc = concat!("[`", stringify!($name), "`] with the complementary parameter m_c = 1 − m.")]
        #[inline]
        pub fn $name_mc($($a: f64,)* mc: f64) -> f64 {
            $body($($a,)* 1.0 - mc, mc)
        }
    };
}

pair!(
    /// Complete elliptic integral of the first kind K(m) = ∫₀^{π/2} dθ/√(1 − m sin²θ).
    ///
    /// Domain m < 1 (m < 0 by DLMF 19.7.5); K(1) = +∞; NaN for m > 1 or NaN.
    /// Accuracy: see the crate README (max relative error within a few ε).
    ellip_k, ellip_k_mc, (), complete::k_from
);
pair!(
    /// Complete elliptic integral of the second kind E(m) = ∫₀^{π/2} √(1 − m sin²θ) dθ.
    ///
    /// Domain m ≤ 1; E(1) = 1; NaN for m > 1.
    ellip_e, ellip_e_mc, (), complete::e_from
);
pair!(
    /// Incomplete elliptic integral of the first kind F(φ|m) = ∫₀^φ dθ/√(1 − m sin²θ).
    ///
    /// Any real φ (F(φ + π) = F(φ) + 2K), m ≤ 1; F(φ|1) = atanh(sin φ) for
    /// |φ| < π/2 and ±∞ beyond. F is the inverse of [`jacobi_am`]:
    /// am(F(φ|m)|m) = φ.
    ellip_f, ellip_f_mc, (phi), incomplete::f
);
pair!(
    /// Incomplete elliptic integral of the second kind E(φ|m) = ∫₀^φ √(1 − m sin²θ) dθ.
    ///
    /// Any real φ (E(φ + π) = E(φ) + 2E), m ≤ 1.
    ellip_e_inc, ellip_e_inc_mc, (phi), incomplete::e_inc
);
pair!(
    /// The inverse of E(φ|m) in φ: the unique φ with E(φ|m) = e, for
    /// 0 ≤ m ≤ 1 and any real e (E is strictly increasing in φ).
    /// Safeguarded Newton; accuracy a few ulp of φ.
    ellip_e_inc_inv, ellip_e_inc_inv_mc, (e), incomplete::e_inc_inv
);
pair!(
    /// The Jacobi zeta function in amplitude form,
    /// Z(φ|m) = E(φ|m) − (E(m)/K(m)) F(φ|m), computed as
    /// (m/(3K)) sin φ cos φ Δ R_J(0, m_c, 1, Δ²) with Δ² = 1 − m sin²φ
    /// (no cancellation at its zeros). π-periodic; 0 ≤ m ≤ 1;
    /// Z(φ|1) = sin φ sign(cos φ).
    ellip_zeta, ellip_zeta_mc, (phi), incomplete::zeta_phi
);
pair!(
    /// The Jacobi amplitude am(u|m): the continuous φ with F(φ|m) = u, so
    /// am(u + 2K) = am(u) + π; sn = sin am, cn = cos am. 0 ≤ m ≤ 1;
    /// am(u|1) = gd u.
    jacobi_am, jacobi_am_mc, (u), jacobi::am
);
pair!(
    /// The Jacobi epsilon function E(u|m) = ∫₀ᵘ dn²(t|m) dt = E(am u | m),
    /// quasi-periodic: E(u + 2K) = E(u) + 2E. 0 ≤ m ≤ 1; E(u|1) = tanh u.
    jacobi_epsilon, jacobi_epsilon_mc, (u), jacobi::epsilon
);
pair!(
    /// The Jacobi zeta function Z(u|m) = E(u|m) − (E(m)/K(m)) u, odd and
    /// 2K-periodic. 0 ≤ m ≤ 1; Z(u|1) = tanh u.
    jacobi_zeta, jacobi_zeta_mc, (u), jacobi::zeta
);
pair!(
    /// ∫₀ᵘ sn²(t|m) dt = (u − E(u|m))/m, computed through Carlson's R_D so
    /// that there is no cancellation as m → 0
    /// (`docs/math/se2-elastica.md#3-numerical-pitfalls` in the repository).
    /// 0 ≤ m ≤ 1.
    jacobi_sn2_integral, jacobi_sn2_integral_mc, (u), jacobi::sn2_integral
);

/// The Jacobi elliptic functions (sn, cn, dn)(u|m), computed together.
///
/// Any real u and m: 0 ≤ m < 1 directly, m = 1 as (tanh, sech, sech), m > 1
/// by the reciprocal-modulus transformation (DLMF 22.17.2–4) and m < 0 by the
/// imaginary-modulus transformation (DLMF 22.17.6–8). NaN for non-finite u or
/// m. Invariants: sn² + cn² = 1 and dn² + m sn² = 1 to a few ε,
/// |sn|, |cn| ≤ 1, and dn ≥ k′ > 0 for 0 ≤ m < 1.
#[inline]
pub fn jacobi_sn_cn_dn(u: f64, m: f64) -> (f64, f64, f64) {
    jacobi::sn_cn_dn(u, m, mc_of(m))
}

/// [`jacobi_sn_cn_dn`] with the complementary parameter m_c = 1 − m.
#[inline]
pub fn jacobi_sn_cn_dn_mc(u: f64, mc: f64) -> (f64, f64, f64) {
    jacobi::sn_cn_dn(u, 1.0 - mc, mc)
}

/// dK/dm = (E − m_c K)/(2 m m_c), computed as R_D(0, 1, m_c)/6 (no cancellation,
/// finite at m = 0 where it is π/8). 0 ≤ m < 1.
#[inline]
pub fn ellip_k_dm(m: f64) -> f64 {
    complete::dk_dm_from(mc_of(m))
}

/// dE/dm = (E − K)/(2m), computed as −R_D(0, m_c, 1)/6. 0 ≤ m < 1.
#[inline]
pub fn ellip_e_dm(m: f64) -> f64 {
    complete::de_dm_from(mc_of(m))
}

/// sn, cn, dn and their partial derivatives in u and m at (u, m), 0 ≤ m < 1
/// (all NaN outside). The m-derivatives use ∂am/∂m = −(dn/2)∫₀ᵘ sd² through
/// R_D, accurate from m = 0 up to the separatrix (relative error ≈ 1e-15
/// times the condition of the derivative itself).
#[inline]
pub fn jacobi_derivatives(u: f64, m: f64) -> JacobiDerivatives {
    jacobi::derivatives(u, m, mc_of(m))
}

/// [`jacobi_derivatives`] with the complementary parameter m_c = 1 − m
/// (0 < m_c ≤ 1), so that m near 1 keeps its precision (the Engel solver
/// differentiates near the separatrix); ∂am/∂m = −(dn/2)∫₀ᵘ sd² has no
/// cancellation there.
#[inline]
pub fn jacobi_derivatives_mc(u: f64, mc: f64) -> JacobiDerivatives {
    jacobi::derivatives(u, 1.0 - mc, mc)
}

/// A parameter m ∈ [0, 1] with everything that repeated evaluations need
/// cached: m, m_c, k, k′, K, E and the series coefficients used by the
/// argument reduction of sn, cn, dn. Build once, evaluate many times.
#[derive(Clone, Copy, Debug)]
pub struct Parameter {
    ctx: jacobi::Ctx,
    k_mod: f64,
    e: f64,
}

impl Parameter {
    fn build(m: f64, mc: f64, k_mod: f64) -> Result<Self, EllipticError> {
        if !(0.0..=1.0).contains(&m) || !(0.0..=1.0).contains(&mc) {
            return Err(EllipticError::ParameterOutOfRange { m, mc });
        }
        let ctx = jacobi::Ctx::cached(m, mc);
        Ok(Self {
            ctx,
            k_mod,
            e: complete::e_from(m, mc),
        })
    }

    /// From the parameter m ∈ [0, 1].
    pub fn from_m(m: f64) -> Result<Self, EllipticError> {
        Self::build(m, mc_of(m), m.max(0.0).sqrt())
    }

    /// From the complementary parameter m_c ∈ [0, 1] (m = 1 − m_c).
    pub fn from_mc(mc: f64) -> Result<Self, EllipticError> {
        let m = 1.0 - mc;
        Self::build(m, mc, m.max(0.0).sqrt())
    }

    /// From the modulus k ∈ [0, 1] (m = k², m_c = (1 − k)(1 + k)).
    pub fn from_k(k: f64) -> Result<Self, EllipticError> {
        if !(0.0..=1.0).contains(&k) {
            return Err(EllipticError::ParameterOutOfRange {
                m: k * k,
                mc: (1.0 - k) * (1.0 + k),
            });
        }
        Self::build(k * k, (1.0 - k) * (1.0 + k), k)
    }

    /// m = k².
    pub fn m(&self) -> f64 {
        self.ctx.m
    }
    /// m_c = 1 − m.
    pub fn mc(&self) -> f64 {
        self.ctx.mc
    }
    /// The modulus k = √m.
    pub fn k(&self) -> f64 {
        self.k_mod
    }
    /// The complementary modulus k′ = √m_c.
    pub fn kp(&self) -> f64 {
        self.ctx.kp
    }
    /// K(m) (+∞ at m = 1).
    pub fn complete_k(&self) -> f64 {
        self.ctx.k
    }
    /// E(m).
    pub fn complete_e(&self) -> f64 {
        self.e
    }

    fn is_one(&self) -> bool {
        self.ctx.mc == 0.0
    }

    /// (sn, cn, dn)(u|m); NaN for non-finite u.
    #[inline]
    pub fn sn_cn_dn(&self, u: f64) -> (f64, f64, f64) {
        if !u.is_finite() {
            return (f64::NAN, f64::NAN, f64::NAN);
        }
        if self.is_one() {
            return jacobi_sn_cn_dn_mc(u, 0.0);
        }
        let (s, c, d, _) = self.ctx.eval(u);
        (s, c, d)
    }

    /// am(u|m).
    #[inline]
    pub fn am(&self, u: f64) -> f64 {
        if !u.is_finite() {
            return f64::NAN;
        }
        if self.is_one() {
            return jacobi_am_mc(u, 0.0);
        }
        self.ctx.am(u)
    }

    /// The Jacobi epsilon function E(u|m) = ∫₀ᵘ dn².
    #[inline]
    pub fn epsilon(&self, u: f64) -> f64 {
        if !u.is_finite() {
            return f64::NAN;
        }
        if self.is_one() {
            return u.tanh();
        }
        self.ctx.epsilon(u, self.e)
    }

    /// Z(u|m) = E(u|m) − (E/K) u.
    #[inline]
    pub fn zeta(&self, u: f64) -> f64 {
        if !u.is_finite() {
            return f64::NAN;
        }
        if self.is_one() {
            return u.tanh();
        }
        self.ctx.zeta(u, self.e)
    }

    /// (sn, cn, dn, am, ∫₀ᵘ sn²)(u|m) together, from one argument reduction:
    /// the same values as [`Parameter::sn_cn_dn`], [`Parameter::am`] and
    /// [`Parameter::sn2_integral`] at about the cost of one of them (the
    /// closed-form SE(2) geodesics and elasticae need all five at each
    /// phase). NaN for non-finite u.
    #[inline]
    pub fn sn_cn_dn_am_sn2(&self, u: f64) -> (f64, f64, f64, f64, f64) {
        if !u.is_finite() {
            return (f64::NAN, f64::NAN, f64::NAN, f64::NAN, f64::NAN);
        }
        if self.is_one() {
            let (s, c, d) = jacobi_sn_cn_dn_mc(u, 0.0);
            return (s, c, d, jacobi_am_mc(u, 0.0), u - u.tanh());
        }
        self.ctx.all(u)
    }

    /// ∫₀ᵘ sn².
    #[inline]
    pub fn sn2_integral(&self, u: f64) -> f64 {
        if !u.is_finite() {
            return f64::NAN;
        }
        if self.is_one() {
            return u - u.tanh();
        }
        self.ctx.sn2_integral(u)
    }

    /// F(φ|m).
    #[inline]
    pub fn f(&self, phi: f64) -> f64 {
        incomplete::f(phi, self.ctx.m, self.ctx.mc)
    }

    /// E(φ|m).
    #[inline]
    pub fn e_inc(&self, phi: f64) -> f64 {
        incomplete::e_inc(phi, self.ctx.m, self.ctx.mc)
    }
}
