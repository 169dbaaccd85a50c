//! The exponential map of the sub-Riemannian problem on SE(2) in closed form.

use crate::{Error, Pose, pose::wrap_pi};
use hitch_elliptic::Parameter;
use std::f64::consts::PI;

/// The class of an SR geodesic on SE(2), by the energy E = c²/2 − cos γ of
/// the pendulum γ̈ = −sin γ (on the double cover γ ∈ ℝ/4πℤ).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Class {
    /// C1, E ∈ (−1, 1): the pendulum oscillates; θ is monotone and unbounded.
    Oscillation,
    /// C2, E > 1: the pendulum rotates; |θ| < π for all t.
    Rotation,
    /// C3, E = 1, c ≠ 0: the separatrix (a metric line, t_cut = ∞).
    Separatrix,
    /// C4, E = −1 (h₁ = h₃ = 0): rotation in place, x = y = 0, θ = ±t.
    RotationInPlace,
    /// C5, E = 1, c = 0 (h₂ = h₃ = 0): straight line, x = ±t.
    Line,
}

/// An initial covector on the level H = ½, given by the Hamiltonian
/// functions (h₁, h₂, h₃) with h₁² + h₂² = 1; in pendulum coordinates on the
/// double cover, h₁ = sin(γ/2), h₂ = −cos(γ/2), h₃ = c/2, γ ∈ ℝ/4πℤ.
///
/// The optimal controls along the geodesic are u₁ = h₁(t), u₂ = h₂(t).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Covector {
    h: [f64; 3],
}

impl Covector {
    /// From (h₁, h₂, h₃); (h₁, h₂) is normalised to h₁² + h₂² = 1 (the level
    /// H = ½), h₃ is kept. Error if (h₁, h₂) = 0 or an entry is not finite.
    /// Exact zeros are kept, so (0, ±1, 0) is exactly rotation in place and
    /// (±1, 0, 0) exactly a straight line.
    pub fn new(h1: f64, h2: f64, h3: f64) -> Result<Self, Error> {
        let n = h1.hypot(h2);
        if !(n > 0.0) || !n.is_finite() || !h3.is_finite() {
            return Err(Error::InvalidCovector { h1, h2, h3 });
        }
        Ok(Self {
            h: [h1 / n, h2 / n, h3],
        })
    }

    /// From the pendulum state (γ₀, c₀): h = (sin(γ₀/2), −cos(γ₀/2), c₀/2).
    pub fn from_pendulum(gamma: f64, c: f64) -> Result<Self, Error> {
        if !gamma.is_finite() || !c.is_finite() {
            return Err(Error::InvalidCovector {
                h1: gamma,
                h2: f64::NAN,
                h3: c,
            });
        }
        let (s, co) = (0.5 * gamma).sin_cos();
        Self::new(s, -co, 0.5 * c)
    }

    /// (h₁, h₂, h₃).
    pub fn h(&self) -> [f64; 3] {
        self.h
    }

    /// The pendulum angle γ₀ ∈ (−2π, 2π].
    pub fn gamma(&self) -> f64 {
        2.0 * self.h[0].atan2(-self.h[1])
    }

    /// The pendulum velocity c₀ = 2h₃.
    pub fn c(&self) -> f64 {
        2.0 * self.h[2]
    }

    /// The pendulum energy E = c²/2 − cos γ = 2(h₁² + h₃²) − 1.
    pub fn energy(&self) -> f64 {
        2.0 * (self.h[0] * self.h[0] + self.h[2] * self.h[2]) - 1.0
    }

    /// The class of the geodesic.
    pub fn class(&self) -> Class {
        Ext::from_covector(*self).class()
    }
}

/// Vertical and horizontal state at one time (unit problem, α = 1).
#[derive(Clone, Copy, Debug)]
pub(crate) struct State {
    pub x: f64,
    pub y: f64,
    pub theta: f64,
    pub h1: f64,
    pub h2: f64,
    pub h3: f64,
}

/// The extremal in its elliptic coordinates.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Ext {
    /// sin(γ/2) = s1 k sn φ, cos(γ/2) = s1 dn φ, c/2 = k cn φ, φ = φ0 + t.
    /// `at0` = (sn, cn, dn, am, ∫sn²) at φ0.
    C1 {
        s1: f64,
        par: Parameter,
        phi0: f64,
        at0: [f64; 5],
    },
    /// sin(γ/2) = s2 sn φ, cos(γ/2) = cn φ, c/2 = s2 dn φ / k, φ = φ0 + t/k.
    C2 {
        s2: f64,
        par: Parameter,
        phi0: f64,
        at0: [f64; 5],
    },
    /// sin(γ/2) = s1 s2 tanh φ, cos(γ/2) = s1 sech φ, c/2 = s2 sech φ.
    C3 { s1: f64, s2: f64, phi0: f64 },
    /// θ = h2 t, h2 = ±1.
    C4 { h2: f64 },
    /// x = h1 t, h1 = ±1.
    C5 { h1: f64 },
}

fn sgn(v: f64) -> f64 {
    if v < 0.0 { -1.0 } else { 1.0 }
}

/// A [`Parameter`] from a modulus given with both k and m_c = 1 − k² known
/// accurately: from k when k is small, from m_c near the separatrix.
pub(crate) fn param(k: f64, mc: f64) -> Parameter {
    let k = if k.is_nan() { 0.0 } else { k.clamp(0.0, 1.0) };
    let mc = if mc.is_nan() { 1.0 } else { mc.clamp(0.0, 1.0) };
    let p = if k < 0.7 {
        Parameter::from_k(k)
    } else {
        Parameter::from_mc(mc)
    };
    // Invariant: k and m_c are clamped to [0, 1] and not NaN, which both
    // constructors accept, so this never fails.
    p.expect("k and m_c clamped to [0, 1]")
}

/// The parameter with logit w = ln(m/m_c): m = 1/(1 + e^{−w}), m_c = 1/(1 + e^{w}),
/// both formed directly (log-scaled towards k → 0 and towards the separatrix).
pub(crate) fn param_of_logit(w: f64) -> Parameter {
    let m = 1.0 / (1.0 + (-w).exp());
    let mc = 1.0 / (1.0 + w.exp());
    param(m.sqrt(), mc)
}

/// The logit ln(m/m_c) of a parameter.
pub(crate) fn logit(par: &Parameter) -> f64 {
    par.m().ln() - par.mc().ln()
}

fn at(par: &Parameter, u: f64) -> [f64; 5] {
    let (s, c, d, a, i) = par.sn_cn_dn_am_sn2(u);
    [s, c, d, a, i]
}

impl Ext {
    pub(crate) fn c1(s1: f64, par: Parameter, phi0: f64) -> Self {
        Ext::C1 {
            s1,
            par,
            phi0,
            at0: at(&par, phi0),
        }
    }

    pub(crate) fn c2(s2: f64, par: Parameter, phi0: f64) -> Self {
        Ext::C2 {
            s2,
            par,
            phi0,
            at0: at(&par, phi0),
        }
    }

    /// (h₁, h₂) at t = 0.
    pub(crate) fn h0(&self) -> (f64, f64) {
        match *self {
            Ext::C1 { s1, par, at0, .. } => (s1 * par.k() * at0[0], -s1 * at0[2]),
            Ext::C2 { s2, at0, .. } => (s2 * at0[0], -at0[1]),
            _ => {
                let s = self.eval(0.0);
                (s.h1, s.h2)
            }
        }
    }

    pub(crate) fn from_covector(cv: Covector) -> Self {
        let [h1, h2, h3] = cv.h;
        Self::from_h(h1, h2, h3)
    }

    /// Classification with the complementary parameter computed without
    /// cancellation: h₂² − h₃² = (|h₂| − |h₃|)(|h₂| + |h₃|) = 1 − r².
    pub(crate) fn from_h(h1: f64, h2: f64, h3: f64) -> Self {
        if h3 == 0.0 && h1 == 0.0 {
            return Ext::C4 { h2: sgn(h2) };
        }
        if h3 == 0.0 && h2 == 0.0 {
            return Ext::C5 { h1: sgn(h1) };
        }
        let d = (h2.abs() - h3.abs()) * (h2.abs() + h3.abs());
        let r2 = h1 * h1 + h3 * h3;
        if d > 0.0 {
            let k = r2.sqrt().min(1.0);
            let par = param(k, d.min(1.0));
            let s1 = sgn(-h2);
            let am0 = (s1 * h1).atan2(h3);
            Ext::c1(s1, par, par.f(am0))
        } else if d < 0.0 {
            let k = (1.0 / r2.sqrt()).min(1.0);
            let par = param(k, (-d / r2).min(1.0));
            let s2 = sgn(h3);
            let am0 = (s2 * h1).atan2(-h2);
            Ext::c2(s2, par, par.f(am0))
        } else {
            let s1 = sgn(-h2);
            let s2 = sgn(h3);
            Ext::C3 {
                s1,
                s2,
                phi0: (s1 * s2 * h1).atanh(),
            }
        }
    }

    pub(crate) fn class(&self) -> Class {
        match self {
            Ext::C1 { .. } => Class::Oscillation,
            Ext::C2 { .. } => Class::Rotation,
            Ext::C3 { .. } => Class::Separatrix,
            Ext::C4 { .. } => Class::RotationInPlace,
            Ext::C5 { .. } => Class::Line,
        }
    }

    /// The state at time t (unit problem).
    pub(crate) fn eval(&self, t: f64) -> State {
        match *self {
            Ext::C1 { s1, par, phi0, at0 } => {
                let k = par.k();
                let pt = phi0 + t;
                let [s0, c0, d0, a0, i0] = at0;
                let (st, ct, dt, at, it) = par.sn_cn_dn_am_sn2(pt);
                let dd = it - i0;
                let q = (s0 - st) * (s0 + st) / (d0 + dt);
                State {
                    x: s1 * k * (s0 * dd - c0 * q),
                    y: -k * (c0 * dd + s0 * q),
                    theta: -s1 * (at - a0),
                    h1: s1 * k * st,
                    h2: -s1 * dt,
                    h3: k * ct,
                }
            }
            Ext::C2 { s2, par, phi0, at0 } => {
                let k = par.k();
                let m = par.m();
                let pt = phi0 + t / k;
                let [s0, c0, d0, _, i0] = at0;
                let (st, ct, dt, _, it) = par.sn_cn_dn_am_sn2(pt);
                let dd = it - i0;
                let dcn = ct - c0;
                State {
                    x: s2 * k * (m * s0 * dd - d0 * dcn),
                    y: -s2 * m * (d0 * dd + s0 * dcn),
                    theta: -((k * st).asin() - (k * s0).asin()),
                    h1: s2 * st,
                    h2: -ct,
                    h3: s2 * dt / k,
                }
            }
            Ext::C3 { s1, s2, phi0 } => {
                let pt = phi0 + t;
                let (th0, th1) = (phi0.tanh(), pt.tanh());
                let (se0, se1) = (1.0 / phi0.cosh(), 1.0 / pt.cosh());
                let a = t - (th1 - th0);
                let dse = se1 - se0;
                let gd = |u: f64| u.sinh().atan();
                State {
                    x: s1 * s2 * (th0 * a - se0 * dse),
                    y: -s2 * (se0 * a + th0 * dse),
                    theta: -s1 * (gd(pt) - gd(phi0)),
                    h1: s1 * s2 * th1,
                    h2: -s1 * se1,
                    h3: s2 * se1,
                }
            }
            Ext::C4 { h2 } => State {
                x: 0.0,
                y: 0.0,
                theta: h2 * t,
                h1: 0.0,
                h2,
                h3: 0.0,
            },
            Ext::C5 { h1 } => State {
                x: h1 * t,
                y: 0.0,
                theta: 0.0,
                h1,
                h2: 0.0,
                h3: 0.0,
            },
        }
    }

    pub(crate) fn covector(&self) -> Covector {
        let s = self.eval(0.0);
        Covector {
            h: [s.h1, s.h2, s.h3],
        }
    }

    /// Cut time (unit problem): 2K (C1), 2k·p₁(k) (C2), ∞ (C3, C5), π (C4).
    pub(crate) fn cut_time(&self) -> f64 {
        match self {
            Ext::C1 { par, .. } => 2.0 * par.complete_k(),
            Ext::C2 { par, .. } => 2.0 * par.k() * p1(par),
            Ext::C3 { .. } | Ext::C5 { .. } => f64::INFINITY,
            Ext::C4 { .. } => PI,
        }
    }

    /// Times in (0, T) where u₁ = h₁ changes sign.
    pub(crate) fn cusps(&self, duration: f64) -> Vec<f64> {
        let mut out = Vec::new();
        let (period, phi0, scale) = match *self {
            Ext::C1 { par, phi0, .. } => (2.0 * par.complete_k(), phi0, 1.0),
            Ext::C2 { par, phi0, .. } => (2.0 * par.complete_k(), phi0, par.k()),
            Ext::C3 { phi0, .. } => {
                if -phi0 > 0.0 && -phi0 < duration {
                    out.push(-phi0);
                }
                return out;
            }
            _ => return out,
        };
        if !period.is_finite() || !(period > 0.0) {
            return out;
        }
        // Zeros of sn at φ = j·2K: t = scale·(2jK − φ0).
        let mut j = (phi0 / period).floor() + 1.0;
        loop {
            let t = scale * (j * period - phi0);
            if !(t < duration) || out.len() > 10_000 {
                break;
            }
            if t > 0.0 {
                out.push(t);
            }
            j += 1.0;
        }
        out
    }
}

/// p₁(k): the root in (K, 2K) of f₁(p) = cn p (E(p) − p) − dn p sn p
/// (safeguarded Newton; f₁(K) = −k′ < 0 < f₁(2K) = 2(K − E)).
pub(crate) fn p1(par: &Parameter) -> f64 {
    let kk = par.complete_k();
    let f = |p: f64| {
        let (s, c, d) = par.sn_cn_dn(p);
        let e = par.epsilon(p) - p;
        (c * e - d * s, -s * d * e - c * d * d)
    };
    crate::root::bracketed_newton(f, (kk, 2.0 * kk), 1.5 * kk, true)
}

/// A sub-Riemannian geodesic on SE(2) for the length ∫√(u₁² + α²u₂²),
/// parametrised by arc length s ∈ [0, ℓ].
///
/// It is stored as the unit-weight geodesic (α = 1) with unit-speed time
/// t = s/α and the dilation x = α x′, y = α y′ of the plane (the paper's
/// §1.4, eq. (9): the weight is a choice of scale in the plane).
#[derive(Clone, Copy, Debug)]
pub struct Se2Geodesic {
    pub(crate) ext: Ext,
    pub(crate) duration: f64,
    pub(crate) alpha: f64,
}

impl Se2Geodesic {
    /// The sub-Riemannian length ℓ = α·T (T the unit-weight time).
    pub fn length(&self) -> f64 {
        self.alpha * self.duration
    }

    /// The weight α.
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// The time T of the unit-weight geodesic (ℓ/α).
    pub fn unit_time(&self) -> f64 {
        self.duration
    }

    /// The class of the geodesic.
    pub fn class(&self) -> Class {
        self.ext.class()
    }

    /// The initial covector of the unit-weight geodesic.
    pub fn covector(&self) -> Covector {
        self.ext.covector()
    }

    /// The elliptic modulus k of the pendulum (C1: k = r, C2: k = 1/r,
    /// r² = h₁² + h₃²); `None` for C3, C4, C5.
    pub fn modulus(&self) -> Option<f64> {
        match self.ext {
            Ext::C1 { par, .. } | Ext::C2 { par, .. } => Some(par.k()),
            _ => None,
        }
    }

    /// The cut time of this geodesic in arc length: α·t_cut with t_cut from
    /// [`cut_time`](super::cut_time).
    pub fn cut_length(&self) -> f64 {
        self.alpha * self.ext.cut_time()
    }

    /// The pose at arc length s (θ continuous, not wrapped); any real s.
    pub fn point_at(&self, s: f64) -> Pose {
        let st = self.ext.eval(s / self.alpha);
        Pose::new(self.alpha * st.x, self.alpha * st.y, st.theta)
    }

    /// The controls (u₁, u₂) at arc length s: u₁ = h₁(t), u₂ = h₂(t)/α,
    /// t = s/α, so u₁² + α²u₂² = 1.
    pub fn controls_at(&self, s: f64) -> (f64, f64) {
        let st = self.ext.eval(s / self.alpha);
        (st.h1, st.h2 / self.alpha)
    }

    /// The end pose, θ wrapped to (−π, π].
    pub fn end(&self) -> Pose {
        self.point_at(self.length()).normalized()
    }

    /// Arc lengths s ∈ (0, ℓ) of the cusps: the sign changes of u₁ = h₁
    /// (every 2K of φ in C1, every 2kK of t in C2, at φ = 0 in C3).
    pub fn cusps(&self) -> Vec<f64> {
        self.ext
            .cusps(self.duration)
            .into_iter()
            .map(|t| self.alpha * t)
            .collect()
    }

    /// `n + 1` poses equally spaced in arc length (θ continuous).
    pub fn sample(&self, n: usize) -> Vec<Pose> {
        let n = n.max(1);
        (0..=n)
            .map(|i| self.point_at(self.length() * i as f64 / n as f64))
            .collect()
    }
}

/// The exponential map Exp(λ, t) of the unit-weight problem (α = 1): the
/// geodesic with initial covector λ and duration t ≥ 0 (its
/// [`end`](Se2Geodesic::end) is Exp(λ, t)). Closed forms per class, positions
/// from the Noether integrals
/// x + iy = (∫₀ᵗh₁² − i(h₂(0) − h₂(t)))/(h₁(0) + i h₃(0)) (see the crate docs).
pub fn exp_map(lambda: Covector, t: f64) -> Result<Se2Geodesic, Error> {
    if !(t >= 0.0) || !t.is_finite() {
        return Err(Error::InvalidLength {
            what: "time",
            value: t,
        });
    }
    Ok(Se2Geodesic {
        ext: Ext::from_covector(lambda),
        duration: t,
        alpha: 1.0,
    })
}

/// The cut time of the unit-weight geodesic with initial covector λ: the time
/// after which it stops being a minimiser.
///
/// | class | t_cut |
/// |---|---|
/// | C1 oscillation | 2K(k) (end point has θ = π) |
/// | C2 rotation | 2k·p₁(k), p₁ ∈ (K, 2K) the first positive root of f₁(p) = cn p (E(p) − p) − dn p sn p (not 2kK) |
/// | C3 separatrix, C5 line | ∞ |
/// | C4 rotation in place | π |
///
/// For the weight α the cut length is α·t_cut ([`Se2Geodesic::cut_length`]).
pub fn cut_time(lambda: Covector) -> f64 {
    Ext::from_covector(lambda).cut_time()
}

/// θ of a state wrapped, for residuals.
pub(crate) fn wrapped_residual(s: &State, target: Pose) -> [f64; 3] {
    [
        s.x - target.x,
        s.y - target.y,
        wrap_pi(s.theta - target.theta),
    ]
}
