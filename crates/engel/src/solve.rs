//! The inverse problem: the optimal geodesic from 0 to a target q₁ (digest §8).
//!
//! ## Algorithm
//! 1. **Normalize** by the dilation: L = N(q₁) (the homogeneous norm of
//!    [`crate::group::homogeneous_norm`]), q̂ = δ_{1/L} q₁ with N(q̂) = 1.
//! 2. **Reduce** by the isometric symmetries ε₃ and ψ (no time reversal
//!    needed) to x̂ ≥ 0, ẑ ≥ 0.
//! 3. **Unknowns** w = (θ, ĉ, α̂, T): the covector of the unit-time map
//!    G(θ, ĉ, α̂) = Exp(θ, ĉ, α̂, 1) and the length T, with
//!    Exp(θ, ĉ/T, α̂/T², T) = δ_T G(θ, ĉ, α̂). This is the §8 system
//!    (Y x₁ = X y₁, …) with σ and the dilation kept as an unknown instead of
//!    divided out, so that x₁ = 0 is not special, and in the
//!    dilation-normalized covector chart, which is analytic across all the
//!    classes C1–C7 (Newton never has to switch between the (k, τ, p)
//!    charts of C1 and C2 at the separatrix or at α = 0).
//! 4. **Starts**: a table (built once, lazily, by [`std::sync::OnceLock`])
//!    of ≈ 2·10⁵ geodesics sampled in the optimal domain in the elliptic
//!    coordinates of §4.1 — C1: k, τ ∈ [0, 4K), p ∈ (0, p₁(k)]; C2: k, s,
//!    τ ∈ [0, 2K), p ∈ (0, K] — mapped into the reduced region by ε₃, ψ and
//!    bucketed on a grid of the normalized end points (x̂, ŷ, ẑ, sign v̂).
//! 5. **Refine** by Levenberg–Marquardt with the analytic (dual-number)
//!    Jacobian from the nearest table entries first; if none converges
//!    inside the optimal domain, wider rings of cells are tried in parallel
//!    with rayon (results sorted by (length, start index), never by
//!    arrival, so the answer is the same on any number of threads).
//! 6. **Accept** a candidate when its scaled residual is ≤
//!    [`prec::SOLVE_RESIDUAL`] and T ≤ t_cut(λ)(1 + [`prec::CUT_SLACK`])
//!    or, in C1, when its elliptic coordinates (m_c, p = σT/2) pass
//!    p ≤ 2K(1 + CUT_SLACK) and f_z(p) ≥ −tol, tol = 64 ε_mach (1 + p +
//!    |∂f_z/∂m_c| + |∂f_z/∂p| p) the rounding bound of f_z
//!    (`cut::c1_within_cut`; p ≤ p₁ ⟺ p ≤ K or f_z(p) ≥ 0 on (0, 2K]).
//!    The second form is needed next to the figure-eight points: f_z has
//!    a double root at k = k₀, p = 2K, so p_z − 2K ≈ (6(2E − K))^{1/3}
//!    and the ratio T/t_cut amplifies the rounding of k (δm_c ≈ 1e-16) to
//!    δm_c/(2E − K)^{2/3}; the optimal geodesics to (ε, 0, 0, 1) lie
//!    exactly at the cut time (ε₁ Maxwell set) with 2E − K ∝ ε³, and the
//!    old test rejected them from ε ≈ 1e-3 on. f_z(p) itself moves only by
//!    |∂f_z/∂m_c| δm_c there. Since a geodesic is optimal exactly up to
//!    its cut time, an accepted candidate is a minimizer; off the cut
//!    locus it is the unique one.
//! 7. **Special cases**: the origin (length 0); (0, 0, 0, v) by the
//!    figure-eight family (k₀, T = 4K(k₀)/σ, σ³ = 8E(k₀)/(3|v|), a
//!    continuum of minimizers — one is returned, with phase u₀ = 0);
//!    targets with x̂ = 0 or ẑ = 0 (to [`prec::MAXWELL_ZERO`]) are checked
//!    for the ε₂ / ε₁ (and ε₃) partners, which [`solve_all`] returns: the
//!    image's midpoint state is the answer's reflected (ε₁: (θ, −c), ε₂:
//!    (−θ, c), ε₃: (−θ, −c) at ℓ/2), for elliptic-chart arcs the phase
//!    images τ ↦ 2K − τ, −τ, τ + 2K; an image is kept when it reaches the
//!    target and differs from the answer.
//! 8. **Next to the figure-eight points** (max(|x̂|, |ŷ|, |ẑ|^{1/2}) < 0.3;
//!    up to 0.6 after the nearest table starts) the phase shootings of
//!    `solve::fig8` run before the table starts:
//!    at k ≈ k₀, p ≈ 2K the whole phase family ends near the same point,
//!    so the covector chart is nearly singular there.

use crate::cut::{cut_time, k0};
use crate::exp::{
    Class, Fam, classify, controls, elliptic_covector, elliptic_end, exp_map, unit_map, wrap,
};
use crate::group::{Point, Symmetry, homogeneous_norm};
use crate::prec;
use crate::{Covector, EngelError};
use hitch_elliptic::{Parameter, ellip_e_mc, ellip_k_mc};
use rayon::prelude::*;
use std::f64::consts::PI;
use std::sync::OnceLock;

mod fig8;
mod glued;
mod line;

/// How many optimal geodesics end at the target.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Multiplicity {
    /// Exactly one (the target is not on the cut locus, or it is but the
    /// symmetric images coincide).
    Unique,
    /// Finitely many (a Maxwell point): [`solve_all`] returns all of them.
    Finite(usize),
    /// A one-parameter family (the figure-eights to (0, 0, 0, v)): one member
    /// is returned, the others differ by the phase of the pendulum.
    Continuum,
}

/// The certificate of a solved geodesic.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Certificate {
    /// max_i |Exp(λ, ℓ)_i − q_i| / N(q)^{w_i}, weights (1, 1, 2, 3).
    pub residual: f64,
    /// The class of λ.
    pub class: Class,
    /// The modulus k (C1, C2; 1 on C3, 0 on C4).
    pub modulus: Option<f64>,
    /// The cut time t_cut(λ) (may be +∞).
    pub cut_time: f64,
    /// ℓ / t_cut(λ) ∈ [0, 1] (up to [`prec::CUT_SLACK`]) as computed from
    /// λ. Next to the figure-eight points (k ≈ k₀, p ≈ 2K) t_cut(λ) is
    /// ill-conditioned (p_z − 2K ∝ (2E − K)^{1/3}) and this ratio can
    /// exceed 1 by the amplified rounding of k (measured: 1 ± 2e-10 at
    /// (1e-3, 0, 0, 1), 1 + 5.7e-8 at (1e-4, 0, 0, 1), 1 + 2.7e-6 at
    /// (1e-6, 0, 0, 1), where the minimizers sit exactly at the cut time);
    /// the answer was then certified by the well-conditioned test
    /// f_z(p) ≥ −tol (module docs, step 6).
    pub t_over_tcut: f64,
    /// Levenberg–Marquardt iterations of the accepted start.
    pub iterations: usize,
    /// Number of starts tried.
    pub starts: usize,
    /// How many minimizers end at the target.
    pub multiplicity: Multiplicity,
}

/// An optimal geodesic from 0 to a target: initial covector λ and length ℓ.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Geodesic {
    covector: Covector,
    /// The pendulum state at the midpoint ℓ/2 (the representation used by
    /// [`Geodesic::controls_at`] and [`Geodesic::point_at`]: near the
    /// abnormal lines the arc lingers at the unstable equilibrium and the
    /// initial covector amplifies its rounding by e^{σℓ}, the midpoint state
    /// only by e^{σℓ/2} in each direction).
    midpoint: Covector,
    length: f64,
    target: Point,
    certificate: Certificate,
    /// The elliptic-chart representation of arcs too close to the
    /// separatrix for the midpoint state (σℓ ≳ 30; see [`EArc`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    arc: Option<EArc>,
}

/// An arc in the elliptic chart (ln m_c, τ, p, ln σ) of a normalized,
/// reduced target: q(t) = L·R·F·δ_{1/σ} E(ln m_c, τ − p + p t/ℓ, p t/ℓ),
/// E = [`crate::exp::elliptic_end`] (σ = 1, from the origin), F = ψ if
/// `flip`, R the reduction `red`, L the dilation by `scale`; the phase at
/// time t is u = τ − p + 2p t/ℓ (C1: sin(θ/2) = k sn u; C2: w = u).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
struct EArc {
    /// 0 for C1, ±1 for C2 with that direction.
    fam: i8,
    e: [f64; 4],
    flip: bool,
    /// 0 = Id, 1 = ε₃, 2 = ψ, 3 = ψε₃.
    red: u8,
    scale: f64,
    /// A glued-chart arc ([`glued`]): `e` is then (s₁, s₂, G, ln σ) and
    /// this the sign class (first soliton's sign, same swing); `fam` is
    /// unused.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    glue: Option<(f64, bool)>,
}

impl EArc {
    fn family(&self) -> Fam {
        if self.fam == 0 {
            Fam::C1
        } else {
            Fam::C2(f64::from(self.fam))
        }
    }
    /// Controls' sign map of the flip and the reduction.
    fn control_map(&self, u: (f64, f64)) -> (f64, f64) {
        let (mut a, mut b) = u;
        if self.flip {
            (a, b) = (-a, -b);
        }
        match self.red {
            1 => (-a, b),
            2 => (-a, -b),
            3 => (a, -b),
            _ => (a, b),
        }
    }
    fn point_map(&self, q: Point) -> Point {
        let psi = |p: Point| [-p[0], -p[1], p[2], -p[3]];
        let mut q = if self.flip { psi(q) } else { q };
        q = match self.red {
            1 => [-q[0], q[1], -q[2], q[3]],
            2 => psi(q),
            3 => [q[0], -q[1], -q[2], -q[3]],
            _ => q,
        };
        let l = self.scale;
        [q[0] * l, q[1] * l, q[2] * l * l, q[3] * l * l * l]
    }
    fn point_at_fraction(&self, f: f64) -> Option<Point> {
        if let Some((first, same)) = self.glue {
            let g = glued::Glue { first, same };
            return Some(self.point_map(glued::glued_point_at(g, &self.e, f)?));
        }
        let [lm, tau, p, ls] = self.e;
        let pt = p * f;
        if pt == 0.0 {
            return Some([0.0; 4]);
        }
        let (g, _) = crate::exp::elliptic_end(self.family(), lm, tau - p + pt, pt)?;
        let s = (-ls).exp();
        Some(self.point_map([g[0] * s, g[1] * s, g[2] * s * s, g[3] * s * s * s]))
    }
    fn controls_at_fraction(&self, f: f64) -> Option<(f64, f64)> {
        if let Some((first, same)) = self.glue {
            let g = glued::Glue { first, same };
            let (th, _) = glued::glued_state_at(g, &self.e, f);
            let (s, c) = th.sin_cos();
            return Some(self.control_map((-s, c)));
        }
        let [lm, tau, p, _] = self.e;
        let (th, _, _) = elliptic_covector(self.family(), lm.exp(), tau - p + 2.0 * p * f)?;
        let (s, c) = th.sin_cos();
        Some(self.control_map((-s, c)))
    }
}

impl Geodesic {
    /// The length ℓ (= the time of the unit-speed parametrization), the
    /// sub-Riemannian distance from 0 to the target.
    pub fn length(&self) -> f64 {
        self.length
    }
    /// The initial covector λ = (θ, c, α).
    pub fn covector(&self) -> Covector {
        self.covector
    }
    /// The target end point as given.
    pub fn target(&self) -> Point {
        self.target
    }
    /// The certificate (residual, class, t/t_cut, iterations, multiplicity).
    pub fn certificate(&self) -> &Certificate {
        &self.certificate
    }
    /// The pendulum state (θ, c, α) at the midpoint t = ℓ/2.
    pub fn midpoint_state(&self) -> Covector {
        self.midpoint
    }
    /// The unit-speed controls (u₁, u₂)(t) = (−sin θ_t, cos θ_t), t clamped
    /// to [0, ℓ]. Evaluated from the midpoint state: θ_t is the pendulum
    /// run forward from ℓ/2 for t ≥ ℓ/2, and for t < ℓ/2 the reversed
    /// pendulum (θ + π, −c, −α) run for ℓ/2 − t, minus π.
    pub fn controls_at(&self, t: f64) -> (f64, f64) {
        let t = clamp_t(t, self.length);
        if let Some(a) = &self.arc {
            return a
                .controls_at_fraction(t / self.length)
                .unwrap_or((f64::NAN, f64::NAN));
        }
        let h = 0.5 * self.length;
        if t >= h {
            controls(self.midpoint, t - h)
        } else {
            let (u1, u2) = controls(reversed(self.midpoint), h - t);
            (-u1, -u2)
        }
    }
    /// The point q(t) = Exp(λ, t), t clamped to [0, ℓ] (NaN only if t is
    /// NaN), evaluated from the midpoint state:
    /// q(t) = γ(−ℓ/2)⁻¹ · γ(t − ℓ/2) with γ(s) = Exp(λ_mid, s) and
    /// γ(−s) = Exp((θ_mid + π, −c_mid, −α), s).
    pub fn point_at(&self, t: f64) -> Point {
        if let Some(a) = &self.arc {
            let t = clamp_t(t, self.length);
            return a
                .point_at_fraction(t / self.length)
                .unwrap_or([f64::NAN; 4]);
        }
        mid_point_at(self.midpoint, self.length, t).unwrap_or([f64::NAN; 4])
    }
}

/// The time-reversed pendulum state: γ(−t) of λ is γ(t) of (θ + π, −c, −α).
fn reversed(l: Covector) -> Covector {
    Covector::new(l.theta + PI, -l.c, -l.alpha)
}

fn mid_point_at(mid: Covector, len: f64, t: f64) -> Option<Point> {
    let t = clamp_t(t, len);
    if t.is_nan() {
        return None;
    }
    let h = 0.5 * len;
    let back = exp_map(reversed(mid), h).ok()?;
    let here = if t >= h {
        exp_map(mid, t - h).ok()?
    } else {
        exp_map(reversed(mid), h - t).ok()?
    };
    Some(crate::group::product(crate::group::inverse(back), here))
}

/// The midpoint state of the geodesic of λ with length ℓ.
fn midpoint_of(cov: Covector, len: f64) -> Covector {
    let (th, c) = crate::exp::pendulum_state(cov, 0.5 * len);
    Covector::new(wrap(th), c, cov.alpha)
}

fn clamp_t(t: f64, l: f64) -> f64 {
    if t.is_nan() { t } else { t.clamp(0.0, l) }
}

/// Options of the solver ([`solve_with`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveOptions {
    /// Maximum Levenberg–Marquardt iterations per start.
    pub max_iterations: usize,
    /// Use rayon for the wide multi-start stage (results are identical
    /// either way).
    pub parallel: bool,
}

impl Default for SolveOptions {
    fn default() -> Self {
        Self {
            max_iterations: 60,
            parallel: true,
        }
    }
}

// ---------------------------------------------------------------------------
// Normalized problem.

/// Unknowns (θ, ĉ, α̂, T).
type W = [f64; 4];

fn normalize(q: Point) -> Option<(f64, Point)> {
    let l = homogeneous_norm(q);
    if !(l.is_finite() && l > 0.0) {
        return None;
    }
    let qh = [q[0] / l, q[1] / l, q[2] / l / l, q[3] / l / l / l];
    if qh.iter().all(|v| v.is_finite()) {
        Some((l, qh))
    } else {
        None
    }
}

/// Reduction to x ≥ 0, z ≥ 0: which isometry was applied.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Red {
    Id,
    Eps3,
    Psi,
    PsiEps3,
}

fn reduce(q: Point) -> (Red, Point) {
    let [x, y, z, v] = q;
    match (x < 0.0, z < 0.0) {
        (false, false) => (Red::Id, q),
        (true, true) => (Red::Eps3, [-x, y, -z, v]),
        (true, false) => (Red::Psi, [-x, -y, z, -v]),
        (false, true) => (Red::PsiEps3, [x, -y, -z, -v]),
    }
}

/// Covector of the original problem from the reduced one (same maps: each
/// reduction is an involution acting on (θ, c, α) pointwise).
fn unreduce(r: Red, w: W) -> W {
    let [th, c, a, t] = w;
    match r {
        Red::Id => w,
        Red::Eps3 => [-th, -c, a, t],
        Red::Psi => [th + PI, c, -a, t],
        Red::PsiEps3 => [-th - PI, -c, -a, t],
    }
}

fn residual_of(w: W, q: Point) -> Option<(Point, [Point; 4])> {
    let [th, c, a, t] = w;
    let (g, j) = unit_map(th, c, a)?;
    let s = [t, t, t * t, t * t * t];
    let r = [
        s[0] * g[0] - q[0],
        s[1] * g[1] - q[1],
        s[2] * g[2] - q[2],
        s[3] * g[3] - q[3],
    ];
    let mut jac = [[0.0; 4]; 4];
    for (col, jc) in jac.iter_mut().zip(j.iter()) {
        for i in 0..4 {
            col[i] = s[i] * jc[i];
        }
    }
    jac[3] = [g[0], g[1], 2.0 * t * g[2], 3.0 * t * t * g[3]];
    Some((r, jac))
}

fn norm_inf(r: &Point) -> f64 {
    r.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// One Newton step `d` solving `J d = −r` for a 4 × 4 Jacobian given by its
/// columns `j[k] = ∂r/∂w_k`, with column equilibration (each column scaled
/// by 1/‖column‖∞ before the LU solve, the step scaled back after): the
/// columns of the blown-up Jacobians differ by many orders of magnitude.
/// `None` when the scaled matrix is singular.
fn scaled_newton_step(j: &[Point; 4], r: &Point) -> Option<[f64; 4]> {
    use nalgebra::{Matrix4, Vector4};
    let mut cs = [1.0; 4];
    for (k, col) in j.iter().enumerate() {
        let n = norm_inf(col);
        if n > 0.0 && n.is_finite() {
            cs[k] = 1.0 / n;
        }
    }
    let jm = Matrix4::from_fn(|i, k| j[k][i] * cs[k]);
    let d = jm.lu().solve(&Vector4::from_fn(|i, _| -r[i]))?;
    Some([d[0] * cs[0], d[1] * cs[1], d[2] * cs[2], d[3] * cs[3]])
}

struct Lm {
    w: W,
    res: f64,
    iterations: usize,
}

/// Levenberg–Marquardt on r(w) = δ_T G(θ, ĉ, α̂) − q.
fn lm(w0: W, q: Point, max_it: usize) -> Option<Lm> {
    lm_weighted(w0, q, max_it, [1.0; 4])
}

/// Row-weighted residual (the blow-up near the abnormal lines).
fn residual_w(w: W, q: Point, rw: [f64; 4]) -> Option<(Point, [Point; 4])> {
    let (mut r, mut j) = residual_of(w, q)?;
    for i in 0..4 {
        r[i] *= rw[i];
        for col in j.iter_mut() {
            col[i] *= rw[i];
        }
    }
    Some((r, j))
}

/// Levenberg–Marquardt on diag(rw) r(w); the returned `res` is unweighted.
fn lm_weighted(w0: W, q: Point, max_it: usize, rw: [f64; 4]) -> Option<Lm> {
    lm_core(w0, max_it, rw, |w| residual_w(*w, q, rw), 3, true)
}

/// Levenberg–Marquardt on a residual function `f` (already weighted by
/// `rw`); unknown `pos` must stay positive; `wrap0` wraps w[0] at the end.
fn lm_core<F>(w0: W, max_it: usize, rw: [f64; 4], f: F, pos: usize, wrap0: bool) -> Option<Lm>
where
    F: Fn(&W) -> Option<(Point, [Point; 4])>,
{
    use nalgebra::{Matrix4, Vector4};
    let unweighted = |r: &Point| -> f64 { (0..4).fold(0.0, |m, i| m.max((r[i] / rw[i]).abs())) };
    let mut w = w0;
    let (mut r, mut j) = f(&w)?;
    let mut cost = norm_inf(&r);
    let mut mu = 1e-6;
    let mut it = 0;
    while it < max_it {
        it += 1;
        if unweighted(&r) <= 1e-15 {
            break;
        }
        let jm = Matrix4::from_fn(|i, k| j[k][i]);
        let rv = Vector4::from_fn(|i, _| r[i]);
        let jtj = jm.transpose() * jm;
        let g = jm.transpose() * rv;
        let mut accepted = false;
        for _ in 0..12 {
            let mut a = jtj;
            for d in 0..4 {
                a[(d, d)] += mu * (jtj[(d, d)] + 1e-12);
            }
            let Some(step) = a.lu().solve(&(-g)) else {
                mu *= 10.0;
                continue;
            };
            // Trust region on the step, and T > 0.
            let mut sc = 1.0_f64;
            let size = step.amax();
            let lim = 2.0 + 0.5 * w[1].abs().max(w[2].abs().sqrt());
            if size > lim {
                sc = lim / size;
            }
            let mut nw = [
                w[0] + sc * step[0],
                w[1] + sc * step[1],
                w[2] + sc * step[2],
                w[3] + sc * step[3],
            ];
            if nw[pos] <= 0.0 {
                nw[pos] = 0.5 * w[pos];
            }
            if let Some((nr, nj)) = f(&nw) {
                let nc = norm_inf(&nr);
                if nc < cost || unweighted(&nr) <= 1e-15 {
                    let small = (0..4).all(|i| (nw[i] - w[i]).abs() <= 1e-15 * (1.0 + w[i].abs()));
                    w = nw;
                    r = nr;
                    j = nj;
                    cost = nc;
                    mu = (mu / 5.0).max(1e-12);
                    accepted = true;
                    if small {
                        if wrap0 {
                            w[0] = wrap(w[0]);
                        }
                        return Some(Lm {
                            w,
                            res: unweighted(&r),
                            iterations: it,
                        });
                    }
                    break;
                }
            }
            mu *= 8.0;
        }
        if !accepted {
            break;
        }
    }
    if wrap0 {
        w[0] = wrap(w[0]);
    }
    Some(Lm {
        w,
        res: unweighted(&r),
        iterations: it,
    })
}

// ---------------------------------------------------------------------------
// The elliptic chart (ℓ = ln m_c, τ, p, ln σ) near the separatrix.

const FAMS: [Fam; 3] = [Fam::C1, Fam::C2(1.0), Fam::C2(-1.0)];

struct ETable {
    fam: Vec<u8>,
    level: Vec<u8>,
    e: Vec<W>,
    keys: Vec<Point>,
}

fn etable() -> &'static ETable {
    static T: OnceLock<ETable> = OnceLock::new();
    T.get_or_init(|| {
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
    })
}

const WEIGHTS: [f64; 4] = [1.0, 1.0, 2.0, 3.0];

/// Target continuation in the elliptic chart from e₀ (which reaches its own
/// model point κ₀ exactly) to q along κ₀ → q, halving steps on failure.
fn e_continuation(fam: Fam, e0: W, q: Point, max_it: usize) -> Option<Lm> {
    e_continuation_w(fam, e0, q, max_it, [1.0; 4])
}

/// [`e_continuation`] with row weights (blow-up near the abnormal lines).
fn e_continuation_w(fam: Fam, e0: W, q: Point, max_it: usize, rw: [f64; 4]) -> Option<Lm> {
    let weighted = |w: &W, qs: Point| eresidual_weighted(fam, w, qs, rw);
    let (r0, _) = eresidual(fam, &e0, q)?;
    let key0 = [q[0] + r0[0], q[1] + r0[1], q[2] + r0[2], q[3] + r0[3]];
    let mut e = e0;
    let (mut s, mut h) = (0.0_f64, 0.25_f64);
    let mut its = 0;
    while s < 1.0 {
        let sn = (s + h).min(1.0);
        let qs = [
            key0[0] + sn * (q[0] - key0[0]),
            key0[1] + sn * (q[1] - key0[1]),
            key0[2] + sn * (q[2] - key0[2]),
            key0[3] + sn * (q[3] - key0[3]),
        ];
        match lm_core(e, 20, rw, |w| weighted(w, qs), 2, false) {
            Some(l) if l.res <= 1e-12 => {
                its += l.iterations;
                e = l.w;
                s = sn;
                h = (2.0 * h).min(0.5);
            }
            _ => {
                h *= 0.5;
                if h < 1.0 / 64.0 {
                    return None;
                }
            }
        }
    }
    let mut l = lm_core(e, max_it, rw, |w| weighted(w, q), 2, false)?;
    l.iterations += its;
    Some(l)
}

/// [`eresidual`] with row `k` of the residual and of the Jacobian scaled by
/// `rw[k]` (the blow-up weights near the abnormal lines).
fn eresidual_weighted(fam: Fam, e: &W, q: Point, rw: [f64; 4]) -> Option<(Point, [Point; 4])> {
    eresidual(fam, e, q).map(|(mut r, mut j)| {
        for k in 0..4 {
            r[k] *= rw[k];
            for col in j.iter_mut() {
                col[k] *= rw[k];
            }
        }
        (r, j)
    })
}

fn eresidual(fam: Fam, e: &W, q: Point) -> Option<(Point, [Point; 4])> {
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
fn e_to_w(fam: Fam, e: W) -> Option<W> {
    let mc = e[0].exp();
    let (th, c1, k) = elliptic_covector(fam, mc, e[1] - e[2])?;
    let sigma = e[3].exp();
    let t = match fam {
        Fam::C1 => 2.0 * e[2] / sigma,
        Fam::C2(_) => 2.0 * k * e[2] / sigma,
    };
    Some([wrap(th), c1 * sigma * t, sigma * sigma * t * t, t])
}

fn e_in_domain(fam: Fam, e: &W) -> bool {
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
fn etable_starts(q: Point, n: usize) -> Vec<(W, Point)> {
    let tab = etable();
    let psi = |p: Point| [-p[0], -p[1], p[2], -p[3]];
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
                ([wrap(w[0] + PI), w[1], -w[2], w[3]], psi(tab.keys[i]))
            })
        })
        .collect()
}

/// Elliptic-chart search for q (α > 0 family) and ψ(q) (α < 0).
fn esearch(
    q: Point,
    max_it: usize,
    tried: &mut usize,
    accept: &dyn Fn(Lm) -> Option<Lm>,
) -> Option<Lm> {
    let rw = near_line_within(q, 0.3).map_or([1.0; 4], |x| x.1);
    esearch_with(q, max_it, tried, rw, 1, 48, accept)
}

/// [`esearch`] with the metric weights `rw`, the `per_group` nearest
/// entries of every (family, m_c level) and the first `take` candidates.
fn esearch_with(
    q: Point,
    max_it: usize,
    tried: &mut usize,
    rw: [f64; 4],
    per_group: usize,
    take: usize,
    accept: &dyn Fn(Lm) -> Option<Lm>,
) -> Option<Lm> {
    let tab = etable();
    let qs = [q, [-q[0], -q[1], q[2], -q[3]]];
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
                w = [wrap(w[0] + PI), w[1], -w[2], w[3]];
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

/// Deviation of a normalized target from the abnormal lines
/// (0, ±T, 0, ±T³/6) (the X₂ lines, C4/C5 limits), and the weights of the
/// blow-up: x, z are first order in the deviation, y, v second order.
fn near_line(q: Point) -> Option<(f64, [f64; 4])> {
    near_line_within(q, 0.05)
}

fn near_line_within(q: Point, tol: f64) -> Option<(f64, [f64; 4])> {
    let eps = q[0].abs().max(q[2].abs() / q[1].abs().max(1e-300));
    let t = q[1].abs();
    let dv = (q[3] - q[1].powi(3) / 6.0).abs();
    if eps < tol && t > 0.5 && dv < 0.2 {
        let e = eps.max(1e-300);
        // Rows (x, y, z, v): 1/ε on the first-order x, z; 1/ε² on the
        // second-order y − T, v − T³/6 (was (1/ε, 1/ε, 1/ε², 1/ε²), which
        // over-weighted z and under-weighted y; near-line probe 32 → 29
        // failures, round trips unchanged at 100 %).
        Some((eps, [1.0 / e, 1.0 / (e * e), 1.0 / e, 1.0 / (e * e)]))
    } else {
        None
    }
}

/// Starts near the abnormal line along ±y: for a scan of α̂, the first-order
/// (θ, ĉ) from the linearization of G at the line (θ = 0 or π, ĉ = 0), then
/// the blown-up Levenberg–Marquardt. Returns the accepted candidates.
fn line_starts(q: Point, rw: [f64; 4], max_it: usize) -> Vec<Lm> {
    let th0 = if q[1] > 0.0 { 0.0 } else { PI };
    let t = q[1].abs();
    let mut out = Vec::new();
    let mut guesses: Vec<(f64, W)> = Vec::new();
    for i in 0..=48 {
        let s = -7.0 + 14.0 * i as f64 / 48.0;
        let ah = s.sinh() * 10.0;
        let Some((g, j)) = unit_map(th0, 0.0, ah) else {
            continue;
        };
        // (x/T, z/T²) = A (δθ, ĉ).
        let (a11, a12, a21, a22) = (j[0][0], j[1][0], j[0][2], j[1][2]);
        let det = a11 * a22 - a12 * a21;
        if det == 0.0 || !det.is_finite() {
            continue;
        }
        let (bx, bz) = (q[0] / t, q[2] / (t * t));
        let dth = (bx * a22 - a12 * bz) / det;
        let dc = (a11 * bz - a21 * bx) / det;
        let w = [th0 + dth, dc, ah, t / g[1].abs().max(1e-300)];
        if let Some((r, _)) = residual_w(w, q, rw) {
            guesses.push((norm_inf(&r), w));
        }
    }
    guesses.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (_, w) in guesses.into_iter().take(6) {
        let Some(l) = lm_weighted(w, q, max_it, rw) else {
            continue;
        };
        if acceptable(&l) {
            out.push(l);
            break;
        }
        // Stuck: continue from the point it reaches.
        if l.res < 1e-2
            && let Some((r, _)) = residual_of(l.w, q)
        {
            let key0 = [q[0] + r[0], q[1] + r[1], q[2] + r[2], q[3] + r[3]];
            if let Some(c) = continuation_w(l.w, key0, q, max_it, rw)
                && acceptable(&c)
            {
                out.push(c);
                break;
            }
        }
    }
    out
}

/// t/t_cut of the normalized covector at unit time: 1/t_cut(θ, ĉ, α̂).
fn ratio(w: W) -> f64 {
    let tc = cut_time(Covector::new(w[0], w[1], w[2]));
    if tc.is_finite() { 1.0 / tc } else { 0.0 }
}

/// Full Newton steps on the row-weighted residual from w₀ while the weighted
/// residual falls. Returns the final point, its unweighted residual and the
/// relative length correction |δT|/T of the Newton step computed there (a
/// first-order estimate of the remaining length error: the length is only
/// accepted as converged when this is ≤ [`prec::LENGTH_CONVERGED`]).
fn newton_polish(w0: W, q: Point, rw: [f64; 4], steps: usize) -> Option<(W, f64, f64)> {
    let mut w = w0;
    let (mut r, mut j) = residual_w(w, q, rw)?;
    let unweighted = |r: &Point| -> f64 { (0..4).fold(0.0, |m, i| m.max((r[i] / rw[i]).abs())) };
    let mut cost = norm_inf(&r);
    let mut est = f64::INFINITY;
    for _ in 0..steps {
        // Rows are already weighted; columns are equilibrated in the step.
        let Some(d) = scaled_newton_step(&j, &r) else {
            break;
        };
        est = (d[3] / w[3]).abs();
        if !est.is_finite() {
            est = f64::INFINITY;
            break;
        }
        if est <= 1e-15 {
            break;
        }
        let nw = [w[0] + d[0], w[1] + d[1], w[2] + d[2], w[3] + d[3]];
        if nw[3] <= 0.0 {
            break;
        }
        let Some((nr, nj)) = residual_w(nw, q, rw) else {
            break;
        };
        let nc = norm_inf(&nr);
        if nc.is_nan() || nc >= cost {
            break;
        }
        w = nw;
        r = nr;
        j = nj;
        cost = nc;
    }
    w[0] = wrap(w[0]);
    Some((w, unweighted(&r), est))
}

/// The acceptance certificate of a unit-time start-chart point w = (θ, ĉ,
/// α̂, T): scaled residual ≤ [`prec::SOLVE_RESIDUAL`], T > 0 and
/// [`within_cut`].
fn acceptable(l: &Lm) -> bool {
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
fn within_cut(w: W) -> bool {
    if ratio(w) <= 1.0 + prec::CUT_SLACK {
        return true;
    }
    match classify(Covector::new(w[0], w[1], w[2])) {
        (Class::C1, Some((_, mc))) => crate::cut::c1_within_cut(mc, 0.5 * w[2].abs().sqrt()),
        _ => false,
    }
}

// ---------------------------------------------------------------------------
// The table of starts.

const NX: usize = 20;
const NY: usize = 40;
const NZ: usize = 20;

struct Table {
    /// (θ, ĉ, α̂, T) for each filled cell index (after flood fill, every cell).
    cell: Vec<u32>,
    entries: Vec<W>,
    keys: Vec<Point>,
}

fn cell_coords(q: Point) -> (usize, usize, usize, usize) {
    let f = |v: f64, lo: f64, hi: f64, n: usize| -> usize {
        let t = ((v - lo) / (hi - lo) * n as f64).floor();
        if t.is_nan() {
            0
        } else {
            (t.max(0.0) as usize).min(n - 1)
        }
    };
    (
        f(q[0], 0.0, 1.0, NX),
        f(q[1], -1.0, 1.0, NY),
        f(q[2], 0.0, 1.0, NZ),
        usize::from(q[3] >= 0.0),
    )
}

fn cell_index(i: usize, j: usize, k: usize, s: usize) -> usize {
    ((s * NX + i) * NY + j) * NZ + k
}

fn cell_center(i: usize, j: usize, k: usize, s: usize) -> Point {
    let x = (i as f64 + 0.5) / NX as f64;
    let y = -1.0 + 2.0 * (j as f64 + 0.5) / NY as f64;
    let z = (k as f64 + 0.5) / NZ as f64;
    let r = 1.0 - x.powi(4) - y.powi(4) - z * z;
    let v = r.max(0.0).powf(0.75) * if s == 1 { 1.0 } else { -1.0 };
    [x, y, z, v]
}

fn key_dist(a: Point, b: Point) -> f64 {
    (0..4).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>()
}

/// Samples of the optimal domain (normalized covector at unit time with
/// t ≤ t_cut), returned as (θ, ĉ, α̂) with σ = 1, t given.
fn samples() -> Vec<(f64, f64, f64, f64)> {
    let mut out = Vec::new();
    // Moduli: uniform in the middle, geometric towards 0 and 1.
    let mut ks: Vec<f64> = (1..=24).map(|i| i as f64 / 25.0).collect();
    for e in 1..=8 {
        let d = 10f64.powf(-(e as f64) * 0.75 - 1.0);
        ks.push(d);
        ks.push(1.0 - d);
    }
    ks.push(0.9089);
    for &k in &ks {
        let mc = (1.0 - k) * (1.0 + k);
        let Ok(par) = Parameter::from_mc(mc) else {
            continue;
        };
        let kk = par.complete_k();
        // C1.
        let p1 = crate::cut::p1_of_mc(mc);
        let (nt, np) = (40, 24);
        for it in 0..nt {
            let tau = 4.0 * kk * it as f64 / nt as f64;
            for ip in 1..=np {
                let frac = ip as f64 / np as f64;
                let p = p1 * frac * (1.0 - 1e-9);
                let u0 = tau - p;
                let (s, c, d) = par.sn_cn_dn(u0);
                let th = 2.0 * (k * s).atan2(d);
                let cc = 2.0 * k * c;
                out.push((th, cc, 1.0, 2.0 * p));
            }
        }
        // C2.
        for &sg in &[1.0, -1.0] {
            for it in 0..(nt / 2) {
                let tau = 2.0 * kk * it as f64 / (nt / 2) as f64;
                for ip in 1..=np {
                    let p = kk * ip as f64 / np as f64 * (1.0 - 1e-9);
                    let w0 = tau - p;
                    let (s, c, d) = par.sn_cn_dn(w0);
                    let th = 2.0 * (sg * s).atan2(c);
                    let cc = 2.0 * sg * d / k;
                    out.push((th, cc, 1.0, 2.0 * k * p));
                }
            }
        }
    }
    // Circles (C6) and near-lines.
    for it in 0..40 {
        let th = -PI + 2.0 * PI * it as f64 / 40.0;
        for ic in 0..24 {
            let ct = -2.0 * PI + 4.0 * PI * (ic as f64 + 0.5) / 24.0;
            out.push((th, ct, 0.0, 1.0));
        }
    }
    out
}

/// Map over the table samples on plain scoped threads, in order. Not rayon:
/// the tables are built inside `OnceLock::get_or_init`, and rayon workers
/// blocked on the same lock could otherwise starve the pool (deadlock when
/// `solve` is first called from inside a rayon job).
fn build_map<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let n = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .clamp(1, 8);
    let chunk = items.len().div_ceil(n).max(1);
    let f = &f;
    std::thread::scope(|sc| {
        let handles: Vec<_> = items
            .chunks(chunk)
            .map(|c| sc.spawn(move || c.iter().map(f).collect::<Vec<R>>()))
            .collect();
        let mut out = Vec::with_capacity(items.len());
        for h in handles {
            match h.join() {
                Ok(v) => out.extend(v),
                // A panicking sample evaluation is a bug; re-raise it.
                Err(e) => std::panic::resume_unwind(e),
            }
        }
        out
    })
}

fn table() -> &'static Table {
    static T: OnceLock<Table> = OnceLock::new();
    T.get_or_init(build_table)
}

fn build_table() -> Table {
    let raw = samples();
    let built: Vec<Option<(W, Point)>> = build_map(&raw, |&(th, c, a, t)| {
        let q = exp_map(Covector::new(th, c, a), t).ok()?;
        let (l, qh) = normalize(q)?;
        Some(([th, c * t, a * t * t, t / l], qh))
    });
    let mut entries: Vec<W> = Vec::new();
    let mut keys: Vec<Point> = Vec::new();
    for (w, qh) in built.into_iter().flatten() {
        for (wa, qa) in [
            (w, qh),
            (
                [w[0] + PI, w[1], -w[2], w[3]],
                [-qh[0], -qh[1], qh[2], -qh[3]],
            ),
        ] {
            let (red, qr) = reduce(qa);
            // The reduction maps act on covectors as on end points' preimages.
            let wr = unreduce(red, wa);
            entries.push([wrap(wr[0]), wr[1], wr[2], wr[3]]);
            keys.push(qr);
        }
    }
    let ncell = 2 * NX * NY * NZ;
    let mut best: Vec<(f64, u32)> = vec![(f64::INFINITY, u32::MAX); ncell];
    for (e, q) in keys.iter().enumerate() {
        let (i, j, k, s) = cell_coords(*q);
        let ci = cell_index(i, j, k, s);
        let d = key_dist(*q, cell_center(i, j, k, s));
        if d < best[ci].0 {
            best[ci] = (d, e as u32);
        }
    }
    // Flood fill of empty cells from their filled neighbours (BFS).
    let mut cell: Vec<u32> = best.iter().map(|b| b.1).collect();
    let mut frontier: Vec<usize> = (0..ncell).filter(|&c| cell[c] != u32::MAX).collect();
    while !frontier.is_empty() {
        let mut next = Vec::new();
        for &c in &frontier {
            let k = c % NZ;
            let j = (c / NZ) % NY;
            let i = (c / (NZ * NY)) % NX;
            let s = c / (NZ * NY * NX);
            for (di, dj, dk) in [
                (1i64, 0i64, 0i64),
                (-1, 0, 0),
                (0, 1, 0),
                (0, -1, 0),
                (0, 0, 1),
                (0, 0, -1),
            ] {
                let (a, b, d) = (i as i64 + di, j as i64 + dj, k as i64 + dk);
                if a < 0 || b < 0 || d < 0 || a >= NX as i64 || b >= NY as i64 || d >= NZ as i64 {
                    continue;
                }
                let n = cell_index(a as usize, b as usize, d as usize, s);
                if cell[n] == u32::MAX {
                    cell[n] = cell[c];
                    next.push(n);
                }
            }
        }
        frontier = next;
    }
    Table {
        cell,
        entries,
        keys,
    }
}

/// Start indices around the cell of q within Chebyshev radius r (both signs
/// of v near the equator), sorted by key distance, deduplicated.
fn starts(tab: &Table, q: Point, r: i64) -> Vec<u32> {
    let (i, j, k, s) = cell_coords(q);
    let mut out: Vec<u32> = Vec::new();
    let signs: &[usize] = if q[3].abs() < 0.3 {
        &[0, 1]
    } else if s == 1 {
        &[1]
    } else {
        &[0]
    };
    for &ss in signs {
        for di in -r..=r {
            for dj in -r..=r {
                for dk in -r..=r {
                    let (a, b, d) = (i as i64 + di, j as i64 + dj, k as i64 + dk);
                    if a < 0 || b < 0 || d < 0 || a >= NX as i64 || b >= NY as i64 || d >= NZ as i64
                    {
                        continue;
                    }
                    let e = tab.cell[cell_index(a as usize, b as usize, d as usize, ss)];
                    if e != u32::MAX {
                        out.push(e);
                    }
                }
            }
        }
    }
    out.sort_unstable();
    out.dedup();
    out.sort_by(|&a, &b| {
        key_dist(tab.keys[a as usize], q)
            .total_cmp(&key_dist(tab.keys[b as usize], q))
            .then(a.cmp(&b))
    });
    out
}

/// Starting covector for a table entry, moved to the target's scale: the
/// entry reaches key κ in time T; the dilation that maps κ's norm (1) to q's
/// norm (1) is the identity, so the entry is used as is.
fn start_w(tab: &Table, e: u32) -> W {
    tab.entries[e as usize]
}

/// Predictor–corrector continuation from a start w₀ (which reaches κ₀) to
/// the target q along the segment κ₀ → q, halving the step when the
/// corrector does not converge; polishes on q at the end.
fn continuation(w0: W, key0: Point, q: Point, max_it: usize) -> Option<Lm> {
    continuation_w(w0, key0, q, max_it, [1.0; 4])
}

/// [`continuation`] with row weights (the blow-up near the abnormal lines).
fn continuation_w(w0: W, key0: Point, q: Point, max_it: usize, rw: [f64; 4]) -> Option<Lm> {
    let mut w = w0;
    let (mut s, mut h) = (0.0_f64, 0.25_f64);
    let mut its = 0;
    while s < 1.0 {
        let sn = (s + h).min(1.0);
        let qs = [
            key0[0] + sn * (q[0] - key0[0]),
            key0[1] + sn * (q[1] - key0[1]),
            key0[2] + sn * (q[2] - key0[2]),
            key0[3] + sn * (q[3] - key0[3]),
        ];
        match lm_weighted(w, qs, 10, rw) {
            Some(l) if l.res <= 1e-10 && l.w[3] > 0.0 => {
                its += l.iterations;
                w = l.w;
                s = sn;
                h = (2.0 * h).min(0.5);
            }
            _ => {
                h *= 0.5;
                if h < 1e-3 {
                    return None;
                }
            }
        }
    }
    let mut l = lm_weighted(w, q, max_it, rw)?;
    l.iterations += its;
    Some(l)
}

struct Found {
    w: W,
    /// The elliptic-chart arc (family, (ln m_c, τ, p, ln σ), ψ-flipped)
    /// when the solution came from [`scale_continuation`].
    arc: Option<(Fam, W, bool)>,
    /// The glued-chart arc (sign class, (s₁, s₂, G, ln σ), ψ-flipped)
    /// when the solution came from [`glued`] beyond the elliptic chart.
    glue: Option<(glued::Glue, W, bool)>,
    /// The midpoint-chart unknowns when the solution came from there.
    mid: Option<W>,
    iterations: usize,
    starts: usize,
}

/// Normalized targets with max(|x̂|, |ŷ|, |ẑ|^{1/2}) below this try the
/// figure-eight phase shooting ([`fig8`]) before the table starts (0.05:
/// median 101 µs, p99 7.6 ms per solve in `eight_probe`; 0.3: 89 µs,
/// 1.3 ms; the random targets of `percentiles` are unaffected; 0.6: the
/// `percentiles` CPU p99 rose from 668 µs to 1.09 ms).
const FIG8_FIRST: f64 = 0.3;

/// Normalized targets with max(|x̂|, |ŷ|, |ẑ|^{1/2}) in [FIG8_FIRST, this)
/// try the figure-eight phase shooting after the nearest table starts
/// (`eight_probe -- 2000 8 50000 5`, ε up to 0.5: max per solve 204 ms →
/// 8.7 ms, 3.7 ms with the coarse-then-fine phase grid; `percentiles`
/// CPU p99 623 µs, then 416 µs).
const FIG8_LAST: f64 = 0.6;

fn search(q: Point, opts: &SolveOptions) -> Result<Found, (f64, usize)> {
    let tab = table();
    let mut tried = 0usize;
    let mut best_res = f64::INFINITY;
    let line = near_line(q);
    // Row weights of the final check: the blow-up near the abnormal lines.
    let check_rw = near_line_within(q, 0.3).map_or([1.0; 4], |x| x.1);
    // Every candidate is finished by Newton in the (blown-up) residual and
    // accepted only if its length is converged (module docs, step 6).
    let finish = |l: Lm, iterations: usize| -> Option<Lm> {
        let mut cands = vec![l];
        if let Some((_, rw)) = line
            && let Some(p) = lm_weighted(cands[0].w, q, opts.max_iterations, rw)
        {
            cands.push(p);
        }
        for c in &cands {
            let Some((w, res, est)) = newton_polish(c.w, q, check_rw, 8) else {
                continue;
            };
            let p = Lm {
                w,
                res,
                iterations: iterations + c.iterations,
            };
            if acceptable(&p) && est <= prec::LENGTH_CONVERGED {
                return Some(p);
            }
        }
        // Lingering arcs (σℓ > 6): judge the length in the midpoint chart.
        cands
            .iter()
            .filter(|c| c.w[2].abs() > 36.0)
            .find_map(|c| line::certify_start(c.w, q, check_rw))
            .map(|p| Lm {
                iterations: iterations + p.iterations,
                ..p
            })
    };
    let done = |l: Lm, tried: usize| Found {
        w: l.w,
        arc: None,
        glue: None,
        mid: None,
        iterations: l.iterations,
        starts: tried,
    };
    // Stage 0: next to the figure-eight points the table starts and the
    // generic charts stall (the phase direction of the k₀ family is
    // degenerate); the phase shooting of [`fig8`] goes first.
    if q[0].abs().max(q[1].abs()).max(q[2].abs().sqrt()) < FIG8_FIRST {
        tried += 1;
        if let Some(l) = fig8::fig8_solve(q, opts.max_iterations, &|l| finish(l, 0)) {
            return Ok(done(l, tried));
        }
    }
    // Stage 1: nearest entries, sequentially.
    let near = starts(tab, q, 1);
    let mut stuck: Option<Lm> = None;
    for &e in near.iter().take(8) {
        tried += 1;
        if let Some(l) = lm(start_w(tab, e), q, opts.max_iterations) {
            best_res = best_res.min(l.res);
            if !acceptable(&l) {
                if l.res < 1e-2 && stuck.as_ref().is_none_or(|s| l.res < s.res) {
                    stuck = Some(l);
                }
                continue;
            }
            if let Some(l) = finish(l, 0) {
                return Ok(done(l, tried));
            }
        }
    }
    // Stage 1g: farther from the figure-eight points, the phase shooting
    // of [`fig8`] once the nearest table starts have failed.
    let eight = q[0].abs().max(q[1].abs()).max(q[2].abs().sqrt());
    if (FIG8_FIRST..FIG8_LAST).contains(&eight) {
        tried += 1;
        if let Some(l) = fig8::fig8_solve(q, opts.max_iterations, &|l| finish(l, 0)) {
            return Ok(done(l, tried));
        }
    }
    // Stage 1a: continuation from the point the best stuck start reaches
    // (on the image of Exp by construction) to the target.
    if let Some(st) = stuck
        && let Some((r, _)) = residual_of(st.w, q)
    {
        tried += 1;
        let key0 = [q[0] + r[0], q[1] + r[1], q[2] + r[2], q[3] + r[3]];
        if let Some(l) = continuation(st.w, key0, q, opts.max_iterations)
            && acceptable(&l)
            && let Some(l) = finish(l, st.iterations)
        {
            return Ok(done(l, tried));
        }
    }
    // Stage 1b: near the abnormal lines, the one-dimensional shooting of
    // the blow-up chart ([`line`]), then the older linearized starts.
    if let Some((_, rw)) = near_line_within(q, 0.3) {
        tried += 1;
        if let Some((l, mid)) = line::line_solve(q, rw) {
            return Ok(Found {
                mid: Some(mid),
                ..done(l, tried)
            });
        }
    }
    if let Some((_, rw)) = line {
        tried += 6;
        for l in line_starts(q, rw, opts.max_iterations) {
            if let Some(l) = finish(l, 0) {
                return Ok(done(l, tried));
            }
        }
    }
    // Stage 1b': near the abnormal lines, the glued chart ([`glued`]: two
    // half-solitons and a straight run, for m_c below the elliptic
    // chart's reach; a few ms, cheaper than the stages below).
    if let Some((_, rw)) = near_line_within(q, 0.3) {
        tried += 1;
        if let Some((sol, _)) = glued::glued_solve(q, rw) {
            let (arc, glue, w) = match sol {
                glued::Solution::Elliptic(fam, e, flip, w) => (Some((fam, e, flip)), None, w),
                glued::Solution::Glued(g, x, flip, w) => (None, Some((g, x, flip)), w),
            };
            return Ok(Found {
                w,
                arc,
                glue,
                mid: None,
                iterations: 0,
                starts: tried,
            });
        }
    }
    // Stage 1c: the elliptic chart (near the separatrix).
    if let Some(l) = esearch(q, opts.max_iterations, &mut tried, &|l| finish(l, 0)) {
        return Ok(done(l, tried));
    }
    // Stage 1d: near the abnormal lines, continuation in the midpoint
    // chart from the nearest table entries.
    if let Some((_, rw)) = near_line_within(q, 0.3) {
        let mut cand: Vec<(W, Point)> = starts(tab, q, 1)
            .iter()
            .take(24)
            .map(|&e| (start_w(tab, e), tab.keys[e as usize]))
            .collect();
        cand.extend(etable_starts(q, 24));
        tried += cand.len();
        for rws in [rw, [1.0; 4]] {
            if let Some((l, mid)) = line::mid_search(q, &cand, rws) {
                return Ok(Found {
                    mid: Some(mid),
                    ..done(l, tried)
                });
            }
        }
    }
    // Stage 1f: near the abnormal lines, the elliptic chart again with the
    // plain metric and more entries per level (the arcs with a hook — a
    // swing of the pendulum — at an end of the lingering part).
    if near_line_within(q, 0.3).is_some()
        && let Some(l) = esearch_with(q, opts.max_iterations, &mut tried, [1.0; 4], 4, 96, &|l| {
            finish(l, 0)
        })
    {
        return Ok(done(l, tried));
    }
    // Stage 2: continuation from the nearest entries, then wider rings, in
    // parallel, with a deterministic choice.
    for r in [1i64, 2, 4, 8] {
        let cand: Vec<u32> = starts(tab, q, r);
        let run = |&e: &u32| -> Option<(f64, u32, Lm)> {
            let l = continuation(
                start_w(tab, e),
                tab.keys[e as usize],
                q,
                opts.max_iterations,
            )?;
            Some((l.w[3], e, l))
        };
        let results: Vec<Option<(f64, u32, Lm)>> = if opts.parallel {
            cand.par_iter().map(run).collect()
        } else {
            cand.iter().map(run).collect()
        };
        tried += cand.len();
        let mut good: Vec<(f64, u32, Lm)> = Vec::new();
        for x in results.into_iter().flatten() {
            best_res = best_res.min(x.2.res);
            if acceptable(&x.2) {
                good.push(x);
            }
        }
        good.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        for (_, _, l) in good {
            if let Some(l) = finish(l, 0) {
                return Ok(done(l, tried));
            }
        }
    }
    // Stage 3: near the abnormal lines, continuation in the blow-up scale
    // in the elliptic chart ([`scale_continuation`]).
    if near_line_within(q, 0.3).is_some() {
        tried += 1;
        if let Some((fam, e, flip, w, its)) = scale_continuation(q, opts) {
            return Ok(Found {
                w,
                arc: Some((fam, e, flip)),
                glue: None,
                mid: None,
                iterations: its,
                starts: tried,
            });
        }
    }
    Err((best_res, tried))
}

/// The elliptic chart (family, (ln m_c, τ, p, ln σ)) of a unit-time
/// start-chart point w = (θ, ĉ, α̂, T) with α̂ > 0, centred at its
/// midpoint: τ is the phase at ℓ/2 (C1: sin(θ/2) = k sn τ, c/σ = 2k cn τ;
/// C2: sin(θ/2) = s sn τ, cos(θ/2) = cn τ), p the half-length in the
/// elliptic time (C1: σℓ = 2p; C2: σℓ = 2kp), σ = √α̂ / T.
fn w_to_e(w: W) -> Option<(Fam, W)> {
    let [th, c, a, t] = w;
    if !(a > 0.0 && t > 0.0) {
        return None;
    }
    let (tm, cm) = crate::exp::pendulum_state(Covector::new(th, c, a), 0.5);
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
fn e_length(fam: Fam, e: &W) -> f64 {
    let k = (-e[0].exp_m1()).sqrt();
    match fam {
        Fam::C1 => 2.0 * e[2] * (-e[3]).exp(),
        Fam::C2(_) => 2.0 * k * e[2] * (-e[3]).exp(),
    }
}

/// A residual with its Jacobian columns.
type ResidualFn<'a> = dyn Fn(&W) -> Option<(Point, [Point; 4])> + 'a;

/// Damped Newton on a square weighted residual with column scaling and an
/// LU solve of J itself (no normal equations: near the separatrix the
/// scaled Jacobian has condition ≈ 1e5, which JᵀJ squares). Returns the
/// point, its unweighted residual and |δℓ|/ℓ of the last step computed.
fn e_newton(
    fam: Fam,
    w0: W,
    max_it: usize,
    f: &ResidualFn<'_>,
    rw: [f64; 4],
) -> Option<(W, f64, f64)> {
    let unweighted = |r: &Point| -> f64 { (0..4).fold(0.0, |m, i| m.max((r[i] / rw[i]).abs())) };
    let mut w = w0;
    let (mut r, mut j) = f(&w)?;
    let mut cost = norm_inf(&r);
    let mut est = f64::INFINITY;
    for _ in 0..max_it {
        let Some(d) = scaled_newton_step(&j, &r) else {
            break;
        };
        let full = [w[0] + d[0], w[1] + d[1], w[2] + d[2], w[3] + d[3]];
        est = ((e_length(fam, &full) - e_length(fam, &w)) / e_length(fam, &w)).abs();
        if !est.is_finite() {
            return None;
        }
        if unweighted(&r) <= 1e-16 {
            break;
        }
        let mut h = 1.0;
        let mut moved = false;
        for _ in 0..12 {
            let nw = [
                w[0] + h * d[0],
                w[1] + h * d[1],
                w[2] + h * d[2],
                w[3] + h * d[3],
            ];
            if nw[0] < 0.0
                && nw[2] > 0.0
                && let Some((nr, nj)) = f(&nw)
                && norm_inf(&nr) < cost
            {
                (w, r, j, cost) = (nw, nr, nj, norm_inf(&nr));
                moved = true;
                break;
            }
            h *= 0.5;
        }
        if !moved {
            break;
        }
    }
    Some((w, unweighted(&r), est))
}

/// Continuation in the blow-up scale near an abnormal line, in the
/// elliptic chart. The normalized, reduced target q = (x, y, z, y³/6 + d)
/// is the member λ = 1 of q(λ) = (λx, y, λz, y³/6 + λ²d), whose
/// first-order (x, z) and second-order (v − y³/6) offsets from the line
/// point (0, y, 0, y³/6) grow with λ at fixed shape. The member
/// λ₀ = 0.4/ε (outside the near-line region) is solved by [`search`]; its
/// geodesic, moved to the elliptic chart (ψ first if α̂ < 0), is followed
/// to λ = 1 in geometric steps of λ (secant predictor in ln λ, Newton in
/// the blown-up weights of each member). Near the line these arcs are C1
/// half periods with m_c down to 1e-19 and σℓ ≈ 40: a hook at each end of
/// a lingering arc, beyond the reach of the covector and midpoint charts.
/// Accepted with residual ≤ [`prec::SOLVE_RESIDUAL`], p ≤ p₁(m_c) (resp.
/// K) and the length converged; returns (family, chart point, flip, the
/// start-chart point, iterations).
fn scale_continuation(q: Point, opts: &SolveOptions) -> Option<(Fam, W, bool, W, usize)> {
    let (eps, _) = near_line_within(q, 0.3)?;
    // Far members at ε·λ₀ = 0.4, then 0.2 and 0.8 (a far solution of
    // another shape, or a stall on the way, is retried from there).
    [0.4, 0.2, 0.8, 0.1, 0.6, 1.2]
        .iter()
        .find_map(|&f| scale_continuation_from(q, opts, f / eps))
}

/// [`scale_continuation`] from the far member λ₀.
fn scale_continuation_from(
    q: Point,
    opts: &SolveOptions,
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
    let f = search(qr, opts);
    INSIDE.with(|c| c.set(false));
    let f = f.ok()?;
    if f.arc.is_some() || f.glue.is_some() {
        return None;
    }
    let w0 = unreduce(red, f.w);
    let w = [w0[0], w0[1], w0[2], w0[3] * l];
    let flip = w[2] < 0.0;
    let wp = if flip {
        [wrap(w[0] + PI), w[1], -w[2], w[3]]
    } else {
        w
    };
    let (fam, mut e) = w_to_e(wp)?;
    let psi = |p: Point| [-p[0], -p[1], p[2], -p[3]];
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
fn finish_arc(fam: Fam, e: W, flip: bool, q: Point, rw: [f64; 4]) -> Option<(Fam, W, bool, W)> {
    let psi = |p: Point| [-p[0], -p[1], p[2], -p[3]];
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
    let ws = if flip {
        [wrap(ws[0] + PI), ws[1], -ws[2], ws[3]]
    } else {
        ws
    };
    Some((fam, e, flip, ws))
}

fn make_geodesic(
    w: W,
    mid: Option<W>,
    l: f64,
    target: Point,
    iterations: usize,
    starts: usize,
    mult: Multiplicity,
) -> Geodesic {
    // Unit-time normalized (θ, ĉ, α̂) reaching q̂ in time T; q = δ_L q̂.
    let len = w[3] * l;
    let cov = Covector::new(wrap(w[0]), w[1] / len, w[2] / (len * len));
    let mid = mid.map(|m| Covector::new(wrap(m[0]), m[1] / len, m[2] / (len * len)));
    certify(cov, mid, len, target, iterations, starts, mult)
}

fn certify(
    cov: Covector,
    mid: Option<Covector>,
    len: f64,
    target: Point,
    iterations: usize,
    starts: usize,
    mult: Multiplicity,
) -> Geodesic {
    let scale = homogeneous_norm(target);
    let midpoint = mid.unwrap_or_else(|| midpoint_of(cov, len));
    let residual = match mid_point_at(midpoint, len, len).ok_or(()) {
        Ok(q) if scale > 0.0 => {
            let s = [scale, scale, scale * scale, scale * scale * scale];
            (0..4)
                .map(|i| (q[i] - target[i]).abs() / s[i])
                .fold(0.0, f64::max)
        }
        Ok(q) => norm_inf(&q),
        Err(_) => f64::INFINITY,
    };
    let (class, km) = classify(cov);
    let tc = cut_time(cov);
    Geodesic {
        covector: cov,
        midpoint,
        length: len,
        target,
        arc: None,
        certificate: Certificate {
            residual,
            class,
            modulus: km.map(|x| x.0),
            cut_time: tc,
            t_over_tcut: if tc.is_finite() { len / tc } else { 0.0 },
            iterations,
            starts,
            multiplicity: mult,
        },
    }
}

fn figure_eight(q: Point) -> Geodesic {
    let v = q[3];
    let (k, mc) = k0();
    let kk = ellip_k_mc(mc);
    let e = ellip_e_mc(mc);
    let sigma = (8.0 * e / (3.0 * v.abs())).cbrt();
    let len = 4.0 * kk / sigma;
    // Phase u₀ = 0: θ(0) = 0, c(0) = 2kσ (and ψ of it for v < 0).
    let cov = if v > 0.0 {
        Covector::new(0.0, 2.0 * k * sigma, sigma * sigma)
    } else {
        Covector::new(PI, 2.0 * k * sigma, -sigma * sigma)
    };
    let mut g = certify(cov, None, len, q, 0, 0, Multiplicity::Continuum);
    // k = k₀ exactly: t_cut = 4K(k₀)/σ = ℓ (the numerical p_z meets 2K in a
    // double root there, so it is not recomputed).
    g.certificate.cut_time = len;
    g.certificate.t_over_tcut = 1.0;
    g
}

fn validate(target: Point) -> Result<(), EngelError> {
    if target.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(EngelError::NonFiniteTarget { target })
    }
}

/// The optimal geodesic from 0 to `target` (the shortest one; on the cut
/// locus one of the minimizers — use [`solve_all`] for all of them).
///
/// Errors: non-finite target ([`EngelError::NonFiniteTarget`]), a target
/// whose scale overflows ([`EngelError::Scale`]), or no convergence
/// ([`EngelError::NoConvergence`], not observed in the tests).
///
/// ```
/// let g = hitch_engel::solve([0.3, 1.0, 0.2, 0.1]).unwrap();
/// assert!(g.certificate().residual < 1e-12);
/// let q = g.point_at(g.length());
/// assert!((q[2] - 0.2).abs() < 1e-12);
/// ```
pub fn solve(target: Point) -> Result<Geodesic, EngelError> {
    solve_with(target, &SolveOptions::default())
}

/// [`solve`] with options.
pub fn solve_with(target: Point, opts: &SolveOptions) -> Result<Geodesic, EngelError> {
    let all = solve_all_with(target, opts)?;
    // solve_all_with never returns an empty list (it errors instead).
    all.into_iter().next().ok_or(EngelError::NoConvergence {
        target,
        best_residual: f64::INFINITY,
        starts: 0,
    })
}

/// All optimal geodesics from 0 to `target`: one off the cut locus, two (or
/// four) at Maxwell points of ε₁/ε₂ (x = 0 or z = 0 with distinct images),
/// one representative of the figure-eight continuum at (0, 0, 0, v). Sorted
/// by length, then by covector.
///
/// Safe to call from inside rayon jobs, also the first call (the start
/// tables are built on plain threads):
/// ```
/// use rayon::prelude::*;
/// let lens: Vec<f64> = (1..5)
///     .into_par_iter()
///     .map(|i| hitch_engel::solve_all([0.2 * i as f64, 0.5, 0.1, 0.05]).unwrap()[0].length())
///     .collect();
/// assert!(lens.iter().all(|l| *l > 0.0));
/// ```
pub fn solve_all(target: Point) -> Result<Vec<Geodesic>, EngelError> {
    solve_all_with(target, &SolveOptions::default())
}

/// [`solve_all`] with options.
pub fn solve_all_with(target: Point, opts: &SolveOptions) -> Result<Vec<Geodesic>, EngelError> {
    validate(target)?;
    if target.iter().all(|&v| v == 0.0) {
        let g = Geodesic {
            covector: Covector::new(0.0, 0.0, 0.0),
            midpoint: Covector::new(0.0, 0.0, 0.0),
            length: 0.0,
            target,
            arc: None,
            certificate: Certificate {
                residual: 0.0,
                class: Class::C7,
                modulus: None,
                cut_time: f64::INFINITY,
                t_over_tcut: 0.0,
                iterations: 0,
                starts: 0,
                multiplicity: Multiplicity::Unique,
            },
        };
        return Ok(vec![g]);
    }
    let (l, qh) = normalize(target).ok_or(EngelError::Scale { target })?;
    if qh[0] == 0.0 && qh[1] == 0.0 && qh[2] == 0.0 {
        return Ok(vec![figure_eight(target)]);
    }
    let (red, qr) = reduce(qh);
    let found = search(qr, opts).map_err(|(best, n)| EngelError::NoConvergence {
        target,
        best_residual: best,
        starts: n,
    })?;
    // Maxwell partners: ε₁ at z = 0, ε₂ at x = 0, ε₃ at both.
    let xz = qh[0].abs() <= prec::MAXWELL_ZERO;
    let zz = qh[2].abs() <= prec::MAXWELL_ZERO;
    // Maxwell targets answered by a chart arc next to the abnormal lines:
    // the partners are other certified glued-stage arcs of the same length.
    if (xz || zz)
        && (found.arc.is_some() || found.glue.is_some())
        && let Some((_, rw)) = near_line_within(qr, 0.3)
    {
        let mut all: Vec<Geodesic> = Vec::new();
        for (_, sol) in glued::glued_solve_all(qr, rw) {
            let g = match sol {
                glued::Solution::Elliptic(fam, e, flip, w) => {
                    arc_geodesic((fam, e, flip), red, l, &found, Some(w), target)
                }
                glued::Solution::Glued(g, x, flip, w) => {
                    glued::glued_geodesic(g, x, flip, red, l, (w, found.starts), target)
                }
            };
            if all.iter().all(|h| !same(h, &g)) {
                all.push(g);
            }
        }
        if !all.is_empty() {
            return Ok(finish_all(all));
        }
    }
    if let Some((fam, e, flip)) = found.arc {
        let main = arc_geodesic((fam, e, flip), red, l, &found, Some(found.w), target);
        let mut all = vec![main];
        if xz || zz {
            // The images in the chart: the phase τ ↦ 2K − τ (ε₁), −τ (ε₂),
            // τ + 2K (ε₃) in C1, −τ in C2 (digest §5, up to the reduction
            // and the flip, which commute with them); each is kept only if
            // it reaches the target (same m_c, p: same cut ratio).
            let kk = ellip_k_mc(e[0].exp());
            let phases: &[f64] = match fam {
                Fam::C1 => &[2.0 * kk - e[1], -e[1], e[1] + 2.0 * kk],
                Fam::C2(_) => &[-e[1]],
            };
            for &tau in phases {
                let g = arc_geodesic(
                    (fam, [e[0], tau, e[2], e[3]], flip),
                    red,
                    l,
                    &found,
                    None,
                    target,
                );
                if g.certificate.residual <= prec::SOLVE_RESIDUAL
                    && all.iter().all(|h| !same(h, &g))
                {
                    all.push(g);
                }
            }
        }
        return Ok(finish_all(all));
    }
    if let Some((g, x, flip)) = found.glue {
        return Ok(vec![glued::glued_geodesic(
            g,
            x,
            flip,
            red,
            l,
            (found.w, found.starts),
            target,
        )]);
    }
    let w = unreduce(red, found.w);
    // Lingering arcs (σℓ large): the midpoint state computed from the
    // initial covector carries the e^{σℓ/2} amplification; refine it on the
    // target instead.
    let mid = found
        .mid
        .or_else(|| {
            (found.w[2].abs() > 36.0)
                .then(|| line::refine_mid(found.w, qr))
                .flatten()
        })
        .map(|m| unreduce(red, m));
    let main = make_geodesic(
        w,
        mid,
        l,
        target,
        found.iterations,
        found.starts,
        Multiplicity::Unique,
    );
    let mut all = vec![main];
    if xz || zz {
        let mut syms = Vec::new();
        if zz {
            syms.push(Symmetry::Eps1);
        }
        if xz {
            syms.push(Symmetry::Eps2);
        }
        if xz && zz {
            syms.push(Symmetry::Eps3);
        }
        for s in syms {
            let cov = s.apply_covector(main.covector, main.length);
            // Polish the image on the exact target (x̂, ẑ are zero only to
            // MAXWELL_ZERO, and the image ends at the reflected point).
            let len = main.length;
            let wn = [cov.theta, cov.c * len, cov.alpha * len * len, len / l];
            let polished = lm(wn, qh, opts.max_iterations)
                .and_then(|p| {
                    // Full Newton steps while the residual falls (LM stops
                    // at ≈ 1e-10 where the Jacobian is nearly singular,
                    // next to the figure-eight points).
                    let (w, res, _) = newton_polish(p.w, qh, [1.0; 4], 8)?;
                    Some(Lm { w, res, ..p })
                })
                .filter(acceptable)
                .map(|p| make_geodesic(p.w, None, l, target, p.iterations, 1, Multiplicity::Unique))
                .filter(|g| g.certificate.residual <= prec::SOLVE_RESIDUAL);
            // Else (lingering arcs, where the covector chart amplifies its
            // rounding by e^{σℓ}) the image's midpoint state is the
            // answer's, reflected (ε₁: (θ, −c), ε₂: (−θ, c), ε₃: (−θ, −c)
            // at ℓ/2): exact up to the reflection of the end point.
            let g = polished.or_else(|| {
                let m = main.midpoint;
                let mid = match s {
                    Symmetry::Eps1 => Covector::new(m.theta, -m.c, m.alpha),
                    Symmetry::Eps2 => Covector::new(wrap(-m.theta), m.c, m.alpha),
                    _ => Covector::new(wrap(-m.theta), -m.c, m.alpha),
                };
                let g = certify(cov, Some(mid), len, target, 0, 1, Multiplicity::Unique);
                (g.certificate.residual <= prec::SOLVE_RESIDUAL).then_some(g)
            });
            if let Some(g) = g
                && all.iter().all(|h| !same(h, &g))
            {
                all.push(g);
            }
        }
    }
    Ok(finish_all(all))
}

/// The multiplicity of a list of minimizers, sorted by length, then by
/// covector.
fn finish_all(mut all: Vec<Geodesic>) -> Vec<Geodesic> {
    let n = all.len();
    if n > 1 {
        for g in &mut all {
            g.certificate.multiplicity = Multiplicity::Finite(n);
        }
    }
    all.sort_by(|a, b| {
        a.length
            .total_cmp(&b.length)
            .then(a.covector.theta.total_cmp(&b.covector.theta))
            .then(a.covector.c.total_cmp(&b.covector.c))
    });
    all
}

/// The geodesic of an elliptic-chart arc ([`EArc`]) to the normalized,
/// reduced target, mapped back to `target` (dilation `l`, reduction
/// `red`, ψ if `flip`); its certificate is computed in the chart. The
/// initial covector is the search's start-chart point `w` (unreduced
/// inside), or, when `None` (the Maxwell images), the chart state at the
/// start phase τ − p.
fn arc_geodesic(
    (fam, e, flip): (Fam, W, bool),
    red: Red,
    l: f64,
    found: &Found,
    w: Option<W>,
    target: Point,
) -> Geodesic {
    let arc = EArc {
        fam: match fam {
            Fam::C1 => 0,
            Fam::C2(s) if s > 0.0 => 1,
            Fam::C2(_) => -1,
        },
        e,
        flip,
        red: red_code(red),
        scale: l,
        glue: None,
    };
    // The pendulum state at an elliptic phase: σ = e^{ln σ}/L, then the
    // flip and the reduction (which act on (θ, c, α) pointwise).
    let mc = e[0].exp();
    let sigma = e[3].exp() / l;
    let state_at = |phase: f64| {
        elliptic_covector(fam, mc, phase).map(|(th, c1, _)| {
            let m = [th, c1 * sigma, sigma * sigma, 0.0];
            let m = if flip {
                [m[0] + PI, m[1], -m[2], m[3]]
            } else {
                m
            };
            let m = unreduce(red, m);
            Covector::new(wrap(m[0]), m[1], m[2])
        })
    };
    let len = match fam {
        Fam::C1 => 2.0 * e[2] / e[3].exp(),
        Fam::C2(_) => 2.0 * (-e[0].exp_m1()).sqrt() * e[2] / e[3].exp(),
    } * l;
    // The initial covector: the search's start-chart point, or (images)
    // the state at the start phase τ − p.
    let covector = match w.map(|w| unreduce(red, w)) {
        Some(w) => {
            let len = w[3] * l;
            Covector::new(wrap(w[0]), w[1] / len, w[2] / (len * len))
        }
        None => state_at(e[1] - e[2]).unwrap_or(Covector::new(f64::NAN, f64::NAN, f64::NAN)),
    };
    let len = w.map_or(len, |w| w[3] * l);
    // The midpoint state: phase τ.
    let midpoint = state_at(e[1]).unwrap_or(covector);
    let pmax = match fam {
        Fam::C1 => crate::cut::p1_of_mc(mc),
        Fam::C2(_) => ellip_k_mc(mc),
    };
    let scale = homogeneous_norm(target);
    let sc = [scale, scale, scale * scale, scale * scale * scale];
    let residual = arc.point_at_fraction(1.0).map_or(f64::INFINITY, |q| {
        (0..4)
            .map(|i| (q[i] - target[i]).abs() / sc[i])
            .fold(0.0, f64::max)
    });
    Geodesic {
        covector,
        midpoint,
        length: len,
        target,
        arc: Some(arc),
        certificate: Certificate {
            residual,
            class: match fam {
                Fam::C1 => Class::C1,
                Fam::C2(_) => Class::C2,
            },
            modulus: Some((-e[0].exp_m1()).sqrt()),
            cut_time: len * pmax / e[2],
            t_over_tcut: e[2] / pmax,
            iterations: found.iterations,
            starts: found.starts,
            multiplicity: Multiplicity::Unique,
        },
    }
}

/// The [`EArc`] code of a reduction.
fn red_code(red: Red) -> u8 {
    match red {
        Red::Id => 0,
        Red::Eps3 => 1,
        Red::Psi => 2,
        Red::PsiEps3 => 3,
    }
}

fn same(a: &Geodesic, b: &Geodesic) -> bool {
    let l = a.length.max(b.length);
    let d = (wrap(a.covector.theta - b.covector.theta)).abs()
        + (a.covector.c - b.covector.c).abs() * l
        + (a.covector.alpha - b.covector.alpha).abs() * l * l;
    d < prec::SAME_COVECTOR
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reduction_round_trip() {
        for q in [
            [1.0, 2.0, 3.0, 4.0],
            [-1.0, 2.0, 3.0, 4.0],
            [1.0, 2.0, -3.0, 4.0],
            [-1.0, 2.0, -3.0, 4.0],
        ] {
            let (r, qr) = reduce(q);
            assert!(qr[0] >= 0.0 && qr[2] >= 0.0);
            let _ = r;
        }
    }

    #[test]
    fn table_is_filled() {
        let t = table();
        assert!(t.cell.iter().all(|&c| c != u32::MAX));
        assert!(t.entries.len() > 10_000);
    }
}

#[cfg(test)]
mod etests {
    use super::*;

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

#[cfg(test)]
mod arc_brute {
    use super::*;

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
        let mut s = 77u64;
        let mut unit = move || {
            s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = s;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        };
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
            let psi = |p: Point| [-p[0], -p[1], p[2], -p[3]];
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
                if let Some((fam, e, _, _, _)) = scale_continuation_from(qr, &opts, f / eps) {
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
