//! The candidates of one query: refined seeds, mirror images and Maxwell
//! partners, and the choice of the stable ones of least energy.

use super::domain::{Dom, dphi_max};
use super::lm::lm;
use super::stage::Stage;
use crate::Pose;
use crate::elastica::exp::Elastica;
use crate::pose::max_distance;
use crate::prec::{TIE_ATOL, TIE_RTOL};
use crate::se2::exp::param_of_logit;
use std::f64::consts::PI;

/// The candidates of one query.
pub(super) struct Search {
    pub(super) q: Pose,
    pub(super) tol: f64,
    pub(super) cands: Vec<Elastica>,
    /// The stage that added each candidate (parallel to `cands`).
    found_by: Vec<Stage>,
    /// Every converged (domain, z), also those beyond t₁^MAX (mirror seeds).
    pub(super) raw: Vec<(Dom, [f64; 3])>,
    /// The stage running now: it is recorded with every candidate added.
    pub(super) stage: Stage,
}

impl Search {
    pub(super) fn new(q: Pose, tol: f64) -> Self {
        Search {
            q,
            tol,
            cands: Vec::new(),
            found_by: Vec::new(),
            raw: Vec::new(),
            stage: Stage::Line,
        }
    }

    pub(super) fn add(&mut self, e: Elastica) {
        if !self.cands.iter().any(|o| same(o, &e)) {
            self.cands.push(e);
            self.found_by.push(self.stage);
        }
    }

    /// LM from z; returns the energy of an accepted candidate.
    pub(super) fn try_seed(&mut self, dom: Dom, z: [f64; 3]) -> Option<f64> {
        let (e, z) = lm(dom, z, self.q, self.tol)?;
        if !self
            .raw
            .iter()
            .any(|(d, r)| *d == dom && (r[0] - z[0]).abs() < 1e-6 && (r[2] - z[2]).abs() < 1e-6)
        {
            self.raw.push((dom, z));
        }
        if z[2] <= dphi_max(dom, &e) * (1.0 + 1e-9) + 1e-12 {
            let el = Elastica {
                ext: e,
                unit_len: 1.0,
                scale: 1.0,
                mirror: false,
            };
            let en = el.energy();
            self.add(el);
            return Some(en);
        }
        None
    }

    /// The mirror y ↦ −y of an extremal is an extremal: C1 (w, φ₀ + 2K, Δφ),
    /// C2± → C2∓ (w, φ₀, Δφ). Near y₁ = 0, θ₁ = 0 it ends near the target, so
    /// it seeds the other branch of a Maxwell pair. Exact mirror images that
    /// reach the target are added as they are.
    pub(super) fn mirror_seeds(&mut self) {
        // Only near the mirror-fixed set {y = 0, θ ∈ {0, π}} does the mirror
        // image end near the target.
        let th = self.q.theta.abs();
        if !(self.q.y.abs() <= 0.25 && (th <= 0.8 || th >= PI - 0.8)) {
            return;
        }
        let raw = std::mem::take(&mut self.raw);
        for &(dom, z) in &raw {
            let (d2, z2) = match dom.0 {
                0 => (
                    dom,
                    [z[0], z[1] + 2.0 * param_of_logit(z[0]).complete_k(), z[2]],
                ),
                1 => (Dom(2), z),
                _ => (Dom(1), z),
            };
            let _ = self.try_seed(d2, z2);
        }
        self.raw = raw;
        let n0 = self.cands.len();
        for i in 0..n0 {
            let mut m = self.cands[i];
            m.mirror = !m.mirror;
            if max_distance(m.end(), self.q) <= self.tol {
                self.add(m);
            }
        }
    }

    /// Maxwell partners at the full-period bounds
    /// (`docs/math/se2-elastica.md#23-the-maxwell-bound`): an extremal
    /// run to exactly 4K/σ (C1, k ≤ k₀) or 2kK/σ (C2) ends at
    /// e^{−iγ₀}·X with θ₁ = 0, which depends on φ₀ only through γ₀; the
    /// other extremal with the same γ₀ and the opposite initial curvature —
    /// C1 φ₀ ↦ 2K − φ₀, C2± ↦ C2∓ with φ₀ ↦ −φ₀ — reaches the same point
    /// with the same energy.
    pub(super) fn maxwell_partners(&mut self) {
        let raw = self.raw.clone();
        for (dom, z) in raw {
            let e = dom.ext(z[0], z[1], z[2]);
            let kk = param_of_logit(z[0]).complete_k();
            let full = match dom.0 {
                0 => 4.0 * kk,
                _ => 2.0 * kk,
            };
            if (z[2] - full).abs() > 1e-6 * full || dphi_max(dom, &e) < full * (1.0 - 1e-9) {
                continue;
            }
            let (d2, z2) = match dom.0 {
                0 => (dom, [z[0], 2.0 * kk - z[1], z[2]]),
                1 => (Dom(2), [z[0], -z[1], z[2]]),
                _ => (Dom(1), [z[0], -z[1], z[2]]),
            };
            let _ = self.try_seed(d2, z2);
        }
    }

    /// Stable candidates of least energy (ties kept), tested cheapest first.
    pub(super) fn finish(&mut self) -> Vec<(Elastica, Stage)> {
        self.maxwell_partners();
        let mut c: Vec<(Elastica, Stage)> = self
            .cands
            .iter()
            .copied()
            .zip(self.found_by.iter().copied())
            .collect();
        c.sort_by(|a, b| a.0.energy().total_cmp(&b.0.energy()));
        let mut kept: Vec<(Elastica, Stage)> = Vec::new();
        for (e, stage) in c {
            if let Some((first, _)) = kept.first()
                && e.energy() > first.energy() * (1.0 + TIE_RTOL) + TIE_ATOL
            {
                break;
            }
            if e.is_stable() {
                kept.push((e, stage));
            }
        }
        kept
    }
}

pub(super) fn same(a: &Elastica, b: &Elastica) -> bool {
    [0.0, 0.37, 0.71, 1.0].iter().all(|&f| {
        let (ca, cb) = (
            a.curvature_at(f * a.length()),
            b.curvature_at(f * b.length()),
        );
        (ca - cb).abs() <= 1e-6 * (1.0 + ca.abs())
    })
}
