//! The elliptic chart (ln m_c, τ, p, ln σ) near the separatrix: the table
//! of elliptic starts, the chart residual, continuation and search in it,
//! and the damped Newton method on J itself used next to the abnormal
//! lines (`docs/math/engel.md#elliptic-coordinates`).

use super::continuation::follow;
use super::near_line::near_line_within;
use super::newton::ResidualFn;
use super::newton::{Lm, lm_core, newton_halving};
use super::normal::{W, normalize, psi, psi_w, unweighted, weigh};
use super::table::{build_map, key_dist};
use crate::covector::wrap;
use crate::exp::{Fam, elliptic_covector, elliptic_end};
use crate::group::Point;
use crate::{Covector, prec};
use hitch_core::lm::Stop;
use hitch_elliptic::ellip_k_mc;
pub(super) const FAMS: [Fam; 3] = [Fam::C1, Fam::C2(1.0), Fam::C2(-1.0)];

pub(super) struct ETable {
    fam: Vec<u8>,
    level: Vec<u8>,
    e: Vec<W>,
    keys: Vec<Point>,
}

impl ETable {
    /// Number of entries.
    pub(super) fn len(&self) -> usize {
        self.keys.len()
    }
}

/// Build the table of elliptic starts (on plain threads, [`build_map`]).
pub(super) fn build_etable() -> ETable {
    {
        let mut raw: Vec<(u8, u8, f64, f64, f64)> = Vec::new();
        for j in 2..=40 {
            let mc = 10f64.powf(-0.5 * j as f64);
            let kk = ellip_k_mc(mc);
            let p1 = crate::cut::p1_of_mc(mc);
            for (fi, fam) in FAMS.iter().enumerate() {
                let (nt, span, pmax) = match fam {
                    Fam::C1 => (48, 4.0 * kk, p1),
                    Fam::C2(_) => (24, 2.0 * kk, kk),
                };
                for it in 0..nt {
                    let tau = span * it as f64 / nt as f64;
                    for ip in 1..=24 {
                        let p = pmax * ip as f64 / 24.0 * (1.0 - 1e-9);
                        raw.push((fi as u8, j as u8, mc.ln(), tau, p));
                    }
                }
            }
        }
        let built: Vec<Option<(u8, u8, W, Point)>> = build_map(&raw, |&(fi, lv, l, tau, p)| {
            let (f, _) = elliptic_end(FAMS[fi as usize], l, tau, p)?;
            let (n, key) = normalize(f)?;
            Some((fi, lv, [l, tau, p, n.ln()], key))
        });
        let mut t = ETable {
            fam: Vec::new(),
            level: Vec::new(),
            e: Vec::new(),
            keys: Vec::new(),
        };
        for (fi, lv, e, k) in built.into_iter().flatten() {
            t.fam.push(fi);
            t.level.push(lv);
            t.e.push(e);
            t.keys.push(k);
        }
        t
    }
}

pub(super) const WEIGHTS: [f64; 4] = [1.0, 1.0, 2.0, 3.0];

/// Target continuation in the elliptic chart from e₀ (which reaches its own
/// model point κ₀ exactly) to q along κ₀ → q, halving steps on failure.
pub(super) fn e_continuation(fam: Fam, e0: W, q: Point, max_it: usize) -> Option<Lm> {
    e_continuation_w(fam, e0, q, max_it, [1.0; 4])
}

/// [`e_continuation`] with row weights (blow-up near the abnormal lines).
pub(super) fn e_continuation_w(
    fam: Fam,
    e0: W,
    q: Point,
    max_it: usize,
    rw: [f64; 4],
) -> Option<Lm> {
    let weighted = |w: &W, qs: Point| eresidual_weighted(fam, w, qs, rw);
    let (r0, _) = eresidual(fam, &e0, q)?;
    let key0 = [q[0] + r0[0], q[1] + r0[1], q[2] + r0[2], q[3] + r0[3]];
    let (e, its) = follow(e0, key0, q, 1.0 / 64.0, |e, qs| {
        lm_core(e, 20, rw, |w| weighted(w, qs), 2, false).filter(|l| l.res <= 1e-12)
    })?;
    let mut l = lm_core(e, max_it, rw, |w| weighted(w, q), 2, false)?;
    l.iterations += its;
    Some(l)
}

/// [`eresidual`] with row `k` of the residual and of the Jacobian scaled by
/// `rw[k]` (the blow-up weights near the abnormal lines).
pub(super) fn eresidual_weighted(
    fam: Fam,
    e: &W,
    q: Point,
    rw: [f64; 4],
) -> Option<(Point, [Point; 4])> {
    eresidual(fam, e, q).map(|rj| weigh(rj, rw))
}

pub(super) fn eresidual(fam: Fam, e: &W, q: Point) -> Option<(Point, [Point; 4])> {
    let (f, j) = elliptic_end(fam, e[0], e[1], e[2])?;
    let s = (-e[3]).exp();
    let sc = [s, s, s * s, s * s * s];
    let mut r = [0.0; 4];
    let mut jac = [[0.0; 4]; 4];
    for i in 0..4 {
        r[i] = f[i] * sc[i] - q[i];
        for k in 0..3 {
            jac[k][i] = j[k][i] * sc[i];
        }
        jac[3][i] = -WEIGHTS[i] * f[i] * sc[i];
    }
    Some((r, jac))
}

/// An accepted elliptic-chart solution as unit-time chart unknowns.
pub(super) fn e_to_w(fam: Fam, e: W) -> Option<W> {
    let mc = e[0].exp();
    let (th, c1, k) = elliptic_covector(fam, mc, e[1] - e[2])?;
    let sigma = e[3].exp();
    let t = match fam {
        Fam::C1 => 2.0 * e[2] / sigma,
        Fam::C2(_) => 2.0 * k * e[2] / sigma,
    };
    Some([wrap(th), c1 * sigma * t, sigma * sigma * t * t, t])
}

pub(super) fn e_in_domain(fam: Fam, e: &W) -> bool {
    let mc = e[0].exp();
    let pmax = match fam {
        Fam::C1 => crate::cut::p1_of_mc(mc),
        Fam::C2(_) => ellip_k_mc(mc),
    };
    e[0] < 0.0
        && e[2] > 0.0
        && (e[2] <= pmax * (1.0 + prec::CUT_SLACK)
            || (matches!(fam, Fam::C1) && crate::cut::c1_within_cut(mc, e[2])))
}

/// The elliptic-table entries nearest to q (the best of every (family, m_c
/// level), sorted by distance), as start-chart points with their keys.
pub(super) fn etable_starts(tab: &ETable, q: Point, n: usize) -> Vec<(W, Point)> {
    // Entries for q (α > 0) and for ψ(q) (α < 0 after ψ).
    let mut best: Vec<(f64, usize, usize)> = vec![(f64::INFINITY, usize::MAX, 0); 2 * 3 * 64];
    for (si, qq) in [q, psi(q)].iter().enumerate() {
        for (i, k) in tab.keys.iter().enumerate() {
            let g = (si * 3 + tab.fam[i] as usize) * 64 + tab.level[i] as usize;
            let d = key_dist(*k, *qq);
            if d < best[g].0 {
                best[g] = (d, i, si);
            }
        }
    }
    best.retain(|b| b.1 != usize::MAX);
    best.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    best.into_iter()
        .take(n)
        .filter_map(|(_, i, si)| {
            let w = e_to_w(FAMS[tab.fam[i] as usize], tab.e[i])?;
            Some(if si == 0 {
                (w, tab.keys[i])
            } else {
                (psi_w(w), psi(tab.keys[i]))
            })
        })
        .collect()
}

/// Elliptic-chart search for q (α > 0 family) and ψ(q) (α < 0).
pub(super) fn esearch(
    tab: &ETable,
    q: Point,
    max_it: usize,
    tried: &mut usize,
    accept: &dyn Fn(Lm) -> Option<Lm>,
) -> Option<Lm> {
    let rw = near_line_within(q, 0.3).map_or([1.0; 4], |x| x.1);
    esearch_with(tab, q, max_it, tried, rw, (1, 48), accept)
}

/// [`esearch`] with the metric weights `rw`, the `per_group` nearest
/// entries of every (family, m_c level) and the first `take` candidates.
pub(super) fn esearch_with(
    tab: &ETable,
    q: Point,
    max_it: usize,
    tried: &mut usize,
    rw: [f64; 4],
    (per_group, take): (usize, usize),
    accept: &dyn Fn(Lm) -> Option<Lm>,
) -> Option<Lm> {
    let qs = [q, psi(q)];
    // The nearest entries of every (family, m_c level): near the
    // separatrix, entries of very different m_c crowd the same end points.
    let mut cand: Vec<(f64, usize, usize)> = Vec::new();
    for (si, qq) in qs.iter().enumerate() {
        let mut best: Vec<Vec<(f64, usize)>> = vec![Vec::new(); 3 * 64];
        for (i, k) in tab.keys.iter().enumerate() {
            let g = tab.fam[i] as usize * 64 + tab.level[i] as usize;
            let d = (0..4)
                .map(|j| ((k[j] - qq[j]) * rw[j]).powi(2))
                .sum::<f64>();
            let b = &mut best[g];
            if b.len() < per_group || d < b[b.len() - 1].0 {
                let at = b.partition_point(|x| x.0 <= d);
                b.insert(at, (d, i));
                b.truncate(per_group);
            }
        }
        cand.extend(best.into_iter().flatten().map(|(d, i)| (d, si, i)));
    }
    cand.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    for (_, si, i) in cand.into_iter().take(take) {
        *tried += 1;
        let fam = FAMS[tab.fam[i] as usize];
        let qq = qs[si];
        // Phase A with m_c frozen (keeps LM from sliding down the
        // separatrix, where the residual plateaus as ℓ → −∞), then all free.
        let weighted = |e: &W| eresidual_weighted(fam, e, qq, rw);
        let frozen = |e: &W| {
            weighted(e).map(|(r, mut j)| {
                j[0] = [0.0; 4];
                (r, j)
            })
        };
        let start = match lm_core(tab.e[i], 20, rw, frozen, 2, false) {
            Some(a) => a.w,
            None => tab.e[i],
        };
        let Some(mut l) = lm_core(start, max_it, rw, weighted, 2, false) else {
            continue;
        };
        // Restarts (fresh damping) while the residual keeps falling: near
        // the abnormal lines the solution sits in a long curved valley.
        for _ in 0..6 {
            if l.res <= 1e-15 || l.res > 1e-4 {
                break;
            }
            match lm_core(l.w, max_it, rw, weighted, 2, false) {
                Some(n) if n.res < 0.5 * l.res => {
                    l = Lm {
                        iterations: l.iterations + n.iterations,
                        ..n
                    }
                }
                _ => break,
            }
        }
        // Stuck in the flat valley near an abnormal line: follow the target
        // from the point this candidate does reach (on the image of Exp by
        // construction) to the true one, correcting at each step.
        if l.res > prec::SOLVE_RESIDUAL
            && l.res < 1e-2
            && let Some(c) = e_continuation(fam, l.w, qq, max_it)
        {
            l = c;
        }
        if l.res > prec::SOLVE_RESIDUAL
            && l.res < 1e-2
            && let Some((_, lw)) = near_line_within(qq, 0.3)
            && let Some(c) = e_continuation_w(fam, l.w, qq, max_it, lw)
        {
            l = c;
        }
        if l.res <= prec::SOLVE_RESIDUAL && e_in_domain(fam, &l.w) {
            let Some(mut w) = e_to_w(fam, l.w) else {
                continue;
            };
            if si == 1 {
                w = psi_w(w);
            }
            if let Some(l) = accept(Lm {
                w,
                res: l.res,
                iterations: l.iterations,
            }) {
                return Some(l);
            }
        }
    }
    None
}

/// The elliptic chart (family, (ln m_c, τ, p, ln σ)) of a unit-time
/// start-chart point w = (θ, ĉ, α̂, T) with α̂ > 0, centred at its
/// midpoint: τ is the phase at ℓ/2 (C1: sin(θ/2) = k sn τ, c/σ = 2k cn τ;
/// C2: sin(θ/2) = s sn τ, cos(θ/2) = cn τ), p the half-length in the
/// elliptic time (C1: σℓ = 2p; C2: σℓ = 2kp), σ = √α̂ / T.
pub(super) fn w_to_e(w: W) -> Option<(Fam, W)> {
    let [th, c, a, t] = w;
    if !(a > 0.0 && t > 0.0) {
        return None;
    }
    let (tm, cm) = crate::covector::pendulum_state(Covector::new(th, c, a), 0.5);
    let sg = a.sqrt();
    let cs = cm / sg;
    let sp = crate::exp::split(tm, cm, a);
    let half = 0.5 * wrap(tm);
    let e = if sp.mc1 > 0.0 {
        let phi = half.sin().atan2(0.5 * cs);
        let tau = hitch_elliptic::ellip_f_mc(phi, sp.mc1);
        (Fam::C1, [sp.mc1.ln(), tau, 0.5 * sg, (sg / t).ln()])
    } else if sp.mc1 < 0.0 {
        let mc = -sp.mc1 / sp.m1;
        let k = (1.0 / sp.m1).sqrt();
        let sgn = if cs > 0.0 { 1.0 } else { -1.0 };
        let tau = hitch_elliptic::ellip_f_mc(sgn * half, mc);
        (Fam::C2(sgn), [mc.ln(), tau, 0.5 * sg / k, (sg / t).ln()])
    } else {
        return None;
    };
    e.1.iter().all(|v| v.is_finite()).then_some(e)
}

/// The length ℓ = σ-time / σ of an elliptic-chart point (normalized).
pub(super) fn e_length(fam: Fam, e: &W) -> f64 {
    let k = (-e[0].exp_m1()).sqrt();
    match fam {
        Fam::C1 => 2.0 * e[2] * (-e[3]).exp(),
        Fam::C2(_) => 2.0 * k * e[2] * (-e[3]).exp(),
    }
}

/// Damped Newton on a square weighted residual with column scaling and an
/// LU solve of J itself (no normal equations: near the separatrix the
/// scaled Jacobian has condition ≈ 1e5, which JᵀJ squares). Returns the
/// point, its unweighted residual and |δℓ|/ℓ of the last step computed.
/// It runs on `hitch_core::lm::damped` as the step-halving problem of
/// [`newton_halving`]: up to 12 halvings inside the chart's domain
/// ln m_c < 0, p > 0; converged at an unweighted residual ≤ 1e-16 (after
/// the step there is computed, for its estimate); `None` if that estimate
/// is not finite.
pub(super) fn e_newton(
    fam: Fam,
    w0: W,
    max_it: usize,
    f: &ResidualFn<'_>,
    rw: [f64; 4],
) -> Option<(W, f64, f64)> {
    let (out, est) = newton_halving(
        w0,
        (max_it, 12),
        f,
        |nw| nw[0] < 0.0 && nw[2] > 0.0,
        |p, d| {
            let w = p.w;
            let full = [w[0] + d[0], w[1] + d[1], w[2] + d[2], w[3] + d[3]];
            let est = ((e_length(fam, &full) - e_length(fam, &w)) / e_length(fam, &w)).abs();
            if !est.is_finite() {
                (est, Some(Stop::Abandoned))
            } else if unweighted(&p.r, rw) <= 1e-16 {
                (est, Some(Stop::Converged))
            } else {
                (est, None)
            }
        },
    )?;
    (out.stop != Stop::Abandoned).then(|| (out.point.w, unweighted(&out.point.r, rw), est))
}

#[cfg(test)]
mod etests {
    use super::*;
    use crate::exp::exp_map;

    #[test]
    fn elliptic_chart_matches_exp() {
        for &(fi, l, tau, p) in &[
            (0usize, -3.0, 1.0, 1.5),
            (1, -2.0, 0.7, 1.1),
            (2, -5.0, 2.0, 1.7),
            (0, -12.0, 5.0, 3.0),
        ] {
            let fam = FAMS[fi];
            let (f, j) = elliptic_end(fam, l, tau, p).unwrap();
            let mc = f64::exp(l);
            let (th, c, k) = elliptic_covector(fam, mc, tau - p).unwrap();
            let t = match fam {
                Fam::C1 => 2.0 * p,
                Fam::C2(_) => 2.0 * k * p,
            };
            let q = exp_map(Covector::new(th, c, 1.0), t).unwrap();
            for i in 0..4 {
                assert!(
                    (q[i] - f[i]).abs() < 1e-9 * (1.0 + f[i].abs()),
                    "{fi} {i}: {} vs {}",
                    q[i],
                    f[i]
                );
            }
            let h = 1e-6;
            for (jj, col) in j.iter().enumerate() {
                let mut a = [l, tau, p];
                let mut b = [l, tau, p];
                a[jj] += h;
                b[jj] -= h;
                let fa = elliptic_end(fam, a[0], a[1], a[2]).unwrap().0;
                let fb = elliptic_end(fam, b[0], b[1], b[2]).unwrap().0;
                for i in 0..4 {
                    let fd = (fa[i] - fb[i]) / (2.0 * h);
                    assert!(
                        (fd - col[i]).abs() < 1e-5 * (1.0 + fd.abs()),
                        "{fi} d{i}/d{jj}: {} vs fd {fd}",
                        col[i]
                    );
                }
            }
        }
    }
}
