//! The neighbourhood of the abnormal lines (0, ±T, 0, ±T³/6): a regular
//! chart (midpoint state, blown-up residual) and a one-dimensional shooting
//! in α̂.
//!
//! Near the line along s_y ∂y (s_y = sign y) the geodesics keep θ close to
//! θ₀ ∈ {0, π}, cos θ₀ = s_y. With φ = θ − θ₀ small the pendulum is
//! linear, φ'' = −κφ with κ = α̂ s_y (unit time): κ > 0 oscillates about
//! the stable equilibrium, κ < 0 lingers at the unstable one (the
//! near-separatrix arcs, where the initial covector is exponentially
//! ill-conditioned, e^{√−κ}). Both are regular in the **midpoint chart**:
//! the unknowns are the pendulum state (θ_m, ĉ_m) at the middle τ = 0 of
//! the unit-time arc τ ∈ [−½, ½], and the end point is
//! Exp(λ, 1) = γ(−½)⁻¹·γ(½) with γ(−½) = Exp((θ_m + π, −ĉ_m, −α̂), ½)
//! (time reversal: γ(−t) is the geodesic of (θ + π, −c, −α)). To first
//! order in φ = a C(τ) + b S(τ) (C even, S odd: C = cos ωτ, S = sin(ωτ)/ω,
//! ω² = κ, hyperbolic for κ < 0)
//!
//!   x = −s_y a ∫C,   z = b ∫τS   (integrals over [−½, ½]),
//!
//! decoupled, while y − T and v − T³/6 are second order. So for each α̂ the
//! first-order equations give (a, b) in closed form, a 3×3 Newton on
//! (θ_m, ĉ_m, T) fits x, y, z, and what is left is one scalar equation
//! F(α̂) = (weighted v-mismatch) = 0 — a scan over ρ (κ = ρ|ρ|) with the
//! sign changes refined by regula falsi and every root polished by Newton
//! on the full blown-up system in the midpoint chart. ∫C vanishes first at
//! ω = 2π (the ε₂ cut time), so the oscillating side is scanned up to
//! there; ∫τS first vanishes at ω ≈ 8.99, beyond it.

use super::accept::acceptable;
use super::continuation::follow;
use super::newton::{Fit, Fitting, Lm, fit, lm_core, newton_halving};
use super::normal::{W, norm_inf, residual_of};
use crate::covector::pendulum_state;
use crate::dual::D;
use crate::exp::exp_d_capped;
use crate::group::{Point, product_d};
use crate::{Covector, prec};
use hitch_core::lm::Stop;
use std::f64::consts::PI;

/// ∫_{−½}^{½} C and ∫_{−½}^{½} τ S (module docs); series for small |κ|.
fn moments(kappa: f64) -> (f64, f64) {
    let k = kappa;
    if k.abs() < 0.1 {
        let (k2, k3) = (k * k, k * k * k);
        return (
            1.0 - k / 24.0 + k2 / 1920.0 - k3 / 322_560.0,
            1.0 / 12.0 - k / 480.0 + k2 / 53_760.0 - k3 / 11_612_160.0,
        );
    }
    if k > 0.0 {
        let w = k.sqrt();
        let (s, c) = (0.5 * w).sin_cos();
        (2.0 * s / w, (2.0 / w) * (s / k - c / (2.0 * w)))
    } else {
        let n = (-k).sqrt();
        let (s, c) = ((0.5 * n).sinh(), (0.5 * n).cosh());
        (2.0 * s / n, (2.0 / n) * (c / (2.0 * n) - s / (-k)))
    }
}

/// The unit-time end point from the midpoint state (θ_m, ĉ_m) and α̂, with
/// its 4×3 Jacobian (columns θ_m, ĉ_m, α̂).
fn mid_map(th: f64, c: f64, al: f64) -> Option<(Point, [Point; 3])> {
    let cap = prec::TAYLOR_SOLVER_MAX_STEPS;
    let f = exp_d_capped(D::var(th, 0), D::var(c, 1), D::var(al, 2), 0.5, cap)?;
    let b = exp_d_capped(D::var(th, 0) + PI, -D::var(c, 1), -D::var(al, 2), 0.5, cap)?;
    // γ(−½)⁻¹ = (−x, −y, −z, xz − v).
    let binv = [-b[0], -b[1], -b[2], b[0] * b[2] - b[3]];
    let r = product_d(binv, f);
    let q = [r[0].v, r[1].v, r[2].v, r[3].v];
    let mut jac = [[0.0; 4]; 3];
    for (j, col) in jac.iter_mut().enumerate() {
        for i in 0..4 {
            col[i] = r[i].d[j];
        }
    }
    let ok = q.iter().chain(jac.iter().flatten()).all(|v| v.is_finite());
    ok.then_some((q, jac))
}

/// Row-weighted residual δ_T G_mid(θ_m, ĉ_m, α̂) − q and its Jacobian in
/// (θ_m, ĉ_m, α̂, T).
fn mid_residual(w: &W, q: Point, rw: [f64; 4]) -> Option<(Point, [Point; 4])> {
    let [th, c, a, t] = *w;
    let (g, j) = mid_map(th, c, a)?;
    let s = [t, t, t * t, t * t * t];
    let mut r = [0.0; 4];
    let mut jac = [[0.0; 4]; 4];
    let dt = [g[0], g[1], 2.0 * t * g[2], 3.0 * t * t * g[3]];
    for i in 0..4 {
        r[i] = (s[i] * g[i] - q[i]) * rw[i];
        for k in 0..3 {
            jac[k][i] = s[i] * j[k][i] * rw[i];
        }
        jac[3][i] = dt[i] * rw[i];
    }
    Some((r, jac))
}

/// The first-order midpoint start (θ₀ + a, b, α̂, T = |y|).
fn predictor(q: Point, th0: f64, sy: f64, ah: f64) -> Option<W> {
    let t = q[1].abs();
    let (ic, is) = moments(ah * sy);
    let a = -sy * (q[0] / t) / ic;
    let b = (q[2] / (t * t)) / is;
    let w = [th0 + a, b, ah, t];
    w.iter().all(|v| v.is_finite()).then_some(w)
}

/// Newton on (θ_m, ĉ_m, T) with α̂ fixed, fitting the weighted x, y, z
/// rows (at most 10 steps, [`fit`] on `hitch_core::lm::damped`); returns
/// the point and the weighted v-mismatch F.
fn inner(w0: W, q: Point, rw: [f64; 4]) -> Option<(W, f64)> {
    use nalgebra::{Matrix3, Vector3};
    let step = |p: &Fit| -> Result<W, Stop> {
        let (w, r, j) = (p.w, &p.r, &p.j);
        let a = Matrix3::new(
            j[0][0], j[1][0], j[3][0], j[0][1], j[1][1], j[3][1], j[0][2], j[1][2], j[3][2],
        );
        let d = a
            .lu()
            .solve(&Vector3::new(-r[0], -r[1], -r[2]))
            .ok_or(Stop::Singular)?;
        let w = [w[0] + d[0], w[1] + d[1], w[2], w[3] + d[2]];
        if w[3] <= 0.0 || !d.iter().all(|v| v.is_finite()) {
            return Err(Stop::Abandoned);
        }
        Ok(w)
    };
    let out = fit(
        w0,
        10,
        &mut Fitting {
            f: &|w| mid_residual(w, q, rw),
            norm: &|r| r[0].abs().max(r[1].abs()).max(r[2].abs()),
            // Converged, or stagnating at the rounding floor of the
            // weighted rows (≈ 1e-16 · the largest weight).
            converged: &|m, last| m <= 1e-12 || (m >= 0.25 * last && m < 1e-6),
            give_up: &|_, m, last| m >= last,
            step: &step,
        },
    )?;
    let ok = match out.stop {
        Stop::Converged => true,
        Stop::MaxIterations => out.point.m < 1e-6,
        _ => false,
    };
    ok.then_some((out.point.w, out.point.r[3]))
}

/// The scan of ρ (κ = ρ|ρ|), descending: the oscillating side up to just
/// past the ε₂ time ρ = 2π (the cut time 4K/σ exceeds 2π/σ by O(k²)),
/// refined geometrically towards 2π where ∫C vanishes, then the lingering
/// side out to ρ = −60.
fn grid() -> Vec<f64> {
    let tp = 2.0 * PI;
    let mut g = vec![tp * 1.01, tp * 1.003, tp * 1.001, tp * (1.0 + 1e-4)];
    for d in [1e-6, 1e-5, 1e-4, 1e-3, 3e-3, 0.01, 0.02] {
        g.push(tp * (1.0 - d));
    }
    let n = 24;
    for i in 1..n {
        g.push(tp * (1.0 - i as f64 / n as f64));
    }
    let mut r = 0.0_f64;
    while r <= 60.0 {
        g.push(-r);
        r += (0.25_f64).max(0.04 * r);
    }
    g
}

/// Full Newton on the blown-up midpoint residual while it falls (at most
/// 12 steps, T > 0: [`newton_halving`] without halvings, on
/// `hitch_core::lm::damped`); returns the point and |δT|/T of the last
/// Newton step computed, `None` if that is not finite. Converged when it
/// is ≤ 1e-15 at a residual ≤ 1e-10.
fn mid_newton(w0: W, q: Point, rw: [f64; 4]) -> Option<(W, f64)> {
    let (out, est) = newton_halving(
        w0,
        (12, 1),
        |w: &W| mid_residual(w, q, rw),
        |nw| nw[3] > 0.0,
        |p, d| {
            let est = (d[3] / p.w[3]).abs();
            if !est.is_finite() {
                (est, Some(Stop::Abandoned))
            } else if est <= 1e-15 && p.cost <= 1e-10 {
                (est, Some(Stop::Converged))
            } else {
                (est, None)
            }
        },
    )?;
    (out.stop != Stop::Abandoned).then_some((out.point.w, est))
}

/// Midpoint-chart point → the start chart (θ, ĉ, α̂, T) of the solver: the
/// state at τ = −½ is the end state of the reversed arc, mapped back.
fn to_start(w: W) -> W {
    let [th, c, a, t] = w;
    let (tb, cb) = pendulum_state(Covector::new(th + PI, -c, -a), 0.5);
    [tb - PI, -cb, a, t]
}

/// The shortest accepted geodesic to a normalized, reduced target q near an
/// abnormal line, with the blow-up weights `rw`, in the start chart.
pub(super) fn line_solve(q: Point, rw: [f64; 4]) -> Option<(Lm, W)> {
    let sy = if q[1] >= 0.0 { 1.0 } else { -1.0 };
    let th0 = if sy > 0.0 { 0.0 } else { PI };
    let mut prev: Option<(f64, W, f64)> = None;
    let mut best: Option<(Lm, W)> = None;
    let eval = |rho: f64| -> Option<(W, f64)> {
        let ah = sy * rho * rho.abs();
        inner(predictor(q, th0, sy, ah)?, q, rw)
    };
    for rho in grid() {
        let Some((w, f)) = eval(rho) else {
            prev = None;
            continue;
        };
        if let Some((r0, w0, f0)) = prev
            && f0.signum() != f.signum()
        {
            // Regula falsi (Illinois) on ρ between r0 and rho.
            let (mut a, mut fa, mut wa) = (r0, f0, w0);
            let (mut b, mut fb, mut wb) = (rho, f, w);
            let mut side = 0;
            for _ in 0..40 {
                if fa.abs().min(fb.abs()) <= 1e-9 {
                    break;
                }
                let c = (a * fb - b * fa) / (fb - fa);
                let Some((wc, fc)) = eval(c) else { break };
                if fc.signum() == fb.signum() {
                    (b, fb, wb) = (c, fc, wc);
                    if side == -1 {
                        fa *= 0.5;
                    }
                    side = -1;
                } else {
                    (a, fa, wa) = (c, fc, wc);
                    if side == 1 {
                        fb *= 0.5;
                    }
                    side = 1;
                }
            }
            let ws = if fa.abs() < fb.abs() { wa } else { wb };
            if let Some(l) = polish(ws, q, rw)
                && best.as_ref().is_none_or(|b| l.0.w[3] < b.0.w[3])
            {
                best = Some(l);
            }
        }
        prev = Some((rho, w, f));
    }
    best
}

/// Newton in the midpoint chart, then the certificate: unweighted residual
/// (midpoint chart) ≤ the solver's tolerance, length converged, inside the
/// optimal domain (the cut time is a function of the pendulum's energy and
/// α, so it is the same at the midpoint). Returns the start-chart point
/// (for the covector) and the midpoint-chart point (for the evaluation).
fn polish(w: W, q: Point, rw: [f64; 4]) -> Option<(Lm, W)> {
    let w = lm_core(w, 40, rw, |v| mid_residual(v, q, rw), 3, false).map_or(w, |l| l.w);
    let (w, est) = mid_newton(w, q, rw)?;
    if est > prec::LENGTH_CONVERGED {
        return None;
    }
    let (r, _) = mid_residual(&w, q, [1.0; 4])?;
    let wm = [crate::covector::wrap(w[0]), w[1], w[2], w[3]];
    let l = Lm {
        w: wm,
        res: norm_inf(&r),
        iterations: 0,
    };
    if !acceptable(&l) {
        return None;
    }
    let ws = to_start(w);
    let start = Lm {
        w: [crate::covector::wrap(ws[0]), ws[1], ws[2], ws[3]],
        ..l
    };
    Some((start, wm))
}

/// The midpoint-chart representation of a solved start-chart point w
/// (normalized target q), refined by Newton on the plain midpoint residual;
/// None if it does not reach q at least as well as w does.
pub(super) fn refine_mid(w: W, q: Point) -> Option<W> {
    let (r0, _) = residual_of(w, q)?;
    let (wm, _) = mid_newton(to_mid(w), q, [1.0; 4])?;
    let (r, _) = mid_residual(&wm, q, [1.0; 4])?;
    (norm_inf(&r) <= norm_inf(&r0)).then_some(wm)
}

/// The certificate of [`polish`] for a start-chart point: for lingering
/// arcs, whose initial covector amplifies rounding by e^{σℓ} so that a
/// Newton step in the start chart is noise, the length convergence is
/// judged in the midpoint chart.
pub(super) fn certify_start(w: W, q: Point, rw: [f64; 4]) -> Option<Lm> {
    polish(to_mid(w), q, rw).map(|x| x.0)
}

/// Start-chart point → midpoint chart (the pendulum state at unit time ½).
fn to_mid(w: W) -> W {
    let [th, c, a, t] = w;
    let (tm, cm) = pendulum_state(Covector::new(th, c, a), 0.5);
    [tm, cm, a, t]
}

/// Target continuation in the midpoint chart from a start w₀ (start
/// chart) reaching its key κ₀ to q along κ₀ → q, halving steps on failure,
/// then the certificate of [`polish`].
fn mid_continuation(w0: W, key0: Point, q: Point, rw: [f64; 4]) -> Option<(Lm, W)> {
    let (w, _) = follow(to_mid(w0), key0, q, 1.0 / 256.0, |w, qs| {
        lm_core(w, 12, rw, |v| mid_residual(v, qs, rw), 3, false)
            .filter(|l| l.res <= 1e-10 && l.w[3] > 0.0)
    })?;
    polish(w, q, rw)
}

/// Midpoint-chart continuation from the given table starts (start chart
/// point, its key); the shortest certified result, ties by start order.
pub(super) fn mid_search(q: Point, starts: &[(W, Point)], rw: [f64; 4]) -> Option<(Lm, W)> {
    let mut best: Option<(Lm, W)> = None;
    for &(w0, key0) in starts {
        if let Some(l) = mid_continuation(w0, key0, q, rw)
            && best.as_ref().is_none_or(|b| l.0.w[3] < b.0.w[3])
        {
            best = Some(l);
        }
    }
    best
}
