//! The boundary value problem of the elastica: all extremals of length L
//! with L ≤ t₁^MAX reaching q₁, the stable ones compared by energy.
//!
//! Algorithm:
//! 1. Validate; normalise by dilation to L = 1 (J_L(q) = J₁(q/L)/L).
//!    |(x₁, y₁)| ≥ L is out of reach unless q₁ = (L, 0, 0) (the line).
//! 2. Unknowns z = (w, φ₀, Δφ) per domain C1, C2₊, C2₋ (w = ln(m/m_c),
//!    Δφ = σ (C1) or σ/k (C2) the phase run over the unit length, so that
//!    L ≤ t₁^MAX reads Δφ ≤ 4K or 2p₁ᶻ (C1), Δφ ≤ 2K (C2)).
//! 3. A seed table of the unit-length extremals, bucketed in (x, y, θ), keeps
//!    per cell the nearest seed of each domain *and* each quarter-period
//!    bin ⌊Δφ/K⌋ (different bins are different sheets of the exponential
//!    map, so several extremals to one target are all started). Up to 8
//!    seeds per query are refined by Levenberg–Marquardt.
//! 4. Circles (θ₁ + 2πn = curvature) and their candidates are added in closed
//!    form; mirror images (y ↦ −y) of every candidate are added when they
//!    also reach q₁.
//! 5. Near the reachable boundary (|q₁| > 0.9 L, or > 0.85 L when nothing
//!    was found) asymptotic seeds are added: k → 1, a bend, a straight run through the saddle of the
//!    pendulum and a bend (`boundary_seeds`), with m_c carried down to
//!    3e-300 (w ≤ 690). If nothing converges, every extremal found at the
//!    rings |q| = 0.85, 0.9, …, 0.998 of the target's ray is continued
//!    outwards (a branch can end at finite |q| when w → ∞).
//! 6. Maxwell partners at the full-period bounds (C1 φ₀ ↦ 2K − φ₀, C2± ↦
//!    C2∓ with φ₀ ↦ −φ₀) are searched for every candidate run to 4K or 2K.
//! 7. Candidates beyond t₁^MAX or failing the conjugate-point test are
//!    discarded; the least energy is kept; ties are reported as several
//!    optima (Maxwell points).

use super::exp::{Elastica, Ext, GLUE_P, p1z};
use crate::prec::{SOLVE_TOL, TIE_ATOL, TIE_RTOL};
use crate::se2::exp::{logit, param_of_logit};
use crate::se2::solve::{damped_step, normal_equations};
use crate::{Error, Pose, pose::max_distance, pose::wrap_pi};
use std::f64::consts::PI;
use std::sync::OnceLock;

/// The optimal elasticae to one target.
#[derive(Clone, Debug)]
pub struct ElasticaSolution {
    pub(crate) optima: Vec<Elastica>,
    pub(crate) candidates: usize,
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
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Dom(u8);

impl Dom {
    const ALL: [Dom; 3] = [Dom(0), Dom(1), Dom(2)];
    fn ext(self, w: f64, phi0: f64, dphi: f64) -> Ext {
        self.ext_par(param_of_logit(w), phi0, dphi)
    }
    fn ext_par(self, par: hitch_elliptic::Parameter, phi0: f64, dphi: f64) -> Ext {
        match self.0 {
            0 => Ext::c1(par, phi0, dphi),
            1 => Ext::c2(1.0, par, phi0, par.k() * dphi),
            _ => Ext::c2(-1.0, par, phi0, par.k() * dphi),
        }
    }
    fn slots(self) -> (usize, usize) {
        match self.0 {
            0 => (0, 4),
            1 => (4, 2),
            _ => (6, 2),
        }
    }
}

/// Max phase run Δφ of an extremal (L = 1 ≤ t₁^MAX ⇔ Δφ ≤ this).
fn dphi_max(dom: Dom, e: &Ext) -> f64 {
    match e {
        Ext::C1 { par, .. } => {
            if par.k() <= super::exp::K0 {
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

#[derive(Clone, Copy, Debug)]
struct Seed {
    q: [f32; 3],
    z: [f64; 3],
    energy: f32,
    dom: u8,
}

struct Table {
    seeds: Vec<Seed>,
    cells: Vec<[u32; NSLOT]>,
}

const NW: usize = 30;
const NP: usize = 32;
const ND: usize = 28;
const NXY: usize = 25;
const H_XY: f64 = 2.0 / NXY as f64;
const NTH: usize = 32;
const EMPTY: u32 = u32::MAX;
/// Seed slots per cell: domain × quarter-period bin ⌊Δφ/K⌋.
const NSLOT: usize = 8;

fn grid_w(i: usize) -> f64 {
    -8.0 + 20.0 * (i as f64 + 0.5) / NW as f64
}

fn cell_of(x: f64, y: f64, th: f64) -> Option<(usize, usize, usize)> {
    let fx = ((x + 1.0) / H_XY).floor();
    let fy = ((y + 1.0) / H_XY).floor();
    if !(fx >= 0.0 && fx < NXY as f64 && fy >= 0.0 && fy < NXY as f64) {
        return None;
    }
    let ft = (((wrap_pi(th) + PI) / (2.0 * PI)) * NTH as f64).floor() as usize % NTH;
    Some((fx as usize, fy as usize, ft))
}

fn cidx(i: usize, j: usize, l: usize) -> usize {
    (i * NXY + j) * NTH + l
}

fn centre(i: usize, j: usize, l: usize) -> [f64; 3] {
    [
        -1.0 + (i as f64 + 0.5) * H_XY,
        -1.0 + (j as f64 + 0.5) * H_XY,
        -PI + (l as f64 + 0.5) * 2.0 * PI / NTH as f64,
    ]
}

fn dist2(q: [f32; 3], p: [f64; 3]) -> f64 {
    let dx = q[0] as f64 - p[0];
    let dy = q[1] as f64 - p[1];
    let dt = wrap_pi(q[2] as f64 - p[2]);
    dx * dx + dy * dy + 0.1 * dt * dt
}

fn table() -> &'static Table {
    static T: OnceLock<Table> = OnceLock::new();
    T.get_or_init(build)
}

/// Force the one-time construction of the elastica seed table.
pub fn warm_up() {
    let _ = table();
}

fn slot_of(dom: Dom, phi0: f64, dphi: f64, kk: f64) -> usize {
    let (first, n) = dom.slots();
    let bin = first + ((dphi / kk).floor().max(0.0) as usize).min(n - 1);
    let _ = phi0;
    bin
}

fn build() -> Table {
    let mut seeds = Vec::with_capacity(3 * NW * NP * ND);
    for dom in Dom::ALL {
        for iw in 0..NW {
            let w = grid_w(iw);
            let e0 = dom.ext(w, 0.0, 1.0);
            let (par, dmax) = match e0 {
                Ext::C1 { par, .. } | Ext::C2 { par, .. } => (par, dphi_max(dom, &e0)),
                _ => continue,
            };
            for ip in 0..NP {
                let phi0 = par.f(2.0 * PI * ip as f64 / NP as f64);
                for id in 0..ND {
                    // Strictly inside the Maxwell bound: at Δφ = Δφ_max the
                    // two branches of a Maxwell pair share their end point.
                    let dphi = dmax * (id as f64 + 0.75) / ND as f64;
                    let s = dom.ext(w, phi0, dphi).eval(1.0);
                    seeds.push(Seed {
                        q: [s.x as f32, s.y as f32, wrap_pi(s.theta) as f32],
                        z: [w, phi0, dphi],
                        energy: s.energy as f32,
                        dom: dom.0,
                    });
                }
            }
        }
    }
    let mut cells = vec![[EMPTY; NSLOT]; NXY * NXY * NTH];
    let mut best = vec![[f64::INFINITY; NSLOT]; NXY * NXY * NTH];
    for (idx, s) in seeds.iter().enumerate() {
        let Some((i, j, l)) = cell_of(s.q[0] as f64, s.q[1] as f64, s.q[2] as f64) else {
            continue;
        };
        let c = cidx(i, j, l);
        let dom = Dom(s.dom);
        let kk = param_of_logit(s.z[0]).complete_k();
        let sl = slot_of(dom, s.z[1], s.z[2], kk);
        let d = dist2(s.q, centre(i, j, l));
        if d < best[c][sl] {
            best[c][sl] = d;
            cells[c][sl] = idx as u32;
        }
    }
    Table { seeds, cells }
}

fn residual(e: &Ext, target: Pose) -> ([f64; 3], f64) {
    let s = e.eval(1.0);
    let r = [
        s.x - target.x,
        s.y - target.y,
        wrap_pi(s.theta - target.theta),
    ];
    (r, r[0] * r[0] + r[1] * r[1] + r[2] * r[2])
}

/// Range of the logit w = ln(m/m_c) in the boundary equations: k ≈ 2e-9
/// up to m_c = 1/(1 + e^{690}) ≈ 3e-300 (hitch-elliptic keeps full relative
/// precision down to m_c = 1e-300). Targets near the reachable boundary
/// |q₁| → L are loops with k → 1 and Δφ ≈ 2K ≈ ln(16/m_c), i.e. m_c ~
/// e^{−Δφ}: m_c must be carried far below the double spacing at 1.
const W_MIN: f64 = -40.0;
/// See [`W_MIN`].
const W_MAX: f64 = 690.0;

fn lm(dom: Dom, z0: [f64; 3], target: Pose, tol: f64) -> Option<(Ext, [f64; 3])> {
    let mut z = z0;
    let mut e = dom.ext(z[0], z[1], z[2]);
    let (mut r, mut nr) = residual(&e, target);
    let mut mu = 1e-8;
    for _ in 0..40 {
        if nr.sqrt() < 0.01 * tol {
            break;
        }
        let mut j = [[0.0; 3]; 3];
        let par = match e {
            Ext::C1 { par, .. } | Ext::C2 { par, .. } => par,
            _ => param_of_logit(z[0]),
        };
        for c in 0..3 {
            let h = if c == 0 {
                1e-6
            } else {
                1e-7 * z[c].abs().max(1.0)
            };
            let mut zp = z;
            zp[c] += h;
            let ep = if c == 0 {
                dom.ext(zp[0], zp[1], zp[2])
            } else {
                dom.ext_par(par, zp[1], zp[2])
            };
            let (rp, _) = residual(&ep, target);
            for row in 0..3 {
                j[row][c] = (rp[row] - r[row]) / h;
            }
        }
        let (a, g) = normal_equations(&j, &r);
        let mut accepted = false;
        for _ in 0..8 {
            let Some(mut d) = damped_step(&a, g, mu) else {
                mu = mu * 10.0 + 1e-6;
                continue;
            };
            let lim = (d[0].abs() / 2.0)
                .max(d[1].abs() / 1.0)
                .max(d[2].abs() / 1.0);
            if lim > 1.0 {
                d.iter_mut().for_each(|v| *v /= lim);
            }
            let zn = [
                (z[0] + d[0]).clamp(W_MIN, W_MAX),
                z[1] + d[1],
                (z[2] + d[2]).max(1e-12),
            ];
            let en = dom.ext(zn[0], zn[1], zn[2]);
            let (rn, nrn) = residual(&en, target);
            if nrn < nr {
                z = zn;
                e = en;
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
        // Far beyond the Maxwell bound: would be rejected.
        let kk = match e {
            Ext::C1 { par, .. } | Ext::C2 { par, .. } => par.complete_k(),
            _ => f64::INFINITY,
        };
        if z[2] > 1.3 * 4.0 * kk {
            return None;
        }
    }
    let res = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    (res <= tol).then_some((e, z))
}

/// The candidates of one query.
struct Search {
    q: Pose,
    tol: f64,
    cands: Vec<Elastica>,
    /// Every converged (domain, z), also those beyond t₁^MAX (mirror seeds).
    raw: Vec<(Dom, [f64; 3])>,
}

impl Search {
    fn add(&mut self, e: Elastica) {
        if !self.cands.iter().any(|o| same(o, &e)) {
            self.cands.push(e);
        }
    }

    /// LM from z; returns the energy of an accepted candidate.
    fn try_seed(&mut self, dom: Dom, z: [f64; 3]) -> Option<f64> {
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
    fn mirror_seeds(&mut self) {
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

    /// Maxwell partners at the full-period bounds (digest §2.3): an extremal
    /// run to exactly 4K/σ (C1, k ≤ k₀) or 2kK/σ (C2) ends at
    /// e^{−iγ₀}·X with θ₁ = 0, which depends on φ₀ only through γ₀; the
    /// other extremal with the same γ₀ and the opposite initial curvature —
    /// C1 φ₀ ↦ 2K − φ₀, C2± ↦ C2∓ with φ₀ ↦ −φ₀ — reaches the same point
    /// with the same energy.
    fn maxwell_partners(&mut self) {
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
    fn finish(&mut self) -> Vec<Elastica> {
        self.maxwell_partners();
        let mut c = self.cands.clone();
        c.sort_by(|a, b| a.energy().total_cmp(&b.energy()));
        let mut kept: Vec<Elastica> = Vec::new();
        for e in c {
            if let Some(first) = kept.first()
                && e.energy() > first.energy() * (1.0 + TIE_RTOL) + TIE_ATOL
            {
                break;
            }
            if e.is_stable() {
                kept.push(e);
            }
        }
        kept
    }
}

fn nearest(tab: &Table, p: [f64; 3], n: usize) -> Vec<(f64, usize)> {
    let mut near: Vec<(f64, usize)> = Vec::with_capacity(n + 1);
    for (idx, s) in tab.seeds.iter().enumerate() {
        let d = dist2(s.q, p);
        if near.len() < n || d < near[near.len() - 1].0 {
            let pos = near.partition_point(|e| e.0 < d);
            near.insert(pos, (d, idx));
            near.truncate(n);
        }
    }
    near
}

/// Homotopy from the seed's own end point to the target (adaptive steps).
fn continuation(dom: Dom, s: Seed, q: Pose, tol: f64) -> Option<(Ext, [f64; 3])> {
    let o = dom.ext(s.z[0], s.z[1], s.z[2]).eval(1.0);
    let dth = wrap_pi(q.theta - o.theta);
    let (mut f, mut df) = (0.0f64, 0.25f64);
    let mut z = s.z;
    let mut last = None;
    while f < 1.0 {
        let fnew = (f + df).min(1.0);
        let g = Pose::new(
            o.x + fnew * (q.x - o.x),
            o.y + fnew * (q.y - o.y),
            o.theta + fnew * dth,
        );
        match lm(dom, z, g, if fnew < 1.0 { 1e-9 } else { tol }) {
            Some((e, zn)) => {
                z = zn;
                f = fnew;
                df *= 1.5;
                last = Some((e, zn));
            }
            None => {
                df *= 0.5;
                if df < 1e-3 {
                    return None;
                }
            }
        }
    }
    last
}

/// Conjugate-point test on (0, len]: the sign of det ∂q(s)/∂(w, φ₀, σ) must
/// not change (16 samples, forward differences).
pub(crate) fn stable(e: &Ext, len: f64) -> bool {
    let (dom, w, phi0, sigma) = match *e {
        Ext::C1 {
            par, phi0, sigma, ..
        } => (Dom(0), par.m().ln() - par.mc().ln(), phi0, sigma),
        Ext::C2 {
            s2,
            par,
            phi0,
            sigma,
            ..
        } => (
            Dom(if s2 > 0.0 { 1 } else { 2 }),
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
        match dom.0 {
            0 => Ext::c1(par, p, sg),
            1 => Ext::c2(1.0, par, p, sg),
            _ => Ext::c2(-1.0, par, p, sg),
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
        if sign == 0.0 {
            sign = det.signum();
        } else if det.signum() != sign {
            return false;
        }
    }
    true
}

fn same(a: &Elastica, b: &Elastica) -> bool {
    [0.0, 0.37, 0.71, 1.0].iter().all(|&f| {
        let (ca, cb) = (
            a.curvature_at(f * a.length()),
            b.curvature_at(f * b.length()),
        );
        (ca - cb).abs() <= 1e-6 * (1.0 + ca.abs())
    })
}

/// |q₁|/L from which the ray continuation starts (the table alone solves
/// 100 % of the targets with |q₁| ≤ 0.9 L).
const RAY_START: f64 = 0.85;
/// |q₁|/L beyond which the glued-separatrix limit is tried when nothing else
/// was found (it needs σ ≥ 2P, so it only exists near the boundary).
const GLUE_RHO: f64 = 0.95;
/// The rings |q|/L of the ray continuation (see [`solve_unit`]).
const RINGS: [f64; 8] = [0.85, 0.9, 0.94, 0.965, 0.98, 0.99, 0.995, 0.998];

/// Asymptotic seeds near the reachable boundary |q₁| → 1 (unit length):
/// k → 1, the elastica is a bend, a long straight run through the saddle
/// of the pendulum (γ = ±π) in the direction ψ = arg q₁, and a bend. With
/// sn ≈ tanh, dn ≈ sech, am ≈ gd near the loop centres, the start phase is
/// φ₀ = n₀K + o₀ and the end phase φ₁ = n₁K + o₁ with o₀, o₁ fixed by
/// γ₀ = π − ψ and γ₁ = θ₁ + γ₀; the length deficit of the two bends,
/// 1 − |q₁| ≈ D/Δφ with D = 2(1 − tanh o₀) + 2(1 + tanh o₁), fixes
/// Δφ = φ₁ − φ₀ and so K, and m_c = 16e^{−2K}, w ≈ 2K − ln 16.
fn boundary_seeds(q: Pose) -> Vec<(Dom, [f64; 3])> {
    let rho = q.x.hypot(q.y);
    let psi = q.y.atan2(q.x);
    let g0 = wrap_pi(PI - psi);
    let mut out = Vec::new();
    let at = |v: f64| v.sin().clamp(-0.999_999, 0.999_999).atanh();
    // (domain, n₀, o₀, n₁, o₁)
    let g1 = wrap_pi(q.theta + g0);
    let mut types = vec![
        (Dom(0), 0.0, at(0.5 * g0), 2.0, -at(0.5 * g1)),
        (Dom(0), 2.0, -at(0.5 * g0), 4.0, at(0.5 * g1)),
    ];
    for (d, s2) in [(Dom(1), 1.0), (Dom(2), -1.0)] {
        let v = 0.5 * wrap_pi(s2 * (q.theta + g0));
        types.push((d, 0.0, s2 * at(0.5 * g0), 2.0, at(v)));
    }
    for (dom, n0, o0, n1, o1) in types {
        let d = 2.0 * (1.0 - o0.tanh()) + 2.0 * (1.0 + o1.tanh());
        let dphi = d / (1.0 - rho).max(1e-300);
        let kk = (dphi - o1 + o0) / (n1 - n0);
        if !(kk > 3.0) {
            continue;
        }
        let w = (2.0 * kk - 16f64.ln()).min(W_MAX);
        let kk = param_of_logit(w).complete_k();
        let phi0 = n0 * kk + o0;
        let dphi = n1 * kk + o1 - phi0;
        if dphi > 0.0 {
            out.push((dom, [w, phi0, dphi]));
        }
    }
    out
}

/// The glued-separatrix extremal (sg, c2) of unit length with z = (ln σ, a, b),
/// if its straight run is non-negative.
fn glued(sg: f64, c2: bool, z: [f64; 3]) -> Option<Ext> {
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

/// Levenberg–Marquardt for [`glued`] (forward differences).
fn lm_glued(sg: f64, c2: bool, z0: [f64; 3], target: Pose, tol: f64) -> Option<Ext> {
    let res = |z: [f64; 3]| glued(sg, c2, z).map(|e| (e, residual(&e, target)));
    let (mut z, (mut e, (mut r, mut nr))) = (z0, res(z0)?);
    let mut mu = 1e-8;
    for _ in 0..60 {
        if nr.sqrt() < 0.01 * tol {
            break;
        }
        let mut j = [[0.0; 3]; 3];
        for c in 0..3 {
            let h = 1e-7 * z[c].abs().max(1.0);
            let mut zp = z;
            zp[c] += h;
            let (_, (rp, _)) = res(zp)?;
            for row in 0..3 {
                j[row][c] = (rp[row] - r[row]) / h;
            }
        }
        let (a, g) = normal_equations(&j, &r);
        let mut accepted = false;
        for _ in 0..12 {
            let Some(mut d) = damped_step(&a, g, mu) else {
                mu = mu * 10.0 + 1e-6;
                continue;
            };
            let lim = d.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            if lim > 1.0 {
                d.iter_mut().for_each(|v| *v /= lim);
            }
            let zn = [z[0] + d[0], z[1] + d[1], z[2] + d[2]];
            if let Some((en, (rn, nrn))) = res(zn)
                && nrn < nr
            {
                (z, e, r, nr) = (zn, en, rn, nrn);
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
    let worst = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    (worst <= tol).then_some(e)
}

/// (sg, c2, z) of a C1/C2 candidate with K > P + 5 in the coordinates of
/// [`glued`]: the start phase relative to its loop centre (C1: 0 mod 4K
/// ascending, 2K descending = mirrored; C2: 0 mod 2K, s₂ = sg), σ_g the
/// phase rate, b = a + Δφ − 2K.
fn glued_coords(e: &Elastica) -> Option<(f64, bool, [f64; 3])> {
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
fn glued_candidates(q: Pose, tol: f64, from: &[Elastica]) -> Vec<Ext> {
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

fn push_z(v: &mut Vec<(Dom, [f64; 3])>, dom: Dom, z: [f64; 3]) {
    if !v
        .iter()
        .any(|(d, r)| *d == dom && (r[0] - z[0]).abs() < 1e-6 && (r[2] - z[2]).abs() < 1e-6)
    {
        v.push((dom, z));
    }
}

/// (domain, z) of a C1/C2 candidate (its unit-length phase run).
fn coords_of(e: &Elastica) -> Option<(Dom, [f64; 3])> {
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

/// Continuation of the extremal z (reaching `from`) along the straight
/// segment from `from` to `to` in the plane (θ fixed), adaptive steps.
fn ray(dom: Dom, z0: [f64; 3], from: Pose, to: Pose, tol: f64) -> Option<[f64; 3]> {
    let (mut f, mut df) = (0.0f64, 0.25f64);
    let mut z = z0;
    while f < 1.0 {
        let fnew = (f + df).min(1.0);
        let g = Pose::new(
            from.x + fnew * (to.x - from.x),
            from.y + fnew * (to.y - from.y),
            to.theta,
        );
        match lm(dom, z, g, if fnew < 1.0 { 1e-9 } else { tol }) {
            Some((_, zn)) => {
                z = zn;
                f = fnew;
                df *= 1.5;
            }
            None => {
                df *= 0.5;
                if df < 1e-4 {
                    return None;
                }
            }
        }
    }
    Some(z)
}

/// All candidates of the unit-length problem to q (|q| < 1) and the optima
/// (empty if none found); `ray` enables the boundary continuation stage.
fn solve_unit(q: Pose, use_ray: bool, use_glue: bool) -> (Search, Vec<Elastica>) {
    let tol = SOLVE_TOL;
    let rho = q.x.hypot(q.y);
    let mut cands: Vec<Elastica> = Vec::new();
    let add = |cands: &mut Vec<Elastica>, e: Elastica| {
        if !cands.iter().any(|o| same(o, &e)) {
            cands.push(e);
        }
    };
    // Circles: curvature c = θ₁ + 2πn, |c| ≤ 2π.
    for n in -1..=1 {
        let c = q.theta + 2.0 * PI * n as f64;
        if c.abs() <= 2.0 * PI * (1.0 + 1e-12) {
            let e = Ext::Circle { c };
            let s = e.eval(1.0);
            if (s.x - q.x).abs().max((s.y - q.y).abs()) <= tol {
                add(
                    &mut cands,
                    Elastica {
                        ext: e,
                        unit_len: 1.0,
                        scale: 1.0,
                        mirror: false,
                    },
                );
            }
        }
    }
    let tab = table();
    let p = [q.x, q.y, q.theta];
    let mut slots: [(f64, u32); NSLOT] = [(f64::INFINITY, EMPTY); NSLOT];
    if let Some((i, j, l)) = cell_of(p[0], p[1], p[2]) {
        for radius in [0i64, 1, 2] {
            for di in -radius..=radius {
                for dj in -radius..=radius {
                    for dl in -radius..=radius {
                        if di.abs().max(dj.abs()).max(dl.abs()) != radius {
                            continue;
                        }
                        let (ii, jj) = (i as i64 + di, j as i64 + dj);
                        if ii < 0 || jj < 0 || ii >= NXY as i64 || jj >= NXY as i64 {
                            continue;
                        }
                        let ll = (l as i64 + dl).rem_euclid(NTH as i64) as usize;
                        for (sl, &idx) in tab.cells[cidx(ii as usize, jj as usize, ll)]
                            .iter()
                            .enumerate()
                        {
                            if idx == EMPTY
                                || slots[sl].1 != EMPTY
                                    && radius > 0
                                    && slots[sl].0 < f64::INFINITY
                                    && radius > 1
                            {
                                continue;
                            }
                            let d = dist2(tab.seeds[idx as usize].q, p);
                            if d < slots[sl].0 {
                                slots[sl] = (d, idx);
                            }
                        }
                    }
                }
            }
        }
    }
    let mut order: Vec<Seed> = slots
        .iter()
        .filter(|s| s.1 != EMPTY)
        .map(|s| tab.seeds[s.1 as usize])
        .collect();
    order.sort_by(|a, b| a.energy.total_cmp(&b.energy));
    let mut st = Search {
        q,
        tol,
        cands,
        raw: Vec::new(),
    };
    let mut best_e = f64::INFINITY;
    for s in order {
        if (s.energy as f64) > 1.5 * best_e + 10.0 {
            continue;
        }
        if let Some(e) = st.try_seed(Dom(s.dom), s.z) {
            best_e = best_e.min(e);
        }
    }
    st.mirror_seeds();
    let mut kept = st.finish();
    if kept.is_empty() {
        // Fallback: the 24 table points nearest to the target.
        let near = nearest(tab, p, 24);
        for &(_, idx) in &near {
            let s = tab.seeds[idx];
            st.try_seed(Dom(s.dom), s.z);
        }
        st.mirror_seeds();
        kept = st.finish();
        if kept.is_empty() {
            // Last resort: continuation from the end points of those seeds.
            for &(_, idx) in near.iter().take(8) {
                let s = tab.seeds[idx];
                if let Some((_, z)) = continuation(Dom(s.dom), s, q, tol) {
                    st.try_seed(Dom(s.dom), z);
                }
            }
            st.mirror_seeds();
            kept = st.finish();
        }
    }
    // Near the boundary the table's sheets are thin: a candidate found
    // there need not be the optimum (observed at |q| = 0.914), so the
    // asymptotic seeds are always added from |q| > 0.9 on, and to every
    // fallback from 0.85 on.
    if rho > 0.9 || (kept.is_empty() && rho > RAY_START) {
        for (dom, z) in boundary_seeds(q) {
            st.try_seed(dom, z);
        }
        st.mirror_seeds();
        kept = st.finish();
    }
    if use_glue && rho > GLUE_RHO {
        // Also when candidates exist: the Jacobi search can miss a branch
        // whose K is in the hundreds (observed at |q| = 0.987).
        let from = st.cands.clone();
        for ext in glued_candidates(q, tol, &from) {
            st.add(Elastica {
                ext,
                unit_len: 1.0,
                scale: 1.0,
                mirror: false,
            });
        }
        kept = st.finish();
    }
    // Beyond |q| = 0.99 L the Jacobi branches need K > 345 and the glued
    // limit is what exists: the (slow) ring continuation only runs if it
    // found nothing there too.
    if kept.is_empty() && use_ray && rho > RAY_START {
        // Near the reachable boundary |q₁| → L (loops with k → 1, thin
        // sheets of the seed table): continuation along the ray of the
        // target, through rings |q| = RINGS[i] < |q₁| where the table is
        // solved again. A branch can end at a finite |q| (w → ∞: it tends
        // to a separatrix concatenation), so every ring adds the extremals
        // found there to those continued from the ring below.
        let at = |r: f64| Pose::new(q.x * r / rho, q.y * r / rho, q.theta);
        let mut live: Vec<(Dom, [f64; 3])> = Vec::new();
        let mut prev: Option<Pose> = None;
        for &r in RINGS.iter().filter(|&&r| r < rho) {
            let qr = at(r);
            let mut next: Vec<(Dom, [f64; 3])> = Vec::new();
            if let Some(p) = prev {
                for &(dom, z) in &live {
                    if let Some(z) = ray(dom, z, p, qr, 1e-9) {
                        push_z(&mut next, dom, z);
                    }
                }
            }
            let (st0, _) = solve_unit(qr, false, false);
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
                if let Some(z) = ray(dom, z, p, q, tol) {
                    st.try_seed(dom, z);
                }
            }
        }
        st.mirror_seeds();
        kept = st.finish();
    }
    (st, kept)
}

/// The optimal elastica(e) of length `length` from (0, 0, 0) to `target`.
///
/// Errors: non-finite input, `length` ≤ 0, [`Error::OutOfReach`] when
/// |(x₁, y₁)| ≥ L and the target is not the straight line (L, 0, 0),
/// [`Error::NotFound`] if the search fails (never observed: 0 of 9,000
/// random targets up to |(x₁, y₁)| = 0.9999 L; see the crate docs).
pub fn solve(target: Pose, length: f64) -> Result<ElasticaSolution, Error> {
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
        });
    }
    if rho >= 1.0 {
        return Err(Error::OutOfReach {
            distance: rho * length,
            length,
        });
    }
    let (st, kept) = solve_unit(q, true, true);
    if kept.is_empty() {
        return Err(Error::NotFound {
            x: target.x,
            y: target.y,
            theta: target.theta,
        });
    }
    let ncand = st.cands.len();
    let cands = kept;
    Ok(ElasticaSolution {
        optima: cands.into_iter().map(wrap).collect(),
        candidates: ncand,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Where both exist (K between 40 and 345, |q| ≈ 0.975–0.987), the glued
    /// separatrix limit reproduces the Jacobi-function optimum (found with
    /// the glued stage off) to 1e-9 in energy; every stable glued candidate,
    /// its curvature integrated by RK4, ends on the target within 1e-9 with
    /// the quadrature energy.
    #[test]
    fn glued_limit_matches_the_jacobi_form_in_the_overlap() {
        let mut s = 5u64;
        let mut unit = || {
            s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = s;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut compared = 0;
        for _ in 0..24 {
            let rho = 0.975 + 0.012 * unit();
            let a = 2.0 * PI * unit();
            let q = Pose::new(rho * a.cos(), rho * a.sin(), 2.0 * PI * unit() - PI);
            let (_, kept) = solve_unit(q, false, false);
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
