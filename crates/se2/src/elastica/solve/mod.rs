//! The boundary value problem of the elastica: all extremals of length L
//! with L ≤ t₁^MAX reaching q₁, the stable ones compared by energy.
//!
//! The query is normalised by dilation to L = 1 (J_L(q) = J₁(q/L)/L);
//! |(x₁, y₁)| ≥ L is out of reach unless q₁ = (L, 0, 0) (the line). The
//! unknowns are z = (w, φ₀, Δφ) per domain C1, C2₊, C2₋ (w = ln(m/m_c),
//! Δφ = σ (C1) or σ/k (C2) the phase run over the unit length, so that
//! L ≤ t₁^MAX reads Δφ ≤ 4K or 2p₁ᶻ (C1), Δφ ≤ 2K (C2)). The search runs
//! the stages of [`STAGES`] in this order, each only where it is needed:
//!
//! | stage | runs when | what it adds |
//! |---|---|---|
//! | [`Stage::Line`] | q₁ = (L, 0, 0) | the straight line (closed form), and stops |
//! | [`Stage::Circle`] | always | circles of curvature θ₁ + 2πn through q₁ (closed form) |
//! | [`Stage::Table`] | always | the seed table: per cell the nearest seed of each domain *and* quarter-period sheet ⌊Δφ/K⌋ (several extremals to one target are all started), up to 8 seeds refined by Levenberg–Marquardt |
//! | [`Stage::Nearest`] | nothing found | the 24 table seeds nearest to q₁ |
//! | [`Stage::Continuation`] | nothing found | homotopies from the end points of the 8 nearest seeds to q₁ |
//! | [`Stage::Boundary`] | \|q₁\| > 0.9 L (> 0.85 L if nothing found) | asymptotic seeds k → 1: a bend, a straight run through the saddle of the pendulum and a bend, m_c down to 3e-300 (w ≤ 690) |
//! | [`Stage::Glued`] | \|q₁\| > 0.95 L | the glued-separatrix limit (K > 345, beyond the Jacobi form) |
//! | [`Stage::Ray`] | nothing found, \|q₁\| > 0.85 L | continuation outwards along the target's ray through the rings \|q\| = 0.85, 0.9, …, 0.998 (a branch can end at finite \|q\| when w → ∞) |
//!
//! Every stage that refines seeds also adds the mirror images (y ↦ −y) of
//! its candidates that reach q₁, and before each choice the Maxwell
//! partners at the full-period bounds (C1 φ₀ ↦ 2K − φ₀, C2± ↦ C2∓ with
//! φ₀ ↦ −φ₀) of every candidate run to 4K or 2K are searched. Candidates
//! beyond t₁^MAX or failing the conjugate-point test are discarded; the
//! least energy is kept; ties are reported as several optima (Maxwell
//! points). Each optimum records the stage that found it
//! ([`ElasticaSolution::stages`]).

mod boundary;
mod domain;
mod glued;
mod homotopy;
mod lm;
mod search;
mod stage;
mod table;

pub use stage::{STAGES, Stage};

use super::exp::{Elastica, Ext};
use crate::prec::SOLVE_TOL;
use crate::{Error, Pose};
use domain::{Dom, coords_of, push_z};
use search::Search;
use std::f64::consts::PI;
use std::sync::OnceLock;
use table::Table;

/// The optimal elasticae to one target.
#[derive(Clone, Debug)]
pub struct ElasticaSolution {
    pub(crate) optima: Vec<Elastica>,
    pub(crate) candidates: usize,
    pub(crate) stages: Vec<Stage>,
}

impl ElasticaSolution {
    /// All optimal elasticae found (several at Maxwell points), sorted by energy.
    pub fn optima(&self) -> &[Elastica] {
        &self.optima
    }
    /// The minimal energy ∫u².
    pub fn energy(&self) -> f64 {
        self.best().energy()
    }
    /// The first optimum.
    pub fn best(&self) -> &Elastica {
        // Invariant: `solve` never builds an empty solution.
        &self.optima[0]
    }
    /// How many distinct stable extremals with L ≤ t₁^MAX were compared.
    pub fn candidates(&self) -> usize {
        self.candidates
    }
    /// The stage that found each optimum (parallel to [`optima`](Self::optima)).
    pub fn stages(&self) -> &[Stage] {
        &self.stages
    }
    /// The stage that found the first optimum.
    pub fn stage(&self) -> Stage {
        self.stages[0]
    }
}

/// |q₁|/L from which the ray continuation starts (the table alone solves
/// 100 % of the targets with |q₁| ≤ 0.9 L).
const RAY_START: f64 = 0.85;
/// |q₁|/L beyond which the glued-separatrix limit is tried (it needs
/// σ ≥ 2P, so it only exists near the boundary).
const GLUE_RHO: f64 = 0.95;
/// The rings |q|/L of the ray continuation ([`Stage::Ray`]).
const RINGS: [f64; 8] = [0.85, 0.9, 0.94, 0.965, 0.98, 0.99, 0.995, 0.998];

/// The elastica solver: its seed table (≈ 27,000 unit-length extremals,
/// built once in [`Solver::new`]) and the search of [`STAGES`].
///
/// [`solve`] uses one shared solver, [`Solver::global`], built on first use
/// (without rayon, so a first call from inside a rayon job cannot deadlock).
pub struct Solver {
    table: Table,
}

impl std::fmt::Debug for Solver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Solver")
            .field("seeds", &self.table.seeds.len())
            .finish()
    }
}

impl Default for Solver {
    fn default() -> Self {
        Solver::new()
    }
}

impl Solver {
    /// Build the seed table (single-threaded).
    pub fn new() -> Self {
        Solver {
            table: table::build(),
        }
    }

    /// The shared solver of the free function [`solve`], built on first use.
    pub fn global() -> &'static Solver {
        static GLOBAL: OnceLock<Solver> = OnceLock::new();
        GLOBAL.get_or_init(Solver::new)
    }

    /// The optimal elastica(e) of length `length` from (0, 0, 0) to `target`.
    ///
    /// Errors: non-finite input, `length` ≤ 0, [`Error::OutOfReach`] when
    /// |(x₁, y₁)| ≥ L and the target is not the straight line (L, 0, 0),
    /// [`Error::NotFound`] if the search fails (never observed: 0 of 9,000
    /// random targets up to |(x₁, y₁)| = 0.9999 L: `crates/se2/RESULTS.md`).
    pub fn solve(&self, target: Pose, length: f64) -> Result<ElasticaSolution, Error> {
        let target = crate::pose::check(target, "target coordinate")?.normalized();
        if !(length > 0.0) || !length.is_finite() {
            return Err(Error::InvalidLength {
                what: "length",
                value: length,
            });
        }
        let q = Pose::new(target.x / length, target.y / length, target.theta);
        let rho = q.x.hypot(q.y);
        if !rho.is_finite() {
            return Err(Error::NotFinite {
                what: "target / length",
                value: rho,
            });
        }
        let wrap = |mut e: Elastica| {
            e.scale = length;
            e
        };
        if (q.x - 1.0).abs() <= 1e-14 && q.y.abs() <= 1e-14 && q.theta.abs() <= 1e-14 {
            let line = Elastica {
                ext: Ext::Circle { c: 0.0 },
                unit_len: 1.0,
                scale: length,
                mirror: false,
            };
            return Ok(ElasticaSolution {
                optima: vec![line],
                candidates: 1,
                stages: vec![Stage::Line],
            });
        }
        if rho >= 1.0 {
            return Err(Error::OutOfReach {
                distance: rho * length,
                length,
            });
        }
        let (st, kept) = self.solve_unit(q, true, true);
        if kept.is_empty() {
            return Err(Error::NotFound {
                x: target.x,
                y: target.y,
                theta: target.theta,
            });
        }
        let ncand = st.cands.len();
        let stages = kept.iter().map(|k| k.1).collect();
        Ok(ElasticaSolution {
            optima: kept.into_iter().map(|k| wrap(k.0)).collect(),
            candidates: ncand,
            stages,
        })
    }

    /// All candidates of the unit-length problem to q (|q| < 1) and the
    /// optima with their stages (empty if none found); `use_ray` and
    /// `use_glue` enable [`Stage::Ray`] and [`Stage::Glued`].
    fn solve_unit(
        &self,
        q: Pose,
        use_ray: bool,
        use_glue: bool,
    ) -> (Search, Vec<(Elastica, Stage)>) {
        let tab = &self.table;
        let rho = q.x.hypot(q.y);
        let p = [q.x, q.y, q.theta];
        let mut st = Search::new(q, SOLVE_TOL);
        let mut kept = Vec::new();
        // The seeds nearest to the target (Stage::Nearest, reused by
        // Stage::Continuation).
        let mut near: Vec<(f64, usize)> = Vec::new();
        for stage in STAGES {
            st.stage = stage;
            match stage {
                // Checked by `solve` before the target is scaled.
                Stage::Line => {}
                Stage::Circle => {
                    // Curvature c = θ₁ + 2πn, |c| ≤ 2π.
                    for n in -1..=1 {
                        let c = q.theta + 2.0 * PI * n as f64;
                        if c.abs() <= 2.0 * PI * (1.0 + 1e-12) {
                            let e = Ext::Circle { c };
                            let s = e.eval(1.0);
                            if (s.x - q.x).abs().max((s.y - q.y).abs()) <= st.tol {
                                st.add(Elastica {
                                    ext: e,
                                    unit_len: 1.0,
                                    scale: 1.0,
                                    mirror: false,
                                });
                            }
                        }
                    }
                }
                Stage::Table => {
                    let mut best_e = f64::INFINITY;
                    for s in table::cell_seeds(tab, p) {
                        if (s.energy as f64) > 1.5 * best_e + 10.0 {
                            continue;
                        }
                        if let Some(e) = st.try_seed(Dom(s.dom), s.z) {
                            best_e = best_e.min(e);
                        }
                    }
                    st.mirror_seeds();
                    kept = st.finish();
                }
                Stage::Nearest if kept.is_empty() => {
                    near = table::nearest(tab, p, 24);
                    for &(_, idx) in &near {
                        let s = tab.seeds[idx];
                        st.try_seed(Dom(s.dom), s.z);
                    }
                    st.mirror_seeds();
                    kept = st.finish();
                }
                Stage::Continuation if kept.is_empty() => {
                    for &(_, idx) in near.iter().take(8) {
                        let s = tab.seeds[idx];
                        if let Some((_, z)) = homotopy::continuation(Dom(s.dom), s, q, st.tol) {
                            st.try_seed(Dom(s.dom), z);
                        }
                    }
                    st.mirror_seeds();
                    kept = st.finish();
                }
                // Near the boundary the table's sheets are thin: a candidate
                // found there need not be the optimum (observed at |q| =
                // 0.914), so the asymptotic seeds are always added from
                // |q| > 0.9 on, and to every fallback from 0.85 on.
                Stage::Boundary if rho > 0.9 || (kept.is_empty() && rho > RAY_START) => {
                    for (dom, z) in boundary::boundary_seeds(q) {
                        st.try_seed(dom, z);
                    }
                    st.mirror_seeds();
                    kept = st.finish();
                }
                // Also when candidates exist: the Jacobi search can miss a
                // branch whose K is in the hundreds (observed at |q| = 0.987).
                Stage::Glued if use_glue && rho > GLUE_RHO => {
                    let from = st.cands.clone();
                    for ext in glued::glued_candidates(q, st.tol, &from) {
                        st.add(Elastica {
                            ext,
                            unit_len: 1.0,
                            scale: 1.0,
                            mirror: false,
                        });
                    }
                    kept = st.finish();
                }
                // Beyond |q| = 0.99 L the Jacobi branches need K > 345 and
                // the glued limit is what exists: the (slow) ring
                // continuation only runs if it found nothing there too.
                Stage::Ray if kept.is_empty() && use_ray && rho > RAY_START => {
                    self.ray_stage(&mut st, q, rho);
                    kept = st.finish();
                }
                _ => {}
            }
        }
        (st, kept)
    }

    /// [`Stage::Ray`]: near the reachable boundary |q₁| → L (loops with
    /// k → 1, thin sheets of the seed table), continuation along the ray of
    /// the target through rings |q| = RINGS[i] < |q₁| where the table is
    /// solved again. A branch can end at a finite |q| (w → ∞: it tends to a
    /// separatrix concatenation), so every ring adds the extremals found
    /// there to those continued from the ring below.
    fn ray_stage(&self, st: &mut Search, q: Pose, rho: f64) {
        let at = |r: f64| Pose::new(q.x * r / rho, q.y * r / rho, q.theta);
        let mut live: Vec<(Dom, [f64; 3])> = Vec::new();
        let mut prev: Option<Pose> = None;
        for &r in RINGS.iter().filter(|&&r| r < rho) {
            let qr = at(r);
            let mut next: Vec<(Dom, [f64; 3])> = Vec::new();
            if let Some(p) = prev {
                for &(dom, z) in &live {
                    if let Some(z) = homotopy::ray(dom, z, p, qr, 1e-9) {
                        push_z(&mut next, dom, z);
                    }
                }
            }
            let (st0, _) = self.solve_unit(qr, false, false);
            for &(dom, z) in &st0.raw {
                push_z(&mut next, dom, z);
            }
            for e in &st0.cands {
                if let Some((dom, z)) = coords_of(e) {
                    push_z(&mut next, dom, z);
                }
            }
            live = next;
            prev = Some(qr);
        }
        if let Some(p) = prev {
            for (dom, z) in live {
                if let Some(z) = homotopy::ray(dom, z, p, q, st.tol) {
                    st.try_seed(dom, z);
                }
            }
        }
        st.mirror_seeds();
    }
}

/// Build the shared solver of [`solve`] now ([`Solver::global`]) instead of
/// on the first call.
pub fn warm_up() {
    let _ = Solver::global();
}

/// The optimal elastica(e) of length `length` from (0, 0, 0) to `target`,
/// by the shared [`Solver::global`]; see [`Solver::solve`].
pub fn solve(target: Pose, length: f64) -> Result<ElasticaSolution, Error> {
    Solver::global().solve(target, length)
}

#[cfg(test)]
mod tests {
    use super::glued::glued_candidates;
    use super::lm::residual;
    use super::*;
    use crate::elastica::exp::{GLUE_P, stable};
    use crate::pose::wrap_pi;

    /// Where both exist (K between 40 and 345, |q| ≈ 0.975–0.987), the glued
    /// separatrix limit reproduces the Jacobi-function optimum (found with
    /// the glued stage off) to 1e-9 in energy; every stable glued candidate,
    /// its curvature integrated by RK4, ends on the target within 1e-9 with
    /// the quadrature energy.
    #[test]
    fn glued_limit_matches_the_jacobi_form_in_the_overlap() {
        let mut rng = hitch_core::Rng::new(5);
        let mut unit = || rng.unit();
        let mut compared = 0;
        for _ in 0..24 {
            let rho = 0.975 + 0.012 * unit();
            let a = 2.0 * PI * unit();
            let q = Pose::new(rho * a.cos(), rho * a.sin(), 2.0 * PI * unit() - PI);
            let (_, kept) = Solver::global().solve_unit(q, false, false);
            let kept: Vec<Elastica> = kept.into_iter().map(|(e, _)| e).collect();
            let Some(best) = kept.first() else { continue };
            let jac = best.energy();
            let gl: Vec<Ext> = glued_candidates(q, SOLVE_TOL, &kept)
                .into_iter()
                .filter(|e| stable(e, 1.0))
                .collect();
            let least = gl
                .iter()
                .min_by(|a, b| a.eval(1.0).energy.total_cmp(&b.eval(1.0).energy));
            if let Some(e) = least {
                // Independent check: integrate θ̇ = u(s), ẋ = cos θ, ẏ = sin θ
                // and J̇ = u² (RK4, the curvature from the glued form).
                let n = 100_000;
                let h = 1.0 / n as f64;
                let f = |s: f64, y: [f64; 4]| {
                    let u = e.eval(s).c;
                    [y[2].cos(), y[2].sin(), u, u * u]
                };
                let mut y = [0.0f64; 4];
                for i in 0..n {
                    let t = i as f64 * h;
                    let add = |y: [f64; 4], k: [f64; 4], c: f64| {
                        [
                            y[0] + c * k[0],
                            y[1] + c * k[1],
                            y[2] + c * k[2],
                            y[3] + c * k[3],
                        ]
                    };
                    let k1 = f(t, y);
                    let k2 = f(t + 0.5 * h, add(y, k1, 0.5 * h));
                    let k3 = f(t + 0.5 * h, add(y, k2, 0.5 * h));
                    let k4 = f(t + h, add(y, k3, h));
                    for j in 0..4 {
                        y[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
                    }
                }
                let end = e.eval(1.0);
                let d = (y[0] - q.x)
                    .abs()
                    .max((y[1] - q.y).abs())
                    .max(wrap_pi(y[2] - q.theta).abs());
                eprintln!(
                    "   glued {:?}: closed-form end err {:e}, ODE end err {d:e}, J {} vs quadrature {}",
                    e.class(),
                    residual(e, q).1.sqrt(),
                    end.energy,
                    y[3]
                );
                assert!(d < 1e-9, "glued end off by {d:e}");
                assert!((y[3] - end.energy).abs() < 1e-9 * end.energy);
            }
            let glue = gl
                .iter()
                .map(|e| e.eval(1.0).energy)
                .fold(f64::INFINITY, f64::min);
            let kk = match best.ext {
                Ext::C1 { par, .. } | Ext::C2 { par, .. } => par.complete_k(),
                _ => 0.0,
            };
            eprintln!("|q| {rho:.4}: Jacobi J {jac:.12} (K {kk:.1}), glued J {glue:.12}");
            // The same curve once the Jacobi optimum is in the glued model's
            // range (K > P: its bends are cut at phase P).
            if kk > GLUE_P + 5.0 {
                let same = gl
                    .iter()
                    .any(|e| (e.eval(1.0).energy - jac).abs() <= 1e-9 * jac);
                assert!(
                    same,
                    "{q:?}: no glued candidate with the Jacobi energy {jac}"
                );
                compared += 1;
            }
            // The full solver takes the least of both.
            let full = solve(q, 1.0).unwrap().energy();
            assert!(
                full <= jac.min(glue) * (1.0 + 1e-9),
                "{q:?}: {full} vs {jac}, {glue}"
            );
        }
        assert!(compared >= 6, "only {compared} comparisons");
    }
}
