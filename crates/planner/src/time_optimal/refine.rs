//! The refinement of a direct solution on its bang/singular structure:
//! the switching times (phase durations), the free (interior) control
//! values and the entry values of singular arcs as unknowns, the final
//! time `T = Σ dⱼ` free, solved by Newton on the KKT system of `min T`
//! s.t. `q(T) = goal` (module docs of [`super`]); and the Pontryagin checks
//! along the result, with the costate integrated backward from the end
//! multiplier in closed form.

use hitch_trailer::{ControlLaw, TrailerPose};
use nalgebra::{DMatrix, DVector, Vector4};
use serde::{Deserialize, Serialize};

use super::flow::flow_log;
use super::work::Work;

/// One phase of the refined answer: constant controls for a duration, or
/// a singular arc of `u₂`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Phase {
    /// Duration `≥ 0`.
    pub duration: f64,
    /// `u₁ ∈ [−1, 1]` (`±1` on a singular arc).
    pub u1: f64,
    /// `u₂ ∈ [−1, 1]`; on a singular arc its value at the phase's start.
    pub u2: f64,
    /// A singular arc of `u₂` (`h₂ = ḣ₂ = 0`): `u₁ = ±1` and
    /// `u₂(t) = u₂(t₀)·exp ∫_{t₀}^t u₁ cos φ`, the singular control of
    /// `ḧ₂ = 0` (`docs/math/time-optimal.md`, "Singular arcs"); it depends
    /// on `φ` along the phase, so the phase is a feedback of the state at
    /// its start, and [`PhaseLaw`] tabulates it.
    #[serde(default)]
    pub singular: bool,
}

impl Phase {
    /// A phase of constant controls.
    pub fn constant(duration: f64, u1: f64, u2: f64) -> Self {
        Self {
            duration,
            u1,
            u2,
            singular: false,
        }
    }
}

/// How a channel of a phase is parametrized.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Ctl {
    /// Saturated at `±1` (fixed).
    Bang(f64),
    /// Interior, a free unknown with this value.
    Free(f64),
    /// `u₂` on a singular arc (`u₁` a bang): a free unknown, the value of
    /// `u₂` at the phase's start.
    Sing(f64),
}

impl Ctl {
    fn value(self) -> f64 {
        match self {
            Ctl::Bang(v) | Ctl::Free(v) | Ctl::Sing(v) => v,
        }
    }
}

/// A control is taken as saturated within this of `±1`.
const SAT: f64 = 1e-3;

/// The RK4 step of a singular arc is at most this (the global error is
/// ≈ 1e-11 per unit time; `docs/math/time-optimal.md`).
const SING_STEP: f64 = 1.0 / 256.0;

/// RK4 steps of a singular arc of duration `d`.
fn steps_for(d: f64) -> usize {
    ((d.max(0.0) / SING_STEP).ceil() as usize).clamp(4, 1 << 20)
}

fn classify(u: f64) -> Ctl {
    if u >= 1.0 - SAT {
        Ctl::Bang(1.0)
    } else if u <= -1.0 + SAT {
        Ctl::Bang(-1.0)
    } else {
        Ctl::Free(u)
    }
}

fn classify_phase(p: &Phase) -> [Ctl; 2] {
    if p.singular {
        [
            Ctl::Bang(if p.u1 >= 0.0 { 1.0 } else { -1.0 }),
            Ctl::Sing(p.u2),
        ]
    } else {
        [classify(p.u1), classify(p.u2)]
    }
}

/// The singular arc's `(x, y, θ, φ, I)` with `I = ∫ u₁ cos φ`, `u₂ = v eᴵ`.
fn sing_rhs(u1: f64, v: f64, s: &[f64; 5]) -> [f64; 5] {
    let u2 = v * s[4].exp();
    let (sp, cp) = s[3].sin_cos();
    [u1 * s[2].cos(), u1 * s[2].sin(), u2, -u1 * sp - u2, u1 * cp]
}

fn rk4_step(u1: f64, v: f64, s: &[f64; 5], h: f64) -> [f64; 5] {
    let add = |a: &[f64; 5], b: &[f64; 5], c: f64| {
        let mut o = *a;
        for i in 0..5 {
            o[i] += c * b[i];
        }
        o
    };
    let k1 = sing_rhs(u1, v, s);
    let k2 = sing_rhs(u1, v, &add(s, &k1, 0.5 * h));
    let k3 = sing_rhs(u1, v, &add(s, &k2, 0.5 * h));
    let k4 = sing_rhs(u1, v, &add(s, &k3, h));
    let mut o = *s;
    for i in 0..5 {
        o[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    o
}

/// The singular arc from `q` with `u₁`, entry value `v` of `u₂`, for `d`
/// in `n` RK4 steps: the end state, `∫ u₁ cos φ`, and the nodes
/// `(φ, I)` (`n + 1`).
fn sing_flow(
    q: &Vector4<f64>,
    u1: f64,
    v: f64,
    d: f64,
    n: usize,
    nodes: Option<&mut Vec<[f64; 2]>>,
) -> (Vector4<f64>, f64) {
    let h = d.max(0.0) / n as f64;
    let mut s = [q[0], q[1], q[2], q[3], 0.0];
    let mut out = nodes;
    if let Some(o) = out.as_deref_mut() {
        o.push([s[3], s[4]]);
    }
    for _ in 0..n {
        s = rk4_step(u1, v, &s, h);
        if let Some(o) = out.as_deref_mut() {
            o.push([s[3], s[4]]);
        }
    }
    (Vector4::new(s[0], s[1], s[2], s[3]), s[4])
}

/// One phase from `q` for `d` (`n` RK4 steps on a singular arc): the end
/// state, `∫ u₁ cos φ` and `u₂` at the end.
fn advance(q: &Vector4<f64>, c: &[Ctl; 2], d: f64, n: usize) -> (Vector4<f64>, f64, f64) {
    let u1 = c[0].value();
    match c[1] {
        Ctl::Sing(v) => {
            let (e, i) = sing_flow(q, u1, v, d, n, None);
            (e, i, v * i.exp())
        }
        c2 => {
            let (e, i) = flow_log(q, u1, c2.value(), d.max(0.0));
            (e, i, c2.value())
        }
    }
}

/// One channel of one interval of the direct solution as pieces
/// `(end fraction, control)` on `[0, 1]`: a lone interior value between
/// two saturated neighbours is a switch inside the interval (placed so the
/// interval's mean is kept), between equal neighbours a short opposite
/// bang; anything else stays a free value.
fn pieces(prev: Option<Ctl>, cur: Ctl, next: Option<Ctl>) -> Vec<(f64, Ctl)> {
    let Ctl::Free(u) = cur else {
        return vec![(1.0, cur)];
    };
    match (prev, next) {
        (Some(Ctl::Bang(a)), Some(Ctl::Bang(b))) if a * b < 0.0 => {
            // s·a + (1 − s)·b = u.
            let s = ((u - b) / (a - b)).clamp(0.0, 1.0);
            vec![(s, Ctl::Bang(a)), (1.0, Ctl::Bang(b))]
        }
        (Some(Ctl::Bang(a)), Some(Ctl::Bang(_))) => {
            let f = ((1.0 - u * a) / 2.0).clamp(0.0, 1.0);
            let e = 0.5 * (1.0 - f);
            vec![
                (e, Ctl::Bang(a)),
                (e + f, Ctl::Bang(-a)),
                (1.0, Ctl::Bang(a)),
            ]
        }
        _ => vec![(1.0, cur)],
    }
}

/// The phase layout of the refinement: controls per phase, durations and
/// the RK4 steps of singular arcs (fixed within a Newton iteration, so the
/// differences are smooth).
#[derive(Debug, Clone)]
struct Layout {
    ctl: Vec<[Ctl; 2]>,
    d: Vec<f64>,
    n: Vec<usize>,
    /// No unknowns but the durations ([`close`]).
    frozen: bool,
}

impl Layout {
    fn new(ctl: Vec<[Ctl; 2]>, d: Vec<f64>) -> Layout {
        let n = d.iter().map(|&x| steps_for(x)).collect();
        Layout {
            ctl,
            d,
            n,
            frozen: false,
        }
    }

    fn of_phases(phases: &[Phase]) -> Layout {
        let mut lay = Layout::new(
            phases.iter().map(classify_phase).collect(),
            phases.iter().map(|p| p.duration).collect(),
        );
        lay.merge();
        lay
    }

    /// From `n` equal intervals of length `h` (module docs).
    fn of(controls: &[(f64, f64)], h: f64) -> Layout {
        let n = controls.len();
        let cls: Vec<[Ctl; 2]> = controls
            .iter()
            .map(|&(a, b)| [classify(a), classify(b)])
            .collect();
        let mut lay = Layout::new(vec![], vec![]);
        for k in 0..n {
            let ch: Vec<Vec<(f64, Ctl)>> = (0..2)
                .map(|i| {
                    pieces(
                        (k > 0).then(|| cls[k - 1][i]),
                        cls[k][i],
                        cls.get(k + 1).map(|c| c[i]),
                    )
                })
                .collect();
            let mut cuts: Vec<f64> = ch.iter().flatten().map(|p| p.0).collect();
            cuts.sort_by(f64::total_cmp);
            cuts.dedup();
            let mut a = 0.0;
            for &b in &cuts {
                if b - a > 1e-9 {
                    let m = 0.5 * (a + b);
                    let at =
                        |v: &Vec<(f64, Ctl)>| v.iter().find(|p| p.0 >= m).map_or(v[0].1, |p| p.1);
                    lay.ctl.push([at(&ch[0]), at(&ch[1])]);
                    lay.d.push((b - a) * h);
                }
                a = b;
            }
        }
        lay.merge();
        lay
    }

    /// Every interior `u₂` beside a bang `u₁` as a singular arc (its value
    /// the arc's entry value), runs merged.
    fn singular(mut self) -> Layout {
        for c in self.ctl.iter_mut() {
            if let [Ctl::Bang(_), Ctl::Free(v)] = *c {
                c[1] = Ctl::Sing(v);
            }
        }
        self.merge();
        self
    }

    /// Merge neighbours with equal saturated controls (or equal interior
    /// values, or one singular arc); drop empty phases.
    fn merge(&mut self) {
        let mut ctl: Vec<[Ctl; 2]> = vec![];
        let mut d: Vec<f64> = vec![];
        for (c, &x) in self.ctl.iter().zip(&self.d) {
            if x <= 1e-12 {
                continue;
            }
            let same = |a: &[Ctl; 2], b: &[Ctl; 2]| {
                a.iter().zip(b).all(|(x, y)| match (x, y) {
                    (Ctl::Bang(p), Ctl::Bang(q)) => p * q > 0.0,
                    (Ctl::Free(p), Ctl::Free(q)) => (p - q).abs() <= 1e-12,
                    (Ctl::Sing(_), Ctl::Sing(_)) => true,
                    _ => false,
                })
            };
            if let (Some(l), Some(ld)) = (ctl.last(), d.last_mut())
                && same(l, c)
            {
                *ld += x;
                continue;
            }
            ctl.push(*c);
            d.push(x);
        }
        *self = Layout {
            frozen: self.frozen,
            ..Layout::new(ctl, d)
        };
    }

    /// Refresh the RK4 steps of the singular arcs from the durations.
    fn resteps(&mut self) {
        self.n = self.d.iter().map(|&x| steps_for(x)).collect();
    }

    fn free(&self) -> Vec<(usize, usize)> {
        let mut v = vec![];
        if self.frozen {
            return v;
        }
        for (j, c) in self.ctl.iter().enumerate() {
            for (i, x) in c.iter().enumerate() {
                if matches!(x, Ctl::Free(_) | Ctl::Sing(_)) {
                    v.push((j, i));
                }
            }
        }
        v
    }

    fn unknowns(&self) -> DVector<f64> {
        let f = self.free();
        let mut z = DVector::zeros(self.d.len() + f.len());
        for (j, x) in self.d.iter().enumerate() {
            z[j] = *x;
        }
        for (k, (j, i)) in f.iter().enumerate() {
            z[self.d.len() + k] = self.ctl[*j][*i].value();
        }
        z
    }

    fn set(&mut self, z: &DVector<f64>) {
        let f = self.free();
        let p = self.d.len();
        for j in 0..p {
            self.d[j] = z[j];
        }
        for (k, (j, i)) in f.iter().enumerate() {
            self.ctl[*j][*i] = match self.ctl[*j][*i] {
                Ctl::Sing(_) => Ctl::Sing(z[p + k]),
                _ => Ctl::Free(z[p + k]),
            };
        }
    }

    /// A singular arc whose `u₂` leaves the box ends where `|u₂|` reaches
    /// 1 (linear between the RK4 nodes): the rest of the phase becomes the
    /// bang `sign u₂`. `true` if a phase was split.
    fn saturate(&mut self, q0: &Vector4<f64>) -> bool {
        let mut q = *q0;
        let mut split = None;
        for j in 0..self.d.len() {
            if let [Ctl::Bang(u1), Ctl::Sing(v)] = self.ctl[j] {
                let mut nd = vec![];
                let e = sing_flow(&q, u1, v, self.d[j], self.n[j], Some(&mut nd)).0;
                let h = self.d[j] / self.n[j] as f64;
                if let Some(k) = nd.iter().position(|s| (v * s[1].exp()).abs() > 1.0) {
                    let a = (v * nd[k.saturating_sub(1)][1].exp()).abs();
                    let b = (v * nd[k][1].exp()).abs();
                    let f = if k == 0 || b <= a {
                        0.0
                    } else {
                        (1.0 - a) / (b - a)
                    };
                    let t = (k as f64 - 1.0 + f).max(0.0) * h;
                    split = Some((j, t, v.signum(), u1));
                    break;
                }
                q = e;
            } else {
                q = advance(&q, &self.ctl[j], self.d[j], self.n[j]).0;
            }
        }
        let Some((j, t, s, u1)) = split else {
            return false;
        };
        let rest = self.d[j] - t;
        self.d[j] = t;
        self.ctl.insert(j + 1, [Ctl::Bang(u1), Ctl::Bang(s)]);
        self.d.insert(j + 1, rest);
        self.n.insert(j + 1, steps_for(rest));
        true
    }

    /// Work units of one integration of the layout ([`Work`]): one per
    /// constant phase, one per RK4 step of a singular arc.
    fn cost(&self) -> u64 {
        self.ctl
            .iter()
            .zip(&self.n)
            .map(|(c, &n)| {
                if matches!(c[1], Ctl::Sing(_)) {
                    n as u64
                } else {
                    1
                }
            })
            .sum()
    }

    fn end(&self, q0: &Vector4<f64>) -> Vector4<f64> {
        let mut q = *q0;
        for j in 0..self.d.len() {
            q = advance(&q, &self.ctl[j], self.d[j], self.n[j]).0;
        }
        q
    }

    fn phases(&self) -> Vec<Phase> {
        self.ctl
            .iter()
            .zip(&self.d)
            .map(|(c, &d)| Phase {
                duration: d,
                u1: c[0].value(),
                u2: c[1].value(),
                singular: matches!(c[1], Ctl::Sing(_)),
            })
            .collect()
    }
}

fn residual(q0: &Vector4<f64>, goal: &TrailerPose, lay: &Layout, z: &DVector<f64>) -> Vector4<f64> {
    let mut l = lay.clone();
    l.set(z);
    TrailerPose::from_vector(&l.end(q0)).difference(goal)
}

fn jacobian(
    q0: &Vector4<f64>,
    goal: &TrailerPose,
    lay: &Layout,
    z: &DVector<f64>,
    e: f64,
) -> DMatrix<f64> {
    let mut j = DMatrix::zeros(4, z.len());
    for i in 0..z.len() {
        let (mut a, mut b) = (z.clone(), z.clone());
        a[i] += e;
        b[i] -= e;
        let d = (residual(q0, goal, lay, &a) - residual(q0, goal, lay, &b)) / (2.0 * e);
        j.set_column(i, &DVector::from_column_slice(d.as_slice()));
    }
    j
}

/// What the refinement reached.
#[derive(Debug, Clone)]
pub(crate) struct Refined {
    pub(crate) phases: Vec<Phase>,
    pub(crate) nu: Vector4<f64>,
    pub(crate) kkt: f64,
    pub(crate) iterations: usize,
}

/// Most Newton iterations of the refinement (a count, not a clock).
pub(crate) const MAX_NEWTON: usize = 60;
/// The end condition of the refinement (max-norm, on the model flow).
const END_TOL: f64 = 1e-12;
/// Stationarity at which Newton stops (the central differences of the
/// Jacobian are good to ≈ 1e-9).
const KKT_TOL: f64 = 1e-8;
/// Stationarity accepted at the iteration cap (the end condition then
/// closed by [`close`] from within [`CLOSE_TOL`]).
const KKT_ACCEPT: f64 = 1e-6;
/// End condition from which [`close`] finishes a best iterate.
const CLOSE_TOL: f64 = 1e-6;

/// A run of interior `u₁` between opposite bangs (a switch the equal
/// intervals smear) becomes one switch keeping the run's mean: the
/// intervals before it the first bang, the one it falls in the value that
/// keeps its own mean (a switch inside it, [`pieces`]), the rest the
/// second bang.
fn collapse_u1_runs(controls: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut c = controls.to_vec();
    let n = c.len();
    let mut k = 1;
    while k < n {
        let bang = |u: f64| matches!(classify(u), Ctl::Bang(_));
        if bang(c[k - 1].0) && !bang(c[k].0) {
            let s = k;
            let mut e = k;
            while e < n && !bang(c[e].0) {
                e += 1;
            }
            if e < n && e - s >= 2 {
                let (a, b) = (classify(c[s - 1].0).value(), classify(c[e].0).value());
                if a * b < 0.0 {
                    let m: f64 = c[s..e].iter().map(|u| u.0).sum::<f64>();
                    // Time on `a` (in intervals): f·a + (len − f)·b = m.
                    let f = ((m - b * (e - s) as f64) / (a - b)).clamp(0.0, (e - s) as f64);
                    for (i, u) in c[s..e].iter_mut().enumerate() {
                        let x = (f - i as f64).clamp(0.0, 1.0);
                        u.0 = x * a + (1.0 - x) * b;
                    }
                }
            }
            k = e.max(k + 1);
        } else {
            k += 1;
        }
    }
    c
}

/// Newton on the KKT system of `min Σd` s.t. `r(z) = 0` from the direct
/// solution's layouts: interior runs of `u₂` beside a bang `u₁` as
/// singular arcs, and as constant free values, each with runs of interior
/// `u₁` between opposite bangs as one switch ([`collapse_u1_runs`]) and as
/// they are. The distinct layouts' converged refinements, in that order.
pub(crate) fn refine(
    start: &TrailerPose,
    goal: &TrailerPose,
    controls: &[(f64, f64)],
    h: f64,
    work: &Work,
) -> Vec<Refined> {
    let collapsed = collapse_u1_runs(controls);
    let mut lays: Vec<Layout> = vec![];
    for c in [&collapsed, &controls.to_vec()] {
        let lay = Layout::of(c, h);
        for l in [lay.clone().singular(), lay] {
            if !lays.iter().any(|m| m.ctl == l.ctl && m.d == l.d) {
                lays.push(l);
            }
        }
    }
    lays.into_iter()
        .filter_map(|l| newton(start, goal, l, work))
        .collect()
}

/// A stretch is restructured where the switching function disagrees
/// with the control by more than this: a bang `uᵢ` with `uᵢhᵢ > 1e-6`, or
/// an interior (free or singular) `uᵢ` with `|hᵢ|` above this.
const INTERIOR_FLIP: f64 = 1e-4;

/// The phases with every stretch where the switching functions of the
/// costate contradict the controls turned into a phase of the controls
/// they demand: a saturated `uᵢ` with `uᵢhᵢ > 0` becomes `−uᵢ`, an interior
/// (free or singular) `uᵢ` with `|hᵢ| > 1e-4` becomes the bang
/// `−sign hᵢ` (at the check's samples; a singular arc cut in two keeps its
/// feedback, the later part entering with the value `u₂` has there). The
/// start of a new refinement. With `interior = false` only the bangs flip.
pub(crate) fn flip_violations(
    start: &TrailerPose,
    phases: &[Phase],
    check: &RefinedCheck,
    interior: bool,
) -> Vec<Phase> {
    const SAMPLES: usize = 8;
    let mut out = vec![];
    let mut q = start.to_vector();
    for (j, p) in phases.iter().enumerate() {
        let c = classify_phase(p);
        let smp = &check.switching[j * SAMPLES..(j + 1) * SAMPLES];
        // The control each channel demands at a sample, if it differs.
        let want = |s: &(f64, f64, f64)| -> [Option<f64>; 2] {
            let mut w = [None, None];
            for (i, h) in [s.1, s.2].into_iter().enumerate() {
                w[i] = match c[i] {
                    Ctl::Bang(u) if u * h > 1e-6 => Some(-u),
                    Ctl::Free(_) | Ctl::Sing(_) if interior && h.abs() > INTERIOR_FLIP => {
                        Some(-h.signum())
                    }
                    _ => None,
                };
            }
            w
        };
        let idx: Vec<usize> = (0..SAMPLES)
            .filter(|&k| want(&smp[k]).iter().any(Option::is_some))
            .collect();
        let (Some(&a), Some(&b)) = (idx.first(), idx.last()) else {
            out.push(*p);
            q = advance(&q, &c, p.duration, steps_for(p.duration)).0;
            continue;
        };
        let mut new = [None, None];
        for &k in &idx {
            for (i, w) in want(&smp[k]).into_iter().enumerate() {
                new[i] = new[i].or(w);
            }
        }
        let (ta, tb) = (
            p.duration * a as f64 / SAMPLES as f64,
            p.duration * (b + 1) as f64 / SAMPLES as f64,
        );
        // u₂ at ta and tb (a singular arc's value moves along it).
        let (qa, _, u2a) = advance(&q, &c, ta, steps_for(ta));
        let (qb, _, u2b) = advance(&qa, &phase_ctl(&c, u2a), tb - ta, steps_for(tb - ta));
        out.push(Phase { duration: ta, ..*p });
        let mid_u1 = new[0].unwrap_or(p.u1);
        let (mid_u2, mid_sing) = match new[1] {
            Some(u) => (u, false),
            None => (u2a, p.singular && mid_u1.abs() >= 1.0 - SAT),
        };
        out.push(Phase {
            duration: tb - ta,
            u1: mid_u1,
            u2: mid_u2,
            singular: mid_sing,
        });
        out.push(Phase {
            duration: p.duration - tb,
            u2: u2b,
            ..*p
        });
        q = advance(
            &qb,
            &phase_ctl(&c, u2b),
            p.duration - tb,
            steps_for(p.duration - tb),
        )
        .0;
    }
    out
}

/// The channels `c` of a phase with a singular arc entering at `u₂`.
fn phase_ctl(c: &[Ctl; 2], u2: f64) -> [Ctl; 2] {
    match c[1] {
        Ctl::Sing(_) => [c[0], Ctl::Sing(u2)],
        _ => *c,
    }
}

/// [`refine`] from phases (e.g. [`flip_violations`]).
pub(crate) fn refine_phases(
    start: &TrailerPose,
    goal: &TrailerPose,
    phases: &[Phase],
    work: &Work,
) -> Option<Refined> {
    newton(start, goal, Layout::of_phases(phases).singular(), work)
}

/// Newton on the KKT system of `lay` (module docs). Each iteration is paid
/// for before it runs: `1 + 2m + 2m²` integrations of the layout (the
/// residual, the Jacobian by central differences, the Hessian of `ν·r` by
/// forward differences of the Jacobian) for `m` unknowns; a refused
/// iteration ends the solve with the best iterate so far.
fn newton(
    start: &TrailerPose,
    goal: &TrailerPose,
    mut lay: Layout,
    work: &Work,
) -> Option<Refined> {
    if lay.d.is_empty() {
        return None;
    }
    let q0 = start.to_vector();
    let mut nu: Option<DVector<f64>> = None;
    let mut z = lay.unknowns();
    let mut best: Option<Refined> = None;
    for it in 0..MAX_NEWTON {
        lay.resteps();
        let p = lay.d.len();
        let m = z.len();
        let evals = 1 + 2 * m as u64 + 2 * (m as u64) * (m as u64);
        if !work.spend(evals.saturating_mul(lay.cost())) {
            break;
        }
        let r = residual(&q0, goal, &lay, &z);
        let j = jacobian(&q0, goal, &lay, &z, 1e-6);
        let mut g = DVector::zeros(m);
        for k in 0..p {
            g[k] = 1.0;
        }
        // The multiplier: least squares on g + Jᵀν = 0 when none yet.
        let nu0 = match &nu {
            Some(v) => v.clone(),
            None => {
                let jt = j.transpose();
                jt.svd(true, true).solve(&(-&g), 1e-12).ok()?
            }
        };
        let stat = &g + j.transpose() * &nu0;
        let kkt = r.amax().max(stat.amax());
        if !kkt.is_finite() {
            return None;
        }
        let here = || {
            let mut l = lay.clone();
            l.set(&z);
            Refined {
                phases: l.phases(),
                nu: Vector4::new(nu0[0], nu0[1], nu0[2], nu0[3]),
                kkt,
                iterations: it,
            }
        };
        if r.amax() <= END_TOL && stat.amax() <= KKT_TOL {
            return Some(here());
        }
        if r.amax() <= CLOSE_TOL && best.as_ref().is_none_or(|b: &Refined| kkt < b.kkt) {
            best = Some(here());
        }
        // B = ∂(Jᵀν)/∂z by forward differences of the Jacobian (half the
        // integrations of central ones; B only sets Newton's rate, not the
        // KKT point it converges to).
        let e = 1e-4;
        let mut b = DMatrix::zeros(m, m);
        let g0 = j.transpose() * &nu0;
        for i in 0..m {
            let mut za = z.clone();
            za[i] += e;
            let ga = jacobian(&q0, goal, &lay, &za, 1e-6).transpose() * &nu0;
            b.set_column(i, &((ga - &g0) / e));
        }
        let b = 0.5 * (&b + b.transpose());
        let mut k = DMatrix::zeros(m + 4, m + 4);
        k.view_mut((0, 0), (m, m)).copy_from(&b);
        k.view_mut((0, m), (m, 4)).copy_from(&j.transpose());
        k.view_mut((m, 0), (4, m)).copy_from(&j);
        let mut rhs = DVector::zeros(m + 4);
        rhs.rows_mut(0, m).copy_from(&(-&stat));
        rhs.rows_mut(m, 4)
            .copy_from(&DVector::from_column_slice((-r).as_slice()));
        let sol = k.svd(true, true).solve(&rhs, 1e-13).ok()?;
        let dz = sol.rows(0, m).into_owned();
        let dnu = sol.rows(m, 4).into_owned();
        if !dz.iter().chain(dnu.iter()).all(|v| v.is_finite()) {
            return None;
        }
        // A projected step, capped: durations that would turn negative
        // leave (0), free values beyond ±1 saturate.
        let alpha = (0.25 / dz.amax().max(1e-300)).min(1.0);
        z += alpha * &dz;
        for k in 0..p {
            z[k] = z[k].max(0.0);
        }
        for k in p..m {
            z[k] = z[k].clamp(-1.0, 1.0);
        }
        nu = Some(&nu0 + alpha * &dnu);
        // Phases driven to zero length leave; free values at ±1 saturate.
        lay.set(&z);
        let mut changed = false;
        for k in 0..p {
            if lay.d[k] <= 1e-10 {
                lay.d[k] = 0.0;
                changed = true;
            }
        }
        for row in lay.ctl.iter_mut() {
            for c in row.iter_mut() {
                if let Ctl::Free(v) = *c
                    && v.abs() >= 1.0 - 1e-12
                {
                    *c = Ctl::Bang(v.signum());
                    changed = true;
                }
            }
        }
        lay.resteps();
        for _ in 0..4 {
            if !lay.saturate(&q0) {
                break;
            }
            changed = true;
        }
        if changed {
            lay.merge();
            z = lay.unknowns();
            nu = None;
        }
        if lay.d.is_empty() {
            return None;
        }
    }
    let mut b = best.filter(|b| b.kkt <= KKT_ACCEPT)?;
    close(&q0, goal, &mut b.phases, work).then_some(b)
}

/// The costate `λ(t)` (`λ(T) = ν`) at a state `q` with `I(t)` from the
/// end state `qt`, `I(T)` (closed form: [`check`]).
fn costate_at(nu: &[f64], q: &Vector4<f64>, i: f64, qt: &Vector4<f64>, it: f64) -> [f64; 4] {
    [
        nu[0],
        nu[1],
        nu[2] - nu[0] * (qt[1] - q[1]) + nu[1] * (qt[0] - q[0]),
        nu[3] * (i - it).exp(),
    ]
}

/// `(h₁, h₂, h₃)`: `hᵢ = ⟨λ, Xᵢ⟩`, `X₃ = [X₂, X₁] = (−sin θ, cos θ, 0, cos φ)`.
fn switching(l: &[f64; 4], q: &Vector4<f64>) -> (f64, f64, f64) {
    let (st, ct) = q[2].sin_cos();
    let (sp, cp) = q[3].sin_cos();
    (
        l[0] * ct + l[1] * st - l[3] * sp,
        l[2] - l[3],
        -l[0] * st + l[1] * ct + l[3] * cp,
    )
}

/// Indirect shooting on the structure of `phases` (bang and singular
/// phases only): the unknowns are `ν`, the durations and the singular
/// arcs' entry values; the equations are the end condition, `H(0) = −1`,
/// `hᵢ = 0` where a bang of `uᵢ` changes sign, `h₂ = h₃ = 0` where a
/// singular arc of `u₂` begins, and `u₂ = −λ₄` at its start (so that
/// `u₂ = −λ₄` all along it, the singular control of `ḧ₂ = 0`).
/// Levenberg–Marquardt ([`hitch_core::lm`], finite differences), then the
/// end condition closed on the durations; `None` if it does not converge
/// or a duration turns negative.
pub(crate) fn shoot(
    start: &TrailerPose,
    goal: &TrailerPose,
    phases: &[Phase],
    nu: &Vector4<f64>,
    work: &Work,
) -> Option<Refined> {
    // A singular arc from t = 0 is one condition too many (its entry time
    // is not free): also try it entered after a short bang of either sign,
    // and keep the variant whose conditions hold best.
    let mut variants = vec![phases.to_vec()];
    if let Some(p0) = phases.first()
        && p0.singular
        && p0.duration > 2.0 * LEAD
    {
        for s in [1.0, -1.0] {
            let mut v = vec![Phase::constant(LEAD, p0.u1, s)];
            v.push(Phase {
                duration: p0.duration - LEAD,
                ..*p0
            });
            v.extend_from_slice(&phases[1..]);
            variants.push(v);
        }
    }
    variants
        .iter()
        .filter_map(|v| shoot_one(start, goal, v, nu, work))
        .min_by(|a, b| a.kkt.total_cmp(&b.kkt))
}

/// The short bang [`shoot`] puts before a singular arc that starts at 0.
const LEAD: f64 = 0.02;

fn shoot_one(
    start: &TrailerPose,
    goal: &TrailerPose,
    phases: &[Phase],
    nu: &Vector4<f64>,
    work: &Work,
) -> Option<Refined> {
    use hitch_core::lm::{self, FnProblem, Options, Scaling};
    let lay0 = Layout::of_phases(phases);
    if lay0
        .ctl
        .iter()
        .any(|c| matches!(c[0], Ctl::Free(_) | Ctl::Sing(_)) || matches!(c[1], Ctl::Free(_)))
    {
        return None;
    }
    let p = lay0.d.len();
    if p == 0 {
        return None;
    }
    let sing: Vec<usize> = (0..p)
        .filter(|&j| matches!(lay0.ctl[j][1], Ctl::Sing(_)))
        .collect();
    let q0 = start.to_vector();
    let mut z0 = DVector::zeros(4 + p + sing.len());
    for i in 0..4 {
        z0[i] = nu[i];
    }
    for j in 0..p {
        z0[4 + j] = lay0.d[j];
    }
    for (k, &j) in sing.iter().enumerate() {
        z0[4 + p + k] = lay0.ctl[j][1].value();
    }
    let layout = |z: &DVector<f64>| {
        let mut l = lay0.clone();
        for j in 0..p {
            l.d[j] = z[4 + j].max(0.0);
        }
        for (k, &j) in sing.iter().enumerate() {
            l.ctl[j][1] = Ctl::Sing(z[4 + p + k]);
        }
        l
    };
    let res = |z: &DVector<f64>| -> Option<DVector<f64>> {
        let l = layout(z);
        if !work.spend(l.cost()) {
            return None;
        }
        let nu = [z[0], z[1], z[2], z[3]];
        // Forward: the state, I and u₂ at every phase start.
        let mut q = q0;
        let mut i = 0.0;
        let mut at = vec![];
        for j in 0..p {
            at.push((q, i));
            let (e, di, _) = advance(&q, &l.ctl[j], l.d[j], l.n[j]);
            q = e;
            i += di;
        }
        let (qt, it) = (q, i);
        let mut eq: Vec<f64> = TrailerPose::from_vector(&qt)
            .difference(goal)
            .iter()
            .copied()
            .collect();
        let lam0 = costate_at(&nu, &at[0].0, at[0].1, &qt, it);
        let (h1, h2, _) = switching(&lam0, &at[0].0);
        eq.push(l.ctl[0][0].value() * h1 + l.ctl[0][1].value() * h2 + 1.0);
        for (j, &(qj, ij)) in at.iter().enumerate() {
            let lam = costate_at(&nu, &qj, ij, &qt, it);
            let (h1, h2, h3) = switching(&lam, &qj);
            let prev = (j > 0).then(|| l.ctl[j - 1]);
            let cur = l.ctl[j];
            if let Some(pc) = prev {
                if let (Ctl::Bang(a), Ctl::Bang(b)) = (pc[0], cur[0])
                    && a * b < 0.0
                {
                    eq.push(h1);
                }
                if let (Ctl::Bang(a), Ctl::Bang(b)) = (pc[1], cur[1])
                    && a * b < 0.0
                {
                    eq.push(h2);
                }
            }
            if let Ctl::Sing(v) = cur[1] {
                if !matches!(prev.map(|c| c[1]), Some(Ctl::Sing(_))) {
                    eq.push(h2);
                    eq.push(h3);
                }
                eq.push(v + lam[3]);
            }
        }
        eq.iter()
            .all(|v| v.is_finite())
            .then(|| DVector::from_vec(eq))
    };
    let jac = |z: &DVector<f64>, r: &DVector<f64>| -> Option<DMatrix<f64>> {
        let mut j = DMatrix::zeros(r.len(), z.len());
        let e = 1e-7;
        for c in 0..z.len() {
            let (mut a, mut b) = (z.clone(), z.clone());
            a[c] += e;
            b[c] -= e;
            let d = (res(&a)? - res(&b)?) / (2.0 * e);
            j.set_column(c, &d);
        }
        Some(j)
    };
    // The costate conditions are affine in ν on a fixed trajectory: start
    // from their least-squares ν on the given phases (not the KKT point's,
    // which the feedback of singular arcs biases).
    let base = res(&z0)?;
    let m = base.len() - 4;
    let mut zero = z0.clone();
    for i in 0..4 {
        zero[i] = 0.0;
    }
    let b0 = res(&zero)?.rows(4, m).into_owned();
    let mut a = DMatrix::zeros(m, 4);
    for i in 0..4 {
        let mut zi = zero.clone();
        zi[i] = 1.0;
        a.set_column(i, &(res(&zi)?.rows(4, m) - &b0));
    }
    if let Ok(nu_ls) = a.svd(true, true).solve(&(-&b0), 1e-12) {
        let mut zl = z0.clone();
        for i in 0..4 {
            zl[i] = nu_ls[i];
        }
        if res(&zl).is_some_and(|r| r.norm() < base.norm()) {
            z0 = zl;
        }
    }
    let mut prob = FnProblem::new(res, jac);
    let o = Options {
        tolerance: 1e-11,
        max_iterations: 40,
        lambda: 1e-6,
        scaling: Scaling::Identity,
        deadline: work.deadline(),
        ..Options::default()
    };
    let rep = lm::solve(&mut prob, z0.clone(), &o);
    let z = rep.x;
    if (0..p).any(|j| z[4 + j] < -1e-12) || !z.iter().all(|v| v.is_finite()) {
        return None;
    }
    let mut lay = layout(&z);
    lay.merge();
    let mut ph = lay.phases();
    if !close(&q0, goal, &mut ph, work) {
        return None;
    }
    Some(Refined {
        phases: ph,
        nu: Vector4::new(z[0], z[1], z[2], z[3]),
        kkt: rep.residual_norm,
        iterations: rep.iterations,
    })
}

/// Min-norm Gauss–Newton on the durations of `phases` until the end
/// condition holds to [`END_TOL`] (at most 8 steps); `false` if it does not.
/// It finishes an iterate already paid for, so its work (at most
/// `8 (1 + 2p)` integrations for `p` phases) is charged, never refused.
fn close(q0: &Vector4<f64>, goal: &TrailerPose, phases: &mut [Phase], work: &Work) -> bool {
    let mut lay = Layout::new(
        phases.iter().map(classify_phase).collect(),
        phases.iter().map(|p| p.duration).collect(),
    );
    lay.frozen = true;
    let mut z = lay.unknowns();
    for _ in 0..8 {
        work.charge((1 + 2 * z.len() as u64).saturating_mul(lay.cost()));
        let r = residual(q0, goal, &lay, &z);
        if r.amax() <= END_TOL {
            for (p, d) in phases.iter_mut().zip(z.iter()) {
                p.duration = *d;
            }
            return true;
        }
        let j = jacobian(q0, goal, &lay, &z, 1e-6);
        let Ok(dz) = j
            .svd(true, true)
            .solve(&DVector::from_column_slice((-r).as_slice()), 1e-13)
        else {
            return false;
        };
        z += dz;
        if z.iter().any(|d| *d < 0.0) {
            return false;
        }
    }
    false
}

/// The checks of the maximum principle along the refined answer.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RefinedCheck {
    /// The end multiplier `ν` (`λ(T) = ν`, normalized by `H = −1`).
    pub nu: [f64; 4],
    /// KKT residual of the refinement (end condition and stationarity).
    pub kkt: f64,
    /// `H(t) = ⟨λ(t), u₁X₁ + u₂X₂⟩` at the samples: smallest and largest
    /// (both `−1` at an extremal).
    pub hamiltonian: (f64, f64),
    /// `max − min` of `H(t)` over the samples.
    pub hamiltonian_spread: f64,
    /// The largest violation of the minimum condition
    /// `H(t) ≤ min_{|u|∞≤1} ⟨λ, u₁X₁ + u₂X₂⟩ = −|h₁| − |h₂|` (`≥ 0`; `0` at
    /// an extremal).
    pub minimum_gap: f64,
    /// Saturated samples whose switching function `hᵢ = ⟨λ, Xᵢ⟩` has the
    /// sign the principle demands (`uᵢ = −sign hᵢ`), over those with
    /// `|hᵢ| > 1e-6`.
    pub sign_agreement: (usize, usize),
    /// Largest `|hᵢ|` on the free (interior) controls and singular arcs
    /// (`0` on a singular arc).
    pub singular_h: f64,
    /// Samples of `(t, h₁, h₂)` (8 per phase).
    pub switching: Vec<(f64, f64, f64)>,
}

/// The tolerance of the maximum principle's check ([`RefinedCheck::passed`]).
pub const EXTREMAL_TOL: f64 = 1e-6;

impl RefinedCheck {
    /// `true` when the refined answer passes the maximum principle's check
    /// to [`EXTREMAL_TOL`]: the minimum condition holds (`minimum_gap`),
    /// `H ≡ −1` (smallest, largest and spread), and every saturated sample
    /// with `|hᵢ| > 1e-6` has the sign the principle demands. Such an answer
    /// is a (numerical) Pontryagin extremal; one that fails is exact for its
    /// structure and its time an upper bound of the optimum.
    pub fn passed(&self) -> bool {
        self.minimum_gap <= EXTREMAL_TOL
            && self.hamiltonian_spread <= EXTREMAL_TOL
            && (self.hamiltonian.0 + 1.0).abs() <= EXTREMAL_TOL
            && (self.hamiltonian.1 + 1.0).abs() <= EXTREMAL_TOL
            && self.sign_agreement.0 == self.sign_agreement.1
    }
}

/// The checks along `phases` from `start` with multiplier `nu`. The
/// costate `λ(t)` with `λ(T) = ν` is integrated backward in closed form:
/// `λ₁, λ₂` are constant, `λ₃(t) = ν₃ − ν₁(y_T − y) + ν₂(x_T − x)` (since
/// `λ̇₃ = u₁(λ₁ sin θ − λ₂ cos θ)` and `u₁(cos θ, sin θ) = (ẋ, ẏ)`), and
/// `λ₄(t) = ν₄ exp(−∫_t^T u₁ cos φ)` (`λ̇₄ = u₁λ₄ cos φ`), the integral from
/// the exact flow ([`flow_log`]) or the singular arc's RK4.
pub(crate) fn check(
    start: &TrailerPose,
    phases: &[Phase],
    nu: &Vector4<f64>,
    kkt: f64,
) -> RefinedCheck {
    const SAMPLES: usize = 8;
    // Forward: per sample (t, x, y, θ, φ, I(t), u₁, u₂(t), channels).
    let mut q = start.to_vector();
    let (mut t0, mut i0) = (0.0, 0.0);
    let mut smp = vec![];
    for p in phases {
        let c = classify_phase(p);
        for s in 0..SAMPLES {
            let tau = p.duration * (s as f64 + 0.5) / SAMPLES as f64;
            let (qs, is, u2) = advance(&q, &c, tau, steps_for(tau));
            smp.push((t0 + tau, qs, i0 + is, p.u1, u2, c));
        }
        let (e, i, _) = advance(&q, &c, p.duration, steps_for(p.duration));
        q = e;
        i0 += i;
        t0 += p.duration;
    }
    let (xt, yt, it) = (q[0], q[1], i0);
    let (mut hmin, mut hmax, mut gap, mut sing) =
        (f64::INFINITY, f64::NEG_INFINITY, 0.0f64, 0.0f64);
    let (mut agree, mut total) = (0, 0);
    let mut switching = vec![];
    for (t, qs, is, u1, u2, c) in smp {
        let l3 = nu[2] - nu[0] * (yt - qs[1]) + nu[1] * (xt - qs[0]);
        let l4 = nu[3] * (is - it).exp();
        let h1 = nu[0] * qs[2].cos() + nu[1] * qs[2].sin() - l4 * qs[3].sin();
        let h2 = l3 - l4;
        let h = u1 * h1 + u2 * h2;
        hmin = hmin.min(h);
        hmax = hmax.max(h);
        gap = gap.max(h + h1.abs() + h2.abs());
        for (ci, hi, u) in [(c[0], h1, u1), (c[1], h2, u2)] {
            if let Ctl::Bang(_) = ci {
                if hi.abs() > 1e-6 {
                    total += 1;
                    if u * hi < 0.0 {
                        agree += 1;
                    }
                }
            } else {
                sing = sing.max(hi.abs());
            }
        }
        switching.push((t, h1, h2));
    }
    RefinedCheck {
        nu: [nu[0], nu[1], nu[2], nu[3]],
        kkt,
        hamiltonian: (hmin, hmax),
        hamiltonian_spread: hmax - hmin,
        minimum_gap: gap,
        sign_agreement: (agree, total),
        singular_h: sing,
        switching,
    }
}

/// The structure as words per channel, e.g. `u1: B+ B- B+; u2: B- S B+`
/// (`B±` a bang arc, `S` a singular arc of `u₂` or an interior constant),
/// runs merged.
pub(crate) fn words(phases: &[Phase]) -> String {
    let word = |f: &dyn Fn(&Phase) -> f64, sing: bool| {
        let mut out: Vec<&str> = vec![];
        for p in phases {
            let u = f(p);
            let w = if sing && p.singular {
                "S"
            } else if u >= 1.0 - SAT {
                "B+"
            } else if u <= -1.0 + SAT {
                "B-"
            } else {
                "S"
            };
            if out.last() != Some(&w) {
                out.push(w);
            }
        }
        out.join(" ")
    };
    format!(
        "u1: {}; u2: {}",
        word(&|p| p.u1, false),
        word(&|p| p.u2, true)
    )
}

/// The answer's controls as a [`ControlLaw`]: one segment per phase,
/// constant on constant phases; on a singular arc `u₂(t) = u₂(t₀) e^{I(t)}`
/// with `I = ∫ u₁ cos φ` from the arc's RK4 nodes of `(φ, I)` (a partial
/// RK4 step from the node before `t`), started from the state the phases
/// reach from the start. Applied to the true simulator it is the answer
/// [`super::time_optimal`] verified.
#[derive(Debug, Clone, PartialEq)]
pub struct PhaseLaw {
    knots: Vec<f64>,
    phases: Vec<Phase>,
    /// Per phase: the RK4 step and the nodes `(φ, I)` (empty when constant).
    nodes: Vec<(f64, Vec<[f64; 2]>)>,
}

impl PhaseLaw {
    /// The law of `phases` from `start` (phases of zero duration left out).
    pub fn new(start: &TrailerPose, phases: &[Phase]) -> Self {
        let mut q = start.to_vector();
        let mut knots = vec![0.0];
        let (mut ph, mut nodes) = (vec![], vec![]);
        for p in phases.iter().filter(|p| p.duration > 0.0) {
            let c = classify_phase(p);
            let n = steps_for(p.duration);
            let mut nd = vec![];
            if p.singular {
                q = sing_flow(&q, c[0].value(), p.u2, p.duration, n, Some(&mut nd)).0;
            } else {
                q = advance(&q, &c, p.duration, n).0;
            }
            nodes.push((p.duration / n as f64, nd));
            ph.push(*p);
            knots.push(knots[knots.len() - 1] + p.duration);
        }
        Self {
            knots,
            phases: ph,
            nodes,
        }
    }

    /// The phases of the law.
    pub fn phases(&self) -> &[Phase] {
        &self.phases
    }

    /// The total duration.
    pub fn duration(&self) -> f64 {
        self.knots[self.knots.len() - 1]
    }

    /// The largest `max(|u₁|, |u₂|)` at the nodes (the box holds when it is
    /// at most 1).
    pub fn max_control(&self) -> f64 {
        let mut m = 0.0f64;
        for (p, (_, nd)) in self.phases.iter().zip(&self.nodes) {
            m = m.max(p.u1.abs()).max(p.u2.abs());
            for s in nd {
                m = m.max((p.u2 * s[1].exp()).abs());
            }
        }
        m
    }
}

impl ControlLaw for PhaseLaw {
    fn segments(&self) -> usize {
        self.phases.len().max(1)
    }
    fn segment(&self, k: usize) -> (f64, f64) {
        if self.phases.is_empty() {
            return (0.0, 0.0);
        }
        (self.knots[k], self.knots[k + 1])
    }
    fn control(&self, k: usize, t: f64) -> (f64, f64) {
        let Some(p) = self.phases.get(k) else {
            return (0.0, 0.0);
        };
        let (h, nd) = &self.nodes[k];
        if !p.singular || nd.is_empty() {
            return (p.u1, p.u2);
        }
        let tau = (t - self.knots[k]).clamp(0.0, p.duration);
        let n = nd.len() - 1;
        let i = ((tau / h).floor().max(0.0) as usize).min(n);
        let dt = tau - i as f64 * h;
        let s = nd[i];
        let iv = if dt <= 0.0 {
            s[1]
        } else {
            // The (φ, I) subsystem is closed: a partial RK4 step of it.
            let full = [0.0, 0.0, 0.0, s[0], s[1]];
            rk4_step(p.u1, p.u2, &full, dt)[4]
        };
        (p.u1, p.u2 * iv.exp())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_places_switches_and_keeps_the_mean() {
        // u1: + + (0.2) − ; u2: − − − −.
        let c = [(1.0, -1.0), (1.0, -1.0), (0.2, -1.0), (-1.0, -1.0)];
        let l = Layout::of(&c, 0.5);
        assert_eq!(l.ctl.len(), 2);
        assert!((l.d[0] - (1.0 + 0.6 * 0.5)).abs() < 1e-12, "{:?}", l.d);
        assert!((l.d.iter().sum::<f64>() - 2.0).abs() < 1e-12);
        // A lone interior value between equal bangs: a short opposite bang.
        let c = [(1.0, 1.0), (0.5, 1.0), (1.0, 1.0)];
        let l = Layout::of(&c, 1.0);
        let ph = l.phases();
        assert_eq!(ph.len(), 3);
        assert!((ph[1].u1 + 1.0).abs() < 1e-15 && (ph[1].duration - 0.25).abs() < 1e-12);
        assert!(l.free().is_empty());
    }
}
