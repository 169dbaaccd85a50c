//! The refinement of a direct solution on its bang/singular structure:
//! the switching times (phase durations) and the free (interior) control
//! values as unknowns, the final time `T = Σ dⱼ` free, solved by Newton on
//! the KKT system of `min T` s.t. `q(T) = goal` (module docs of
//! [`super`]); and the Pontryagin checks along the result.

use nalgebra::{DMatrix, DVector, Vector4};
use serde::{Deserialize, Serialize};

use super::flow::flow;
use hitch_trailer::TrailerPose;

/// One phase of the refined answer: constant controls for a duration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Phase {
    /// Duration `≥ 0`.
    pub duration: f64,
    /// `u₁ ∈ [−1, 1]`.
    pub u1: f64,
    /// `u₂ ∈ [−1, 1]`.
    pub u2: f64,
}

/// How a channel of a phase is parametrized.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Ctl {
    /// Saturated at `±1` (fixed).
    Bang(f64),
    /// Interior, a free unknown with this value.
    Free(f64),
}

impl Ctl {
    fn value(self) -> f64 {
        match self {
            Ctl::Bang(v) | Ctl::Free(v) => v,
        }
    }
}

/// A control is taken as saturated within this of `±1`.
const SAT: f64 = 1e-3;

fn classify(u: f64) -> Ctl {
    if u >= 1.0 - SAT {
        Ctl::Bang(1.0)
    } else if u <= -1.0 + SAT {
        Ctl::Bang(-1.0)
    } else {
        Ctl::Free(u)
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

/// The phase layout of the refinement: controls per phase and durations.
#[derive(Debug, Clone)]
struct Layout {
    ctl: Vec<[Ctl; 2]>,
    d: Vec<f64>,
}

impl Layout {
    /// From `n` equal intervals of length `h` (module docs).
    fn of(controls: &[(f64, f64)], h: f64) -> Layout {
        let n = controls.len();
        let cls: Vec<[Ctl; 2]> = controls
            .iter()
            .map(|&(a, b)| [classify(a), classify(b)])
            .collect();
        let mut lay = Layout {
            ctl: vec![],
            d: vec![],
        };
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

    /// Merge neighbours with equal saturated controls; drop empty phases.
    fn merge(&mut self) {
        let mut ctl: Vec<[Ctl; 2]> = vec![];
        let mut d: Vec<f64> = vec![];
        for (c, &x) in self.ctl.iter().zip(&self.d) {
            if x <= 1e-12 {
                continue;
            }
            // Equal controls (saturated, or interior with equal values)
            // are one phase.
            let same = |a: &[Ctl; 2], b: &[Ctl; 2]| {
                a.iter().zip(b).all(|(x, y)| match (x, y) {
                    (Ctl::Bang(p), Ctl::Bang(q)) => p * q > 0.0,
                    (Ctl::Free(p), Ctl::Free(q)) => (p - q).abs() <= 1e-12,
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
        self.ctl = ctl;
        self.d = d;
    }

    fn free(&self) -> Vec<(usize, usize)> {
        let mut v = vec![];
        for (j, c) in self.ctl.iter().enumerate() {
            for (i, x) in c.iter().enumerate() {
                if matches!(x, Ctl::Free(_)) {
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
            self.ctl[*j][*i] = Ctl::Free(z[p + k]);
        }
    }

    fn phases(&self) -> Vec<Phase> {
        self.ctl
            .iter()
            .zip(&self.d)
            .map(|(c, &d)| Phase {
                duration: d,
                u1: c[0].value(),
                u2: c[1].value(),
            })
            .collect()
    }
}

/// The end state of phases from `q0`.
pub(crate) fn end_of(q0: &Vector4<f64>, phases: &[Phase]) -> Vector4<f64> {
    phases
        .iter()
        .fold(*q0, |q, p| flow(&q, p.u1, p.u2, p.duration.max(0.0)))
}

fn residual(q0: &Vector4<f64>, goal: &TrailerPose, lay: &Layout, z: &DVector<f64>) -> Vector4<f64> {
    let mut l = lay.clone();
    l.set(z);
    TrailerPose::from_vector(&end_of(q0, &l.phases())).difference(goal)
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
/// The end condition of the refinement (max-norm, on the closed-form flow).
const END_TOL: f64 = 1e-12;
/// Stationarity at which Newton stops (the central differences of the
/// Jacobian are good to ≈ 1e-9).
const KKT_TOL: f64 = 1e-8;
/// Stationarity accepted at the iteration cap (the end condition then
/// closed by [`close`] from within [`CLOSE_TOL`]).
const KKT_ACCEPT: f64 = 1e-6;
/// End condition from which [`close`] finishes a best iterate.
const CLOSE_TOL: f64 = 1e-6;

/// Newton on the KKT system of `min Σd` s.t. `r(z) = 0` from the direct
/// solution's layout; `None` if it does not converge within
/// [`MAX_NEWTON`] iterations.
pub(crate) fn refine(
    start: &TrailerPose,
    goal: &TrailerPose,
    controls: &[(f64, f64)],
    h: f64,
) -> Option<Refined> {
    newton(start, goal, Layout::of(controls, h))
}

/// The phases with every stretch where the minimum condition fails
/// (a saturated `uᵢ` with `uᵢhᵢ > 0` at the check's samples) turned into a
/// phase of the opposite bang: the start of a new refinement.
pub(crate) fn flip_violations(phases: &[Phase], check: &RefinedCheck) -> Vec<Phase> {
    const SAMPLES: usize = 8;
    let mut out = vec![];
    for (j, p) in phases.iter().enumerate() {
        let smp = &check.switching[j * SAMPLES..(j + 1) * SAMPLES];
        let bad = |s: &(f64, f64, f64)| {
            let v1 = p.u1.abs() >= 1.0 - SAT && p.u1 * s.1 > 1e-6;
            let v2 = p.u2.abs() >= 1.0 - SAT && p.u2 * s.2 > 1e-6;
            (v1, v2)
        };
        let idx: Vec<usize> = (0..SAMPLES)
            .filter(|&k| {
                let b = bad(&smp[k]);
                b.0 || b.1
            })
            .collect();
        let (Some(&a), Some(&b)) = (idx.first(), idx.last()) else {
            out.push(*p);
            continue;
        };
        let (f1, f2) = idx.iter().fold((false, false), |acc, &k| {
            let b = bad(&smp[k]);
            (acc.0 || b.0, acc.1 || b.1)
        });
        let (ta, tb) = (
            p.duration * a as f64 / SAMPLES as f64,
            p.duration * (b + 1) as f64 / SAMPLES as f64,
        );
        out.push(Phase { duration: ta, ..*p });
        out.push(Phase {
            duration: tb - ta,
            u1: if f1 { -p.u1 } else { p.u1 },
            u2: if f2 { -p.u2 } else { p.u2 },
        });
        out.push(Phase {
            duration: p.duration - tb,
            ..*p
        });
    }
    out
}

/// [`refine`] from phases (e.g. [`flip_violations`]).
pub(crate) fn refine_phases(
    start: &TrailerPose,
    goal: &TrailerPose,
    phases: &[Phase],
) -> Option<Refined> {
    let mut lay = Layout {
        ctl: phases
            .iter()
            .map(|p| [classify(p.u1), classify(p.u2)])
            .collect(),
        d: phases.iter().map(|p| p.duration).collect(),
    };
    lay.merge();
    newton(start, goal, lay)
}

fn newton(start: &TrailerPose, goal: &TrailerPose, mut lay: Layout) -> Option<Refined> {
    let q0 = start.to_vector();
    let mut nu: Option<DVector<f64>> = None;
    let mut z = lay.unknowns();
    let mut best: Option<Refined> = None;
    for it in 0..MAX_NEWTON {
        let p = lay.d.len();
        let m = z.len();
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
        // B = ∂(Jᵀν)/∂z by central differences of the Jacobian.
        let e = 1e-4;
        let mut b = DMatrix::zeros(m, m);
        for i in 0..m {
            let (mut za, mut zb) = (z.clone(), z.clone());
            za[i] += e;
            zb[i] -= e;
            let ga = jacobian(&q0, goal, &lay, &za, 1e-6).transpose() * &nu0;
            let gb = jacobian(&q0, goal, &lay, &zb, 1e-6).transpose() * &nu0;
            b.set_column(i, &((ga - gb) / (2.0 * e)));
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
    close(&q0, goal, &mut b.phases).then_some(b)
}

/// Min-norm Gauss–Newton on the durations of `phases` until the end
/// condition holds to [`END_TOL`] (at most 8 steps); `false` if it does not.
fn close(q0: &Vector4<f64>, goal: &TrailerPose, phases: &mut [Phase]) -> bool {
    let lay = Layout {
        ctl: phases
            .iter()
            .map(|p| [Ctl::Bang(p.u1), Ctl::Bang(p.u2)])
            .collect(),
        d: phases.iter().map(|p| p.duration).collect(),
    };
    let mut z = lay.unknowns();
    for _ in 0..8 {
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
    /// Largest `|hᵢ|` on the free (interior) controls (`0` on a singular
    /// arc).
    pub singular_h: f64,
    /// Samples of `(t, h₁, h₂)` (8 per phase).
    pub switching: Vec<(f64, f64, f64)>,
}

/// `λ(t) = ν·∂q(T)/∂q(t)` at state `q` with the phases `rest` still to run
/// (central differences of the closed-form flow).
fn costate(q: &Vector4<f64>, rest: &[Phase], nu: &Vector4<f64>) -> Vector4<f64> {
    let e = 1e-6;
    let mut l = Vector4::zeros();
    for i in 0..4 {
        let (mut a, mut b) = (*q, *q);
        a[i] += e;
        b[i] -= e;
        let d = TrailerPose::from_vector(&end_of(&a, rest))
            .difference(&TrailerPose::from_vector(&end_of(&b, rest)))
            / (2.0 * e);
        l[i] = nu.dot(&d);
    }
    l
}

/// The checks along `phases` from `start` with multiplier `nu`.
pub(crate) fn check(
    start: &TrailerPose,
    phases: &[Phase],
    nu: &Vector4<f64>,
    kkt: f64,
) -> RefinedCheck {
    const SAMPLES: usize = 8;
    let mut q = start.to_vector();
    let mut t0 = 0.0;
    let (mut hmin, mut hmax, mut gap, mut sing) =
        (f64::INFINITY, f64::NEG_INFINITY, 0.0f64, 0.0f64);
    let (mut agree, mut total) = (0, 0);
    let mut switching = vec![];
    for (j, p) in phases.iter().enumerate() {
        for s in 0..SAMPLES {
            let tau = p.duration * (s as f64 + 0.5) / SAMPLES as f64;
            let qs = flow(&q, p.u1, p.u2, tau);
            let mut rest = vec![Phase {
                duration: p.duration - tau,
                ..*p
            }];
            rest.extend_from_slice(&phases[j + 1..]);
            let l = costate(&qs, &rest, nu);
            let h1 = l[0] * qs[2].cos() + l[1] * qs[2].sin() - l[3] * qs[3].sin();
            let h2 = l[2] - l[3];
            let h = p.u1 * h1 + p.u2 * h2;
            hmin = hmin.min(h);
            hmax = hmax.max(h);
            gap = gap.max(h + h1.abs() + h2.abs());
            for (u, hi) in [(p.u1, h1), (p.u2, h2)] {
                if u.abs() >= 1.0 - SAT {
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
            switching.push((t0 + tau, h1, h2));
        }
        q = flow(&q, p.u1, p.u2, p.duration);
        t0 += p.duration;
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
/// (`B±` a bang arc, `S` an interior arc), runs merged.
pub(crate) fn words(phases: &[Phase]) -> String {
    let word = |f: &dyn Fn(&Phase) -> f64| {
        let mut out: Vec<&str> = vec![];
        for p in phases {
            let u = f(p);
            let w = if u >= 1.0 - SAT {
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
    format!("u1: {}; u2: {}", word(&|p| p.u1), word(&|p| p.u2))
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
