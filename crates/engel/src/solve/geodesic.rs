//! What the solver returns: the [`Geodesic`] with its [`Certificate`], and
//! its evaluation — from the midpoint state, or, for arcs too close to the
//! separatrix for it, from the elliptic or glued chart ([`EArc`]).

use super::glued::model::{Glue, glued_point_at, glued_state_at};
use super::normal::psi;
#[cfg(doc)]
use super::stage::STAGES;
use super::stage::StageId;
use crate::Covector;
use crate::covector::{controls, pendulum_state, wrap};
use crate::exp::{Class, Fam, elliptic_covector, elliptic_end, exp_map};
use crate::group::{Point, inverse, product};
#[cfg(doc)]
use crate::prec;
use std::f64::consts::PI;

/// How many optimal geodesics end at the target.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Multiplicity {
    /// Exactly one (the target is not on the cut locus, or it is but the
    /// symmetric images coincide).
    Unique,
    /// Finitely many (a Maxwell point): [`solve_all`](crate::solve_all) returns all of them.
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
    /// exceed 1 by the amplified rounding of k (up to about 1e-6 at
    /// targets (ε, 0, 0, 1), whose minimizers sit exactly at the cut time);
    /// such an answer is certified by the well-conditioned test
    /// f_z(p) ≥ −tol instead (`docs/math/engel.md#cut-time`).
    pub t_over_tcut: f64,
    /// Levenberg–Marquardt iterations of the accepted start.
    pub iterations: usize,
    /// Number of starts tried.
    pub starts: usize,
    /// How many minimizers end at the target.
    pub multiplicity: Multiplicity,
    /// The stage of the solver that produced the answer ([`STAGES`]).
    pub stage: StageId,
}

/// An optimal geodesic from 0 to a target: initial covector λ and length ℓ.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Geodesic {
    pub(super) covector: Covector,
    /// The pendulum state at the midpoint ℓ/2 (the representation used by
    /// [`Geodesic::controls_at`] and [`Geodesic::point_at`]: near the
    /// abnormal lines the arc lingers at the unstable equilibrium and the
    /// initial covector amplifies its rounding by e^{σℓ}, the midpoint state
    /// only by e^{σℓ/2} in each direction).
    pub(super) midpoint: Covector,
    pub(super) length: f64,
    pub(super) target: Point,
    pub(super) certificate: Certificate,
    /// The elliptic-chart representation of arcs too close to the
    /// separatrix for the midpoint state (σℓ ≳ 30; see [`EArc`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) arc: Option<EArc>,
}

/// An arc in the elliptic chart (ln m_c, τ, p, ln σ) of a normalized,
/// reduced target: q(t) = L·R·F·δ_{1/σ} E(ln m_c, τ − p + p t/ℓ, p t/ℓ),
/// E = [`elliptic_end`] (σ = 1, from the origin), F = ψ if
/// `flip`, R the reduction `red`, L the dilation by `scale`; the phase at
/// time t is u = τ − p + 2p t/ℓ (C1: sin(θ/2) = k sn u; C2: w = u).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub(super) struct EArc {
    /// 0 for C1, ±1 for C2 with that direction.
    pub(super) fam: i8,
    pub(super) e: [f64; 4],
    pub(super) flip: bool,
    /// 0 = Id, 1 = ε₃, 2 = ψ, 3 = ψε₃.
    pub(super) red: u8,
    pub(super) scale: f64,
    /// A glued-chart arc ([`super::glued`]): `e` is then (s₁, s₂, G, ln σ) and
    /// this the sign class (first soliton's sign, same swing); `fam` is
    /// unused.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) glue: Option<(f64, bool)>,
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
    pub(super) fn point_at_fraction(&self, f: f64) -> Option<Point> {
        if let Some((first, same)) = self.glue {
            let g = Glue { first, same };
            return Some(self.point_map(glued_point_at(g, &self.e, f)?));
        }
        let [lm, tau, p, ls] = self.e;
        let pt = p * f;
        if pt == 0.0 {
            return Some([0.0; 4]);
        }
        let (g, _) = elliptic_end(self.family(), lm, tau - p + pt, pt)?;
        let s = (-ls).exp();
        Some(self.point_map([g[0] * s, g[1] * s, g[2] * s * s, g[3] * s * s * s]))
    }
    pub(super) fn controls_at_fraction(&self, f: f64) -> Option<(f64, f64)> {
        if let Some((first, same)) = self.glue {
            let g = Glue { first, same };
            let (th, _) = glued_state_at(g, &self.e, f);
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
pub(super) fn reversed(l: Covector) -> Covector {
    Covector::new(l.theta + PI, -l.c, -l.alpha)
}

pub(super) fn mid_point_at(mid: Covector, len: f64, t: f64) -> Option<Point> {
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
    Some(product(inverse(back), here))
}

/// The midpoint state of the geodesic of λ with length ℓ.
pub(super) fn midpoint_of(cov: Covector, len: f64) -> Covector {
    let (th, c) = pendulum_state(cov, 0.5 * len);
    Covector::new(wrap(th), c, cov.alpha)
}

fn clamp_t(t: f64, l: f64) -> f64 {
    if t.is_nan() { t } else { t.clamp(0.0, l) }
}
