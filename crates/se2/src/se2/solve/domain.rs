//! The Newton domains {C1, C2} × {±} of the boundary equations and the
//! candidates found in them.

use super::stage::Stage;
use crate::se2::exp::{Ext, logit, param_of_logit};

/// A Newton domain: class C1 or C2 and the sign s₁ (C1) or s₂ (C2).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Domain(pub(super) u8);

impl Domain {
    pub(super) const ALL: [Domain; 4] = [Domain(0), Domain(1), Domain(2), Domain(3)];
    pub(super) fn rotation(self) -> bool {
        self.0 >= 2
    }
    pub(super) fn sign(self) -> f64 {
        if self.0.is_multiple_of(2) { 1.0 } else { -1.0 }
    }
    pub(super) fn ext(self, a: f64, phi0: f64) -> Ext {
        let par = param_of_logit(a);
        if self.rotation() {
            Ext::c2(self.sign(), par, phi0)
        } else {
            Ext::c1(self.sign(), par, phi0)
        }
    }
}

/// Range of the logit w = ln(m/m_c) (k ≈ 2e-9 … m_c ≈ 2e-16).
pub(super) const A_MIN: f64 = -40.0;
pub(super) const A_MAX: f64 = 36.0;

#[derive(Clone, Copy, Debug)]
pub(super) struct Cand {
    pub(super) ext: Ext,
    pub(super) t: f64,
    /// The stage that found it (set by [`push`]).
    pub(super) stage: Stage,
}

pub(super) fn same(a: &Cand, b: &Cand) -> bool {
    let (ha, hb) = (a.ext.eval(0.0), b.ext.eval(0.0));
    (ha.h1 - hb.h1).abs() < 1e-6
        && (ha.h2 - hb.h2).abs() < 1e-6
        && (ha.h3 - hb.h3).abs() < 1e-6 * (1.0 + ha.h3.abs())
        && (a.t - b.t).abs() < 1e-6 * (1.0 + a.t)
}

pub(super) fn push(cands: &mut Vec<Cand>, mut c: Cand, stage: Stage) {
    if !cands.iter().any(|o| same(o, &c)) {
        c.stage = stage;
        cands.push(c);
    }
}

/// z = (a, φ₀, t) of an extremal of domain C1/C2 (for partner searches).
pub(super) fn coords_of(ext: &Ext, t: f64) -> Option<(Domain, [f64; 3])> {
    match *ext {
        Ext::C1 { s1, par, phi0, .. } => {
            Some((Domain(if s1 > 0.0 { 0 } else { 1 }), [logit(&par), phi0, t]))
        }
        Ext::C2 { s2, par, phi0, .. } => {
            Some((Domain(if s2 > 0.0 { 2 } else { 3 }), [logit(&par), phi0, t]))
        }
        _ => None,
    }
}
