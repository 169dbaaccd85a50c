//! The inverse problem: optimal geodesics to a target pose.
//!
//! Algorithm (for the unit weight; α by dilation of the plane):
//! 1. Special targets in closed form: the identity, (0, 0, θ) (rotation in
//!    place, two minimisers at θ = π), (x, 0, 0) (straight line).
//! 2. Otherwise the unknowns are z = (a, φ₀, t) in each of the four domains
//!    {C1, C2} × {±} (k = sin a, m_c = cos²a formed directly). A table of Exp on
//!    a grid with t ≤ t_cut, bucketed in (x, y, θ), gives the nearest seed of
//!    every domain; damped Newton refines each (∂/∂t and ∂/∂φ₀ analytic by left
//!    invariance, ∂/∂a by a finite difference).
//! 3. A converged candidate is kept only if t ≤ t_cut·(1 + 1e-8) + 1e-9: such a
//!    geodesic is a minimiser (every geodesic is optimal up to its cut time),
//!    so the candidates of all domains are compared and the least kept, and
//!    ties (Maxwell points) are all reported. A candidate at its cut time
//!    triggers a search for its Maxwell partners among the reflections of its
//!    initial and final covectors.
//! 4. Targets with max(|x|, |y|, |θ|) < 1 also get the Heisenberg seed
//!    (`heisenberg_seed`: the nilpotent approximation's circles in closed
//!    form), refined by LM in covector coordinates (ψ, h₃, t), which is
//!    smooth across the separatrix where short geodesics near the origin
//!    live and where the logit w has a vanishing column.
//! 5. If no seed converges: the 6 nearest other seeds of the 5×5×5 block of
//!    cells, then the 8 nearest table points of every domain, then a
//!    continuation from the end points of the nearest seeds to the target.

use super::Se2Geodesic;
use super::exp::{Ext, State, logit, p1, param_of_logit, wrapped_residual};
use crate::lm3::{damped_step, normal_equations};
use crate::prec::{CUT_ATOL, CUT_RTOL, SOLVE_TOL, TIE_ATOL, TIE_RTOL};
use crate::{Error, Pose, pose::wrap_pi};
use std::f64::consts::PI;
use std::sync::OnceLock;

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

/// A Newton domain: class C1 or C2 and the sign s₁ (C1) or s₂ (C2).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Domain(u8);

impl Domain {
    const ALL: [Domain; 4] = [Domain(0), Domain(1), Domain(2), Domain(3)];
    fn rotation(self) -> bool {
        self.0 >= 2
    }
    fn sign(self) -> f64 {
        if self.0.is_multiple_of(2) { 1.0 } else { -1.0 }
    }
    fn ext(self, a: f64, phi0: f64) -> Ext {
        let par = param_of_logit(a);
        if self.rotation() {
            Ext::c2(self.sign(), par, phi0)
        } else {
            Ext::c1(self.sign(), par, phi0)
        }
    }
}

/// Range of the logit w = ln(m/m_c) (k ≈ 2e-9 … m_c ≈ 2e-16).
const A_MIN: f64 = -40.0;
const A_MAX: f64 = 36.0;

#[derive(Clone, Copy, Debug)]
struct Seed {
    q: [f32; 3],
    z: [f64; 3],
    dom: u8,
}

struct Table {
    seeds: Vec<Seed>,
    /// Per cell and domain: index of the seed nearest to the cell centre.
    cells: Vec<[u32; 4]>,
}

const NA: usize = 40;
const NP: usize = 36;
const NT: usize = 28;
/// Table times stop at min(t_cut, T_TABLE).
const T_TABLE: f64 = 12.0;

/// The modulus grid in the logit w = ln(m/m_c), uniform in [−9, 14]
/// (k from 0.011 to m_c = 8e-7; beyond, geodesics with t ≤ 12 barely change).
fn grid_angle(i: usize) -> f64 {
    -9.0 + 23.0 * (i as f64 + 0.5) / NA as f64
}

const HALF: f64 = 6.0;
const H_XY: f64 = 0.3;
const NXY: usize = 40;
const NTH: usize = 32;
const EMPTY: u32 = u32::MAX;

fn cell_coords(x: f64, y: f64, th: f64) -> Option<(usize, usize, usize)> {
    let fx = ((x + HALF) / H_XY).floor();
    let fy = ((y + HALF) / H_XY).floor();
    if !(fx >= 0.0 && fx < NXY as f64 && fy >= 0.0 && fy < NXY as f64) {
        return None;
    }
    let ft = (((wrap_pi(th) + PI) / (2.0 * PI)) * NTH as f64).floor() as usize % NTH;
    Some((fx as usize, fy as usize, ft))
}

fn cell_index(i: usize, j: usize, l: usize) -> usize {
    (i * NXY + j) * NTH + l
}

fn cell_centre(i: usize, j: usize, l: usize) -> [f64; 3] {
    [
        -HALF + (i as f64 + 0.5) * H_XY,
        -HALF + (j as f64 + 0.5) * H_XY,
        -PI + (l as f64 + 0.5) * 2.0 * PI / NTH as f64,
    ]
}

fn seed_dist(q: [f32; 3], p: [f64; 3]) -> f64 {
    let dx = q[0] as f64 - p[0];
    let dy = q[1] as f64 - p[1];
    let dt = wrap_pi(q[2] as f64 - p[2]);
    dx * dx + dy * dy + dt * dt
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

/// One stage of the SE(2) search; [`STAGES`] lists them in the order they
/// run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Stage {
    /// The identity, rotations in place (0, 0, θ) and lines (x, 0, 0), in
    /// closed form; no other stage runs.
    Special,
    /// The nearest table seed of each domain in the 3×3×3 block of cells,
    /// refined by damped Newton.
    Table,
    /// Targets with max(|x|, |y|, |θ|) < 1: the Heisenberg seed.
    Heisenberg,
    /// Nothing found yet: the 6 nearest other seeds of the 5×5×5 block.
    Block,
    /// Nothing found yet: the 8 nearest table points of every domain.
    Nearest,
    /// Nothing found yet: continuation from the end points of the nearest
    /// seeds.
    Continuation,
    /// The Maxwell partners of a candidate at its cut time.
    Partners,
}

/// The stages of [`solve`], in the order they run.
pub const STAGES: [Stage; 7] = [
    Stage::Special,
    Stage::Table,
    Stage::Heisenberg,
    Stage::Block,
    Stage::Nearest,
    Stage::Continuation,
    Stage::Partners,
];

fn build_table() -> Table {
    let mut seeds = Vec::with_capacity(4 * NA * NP * NT);
    for dom in Domain::ALL {
        for ia in 0..NA {
            let a = grid_angle(ia);
            let e0 = dom.ext(a, 0.0);
            let (par, tcut) = match e0 {
                Ext::C1 { par, .. } => (par, 2.0 * par.complete_k()),
                Ext::C2 { par, .. } => (par, 2.0 * par.k() * p1(&par)),
                _ => continue,
            };
            let tmax = tcut.min(T_TABLE);
            for ip in 0..NP {
                // Uniform in the amplitude: dense where the pendulum is fast.
                let phi0 = par.f(2.0 * PI * ip as f64 / NP as f64);
                let e = dom.ext(a, phi0);
                for it in 0..NT {
                    let t = tmax * (it as f64 + 1.0) / NT as f64;
                    let s = e.eval(t);
                    seeds.push(Seed {
                        q: [s.x as f32, s.y as f32, wrap_pi(s.theta) as f32],
                        z: [a, phi0, t],
                        dom: dom.0,
                    });
                }
            }
        }
    }
    let mut cells = vec![[EMPTY; 4]; NXY * NXY * NTH];
    let mut best = vec![[f64::INFINITY; 4]; NXY * NXY * NTH];
    for (idx, s) in seeds.iter().enumerate() {
        let (x, y, th) = (s.q[0] as f64, s.q[1] as f64, s.q[2] as f64);
        if let Some((i, j, l)) = cell_coords(x, y, th) {
            let c = cell_index(i, j, l);
            let d = seed_dist(s.q, cell_centre(i, j, l));
            let dm = s.dom as usize;
            if d < best[c][dm] {
                best[c][dm] = d;
                cells[c][dm] = idx as u32;
            }
        }
    }
    Table { seeds, cells }
}

/// ∂q/∂(a, φ₀, t) at z, given the state there.
fn jacobian(dom: Domain, z: [f64; 3], ext: &Ext, st: &State) -> [[f64; 3]; 3] {
    let (sn, cs) = st.theta.sin_cos();
    let dt = [st.h1 * cs, st.h1 * sn, st.h2];
    let (h10, h20) = ext.h0();
    let rho = match ext {
        Ext::C2 { par, .. } => par.k(),
        _ => 1.0,
    };
    let right = [h10 - h20 * st.y, h20 * st.x, h20];
    let dphi = [
        rho * (dt[0] - right[0]),
        rho * (dt[1] - right[1]),
        rho * (dt[2] - right[2]),
    ];
    let mut h = 1e-6;
    if z[0] + h > A_MAX {
        h = -h;
    }
    let s2 = dom.ext(z[0] + h, z[1]).eval(z[2]);
    let da = [
        (s2.x - st.x) / h,
        (s2.y - st.y) / h,
        wrap_pi(s2.theta - st.theta) / h,
    ];
    // Rows: x, y, θ; columns: a, φ₀, t.
    [
        [da[0], dphi[0], dt[0]],
        [da[1], dphi[1], dt[1]],
        [da[2], dphi[2], dt[2]],
    ]
}

fn norm2(r: [f64; 3]) -> f64 {
    r[0] * r[0] + r[1] * r[1] + r[2] * r[2]
}

#[derive(Clone, Copy, Debug)]
struct Cand {
    ext: Ext,
    t: f64,
    /// The stage that found it (set by [`push`]).
    stage: Stage,
}

/// Levenberg–Marquardt from z0 in domain `dom` (μ → 0 is Newton); the
/// result must end on the target and satisfy t ≤ t_cut.
fn newton(dom: Domain, z0: [f64; 3], target: Pose, tol: f64) -> Option<Cand> {
    let z = newton_inner(dom, z0, target, tol)?;
    let ext = dom.ext(z[0], z[1]);
    let tcut = ext.cut_time();
    if !(z[2] <= tcut * (1.0 + CUT_RTOL) + CUT_ATOL) {
        return None;
    }
    Some(Cand {
        ext,
        t: z[2],
        stage: Stage::Table,
    })
}

/// The LM iteration: z with max |residual| ≤ tol and t > 0, or `None`.
fn newton_inner(dom: Domain, z0: [f64; 3], target: Pose, tol: f64) -> Option<[f64; 3]> {
    let mut z = z0;
    let mut ext = dom.ext(z[0], z[1]);
    let mut st = ext.eval(z[2]);
    let mut r = wrapped_residual(&st, target);
    let mut nr = norm2(r);
    let nr0 = nr;
    let mut mu = 1e-8;
    for it in 0..MAX_ITER {
        if nr.sqrt() < 0.01 * tol {
            break;
        }
        // Converging runs gain ~1e-10 in 5–6 steps; a run that has not
        // gained 1e-6 after 12 is in the wrong domain or basin.
        if it >= 12 && nr > 1e-6 * nr0 {
            return None;
        }
        let j = jacobian(dom, z, &ext, &st);
        let (a, g) = normal_equations(&j, &r);
        let mut accepted = false;
        for _ in 0..16 {
            let Some(mut d) = damped_step(&a, g, mu) else {
                mu = mu * 10.0 + 1e-6;
                continue;
            };
            // Limit the step: |Δw| ≤ 2, |Δφ₀|, |Δt| ≤ 2.
            let lim = (d[0].abs() / 2.0)
                .max(d[1].abs() / 2.0)
                .max(d[2].abs() / 2.0);
            if lim > 1.0 {
                d.iter_mut().for_each(|v| *v /= lim);
            }
            let zn = [
                (z[0] + d[0]).clamp(A_MIN, A_MAX),
                z[1] + d[1],
                (z[2] + d[2]).max(0.0),
            ];
            let en = dom.ext(zn[0], zn[1]);
            let sn = en.eval(zn[2]);
            let rn = wrapped_residual(&sn, target);
            let nrn = norm2(rn);
            if nrn < nr {
                if zn[2] > 1.25 * cut_bound(&en) {
                    // Far beyond the cut time: this candidate would be rejected.
                    return None;
                }
                z = zn;
                ext = en;
                st = sn;
                r = rn;
                nr = nrn;
                mu = (mu * 0.1).max(1e-12);
                accepted = true;
                break;
            }
            mu = mu * 10.0 + 1e-6;
        }
        if !accepted {
            break;
        }
    }
    let res = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let _ = &ext;
    if !(res <= tol) || !(z[2] > 0.0) {
        return None;
    }
    Some(z)
}

const MAX_ITER: usize = 30;

/// Targets with max(|x|, |y|, |θ|) below this also get the Heisenberg seed.
const HEIS_RADIUS: f64 = 1.0;

/// A cheap upper bound of the cut time: 2K in C1, 4kK ≥ 2k·p₁ in C2.
fn cut_bound(e: &Ext) -> f64 {
    match e {
        Ext::C1 { par, .. } => 2.0 * par.complete_k(),
        Ext::C2 { par, .. } => 4.0 * par.k() * par.complete_k(),
        _ => f64::INFINITY,
    }
}

/// Homotopy from the seed's own end point to the target (adaptive steps);
/// intermediate targets are solved without the cut-time test, the last with it.
fn continuation(dom: Domain, z0: [f64; 3], target: Pose, tol: f64) -> Option<Cand> {
    let o = dom.ext(z0[0], z0[1]).eval(z0[2]);
    let dth = wrap_pi(target.theta - o.theta);
    let (mut f, mut df) = (0.0f64, 0.25f64);
    let mut z = z0;
    while f < 1.0 {
        let fnew = (f + df).min(1.0);
        let g = Pose::new(
            o.x + fnew * (target.x - o.x),
            o.y + fnew * (target.y - o.y),
            o.theta + fnew * dth,
        );
        if fnew >= 1.0 {
            if let Some(c) = newton(dom, z, g, tol) {
                return Some(c);
            }
        } else if let Some(zn) = newton_raw(dom, z, g, 1e-9 * (1.0 + g.x.abs().max(g.y.abs()))) {
            z = zn;
            f = fnew;
            df *= 1.5;
            continue;
        }
        df *= 0.5;
        if df < 1e-3 {
            return None;
        }
    }
    None
}

/// [`newton`] returning z without the cut-time test (continuation steps).
fn newton_raw(dom: Domain, z0: [f64; 3], target: Pose, tol: f64) -> Option<[f64; 3]> {
    let c = newton_inner(dom, z0, target, tol)?;
    Some(c)
}

fn same(a: &Cand, b: &Cand) -> bool {
    let (ha, hb) = (a.ext.eval(0.0), b.ext.eval(0.0));
    (ha.h1 - hb.h1).abs() < 1e-6
        && (ha.h2 - hb.h2).abs() < 1e-6
        && (ha.h3 - hb.h3).abs() < 1e-6 * (1.0 + ha.h3.abs())
        && (a.t - b.t).abs() < 1e-6 * (1.0 + a.t)
}

fn push(cands: &mut Vec<Cand>, mut c: Cand, stage: Stage) {
    if !cands.iter().any(|o| same(o, &c)) {
        c.stage = stage;
        cands.push(c);
    }
}

/// z = (a, φ₀, t) of an extremal of domain C1/C2 (for partner searches).
fn coords_of(ext: &Ext, t: f64) -> Option<(Domain, [f64; 3])> {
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

/// Seeds from the 8 sign-reflections of the initial and the final covector.
fn partners(c: &Cand, target: Pose, tol: f64, cands: &mut Vec<Cand>) {
    let s0 = c.ext.eval(0.0);
    let s1 = c.ext.eval(c.t);
    for h in [[s0.h1, s0.h2, s0.h3], [s1.h1, s1.h2, s1.h3]] {
        for m in 0..8u8 {
            let sg = |b: u8| if m & b != 0 { -1.0 } else { 1.0 };
            let e = Ext::from_h(sg(1) * h[0], sg(2) * h[1], sg(4) * h[2]);
            if let Some((dom, z)) = coords_of(&e, c.t)
                && let Some(p) = newton(dom, z, target, tol)
            {
                push(cands, p, Stage::Partners);
            }
        }
    }
}

/// Heisenberg (nilpotent) approximation of SE(2) at the origin: with
/// sin θ ≈ θ, cos θ ≈ 1 the system is ẋ = u₁, θ̇ = u₂, ẏ = θu₁ and its
/// geodesics are circles in the (x, θ) plane: (u₁, u₂) = (cos(φ + ct),
/// sin(φ + ct)), z = x + iθ = e^{iφ}(e^{ict} − 1)/(ic), while
/// Y = x₁θ₁/2 − y₁ = ½∫(x dθ − θ dx) = (τ − sin τ)/(2c²) (τ = ct, the
/// signed area between the arc and its chord). With ℓ = |z₁| = 2 sin(τ/2)/c,
/// F(τ) = (τ − sin τ)/(8 sin²(τ/2)) = Y/ℓ² is odd and increasing on (−2π, 2π),
/// so τ is found by bisection; then c = 2 sin(τ/2)/ℓ, t = τ/c,
/// φ = arg z₁ − τ/2 and the SE(2) covector seed is (h₁, h₂, h₃) = (cos φ,
/// sin φ, c) (ḣ₁ = −h₂h₃, ḣ₂ = h₁h₃: (h₁, h₂) turns at the rate h₃).
/// Exact in the limit of small targets (x ~ θ ~ ε, y ~ ε²).
fn heisenberg_seed(target: Pose) -> Option<([f64; 3], f64)> {
    let (x, y, th) = (target.x, target.y, target.theta);
    let l = x.hypot(th);
    if !(l > 0.0) {
        return None;
    }
    let big_y = 0.5 * x * th - y;
    let goal = big_y / (l * l);
    let f = |tau: f64| {
        if tau.abs() < 1e-4 {
            // (τ − sin τ)/(8 sin²(τ/2)) = τ/12 + O(τ³).
            tau / 12.0
        } else {
            (tau - tau.sin()) / (8.0 * (0.5 * tau).sin().powi(2))
        }
    };
    let (mut lo, mut hi) = (-2.0 * PI * (1.0 - 1e-9), 2.0 * PI * (1.0 - 1e-9));
    if !(goal > f(lo) && goal < f(hi)) {
        return None;
    }
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < goal {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let tau = 0.5 * (lo + hi);
    let (c, t) = if tau.abs() < 1e-12 {
        (0.0, l)
    } else {
        let c = 2.0 * (0.5 * tau).sin() / l;
        (c, tau / c)
    };
    let phi = th.atan2(x) - 0.5 * tau;
    Some(([phi.cos(), phi.sin(), c], t))
}

/// Levenberg–Marquardt in covector coordinates z = (ψ, h₃, t), (h₁, h₂) =
/// (cos ψ, sin ψ), forward-difference Jacobian. Smooth across the
/// separatrix E = 1 (no class switch), so it refines the Heisenberg seed of
/// short geodesics with E ≈ 1, where the logit w of the elliptic
/// coordinates has a vanishing column (∂q/∂w ~ m_c).
fn newton_covector(z0: [f64; 3], target: Pose, tol: f64) -> Option<Cand> {
    let eval = |z: [f64; 3]| {
        let e = Ext::from_h(z[0].cos(), z[0].sin(), z[1]);
        let st = e.eval(z[2]);
        (e, wrapped_residual(&st, target))
    };
    let mut z = z0;
    let (mut ext, mut r) = eval(z);
    let mut nr = norm2(r);
    let mut mu = 1e-8;
    for _ in 0..MAX_ITER {
        if nr.sqrt() < 0.01 * tol {
            break;
        }
        let mut j = [[0.0; 3]; 3];
        for c in 0..3 {
            let h = 1e-7 * z[c].abs().max(1e-2);
            let mut zp = z;
            zp[c] += h;
            let (_, rp) = eval(zp);
            for row in 0..3 {
                j[row][c] = (rp[row] - r[row]) / h;
            }
        }
        let (a, g) = normal_equations(&j, &r);
        let mut accepted = false;
        for _ in 0..16 {
            let Some(mut d) = damped_step(&a, g, mu) else {
                mu = mu * 10.0 + 1e-6;
                continue;
            };
            let lim = d.iter().fold(0.0f64, |m, v| m.max(v.abs())) / 0.5;
            if lim > 1.0 {
                d.iter_mut().for_each(|v| *v /= lim);
            }
            let zn = [z[0] + d[0], z[1] + d[1], (z[2] + d[2]).max(0.0)];
            let (en, rn) = eval(zn);
            let nrn = norm2(rn);
            if nrn < nr {
                z = zn;
                ext = en;
                r = rn;
                nr = nrn;
                mu = (mu * 0.1).max(1e-12);
                accepted = true;
                break;
            }
            mu = mu * 10.0 + 1e-6;
        }
        if !accepted {
            break;
        }
    }
    let res = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let ok = res <= tol && z[2] > 0.0 && z[2] <= ext.cut_time() * (1.0 + CUT_RTOL) + CUT_ATOL;
    ok.then_some(Cand {
        ext,
        t: z[2],
        stage: Stage::Heisenberg,
    })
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
