//! The acceptance test of a candidate in the covector chart: residual,
//! T > 0 and t ≤ t_cut, the last decided with a tolerance justified by the
//! conditioning of the cut time
//! (`docs/math/engel.md#cut-time`).

use super::newton::Lm;
use super::normal::W;
use crate::cut::cut_time;
use crate::exp::{Class, classify};
use crate::{Covector, prec};

/// t/t_cut of the normalized covector at unit time: 1/t_cut(θ, ĉ, α̂).
pub(super) fn ratio(w: W) -> f64 {
    let tc = cut_time(Covector::new(w[0], w[1], w[2]));
    if tc.is_finite() { 1.0 / tc } else { 0.0 }
}

/// The acceptance certificate of a unit-time start-chart point w = (θ, ĉ,
/// α̂, T): scaled residual ≤ [`prec::SOLVE_RESIDUAL`], T > 0 and
/// [`within_cut`].
pub(super) fn acceptable(l: &Lm) -> bool {
    l.res <= prec::SOLVE_RESIDUAL && l.w[3] > 0.0 && within_cut(l.w)
}

/// t ≤ t_cut(λ) for the unit-time covector λ = (θ, ĉ, α̂) of w, decided
/// with a tolerance justified by the conditioning of t_cut:
/// * t/t_cut(λ) ≤ 1 + [`prec::CUT_SLACK`] (going past a Maxwell time by
///   the relative amount s costs at most s in relative length, below the
///   length tolerance of the tests), or
/// * in C1, where t_cut is ill-conditioned next to the figure-eight
///   points, the test of [`crate::cut::c1_within_cut`] on the elliptic
///   coordinates (m_c, p = σt/2) of λ: p ≤ 2K(m_c)(1 + CUT_SLACK) and
///   f_z(p) ≥ −tol with tol the rounding bound of f_z at the computed
///   (m_c, p). There t_cut = 2p_z(k)/σ with p_z − 2K ≈ (6(2E − K))^{1/3}
///   (f_z has a double root at p = 2K, k = k₀), so the ratio t/t_cut
///   amplifies the rounding δm_c ≈ 1e-16 of m_c to
///   ≈ (δm_c)/(2E − K)^{2/3} (up to ≈ 5e-6), while f_z(p) itself moves
///   only by |∂f_z/∂m_c|·δm_c.
pub(super) fn within_cut(w: W) -> bool {
    if ratio(w) <= 1.0 + prec::CUT_SLACK {
        return true;
    }
    match classify(Covector::new(w[0], w[1], w[2])) {
        (Class::C1, Some((_, mc))) => crate::cut::c1_within_cut(mc, 0.5 * w[2].abs().sqrt()),
        _ => false,
    }
}
