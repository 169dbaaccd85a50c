//! The glued chart: arcs next to the separatrix as two half-solitons and a
//! straight run (targets next to the abnormal lines that are not made by
//! Exp; notes `near-line.md` §4).
//!
//! ## The model (α > 0, σ = 1)
//! The separatrix motion centred at phase 0 is sin(θ/2) = tanh s,
//! cos(θ/2) = sech s, c = 2 sech s: a swing through θ = 0 from the unstable
//! equilibrium θ = ±π, where the velocity is (0, −1), the line
//! L(t) = (0, −t, 0, −t³/6) (a one-parameter subgroup,
//! L(a)·L(b) = L(a + b)). Its end point from phase a to phase b, from the
//! origin, is the k = 1 case of the C1 closed form (sn = tanh,
//! cn = dn = sech, E(u) = tanh u). The **renormalized half-solitons**
//!
//!   A(s) = lim_{S→∞} Sep(s → S)·L(−S),   B(s) = lim_{S→∞} L(−S)·Sep(−S → s)
//!
//! are closed forms in T = tanh s, H = sech s (derived symbolically from the
//! group law; the terms in S cancel exactly):
//!
//! * A(s) = (−2H, s + 2 − 2T, −(s + 2)H, V_A) with
//!   V_A = s³/6 + s² + 2s + 2 − T s² − 4T s − 14T/3 + 2T² s + 4T² −
//!   4T³/3 + 2H² s + 4H² − 4H²T/3,
//! * B(s) = (∓2H, 2T − s + 2, ∓(s − 2)H, V_B) with
//!   V_B = −s³/6 + s² − 2s + 2 + T s² − 4T s + 14T/3 − 2T² s + 4T² +
//!   4T³/3 + 4H²T/3; the upper sign for the swing back (C1: the second
//!   soliton is the ε₃ mirror θ ↦ −θ of the first), the lower one for the
//!   same swing (C2, a rotation).
//!
//! A geodesic that starts at phase s₁ of a first soliton, whose second
//! soliton is centred G later (in σ-time), and ends at phase s₂ of it, has
//! the end point
//!
//!   P(s₁, s₂, G) = A(s₁)·L(G)·B(s₂)    (σ = 1; δ_{1/σ} for other σ),
//!
//! exactly in the limit G → ∞, with an error O(G² e^{−G}) for finite G
//! (the two exponential tails superpose linearly, so the first-order
//! interaction is already in the product; what is left is second order).
//! Each factor is evaluated relative to its own soliton centre, so nothing
//! is amplified by e^{σℓ}: the chart is well conditioned where the
//! covector, midpoint and elliptic charts are not (m_c = O(e^{−G}) below
//! 1e-16). ε₃ applied to P gives the first soliton with c < 0.
//!
//! ## Link to the elliptic chart
//! C1: the solitons are at u = 0 and u = 2K (σ-time 2K apart), so
//! G = 2K(m_c), u₀ = s₁, u₁ = 2K + s₂ (first soliton c > 0; with c < 0:
//! u₀ = s₁ − 2K, u₁ = s₂), τ = (u₀ + u₁)/2, p = (u₁ − u₀)/2. C2 (direction
//! s = sign of the first soliton's c): w = w₀ + σt/k, G = 2kK(m_c),
//! w₀ = s₁/k, w₁ = 2K + s₂/k. The glued answer is converted there,
//! polished by Newton on the exact end point and certified by
//! p ≤ p₁(m_c) (C1) or p ≤ K (C2) — the cut time — in that chart
//! (`finish_arc`).
//!
//! ## The search
//! For each of the four sign classes (first soliton c ≷ 0; second one
//! mirrored (C1) or not (C2)) a grid over (s₁, s₂) eliminates σ by the x
//! equation (P_x does not depend on G) and G by the y equation (linear in
//! G); the weighted (z, v) mismatch ranks the grid points, the best ones
//! start a damped, column-scaled Newton in (s₁, s₂, G, ln σ). Every
//! converged point is converted, polished and certified; the shortest
//! certified one is returned. The grid is also an independent brute force
//! within the family (unit test `glued_brute_force`).

use super::{W, finish_arc, norm_inf, scaled_newton_step};
use crate::dual::D;
use crate::exp::Fam;
use crate::group::{Point, product_d};
use hitch_elliptic::ellip_k_mc;

/// A sign class of the glued chart.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Glue {
    /// +1 when the first soliton has c > 0 (θ increasing), −1 otherwise.
    pub first: f64,
    /// The second soliton turns the same way (C2) instead of back (C1).
    pub same: bool,
}

/// The four sign classes.
pub(super) const GLUES: [Glue; 4] = [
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
pub(super) fn glued_end(g: Glue, s1: f64, s2: f64, gap: f64) -> Option<(Point, [Point; 3])> {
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

/// Residual of the glued chart in (s₁, s₂, G, ln σ) against q, rows
/// weighted by `rw`: r_i = rw_i (P_i σ^{−w_i} − q_i).
fn gresidual(g: Glue, x: &W, q: Point, rw: [f64; 4]) -> Option<(Point, [Point; 4])> {
    let (p, j) = glued_end(g, x[0], x[1], x[2])?;
    let s = (-x[3]).exp();
    let sc = [s, s, s * s, s * s * s];
    let mut r = [0.0; 4];
    let mut jac = [[0.0; 4]; 4];
    for i in 0..4 {
        r[i] = rw[i] * (p[i] * sc[i] - q[i]);
        for k in 0..3 {
            jac[k][i] = rw[i] * j[k][i] * sc[i];
        }
        jac[3][i] = -rw[i] * super::WEIGHTS[i] * p[i] * sc[i];
    }
    Some((r, jac))
}

/// Damped Newton in the glued chart (column-scaled LU on J itself);
/// returns the point and its unweighted residual.
fn gnewton(g: Glue, x0: W, q: Point, rw: [f64; 4], max_it: usize) -> Option<(W, f64)> {
    let mut x = x0;
    let (mut r, mut j) = gresidual(g, &x, q, rw)?;
    let mut cost = norm_inf(&r);
    for _ in 0..max_it {
        let Some(d) = scaled_newton_step(&j, &r) else {
            break;
        };
        let mut moved = false;
        let mut h = 1.0;
        for _ in 0..10 {
            let nx: W = std::array::from_fn(|i| x[i] + h * d[i]);
            if nx[2] > 0.0
                && let Some((nr, nj)) = gresidual(g, &nx, q, rw)
                && norm_inf(&nr) < cost
            {
                (x, r, j, cost) = (nx, nr, nj, norm_inf(&nr));
                moved = true;
                break;
            }
            h *= 0.5;
        }
        if !moved {
            break;
        }
    }
    let un = (0..4).fold(0.0_f64, |m, i| m.max((r[i] / rw[i]).abs()));
    Some((x, un))
}

/// ln m_c with 2K(m_c) = G (C1) or 2kK(m_c) = G (C2), by the fixed-point
/// Newton iteration L ← L + (2K(e^L) − G) (d(2K)/dL → −1 as m_c → 0),
/// from L = ln 16 − G. `None` when m_c would underflow or the iteration
/// does not settle.
pub(super) fn ln_mc_of_gap(same: bool, gap: f64) -> Option<f64> {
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
pub(super) fn glued_to_e(g: Glue, x: &W) -> Option<(Fam, W)> {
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

/// At fixed ln σ, Newton in (s₁, s₂, G) on the x, y, z rows (exact
/// equations of the chart); returns the point and the v mismatch
/// P_v σ^{−3} − q_v, or `None` if the 3 × 3 Newton does not converge.
fn fixed_sigma(g: Glue, x0: W, q: Point) -> Option<(W, f64)> {
    use nalgebra::{Matrix3, Vector3};
    let mut x = x0;
    for it in 0..25 {
        let (r, j) = gresidual(g, &x, q, [1.0; 4])?;
        let n = r[0].abs().max(r[1].abs()).max(r[2].abs());
        if n <= 1e-14 {
            return Some((x, r[3]));
        }
        if it == 24 || !n.is_finite() {
            return None;
        }
        let mut cs = [1.0; 3];
        for (k, c) in cs.iter_mut().enumerate() {
            let m = j[k][0].abs().max(j[k][1].abs()).max(j[k][2].abs());
            if m > 0.0 && m.is_finite() {
                *c = 1.0 / m;
            }
        }
        let jm = Matrix3::from_fn(|i, k| j[k][i] * cs[k]);
        let d = jm.lu().solve(&Vector3::new(-r[0], -r[1], -r[2]))?;
        // Damp large phase steps (sech is flat far out).
        let mut st = [d[0] * cs[0], d[1] * cs[1], d[2] * cs[2]];
        let big = st[0].abs().max(st[1].abs());
        if big > 1.0 {
            st = [st[0] / big, st[1] / big, st[2] / big];
        }
        x = [x[0] + st[0], x[1] + st[1], x[2] + st[2], x[3]];
        if x[2].is_nan() || x[2] <= 0.0 {
            return None;
        }
    }
    None
}

/// Regula falsi (Illinois) in ln σ on the v mismatch of [`fixed_sigma`]
/// between a bracket's ends, each carrying its (s₁, s₂, G).
fn refine(g: Glue, q: Point, a: (W, f64), b: (W, f64)) -> Option<W> {
    let (mut a, mut b) = (a, b);
    let scale = q[3].abs().max(1e-300);
    let mut side = 0i8;
    for _ in 0..80 {
        let t = a.1 / (a.1 - b.1);
        if !t.is_finite() {
            return None;
        }
        let x0: W = std::array::from_fn(|k| a.0[k] + t * (b.0[k] - a.0[k]));
        let (x, f) = fixed_sigma(g, x0, q)?;
        if f.abs() <= 1e-16 * scale || (a.0[3] - b.0[3]).abs() <= 1e-15 * x[3].abs() {
            return Some(x);
        }
        if f.signum() == a.1.signum() {
            a = (x, f);
            if side == 1 {
                b.1 *= 0.5;
            }
            side = 1;
        } else {
            b = (x, f);
            if side == -1 {
                a.1 *= 0.5;
            }
            side = -1;
        }
    }
    Some(if a.1.abs() < b.1.abs() { a.0 } else { b.0 })
}

/// Starts of one sign class from a scan in ln σ: for every σ the x, y, z
/// equations are solved for (s₁, s₂, G) (leading order: x_a + x_b = σx,
/// x_b − x_a ≈ 2σz/|y|, each x-contribution ∓2 sech s fixes |s|; four
/// sign choices of (s₁, s₂)), and the sign changes of the v mismatch
/// along σ are the brackets. Returns interpolated starts.
fn scan_starts(g: Glue, q: Point) -> Vec<W> {
    let ty = q[1].abs();
    let mut out = Vec::new();
    if ty.is_nan() || ty <= 0.0 {
        return out;
    }
    // x-contribution signs: x_a = −2 f sech s₁, x_b = −2 f sech s₂ (C1) or
    // +2 f sech s₂ (C2), f = first.
    let ca = -2.0 * g.first;
    let cb = if g.same {
        2.0 * g.first
    } else {
        -2.0 * g.first
    };
    for signs in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
        let mut prev: Option<(W, f64)> = None;
        for i in 0..=120 {
            let ls = 1.0 + 0.07 * i as f64;
            let sigma = ls.exp();
            let sx = sigma * q[0];
            let dz = 2.0 * sigma * q[2] / ty;
            let (xa, xb) = (0.5 * (sx - dz), 0.5 * (sx + dz));
            let (ha, hb) = ((xa / ca).clamp(1e-12, 1.0), (xb / cb).clamp(1e-12, 1.0));
            let s1 = signs.0 * (1.0 / ha).acosh();
            let s2 = signs.1 * (1.0 / hb).acosh();
            let gap = sigma * ty;
            let cur = fixed_sigma(g, [s1, s2, gap, ls], q);
            if let (Some((xp, fp)), Some((xc, fc))) = (prev, cur)
                && fp.signum() != fc.signum()
                && (xp[0] - xc[0]).abs() < 1.0
                && (xp[1] - xc[1]).abs() < 1.0
                && let Some(x) = refine(g, q, (xp, fp), (xc, fc))
            {
                out.push(x);
            }
            prev = cur;
        }
    }
    out
}

/// The glued-chart stage: the shortest certified arc to the normalized,
/// reduced target q next to an abnormal line, as (family, elliptic-chart
/// point, ψ-flipped, start-chart point), with the number of certified
/// candidates and how many of them disagree in length by more than 1e-9.
pub(super) fn glued_solve(q: Point, rw: [f64; 4]) -> Option<((Fam, W, bool, W), usize)> {
    // The α > 0 frame runs along −y: flip by ψ when y > 0.
    let flip = q[1] > 0.0;
    let qf = if flip { [-q[0], -q[1], q[2], -q[3]] } else { q };
    let mut best: Option<(f64, (Fam, W, bool, W))> = None;
    let mut n = 0;
    for g in GLUES {
        for x0 in scan_starts(g, qf) {
            let Some((x, res)) = gnewton(g, x0, qf, rw, 30) else {
                continue;
            };
            if res.is_nan() || res > 1e-4 {
                continue;
            }
            let Some((fam, e)) = glued_to_e(g, &x) else {
                continue;
            };
            let Some(c) = finish_arc(fam, e, flip, q, rw) else {
                continue;
            };
            n += 1;
            let len = super::e_length(c.0, &c.1);
            if best.as_ref().is_none_or(|b| len < b.0) {
                best = Some((len, c));
            }
        }
    }
    best.map(|b| (b.1, n))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exp::elliptic_end;

    /// The glued end point agrees with the exact elliptic chart to
    /// O(G² e^{−G}) (here G ≈ 45–60, so to rounding).
    #[test]
    fn glued_matches_elliptic_chart() {
        let mut worst = 0.0_f64;
        for g in GLUES {
            for &(s1, s2, gap) in &[
                (0.3, -0.2, 45.0),
                (-2.0, 1.5, 50.0),
                (1.0, 0.7, 60.0),
                (-0.5, -3.0, 48.0),
            ] {
                let (p, _) = glued_end(g, s1, s2, gap).unwrap();
                let (fam, e) = glued_to_e(g, &[s1, s2, gap, 0.0]).unwrap();
                let (f, _) = elliptic_end(fam, e[0], e[1], e[2]).unwrap();
                let sc = gap.max(1.0);
                let w = [sc, sc, sc * sc, sc * sc * sc];
                for i in 0..4 {
                    let d = (p[i] - f[i]).abs() / w[i];
                    worst = worst.max(d);
                    assert!(d < 1e-13, "{g:?} {s1} {s2} {gap} {i}: {} vs {}", p[i], f[i]);
                }
            }
        }
        println!("glued vs elliptic chart: worst scaled difference {worst:e}");
    }
}
