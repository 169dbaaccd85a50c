//! The neighbourhood of the figure-eight points (0, 0, 0, v): a
//! one-dimensional shooting in the pendulum phase τ of the elliptic chart.
//!
//! At k = k₀, p = 2K(k₀) every phase τ of the C1 family reaches the same
//! point (0, 0, 0, 8E(k₀)/(3σ³)) (`docs/math/engel.md#figure-eight-points`): the Jacobian in τ vanishes
//! there, and every Newton method started in a generic chart stalls. Near
//! that point the end point is, to first order in (δp, δk), by the midpoint form of the C1 end point,
//! x ∝ sn τ dn τ δp, y ∝ (2E(p) − p)(k, p) (no τ), z ∝ cn τ f_z(p, k) —
//! so for each fixed τ the three equations (y, z, v) in (ℓ = ln m_c, p,
//! ln σ) are regular, and x = 0 is one scalar equation F(τ) = 0. The scan
//! runs over τ ∈ [0, 4K), each inner Newton continued from the previous
//! τ, sign changes refined by regula falsi and polished by
//! Levenberg–Marquardt in the full elliptic chart. The shortest certified
//! root wins.
//!
//! That inner system is singular where cn τ = 0 or 1 − 2k² sn²τ = 0 (with
//! g = 2E(k) − K(k), δ = p − 2K: x ∝ δ sn τ dn τ, y ∝ 2g + δ(1 − 2k²
//! sn²τ), z ∝ cn τ (2g − gδ² − δ³/3) to leading order) — and the optimal
//! geodesics to targets with z = 0 (the ε₁ Maxwell set, f_z(p) = 0) sit
//! exactly at 1 − 2k² sn²τ ≈ 0. A second scan therefore solves (x, y, v)
//! at fixed τ (singular only at sn τ = 0) and shoots on the z-mismatch;
//! between the two every phase is covered by a regular inner system.

use super::elliptic::{FAMS, e_in_domain, e_to_w, eresidual};
use super::newton::{Fit, Fitting, Lm, fit, lm_core};
use super::normal::{W, psi, psi_w};
use crate::exp::Fam;
use crate::group::Point;
use crate::prec;
use hitch_core::lm::Stop;
use hitch_elliptic::{ellip_e_mc, ellip_k_mc};

/// Newton on (ℓ, p, ln σ) at fixed τ fitting the three rows other than
/// `free` (0: fit y, z, v; 2: fit x, y, v; at most 12 steps, [`fit`] on
/// `hitch_core::lm::damped`); returns the point and the mismatch of row
/// `free`.
fn inner(e0: W, q: Point, free: usize) -> Option<(W, f64)> {
    use nalgebra::{Matrix3, Vector3};
    let fam = FAMS[0];
    let rows: [usize; 3] = if free == 0 { [1, 2, 3] } else { [0, 1, 3] };
    let step = |p: &Fit| -> Result<W, Stop> {
        let (e, r, j) = (p.w, &p.r, &p.j);
        let a = Matrix3::from_fn(|i, k| j[[0, 2, 3][k]][rows[i]]);
        let d = a
            .lu()
            .solve(&Vector3::new(-r[rows[0]], -r[rows[1]], -r[rows[2]]))
            .ok_or(Stop::Singular)?;
        // Damped: ℓ = ln m_c may not jump far (m_c ≤ 1).
        let sc = (1.0 / d.amax()).min(1.0);
        let e = [e[0] + sc * d[0], e[1], e[2] + sc * d[1], e[3] + sc * d[2]];
        if !(e[0] < 0.0 && e[2] > 0.0) {
            return Err(Stop::Abandoned);
        }
        Ok(e)
    };
    let out = fit(
        e0,
        12,
        &mut Fitting {
            f: &|e| eresidual(fam, e, q),
            norm: &|r| rows.iter().fold(0.0_f64, |m, &i| m.max(r[i].abs())),
            converged: &|m, last| m <= 1e-14 || (m >= 0.25 * last && m < 1e-11),
            give_up: &|_, m, last| m >= last,
            step: &step,
        },
    )?;
    let ok = match out.stop {
        Stop::Converged => true,
        Stop::MaxIterations => out.point.m < 1e-11,
        _ => false,
    };
    ok.then_some((out.point.w, out.point.r[free]))
}

/// A certified geodesic to a normalized target q near the v-axis, as a
/// start-chart point: the first root of the phase scans that passes the
/// domain check and `accept` (the caller's certificate). Any geodesic
/// within its cut time is a minimizer, so the first certified root is the
/// answer (all certified roots have the same length).
pub(super) fn fig8_solve(q: Point, max_it: usize, accept: &dyn Fn(Lm) -> Option<Lm>) -> Option<Lm> {
    let (_, mc0) = crate::cut::k0();
    let (kk, ee) = (ellip_k_mc(mc0), ellip_e_mc(mc0));
    // α > 0 for v > 0; ψ(q) otherwise (ψ maps the α < 0 family onto it).
    let neg = q[3] < 0.0;
    let qq = if neg { psi(q) } else { q };
    let sigma = (8.0 * ee / (3.0 * qq[3].abs())).cbrt();
    let base = [mc0.ln(), 0.0, 2.0 * kk, sigma.ln()];
    // The z-shooting first when z is small against x (its inner system is
    // the regular one at the ε₁ Maxwell set z = 0), else the x-shooting.
    let order = if qq[2].abs() < qq[0].abs() {
        [2, 0]
    } else {
        [0, 2]
    };
    // A coarse grid of phases first, a fine one if it misses the root
    // (48 alone misses rare roots; 144 alone is slower in the tail).
    [48, 144].into_iter().find_map(|n| {
        order
            .into_iter()
            .find_map(|free| scan(qq, (free, n), base, kk, max_it, neg, accept))
    })
}

/// One phase scan of [`fig8_solve`] with the inner system of [`inner`]
/// (row `free` is the shooting function) on `n` + 1 phases in [0, 4K];
/// returns the first accepted root.
fn scan(
    qq: Point,
    (free, n): (usize, usize),
    base: W,
    kk: f64,
    max_it: usize,
    neg: bool,
    accept: &dyn Fn(Lm) -> Option<Lm>,
) -> Option<Lm> {
    let mut prev: Option<(f64, W, f64)> = None;
    let eval = |tau: f64, from: Option<W>| -> Option<(W, f64)> {
        let s = from.map_or([base[0], tau, base[2], base[3]], |w| {
            [w[0], tau, w[2], w[3]]
        });
        inner(s, qq, free).or_else(|| inner([base[0], tau, base[2], base[3]], qq, free))
    };
    for i in 0..=n {
        let tau = 4.0 * kk * i as f64 / n as f64;
        let Some((e, f)) = eval(tau, prev.map(|p| p.1)) else {
            prev = None;
            continue;
        };
        if let Some((t0, e0, f0)) = prev
            && f0.signum() != f.signum()
        {
            let (mut a, mut fa, mut ea) = (t0, f0, e0);
            let (mut b, mut fb, mut eb) = (tau, f, e);
            let mut side = 0;
            for _ in 0..60 {
                if fa.abs().min(fb.abs()) <= 1e-15 || (b - a).abs() <= 1e-15 * kk {
                    break;
                }
                let c = (a * fb - b * fa) / (fb - fa);
                let Some((ec, fc)) = eval(c, Some(if fa.abs() < fb.abs() { ea } else { eb }))
                else {
                    break;
                };
                if fc.signum() == fb.signum() {
                    (b, fb, eb) = (c, fc, ec);
                    if side == -1 {
                        fa *= 0.5;
                    }
                    side = -1;
                } else {
                    (a, fa, ea) = (c, fc, ec);
                    if side == 1 {
                        fb *= 0.5;
                    }
                    side = 1;
                }
            }
            let es = if fa.abs() < fb.abs() { ea } else { eb };
            if let Some(l) = polish(es, qq, max_it, neg).and_then(accept) {
                return Some(l);
            }
        }
        prev = Some((tau, e, f));
    }
    None
}

fn polish(e: W, q: Point, max_it: usize, neg: bool) -> Option<Lm> {
    let fam: Fam = FAMS[0];
    let l = lm_core(e, max_it, [1.0; 4], |w| eresidual(fam, w, q), 2, false)?;
    if l.res > prec::SOLVE_RESIDUAL || !e_in_domain(fam, &l.w) {
        return None;
    }
    let mut w = e_to_w(fam, l.w)?;
    if neg {
        w = psi_w(w);
    }
    Some(Lm {
        w,
        res: l.res,
        iterations: l.iterations,
    })
}
