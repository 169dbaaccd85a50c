//! Continuation in the blow-up scale next to an abnormal line, in the
//! elliptic chart (`docs/math/engel.md#scale-continuation`): the target
//! is the member λ = 1 of a family whose far members the earlier stages
//! solve.

use super::elliptic::{e_in_domain, e_newton, e_to_w, eresidual, eresidual_weighted, w_to_e};
use super::near_line::near_line_within;
use super::normal::{W, norm_inf, normalize, psi, psi_w, reduce, unreduce};
use crate::exp::Fam;
use crate::group::Point;
use crate::prec;

/// A solve of a far member by the stages before the scale continuation:
/// the unit-time chart point w = (θ, ĉ, α̂, T) of its answer, or `None`
/// when it failed or was answered in a chart (elliptic or glued arc).
pub(super) type FarSolve<'a> = dyn Fn(Point) -> Option<W> + 'a;

/// Continuation in the blow-up scale near an abnormal line, in the
/// elliptic chart. The normalized, reduced target q = (x, y, z, y³/6 + d)
/// is the member λ = 1 of q(λ) = (λx, y, λz, y³/6 + λ²d), whose
/// first-order (x, z) and second-order (v − y³/6) offsets from the line
/// point (0, y, 0, y³/6) grow with λ at fixed shape. The member
/// λ₀ = 0.4/ε (outside the near-line region) is solved by `far` (the stages before this one); its
/// geodesic, moved to the elliptic chart (ψ first if α̂ < 0), is followed
/// to λ = 1 in geometric steps of λ (secant predictor in ln λ, Newton in
/// the blown-up weights of each member). Near the line these arcs are C1
/// half periods with m_c down to 1e-19 and σℓ ≈ 40: a hook at each end of
/// a lingering arc, beyond the reach of the covector and midpoint charts.
/// Accepted with residual ≤ [`prec::SOLVE_RESIDUAL`], p ≤ p₁(m_c) (resp.
/// K) and the length converged; returns (family, chart point, flip, the
/// start-chart point, iterations).
pub(super) fn scale_continuation(q: Point, far: &FarSolve<'_>) -> Option<(Fam, W, bool, W, usize)> {
    let (eps, _) = near_line_within(q, 0.3)?;
    // Far members at ε·λ₀ = 0.4, then 0.2 and 0.8 (a far solution of
    // another shape, or a stall on the way, is retried from there).
    [0.4, 0.2, 0.8, 0.1, 0.6, 1.2]
        .iter()
        .find_map(|&f| scale_continuation_from(q, far, f / eps))
}

/// [`scale_continuation`] from the far member λ₀.
pub(super) fn scale_continuation_from(
    q: Point,
    far: &FarSolve<'_>,
    lam0: f64,
) -> Option<(Fam, W, bool, W, usize)> {
    thread_local! {
        static INSIDE: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
    }
    let (eps, rw1) = near_line_within(q, 0.3)?;
    if eps <= 0.0 || eps.is_nan() || INSIDE.with(|c| c.get()) {
        return None;
    }
    let y = q[1];
    let d = q[3] - y.powi(3) / 6.0;
    let at = |lam: f64| [lam * q[0], y, lam * q[2], y.powi(3) / 6.0 + lam * lam * d];
    let (l, qh) = normalize(at(lam0))?;
    let (red, qr) = reduce(qh);
    INSIDE.with(|c| c.set(true));
    let f = far(qr);
    INSIDE.with(|c| c.set(false));
    let w0 = unreduce(red, f?);
    let w = [w0[0], w0[1], w0[2], w0[3] * l];
    let flip = w[2] < 0.0;
    let wp = if flip { psi_w(w) } else { w };
    let (fam, mut e) = w_to_e(wp)?;
    let tq = |lam: f64| if flip { psi(at(lam)) } else { at(lam) };
    let rw_of = |p: Point| near_line_within(p, 1e9).map_or([1.0; 4], |x| x.1);
    let weighted = |w: &W, qs: Point, rw: [f64; 4]| eresidual_weighted(fam, w, qs, rw);
    let (mut lam, mut r) = (lam0, 0.7_f64);
    let mut prev: Option<(f64, W)> = None;
    let mut its = 0;
    while lam > 1.0 {
        let ln = (lam * r).max(1.0);
        let qs = tq(ln);
        let rws = rw_of(qs);
        let guess = match prev {
            Some((lp, ep)) => {
                let s = (ln.ln() - lam.ln()) / (lam.ln() - lp.ln());
                std::array::from_fn(|i| e[i] + s * (e[i] - ep[i]))
            }
            None => e,
        };
        its += 1;
        match e_newton(fam, guess, 20, &|v| weighted(v, qs, rws), rws) {
            Some((wn, res, _)) if res <= 1e-7 => {
                prev = Some((lam, e));
                e = wn;
                lam = ln;
                r = (r * r).max(0.5);
            }
            _ => {
                r = r.sqrt();
                if r > 0.995 {
                    return None;
                }
            }
        }
    }
    let (fam, e, flip, ws) = finish_arc(fam, e, flip, q, rw1)?;
    Some((fam, e, flip, ws, its))
}

/// Polish an elliptic-chart point e (family `fam`, of ψ(q) if `flip`) by
/// Newton on the normalized, reduced target q itself in the blow-up
/// weights `rw` of q, and certify it: residual ≤ [`prec::SOLVE_RESIDUAL`],
/// the length converged ([`prec::LENGTH_CONVERGED`]) and p ≤ p₁(m_c) (C1)
/// or p ≤ K (C2), i.e. ℓ ≤ t_cut. Returns (family, chart point, flip, the
/// start-chart point).
pub(super) fn finish_arc(
    fam: Fam,
    e: W,
    flip: bool,
    q: Point,
    rw: [f64; 4],
) -> Option<(Fam, W, bool, W)> {
    let qt = if flip { psi(q) } else { q };
    let weighted = |w: &W| eresidual_weighted(fam, w, qt, rw);
    let (e, _, _) = e_newton(fam, e, 30, &weighted, rw)?;
    let (r0, _) = eresidual(fam, &e, qt)?;
    let (_, _, est) = e_newton(fam, e, 1, &weighted, rw)?;
    let res = norm_inf(&r0);
    if !(res <= prec::SOLVE_RESIDUAL && est <= prec::LENGTH_CONVERGED && e_in_domain(fam, &e)) {
        return None;
    }
    let ws = e_to_w(fam, e)?;
    let ws = if flip { psi_w(ws) } else { ws };
    Some((fam, e, flip, ws))
}

#[cfg(test)]
mod arc_brute {
    use super::*;
    use crate::solve::elliptic::{FAMS, e_continuation, e_length};
    use crate::solve::options::SolveOptions;
    use crate::solve::search::far_solve;
    use crate::solve::solve;
    use hitch_elliptic::ellip_k_mc;

    /// Near-line targets answered by the scale continuation (elliptic-chart
    /// arcs): (1) a multi-start in the elliptic chart — random (ln m_c, τ,
    /// p, ln σ) over both families and ψ images, homotopy from the start's
    /// own end point, Newton on the target — must find nothing shorter
    /// inside the optimal domain (it rarely converges there: the report
    /// counts the converged starts); (2) the continuations from eleven far
    /// members (ελ₀ ∈ [0.1, 2]) must, whenever certified, all give the
    /// answer's length (off the cut locus the minimizer is unique).
    #[test]
    fn near_line_arcs_brute_force_and_branches() {
        let mut rng = hitch_core::Rng(77u64);
        let mut unit = move || rng.unit();
        let tables = &crate::Solver::global().tables;
        let mut cases = 0;
        let mut report = Vec::new();
        let mut tries = 0;
        while cases < 5 && tries < 80 {
            tries += 1;
            let e = 10f64.powf(-3.0 + 1.5 * unit());
            let (a, b, c, d) = (
                2.0 * unit() - 1.0,
                2.0 * unit() - 1.0,
                2.0 * unit() - 1.0,
                2.0 * unit() - 1.0,
            );
            let q = [e * a, 1.0 + e * e * b, e * c, 1.0 / 6.0 + e * e * d];
            let Ok(g) = solve(q) else { continue };
            let Some(arc) = g.arc else { continue };
            cases += 1;
            let (_, qh) = normalize(q).unwrap();
            let (_, qr) = reduce(qh);
            let len_n = g.length() / arc.scale;
            let (mut conv, mut same) = (0, 0);
            for _ in 0..150 {
                let fam = FAMS[(unit() * 3.0) as usize % 3];
                let flip = unit() < 0.5;
                let qt = if flip { psi(qr) } else { qr };
                let rw = near_line_within(qt, 1e9).map_or([1.0; 4], |x| x.1);
                let lm = -80.0 * unit() - 1.0;
                let kk = ellip_k_mc(lm.exp());
                // Lengths between the planar distance and 1.5 times it.
                let p0 = kk * (0.05 + 1.1 * unit());
                let l0 = qr[1].abs() * (1.0 + 0.5 * unit());
                let e0 = [lm, 4.0 * kk * unit(), p0, (2.0 * p0 / l0).ln()];
                let f = |w: &W| eresidual_weighted(fam, w, qt, rw);
                // Homotopy from the start's own end point to the target,
                // then Newton in the blown-up weights.
                let e1 = e_continuation(fam, e0, qt, 40).map_or(e0, |l| l.w);
                let Some((w, res, _)) = e_newton(fam, e1, 60, &f, rw) else {
                    continue;
                };
                if res <= 1e-10 && e_in_domain(fam, &w) {
                    conv += 1;
                    let l = e_length(fam, &w);
                    if (l - len_n).abs() <= 1e-8 * len_n {
                        same += 1;
                    }
                    assert!(
                        l >= len_n * (1.0 - 1e-9),
                        "shorter: {l} < {len_n} for {q:?}"
                    );
                }
            }
            // Every certified continuation from the six far members, and
            // from more (ελ₀ up to 2): off the cut locus the minimizer is
            // unique, so all certified lengths must agree.
            let opts = SolveOptions::default();
            let (eps, _) = near_line_within(qr, 0.3).unwrap();
            let mut lens = Vec::new();
            for f in [0.4, 0.2, 0.8, 0.1, 0.6, 1.2, 0.3, 0.5, 1.0, 1.6, 2.0] {
                if let Some((fam, e, _, _, _)) =
                    scale_continuation_from(qr, &|p| far_solve(tables, p, &opts), f / eps)
                {
                    lens.push(e_length(fam, &e));
                }
            }
            for l in &lens {
                assert!(
                    (l - len_n).abs() <= 1e-9 * len_n,
                    "certified {l} vs answer {len_n} for {q:?}"
                );
            }
            report.push((conv, same, lens.len()));
        }
        println!(
            "near the lines (brute force converged, same as answer, certified continuations): {report:?}"
        );
        assert!(cases == 5, "only {cases} arc answers in {tries} tries");
    }
}
