//! The Newton domains of the boundary equations: C1, C2₊ and C2₋, and
//! their unknowns z = (w, φ₀, Δφ).

use crate::elastica::exp::{Elastica, Ext, K0, p1z};
use crate::se2::exp::{logit, param_of_logit};
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Dom(pub(super) u8);

impl Dom {
    pub(super) const ALL: [Dom; 3] = [Dom(0), Dom(1), Dom(2)];
    pub(super) fn ext(self, w: f64, phi0: f64, dphi: f64) -> Ext {
        self.ext_par(param_of_logit(w), phi0, dphi)
    }
    pub(super) fn ext_par(self, par: hitch_elliptic::Parameter, phi0: f64, dphi: f64) -> Ext {
        match self.0 {
            0 => Ext::c1(par, phi0, dphi),
            1 => Ext::c2(1.0, par, phi0, par.k() * dphi),
            _ => Ext::c2(-1.0, par, phi0, par.k() * dphi),
        }
    }
    pub(super) fn slots(self) -> (usize, usize) {
        match self.0 {
            0 => (0, 4),
            1 => (4, 2),
            _ => (6, 2),
        }
    }
}

/// Max phase run Δφ of an extremal (L = 1 ≤ t₁^MAX ⇔ Δφ ≤ this).
pub(super) fn dphi_max(dom: Dom, e: &Ext) -> f64 {
    match e {
        Ext::C1 { par, .. } => {
            if par.k() <= K0 {
                4.0 * par.complete_k()
            } else {
                2.0 * p1z(par)
            }
        }
        Ext::C2 { par, .. } => 2.0 * par.complete_k(),
        _ => {
            let _ = dom;
            f64::INFINITY
        }
    }
}

pub(super) fn push_z(v: &mut Vec<(Dom, [f64; 3])>, dom: Dom, z: [f64; 3]) {
    if !v
        .iter()
        .any(|(d, r)| *d == dom && (r[0] - z[0]).abs() < 1e-6 && (r[2] - z[2]).abs() < 1e-6)
    {
        v.push((dom, z));
    }
}

/// (domain, z) of a C1/C2 candidate (its unit-length phase run).
pub(super) fn coords_of(e: &Elastica) -> Option<(Dom, [f64; 3])> {
    if e.mirror {
        return None;
    }
    match e.ext {
        Ext::C1 {
            par, phi0, sigma, ..
        } => Some((Dom(0), [logit(&par), phi0, sigma])),
        Ext::C2 {
            s2,
            par,
            phi0,
            sigma,
            ..
        } => Some((
            Dom(if s2 > 0.0 { 1 } else { 2 }),
            [logit(&par), phi0, sigma / par.k()],
        )),
        _ => None,
    }
}
