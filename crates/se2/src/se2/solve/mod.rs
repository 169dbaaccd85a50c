//! The inverse problem: optimal geodesics to a target pose.
//!
//! For the unit weight (α by dilation of the plane) the unknowns are
//! z = (a, φ₀, t) in each of the four domains {C1, C2} × {±} (k = sin a,
//! m_c = cos²a formed directly). A converged candidate is kept only if
//! t ≤ t_cut·(1 + 1e-8) + 1e-9: such a geodesic is a minimiser (every
//! geodesic is optimal up to its cut time), so the candidates of all
//! domains are compared, the least kept, and ties (Maxwell points) all
//! reported. The search runs the stages of [`STAGES`] in this order:
//!
//! | stage | runs when | what it does |
//! |---|---|---|
//! | [`Stage::Special`] | the identity, (0, 0, θ), (x, 0, 0) | closed form (rotation in place, two minimisers at θ = π; the straight line), and stops |
//! | [`Stage::Table`] | always | the nearest seed of every domain in the 3×3×3 block of cells of a table of Exp (t ≤ t_cut, bucketed in (x, y, θ)), refined by damped Newton (∂/∂t and ∂/∂φ₀ analytic by left invariance, ∂/∂a by a finite difference) |
//! | [`Stage::Heisenberg`] | max(\|x\|, \|y\|, \|θ\|) < 1 | the nilpotent approximation's circles in closed form, refined by LM in covector coordinates (ψ, h₃, t), smooth across the separatrix where short geodesics near the origin live |
//! | [`Stage::Block`] | nothing found | the 6 nearest other seeds of the 5×5×5 block |
//! | [`Stage::Nearest`] | nothing found | the 8 nearest table points of every domain |
//! | [`Stage::Continuation`] | nothing found | homotopies from the end points of the nearest seeds to the target |
//! | [`Stage::Partners`] | the best candidate is at its cut time | its Maxwell partners among the reflections of its initial and final covectors |
//!
//! Each solution records which stage found each minimiser
//! ([`Se2Solution::stages`]).

mod domain;
mod heisenberg;
mod newton;
mod stage;
mod table;

pub use stage::{STAGES, Stage};

use super::Se2Geodesic;
use super::exp::Ext;
use crate::prec::{SOLVE_TOL, TIE_ATOL, TIE_RTOL};
use crate::{Error, Pose};
use domain::{Cand, Domain, coords_of, push};
use heisenberg::{HEIS_RADIUS, heisenberg_seed};
use newton::{continuation, newton, newton_covector, partners};
use std::f64::consts::PI;
use std::sync::OnceLock;
use table::{EMPTY, NTH, NXY, Table, build_table, cell_coords, cell_index, seed_dist};

/// The optimal geodesics from (0, 0, 0) to one target.
#[derive(Clone, Debug)]
pub struct Se2Solution {
    pub(crate) target: Pose,
    pub(crate) alpha: f64,
    pub(crate) minimizers: Vec<Se2Geodesic>,
    pub(crate) stages: Vec<Stage>,
}

impl Se2Solution {
    /// All optimal geodesics found (≥ 1; ≥ 2 on the Maxwell strata of the cut
    /// locus, e.g. (0, 1, 0) and (x, y, π)), sorted by length.
    pub fn minimizers(&self) -> &[Se2Geodesic] {
        &self.minimizers
    }

    /// The sub-Riemannian distance d((0,0,0), q₁) = ∫√(u₁² + α²u₂²).
    pub fn distance(&self) -> f64 {
        self.best().length()
    }

    /// The first (shortest) minimiser.
    pub fn best(&self) -> &Se2Geodesic {
        // Invariant: `solve` never builds an empty solution.
        &self.minimizers[0]
    }

    /// The stage that found each minimiser (parallel to
    /// [`minimizers`](Self::minimizers)).
    pub fn stages(&self) -> &[Stage] {
        &self.stages
    }

    /// The stage that found the first minimiser.
    pub fn stage(&self) -> Stage {
        self.stages[0]
    }

    /// The target pose (θ wrapped to (−π, π]).
    pub fn target(&self) -> Pose {
        self.target
    }

    /// The weight α.
    pub fn alpha(&self) -> f64 {
        self.alpha
    }
}

/// The SE(2) solver: its seed table (≈ 40,000 geodesics, built once in
/// [`Solver::new`]) and the search of [`STAGES`].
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

/// Build the shared solver of [`solve`] now ([`Solver::global`], ≈ 30 ms)
/// instead of on the first call.
pub fn warm_up() {
    let _ = Solver::global();
}

fn special(target: Pose) -> Option<Vec<Cand>> {
    let (x, y, th) = (target.x, target.y, target.theta);
    if x == 0.0 && y == 0.0 {
        if th == 0.0 {
            return Some(vec![Cand {
                ext: Ext::C5 { h1: 1.0 },
                t: 0.0,
                stage: Stage::Special,
            }]);
        }
        let mut v = vec![Cand {
            ext: Ext::C4 { h2: th.signum() },
            t: th.abs(),
            stage: Stage::Special,
        }];
        // θ = π exactly (after wrapping): the two rotations meet.
        #[allow(clippy::float_cmp)]
        let half_turn = th == PI;
        if half_turn {
            v.push(Cand {
                ext: Ext::C4 { h2: -1.0 },
                t: PI,
                stage: Stage::Special,
            });
        }
        return Some(v);
    }
    if y == 0.0 && th == 0.0 {
        return Some(vec![Cand {
            ext: Ext::C5 { h1: x.signum() },
            t: x.abs(),
            stage: Stage::Special,
        }]);
    }
    None
}

impl Solver {
    /// Build the seed table (single-threaded, ≈ 30 ms).
    pub fn new() -> Self {
        Solver {
            table: build_table(),
        }
    }

    /// The shared solver of the free function [`solve`], built on first use.
    pub fn global() -> &'static Solver {
        static GLOBAL: OnceLock<Solver> = OnceLock::new();
        GLOBAL.get_or_init(Solver::new)
    }

    /// The optimal geodesic(s) from (0, 0, 0) to `target` for the length
    /// ∫√(u₁² + α²u₂²) (α > 0; α = 1 is the classical problem).
    ///
    /// The weight enters by the dilation of the plane: d_α(x, y, θ) =
    /// α·d₁(x/α, y/α, θ). Returns every minimiser found (several exactly on the
    /// Maxwell strata of the cut locus, e.g. (0, 1, 0) and (x, y, π)).
    /// Errors: non-finite target, α not finite or ≤ 0, [`Error::NotFound`] if the
    /// numerical search fails (not observed in the tests: `crates/se2/RESULTS.md`).
    pub fn solve(&self, target: Pose, alpha: f64) -> Result<Se2Solution, Error> {
        let target = crate::pose::check(target, "target coordinate")?.normalized();
        if !(alpha > 0.0) || !alpha.is_finite() {
            return Err(Error::InvalidAlpha { alpha });
        }
        let unit = Pose::new(target.x / alpha, target.y / alpha, target.theta);
        if !unit.x.is_finite() || !unit.y.is_finite() {
            return Err(Error::NotFinite {
                what: "target / alpha",
                value: unit.x,
            });
        }
        let cands = self.solve_unit(unit)?;
        let stages = cands.iter().map(|c| c.stage).collect();
        let minimizers = cands
            .into_iter()
            .map(|c| Se2Geodesic {
                ext: c.ext,
                duration: c.t,
                alpha,
            })
            .collect();
        Ok(Se2Solution {
            target,
            alpha,
            minimizers,
            stages,
        })
    }

    fn solve_unit(&self, target: Pose) -> Result<Vec<Cand>, Error> {
        let scale = target.x.abs().max(target.y.abs()).max(1.0);
        let tol = SOLVE_TOL * scale;
        let tab = &self.table;
        let p = [target.x, target.y, target.theta];
        let mut cands: Vec<Cand> = Vec::new();
        // The seeds of Stage::Table (excluded from Stage::Block) and the
        // order of Stage::Nearest (reused by Stage::Continuation).
        let mut best: [(f64, u32); 4] = [(f64::INFINITY, EMPTY); 4];
        let mut order: Vec<(f64, usize)> = Vec::new();
        for stage in STAGES {
            match stage {
                Stage::Special => {
                    if let Some(v) = special(target) {
                        return Ok(v);
                    }
                }
                // The nearest seed of each domain in the 3×3×3 block of cells.
                Stage::Table => {
                    if let Some((i, j, l)) = cell_coords(p[0], p[1], p[2]) {
                        for di in -1i64..=1 {
                            for dj in -1i64..=1 {
                                let (ii, jj) = (i as i64 + di, j as i64 + dj);
                                if ii < 0 || jj < 0 || ii >= NXY as i64 || jj >= NXY as i64 {
                                    continue;
                                }
                                for dl in -1i64..=1 {
                                    let ll = (l as i64 + dl).rem_euclid(NTH as i64) as usize;
                                    let cell = &tab.cells[cell_index(ii as usize, jj as usize, ll)];
                                    for (dm, &idx) in cell.iter().enumerate() {
                                        if idx == EMPTY {
                                            continue;
                                        }
                                        let d = seed_dist(tab.seeds[idx as usize].q, p);
                                        if d < best[dm].0 {
                                            best[dm] = (d, idx);
                                        }
                                    }
                                }
                            }
                        }
                    }
                    for &(_, idx) in best.iter().filter(|b| b.1 != EMPTY) {
                        let s = tab.seeds[idx as usize];
                        if let Some(c) = newton(Domain(s.dom), s.z, target, tol) {
                            push(&mut cands, c, stage);
                        }
                    }
                }
                // Near the origin the table cells are coarse against the
                // target and the exponential map degenerates like t → 0: the
                // nilpotent seed.
                Stage::Heisenberg => {
                    let heis = if p[0].abs().max(p[1].abs()).max(p[2].abs()) < HEIS_RADIUS {
                        heisenberg_seed(target)
                    } else {
                        None
                    };
                    if let Some((h, t)) = heis {
                        let psi = h[1].atan2(h[0]);
                        if let Some(c) = newton_covector([psi, h[2], t], target, tol) {
                            push(&mut cands, c, stage);
                        } else {
                            // Elliptic coordinates from the seed, and a continuation.
                            let e = Ext::from_h(h[0], h[1], h[2]);
                            if let Some((dom, z)) = coords_of(&e, t)
                                && let Some(c) = newton(dom, z, target, tol)
                                    .or_else(|| continuation(dom, z, target, tol))
                            {
                                push(&mut cands, c, stage);
                            }
                        }
                    }
                }
                // The 6 nearest other cell seeds of the 5×5×5 block.
                Stage::Block => {
                    if cands.is_empty()
                        && let Some((i, j, l)) = cell_coords(p[0], p[1], p[2])
                    {
                        let mut more: Vec<(f64, u32)> = Vec::with_capacity(500);
                        for di in -2i64..=2 {
                            for dj in -2i64..=2 {
                                let (ii, jj) = (i as i64 + di, j as i64 + dj);
                                if ii < 0 || jj < 0 || ii >= NXY as i64 || jj >= NXY as i64 {
                                    continue;
                                }
                                for dl in -2i64..=2 {
                                    let ll = (l as i64 + dl).rem_euclid(NTH as i64) as usize;
                                    for &idx in &tab.cells[cell_index(ii as usize, jj as usize, ll)]
                                    {
                                        if idx != EMPTY && !best.iter().any(|b| b.1 == idx) {
                                            more.push((
                                                seed_dist(tab.seeds[idx as usize].q, p),
                                                idx,
                                            ));
                                        }
                                    }
                                }
                            }
                        }
                        more.sort_by(|a, b| a.0.total_cmp(&b.0));
                        for &(_, idx) in more.iter().take(6) {
                            let s = tab.seeds[idx as usize];
                            if let Some(c) = newton(Domain(s.dom), s.z, target, tol) {
                                push(&mut cands, c, stage);
                            }
                        }
                    }
                }
                // The 8 nearest table points of every domain.
                Stage::Nearest => {
                    if cands.is_empty() {
                        let mut near: [Vec<(f64, usize)>; 4] = Default::default();
                        for (idx, s) in tab.seeds.iter().enumerate() {
                            let d = seed_dist(s.q, p);
                            let v = &mut near[s.dom as usize];
                            if v.len() < 8 || d < v[v.len() - 1].0 {
                                let pos = v.partition_point(|e| e.0 < d);
                                v.insert(pos, (d, idx));
                                v.truncate(8);
                            }
                        }
                        order = near.iter().flatten().copied().collect();
                        order.sort_by(|a, b| a.0.total_cmp(&b.0));
                        for &(_, idx) in &order {
                            let s = tab.seeds[idx];
                            if let Some(c) = newton(Domain(s.dom), s.z, target, tol) {
                                push(&mut cands, c, stage);
                            }
                        }
                    }
                }
                // Continuation from the end points of the nearest seeds to
                // the target (robust where the Jacobian is ill-conditioned,
                // e.g. near the origin).
                Stage::Continuation => {
                    if cands.is_empty() {
                        for &(_, idx) in order.iter().take(8) {
                            let s = tab.seeds[idx];
                            if let Some(c) = continuation(Domain(s.dom), s.z, target, tol) {
                                push(&mut cands, c, stage);
                            }
                        }
                    }
                }
                // Maxwell partners of a candidate at its cut time.
                Stage::Partners => {
                    if cands.is_empty() {
                        return Err(Error::NotFound {
                            x: target.x,
                            y: target.y,
                            theta: target.theta,
                        });
                    }
                    cands.sort_by(|a, b| a.t.total_cmp(&b.t));
                    let c0 = cands[0];
                    if c0.t >= c0.ext.cut_time() * (1.0 - 1e-7) {
                        partners(&c0, target, tol, &mut cands);
                        cands.sort_by(|a, b| a.t.total_cmp(&b.t));
                    }
                }
            }
        }
        let tmin = cands[0].t;
        cands.retain(|c| c.t <= tmin * (1.0 + TIE_RTOL) + TIE_ATOL);
        Ok(cands)
    }
}

/// The optimal geodesic(s) from (0, 0, 0) to `target` by the shared
/// [`Solver::global`]; see [`Solver::solve`].
pub fn solve(target: Pose, alpha: f64) -> Result<Se2Solution, Error> {
    Solver::global().solve(target, alpha)
}
