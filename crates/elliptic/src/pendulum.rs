//! The mathematical pendulum θ̈ = −α sin θ solved in Jacobi functions, in the
//! elliptic coordinates of Ardentov & Sachkov.
//!
//! This one pendulum is the vertical subsystem of the Euler elastica, of the
//! sub-Riemannian problem on SE(2) and of the Engel problem (see
//! `docs/math/se2-elastica.md#12-the-pendulum-on-the-double-cover` and
//! `#21-extremals-and-their-pendulum` in the repository).
//!
//! With σ = √α (α > 0) and the energy E = c²/2 − α cos θ (c = θ̇):
//!
//! | motion | condition | solution | period |
//! |---|---|---|---|
//! | [`Motion::Oscillation`] | −α < E < α | sin(θ/2) = k sn u, cos(θ/2) = dn u, c = 2kσ cn u, u = u₀ + σt, k² = (E+α)/(2α) | 4K/σ |
//! | [`Motion::Rotation`] | E > α | sin(θ/2) = s sn w, cos(θ/2) = cn w, c = 2sσ dn w / k, w = w₀ + σt/k, k² = 2α/(E+α) | 2kK/σ (one turn) |
//! | [`Motion::Separatrix`] | E = α, c ≠ 0 | sin(θ/2) = s tanh u, cos(θ/2) = sech u, c = 2sσ sech u | ∞ |
//! | [`Motion::StableEquilibrium`] | E = −α | θ = 0 | — |
//! | [`Motion::UnstableEquilibrium`] | E = α, c = 0 | θ = π | — |
//! | [`Motion::Free`] | α = 0 | θ = θ₀ + ct | 2π/\|c\| |
//!
//! The class is decided from the complementary parameter computed without
//! cancellation, m_c = cos²(θ/2) − c²/(4α) (oscillation when > 0), as
//! accuracy near the separatrix requires. A pendulum with α < 0 is the one
//! with −α in the angle θ + π ([`Pendulum::new`] takes α ≥ 0).

use crate::error::EllipticError;
use crate::fp::madd;
use crate::jacobi::Ctx;
use std::f64::consts::PI;

/// θ̈ = −α sin θ. Build with [`Pendulum::new`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pendulum {
    alpha: f64,
}

/// One motion of the pendulum, with its elliptic coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Motion {
    /// Oscillation about θ = 0 (E < α): modulus k ∈ (0, 1), phase u₀.
    Oscillation {
        /// Modulus k = √((E + α)/(2α)).
        k: f64,
        /// Complementary parameter m_c = 1 − k².
        mc: f64,
        /// σ = √α.
        sigma: f64,
        /// Phase u₀ (sn, cn, dn are evaluated at u = u₀ + σt).
        u0: f64,
        /// 2π-offset so that θ(0) equals the input angle exactly in class.
        offset: f64,
    },
    /// Rotation (E > α) in the direction `sign` = sign c.
    Rotation {
        /// Modulus k = √(2α/(E + α)).
        k: f64,
        /// Complementary parameter m_c = 1 − k².
        mc: f64,
        /// σ = √α.
        sigma: f64,
        /// Phase w₀ (Jacobi functions at w = w₀ + σt/k).
        w0: f64,
        /// ±1, the direction of rotation.
        sign: f64,
        /// Multiple of 2π added to θ.
        offset: f64,
    },
    /// The separatrix E = α, c ≠ 0.
    Separatrix {
        /// σ = √α.
        sigma: f64,
        /// Phase u₀ (u = u₀ + σt).
        u0: f64,
        /// ±1, the direction of motion.
        sign: f64,
        /// Multiple of 2π added to θ.
        offset: f64,
    },
    /// Rest at the stable equilibrium θ = 0 (mod 2π).
    StableEquilibrium {
        /// θ (a multiple of 2π).
        theta: f64,
    },
    /// Rest at the unstable equilibrium θ = π (mod 2π).
    UnstableEquilibrium {
        /// θ (π mod 2π).
        theta: f64,
    },
    /// α = 0: uniform rotation θ = θ₀ + ct (rest when c = 0).
    Free {
        /// θ₀.
        theta0: f64,
        /// Angular velocity c.
        c: f64,
    },
}

/// Wrap to (−π, π].
// The crate's own wrap to (−π, π], not hitch-core's: this is the bottom
// layer (no dependency on hitch-core and its nalgebra), and beyond |a| = 3π
// the two round differently (a − 2π·round(a/2π) here, an exact remainder
// there), which would move initial phases by an ulp.
fn wrap(a: f64) -> f64 {
    let r = a - 2.0 * PI * (a / (2.0 * PI)).round();
    if r <= -PI { r + 2.0 * PI } else { r }
}

impl Pendulum {
    /// θ̈ = −α sin θ with finite α ≥ 0. (For α < 0 substitute θ ↦ θ + π and
    /// use −α.)
    pub fn new(alpha: f64) -> Result<Self, EllipticError> {
        if !alpha.is_finite() || alpha < 0.0 {
            return Err(EllipticError::InvalidPendulum { alpha });
        }
        Ok(Self { alpha })
    }

    /// α.
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// Energy E = c²/2 − α cos θ.
    pub fn energy(&self, theta: f64, c: f64) -> f64 {
        0.5 * c * c - self.alpha * theta.cos()
    }

    /// The motion through the state (θ, c) at t = 0. Non-finite input gives
    /// an error.
    pub fn motion(&self, theta: f64, c: f64) -> Result<Motion, EllipticError> {
        if !theta.is_finite() || !c.is_finite() {
            return Err(EllipticError::NotFinite {
                what: "pendulum state",
            });
        }
        let alpha = self.alpha;
        if alpha == 0.0 {
            return Ok(Motion::Free { theta0: theta, c });
        }
        let sigma = alpha.sqrt();
        let w = wrap(theta);
        let offset = theta - w;
        let (sh, ch) = (0.5 * w).sin_cos();
        let q = c * c / (4.0 * alpha);
        // m of the oscillation, and its complement without cancellation.
        let m1 = madd(sh, sh, q);
        let mc1 = madd(ch, ch, -q);
        if m1 == 0.0 {
            return Ok(Motion::StableEquilibrium { theta });
        }
        // At rest within the rounding of π (cos²(fl(π)/2) ≈ 3.7e-33): the
        // unstable equilibrium. The exact motion from fl(π) is an oscillation
        // of period ≈ 155/σ that stays within 1e-14 of π for t < 20/σ.
        if c == 0.0 && mc1.abs() <= f64::EPSILON * f64::EPSILON {
            return Ok(Motion::UnstableEquilibrium { theta });
        }
        if mc1 > 0.0 {
            let k = m1.sqrt();
            // am u0 = atan2(sin(θ/2)/k, c/(2kσ)); u0 = F(am u0).
            let amp = (sh / k).atan2(c / (2.0 * k * sigma));
            let u0 = crate::incomplete::f(amp, 1.0 - mc1, mc1);
            Ok(Motion::Oscillation {
                k,
                mc: mc1,
                sigma,
                u0,
                offset,
            })
        } else if mc1 < 0.0 {
            let m = 1.0 / m1;
            let k = m.sqrt();
            let mc = -mc1 / m1;
            let sign = if c > 0.0 { 1.0 } else { -1.0 };
            let w0 = crate::incomplete::f(sign * 0.5 * w, 1.0 - mc, mc);
            Ok(Motion::Rotation {
                k,
                mc,
                sigma,
                w0,
                sign,
                offset,
            })
        } else if c == 0.0 {
            Ok(Motion::UnstableEquilibrium { theta })
        } else {
            let sign = if c > 0.0 { 1.0 } else { -1.0 };
            let u0 = sign * sh.atanh();
            Ok(Motion::Separatrix {
                sigma,
                u0,
                sign,
                offset,
            })
        }
    }
}

impl Motion {
    /// The state (θ(t), θ̇(t)); θ is continuous in t (not wrapped).
    pub fn state_at(&self, t: f64) -> (f64, f64) {
        match *self {
            Motion::Oscillation {
                k,
                mc,
                sigma,
                u0,
                offset,
            } => {
                let ctx = Ctx::new(1.0 - mc, mc);
                let (sn, cn, dn, _) = ctx.eval(madd(sigma, t, u0));
                (offset + 2.0 * (k * sn).atan2(dn), 2.0 * k * sigma * cn)
            }
            Motion::Rotation {
                k,
                mc,
                sigma,
                w0,
                sign,
                offset,
            } => {
                let w = madd(sigma / k, t, w0);
                let ctx = Ctx::new(1.0 - mc, mc);
                let (_, _, dn, _) = ctx.eval(w);
                let am = crate::jacobi::am(w, 1.0 - mc, mc);
                (offset + 2.0 * sign * am, 2.0 * sign * sigma * dn / k)
            }
            Motion::Separatrix {
                sigma,
                u0,
                sign,
                offset,
            } => {
                let u = madd(sigma, t, u0);
                (
                    offset + 2.0 * sign * u.sinh().atan(),
                    2.0 * sign * sigma / u.cosh(),
                )
            }
            Motion::StableEquilibrium { theta } | Motion::UnstableEquilibrium { theta } => {
                (theta, 0.0)
            }
            Motion::Free { theta0, c } => (madd(c, t, theta0), c),
        }
    }

    /// The period of the motion in t: 4K/σ (oscillation), 2kK/σ (one full
    /// turn of a rotation), 2π/|c| (free rotation); `None` where the motion is
    /// not periodic (separatrix, equilibria, rest).
    pub fn period(&self) -> Option<f64> {
        match *self {
            Motion::Oscillation { mc, sigma, .. } => {
                Some(4.0 * crate::complete::k_from(1.0 - mc, mc) / sigma)
            }
            Motion::Rotation { k, mc, sigma, .. } => {
                Some(2.0 * k * crate::complete::k_from(1.0 - mc, mc) / sigma)
            }
            Motion::Free { c, .. } if c != 0.0 => Some(2.0 * PI / c.abs()),
            _ => None,
        }
    }

    /// The modulus k of the motion (1 on the separatrix, 0 at the stable
    /// equilibrium); `None` for α = 0 or the unstable equilibrium.
    pub fn modulus(&self) -> Option<f64> {
        match *self {
            Motion::Oscillation { k, .. } | Motion::Rotation { k, .. } => Some(k),
            Motion::Separatrix { .. } => Some(1.0),
            Motion::StableEquilibrium { .. } => Some(0.0),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Classical RK4 on θ̈ = −α sin θ with a small fixed step.
    fn rk4(alpha: f64, theta: f64, c: f64, t: f64) -> (f64, f64) {
        let n = (t.abs() / 2e-4).ceil().max(1.0) as usize;
        let h = t / n as f64;
        let f = |th: f64, cc: f64| (cc, -alpha * th.sin());
        let (mut th, mut cc) = (theta, c);
        for _ in 0..n {
            let (a1, b1) = f(th, cc);
            let (a2, b2) = f(th + 0.5 * h * a1, cc + 0.5 * h * b1);
            let (a3, b3) = f(th + 0.5 * h * a2, cc + 0.5 * h * b2);
            let (a4, b4) = f(th + h * a3, cc + h * b3);
            th += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
            cc += h / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4);
        }
        (th, cc)
    }

    #[test]
    fn every_class_against_rk4() {
        let cases: &[(f64, f64, f64, &str)] = &[
            (2.0, 0.3, 0.7, "osc"),
            (0.5, -2.0, 0.1, "osc"),
            (1.0, 1.0, 3.0, "rot"),
            (3.0, -0.5, -5.0, "rot"),
            (1.0, 0.0, 2.0, "sep"),
            (1.0, 0.0, 0.0, "stable"),
            (1.0, PI, 0.0, "unstable"),
            (0.0, 0.4, 1.3, "free"),
            (1.0, 7.0, 0.2, "osc"), // θ outside (−π, π]
        ];
        for &(alpha, th0, c0, class) in cases {
            let p = Pendulum::new(alpha).unwrap();
            let mo = p.motion(th0, c0).unwrap();
            let ok = matches!(
                (&mo, class),
                (Motion::Oscillation { .. }, "osc")
                    | (Motion::Rotation { .. }, "rot")
                    | (Motion::Separatrix { .. }, "sep")
                    | (Motion::StableEquilibrium { .. }, "stable")
                    | (Motion::UnstableEquilibrium { .. }, "unstable")
                    | (Motion::Free { .. }, "free")
            );
            assert!(ok, "{class}: {mo:?}");
            let (a0, b0) = mo.state_at(0.0);
            assert!(
                (a0 - th0).abs() < 1e-14 && (b0 - c0).abs() < 1e-14,
                "{class} t=0: {a0} {b0}"
            );
            for &t in &[0.5, 2.0, 6.0] {
                let (a, b) = mo.state_at(t);
                let (ra, rb) = rk4(alpha, th0, c0, t);
                assert!(
                    (a - ra).abs() < 1e-10 && (b - rb).abs() < 1e-10,
                    "{class} t={t}: {a} {ra} {b} {rb}"
                );
            }
        }
    }

    #[test]
    fn periods() {
        let p = Pendulum::new(4.0).unwrap();
        let mo = p.motion(0.5, 0.0).unwrap();
        let t = mo.period().unwrap();
        let (a, b) = mo.state_at(t);
        assert!((a - 0.5).abs() < 1e-13 && b.abs() < 1e-13);
        let rot = p.motion(0.0, 5.0).unwrap();
        let t = rot.period().unwrap();
        let (a, _) = rot.state_at(t);
        assert!((a - 2.0 * PI).abs() < 1e-12, "{a}");
        assert!(Pendulum::new(f64::NAN).is_err());
        assert!(Pendulum::new(-1.0).is_err());
        assert!(p.motion(f64::INFINITY, 0.0).is_err());
    }
}
