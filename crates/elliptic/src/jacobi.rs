//! Jacobi elliptic functions sn, cn, dn, the amplitude, the epsilon and zeta
//! functions, ∫sn², and their derivatives.
//!
//! # Algorithm
//! 1. Reduce u modulo 2K: u = 2Kn + r with |r| ≤ K; sn and cn change sign with
//!    the parity of n, dn does not (DLMF 22.4.3).
//! 2. On [0, 0.7 K] evaluate the Maclaurin series (to u²¹) at u₀ = r / 2ᴺ ≤ 1/4
//!    and double N times with the duplication formulas written so that no
//!    subtraction cancels (m_c carried throughout):
//!    sn 2u = 2 s c d / D, cn 2u = (c²d² − m_c s²)/D, dn 2u = (m_c + m c⁴)/D,
//!    D = 1 − m s⁴ = c²(1 + s²) + m_c s⁴.
//! 3. On (0.7 K, K] shift t = K − r: sn = cd t, cn = k′ sd t, dn = k′ nd t
//!    (DLMF 22.4.iii), which keeps full relative accuracy at the zero of cn;
//!    on (K/2, 0.7 K] the doubling at r with dn = √(m_c + m cn²) (see
//!    [`SHIFT_FRAC`]).
//! 4. For m_c ≤ 0.15 and 0.9 ≤ r ≤ K − 0.35, cn and dn are sums of sech
//!    pulses instead ([`SechSums`]): there cn and dn are sech-like and every
//!    doubling step would double the rounding errors carried so far (dn
//!    reached 4.4 ε excess at m_c ≈ 1e-9, |u| ≈ 4–17, with the doubling
//!    alone; at most 2.5 ε with the sums in the dense scan of the README),
//!    and the sums need neither the shift nor K itself, whose rounding would
//!    enter through t = K − r.

use crate::carlson::{rd, rj};
use crate::complete::{e_from, k_from};
use crate::fp::{madd, round_parity};
use crate::series::{SN, SN_XY};

/// π split so that `n * PI_HI` is exact for |n| < 2²⁰.
const PI_HI: f64 = std::f64::consts::PI;
const PI_LO: f64 = 1.224_646_799_147_353_2e-16;

/// Z(u) uses the R_J form below this m and E(r) − (E/K) r above it.
const ZETA_RJ_MAX_M: f64 = 0.9;

/// Largest argument at which the Maclaurin series is used directly.
const SERIES_MAX: f64 = 0.25;

/// On (K/2, K] the shift t = K − r is used above `SHIFT_FRAC · K` only:
/// below, cn is far from its zero and the shift would bring in the rounding
/// of K itself through t (measured: cn up to 5.5 ε excess at m ≈ 0.67 just
/// above K/2 with the shift, 3.2 ε without). There sn, cn come from the
/// doubling at r and dn = √(m_c + m cn²), which damps the error of cn by
/// m cn²/dn² < 1 (the doubled dn itself reached 4.5 ε there).
const SHIFT_FRAC: f64 = 0.7;

#[inline(always)]
fn horner(c: &[f64], x: f64) -> f64 {
    let mut acc = 0.0f64;
    for &ci in c.iter().rev() {
        acc = madd(acc, x, ci);
    }
    acc
}

/// c₀ + c₁x + … + c₉x⁹ by Estrin's scheme (depth 4 multiply–adds).
#[inline(always)]
fn estrin10(c: &[f64; SERIES_TERMS], x: f64) -> f64 {
    let x2 = x * x;
    let x4 = x2 * x2;
    let p = |i: usize| madd(c[i + 1], x, c[i]);
    let q0 = madd(p(2), x2, p(0));
    let q1 = madd(p(6), x2, p(4));
    madd(madd(p(8), x4, q1), x4, q0)
}

// The index pattern of `series_xy` (checked when compiling, so it cannot panic).
const _: () = assert!(
    SN_XY.len() == 6
        && SN_XY[0].len() == 11
        && SN_XY[1].len() == 9
        && SN_XY[2].len() == 7
        && SN_XY[3].len() == 5
        && SN_XY[4].len() == 3
        && SN_XY[5].len() == 1
        && SN.len() == SERIES_TERMS + 1
);

/// sn(u₀|m)/u₀ − 1 at u₂ = u₀², from the series regrouped in the two variables
/// X = (1 + m) u₀², Y = m u₀⁴ (`SN_XY`, generated with `SN`): the
/// coefficient of u₀^(2j) is palindromic in m, hence a polynomial in
/// σ₁ = 1 + m and σ₂ = m, and 36 constant coefficients replace the 65
/// multiply–adds that would evaluate the ten coefficients at m. Used where
/// m changes with every call (the free functions); a [`crate::Parameter`]
/// caches the coefficients instead ([`SeriesCoeffs::new`]).
#[inline(always)]
fn series_xy(u2: f64, m: f64) -> f64 {
    let x = (1.0 + m) * u2;
    let y = m * u2 * u2;
    let x2 = x * x;
    let x4 = x2 * x2;
    let x8 = x4 * x4;
    let e = |c: &[f64], i: usize| madd(c[i + 1], x, c[i]);
    let [r0, r1, r2, r3, r4, r5] = SN_XY;
    let q0 = {
        let lo = madd(e(r0, 3), x2, e(r0, 1));
        let hi = madd(e(r0, 7), x2, e(r0, 5));
        x * madd(e(r0, 9), x8, madd(hi, x4, lo))
    };
    let q1 = {
        let lo = madd(e(r1, 2), x2, e(r1, 0));
        let hi = madd(e(r1, 6), x2, e(r1, 4));
        madd(r1[8], x8, madd(hi, x4, lo))
    };
    let q2 = madd(madd(r2[6], x2, e(r2, 4)), x4, madd(e(r2, 2), x2, e(r2, 0)));
    let q3 = madd(r3[4], x4, madd(e(r3, 2), x2, e(r3, 0)));
    let q4 = madd(r4[2], x2, e(r4, 0));
    let q5 = r5[0];
    let y2 = y * y;
    let a = madd(q1, y, q0);
    let b = madd(q3, y, q2);
    let c = madd(q5, y, q4);
    madd(madd(c, y2, b), y2, a)
}

/// Number of series terms of sn beyond the leading one (u³ … u^(2T+1)).
/// With u₀ ≤ [`SERIES_MAX`] the first omitted term is below
/// (SERIES_MAX/(π/2))^(2T+2) ≈ 3e-18 relative (the poles of sn nearest to 0
/// are at ±iK′, |iK′| ≥ π/2 for 0 ≤ m ≤ 1).
const SERIES_TERMS: usize = 10;

/// Coefficients of the Maclaurin series evaluated at one m (terms 1..=T),
/// and whether (and with which constants) the sech sums apply ([`Sech`]):
/// what a [`crate::Parameter`] caches.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct SeriesCoeffs {
    /// The coefficients of u³ … u^(2T+1) at m, when cached; otherwise
    /// [`series_xy`] evaluates the series.
    pub(crate) s: Option<[f64; SERIES_TERMS]>,
    pub(crate) sech: Sech,
}

/// Whether and how the sech sums apply at this parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Sech {
    /// m_c > [`SECH_MAX_MC`] (or m_c = 0): the doubling throughout.
    Off,
    /// m_c ≤ [`SECH_MAX_MC`], constants cached (a [`crate::Parameter`]).
    Cached(SechSums),
    /// m_c ≤ [`SECH_MAX_MC`], constants computed when a sum is evaluated
    /// (the free functions: most arguments never need them).
    Lazy,
}

impl Sech {
    /// Whether the sums apply (a discriminant test; `!= Sech::Off` would
    /// compare the cached floats too).
    #[inline(always)]
    fn is_on(&self) -> bool {
        !matches!(self, Sech::Off)
    }
}

impl SeriesCoeffs {
    /// With the series coefficients evaluated at m (for many evaluations).
    #[inline(always)]
    pub(crate) fn new(m: f64, mc: f64) -> Self {
        let mut s = [0.0; SERIES_TERMS];
        for (j, v) in s.iter_mut().enumerate() {
            *v = horner(SN[j + 1], m);
        }
        Self {
            s: Some(s),
            sech: if Self::near_one(mc) {
                Sech::Cached(SechSums::new(m, mc))
            } else {
                Sech::Off
            },
        }
    }

    /// Without them (one evaluation: [`series_xy`] is cheaper than the
    /// coefficients).
    #[inline(always)]
    pub(crate) fn uncached(mc: f64) -> Self {
        Self {
            s: None,
            sech: if Self::near_one(mc) {
                Sech::Lazy
            } else {
                Sech::Off
            },
        }
    }

    #[inline(always)]
    fn near_one(mc: f64) -> bool {
        mc <= SECH_MAX_MC && mc > 0.0
    }
}

/// The sech sums are used for m_c at or below this value.
pub(crate) const SECH_MAX_MC: f64 = 0.15;

/// With the sech sums, the shift t = K − r is used only for t below this
/// value (where the alternating sum for cn would cancel: its two largest
/// terms differ by the factor e^(−2ft)).
const SECH_SHIFT_MIN_T: f64 = 0.35;

/// The sech sums are used for reduced arguments at or above this value
/// (where cn ≤ sn, so that sn is derived from cn; below it the series and
/// the doubling of [`core`] are more accurate).
const SECH_MIN_R: f64 = 0.9;

/// Near m = 1: cn and dn as sums of sech pulses (the Fourier series of the
/// Jacobi imaginary transform, DLMF 22.6.1 with 22.11; checked numerically
/// against mpmath to 40 digits):
///
/// dn(u|m) = f Σₙ sech(f (u − 2nK)),  cn(u|m) = (f/k) Σₙ (−1)ⁿ sech(f (u − 2nK)),
///
/// with f = π/(2K′) = 1/θ₃(q′)², θ₃(q′) = 1 + 2q′ + 2q′⁴ + 2q′⁹ + …, and the
/// complementary nome q′ = e^(−πK/K′) = e^(−2fK), itself from
/// q′ = λ + 2λ⁵ + 15λ⁹ + 150λ¹³ + 1707λ¹⁷ + … with
/// λ = (1 − √k)/(2(1 + √k)) = m_c/(2(1 + √k)²(1 + k)) (no cancellation).
/// The terms n ≠ 0 are smaller than the n = 0 term by q′^(|n|/2) or less on
/// [0, K], q′ ≈ m_c/16, so a few of them suffice. Unlike the doubling, whose
/// rounding errors double with every step while cn and dn are sech-like,
/// the sum rounds a bounded number of times: one exp, one division per
/// term, and f = 1 − g, f/k = 1 + e_c applied as small corrections.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct SechSums {
    /// q′, the complementary nome.
    q: f64,
    /// g = 1 − f = 1 − π/(2K′).
    g: f64,
    /// e_c = f/k − 1.
    e_c: f64,
}

impl SechSums {
    /// For 0 < m_c ≤ [`SECH_MAX_MC`] (out of line: the common path stays small).
    #[inline(never)]
    fn new(m: f64, mc: f64) -> Self {
        let k = m.sqrt();
        let sk = k.sqrt();
        let lam = mc / (2.0 * (1.0 + sk) * (1.0 + sk) * (1.0 + k));
        let l4 = lam * lam * lam * lam;
        let q = lam * (1.0 + l4 * (2.0 + l4 * (15.0 + l4 * (150.0 + l4 * 1707.0))));
        // θ₃ − 1 = 2q + 2q⁴ + 2q⁹; θ₃² − 1 = s(2 + s); g = 1 − 1/θ₃² = t/(1 + t).
        let q3 = q * q * q;
        let s = 2.0 * q * (1.0 + q3 * (1.0 + q3 * q * q));
        let t = s * (2.0 + s);
        let g = t / (1.0 + t);
        // 1/k = 1 + h, h = m_c/(k (1 + k)); f/k = (1 − g)(1 + h).
        let h = mc / (k * (1.0 + k));
        Self {
            q,
            g,
            e_c: h - g - g * h,
        }
    }

    /// (Σ for dn, Σ for cn) at 0 ≤ r ≤ K, each with the factor f resp. f/k
    /// applied: (dn r, cn r).
    #[inline]
    fn cn_dn(&self, r: f64) -> (f64, f64) {
        // a = f r = r − g r as a head and an exact tail (Fast2Sum, g r ≤ r):
        // the argument error would otherwise be multiplied by a.
        let gr = self.g * r;
        let a = r - gr;
        let a_lo = (r - a) - gr;
        let x = (-a).exp();
        let x2 = x * x;
        let main = 2.0 * x / (1.0 + x2);
        // The terms n = ±j in pairs, y = q′ʲ/x (n = j) and z = q′ʲx (n = −j):
        // sech + sech = 2(y + z)(1 + yz)/((1 + y²)(1 + z²)) with one
        // division, sign (−1)ʲ in cn. The derivatives in a (for the tail
        // a_lo) are kept for n = 0 and n = 1 only, the terms that can be
        // comparable; the others are below q′ times the first, where the
        // a_lo correction is far below one rounding.
        let q = self.q;
        let y1 = q / x;
        let y12 = y1 * y1;
        let d0 = -main * (1.0 - x2) / (1.0 + x2);
        let dy1 = 2.0 * y1 * (1.0 - y12) / ((1.0 + y12) * (1.0 + y12));
        let dd = d0 + dy1;
        let dc = d0 - dy1;
        let mut sd = main;
        let mut sc = main;
        let mut qj = q;
        let mut sign = -1.0;
        for _ in 0..16 {
            let y = qj / x;
            let z = qj * x;
            let pair = 2.0 * (y + z) * (1.0 + y * z) / ((1.0 + y * y) * (1.0 + z * z));
            sd += pair;
            sc += sign * pair;
            // The pairs left add about 2y q′/(1 − q′), far below one rounding.
            if y <= 2.7e-17 * main {
                break;
            }
            qj *= q;
            sign = -sign;
        }
        let dn = sd + madd(a_lo, dd, -self.g * sd);
        let cn = sc + madd(a_lo, dc, self.e_c * sc);
        (dn, cn)
    }
}

/// sn, cn, dn on 0 ≤ r ≤ K/2 (a little beyond is harmless).
///
/// While cn and dn are close to 1 the duplication carries their complements
/// y = 1 − cn and w = 1 − dn, which keep full relative precision (the
/// doubling formulas 1 − cn 2u = 2 s² d²/D and 1 − dn 2u = 2 m s² c²/D have
/// no subtraction); carrying cn ≈ 1 itself would lose the information about
/// the argument and let the error grow like 2ᴺ. Once a complement passes 1/2
/// the function itself is carried (cn 2u = (c²d² − m_c s²)/D,
/// dn 2u = (m_c + m c⁴)/D), whose doubling is then well conditioned.
#[inline(always)]
pub(crate) fn core(r: f64, m: f64, mc: f64, co: &SeriesCoeffs) -> (f64, f64, f64) {
    if co.sech.is_on() && r >= SECH_MIN_R {
        let (d, c) = match co.sech {
            Sech::Cached(ss) => ss.cn_dn(r),
            _ => SechSums::new(m, mc).cn_dn(r),
        };
        // cn ≤ sn here: sn from cn does not amplify its error.
        return (((1.0 - c) * (1.0 + c)).sqrt(), c, d);
    }
    let mut u0 = r;
    let mut n = 0u32;
    while u0 > SERIES_MAX {
        u0 *= 0.5;
        n += 1;
    }
    let u2 = u0 * u0;
    // Series: the leading terms 1 and u are added last, so they round once.
    let ps = match &co.s {
        Some(c) => u2 * estrin10(c, u2),
        None => series_xy(u2, m),
    };
    let mut s = madd(u0, ps, u0);
    // Complements from the series of sn alone: y = 1 − cn = s²/(1 + cn) with
    // cn = √(1 − s²), and w = 1 − dn = m s²/(1 + dn) with dn = √(1 − m s²);
    // s² ≤ 1/16 here, so neither form cancels. (A separate series for cn
    // gave the same measured accuracy at 28 more multiply–adds per call.)
    let s0 = s * s;
    let mut y = s0 / (1.0 + (1.0 - s0).sqrt());
    let ms2 = m * s * s;
    let mut w = ms2 / (1.0 + (1.0 - ms2).sqrt());
    let mut c = 1.0 - y;
    let mut d = 1.0 - w;
    let mut c_direct = false;
    let mut d_direct = false;
    for _ in 0..n {
        let s2 = s * s;
        let c2 = c * c;
        let d2 = d * d;
        // D = 1 − m s⁴, rewritten as c²(1 + s²) + m_c s⁴ only where it would cancel.
        let ms4 = m * s2 * s2;
        let den = if ms4 < 0.5 {
            1.0 - ms4
        } else {
            madd(c2, 1.0 + s2, mc * s2 * s2)
        };
        let inv = 1.0 / den;
        let num_s = 2.0 * s * c * d;
        // Near the top of the tanh-like regime sn is 1 − (small): there use
        // 1 − sn 2u = N_c²/(D (D + 2scd)) with N_c = c²d² − m_c s² (from
        // D² − (2scd)² = N_c²), so sn never exceeds 1 and rounds once.
        let sn = if c_direct {
            let nc = madd(c2 * d, d, -mc * s2);
            let z = nc * nc * inv / (den + num_s);
            if z < 0.25 { 1.0 - z } else { num_s * inv }
        } else {
            num_s * inv
        };
        // The new cn: from its complement while that stays ≤ 1/2, directly after.
        let y_new = if c_direct { 1.0 } else { 2.0 * s2 * d2 * inv };
        let c_new = if y_new > 0.5 {
            c_direct = true;
            madd(c2 * d, d, -mc * s2) * inv
        } else {
            y = y_new;
            1.0 - y
        };
        let w_new = if d_direct {
            1.0
        } else {
            2.0 * m * s2 * c2 * inv
        };
        let d_new = if w_new > 0.5 {
            d_direct = true;
            madd(m * c2, c2, mc) * inv
        } else {
            w = w_new;
            1.0 - w
        };
        s = sn;
        c = c_new;
        d = d_new;
    }
    let _ = (y, w);
    (s, c, d)
}

/// The reduced argument: u = 2Kn + r, |r| ≤ K (up to rounding), with the
/// parity of n.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Reduced {
    /// r ≥ 0 after taking the sign out.
    pub(crate) r: f64,
    /// Sign of r (sn and am are odd in r).
    pub(crate) sign: f64,
    /// n as a float (exact for |u| < 2⁵² K).
    pub(crate) n: f64,
    /// (−1)ⁿ.
    pub(crate) parity: f64,
}

/// The largest number of periods 2K of an argument (`|u| ≤ 2⁴⁷ K`).
pub(crate) const U_PERIODS_MAX: f64 = 70_368_744_177_664.0; // 2^46

#[inline]
pub(crate) fn reduce(u: f64, k: f64) -> Reduced {
    let two_k = 2.0 * k;
    let (n, parity) = round_parity(u / two_k);
    // Outside the domain |u| ≤ 2⁴⁷ K the rounding of K alone moves the
    // reduced argument by more than 2⁻⁵ K: no value is meaningful (NaN).
    if n.is_nan() || n.abs() > U_PERIODS_MAX {
        return Reduced {
            r: f64::NAN,
            sign: 1.0,
            n,
            parity,
        };
    }
    // u − 2Kn with 2K split into a 26-bit head and a tail, so that n·head is
    // exact for |n| < 2²⁷ and the subtraction is exact near the multiples
    // (Cody–Waite; no fused multiply-add needed).
    let head = f64::from_bits(two_k.to_bits() & !((1u64 << 27) - 1));
    let tail = two_k - head;
    let r = (u - n * head) - n * tail;
    Reduced {
        r: r.abs(),
        sign: if r < 0.0 { -1.0 } else { 1.0 },
        n,
        parity,
    }
}

/// sn, cn, dn of the reduced |r| ∈ [0, K], without the parity signs.
#[inline]
pub(crate) fn sncndn_reduced(
    r: f64,
    m: f64,
    mc: f64,
    k: f64,
    kp: f64,
    co: &SeriesCoeffs,
) -> (f64, f64, f64) {
    balance(sncndn_unbalanced(r, m, mc, k, kp, co))
}

/// Derive the larger of |sn|, |cn| from the smaller: √((1 − x)(1 + x)) is
/// insensitive to the error of x when x² ≤ ½, so the larger gains accuracy
/// and sn² + cn² = 1 holds to about one rounding.
#[inline(always)]
fn balance((s, c, d): (f64, f64, f64)) -> (f64, f64, f64) {
    if s.abs() <= c.abs() {
        (s, ((1.0 - s) * (1.0 + s)).sqrt().copysign(c), d)
    } else {
        (((1.0 - c) * (1.0 + c)).sqrt().copysign(s), c, d)
    }
}

/// Which form of [`core`] serves a reduced argument r ∈ [0, K].
#[derive(Clone, Copy)]
enum Plan {
    /// core(r) as it is.
    Direct,
    /// core(r) with dn = √(m_c + m cn²) (K/2 < r ≤ [`SHIFT_FRAC`] K).
    DnFromCn,
    /// core(|t|), t = K − r, and the shift formulas (t carries the sign of cn).
    Shift(f64),
}

/// The plan for r and the argument that [`core`] is evaluated at.
#[inline(always)]
fn plan(r: f64, k: f64, co: &SeriesCoeffs) -> (f64, Plan) {
    let sech_direct = co.sech.is_on() && r <= k - SECH_SHIFT_MIN_T;
    if r <= 0.5 * k || sech_direct {
        (r, Plan::Direct)
    } else if r <= SHIFT_FRAC * k {
        (r, Plan::DnFromCn)
    } else {
        let t = k - r;
        (t.abs(), Plan::Shift(t))
    }
}

/// sn, cn, dn at r from the values of [`core`] at the argument of [`plan`].
#[inline(always)]
fn finish((s1, c1, d1): (f64, f64, f64), p: Plan, m: f64, mc: f64, kp: f64) -> (f64, f64, f64) {
    match p {
        Plan::Direct => (s1, c1, d1),
        Plan::DnFromCn => (s1, c1, madd(m * c1, c1, mc).sqrt()),
        Plan::Shift(t) => {
            // sn(K − t) = cd t, cn(K − t) = k' sd t (odd in t), dn(K − t) = k' nd t,
            // with cd t = 1 − (dn − cn)/dn = 1 − m_c s²/(d (c + d)) (dn² − cn² = m_c sn²),
            // which cannot exceed 1 and keeps the complement exact as m → 1.
            // Two divisions; cn = (k′/d) s rounds as often as k′ s/d.
            let sn = 1.0 - mc * s1 * s1 / (d1 * (c1 + d1));
            let dn = kp / d1;
            (sn, (dn * s1).copysign(t), dn)
        }
    }
}

#[inline]
fn sncndn_unbalanced(
    r: f64,
    m: f64,
    mc: f64,
    k: f64,
    kp: f64,
    co: &SeriesCoeffs,
) -> (f64, f64, f64) {
    let (x, p) = plan(r, k, co);
    finish(core(x, m, mc, co), p, m, mc, kp)
}

/// Everything the u-functions need at one parameter.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Ctx {
    pub(crate) m: f64,
    pub(crate) mc: f64,
    pub(crate) k: f64,
    pub(crate) kp: f64,
    pub(crate) co: SeriesCoeffs,
}

impl Ctx {
    /// For 0 ≤ m < 1 (m_c > 0), for one evaluation (series not cached).
    #[inline]
    pub(crate) fn new(m: f64, mc: f64) -> Self {
        Self {
            m,
            mc,
            k: k_from(m, mc),
            kp: mc.sqrt(),
            co: SeriesCoeffs::uncached(mc),
        }
    }

    /// For 0 ≤ m < 1 (m_c > 0), with the series coefficients cached (what a
    /// [`crate::Parameter`] holds).
    #[inline]
    pub(crate) fn cached(m: f64, mc: f64) -> Self {
        Self {
            co: SeriesCoeffs::new(m, mc),
            ..Self::new(m, mc)
        }
    }

    /// (sn, cn, dn, reduction) at u, for finite u.
    #[inline]
    pub(crate) fn eval(&self, u: f64) -> (f64, f64, f64, Reduced) {
        let red = reduce(u, self.k);
        let (s, c, d) = sncndn_reduced(red.r, self.m, self.mc, self.k, self.kp, &self.co);
        (red.parity * red.sign * s, red.parity * c, d, red)
    }

    /// am(u) = nπ + atan2(sn r, cn r) (continuous, am(u + 2K) = am(u) + π).
    #[inline]
    pub(crate) fn am(&self, u: f64) -> f64 {
        let red = reduce(u, self.k);
        let (s, c, _) = sncndn_reduced(red.r, self.m, self.mc, self.k, self.kp, &self.co);
        let a = red.sign * s.atan2(c);
        madd(red.n, PI_HI, madd(red.n, PI_LO, a))
    }

    /// E(t) for 0 ≤ t ≤ K/2 from sn, cn, dn at t:
    /// E(t) = m_c t + (m m_c/3) s³ R_D(c², 1, d²) + m s cd (DLMF 19.25.10 with
    /// sin φ = sn t and F(φ) = t; all terms ≥ 0, and the R_D arguments stay
    /// within a factor k′⁻¹ of each other on [0, K/2]).
    #[inline]
    fn e_small(&self, t: f64, s: f64, c: f64, d: f64) -> f64 {
        let (m, mc) = (self.m, self.mc);
        if m == 0.0 {
            return t;
        }
        let t3 = (m * mc / 3.0) * s * s * s * rd(c * c, 1.0, d * d);
        // m s c/d with cd = 1 − m_c s²/(d (c + d)): as m → 1, cn and dn are
        // both sech-like and their ratio would double their errors.
        let cd = 1.0 - mc * s * s / (d * (c + d));
        madd(mc, t, t3) + m * s * cd
    }

    /// (E(r), Z(r)) for 0 ≤ r ≤ K (a little beyond is harmless), with
    /// `want_z` selecting the zeta value. On (K/2, K] the addition theorem
    /// E(K − t) = E − E(t) + m sn t cd t (DLMF 22.16.27) is used, which keeps
    /// the R_D arguments balanced and the result accurate near r = K;
    /// likewise Z(K − t) = −Z(t) + m sn t cd t.
    #[inline]
    fn e_z_reduced(&self, r: f64, e: f64) -> (f64, f64) {
        let (m, mc, k) = (self.m, self.mc, self.k);
        let ek = e / k;
        if r <= 0.5 * k {
            let (s, c, d) = core(r, m, mc, &self.co);
            let er = self.e_small(r, s, c, d);
            (er, er - ek * r)
        } else {
            let t = k - r;
            let ta = t.abs();
            let (s, c, d) = core(ta, m, mc, &self.co);
            let et = self.e_small(ta, s, c, d).copysign(t);
            // m sn t cd t, odd in t; cd t = 1 − m_c s²/(d (c + d)).
            let cd = 1.0 - mc * s * s / (d * (c + d));
            let msc = (m * s * cd).copysign(t);
            let er = (e - et) + msc;
            let zt = et - ek * t;
            (er, msc - zt)
        }
    }

    /// E(u) = ∫₀ᵘ dn² = 2nE + E(r) with E(r) from [`Self::e_z_reduced`].
    #[inline]
    pub(crate) fn epsilon(&self, u: f64, e: f64) -> f64 {
        let red = reduce(u, self.k);
        let (er, _) = self.e_z_reduced(red.r, e);
        madd(2.0 * red.n, e, red.sign * er)
    }

    /// Z(u) = E(u) − (E/K) u, odd and 2K-periodic. For m < 0.9 it is
    /// (m/(3K)) sn cn dn R_J(0, m_c, 1, dn²) on the reduced argument (no
    /// cancellation at its zeros, where E(u) − (E/K)u would lose a factor 2/m);
    /// for m ≥ 0.9 it is E(r) − (E/K) r with the reflection at K, where
    /// E/K ≤ 0.43 keeps the difference well conditioned and the R_J
    /// duplication would have to span the wide range 0 < m_c ≪ dn² ≪ 1.
    #[inline]
    pub(crate) fn zeta(&self, u: f64, e: f64) -> f64 {
        if self.m == 0.0 {
            return 0.0;
        }
        let red = reduce(u, self.k);
        if self.m < ZETA_RJ_MAX_M {
            let (s, c, d) = sncndn_reduced(red.r, self.m, self.mc, self.k, self.kp, &self.co);
            red.sign * (self.m / (3.0 * self.k)) * s * c * d * rj(0.0, self.mc, 1.0, d * d)
        } else {
            red.sign * self.e_z_reduced(red.r, e).1
        }
    }

    /// (sn, cn, dn, am, ∫₀ᵘ sn²) from one argument reduction and one
    /// evaluation of sn, cn, dn on the reduced argument (same formulas as
    /// [`Ctx::eval`], [`Ctx::am`] and [`Ctx::sn2_integral`]).
    #[inline]
    pub(crate) fn all(&self, u: f64) -> (f64, f64, f64, f64, f64) {
        let red = reduce(u, self.k);
        let (s, c, d) = sncndn_reduced(red.r, self.m, self.mc, self.k, self.kp, &self.co);
        let a = red.sign * s.atan2(c);
        let am = madd(red.n, PI_HI, madd(red.n, PI_LO, a));
        let dr = s * s * s * rd(c * c, d * d, 1.0) / 3.0;
        let full = if red.n == 0.0 {
            0.0
        } else {
            rd(0.0, self.mc, 1.0) / 3.0
        };
        let i2 = madd(2.0 * red.n, full, red.sign * dr);
        (red.parity * red.sign * s, red.parity * c, d, am, i2)
    }

    /// ∫₀ᵘ sn² = 2n D(K) + D(r), D(r) = (s³/3) R_D(c², d², 1), D(K) = R_D(0, m_c, 1)/3
    /// (DLMF 19.25.13 with sin φ = sn r). No division by m: stable as m → 0.
    #[inline]
    pub(crate) fn sn2_integral(&self, u: f64) -> f64 {
        let red = reduce(u, self.k);
        let (s, c, d) = sncndn_reduced(red.r, self.m, self.mc, self.k, self.kp, &self.co);
        let dr = s * s * s * rd(c * c, d * d, 1.0) / 3.0;
        let full = if red.n == 0.0 {
            0.0
        } else {
            rd(0.0, self.mc, 1.0) / 3.0
        };
        madd(2.0 * red.n, full, red.sign * dr)
    }
}

/// Split (m, m_c) into the cases of the entry points.
pub(crate) enum Regime {
    Nan,
    /// m = 1 (m_c = 0): hyperbolic closed forms.
    One,
    /// 0 ≤ m < 1.
    Normal,
    /// m > 1: reciprocal-modulus transformation.
    Above,
    /// m < 0: imaginary-modulus transformation.
    Below,
}

#[inline]
pub(crate) fn regime(u: f64, m: f64, mc: f64) -> Regime {
    if !u.is_finite() || m.is_nan() || mc.is_nan() || m.is_infinite() || mc.is_infinite() {
        Regime::Nan
    } else if mc == 0.0 {
        Regime::One
    } else if mc < 0.0 {
        Regime::Above
    } else if m < 0.0 {
        Regime::Below
    } else {
        Regime::Normal
    }
}

/// sn, cn, dn for any real m given as (m, m_c) with m + m_c = 1 (one of them
/// exact).
#[inline]
pub(crate) fn sn_cn_dn(u: f64, m: f64, mc: f64) -> (f64, f64, f64) {
    match regime(u, m, mc) {
        Regime::Nan => (f64::NAN, f64::NAN, f64::NAN),
        Regime::One => {
            let t = u.tanh();
            let sech = 1.0 / u.cosh();
            (t, sech, sech)
        }
        Regime::Normal => {
            // K ≥ π/(1 + k′) (K = π/(2 AGM(1, k′)) and AGM(1, k′) ≤ (1 + k′)/2),
            // so for |u| (1 + k′) ≤ π/2 the argument needs no reduction and
            // K itself is not needed: the same values as `Ctx::eval` (there
            // n = 0 and r = |u| exactly; sn(−0) = −0 here), without computing K.
            let kp = mc.sqrt();
            let co = SeriesCoeffs::uncached(mc);
            let ua = u.abs();
            // One call site of `core` for both cases (it is not inlined).
            let (x, p, sign_s, sign_c) = if ua * (1.0 + kp) <= std::f64::consts::FRAC_PI_2 {
                (ua, Plan::Direct, 1.0f64.copysign(u), 1.0)
            } else {
                let k = k_from(m, mc);
                let red = reduce(u, k);
                let (x, p) = plan(red.r, k, &co);
                (x, p, red.parity * red.sign, red.parity)
            };
            let (s, c, d) = balance(finish(core(x, m, mc, &co), p, m, mc, kp));
            (sign_s * s, sign_c * c, d)
        }
        Regime::Above => {
            // DLMF 22.17.2–4: with k = √m, μ = 1/m:
            // sn(u|m) = sn(ku|μ)/k, cn(u|m) = dn(ku|μ), dn(u|m) = cn(ku|μ).
            let k = m.sqrt();
            let mu = 1.0 / m;
            let mu_c = -mc / m; // 1 − 1/m = (m − 1)/m, exact sign
            let (s, c, d) = sn_cn_dn(k * u, mu, mu_c);
            (s / k, d, c)
        }
        Regime::Below => {
            // DLMF 22.17.6–8 with μ = −m/(1−m), √(1−m) = √m_c:
            // sn(u|m) = sd(v|μ)/√m_c, cn(u|m) = cd(v|μ), dn(u|m) = nd(v|μ), v = √m_c u.
            let r = mc.sqrt();
            let mu = -m / mc;
            let mu_c = 1.0 / mc;
            let (s, c, d) = sn_cn_dn(r * u, mu, mu_c);
            (s / (d * r), c / d, 1.0 / d)
        }
    }
}

/// Evaluate a u-function that is only defined for 0 ≤ m ≤ 1.
#[inline]
pub(crate) fn with_ctx(
    u: f64,
    m: f64,
    mc: f64,
    one: impl FnOnce(f64) -> f64,
    f: impl FnOnce(&Ctx, f64) -> f64,
) -> f64 {
    match regime(u, m, mc) {
        Regime::Nan | Regime::Above | Regime::Below => f64::NAN,
        Regime::One => one(u),
        Regime::Normal => {
            let ctx = Ctx::new(m, mc);
            f(&ctx, u)
        }
    }
}

/// am(u|m): for m = 1 it is the Gudermannian gd u = 2 atan(tanh(u/2)).
#[inline]
pub(crate) fn am(u: f64, m: f64, mc: f64) -> f64 {
    if let Some(ctx) = small_u_ctx(u, m, mc) {
        // n = 0, r = |u|: the value of `Ctx::am` without K.
        let (s, c, _) = balance(core(u.abs(), m, mc, &ctx.co));
        let a = s.atan2(c);
        return if u < 0.0 { -a } else { a };
    }
    with_ctx(u, m, mc, |u| 2.0 * (0.5 * u).tanh().atan(), |c, u| c.am(u))
}

/// For 0 ≤ m < 1 and |u|(1 + k′) ≤ π/2, which implies |u| ≤ K/2
/// (K ≥ π/(1 + k′): K = π/(2 AGM(1, k′)) and AGM(1, k′) ≤ (1 + k′)/2), a
/// context without K (NaN there): such u need no reduction, so the free
/// functions skip K (and E) for them.
#[inline]
fn small_u_ctx(u: f64, m: f64, mc: f64) -> Option<Ctx> {
    if !matches!(regime(u, m, mc), Regime::Normal) {
        return None;
    }
    let kp = mc.sqrt();
    if u.abs() * (1.0 + kp) <= std::f64::consts::FRAC_PI_2 {
        Some(Ctx {
            m,
            mc,
            k: f64::NAN,
            kp,
            co: SeriesCoeffs::uncached(mc),
        })
    } else {
        None
    }
}

/// E(u|m); for m = 1, E(u) = tanh u.
#[inline]
pub(crate) fn epsilon(u: f64, m: f64, mc: f64) -> f64 {
    if let Some(ctx) = small_u_ctx(u, m, mc) {
        // n = 0, r = |u| ≤ K/2: E(r) as in `Ctx::e_z_reduced`, without K and E.
        let r = u.abs();
        let (s, c, d) = core(r, m, mc, &ctx.co);
        let er = ctx.e_small(r, s, c, d);
        return if u < 0.0 { -er } else { er };
    }
    with_ctx(u, m, mc, f64::tanh, |c, u| c.epsilon(u, e_from(m, mc)))
}

/// Z(u|m); for m = 1, Z(u) = tanh u.
#[inline]
pub(crate) fn zeta(u: f64, m: f64, mc: f64) -> f64 {
    with_ctx(u, m, mc, f64::tanh, |c, u| c.zeta(u, e_from(m, mc)))
}

/// ∫₀ᵘ sn²; for m = 1 it is u − tanh u.
#[inline]
pub(crate) fn sn2_integral(u: f64, m: f64, mc: f64) -> f64 {
    with_ctx(u, m, mc, |u| u - u.tanh(), |c, u| c.sn2_integral(u))
}

/// sn, cn, dn with their derivatives in u and in m, from [`jacobi_derivatives`](crate::jacobi_derivatives).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JacobiDerivatives {
    /// sn(u|m).
    pub sn: f64,
    /// cn(u|m).
    pub cn: f64,
    /// dn(u|m).
    pub dn: f64,
    /// ∂sn/∂u = cn dn.
    pub dsn_du: f64,
    /// ∂cn/∂u = −sn dn.
    pub dcn_du: f64,
    /// ∂dn/∂u = −m sn cn.
    pub ddn_du: f64,
    /// ∂am/∂m = (sn cn − dn ∫₀ᵘ cn²)/(2 m_c) = −(dn/2) ∫₀ᵘ sd².
    pub dam_dm: f64,
    /// ∂sn/∂m = cn ∂am/∂m.
    pub dsn_dm: f64,
    /// ∂cn/∂m = −sn ∂am/∂m.
    pub dcn_dm: f64,
    /// ∂dn/∂m = −(sn² + 2m sn cn ∂am/∂m)/(2 dn).
    pub ddn_dm: f64,
}

/// sn, cn, dn and their derivatives in u and m.
///
/// ∂am/∂m = (sn cn − dn ∫₀ᵘ cn²)/(2 m_c); the numerator is −m_c dn ∫₀ᵘ sd²
/// (differentiate sn cn/dn − ∫cn² and use dn² − m cn² = m_c), so
/// ∂am/∂m = −(dn/2) ∫₀ᵘ sd², with no cancellation as m → 1 and no division
/// by m_c. On the reduced argument ∫₀ʳ sd² = (sn³/3) R_D(cn², 1, dn²) and a
/// period 2K adds (2/3) R_D(0, 1, m_c). Then ∂sn/∂m = cn ∂am/∂m,
/// ∂cn/∂m = −sn ∂am/∂m, ∂dn/∂m = −(sn² + 2 m sn cn ∂am/∂m)/(2 dn).
#[inline]
pub(crate) fn derivatives(u: f64, m: f64, mc: f64) -> JacobiDerivatives {
    let nan = JacobiDerivatives {
        sn: f64::NAN,
        cn: f64::NAN,
        dn: f64::NAN,
        dsn_du: f64::NAN,
        dcn_du: f64::NAN,
        ddn_du: f64::NAN,
        dam_dm: f64::NAN,
        dsn_dm: f64::NAN,
        dcn_dm: f64::NAN,
        ddn_dm: f64::NAN,
    };
    if !matches!(regime(u, m, mc), Regime::Normal) {
        return nan;
    }
    let ctx = Ctx::new(m, mc);
    let red = reduce(u, ctx.k);
    let (sr, cr, dr) = sncndn_reduced(red.r, m, mc, ctx.k, ctx.kp, &ctx.co);
    let (s, c, d) = (red.parity * red.sign * sr, red.parity * cr, dr);
    let isd2_r = sr * sr * sr * rd(cr * cr, 1.0, dr * dr) / 3.0;
    let full = if red.n == 0.0 {
        0.0
    } else {
        rd(0.0, 1.0, mc) * (2.0 / 3.0)
    };
    let isd2 = madd(red.n, full, red.sign * isd2_r);
    let dam = -0.5 * d * isd2;
    JacobiDerivatives {
        sn: s,
        cn: c,
        dn: d,
        dsn_du: c * d,
        dcn_du: -s * d,
        ddn_du: -m * s * c,
        dam_dm: dam,
        dsn_dm: c * dam,
        dcn_dm: -s * dam,
        ddn_dm: -(s * s + 2.0 * m * s * c * dam) / (2.0 * d),
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact values (dn = 1 at m = 0, symmetries) are the point here
mod tests {
    use super::*;

    #[test]
    fn trig_limit_and_pythagoras() {
        for &u in &[0.0, 0.1, 0.7, 1.5, 3.0, -2.0, 10.0, 123.4] {
            let (s, c, d) = sn_cn_dn(u, 0.0, 1.0);
            assert!((s - f64::sin(u)).abs() < 4e-16 * (1.0 + u.abs()), "{u} {s}");
            assert!((c - f64::cos(u)).abs() < 4e-16 * (1.0 + u.abs()), "{u} {c}");
            assert_eq!(d, 1.0);
            for &m in &[0.3, 0.9, 0.999_999] {
                let (s, c, d) = sn_cn_dn(u, m, 1.0 - m);
                // sn² + cn² − 1 with one rounding (fma), so the check measures sn, cn.
                assert!(
                    s.mul_add(s, c.mul_add(c, -1.0)).abs() <= 2.0 * f64::EPSILON,
                    "{u} {m}"
                );
                assert!(
                    (m * s).mul_add(s, d.mul_add(d, -1.0)).abs() <= 2.0 * f64::EPSILON,
                    "{u} {m}"
                );
            }
        }
    }

    /// The regrouped series (free functions) and the cached coefficients
    /// (Parameter) are the same polynomial: sn(u₀)/u₀ − 1 agrees to a few
    /// roundings of the correction itself, and the full sn, cn, dn through the
    /// two paths agree to 2 ulp.
    #[test]
    fn regrouped_series_equals_the_cached_coefficients() {
        for i in 0..=40 {
            let m = f64::from(i) / 40.0;
            let co = SeriesCoeffs::new(m, 1.0 - m);
            let c = co.s.expect("SeriesCoeffs::new caches");
            for j in 1..=50 {
                let u0 = SERIES_MAX * f64::from(j) / 50.0;
                let u2 = u0 * u0;
                let a = series_xy(u2, m);
                let b = u2 * estrin10(&c, u2);
                assert!(
                    (a - b).abs() <= 8.0 * f64::EPSILON * a.abs(),
                    "{m} {u0}: {a} {b}"
                );
            }
            if m < 1.0 {
                let par = crate::Parameter::from_m(m).expect("m in [0, 1)");
                for &u in &[0.05, 0.3, 0.9, 1.7, 3.3, -7.9] {
                    let (s0, c0, d0) = par.sn_cn_dn(u);
                    let (s1, c1, d1) = sn_cn_dn(u, m, 1.0 - m);
                    for (x, y) in [(s0, s1), (c0, c1), (d0, d1)] {
                        assert!(
                            (x - y).abs() <= 2.0 * f64::EPSILON * x.abs(),
                            "{m} {u}: {x} {y}"
                        );
                    }
                }
            }
        }
    }

    /// The free functions skip K for |u|(1 + k′) ≤ π/2; there they return
    /// exactly what the reducing path returns (up to the sign of a zero).
    #[test]
    fn small_argument_shortcut_equals_the_reducing_path() {
        for i in 0..=50 {
            let m = 0.999 * f64::from(i) / 50.0;
            let mc = 1.0 - m;
            let ctx = Ctx::new(m, mc);
            let e = e_from(m, mc);
            let lim = std::f64::consts::FRAC_PI_2 / (1.0 + mc.sqrt());
            for j in -20i32..=20 {
                let u = lim * f64::from(j) / 20.0;
                assert!(small_u_ctx(u, m, mc).is_some() || j.abs() == 20, "{m} {u}");
                let (s, c, d, _) = ctx.eval(u);
                assert_eq!(sn_cn_dn(u, m, mc), (s, c, d), "{m} {u}");
                assert_eq!(am(u, m, mc), ctx.am(u), "{m} {u}");
                assert_eq!(epsilon(u, m, mc), ctx.epsilon(u, e), "{m} {u}");
            }
        }
    }

    #[test]
    fn all_at_once_equals_the_separate_functions() {
        for &m in &[0.0, 1e-9, 0.3, 0.9, 0.999_999, 1.0 - 1e-14] {
            let ctx = Ctx::new(m, 1.0 - m);
            for &u in &[0.0, 0.1, 0.7, 1.5, 3.0, -2.0, 10.0, -37.5, 123.4] {
                let (s, c, d, a, i2) = ctx.all(u);
                let (s1, c1, d1, _) = ctx.eval(u);
                assert_eq!((s, c, d), (s1, c1, d1), "{u} {m}");
                assert_eq!(a, ctx.am(u), "{u} {m}");
                assert_eq!(i2, ctx.sn2_integral(u), "{u} {m}");
            }
        }
    }
}
