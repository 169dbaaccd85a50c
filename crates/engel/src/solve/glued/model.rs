//! The glued model itself: the renormalized half-solitons A, B, the end
//! point P(s₁, s₂, G) = A(s₁)·L(G)·B(s₂) with its Jacobian, the link to the
//! elliptic chart, and the evaluation of a glued arc along its length
//! (`docs/math/engel.md#the-glued-chart`; module docs of `super`).

use super::super::normal::W;
use crate::dual::D;
use crate::exp::Fam;
use crate::group::{Point, inverse, product, product_d};
use hitch_elliptic::ellip_k_mc;

/// A sign class of the glued chart.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(in crate::solve) struct Glue {
    /// +1 when the first soliton has c > 0 (θ increasing), −1 otherwise.
    pub(in crate::solve) first: f64,
    /// The second soliton turns the same way (C2) instead of back (C1).
    pub(in crate::solve) same: bool,
}

/// The four sign classes.
pub(in crate::solve) const GLUES: [Glue; 4] = [
    Glue {
        first: 1.0,
        same: false,
    },
    Glue {
        first: -1.0,
        same: false,
    },
    Glue {
        first: 1.0,
        same: true,
    },
    Glue {
        first: -1.0,
        same: true,
    },
];

fn tanh_sech(s: D) -> (D, D) {
    let t = s.v.tanh();
    let h = 1.0 / s.v.cosh();
    (s.chain(t, h * h), s.chain(h, -h * t))
}

/// A(s) of the module docs.
fn half_a(s: D) -> [D; 4] {
    let (t, h) = tanh_sech(s);
    let s2 = s * s;
    let v = s2 * s / 6.0 + s2 + s * 2.0 + 2.0 - t * s2 - t * s * 4.0 - t * (14.0 / 3.0)
        + t * t * s * 2.0
        + t * t * 4.0
        - t * t * t * (4.0 / 3.0)
        + h * h * s * 2.0
        + h * h * 4.0
        - h * h * t * (4.0 / 3.0);
    [h * -2.0, s + 2.0 - t * 2.0, -(s + 2.0) * h, v]
}

/// B(s) of the module docs; `same` = C2 (the same swing), else the mirror.
fn half_b(s: D, same: bool) -> [D; 4] {
    let (t, h) = tanh_sech(s);
    let sg = if same { 1.0 } else { -1.0 };
    let s2 = s * s;
    let v = -(s2 * s) / 6.0 + s2 - s * 2.0 + 2.0 + t * s2 - t * s * 4.0 + t * (14.0 / 3.0)
        - t * t * s * 2.0
        + t * t * 4.0
        + t * t * t * (4.0 / 3.0)
        + h * h * t * (4.0 / 3.0);
    [h * (2.0 * sg), t * 2.0 - s + 2.0, (s - 2.0) * h * sg, v]
}

/// The σ = 1 end point P(s₁, s₂, G) of the module docs with its partials
/// in (s₁, s₂, G).
pub(in crate::solve) fn glued_end(
    g: Glue,
    s1: f64,
    s2: f64,
    gap: f64,
) -> Option<(Point, [Point; 3])> {
    let a = half_a(D::var(s1, 0));
    let b = half_b(D::var(s2, 1), g.same);
    let gd = D::var(gap, 2);
    let line = [D::cst(0.0), -gd, D::cst(0.0), -(gd * gd * gd) / 6.0];
    let mut p = product_d(product_d(a, line), b);
    if g.first < 0.0 {
        p = [-p[0], p[1], -p[2], p[3]];
    }
    let q = [p[0].v, p[1].v, p[2].v, p[3].v];
    let mut jac = [[0.0; 4]; 3];
    for (j, col) in jac.iter_mut().enumerate() {
        for i in 0..4 {
            col[i] = p[i].d[j];
        }
    }
    (q.iter().all(|v| v.is_finite()) && jac.iter().flatten().all(|v| v.is_finite()))
        .then_some((q, jac))
}

/// ln m_c with 2K(m_c) = G (C1) or 2kK(m_c) = G (C2), by the fixed-point
/// Newton iteration L ← L + (2K(e^L) − G) (d(2K)/dL → −1 as m_c → 0),
/// from L = ln 16 − G. `None` when m_c would underflow or the iteration
/// does not settle.
pub(in crate::solve) fn ln_mc_of_gap(same: bool, gap: f64) -> Option<f64> {
    let mut l = 16f64.ln() - gap;
    if !(l < -1.0 && l > -700.0) {
        return None;
    }
    for _ in 0..40 {
        let mc = l.exp();
        let k = (-l.exp_m1()).sqrt();
        let two_k = 2.0 * ellip_k_mc(mc) * if same { k } else { 1.0 };
        let f = two_k - gap;
        l += f;
        if !(l < 0.0 && l.is_finite()) {
            return None;
        }
        if f.abs() <= 1e-15 * gap {
            return Some(l);
        }
    }
    None
}

/// The elliptic-chart point (family, (ln m_c, τ, p, ln σ)) of a glued
/// point (s₁, s₂, G, ln σ) (module docs).
pub(in crate::solve) fn glued_to_e(g: Glue, x: &W) -> Option<(Fam, W)> {
    let [s1, s2, gap, ls] = *x;
    let l = ln_mc_of_gap(g.same, gap)?;
    let mc = l.exp();
    let kk = ellip_k_mc(mc);
    let (fam, u0, u1) = if g.same {
        let k = (-l.exp_m1()).sqrt();
        (Fam::C2(g.first), s1 / k, 2.0 * kk + s2 / k)
    } else if g.first > 0.0 {
        (Fam::C1, s1, 2.0 * kk + s2)
    } else {
        (Fam::C1, s1 - 2.0 * kk, s2)
    };
    let (tau, p) = (0.5 * (u0 + u1), 0.5 * (u1 - u0));
    (p > 0.0).then_some((fam, [l, tau, p, ls]))
}

/// Sep(a → b): the separatrix end point (σ = 1, first soliton c > 0) from
/// phase a to phase b, from the origin (the k = 1 C1 closed form).
fn sep(a: f64, b: f64) -> Point {
    let (ta, ha) = (a.tanh(), 1.0 / a.cosh());
    let (tb, hb) = (b.tanh(), 1.0 / b.cosh());
    let y = 2.0 * (tb - ta) - (b - a);
    let x = 2.0 * (hb - ha);
    let z = 2.0 * (tb * hb - ta * ha) - (hb + ha) * y;
    let tmi = |t: f64, h: f64| (2.0 / 3.0) * t + (4.0 / 3.0) * t * h * h;
    let v = tmi(tb, hb) - tmi(ta, ha) - 4.0 * ha * (tb * hb - ta * ha)
        + 2.0 * ha * ha * y
        + y * y * y / 6.0;
    [x, y, z, v]
}

fn eps3(p: Point) -> Point {
    [-p[0], p[1], -p[2], p[3]]
}

/// The phase of the glued arc at the fraction f of its length: the time
/// from the first soliton's centre φ = s₁ + f (G − s₁ + s₂) (σ = 1).
pub(in crate::solve) fn phase_at(x: &W, f: f64) -> f64 {
    let [s1, s2, gap, _] = *x;
    s1 + f * (gap - s1 + s2)
}

/// The pendulum state (θ, c/σ) of a glued arc at the fraction f of its
/// length: the soliton whose centre is nearer (the other one's tail is
/// below e^{−G/2} there).
pub(in crate::solve) fn glued_state_at(g: Glue, x: &W, f: f64) -> (f64, f64) {
    let phi = phase_at(x, f);
    let sol = |s: f64| (2.0 * s.tanh().atan2(1.0 / s.cosh()), 2.0 / s.cosh());
    let (th, c) = if phi <= 0.5 * x[2] {
        sol(phi)
    } else {
        let (t2, c2) = sol(phi - x[2]);
        if g.same { (t2, c2) } else { (-t2, -c2) }
    };
    (g.first * th, g.first * c)
}

/// The point of a glued arc at the fraction f of its length in the
/// normalized α > 0 frame: Sep(s₁ → φ) in the first half, P·Sep₂(φ − G →
/// s₂)⁻¹ in the second (Sep₂ = ε₃ Sep for the swing back), ε₃ for a first
/// soliton with c < 0, then δ_{1/σ}.
pub(in crate::solve) fn glued_point_at(g: Glue, x: &W, f: f64) -> Option<Point> {
    let [s1, s2, gap, ls] = *x;
    let phi = phase_at(x, f);
    let p = if phi <= 0.5 * gap {
        sep(s1, phi)
    } else {
        let (pt, _) = glued_end(
            Glue {
                first: 1.0,
                same: g.same,
            },
            s1,
            s2,
            gap,
        )?;
        let tail = sep(phi - gap, s2);
        let tail = if g.same { tail } else { eps3(tail) };
        product(pt, inverse(tail))
    };
    let p = if g.first < 0.0 { eps3(p) } else { p };
    let s = (-ls).exp();
    let q = [p[0] * s, p[1] * s, p[2] * s * s, p[3] * s * s * s];
    q.iter().all(|v| v.is_finite()).then_some(q)
}

/// t/t_cut of a glued arc in the separatrix limit of the cut time: with
/// K = G/2 (C1; G/(2k) in C2, k = 1 to rounding here) and
/// p = (G + s₂ − s₁)/2, C1 has p₁ = K + ξ, tanh ξ = 1/(K + ξ − 2) (the
/// root of f_z = sn dn − (2E(p) − p) cn near K as m_c → 0, from
/// sn(K + ξ) = cd ξ, cn(K + ξ) = −k′ sd ξ; unit test against
/// [`crate::cut::p1_of_mc`]), C2 has p₁ = K.
pub(in crate::solve) fn glued_ratio(g: Glue, x: &W) -> f64 {
    let [s1, s2, gap, _] = *x;
    let kk = 0.5 * gap;
    let p = 0.5 * (gap + s2 - s1);
    if g.same {
        return p / kk;
    }
    let mut xi = 0.0_f64;
    for _ in 0..60 {
        let r = 1.0 / (kk + xi - 2.0);
        if r.is_nan() || r.abs() >= 1.0 {
            return f64::INFINITY;
        }
        xi = r.atanh();
    }
    p / (kk + xi)
}

/// The normalized length (G − s₁ + s₂)/σ of a glued point.
pub(in crate::solve) fn glued_length(x: &W) -> f64 {
    (x[2] - x[0] + x[1]) * (-x[3]).exp()
}
