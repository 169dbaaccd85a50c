//! The Reeds–Shepp car: `|u₁| = 1` (forward or backward), curvature
//! `|u₂| ≤ 1/R`, fixed final heading (Reeds & Shepp 1990).
//!
//! Shortest paths have at most five segments and two cusps. Reeds and Shepp
//! list 48 words in nine families (`|` is a cusp, `C_u` two arcs of equal
//! length `u`, `C_{π/2}` a quarter turn):
//!
//! | family | words | formula (RS 1990) |
//! |---|---|---|
//! | `C\|C\|C`, `C\|CC`, `CC\|C` | 12 | 8.3 `LpRmL` |
//! | `CSC` | 8 | 8.1 `LpSpLp`, 8.2 `LpSpRp` |
//! | `CC_u\|C_uC` | 4 | 8.7 `LpRupLumRm` |
//! | `C\|C_uC_u\|C` | 4 | 8.8 `LpRumLumRp` |
//! | `C\|C_{π/2}SC`, `CSC_{π/2}\|C` | 16 | 8.9 `LpRmSmLm`, 8.10 `LpRmSmRm` |
//! | `C\|C_{π/2}SC_{π/2}\|C` | 4 | 8.11 `LpRmSLmRp` |
//!
//! Each base formula solves one word for a goal `(x, y, φ)` in the
//! normalized frame; the other words of its family come from the symmetries
//! *time-flip* `(x, y, φ) ↦ (−x, y, −φ)` (all gears reversed),
//! *reflect* `(x, y, φ) ↦ (x, −y, −φ)` (left ↔ right) and, for the
//! three-arc and `C_{π/2}S` families, *backwards*
//! `(x, y, φ) ↦ (x cos φ + y sin φ, x sin φ − y cos φ, φ)` (the word read
//! in reverse). In all, 44 evaluations cover the 48 words (the sign of the
//! last arc of 8.3 decides between `C|C|C` and `C|CC`). Sussmann & Tang
//! (1991) reduced the sufficient set to 46 canonical families; the 48 words
//! here contain them.
//!
//! Robustness beyond the paper's formulas: sign tests have the slack
//! a named slack (`SIGN_TOL = 1e-10`) and snap tiny negatives to `0`; square roots and
//! inverse cosines of arguments a rounding error outside their domain are
//! clamped; both branches of the `τ` angle in 8.7/8.8 are tried; the goal on
//! the start's turning circle (where `polar` has no direction) gets the
//! single-arc reading too; and the candidate chosen is integrated and must
//! end within [`crate::prec::END_TOL`] of the goal, else the next is taken.

use crate::angle::wrap_pi;
use crate::error::Error;
use crate::path::{Candidates, Goal, Model, Path, Steer};
use crate::pose::{Pose, normalize_query};
use crate::prec::FEAS_TOL;
use crate::raw::{Raw, RawList, fast_hypot, nonneg, nonpos, polar, sqrt_diff_sq};
use std::f64::consts::{FRAC_PI_2, PI};

use Steer::{Left as L, Right as R, Straight as S};

/// Capacity of the raw candidate list (44 evaluations plus branch variants).
const CAP: usize = 64;

/// A cost for [`shortest_with_cost`]:
/// `forward length + reverse_factor · reverse length + gear_change · cusps`.
/// `Cost::default()` is the plain length.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Cost {
    /// Factor on the length driven backward (`≥ 0`, typically `≥ 1`).
    pub reverse_factor: f64,
    /// Penalty per gear change (cusp), in length units (`≥ 0`).
    pub gear_change: f64,
}

impl Default for Cost {
    fn default() -> Self {
        Cost {
            reverse_factor: 1.0,
            gear_change: 0.0,
        }
    }
}

impl Cost {
    fn check(&self) -> Result<(), Error> {
        let ok = |v: f64| v.is_finite() && v >= 0.0;
        if ok(self.reverse_factor) && ok(self.gear_change) {
            Ok(())
        } else {
            Err(Error::InvalidCost {
                reverse_factor: self.reverse_factor,
                gear_change: self.gear_change,
            })
        }
    }

    #[inline]
    fn of(&self, r: &Raw) -> f64 {
        let (f, b, c) = r.gear_stats();
        f + self.reverse_factor * b + self.gear_change * c as f64
    }
}

/// Collects candidates, applying the transformation of lengths for each
/// symmetry.
struct Out<S: Sink> {
    sink: S,
}

impl<S: Sink> Out<S> {
    #[inline]
    fn push(&mut self, steer: &[Steer], lens: &[f64], flip: bool, reflect: bool) {
        let mut r = Raw::new(steer, lens);
        if flip {
            for l in &mut r.lens {
                *l = -*l;
            }
        }
        if reflect {
            r = r.mirrored();
        }
        self.sink.push(r);
    }
}

/// Where generated candidates go: a list (all of them) or just the best by
/// some key (the hot path: no 64-entry list to fill).
trait Sink {
    fn push(&mut self, r: Raw);
}

impl<const N: usize> Sink for RawList<N> {
    #[inline]
    fn push(&mut self, r: Raw) {
        RawList::push(self, r);
    }
}

struct BestSink<K: Fn(&Raw) -> f64> {
    key: K,
    best: Option<(f64, Raw)>,
}

impl<K: Fn(&Raw) -> f64> Sink for BestSink<K> {
    #[inline]
    fn push(&mut self, r: Raw) {
        let k = (self.key)(&r);
        if k.is_finite() && self.best.is_none_or(|(b, _)| k < b) {
            self.best = Some((k, r));
        }
    }
}

// ---- the base formulas of Reeds & Shepp (1990), section 8 ----

/// 8.1 `L+S+L+`. Also the single-arc reading when the goal is on the start's
/// left circle (`u ≈ 0`, where the polar angle is noise).
#[inline]
fn lp_sp_lp(x: f64, y: f64, phi: f64, sp: f64, cp: f64, mut f: impl FnMut(f64, f64, f64)) {
    let (u, t) = polar(x - sp, y - 1.0 + cp);
    if let Some(t) = nonneg(t)
        && let Some(v) = nonneg(wrap_pi(phi - t))
    {
        f(t, u, v);
    }
    if u < 1e-6
        && let Some(v) = nonneg(wrap_pi(phi))
    {
        f(0.0, u, v);
    }
}

/// 8.2 `L+S+R+`.
#[inline]
fn lp_sp_rp(x: f64, y: f64, phi: f64, sp: f64, cp: f64, mut f: impl FnMut(f64, f64, f64)) {
    let (u1, t1) = polar(x + sp, y - 1.0 - cp);
    let Some(u) = sqrt_diff_sq(u1, 2.0) else {
        return;
    };
    let theta = 2.0f64.atan2(u);
    if let Some(t) = nonneg(wrap_pi(t1 + theta))
        && let Some(v) = nonneg(wrap_pi(t - phi))
    {
        f(t, u, v);
    }
}

/// 8.3 `L+R−L±`: `u ∈ [−π, 0]`, `t ≥ 0`, `v` of either sign.
#[inline]
fn lp_rm_l(x: f64, y: f64, phi: f64, sp: f64, cp: f64, mut f: impl FnMut(f64, f64, f64)) {
    let (u1, theta) = polar(x - sp, y - 1.0 + cp);
    if u1 > 4.0 * (1.0 + FEAS_TOL) {
        return;
    }
    let u = -2.0 * (0.25 * u1).min(1.0).asin();
    let v_of = |t: f64| wrap_pi(phi - t + u);
    if let Some(t) = nonneg(wrap_pi(theta + 0.5 * u + PI)) {
        f(t, u, v_of(t));
    }
}

/// The angles `τ, ω` of Reeds & Shepp's 8.7/8.8, both branches of `τ`
/// (the paper picks one by the sign of `2(cos δ − cos v − cos u) + 3`; a
/// rounding error there picks the wrong one, so both are returned and the
/// integration check decides).
#[inline]
fn tau_omega(u: f64, v: f64, xi: f64, eta: f64, phi: f64) -> [(f64, f64); 2] {
    let delta = wrap_pi(u - v);
    let a = u.sin() - delta.sin();
    let b = u.cos() - delta.cos() - 1.0;
    let t1 = (eta * a - xi * b).atan2(xi * a + eta * b);
    let t2 = 2.0 * (delta.cos() - v.cos() - u.cos()) + 3.0;
    let (first, second) = if t2 < 0.0 {
        (t1 + PI, t1)
    } else {
        (t1, t1 + PI)
    };
    let tau1 = wrap_pi(first);
    let tau2 = wrap_pi(second);
    [
        (tau1, wrap_pi(tau1 - u + v - phi)),
        (tau2, wrap_pi(tau2 - u + v - phi)),
    ]
}

/// 8.7 `L+R+_u L−_u R−`: lengths `(t, u, −u, v)`.
#[inline]
fn lp_rup_lum_rm(x: f64, y: f64, phi: f64, sp: f64, cp: f64, mut f: impl FnMut(f64, f64, f64)) {
    let (xi, eta) = (x + sp, y - 1.0 - cp);
    let rho = 0.25 * (2.0 + fast_hypot(xi, eta));
    if rho > 1.0 + FEAS_TOL {
        return;
    }
    let u = rho.min(1.0).acos();
    for (t, v) in tau_omega(u, -u, xi, eta, phi) {
        if let (Some(t), Some(v)) = (nonneg(t), nonpos(v)) {
            f(t, u, v);
        }
    }
}

/// 8.8 `L+R−_u L−_u R+`: lengths `(t, u, u, v)`, `u ∈ [−π/2, 0]`.
#[inline]
fn lp_rum_lum_rp(x: f64, y: f64, phi: f64, sp: f64, cp: f64, mut f: impl FnMut(f64, f64, f64)) {
    let (xi, eta) = (x + sp, y - 1.0 - cp);
    let rho = (20.0 - xi * xi - eta * eta) / 16.0;
    if !(-FEAS_TOL..=1.0 + FEAS_TOL).contains(&rho) {
        return;
    }
    let u = -rho.clamp(0.0, 1.0).acos();
    for (t, v) in tau_omega(u, u, xi, eta, phi) {
        if let (Some(t), Some(v)) = (nonneg(t), nonneg(v)) {
            f(t, u, v);
        }
    }
}

/// 8.9 `L+R−_{π/2}S−L−`: lengths `(t, −π/2, u, v)`.
#[inline]
fn lp_rm_sm_lm(x: f64, y: f64, phi: f64, sp: f64, cp: f64, mut f: impl FnMut(f64, f64, f64)) {
    let (rho, theta) = polar(x - sp, y - 1.0 + cp);
    let Some(r) = sqrt_diff_sq(rho, 2.0) else {
        return;
    };
    let u = 2.0 - r;
    if let Some(t) = nonneg(wrap_pi(theta + r.atan2(-2.0)))
        && let Some(u) = nonpos(u)
        && let Some(v) = nonpos(wrap_pi(phi - FRAC_PI_2 - t))
    {
        f(t, u, v);
    }
}

/// 8.10 `L+R−_{π/2}S−R−`: lengths `(t, −π/2, u, v)`.
#[inline]
fn lp_rm_sm_rm(x: f64, y: f64, phi: f64, sp: f64, cp: f64, mut f: impl FnMut(f64, f64, f64)) {
    let (xi, eta) = (x + sp, y - 1.0 - cp);
    let (rho, theta) = polar(-eta, xi);
    if rho < 2.0 * (1.0 - FEAS_TOL) {
        return;
    }
    let t = theta;
    if let Some(t) = nonneg(t)
        && let Some(u) = nonpos(2.0 - rho)
        && let Some(v) = nonpos(wrap_pi(t + FRAC_PI_2 - phi))
    {
        f(t, u, v);
    }
}

/// 8.11 `L+R−_{π/2}S−L−_{π/2}R+`: lengths `(t, −π/2, u, −π/2, v)`.
#[inline]
fn lp_rm_s_lm_rp(x: f64, y: f64, phi: f64, sp: f64, cp: f64, mut f: impl FnMut(f64, f64, f64)) {
    let (xi, eta) = (x + sp, y - 1.0 - cp);
    let rho = fast_hypot(xi, eta);
    let Some(r) = sqrt_diff_sq(rho, 2.0) else {
        return;
    };
    let u = 4.0 - r;
    let Some(u) = nonpos(u) else { return };
    let t = wrap_pi(((4.0 - u) * xi - 2.0 * eta).atan2(-2.0 * xi + (u - 4.0) * eta));
    if let Some(t) = nonneg(t)
        && let Some(v) = nonneg(wrap_pi(t - phi))
    {
        f(t, u, v);
    }
}

/// The four symmetric queries: (x, y, φ, time-flip, reflect).
#[inline]
#[allow(clippy::type_complexity)]
fn symmetries(
    x: f64,
    y: f64,
    phi: f64,
    sp: f64,
    cp: f64,
) -> [(f64, f64, f64, f64, f64, bool, bool); 4] {
    // sin is odd: sin(−φ) = −sin φ, so no trigonometry is repeated.
    [
        (x, y, phi, sp, cp, false, false),
        (-x, y, -phi, -sp, cp, true, false),
        (x, -y, -phi, -sp, cp, false, true),
        (-x, -y, phi, sp, cp, true, true),
    ]
}

/// All raw candidates for the normalized goal `g`.
fn raw_candidates(goal: &Goal) -> RawList<CAP> {
    generate(goal, RawList::new())
}

/// Evaluate all 44 formulas for the normalized goal into `sink`.
fn generate<S: Sink>(goal: &Goal, sink: S) -> S {
    let (g, sp, cp) = (goal.pose, goal.sp, goal.cp);
    let mut out = Out { sink };
    let (x, y, phi) = (g.x, g.y, g.theta);
    let (xb, yb) = (x * cp + y * sp, x * sp - y * cp);
    let o = &mut out;
    for (x, y, phi, sp, cp, fl, rf) in symmetries(x, y, phi, sp, cp) {
        // CSC
        lp_sp_lp(x, y, phi, sp, cp, |t, u, v| {
            o.push(&[L, S, L], &[t, u, v], fl, rf)
        });
        lp_sp_rp(x, y, phi, sp, cp, |t, u, v| {
            o.push(&[L, S, R], &[t, u, v], fl, rf)
        });
        // CCC
        lp_rm_l(x, y, phi, sp, cp, |t, u, v| {
            o.push(&[L, R, L], &[t, u, v], fl, rf)
        });
        // CCCC
        lp_rup_lum_rm(x, y, phi, sp, cp, |t, u, v| {
            o.push(&[L, R, L, R], &[t, u, -u, v], fl, rf)
        });
        lp_rum_lum_rp(x, y, phi, sp, cp, |t, u, v| {
            o.push(&[L, R, L, R], &[t, u, u, v], fl, rf)
        });
        // CCSC
        lp_rm_sm_lm(x, y, phi, sp, cp, |t, u, v| {
            o.push(&[L, R, S, L], &[t, -FRAC_PI_2, u, v], fl, rf)
        });
        lp_rm_sm_rm(x, y, phi, sp, cp, |t, u, v| {
            o.push(&[L, R, S, R], &[t, -FRAC_PI_2, u, v], fl, rf)
        });
        // CCSCC
        lp_rm_s_lm_rp(x, y, phi, sp, cp, |t, u, v| {
            o.push(&[L, R, S, L, R], &[t, -FRAC_PI_2, u, -FRAC_PI_2, v], fl, rf)
        });
    }
    // Backwards: the same words read in reverse.
    for (x, y, phi, sp, cp, fl, rf) in symmetries(xb, yb, phi, sp, cp) {
        lp_rm_l(x, y, phi, sp, cp, |t, u, v| {
            o.push(&[L, R, L], &[v, u, t], fl, rf)
        });
        lp_rm_sm_lm(x, y, phi, sp, cp, |t, u, v| {
            o.push(&[L, S, R, L], &[v, u, -FRAC_PI_2, t], fl, rf)
        });
        lp_rm_sm_rm(x, y, phi, sp, cp, |t, u, v| {
            o.push(&[R, S, R, L], &[v, u, -FRAC_PI_2, t], fl, rf)
        });
    }
    out.sink
}

/// The shortest Reeds–Shepp path from `start` to `goal` with minimal turning
/// radius `radius`.
///
/// # Errors
/// [`Error::NonFinitePose`], [`Error::InvalidRadius`], [`Error::Overflow`]
/// for bad input; [`Error::NoPath`] never in practice (it would be a bug).
///
/// # Example
/// ```
/// use hitch_car::{Pose, reeds_shepp};
/// // Parallel parking one car width to the left.
/// let p = reeds_shepp::shortest(Pose::new(0.0, 0.0, 0.0), Pose::new(0.0, 1.0, 0.0), 1.0)?;
/// assert!(p.cusps() >= 1);
/// assert!(p.end_pose().distance(Pose::new(0.0, 1.0, 0.0)) < 1e-9);
/// println!("{} {:.4}", p.word(), p.length());
/// # Ok::<(), hitch_car::Error>(())
/// ```
pub fn shortest(start: Pose, goal: Pose, radius: f64) -> Result<Path, Error> {
    let g = normalize_query(start, goal, radius)?;
    best(g, |r| r.total)?.to_path(start, radius, Model::ReedsShepp)
}

fn best(g: Pose, key: impl Fn(&Raw) -> f64) -> Result<Raw, Error> {
    let goal = Goal::new(g);
    // Hot path: keep only the best candidate while generating; it almost
    // always passes the end check.
    let sink = generate(
        &goal,
        BestSink {
            key: &key,
            best: None,
        },
    );
    if let Some((_, r)) = sink.best
        && r.verify(&goal)
    {
        return Ok(r);
    }
    // Otherwise all candidates, tried in increasing order of the key.
    let mut list = raw_candidates(&goal);
    list.best_by(key, |r| r.verify(&goal)).ok_or(Error::NoPath {
        x: g.x,
        y: g.y,
        theta: g.theta,
    })
}

/// The Reeds–Shepp distance (the length of [`shortest`]).
pub fn distance(start: Pose, goal: Pose, radius: f64) -> Result<f64, Error> {
    shortest(start, goal, radius).map(|p| p.length())
}

/// The Reeds–Shepp word of least [`Cost`]: `forward length + reverse_factor
/// · reverse length + gear_change · cusps`, over the same 48 words (the
/// choice Nav2's and OMPL's users ask for). With `Cost::default()` this is
/// [`shortest`].
///
/// This minimizes the cost over the words that are optimal for *length*; a
/// path outside the 48 words (e.g. a long forward detour) could have a
/// smaller penalized cost and is not searched.
///
/// # Errors
/// As [`shortest`], plus [`Error::InvalidCost`] for negative or non-finite
/// weights.
pub fn shortest_with_cost(start: Pose, goal: Pose, radius: f64, cost: Cost) -> Result<Path, Error> {
    cost.check()?;
    let g = normalize_query(start, goal, radius)?;
    best(g, |r| cost.of(r))?.to_path(start, radius, Model::ReedsShepp)
}

/// Every word that reaches the goal (one path per distinct word, the
/// shortest), verified by integration, sorted by length. At most 48.
pub fn candidates(start: Pose, goal: Pose, radius: f64) -> Result<Candidates<48>, Error> {
    let g = normalize_query(start, goal, radius)?;
    let goal = Goal::new(g);
    let list = raw_candidates(&goal);
    let mut verified: Vec<Path> = Vec::with_capacity(CAP);
    for r in list.as_slice() {
        if r.verify(&goal) {
            verified.push(r.to_path(start, radius, Model::ReedsShepp)?);
        }
    }
    verified.sort_by(|a, b| a.length().total_cmp(&b.length()));
    let mut out = Candidates::new();
    let mut seen: Vec<crate::path::Word> = Vec::new();
    for p in verified {
        let w = p.word();
        if !seen.contains(&w) {
            seen.push(w);
            out.push(p);
        }
    }
    Ok(out)
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact values are the point of these tests
mod tests {
    use super::*;

    #[test]
    fn identity_is_zero() {
        let p = shortest(Pose::new(1.0, 2.0, 3.0), Pose::new(1.0, 2.0, 3.0), 1.0).unwrap();
        assert_eq!(p.length(), 0.0);
        assert_eq!(p.cusps(), 0);
    }

    #[test]
    fn straight_back() {
        let p = shortest(Pose::ORIGIN, Pose::new(-3.0, 0.0, 0.0), 1.0).unwrap();
        assert!((p.length() - 3.0).abs() < 1e-12, "{p}");
        assert_eq!(p.reverse_length(), p.length());
    }

    #[test]
    fn quarter_turns_both_ways() {
        let p = shortest(Pose::ORIGIN, Pose::new(1.0, 1.0, FRAC_PI_2), 1.0).unwrap();
        assert!((p.length() - FRAC_PI_2).abs() < 1e-12, "{p}");
        let p = shortest(Pose::ORIGIN, Pose::new(-1.0, 1.0, -FRAC_PI_2), 1.0).unwrap();
        assert!((p.length() - FRAC_PI_2).abs() < 1e-12, "{p}");
    }

    #[test]
    fn cost_prefers_forward() {
        let s = Pose::ORIGIN;
        let g = Pose::new(-0.5, 0.0, 0.0);
        let plain = shortest(s, g, 1.0).unwrap();
        assert!((plain.length() - 0.5).abs() < 1e-12);
        let c = Cost {
            reverse_factor: 100.0,
            gear_change: 0.0,
        };
        let p = shortest_with_cost(s, g, 1.0, c).unwrap();
        assert!(p.reverse_length() < 0.5, "{p}");
        assert!(p.reaches(g, 1e-10));
        assert!(
            shortest_with_cost(
                s,
                g,
                1.0,
                Cost {
                    reverse_factor: -1.0,
                    gear_change: 0.0
                }
            )
            .is_err()
        );
    }
}
