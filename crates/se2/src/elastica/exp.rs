//! Closed-form extremals of Euler's elastic problem.

use crate::se2::exp::{param, param_of_logit};
use crate::{Error, Pose};
use hitch_elliptic::Parameter;
use std::f64::consts::PI;

/// The class of an extremal (`docs/math/se2-elastica.md#21-extremals-and-their-pendulum`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Class {
    /// C1, inflectional: the curvature changes sign.
    Inflectional,
    /// C2, non-inflectional: the tangent rotates monotonically.
    NonInflectional,
    /// C3, critical: the separatrix (one loop, asymptotically straight).
    Critical,
    /// r = 0: an arc of a circle.
    Circle,
    /// u ≡ 0: a straight segment.
    Line,
}

/// k₀ = 0.9089085575…, the root of 2E(k) = K(k).
pub(crate) const K0: f64 = 0.908_908_557_5;

#[derive(Clone, Copy, Debug)]
pub(crate) enum Ext {
    /// sin(γ/2) = k sn φ, cos(γ/2) = dn φ, c = 2kσ cn φ, φ = σs + φ₀.
    C1 {
        par: Parameter,
        phi0: f64,
        sigma: f64,
        at0: [f64; 5],
    },
    /// sin(γ/2) = s2 sn φ, cos(γ/2) = cn φ, c = 2 s2 σ dn φ/k, φ = σs/k + φ₀.
    C2 {
        s2: f64,
        par: Parameter,
        phi0: f64,
        sigma: f64,
        at0: [f64; 5],
    },
    /// sin(γ/2) = s2 tanh φ, cos(γ/2) = sech φ, c = 2 s2 σ sech φ, φ = σs + φ₀.
    C3 { s2: f64, phi0: f64, sigma: f64 },
    /// Constant curvature c (c = 0: a line).
    Circle { c: f64 },
    /// A straight segment run against the momentum (γ ≡ π): also u ≡ 0.
    Line,
    /// The k → 1 limit of C1 (`c2 = false`) or C2 (`c2 = true`) with
    /// K > [`GLUE_P`]: a half-soliton from phase `a` (sin(γ/2) = tanh u,
    /// u = a + σs), a straight run of length `ell` at γ = π, and a
    /// half-soliton entering at phase −P and ending at b, fixed by the length
    /// (C1:
    /// sin(γ/2) = −tanh v, C2: γ = 2π + 2gd v). Exact to e^{−2P} ≈ 2e-35
    /// relative to the Jacobi form, which cannot carry m_c < 1e-300
    /// (K > 345). `sg = −1`: the mirror image (γ ↦ −γ).
    Glued {
        sg: f64,
        c2: bool,
        sigma: f64,
        a: f64,
        ell: f64,
    },
}

/// Phase at which a half-soliton of [`Ext::Glued`] is cut: sech²P ≈ 7e-35,
/// π − γ = 4e^{−P} ≈ 2e-17.
pub(crate) const GLUE_P: f64 = 40.0;

fn at(par: &Parameter, u: f64) -> [f64; 5] {
    let (s, c, d, a, i) = par.sn_cn_dn_am_sn2(u);
    [s, c, d, a, i]
}

/// Unit-speed state at arc length s (x, y, θ, curvature, energy so far).
#[derive(Clone, Copy, Debug)]
pub(crate) struct EState {
    pub x: f64,
    pub y: f64,
    pub theta: f64,
    pub c: f64,
    pub energy: f64,
}

impl Ext {
    pub(crate) fn c1(par: Parameter, phi0: f64, sigma: f64) -> Self {
        Ext::C1 {
            par,
            phi0,
            sigma,
            at0: at(&par, phi0),
        }
    }
    pub(crate) fn c2(s2: f64, par: Parameter, phi0: f64, sigma: f64) -> Self {
        Ext::C2 {
            s2,
            par,
            phi0,
            sigma,
            at0: at(&par, phi0),
        }
    }

    pub(crate) fn class(&self) -> Class {
        match self {
            Ext::C1 { .. } => Class::Inflectional,
            Ext::C2 { .. } => Class::NonInflectional,
            Ext::C3 { .. } => Class::Critical,
            Ext::Glued { c2: false, .. } => Class::Inflectional,
            Ext::Glued { c2: true, .. } => Class::NonInflectional,
            Ext::Circle { c } if *c != 0.0 => Class::Circle,
            _ => Class::Line,
        }
    }

    /// From the pendulum state (γ₀, c₀) and r ≥ 0.
    pub(crate) fn from_pendulum(gamma0: f64, c0: f64, r: f64) -> Self {
        if r == 0.0 {
            return Ext::Circle { c: c0 };
        }
        let sigma = r.sqrt();
        // γ is an angle: the C1/C3 charts need cos(γ/2) ≥ 0, i.e. γ ∈ (−π, π].
        let (sh, ch) = (0.5 * crate::wrap_pi(gamma0)).sin_cos();
        if c0 == 0.0 && sh == 0.0 {
            return Ext::Circle { c: 0.0 };
        }
        if c0 == 0.0 && ch == 0.0 {
            return Ext::Line;
        }
        // m_c(C1) = cos²(γ/2) − c²/(4r) without cancellation.
        let q = 0.5 * c0.abs() / sigma;
        let d = (ch.abs() - q) * (ch.abs() + q);
        if d > 0.0 {
            let k = (sh * sh + q * q).sqrt().min(1.0);
            let par = param(k, d.min(1.0));
            let am0 = sh.atan2(0.5 * c0 / sigma);
            Ext::c1(par, par.f(am0), sigma)
        } else if d < 0.0 {
            // k² = 2r/(E + r) = 1/(q² + sin²(γ/2)), m_c = (q² − cos²)/(q² + sin²).
            let den = q * q + sh * sh;
            let k = (1.0 / den).sqrt().min(1.0);
            let par = param(k, (-d / den).min(1.0));
            let s2 = if c0 < 0.0 { -1.0 } else { 1.0 };
            let am0 = (s2 * sh).atan2(ch);
            Ext::c2(s2, par, par.f(am0), sigma)
        } else {
            let s2 = if c0 < 0.0 { -1.0 } else { 1.0 };
            Ext::C3 {
                s2,
                phi0: (s2 * sh).atanh(),
                sigma,
            }
        }
    }

    /// The state at arc length s (closed form).
    pub(crate) fn eval(&self, s: f64) -> EState {
        // (∫cos γ, ∫sin γ, γ(s) − γ₀, c(s), J(s)); then rotate by e^{−iγ₀}.
        let (ic, is, dgamma, c, en, g0sin, g0cos) = match *self {
            Ext::C1 {
                par,
                phi0,
                sigma,
                at0,
            } => {
                let (k, m) = (par.k(), par.m());
                let dphi = sigma * s;
                let [s0, c0, d0, _, i0] = at0;
                let (st, ct, dt, _, i1) = par.sn_cn_dn_am_sn2(phi0 + dphi);
                let ds = i1 - i0; // ∫ sn² dφ
                let ic = (dphi - 2.0 * m * ds) / sigma;
                let is = -2.0 * k * (ct - c0) / sigma;
                // γ/2 = asin(k sn φ) continuous: atan2(k sn, dn).
                let g0 = 2.0 * (k * s0).atan2(d0);
                let g1 = 2.0 * (k * st).atan2(dt);
                let en = 4.0 * sigma * m * (dphi - ds);
                let (sg, cg) = g0.sin_cos();
                (ic, is, g1 - g0, 2.0 * k * sigma * ct, en, sg, cg)
            }
            Ext::C2 {
                s2,
                par,
                phi0,
                sigma,
                at0,
            } => {
                let (k, m) = (par.k(), par.m());
                let dphi = sigma * s / k;
                let [s0, _, d0, a0, i0] = at0;
                let (st, _, dt, a1, i1) = par.sn_cn_dn_am_sn2(phi0 + dphi);
                let ds = i1 - i0;
                let ic = k * (dphi - 2.0 * ds) / sigma;
                // Δdn = m(sn₀² − snₜ²)/(dn₀ + dnₜ): no cancellation as k → 0 (near circles).
                let is = -2.0 * s2 * k * (s0 - st) * (s0 + st) / ((d0 + dt) * sigma);
                // γ = 2 s2 am φ.
                let dg = 2.0 * s2 * (a1 - a0);
                let g0 = 2.0 * s2 * a0;
                let en = 4.0 * sigma / k * (dphi - m * ds);
                let (sg, cg) = g0.sin_cos();
                (ic, is, dg, 2.0 * s2 * sigma * dt / k, en, sg, cg)
            }
            Ext::C3 { s2, phi0, sigma } => {
                let p1 = phi0 + sigma * s;
                let (t0, t1) = (phi0.tanh(), p1.tanh());
                let (h0, h1) = (1.0 / phi0.cosh(), 1.0 / p1.cosh());
                let ic = (2.0 * (t1 - t0) - sigma * s) / sigma;
                let is = -2.0 * s2 * (h1 - h0) / sigma;
                let gd = |u: f64| 2.0 * u.sinh().atan();
                let g0 = s2 * gd(phi0);
                let g1 = s2 * gd(p1);
                let en = 4.0 * sigma * (t1 - t0);
                let (sg, cg) = g0.sin_cos();
                (ic, is, g1 - g0, 2.0 * s2 * sigma * h1, en, sg, cg)
            }
            Ext::Glued {
                sg,
                c2,
                sigma,
                a,
                ell,
            } => {
                // Unrotated integrals ∫e^{iγ} of the three pieces (sg = +1).
                let p = GLUE_P;
                let gd = |u: f64| u.sinh().atan();
                let sa = (p - a) / sigma;
                let (ta, ha) = (a.tanh(), 1.0 / a.cosh());
                let piece_a = |u: f64| {
                    let (t, h) = (u.tanh(), 1.0 / u.cosh());
                    (
                        (2.0 * (t - ta) - (u - a)) / sigma,
                        -2.0 * (h - ha) / sigma,
                        2.0 * gd(u),
                        2.0 * sigma * h,
                        4.0 * sigma * (t - ta),
                    )
                };
                let (ic, is, g, c, en) = if s <= sa {
                    piece_a(a + sigma * s)
                } else if s <= sa + ell {
                    let (xa, ya, _, _, ea) = piece_a(p);
                    (xa - (s - sa), ya, PI, 0.0, ea)
                } else {
                    let (xa, ya, _, _, ea) = piece_a(p);
                    let v = -p + sigma * (s - sa - ell);
                    let (t, h) = (v.tanh(), 1.0 / v.cosh());
                    let (tp, hp) = (p.tanh(), 1.0 / p.cosh());
                    let dx = (2.0 * (t + tp) - (v + p)) / sigma;
                    let en = ea + 4.0 * sigma * (t + tp);
                    if c2 {
                        let dy = -2.0 * (h - hp) / sigma;
                        (
                            xa - ell + dx,
                            ya + dy,
                            2.0 * PI + 2.0 * gd(v),
                            2.0 * sigma * h,
                            en,
                        )
                    } else {
                        let dy = 2.0 * (h - hp) / sigma;
                        (xa - ell + dx, ya + dy, -2.0 * gd(v), -2.0 * sigma * h, en)
                    }
                };
                let g0 = 2.0 * gd(a);
                let (sg0, cg0) = g0.sin_cos();
                // x + iy = e^{−iγ₀}(ic + i·is), θ = γ − γ₀; then the mirror.
                return EState {
                    x: cg0 * ic + sg0 * is,
                    y: sg * (cg0 * is - sg0 * ic),
                    theta: sg * (g - g0),
                    c: sg * c,
                    energy: en,
                };
            }
            Ext::Circle { c } => {
                let th = c * s;
                // (e^{ics} − 1)/(ic) = s·e^{ics/2}·sinc(cs/2).
                let h = 0.5 * th;
                let sinc = if h.abs() < 1e-8 {
                    1.0 - h * h / 6.0
                } else {
                    h.sin() / h
                };
                let (sh, ch) = h.sin_cos();
                return EState {
                    x: s * sinc * ch,
                    y: s * sinc * sh,
                    theta: th,
                    c,
                    energy: c * c * s,
                };
            }
            Ext::Line => {
                return EState {
                    x: s,
                    y: 0.0,
                    theta: 0.0,
                    c: 0.0,
                    energy: 0.0,
                };
            }
        };
        // x + iy = e^{−iγ₀}(ic + i·is).
        EState {
            x: g0cos * ic + g0sin * is,
            y: g0cos * is - g0sin * ic,
            theta: dgamma,
            c,
            energy: en,
        }
    }

    /// (r, γ₀) of the pendulum.
    pub(crate) fn pendulum0(&self) -> (f64, f64) {
        match *self {
            Ext::C1 {
                par, sigma, at0, ..
            } => (sigma * sigma, 2.0 * (par.k() * at0[0]).atan2(at0[2])),
            Ext::C2 { s2, sigma, at0, .. } => (sigma * sigma, 2.0 * s2 * at0[3]),
            Ext::C3 { s2, phi0, sigma } => (sigma * sigma, 2.0 * s2 * phi0.sinh().atan()),
            Ext::Glued { sg, sigma, a, .. } => (sigma * sigma, 2.0 * sg * a.sinh().atan()),
            _ => (0.0, 0.0),
        }
    }

    /// The Maxwell bound t₁^MAX (∞ for C3 and lines).
    pub(crate) fn max_length(&self) -> f64 {
        match *self {
            Ext::C1 { par, sigma, .. } => {
                if par.k() <= K0 {
                    4.0 * par.complete_k() / sigma
                } else {
                    2.0 * p1z(&par) / sigma
                }
            }
            Ext::C2 { par, sigma, .. } => 2.0 * par.k() * par.complete_k() / sigma,
            Ext::Circle { c } if c != 0.0 => 2.0 * PI / c.abs(),
            // The bound of the limit family: phase run 2K + a (C2: 2K; C1:
            // 2p₁ᶻ = 2K + O(1/K)), i.e. the end phase b ≤ a.
            Ext::Glued { sigma, ell, .. } => ell + 2.0 * GLUE_P / sigma,
            _ => f64::INFINITY,
        }
    }
}

/// p₁ᶻ(k) ∈ (K, 2K) for k > k₀: the root of f_z(p) = sn dn − (2E(p) − p) cn,
/// f_z′ = (2E(p) − p) sn dn; f_z(K) = k′ > 0 > f_z(2K) = 2(2E − K).
pub(crate) fn p1z(par: &Parameter) -> f64 {
    let kk = par.complete_k();
    let f = |p: f64| {
        let (s, c, d) = par.sn_cn_dn(p);
        let e = 2.0 * par.epsilon(p) - p;
        (s * d - e * c, e * s * d)
    };
    if f(2.0 * kk).0 >= 0.0 {
        return 2.0 * kk;
    }
    crate::root::bracketed_newton(f, (kk, 2.0 * kk), 1.5 * kk, false)
}

/// An Euler elastica of length L from (0, 0, 0), parametrised by arc length.
#[derive(Clone, Copy, Debug)]
pub struct Elastica {
    pub(crate) ext: Ext,
    /// Length of the unit-scale extremal (1 after normalisation).
    pub(crate) unit_len: f64,
    /// Dilation factor: the curve is scale·(unit curve)(s/scale).
    pub(crate) scale: f64,
    /// Mirror y ↦ −y applied.
    pub(crate) mirror: bool,
}

impl Elastica {
    /// The extremal with pendulum initial state (γ₀, c₀) (γ₀ = θ(0) − β the
    /// tangent angle relative to the momentum direction, c₀ = u(0) the initial
    /// curvature), pendulum constant r = |p| ≥ 0, and length L > 0.
    pub fn from_pendulum(gamma0: f64, c0: f64, r: f64, length: f64) -> Result<Self, Error> {
        for (what, v) in [("gamma0", gamma0), ("c0", c0), ("r", r)] {
            if !v.is_finite() {
                return Err(Error::NotFinite { what, value: v });
            }
        }
        if !(r >= 0.0) {
            return Err(Error::InvalidLength {
                what: "pendulum constant r",
                value: r,
            });
        }
        if !(length > 0.0) || !length.is_finite() {
            return Err(Error::InvalidLength {
                what: "length",
                value: length,
            });
        }
        Ok(Self {
            ext: Ext::from_pendulum(gamma0, c0, r),
            unit_len: length,
            scale: 1.0,
            mirror: false,
        })
    }

    /// The extremal in elliptic coordinates, with the modulus given by its
    /// complementary parameter m_c = 1 − k² (so that k → 1 keeps full
    /// precision, down to m_c = 1e-300), φ the pendulum phase:
    /// * [`Class::Inflectional`]: sin(γ/2) = k sn φ, curvature 2kσ cn φ,
    ///   φ = σs + φ₀, 0 < m_c ≤ 1; `sign` is ignored;
    /// * [`Class::NonInflectional`]: sin(γ/2) = s₂ sn φ, curvature
    ///   2s₂σ dn φ/k, φ = σs/k + φ₀, s₂ = `sign` ∈ {+1, −1}, 0 < m_c < 1;
    ///
    /// with σ = √r > 0 and length L > 0; rotated so that θ(0) = 0 (γ = θ − β).
    /// Errors: non-finite values, m_c or σ out of range, another class.
    pub fn from_elliptic(
        class: Class,
        sign: f64,
        mc: f64,
        phi0: f64,
        sigma: f64,
        length: f64,
    ) -> Result<Self, Error> {
        for (what, v) in [
            ("sign", sign),
            ("m_c", mc),
            ("phi0", phi0),
            ("sigma", sigma),
        ] {
            if !v.is_finite() {
                return Err(Error::NotFinite { what, value: v });
            }
        }
        if !(length > 0.0) || !length.is_finite() {
            return Err(Error::InvalidLength {
                what: "length",
                value: length,
            });
        }
        if !(sigma > 0.0) {
            return Err(Error::InvalidParameter {
                what: "sigma",
                value: sigma,
            });
        }
        let c2 = class == Class::NonInflectional;
        // m_c = 1 exactly is k = 0, which C2 cannot have.
        #[allow(clippy::float_cmp)]
        let bad = !(mc > 0.0) || mc > 1.0 || (c2 && mc == 1.0);
        if bad {
            return Err(Error::InvalidParameter {
                what: "complementary parameter m_c",
                value: mc,
            });
        }
        let par = param((1.0 - mc).max(0.0).sqrt(), mc);
        let ext = match class {
            Class::Inflectional => Ext::c1(par, phi0, sigma),
            Class::NonInflectional => {
                Ext::c2(if sign < 0.0 { -1.0 } else { 1.0 }, par, phi0, sigma)
            }
            _ => {
                return Err(Error::InvalidParameter {
                    what: "class (Inflectional or NonInflectional)",
                    value: f64::NAN,
                });
            }
        };
        Ok(Self {
            ext,
            unit_len: length,
            scale: 1.0,
            mirror: false,
        })
    }

    /// The initial covector (h₁, h₂, h₃)(0) of the elastica (H = h₁ + h₂²/2,
    /// u = h₂, ḣ₁ = −h₂h₃, ḣ₂ = h₃, ḣ₃ = h₁h₂), at the scale of the curve.
    pub fn initial_covector(&self) -> [f64; 3] {
        // h₁ = −r cos γ₀, h₃ = −r sin γ₀ (unit scale), c₀ = curvature.
        let (r, g0) = self.ext.pendulum0();
        let sc = self.scale;
        let m = if self.mirror { -1.0 } else { 1.0 };
        [
            -r * g0.cos() / (sc * sc),
            self.curvature_at(0.0),
            -m * r * g0.sin() / (sc * sc * sc),
        ]
    }

    /// The length L.
    pub fn length(&self) -> f64 {
        self.scale * self.unit_len
    }

    /// The class of the extremal.
    pub fn class(&self) -> Class {
        self.ext.class()
    }

    /// The elliptic modulus k (C1, C2), else `None`.
    pub fn modulus(&self) -> Option<f64> {
        match self.ext {
            Ext::C1 { par, .. } | Ext::C2 { par, .. } => Some(par.k()),
            Ext::Glued { .. } => Some(1.0),
            _ => None,
        }
    }

    fn unit_state(&self, s: f64) -> EState {
        let mut st = self.ext.eval(s / self.scale);
        if self.mirror {
            st.y = -st.y;
            st.theta = -st.theta;
            st.c = -st.c;
        }
        st
    }

    /// The pose at arc length s (θ continuous).
    pub fn point_at(&self, s: f64) -> Pose {
        let st = self.unit_state(s);
        Pose::new(self.scale * st.x, self.scale * st.y, st.theta)
    }

    /// The curvature u(s) = θ̇(s) (the control).
    pub fn curvature_at(&self, s: f64) -> f64 {
        self.unit_state(s).c / self.scale
    }

    /// The end pose, θ wrapped to (−π, π].
    pub fn end(&self) -> Pose {
        self.point_at(self.length()).normalized()
    }

    /// The elastic energy J = ∫₀ᴸ u² ds (no factor ½). Under dilation by λ,
    /// J scales as 1/λ.
    pub fn energy(&self) -> f64 {
        self.ext.eval(self.unit_len).energy / self.scale
    }

    /// The Maxwell bound t₁^MAX of this extremal, in arc length: beyond it
    /// the elastica is not optimal (`docs/math/se2-elastica.md#23-the-maxwell-bound`). It is only an upper bound of
    /// the cut time.
    pub fn max_length(&self) -> f64 {
        self.scale * self.ext.max_length()
    }

    /// The conjugate-point (stability) test: `true` if the Jacobian
    /// ∂(x, y, θ)(s)/∂(w, φ₀, σ) of the exponential map (w = ln(m/m_c))
    /// keeps its sign on (0, L], i.e. no conjugate point before L, so the
    /// elastica is a strict local minimiser (stable). Circles and lines:
    /// stable iff L < t₁^MAX (a full circle is conjugate).
    pub fn is_stable(&self) -> bool {
        stable(&self.ext, self.unit_len)
    }

    /// `n + 1` poses equally spaced in arc length.
    pub fn sample(&self, n: usize) -> Vec<Pose> {
        let n = n.max(1);
        (0..=n)
            .map(|i| self.point_at(self.length() * i as f64 / n as f64))
            .collect()
    }
}

/// The Maxwell bound t₁^MAX of the extremal with pendulum state (γ₀, c₀) and
/// constant r (see the module table); ∞ for C3 and lines.
pub fn max_length(gamma0: f64, c0: f64, r: f64) -> Result<f64, Error> {
    Ok(Elastica::from_pendulum(gamma0, c0, r, 1.0)?
        .ext
        .max_length())
}

/// Conjugate-point test on (0, len]: the sign of det ∂q(s)/∂(w, φ₀, σ) must
/// not change (16 samples, forward differences).
pub(crate) fn stable(e: &Ext, len: f64) -> bool {
    // The class of the extremal: C1, or C2 with the sign s₂ = ±1.
    let (c2, w, phi0, sigma) = match *e {
        Ext::C1 {
            par, phi0, sigma, ..
        } => (None, par.m().ln() - par.mc().ln(), phi0, sigma),
        Ext::C2 {
            s2,
            par,
            phi0,
            sigma,
            ..
        } => (
            Some(if s2 > 0.0 { 1.0 } else { -1.0 }),
            par.m().ln() - par.mc().ln(),
            phi0,
            sigma,
        ),
        // C3 and lines have no conjugate points; circles up to a full turn.
        _ => return len < e.max_length() * (1.0 + 1e-12),
    };
    // Parameters (w, φ₀, σ) at fixed s: Δφ = σ s (C1) or σ s/k (C2); the
    // extremal is built with the unit-length convention, so evaluate at s.
    let build = |w: f64, p: f64, sg: f64| {
        let par = param_of_logit(w);
        match c2 {
            None => Ext::c1(par, p, sg),
            Some(s2) => Ext::c2(s2, par, p, sg),
        }
    };
    let hs = [1e-6, 1e-7 * phi0.abs().max(1.0), 1e-7 * sigma.max(1e-3)];
    let base = build(w, phi0, sigma);
    let pert = [
        build(w + hs[0], phi0, sigma),
        build(w, phi0 + hs[1], sigma),
        build(w, phi0, sigma + hs[2]),
    ];
    let mut sign = 0.0;
    let n = 16;
    for i in 1..=n {
        let s = len * i as f64 / n as f64;
        let b = base.eval(s);
        let mut j = [[0.0; 3]; 3];
        for (c, p) in pert.iter().enumerate() {
            let q = p.eval(s);
            j[0][c] = (q.x - b.x) / hs[c];
            j[1][c] = (q.y - b.y) / hs[c];
            j[2][c] = (q.theta - b.theta) / hs[c];
        }
        let det = j[0][0] * (j[1][1] * j[2][2] - j[1][2] * j[2][1])
            - j[0][1] * (j[1][0] * j[2][2] - j[1][2] * j[2][0])
            + j[0][2] * (j[1][0] * j[2][1] - j[1][1] * j[2][0]);
        // Ignore values at the level of the difference noise.
        let scale: f64 = j.iter().flatten().map(|v| v.abs()).fold(0.0, f64::max);
        if det.abs() <= 1e-6 * scale.powi(3) {
            continue;
        }
        // Signs are exactly ±1 (or 0 before the first sample).
        #[allow(clippy::float_cmp)]
        let flipped = sign != 0.0 && det.signum() != sign;
        if sign == 0.0 {
            sign = det.signum();
        } else if flipped {
            return false;
        }
    }
    true
}
