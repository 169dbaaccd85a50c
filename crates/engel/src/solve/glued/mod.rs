//! The glued chart: arcs next to the separatrix as two half-solitons and a
//! straight run (targets next to the abnormal lines that are not made by
//! Exp; `docs/math/engel.md#the-glued-chart`).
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
//! w₀ = s₁/k, w₁ = 2K + s₂/k.
//!
//! ## Certification
//! * G < [`EXACT_GAP`] = 90 (m_c above ≈ 1e-38): the glued answer is
//!   converted to the elliptic chart, polished by Newton on the exact end
//!   point and certified by p ≤ p₁(m_c) (C1) or p ≤ K (C2) — the cut
//!   time — in that chart (`finish_arc`); if that fails and G ≥ 60, as
//!   below.
//! * G ≥ 90 (m_c down to below the smallest double): certified in the
//!   glued chart ([`certify_glued`]): scaled residual, the length
//!   converged (against max(1e-11 ℓ, 4 × the length's own rounding floor
//!   Σ|∂ℓ/∂q_i| ulp(q_i))), and the separatrix limit of the cut
//!   ([`glued_ratio`]). The [`Geodesic`](crate::Geodesic) then evaluates `point_at` and
//!   `controls_at` from the pieces ([`glued_point_at`](model::glued_point_at),
//!   [`glued_state_at`]).
//!
//! ## The search
//! For each of the four sign classes (first soliton c ≷ 0; second one
//! mirrored (C1) or not (C2)) and each sign choice of (s₁, s₂), a scan in
//! ln σ ∈ [1, 9.4] (step 0.07): at fixed σ the x, y, z rows are solved
//! exactly for (s₁, s₂, G) by a 3 × 3 Newton from the leading order
//! x_a + x_b = σx, x_b − x_a ≈ 2σz/|y| (each x-contribution ∓2 sech s
//! fixes |s|), and the sign changes of the v mismatch along σ are refined
//! by regula falsi (Illinois) in ln σ; a damped, column-scaled Newton in
//! (s₁, s₂, G, ln σ) finishes. (A grid over (s₁, s₂) with σ from x failed
//! for small x, and the 4-D Newton alone stalls along a near-null
//! direction ≈ the dilation.) Every converged point is certified (module
//! docs above: in the elliptic chart for G < [`EXACT_GAP`], else here);
//! the shortest certified one is returned, all of that length by
//! [`glued_solve_all`] (Maxwell points). The unit test `glued_brute_force`
//! is an independent search within the family (a grid over (s₁, s₂) with
//! σ, G eliminated by x, y, and a 2-D Newton on z, v).
//!
//! It costs a few milliseconds per call and runs for near-line targets
//! that the line stages miss.

use super::elliptic::{WEIGHTS, e_length};
use super::newton::{Fit, Fitting, fit, newton_halving, scaled_newton_step};
use super::normal::{W, norm_inf, psi, psi_w, unweighted};
use super::scale::finish_arc;
use crate::covector::wrap;
use crate::exp::Fam;
use crate::group::Point;
use crate::prec;
use hitch_core::lm::Stop;

pub(super) mod model;

use model::{GLUES, Glue, glued_end, glued_length, glued_ratio, glued_state_at, glued_to_e};

/// Above this gap G (σ-time between the soliton centres) the glued model
/// is exact to rounding (its error O(G³ e^{−G}) is below 1e-32) and the
/// answer is certified in the glued chart itself; below it, in the
/// elliptic chart (where m_c = O(e^{−G}) is still representable and the
/// elliptic functions accurate).
pub(super) const EXACT_GAP: f64 = 90.0;

/// A certified answer of the glued stage.
#[derive(Clone, Copy, Debug)]
pub(super) enum Solution {
    /// Polished and certified in the elliptic chart: (family, (ln m_c, τ,
    /// p, ln σ), ψ-flipped, start-chart point).
    Elliptic(Fam, W, bool, W),
    /// Certified in the glued chart (G ≥ [`EXACT_GAP`]): (sign class,
    /// (s₁, s₂, G, ln σ), ψ-flipped, start-chart point).
    Glued(Glue, W, bool, W),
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
        jac[3][i] = -rw[i] * WEIGHTS[i] * p[i] * sc[i];
    }
    Some((r, jac))
}

/// Damped Newton in the glued chart (column-scaled LU on J itself, up to
/// 10 halvings with G > 0: [`newton_halving`] on `hitch_core::lm::damped`);
/// returns the point and its unweighted residual.
fn gnewton(g: Glue, x0: W, q: Point, rw: [f64; 4], max_it: usize) -> Option<(W, f64)> {
    let (out, _) = newton_halving(
        x0,
        (max_it, 10),
        |x: &W| gresidual(g, x, q, rw),
        |nx| nx[2] > 0.0,
        |_, _| (f64::INFINITY, None),
    )?;
    Some((out.point.w, unweighted(&out.point.r, rw)))
}

/// At fixed ln σ, Newton in (s₁, s₂, G) on the x, y, z rows (exact
/// equations of the chart; [`fit`] on `hitch_core::lm::damped`); returns
/// the point and the v mismatch P_v σ^{−3} − q_v, or `None` if the 3 × 3
/// Newton does not converge within 25 iterations.
fn fixed_sigma(g: Glue, x0: W, q: Point) -> Option<(W, f64)> {
    use nalgebra::{Matrix3, Vector3};
    let step = |p: &Fit| -> Result<W, Stop> {
        let (x, r, j) = (p.w, &p.r, &p.j);
        let mut cs = [1.0; 3];
        for (k, c) in cs.iter_mut().enumerate() {
            let m = j[k][0].abs().max(j[k][1].abs()).max(j[k][2].abs());
            if m > 0.0 && m.is_finite() {
                *c = 1.0 / m;
            }
        }
        let jm = Matrix3::from_fn(|i, k| j[k][i] * cs[k]);
        let d = jm
            .lu()
            .solve(&Vector3::new(-r[0], -r[1], -r[2]))
            .ok_or(Stop::Singular)?;
        // Damp large phase steps (sech is flat far out).
        let mut st = [d[0] * cs[0], d[1] * cs[1], d[2] * cs[2]];
        let big = st[0].abs().max(st[1].abs());
        if big > 1.0 {
            st = [st[0] / big, st[1] / big, st[2] / big];
        }
        let x = [x[0] + st[0], x[1] + st[1], x[2] + st[2], x[3]];
        if x[2].is_nan() || x[2] <= 0.0 {
            return Err(Stop::Abandoned);
        }
        Ok(x)
    };
    let out = fit(
        x0,
        25,
        &mut Fitting {
            f: &|x| gresidual(g, x, q, [1.0; 4]),
            norm: &|r| r[0].abs().max(r[1].abs()).max(r[2].abs()),
            converged: &|n, _| n <= 1e-14,
            give_up: &|it, n, _| it == 24 || !n.is_finite(),
            step: &step,
        },
    )?;
    (out.stop == Stop::Converged).then_some((out.point.w, out.point.r[3]))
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
/// reduced target q next to an abnormal line, with the number of
/// certified candidates.
pub(super) fn glued_solve(q: Point, rw: [f64; 4]) -> Option<(Solution, usize)> {
    let all = glued_solve_all(q, rw);
    let n = all.len();
    all.into_iter().next().map(|(_, s)| (s, n))
}

/// All certified glued-stage arcs of the shortest length (within 1e-9
/// relative; distinct chart points), shortest first: at the Maxwell
/// points of ε₁ / ε₂ (z = 0 or x = 0) next to the line there are two.
/// Returns (normalized length, solution).
pub(super) fn glued_solve_all(q: Point, rw: [f64; 4]) -> Vec<(f64, Solution)> {
    let (flip, qf, cands) = candidates(q, rw);
    let mut out: Vec<(f64, Solution)> = Vec::new();
    for (g, x) in cands {
        let in_glued = |gap_min: f64| {
            (x[2] >= gap_min && certify_glued(g, &x, qf, rw)).then(|| {
                (
                    glued_length(&x),
                    Solution::Glued(g, x, flip, glued_w(g, &x, flip)),
                )
            })
        };
        // G ≥ EXACT_GAP: the glued chart; below, the elliptic chart, and
        // the glued one again if that fails and G ≥ 60 (model error
        // G³e^{−G} < 1e-20 there).
        let cand = if x[2] >= EXACT_GAP {
            in_glued(EXACT_GAP)
        } else {
            glued_to_e(g, &x)
                .and_then(|(fam, e)| finish_arc(fam, e, flip, q, rw))
                .map(|c| (e_length(c.0, &c.1), Solution::Elliptic(c.0, c.1, c.2, c.3)))
                .or_else(|| in_glued(60.0))
        };
        if let Some(c) = cand {
            out.push(c);
        }
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    let Some(&(best, _)) = out.first() else {
        return out;
    };
    let mut kept: Vec<(f64, Solution)> = Vec::new();
    for (len, sol) in out {
        if len > best * (1.0 + 1e-9) {
            break;
        }
        let w = sol.start_w();
        let dup = kept.iter().any(|(_, k)| {
            let v = k.start_w();
            (wrap(w[0] - v[0])).abs() + (w[1] - v[1]).abs() + (w[2] - v[2]).abs() * 1e-6
                < prec::SAME_COVECTOR
        });
        if !dup {
            kept.push((len, sol));
        }
    }
    kept
}

impl Solution {
    /// The start-chart point (θ, ĉ, α̂, T).
    pub(super) fn start_w(&self) -> W {
        match self {
            Solution::Elliptic(_, _, _, w) | Solution::Glued(_, _, _, w) => *w,
        }
    }
}

/// The converged glued points (before certification) for the normalized,
/// reduced target q: (ψ-flipped, the α > 0 frame target, points).
fn candidates(q: Point, rw: [f64; 4]) -> (bool, Point, Vec<(Glue, W)>) {
    // The α > 0 frame runs along −y: flip by ψ when y > 0.
    let flip = q[1] > 0.0;
    let qf = if flip { psi(q) } else { q };
    let mut out = Vec::new();
    for g in GLUES {
        for x0 in scan_starts(g, qf) {
            if let Some((x, res)) = gnewton(g, x0, qf, rw, 30)
                && res <= 1e-4
            {
                out.push((g, x));
            }
        }
    }
    (flip, qf, out)
}

/// The start-chart point (θ, ĉ, α̂, T) of a glued point (ψ applied if
/// `flip`).
fn glued_w(g: Glue, x: &W, flip: bool) -> W {
    let (th, cs) = glued_state_at(g, x, 0.0);
    let sigma = x[3].exp();
    let t = glued_length(x);
    let w = [th, cs * sigma * t, sigma * sigma * t * t, t];
    if flip { psi_w(w) } else { w }
}

/// Certify a glued point in its own chart (G ≥ [`EXACT_GAP`]): scaled
/// residual ≤ [`prec::SOLVE_RESIDUAL`], the length converged (the length
/// component of a Newton step in the blow-up weights ≤
/// [`prec::LENGTH_CONVERGED`]) and t/t_cut ≤ 1 + [`prec::CUT_SLACK`].
fn certify_glued(g: Glue, x: &W, qf: Point, rw: [f64; 4]) -> bool {
    let Some((r, _)) = gresidual(g, x, qf, [1.0; 4]) else {
        return false;
    };
    let Some((rr, j)) = gresidual(g, x, qf, rw) else {
        return false;
    };
    let Some(d) = scaled_newton_step(&j, &rr) else {
        return false;
    };
    let len = glued_length(x);
    let dlen = |d: &[f64; 4]| ((d[2] - d[0] + d[1]) * (-x[3]).exp() - len * d[3]).abs();
    let dl = dlen(&d);
    // The length's own uncertainty from the rounding of the target
    // (second-order offsets ε² of 1e-6 leave only ≈ 1e-11 of the length
    // determined by a double-precision q): |∂ℓ/∂q_i| ulp(q_i), summed.
    let mut floor = 0.0;
    for i in 0..4 {
        let mut e = [0.0; 4];
        e[i] = rw[i] * qf[i].abs().max(f64::MIN_POSITIVE) * f64::EPSILON;
        floor += scaled_newton_step(&j, &e).map_or(f64::INFINITY, |d| dlen(&d));
    }
    norm_inf(&r) <= prec::SOLVE_RESIDUAL
        && dl <= (prec::LENGTH_CONVERGED * len).max(4.0 * floor)
        && glued_ratio(g, x) <= 1.0 + prec::CUT_SLACK
}

#[cfg(test)]
mod tests {
    use super::model::glued_point_at;
    use super::*;
    use crate::exp::elliptic_end;
    use hitch_elliptic::ellip_k_mc;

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

    /// The separatrix limit of the C1 cut (K + ξ, tanh ξ = 1/(K + ξ − 2))
    /// against the cut module's root of f_z at tiny m_c.
    #[test]
    fn glued_cut_limit_matches_p1() {
        for &mc in &[1e-20, 1e-40, 1e-80, 1e-120, 1e-160, 1e-200, 1e-280] {
            let kk = ellip_k_mc(mc);
            let p1 = crate::cut::p1_of_mc(mc);
            // s₁ = s₂ = 0: p = K, so ratio = K / p₁.
            let r = glued_ratio(
                Glue {
                    first: 1.0,
                    same: false,
                },
                &[0.0, 0.0, 2.0 * kk, 0.0],
            );
            let ours = kk / r;
            assert!((ours - p1).abs() <= 1e-12 * p1, "m_c {mc}: {ours} vs {p1}");
        }
    }

    /// The point of a glued arc along the way: its controls integrated by
    /// RK4 (the horizontal system q' = u₁X₁ + u₂X₂, independent of the
    /// closed forms) reach `glued_point_at` at several fractions.
    #[test]
    fn glued_point_at_matches_integrated_controls() {
        let x = [0.7, -0.4, 100.0, 0.0];
        for g in GLUES {
            let total = x[2] - x[0] + x[1];
            let n = 40_000;
            let h = 1.0 / n as f64;
            let f = |q: Point, t: f64| -> Point {
                let (th, _) = glued_state_at(g, &x, t);
                let (u1, u2) = (-th.sin(), th.cos());
                let v = crate::group::velocity(q, u1, u2);
                [v[0] * total, v[1] * total, v[2] * total, v[3] * total]
            };
            let mut q = [0.0; 4];
            for i in 0..n {
                let t = i as f64 * h;
                let k1 = f(q, t);
                let a: Point = std::array::from_fn(|k| q[k] + 0.5 * h * k1[k]);
                let k2 = f(a, t + 0.5 * h);
                let b: Point = std::array::from_fn(|k| q[k] + 0.5 * h * k2[k]);
                let k3 = f(b, t + 0.5 * h);
                let c: Point = std::array::from_fn(|k| q[k] + h * k3[k]);
                let k4 = f(c, t + h);
                q = std::array::from_fn(|k| {
                    q[k] + h / 6.0 * (k1[k] + 2.0 * k2[k] + 2.0 * k3[k] + k4[k])
                });
                if (i + 1) % 10_000 == 0 {
                    let fr = (i + 1) as f64 * h;
                    let p = glued_point_at(g, &x, fr).unwrap();
                    let w = [total, total, total * total, total * total * total];
                    for k in 0..4 {
                        let d = (p[k] - q[k]).abs() / w[k];
                        assert!(d < 1e-10, "{g:?} f {fr} {k}: {} vs {}", p[k], q[k]);
                    }
                }
            }
            let (pe, _) = glued_end(g, x[0], x[1], x[2]).unwrap();
            let p1 = glued_point_at(g, &x, 1.0).unwrap();
            for k in 0..4 {
                assert!((pe[k] - p1[k]).abs() <= 1e-12 * pe[k].abs().max(1.0));
            }
        }
    }

    /// Near-line targets q = (0, T, 0, T³/6) + (εa, ε²b, εc, ε²d) (T = ±1,
    /// normalized and reduced like the solver does).
    fn probe(n: usize, seed: u64, lo: f64, hi: f64) -> Vec<Point> {
        let mut rng = hitch_core::Rng(seed);
        let mut unit = move || rng.unit();
        (0..n)
            .map(|_| {
                let t = if unit() < 0.5 { 1.0 } else { -1.0 };
                let e = 10f64.powf(lo + (hi - lo) * unit());
                let mut r = || 2.0 * unit() - 1.0;
                let (a, b, c, d) = (r(), r(), r(), r());
                [e * a, t + e * e * b, e * c, t / 6.0 + e * e * d]
            })
            .collect()
    }

    /// An independent search in the glued family: a grid over (s₁, s₂)
    /// (step 0.1 on [−9, 9]²) with σ from the x equation and G from the
    /// y equation (exact eliminations), the 30 best points per sign class
    /// polished by a 2-D Newton with central differences on the (z, v)
    /// rows; returns the lengths of the converged points with
    /// t/t_cut ≤ 1 (separatrix limit), for G ≥ [`EXACT_GAP`].
    fn brute_force(qf: Point, rw: [f64; 4]) -> Vec<f64> {
        let elim = |g: Glue, s1: f64, s2: f64| -> Option<W> {
            let (p0, _) = glued_end(g, s1, s2, 0.0)?;
            let sigma = p0[0] / qf[0];
            let gap = p0[1] - sigma * qf[1];
            (sigma > 1.0 && gap > 2.0).then(|| [s1, s2, gap, sigma.ln()])
        };
        let zv = |g: Glue, s1: f64, s2: f64| -> Option<[f64; 2]> {
            let x = elim(g, s1, s2)?;
            let (r, _) = gresidual(g, &x, qf, rw)?;
            Some([r[2], r[3]])
        };
        let mut out = Vec::new();
        for g in GLUES {
            let mut pts = Vec::new();
            for i in 0..=180 {
                for j in 0..=180 {
                    let (s1, s2) = (-9.0 + 0.1 * i as f64, -9.0 + 0.1 * j as f64);
                    if let Some(r) = zv(g, s1, s2) {
                        pts.push((r[0].abs().max(r[1].abs()), s1, s2));
                    }
                }
            }
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            for &(_, a0, b0) in pts.iter().take(30) {
                let (mut a, mut b) = (a0, b0);
                let mut ok = false;
                for _ in 0..40 {
                    let Some(r) = zv(g, a, b) else { break };
                    let h = 1e-7;
                    let (Some(ra), Some(rb), Some(ra2), Some(rb2)) = (
                        zv(g, a + h, b),
                        zv(g, a, b + h),
                        zv(g, a - h, b),
                        zv(g, a, b - h),
                    ) else {
                        break;
                    };
                    let j11 = (ra[0] - ra2[0]) / (2.0 * h);
                    let j21 = (ra[1] - ra2[1]) / (2.0 * h);
                    let j12 = (rb[0] - rb2[0]) / (2.0 * h);
                    let j22 = (rb[1] - rb2[1]) / (2.0 * h);
                    let det = j11 * j22 - j12 * j21;
                    if det == 0.0 || !det.is_finite() {
                        break;
                    }
                    let da = -(r[0] * j22 - j12 * r[1]) / det;
                    let db = -(j11 * r[1] - j21 * r[0]) / det;
                    let m = da.abs().max(db.abs()).max(1.0);
                    a += da / m;
                    b += db / m;
                    if da.abs().max(db.abs()) < 1e-13 {
                        ok = true;
                        break;
                    }
                }
                if let (true, Some(x)) = (ok, elim(g, a, b))
                    && x[2] >= EXACT_GAP
                    && let Some((r, _)) = gresidual(g, &x, qf, [1.0; 4])
                    && norm_inf(&r) < 1e-12
                    && glued_ratio(g, &x) <= 1.0 + 1e-9
                {
                    out.push(glued_length(&x));
                }
            }
        }
        out
    }

    /// The solver against the independent brute force within the glued
    /// family: nothing shorter, and the solver's glued answers found.
    #[test]
    fn glued_brute_force() {
        let (mut compared, mut found) = (0, 0);
        let mut worst = 0.0_f64;
        for q in probe(16, 77, -4.5, -2.5) {
            let g = crate::solve(q).expect("near-line target solved");
            let (l, qh) = super::super::normal::normalize(q).unwrap();
            let (_, qr) = super::super::normal::reduce(qh);
            let rw = super::super::near_line::near_line_within(qr, 0.3)
                .unwrap()
                .1;
            let qf = if qr[1] > 0.0 {
                [-qr[0], -qr[1], qr[2], -qr[3]]
            } else {
                qr
            };
            let len = g.length() / l;
            let bf = brute_force(qf, rw);
            compared += 1;
            for b in &bf {
                assert!(
                    *b >= len * (1.0 - 1e-9),
                    "{q:?}: brute force {b} < solver {len}"
                );
            }
            if g.arc.is_some_and(|a| a.glue.is_some()) {
                let d = bf
                    .iter()
                    .map(|b| (b - len).abs() / len)
                    .fold(f64::INFINITY, f64::min);
                worst = worst.max(d);
                assert!(
                    d <= 1e-9,
                    "{q:?}: solver's glued answer {len} not in the brute force {bf:?}"
                );
                found += 1;
            }
        }
        println!(
            "glued brute force: {compared} targets, {found} glued answers re-found (worst relative length difference {worst:e})"
        );
        assert!(found >= 5, "too few glued answers to compare ({found})");
    }

    /// Where both charts apply (G from 25 to 90, m_c ≈ 16 e^{−G} from 2e-10
    /// to 1e-38), the unpolished glued length and the length polished and
    /// certified in the elliptic chart agree to max(1e-9, 1e3 G³ e^{−G}).
    #[test]
    fn glued_and_elliptic_lengths_agree() {
        let (mut n, mut tight) = (0, 0);
        let mut worst = 0.0_f64;
        let (mut gmin, mut gmax) = (f64::INFINITY, 0.0_f64);
        for q in probe(40, 99, -2.5, -1.2) {
            let Some((l, qh)) = super::super::normal::normalize(q) else {
                continue;
            };
            let _ = l;
            let (_, qr) = super::super::normal::reduce(qh);
            let Some((_, rw)) = super::super::near_line::near_line_within(qr, 0.3) else {
                continue;
            };
            let (flip, _, cands) = candidates(qr, rw);
            for (g, x) in cands {
                if !(25.0..EXACT_GAP).contains(&x[2]) {
                    continue;
                }
                let Some((fam, e)) = glued_to_e(g, &x) else {
                    continue;
                };
                let Some(c) = finish_arc(fam, e, flip, qr, rw) else {
                    continue;
                };
                let (lg, le) = (glued_length(&x), super::e_length(c.0, &c.1));
                let d = (lg - le).abs() / le;
                let tol = 1e-9_f64.max(1e3 * x[2].powi(3) * (-x[2]).exp());
                assert!(d <= tol, "{q:?} G {}: glued {lg} elliptic {le}", x[2]);
                n += 1;
                (gmin, gmax) = (gmin.min(x[2]), gmax.max(x[2]));
                if tol.to_bits() == 1e-9_f64.to_bits() {
                    tight += 1;
                    worst = worst.max(d);
                }
            }
        }
        println!(
            "glued vs elliptic lengths: {n} pairs (G from {gmin:.1} to {gmax:.1}), {tight} at the 1e-9 tolerance (worst {worst:e})"
        );
        assert!(tight >= 3, "too few comparable pairs ({n}, {tight} tight)");
    }
}
