//! The glued-separatrix limit: two half-solitons joined by a straight
//! segment, for targets whose Jacobi form needs K > 345; its
//! Levenberg–Marquardt is a [`Glued`] problem ([`crate::lm3::Equations`])
//! run on `hitch_core::lm::damped`.

use super::lm::residual;
use crate::Pose;
use crate::elastica::exp::{Elastica, Ext, GLUE_P};
use crate::lm3::{self, At, Equations};
use crate::pose::wrap_pi;
use std::f64::consts::PI;
/// The glued-separatrix extremal (sg, c2) of unit length with z = (ln σ, a, b),
/// if its straight run is non-negative.
pub(super) fn glued(sg: f64, c2: bool, z: [f64; 3]) -> Option<Ext> {
    let sigma = z[0].exp();
    let ell = 1.0 - (2.0 * GLUE_P + z[2] - z[1]) / sigma;
    (ell >= 0.0 && sigma.is_finite()).then_some(Ext::Glued {
        sg,
        c2,
        sigma,
        a: z[1],
        ell,
    })
}

/// The equations of [`glued`] (sg, c2) in z = (ln σ, a, b).
struct Glued {
    sg: f64,
    c2: bool,
    target: Pose,
}

impl Equations for Glued {
    type Ext = Ext;

    fn eval(&self, z: [f64; 3]) -> Option<(Ext, [f64; 3])> {
        glued(self.sg, self.c2, z).map(|e| (e, residual(&e, self.target).0))
    }

    fn jacobian(&self, p: &At<Ext>) -> Option<[[f64; 3]; 3]> {
        let step = |_, v: f64| 1e-7 * v.abs().max(1.0);
        lm3::forward_jacobian(p.z, &p.r, step, |_, zp| Some(self.eval(zp)?.1))
    }

    fn next(&self, z: [f64; 3], d: [f64; 3]) -> [f64; 3] {
        let d = lm3::limit_step(d, [1.0; 3]);
        [z[0] + d[0], z[1] + d[1], z[2] + d[2]]
    }
}

/// Levenberg–Marquardt for [`glued`] ([`Glued`] on
/// `hitch_core::lm::damped`, forward differences).
pub(super) fn lm_glued(sg: f64, c2: bool, z0: [f64; 3], target: Pose, tol: f64) -> Option<Ext> {
    let p = lm3::solve(&Glued { sg, c2, target }, z0, tol, 60, 12).ok()?;
    Some(p.e)
}

/// (sg, c2, z) of a C1/C2 candidate with K > P + 5 in the coordinates of
/// [`glued`]: the start phase relative to its loop centre (C1: 0 mod 4K
/// ascending, 2K descending = mirrored; C2: 0 mod 2K, s₂ = sg), σ_g the
/// phase rate, b = a + Δφ − 2K.
pub(super) fn glued_coords(e: &Elastica) -> Option<(f64, bool, [f64; 3])> {
    let m = if e.mirror { -1.0 } else { 1.0 };
    let (sg, c2, a, rate, kk) = match e.ext {
        Ext::C1 {
            par, phi0, sigma, ..
        } => {
            let kk = par.complete_k();
            let u = phi0.rem_euclid(4.0 * kk);
            if u < kk || u > 3.0 * kk {
                (
                    m,
                    false,
                    if u > 3.0 * kk { u - 4.0 * kk } else { u },
                    sigma,
                    kk,
                )
            } else {
                (-m, false, u - 2.0 * kk, sigma, kk)
            }
        }
        Ext::C2 {
            s2,
            par,
            phi0,
            sigma,
            ..
        } => {
            let kk = par.complete_k();
            let u = phi0.rem_euclid(2.0 * kk);
            (
                m * s2,
                true,
                if u > kk { u - 2.0 * kk } else { u },
                sigma / par.k(),
                kk,
            )
        }
        _ => return None,
    };
    if !(kk > GLUE_P + 5.0) {
        return None;
    }
    let dphi = rate * e.unit_len;
    Some((sg, c2, [rate.ln(), a, a + dphi - 2.0 * kk]))
}

/// Candidates of the glued-separatrix limit (targets with |q₁| → L whose
/// optimum needs K > 345, beyond the Jacobi parametrisation): C1 and C2
/// limits, both mirror orientations, seeded like [`boundary_seeds`].
pub(super) fn glued_candidates(q: Pose, tol: f64, from: &[Elastica]) -> Vec<Ext> {
    let rho = q.x.hypot(q.y);
    let at = |v: f64| v.sin().clamp(-0.999_999, 0.999_999).atanh();
    let mut out: Vec<Ext> = Vec::new();
    let push = |e: Ext, out: &mut Vec<Ext>| {
        let en = e.eval(1.0).energy;
        if !out
            .iter()
            .any(|o| (o.eval(1.0).energy - en).abs() <= 1e-9 * en)
        {
            out.push(e);
        }
    };
    // The Jacobi candidates with K > P in glued coordinates.
    for e in from {
        if let Some((sg, c2, z)) = glued_coords(e)
            && let Some(g) = lm_glued(sg, c2, z, q, tol)
        {
            push(g, &mut out);
        }
    }
    for sg in [1.0, -1.0] {
        // Solve for the mirrored target when sg = −1.
        let (y, th) = (sg * q.y, sg * q.theta);
        let psi = y.atan2(q.x);
        let g0 = wrap_pi(PI - psi);
        for c2 in [false, true] {
            let a = at(0.5 * g0);
            let b = if c2 {
                at(0.5 * wrap_pi(th + g0))
            } else {
                -at(0.5 * wrap_pi(th + g0))
            };
            for (da, db) in [(0.0, 0.0), (0.8, 0.0), (-0.8, 0.0), (0.0, 0.8), (0.0, -0.8)] {
                let (a, b) = (a + da, b + db);
                let d = 2.0 * (1.0 - a.tanh()) + 2.0 * (1.0 + b.tanh());
                let sigma = (d / (1.0 - rho)).max(2.5 * GLUE_P);
                if let Some(e) = lm_glued(sg, c2, [sigma.ln(), a, b], q, tol) {
                    push(e, &mut out);
                }
            }
        }
    }
    out
}
