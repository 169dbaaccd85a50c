//! The exponential map Exp(λ, t) in closed form (`docs/math/engel.md#the-exponential-map`), its Jacobian,
//! the pendulum state and the classification of covectors.
//!
//! ## Evaluation strategy
//! * α < 0 is reduced to α > 0 by the inversion ψ:
//!   Exp(θ, c, α, t) = ψ(Exp(θ − π, c, −α, t)).
//! * **C1 / C3** (oscillation, separatrix), when σt ≥ [`prec::CLOSED_FORM_MIN_SIGMA_T`]:
//!   the σ-free functions X, Y, Z, V (`docs/math/engel.md#the-exponential-map`) with u = u₀ + σt, written so that
//!   no 1/k² appears: with ∫₀ᵘ sn² = S(u) and m S(u) = u − E(u),
//!   2m I(u) = (2/3)(m u + (1 − 2m) m S(u)) + (4/3) m sn cn dn. m_c comes
//!   from the pendulum state as cos²(θ/2) − c²/(4α) (never 1 − k²), and the
//!   separatrix is the m_c = 0 case of the same formulas (sn → tanh,
//!   E(u) → tanh u) through hitch-elliptic's `_mc` entry points.
//! * **C2** (rotation), when σt ≥ the same bound and k ≥ [`prec::CLOSED_FORM_MIN_K_ROT`]:
//!   the same formulas in w = w₀ + σt/k.
//! * **C6** (α = 0) with |ct| ≥ [`prec::CLOSED_FORM_MIN_CT`]: trigonometric closed form.
//! * **C4, C5, C7**: straight lines (−t sin θ, t cos θ, 0, (t³/6) cos θ).
//! * **Everything else** — short arcs (σt small: C1 near a segment, C2 with
//!   small k near the circles C6, C6 with small ct): the exact Taylor series
//!   in t of the solution of the full system (θ, c, x, y, z, v), computed by
//!   the recurrences for sin θ(t), cos θ(t) and the Cauchy products to order
//!   [`prec::TAYLOR_ORDER`], on sub-steps with σh ≤ 1/4 and
//!   max|c| h ≤ 1.2, composed exactly by the group law
//!   (Exp(λ, s + h) = Exp(λ, s) · Exp(λ_s, h), the phase shift of
//!   `docs/math/engel.md#symmetries-and-dilations`). This is where the
//!   naive closed forms cancel catastrophically (`docs/math/engel.md#short-arcs`); the series has no cancellation and a tail
//!   below 1e-19. It is a series, not a step-size-controlled ODE integrator:
//!   its error is fixed by the order and the step bounds above.
//!
//! Derivatives with respect to (θ, c, α) are carried by forward-mode dual
//! numbers through every branch (the m-derivatives of sn, cn, dn from
//! `hitch_elliptic::jacobi_derivatives_mc`, ∂E(u|m)/∂m = dn ∂am/∂m − S(u)/2,
//! ∂u₀ from am(u₀|m) = φ₀ by the implicit function theorem); ∂/∂t is the
//! velocity u₁X₁ + u₂X₂.

use crate::EngelError;
use crate::covector::{Covector, controls, wrap};
use crate::dual::D;
use crate::group::{Point, product_d, velocity};
use crate::prec;
use hitch_elliptic::{Parameter, ellip_f_mc, jacobi_derivatives_mc};
use std::f64::consts::PI;

/// The class of a covector λ = (θ, c, α) on the cylinder H = ½ (`docs/math/engel.md#classes`),
/// i.e. the motion of the pendulum θ'' = −α sin θ, E = c²/2 − α cos θ.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Class {
    /// C1: α ≠ 0, −|α| < E < |α| — oscillation; modulus k² = (E + |α|)/(2|α|).
    C1,
    /// C2: α ≠ 0, E > |α| — rotation; k² = 2|α|/(E + |α|).
    C2,
    /// C3: α ≠ 0, E = |α|, c ≠ 0 — the separatrix (k = 1).
    C3,
    /// C4: α ≠ 0, E = −|α| — stable equilibrium (a straight line, k = 0).
    C4,
    /// C5: α ≠ 0, E = |α|, c = 0 — unstable equilibrium (a straight line).
    C5,
    /// C6: α = 0, c ≠ 0 — uniform rotation θ = θ₀ + ct (circles).
    C6,
    /// C7: α = 0, c = 0 — rest (a straight line).
    C7,
}

impl Class {
    /// "C1" … "C7".
    pub fn name(self) -> &'static str {
        match self {
            Class::C1 => "C1",
            Class::C2 => "C2",
            Class::C3 => "C3",
            Class::C4 => "C4",
            Class::C5 => "C5",
            Class::C6 => "C6",
            Class::C7 => "C7",
        }
    }
}

/// Elliptic data of a covector with α > 0 (θ already shifted by π if α < 0).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Split {
    /// sin²(θ/2) + c²/(4α) (= k² in C1, 1/k² in C2).
    pub m1: f64,
    /// cos²(θ/2) − c²/(4α) (= m_c in C1, −m_c/k² in C2), without cancellation.
    pub mc1: f64,
}

pub(crate) fn split(theta: f64, c: f64, a: f64) -> Split {
    let (sh, ch) = (0.5 * wrap(theta)).sin_cos();
    let q = c * c / (4.0 * a);
    Split {
        m1: sh.mul_add(sh, q),
        mc1: ch.mul_add(ch, -q),
    }
}

/// The class of λ, and the modulus k and complementary parameter m_c where
/// they exist (C1, C2; C3 has k = 1, m_c = 0; C4 has k = 0).
pub fn classify(lambda: Covector) -> (Class, Option<(f64, f64)>) {
    let Covector { theta, c, alpha } = lambda;
    if alpha == 0.0 {
        return (if c == 0.0 { Class::C7 } else { Class::C6 }, None);
    }
    let a = alpha.abs();
    let th = if alpha > 0.0 { theta } else { theta - PI };
    let s = split(th, c, a);
    if s.m1 == 0.0 {
        return (Class::C4, Some((0.0, 1.0)));
    }
    if c == 0.0 && s.mc1.abs() <= f64::EPSILON * f64::EPSILON {
        return (Class::C5, None);
    }
    if s.mc1 > 0.0 {
        (Class::C1, Some((s.m1.sqrt(), s.mc1)))
    } else if s.mc1 < 0.0 {
        (Class::C2, Some(((1.0 / s.m1).sqrt(), -s.mc1 / s.m1)))
    } else {
        (Class::C3, Some((1.0, 0.0)))
    }
}

// ---------------------------------------------------------------------------
// Dual-number elliptic functions.

/// sn, cn, dn, E(u), m S(u) at a dual argument u and dual parameter m.
struct Ell {
    sn: D,
    cn: D,
    dn: D,
    eps: D,
    ms: D,
}

fn ell(par: &Parameter, u: D, m: D) -> Ell {
    let mc = par.mc();
    // The m-derivatives need m_c > 0; on the separatrix use the limit from
    // inside (K(m_c = 1e-290) ≈ 335, so sn = tanh to rounding for |u| ≪ 335).
    let j = jacobi_derivatives_mc(u.v, mc.max(prec::MC_FLOOR));
    let (s, c, d) = if mc == 0.0 {
        par.sn_cn_dn(u.v)
    } else {
        (j.sn, j.cn, j.dn)
    };
    let sint = par.sn2_integral(u.v);
    let e = par.epsilon(u.v);
    let mv = m.v;
    let dam = if j.dam_dm.is_finite() { j.dam_dm } else { 0.0 };
    Ell {
        sn: D::lift2(s, u, c * d, m, fin(j.dsn_dm)),
        cn: D::lift2(c, u, -s * d, m, fin(j.dcn_dm)),
        dn: D::lift2(d, u, -mv * s * c, m, fin(j.ddn_dm)),
        eps: D::lift2(e, u, d * d, m, d * dam - 0.5 * sint),
        ms: D::lift2(mv * sint, u, mv * s * s, m, 0.5 * sint - d * dam),
    }
}

fn fin(x: f64) -> f64 {
    if x.is_finite() { x } else { 0.0 }
}

/// u₀ with am(u₀|m) = φ (dual through the implicit function theorem:
/// dn du₀ + ∂am/∂m dm = dφ).
fn phase(par: &Parameter, phi: D, m: D) -> D {
    let mc = par.mc();
    let u0 = ellip_f_mc(phi.v, mc);
    let j = jacobi_derivatives_mc(u0, mc.max(prec::MC_FLOOR));
    let dn = if mc == 0.0 { par.sn_cn_dn(u0).2 } else { j.dn };
    let dam = fin(j.dam_dm);
    D::lift2(u0, phi, 1.0 / dn, m, -dam / dn)
}

// ---------------------------------------------------------------------------
// Closed forms (α > 0).

fn closed_c1(th: D, c: D, al: D, t: f64) -> Option<[D; 4]> {
    let half = D {
        v: 0.5 * wrap(th.v),
        d: [0.5 * th.d[0], 0.5 * th.d[1], 0.5 * th.d[2]],
    };
    let (sh, ch) = half.sin_cos();
    let q = c * c / (al * 4.0);
    let m = sh * sh + q;
    let mcv = ch.v.mul_add(ch.v, -q.v);
    let par = Parameter::from_mc(mcv).ok()?;
    let sigma = al.sqrt();
    let k = m.sqrt();
    let amp = sh.atan2(c / (sigma * 2.0));
    let u0 = phase(&par, amp, m);
    let st = sigma * t;
    let u = u0 + st;
    let [x, y, z, v] = core_c1(&par, m, k, u0, u, st);
    Some([x / sigma, y / sigma, z / al, v / (al * sigma)])
}

/// The σ-free C1 functions X, Y, Z, V at u₀, u = u₀ + st.
fn core_c1(par: &Parameter, m: D, k: D, u0: D, u: D, st: D) -> [D; 4] {
    let a = ell(par, u0, m);
    let b = ell(par, u, m);
    let y = (b.eps - a.eps) * 2.0 - st;
    let x = k * (b.cn - a.cn) * 2.0;
    let snd = b.sn * b.dn;
    let snd0 = a.sn * a.dn;
    let z = k * ((snd - snd0) * 2.0 - (b.cn + a.cn) * y);
    let two_mi = |u: D, e: &Ell| -> D {
        (m * u + (D::cst(1.0) - m * 2.0) * e.ms) * (2.0 / 3.0)
            + m * e.sn * e.cn * e.dn * (4.0 / 3.0)
    };
    let v = two_mi(u, &b) - two_mi(u0, &a) - m * a.cn * (snd - snd0) * 4.0
        + m * a.cn * a.cn * y * 2.0
        + y * y * y / 6.0;
    [x, y, z, v]
}

fn closed_c2(th: D, c: D, al: D, t: f64) -> Option<[D; 4]> {
    let half = D {
        v: 0.5 * wrap(th.v),
        d: [0.5 * th.d[0], 0.5 * th.d[1], 0.5 * th.d[2]],
    };
    let (sh, ch) = half.sin_cos();
    let q = c * c / (al * 4.0);
    let m1 = sh * sh + q;
    let mc1 = ch * ch - q;
    let m = D::cst(1.0) / m1;
    let mcv = -ch.v.mul_add(ch.v, -q.v) / m1.v;
    let _ = mc1;
    let par = Parameter::from_mc(mcv).ok()?;
    let s = if c.v > 0.0 { 1.0 } else { -1.0 };
    let sigma = al.sqrt();
    let k = m.sqrt();
    let w0 = phase(&par, half * s, m);
    let dw = sigma * t / k;
    let w = w0 + dw;
    let mc = D::cst(1.0) - m;
    let mc = D { v: mcv, d: mc.d };
    let [x, y, z, v] = core_c2(&par, m, mc, k, w0, w, dw, s);
    Some([x / sigma, y / sigma, z / al, v / (al * sigma)])
}

/// The σ-free C2 functions at w₀, w = w₀ + dw, direction s.
#[allow(clippy::too_many_arguments)]
fn core_c2(par: &Parameter, m: D, mc: D, k: D, w0: D, w: D, dw: D, s: f64) -> [D; 4] {
    let a = ell(par, w0, m);
    let b = ell(par, w, m);
    let x = (b.dn - a.dn) * (2.0 * s) / k;
    let y = (b.eps - a.eps) * 2.0 / k - (D::cst(2.0) - m) * dw / k;
    let scn = b.sn * b.cn;
    let scn0 = a.sn * a.cn;
    let z = ((scn - scn0) * 2.0 - (b.dn + a.dn) * y / k) * s;
    let jf = |w: D, e: &Ell| -> D {
        mc * w * (-2.0 / 3.0)
            + (D::cst(2.0) - m) * e.eps / 3.0
            + m * e.sn * e.cn * e.dn * (2.0 / 3.0)
    };
    let v = (jf(w, &b) - jf(w0, &a) - m * a.dn * (scn - scn0) * 2.0 + k * a.dn * a.dn * y) * 2.0
        / (k * k * k)
        + y * y * y / 6.0;
    [x, y, z, v]
}

/// A family of the elliptic chart: C1, or C2 with direction s = ±1 (α > 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Fam {
    C1,
    C2(f64),
}

/// The σ = 1 end point (X, Y, Z, V) in the elliptic chart (ℓ = ln m_c, τ, p)
/// of `docs/math/engel.md#elliptic-coordinates` (C1: u₀ = τ − p, u = τ + p; C2: w₀ = τ − p, w = τ + p), with its
/// derivatives in (ℓ, τ, p). No pass through (θ, c): near the separatrix this
/// keeps the phase that the covector chart loses (e^{σt} sensitivity).
pub(crate) fn elliptic_end(fam: Fam, ell_mc: f64, tau: f64, p: f64) -> Option<(Point, [Point; 3])> {
    let mc = ell_mc.exp();
    let par = Parameter::from_mc(mc).ok()?;
    let m = D {
        v: 1.0 - mc,
        d: [-mc, 0.0, 0.0],
    };
    let mcd = D {
        v: mc,
        d: [mc, 0.0, 0.0],
    };
    let k = m.sqrt();
    let u0 = D {
        v: tau - p,
        d: [0.0, 1.0, -1.0],
    };
    let u = D {
        v: tau + p,
        d: [0.0, 1.0, 1.0],
    };
    let st = D {
        v: 2.0 * p,
        d: [0.0, 0.0, 2.0],
    };
    let r = match fam {
        Fam::C1 => core_c1(&par, m, k, u0, u, st),
        Fam::C2(s) => core_c2(&par, m, mcd, k, u0, u, st, s),
    };
    let q = [r[0].v, r[1].v, r[2].v, r[3].v];
    let mut jac = [[0.0; 4]; 3];
    for (j, col) in jac.iter_mut().enumerate() {
        for i in 0..4 {
            col[i] = r[i].d[j];
        }
    }
    if finite4(q) && jac.iter().all(|c| finite4(*c)) {
        Some((q, jac))
    } else {
        None
    }
}

/// The covector (σ = 1, α = 1) and the modulus of an elliptic-chart point:
/// C1: sin(θ/2) = k sn u₀, cos(θ/2) = dn u₀, c = 2k cn u₀;
/// C2: sin(θ/2) = s sn w₀, cos(θ/2) = cn w₀, c = 2s dn w₀ / k.
pub(crate) fn elliptic_covector(fam: Fam, mc: f64, u0: f64) -> Option<(f64, f64, f64)> {
    let par = Parameter::from_mc(mc).ok()?;
    let k = par.k();
    let (sn, cn, dn) = par.sn_cn_dn(u0);
    Some(match fam {
        Fam::C1 => (2.0 * (k * sn).atan2(dn), 2.0 * k * cn, k),
        Fam::C2(s) => (2.0 * (s * sn).atan2(cn), 2.0 * s * dn / k, k),
    })
}

// ---------------------------------------------------------------------------
// Taylor series of the full system.

/// One unit step of the scaled system (ĉ = c h, α̂ = α h²): returns the end
/// point of the unit-time arc and the scaled state (θ(1), ĉ(1)).
fn taylor_unit(th: D, c: D, al: D) -> ([D; 4], D, D) {
    const N: usize = prec::TAYLOR_ORDER;
    let z0 = D::cst(0.0);
    let mut tt = [z0; N + 1];
    let mut cc = [z0; N + 1];
    let mut xs = [z0; N + 1];
    let mut ys = [z0; N + 1];
    let mut zs = [z0; N + 1];
    let mut vs = [z0; N + 1];
    let mut ss = [z0; N + 1];
    let mut co = [z0; N + 1];
    let mut ww = [z0; N + 1];
    tt[0] = th;
    cc[0] = c;
    let (s0, c0) = th.sin_cos();
    ss[0] = s0;
    co[0] = c0;
    for n in 0..N {
        if n >= 1 {
            let mut a = z0;
            let mut b = z0;
            for j in 1..=n {
                let jt = tt[j] * (j as f64);
                a = a + jt * co[n - j];
                b = b + jt * ss[n - j];
            }
            ss[n] = a / (n as f64);
            co[n] = -b / (n as f64);
        }
        let r = 1.0 / ((n + 1) as f64);
        tt[n + 1] = cc[n] * r;
        cc[n + 1] = -(al * ss[n]) * r;
        xs[n + 1] = -ss[n] * r;
        ys[n + 1] = co[n] * r;
        let mut xc = z0;
        let mut w = z0;
        for j in 0..=n {
            xc = xc + xs[j] * co[n - j] + ys[j] * ss[n - j];
            w = w + xs[j] * xs[n - j] + ys[j] * ys[n - j];
        }
        ww[n] = w;
        let mut wc = z0;
        for j in 0..=n {
            wc = wc + ww[j] * co[n - j];
        }
        zs[n + 1] = xc * (0.5 * r);
        vs[n + 1] = wc * (0.5 * r);
    }
    let sum = |a: &[D; N + 1]| -> D {
        let mut s = z0;
        for i in (1..=N).rev() {
            s = s + a[i];
        }
        s
    };
    let th1 = th + sum(&tt);
    let c1 = c + sum(&cc);
    ([sum(&xs), sum(&ys), sum(&zs), sum(&vs)], th1, c1)
}

fn taylor(th: D, c: D, al: D, t: f64, max_steps: f64) -> Option<[D; 4]> {
    let rate = (c.v * c.v + 4.0 * al.v.abs()).sqrt();
    let sig = al.v.abs().sqrt();
    let n = (t * rate / prec::TAYLOR_MAX_CH)
        .max(t * sig / prec::TAYLOR_MAX_SIGMA_H)
        .max(1.0)
        .ceil();
    if !n.is_finite() || n > max_steps {
        return None;
    }
    let steps = n as usize;
    let h = t / n;
    let (mut th, mut c) = (th, c);
    let alh = al * (h * h);
    let mut q = [D::cst(0.0); 4];
    for _ in 0..steps {
        let (p, th1, c1) = taylor_unit(th, c * h, alh);
        let p = [p[0] * h, p[1] * h, p[2] * (h * h), p[3] * (h * h * h)];
        q = product_d(q, p);
        th = th1;
        c = c1 / h;
    }
    Some(q)
}

/// Exp over dual numbers (θ, c, α seeded by the caller), any t ≥ 0.
pub(crate) fn exp_d(th: D, c: D, al: D, t: f64) -> Option<[D; 4]> {
    exp_d_capped(th, c, al, t, prec::TAYLOR_MAX_STEPS)
}

/// [`exp_d`] with a cap on the sub-steps of the series branch.
pub(crate) fn exp_d_capped(th: D, c: D, al: D, t: f64, max_steps: f64) -> Option<[D; 4]> {
    if t == 0.0 {
        return Some([D::cst(0.0); 4]);
    }
    if al.v < 0.0 {
        let r = exp_d_capped(th - PI, c, -al, t, max_steps)?;
        return Some([-r[0], -r[1], r[2], -r[3]]);
    }
    if al.v > 0.0 && c.v != 0.0 {
        // (c = 0 includes the equilibria C4/C5, whose neighbourhood the
        // series handles without the 0/0 of the elliptic phase.)
        let sigma = al.v.sqrt();
        if sigma * t >= prec::CLOSED_FORM_MIN_SIGMA_T {
            let s = split(th.v, c.v, al.v);
            if s.m1 > 0.0 {
                if s.mc1 > 0.0 || (s.mc1 == 0.0 && c.v > 0.0) {
                    return closed_c1(th, c, al, t);
                }
                if s.mc1 == 0.0 && c.v < 0.0 {
                    // The separatrix with c < 0 is the ε₃ image of the one with c > 0:
                    // Exp(−θ, −c, α) = (−x, y, −z, v)(Exp(θ, c, α)).
                    let r = closed_c1(-th, -c, al, t)?;
                    return Some([-r[0], r[1], -r[2], r[3]]);
                }
                if s.mc1 < 0.0
                    && 1.0 / s.m1 >= prec::CLOSED_FORM_MIN_K_ROT.powi(2)
                    && sigma * t >= prec::CLOSED_FORM_MIN_SIGMA_T_ROT
                {
                    return closed_c2(th, c, al, t);
                }
            }
        }
    }
    taylor(th, c, al, t, max_steps)
}

fn check(lambda: Covector, t: f64) -> Result<(), EngelError> {
    if !(lambda.theta.is_finite() && lambda.c.is_finite() && lambda.alpha.is_finite()) {
        return Err(EngelError::NonFiniteCovector {
            theta: lambda.theta,
            c: lambda.c,
            alpha: lambda.alpha,
        });
    }
    if !(t.is_finite() && t >= 0.0) {
        return Err(EngelError::InvalidTime { t });
    }
    Ok(())
}

fn finite4(q: Point) -> bool {
    q.iter().all(|v| v.is_finite())
}

/// Exp(λ, t): the end point at time t ≥ 0 of the unit-speed normal geodesic
/// from 0 with initial covector λ = (θ, c, α), i.e. of
/// q' = u₁X₁ + u₂X₂, u = (−sin θ, cos θ), θ' = c, c' = −α sin θ.
///
/// Closed forms per class (see the module doc); dilation law
/// Exp(θ, c/r, α/r², r t) = δ_r Exp(θ, c, α, t).
///
/// Errors: non-finite λ or t, t < 0, or an arc so long that the series
/// branch would need more than 10⁵ sub-steps ([`EngelError::Evaluation`]).
pub fn exp_map(lambda: Covector, t: f64) -> Result<Point, EngelError> {
    check(lambda, t)?;
    let Covector { theta, c, alpha } = lambda;
    let (class, _) = classify(lambda);
    let q = match class {
        Class::C4 | Class::C5 | Class::C7 => {
            let (s, co) = theta.sin_cos();
            [-t * s, t * co, 0.0, t * t * t / 6.0 * co]
        }
        Class::C6 if (c * t).abs() >= prec::CLOSED_FORM_MIN_CT => c6(theta, c, t),
        _ => {
            let r = exp_d(D::cst(theta), D::cst(c), D::cst(alpha), t)
                .ok_or(EngelError::Evaluation { lambda, t })?;
            [r[0].v, r[1].v, r[2].v, r[3].v]
        }
    };
    if finite4(q) {
        Ok(q)
    } else {
        Err(EngelError::Evaluation { lambda, t })
    }
}

fn c6(theta: f64, c: f64, t: f64) -> Point {
    let ct = c * t;
    let (s0, c0) = theta.sin_cos();
    let (s1, c1) = (theta + ct).sin_cos();
    let s2 = (theta + 2.0 * ct).sin();
    [
        (c1 - c0) / c,
        (s1 - s0) / c,
        (ct - ct.sin()) / (2.0 * c * c),
        ((s1 - s0) / c - (s2 - s0) / (4.0 * c) - 0.5 * t * c0) / (c * c),
    ]
}

/// Exp(λ, t) with its Jacobian: `jac[j]` is the column ∂Exp/∂(θ, c, α, t)_j.
/// The first three columns by forward-mode dual numbers through the closed
/// forms (or the series), the last one is the velocity u₁X₁ + u₂X₂ at the
/// end point.
pub fn exp_map_jacobian(lambda: Covector, t: f64) -> Result<(Point, [Point; 4]), EngelError> {
    check(lambda, t)?;
    let r = exp_d(
        D::var(lambda.theta, 0),
        D::var(lambda.c, 1),
        D::var(lambda.alpha, 2),
        t,
    )
    .ok_or(EngelError::Evaluation { lambda, t })?;
    let q = [r[0].v, r[1].v, r[2].v, r[3].v];
    let (u1, u2) = controls(lambda, t);
    let mut jac = [[0.0; 4]; 4];
    for (j, col) in jac.iter_mut().take(3).enumerate() {
        for i in 0..4 {
            col[i] = r[i].d[j];
        }
    }
    jac[3] = velocity(q, u1, u2);
    if finite4(q) && jac.iter().all(|c| finite4(*c)) {
        Ok((q, jac))
    } else {
        Err(EngelError::Evaluation { lambda, t })
    }
}

/// The unit-time map G(θ, ĉ, α̂) = Exp(θ, ĉ, α̂, 1) with its 4×3 Jacobian
/// (columns θ, ĉ, α̂). Exp(θ, c, α, t) = δ_t G(θ, ct, αt²).
pub(crate) fn unit_map(th: f64, c: f64, al: f64) -> Option<(Point, [Point; 3])> {
    // The solver's iterates never need long series arcs inside the optimal
    // domain (there |ĉ| ≲ 2π where the series branch is used); capping the
    // sub-steps keeps a wandering iterate from costing milliseconds.
    let r = exp_d_capped(
        D::var(th, 0),
        D::var(c, 1),
        D::var(al, 2),
        1.0,
        prec::TAYLOR_SOLVER_MAX_STEPS,
    )?;
    let q = [r[0].v, r[1].v, r[2].v, r[3].v];
    let mut jac = [[0.0; 4]; 3];
    for (j, col) in jac.iter_mut().enumerate() {
        for i in 0..4 {
            col[i] = r[i].d[j];
        }
    }
    if finite4(q) && jac.iter().all(|c| finite4(*c)) {
        Some((q, jac))
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cv(t: f64, c: f64, a: f64) -> Covector {
        Covector::new(t, c, a)
    }

    /// Closed form and series agree where both are valid.
    #[test]
    fn closed_form_meets_series() {
        for &(th, c, a, t) in &[
            (0.3, 0.8, 1.0, 0.9),
            (-1.1, 0.4, 0.6, 1.3),
            (2.5, -3.0, 1.0, 1.0),
            (0.7, 2.2, 0.5, 0.8),
            (1.0, 1.0, -0.8, 1.1),
        ] {
            let l = cv(th, c, a);
            let cf = exp_d(D::cst(th), D::cst(c), D::cst(a), t).unwrap();
            let se = taylor(D::cst(th), D::cst(c), D::cst(a.abs()), t, 1e5).unwrap();
            let se = if a < 0.0 {
                let r = taylor(D::cst(th - PI), D::cst(c), D::cst(-a), t, 1e5).unwrap();
                [-r[0], -r[1], r[2], -r[3]]
            } else {
                se
            };
            for i in 0..4 {
                assert!(
                    (cf[i].v - se[i].v).abs() < 1e-13,
                    "{l:?} {i}: {} {}",
                    cf[i].v,
                    se[i].v
                );
                for j in 0..3 {
                    assert!(
                        (cf[i].d[j] - se[i].d[j]).abs() < 1e-10,
                        "{l:?} d{i}/d{j}: {} {}",
                        cf[i].d[j],
                        se[i].d[j]
                    );
                }
            }
        }
    }

    #[test]
    fn classes() {
        assert_eq!(classify(cv(0.0, 0.0, 1.0)).0, Class::C4);
        assert_eq!(classify(cv(PI, 0.0, 1.0)).0, Class::C5);
        assert_eq!(classify(cv(0.0, 2.0, 1.0)).0, Class::C3);
        assert_eq!(classify(cv(0.0, 1.0, 1.0)).0, Class::C1);
        assert_eq!(classify(cv(0.0, 3.0, 1.0)).0, Class::C2);
        assert_eq!(classify(cv(0.0, 3.0, 0.0)).0, Class::C6);
        assert_eq!(classify(cv(0.0, 0.0, 0.0)).0, Class::C7);
        assert_eq!(classify(cv(PI, 0.0, -1.0)).0, Class::C4);
    }
}
