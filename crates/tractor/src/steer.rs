//! The curvature-bounded local planner: from a state to a goal state
//! exactly, with `|κ| ≤ 1/R_min` and `|φ| ≤ φ_max`.
//!
//! # Method
//!
//! 1. **Starts.** The Reeds–Shepp candidates from the tractor's start pose
//!    to its goal pose (all 48 words, shortest first) at a radius
//!    `R_min · (1 + slack)`, each segment split into
//!    [`SteerOptions::split`] pieces of equal length: the tractor reaches
//!    `(x, y, θ)` exactly, the trailer angle is wherever the path leaves it.
//! 2. **Shooting.** The unknowns are each piece's signed length `σᵢ` and
//!    curvature `κᵢ = κ_max sin ρᵢ` (so `|κ| ≤ κ_max` holds for every
//!    iterate). The residual is the end-state error
//!    `(x, y, θ mod 2π, φ) − goal`; there are more unknowns than equations,
//!    and each step is the minimum-norm damped Gauss–Newton step
//!    `δ = −Jᵀ(JJᵀ + λI)⁻¹ r` run by the core's damped iteration
//!    ([`hitch_core::lm::damped`]). `J` is exact: the tractor's part in
//!    closed form, the trailer angle's by central differences of its
//!    closed-form solution along a piece of constant curvature.
//! 3. **Selection.** A converged start (error ≤ [`SteerOptions::tolerance`])
//!    whose trailer angle stays within `φ_max` is a candidate; the cheapest
//!    ([`TractorPath::cost`]) over the first [`SteerOptions::starts`]
//!    starts wins. The work is a count of starts and iterations, never a
//!    clock: the same query gives the same path on any machine.

use hitch_car::{Pose, reeds_shepp};
use hitch_core::angle::wrap_pi;
use hitch_core::lm::Stop;
use hitch_core::lm::damped::{self, Damped, Schedule, Trial};
use nalgebra::{DMatrix, DVector, Vector4};

use crate::path::advance;

use crate::{Error, Piece, State, Tractor, TractorPath};

/// Options of [`steer`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteerOptions {
    /// Goal error (largest coordinate, headings mod 2π) accepted.
    pub tolerance: f64,
    /// Reeds–Shepp starts tried at most.
    pub starts: usize,
    /// The search ends after this many starts reached the goal (the
    /// cheapest of them is returned).
    pub enough: usize,
    /// Pieces per Reeds–Shepp segment.
    pub split: usize,
    /// The start paths' radius is `R_min · (1 + slack)`.
    pub slack: f64,
    /// Iterations per start.
    pub max_iterations: usize,
    /// Cost factor on reverse travel.
    pub reverse_factor: f64,
    /// Cost of a gear change (m).
    pub gear_change: f64,
}

impl Default for SteerOptions {
    fn default() -> Self {
        SteerOptions {
            tolerance: 1e-9,
            starts: 36,
            enough: 4,
            split: 2,
            slack: 0.1,
            max_iterations: 80,
            reverse_factor: 1.0,
            gear_change: 0.0,
        }
    }
}

/// What [`steer`] returns: the path and how it was found.
#[derive(Debug, Clone, PartialEq)]
pub struct Steered {
    /// The path.
    pub path: TractorPath,
    /// Its end state's error to the goal (this crate's closed form).
    pub error: f64,
    /// [`TractorPath::cost`] with the options' factors.
    pub cost: f64,
    /// The Reeds–Shepp word of the start that led to it.
    pub word: String,
    /// Starts tried.
    pub starts: usize,
    /// Solver iterations over all starts.
    pub iterations: usize,
}

/// The largest start-to-goal distance accepted, in units of
/// `max(R_min, l_t)`: the planner is a *local* one.
pub const MAX_REACH: f64 = 1e3;

fn check_state(which: &str, q: State, v: &Tractor) -> Result<(), Error> {
    for (name, val) in [("x", q.x), ("y", q.y), ("theta", q.theta), ("phi", q.phi)] {
        if !val.is_finite() {
            return Err(Error::State {
                field: format!("{which}.{name}"),
                value: val,
                reason: "must be finite",
            });
        }
    }
    if q.theta.abs() > 1e9 {
        return Err(Error::State {
            field: format!("{which}.theta"),
            value: q.theta,
            reason: "headings must be within ±1e9 rad",
        });
    }
    if q.phi.abs() > v.phi_max {
        return Err(Error::State {
            field: format!("{which}.phi"),
            value: q.phi,
            reason: "outside the joint limit |φ| ≤ φ_max",
        });
    }
    Ok(())
}

/// Steer the tractor from `start` to `goal` exactly, within its curvature
/// and joint limits (module docs).
///
/// # Errors
/// A vehicle, state or option out of its domain (typed, naming the field),
/// or [`Error::NotReached`] when no start converged within the limits.
pub fn steer(
    v: &Tractor,
    start: State,
    goal: State,
    opts: &SteerOptions,
) -> Result<Steered, Error> {
    steer_accepting(v, start, goal, opts, |_| true)
}

/// [`steer`] where a converged path counts only when `accept` takes it
/// (e.g. a planner's collision check): the starts run in the same order,
/// each converged path within the limits is offered to `accept`, and the
/// search ends after [`SteerOptions::enough`] accepted ones (the cheapest
/// of them is returned). `steer` is this with every path accepted.
///
/// # Errors
/// As [`steer`]; [`Error::NotReached`] also when no converged path was
/// accepted.
pub fn steer_accepting(
    v: &Tractor,
    start: State,
    goal: State,
    opts: &SteerOptions,
    mut accept: impl FnMut(&TractorPath) -> bool,
) -> Result<Steered, Error> {
    v.validate()?;
    check_state("start", start, v)?;
    check_state("goal", goal, v)?;
    for (field, val, ok) in [
        (
            "tolerance",
            opts.tolerance,
            opts.tolerance > 0.0 && opts.tolerance.is_finite(),
        ),
        ("slack", opts.slack, opts.slack >= 0.0 && opts.slack <= 10.0),
        (
            "reverse_factor",
            opts.reverse_factor,
            opts.reverse_factor >= 0.0 && opts.reverse_factor.is_finite(),
        ),
        (
            "gear_change",
            opts.gear_change,
            opts.gear_change >= 0.0 && opts.gear_change.is_finite(),
        ),
        ("split", opts.split as f64, (1..=8).contains(&opts.split)),
        ("starts", opts.starts as f64, opts.starts >= 1),
        ("enough", opts.enough as f64, opts.enough >= 1),
    ] {
        if !ok {
            return Err(Error::Option {
                field,
                value: val,
                reason: "out of its domain (see SteerOptions)",
            });
        }
    }
    let scale = v.min_radius().max(v.trailer_length);
    let dist = (goal.x - start.x).hypot(goal.y - start.y);
    if dist > MAX_REACH * scale {
        return Err(Error::State {
            field: "goal".into(),
            value: dist,
            reason: "farther from the start than 1000 · max(R_min, l_t): plan among obstacles instead",
        });
    }
    let a = Pose::new(start.x, start.y, start.theta);
    let b = Pose::new(goal.x, goal.y, goal.theta);
    // Starts: the Reeds–Shepp candidates at three radii, interleaved
    // shortest first (larger radii leave the trailer room to follow).
    let mut paths = Vec::new();
    for (ring, factor) in [1.0, 1.5, 2.25].into_iter().enumerate() {
        let radius = v.min_radius() * (1.0 + opts.slack) * factor;
        let cands = reeds_shepp::candidates(a, b, radius).map_err(|_| Error::State {
            field: "goal".into(),
            value: dist,
            reason: "no Reeds–Shepp start path to this goal at R_min",
        })?;
        let mut ps: Vec<_> = cands.iter().cloned().collect();
        ps.sort_by(|p, q| p.length().total_cmp(&q.length()));
        for (rank, p) in ps.into_iter().enumerate() {
            paths.push((rank, ring, radius, p));
        }
    }
    paths.sort_by_key(|&(rank, ring, _, _)| (rank, ring));
    let kmax = v.max_curvature();
    let mut best: Option<Steered> = None;
    let mut best_error = f64::INFINITY;
    let mut iterations = 0;
    let mut tried = 0;
    let mut found = 0;
    for (_, _, radius, rs) in paths.iter().take(opts.starts) {
        if found >= opts.enough {
            break;
        }
        tried += 1;
        let radius = *radius;
        let mut pieces = Vec::new();
        for seg in rs.segments() {
            if seg.length <= 0.0 {
                continue;
            }
            let k = seg.steer.sign() / radius;
            for _ in 0..opts.split {
                pieces.push(Piece {
                    length: seg.signed_length() / opts.split as f64,
                    curvature: k,
                });
            }
        }
        while pieces.len() < 4 {
            // A start with few segments (a straight line): more pieces so
            // the trailer angle can be steered.
            let p = pieces.last().copied().unwrap_or(Piece {
                length: 0.0,
                curvature: 0.0,
            });
            if let Some(last) = pieces.last_mut() {
                last.length *= 0.5;
            }
            pieces.push(Piece {
                length: p.length * 0.5,
                curvature: p.curvature,
            });
        }
        let x0 = to_params(&pieces, kmax);
        let mut prob = Shoot {
            v,
            start,
            goal,
            kmax,
            tol: opts.tolerance,
        };
        let Some(p0) = prob.point(x0) else { continue };
        let out = damped::iterate(
            &mut prob,
            p0,
            &Schedule::levenberg_marquardt(opts.max_iterations, 1e-3),
        );
        iterations += out.iterations;
        let err = out.point.error;
        best_error = best_error.min(err);
        if out.stop != Stop::Converged {
            continue;
        }
        let path = TractorPath {
            start,
            pieces: tidy(from_params(&out.point.x, kmax)),
        };
        if path.max_abs_phi(v) > v.phi_max || path.max_curvature() > kmax {
            continue;
        }
        let error = path.end(v).error_to(goal);
        if error > opts.tolerance {
            continue;
        }
        if !accept(&path) {
            continue;
        }
        let cost = path.cost(opts.reverse_factor, opts.gear_change);
        found += 1;
        if best.as_ref().is_none_or(|b| cost < b.cost) {
            best = Some(Steered {
                path,
                error,
                cost,
                word: rs.word().as_str().to_string(),
                starts: 0,
                iterations: 0,
            });
        }
    }
    match best {
        Some(mut s) => {
            s.starts = tried;
            s.iterations = iterations;
            Ok(s)
        }
        None => Err(Error::NotReached {
            starts: tried,
            iterations,
            best_error,
        }),
    }
}

/// Refines a path that nearly reaches `goal`: the same damped shooting as
/// [`steer`] (each piece's signed length and bounded curvature the
/// unknowns), started from `pieces` instead of a Reeds–Shepp path, at most
/// `max_iterations` iterations. `Some` with the refined pieces when their
/// end is within `tolerance` of `goal` (this crate's closed form) and the
/// curvature and joint limits hold; `None` otherwise (the caller keeps its
/// path). For a path whose end drifted by rounding (a long reverse, where
/// the trailer angle's errors grow), one or two iterations move its pieces
/// by about that drift.
pub fn refine(
    v: &Tractor,
    start: State,
    pieces: &[Piece],
    goal: State,
    tolerance: f64,
    max_iterations: usize,
) -> Option<Vec<Piece>> {
    if v.validate().is_err() || pieces.is_empty() || !(tolerance > 0.0 && tolerance.is_finite()) {
        return None;
    }
    let kmax = v.max_curvature();
    let mut prob = Shoot {
        v,
        start,
        goal,
        kmax,
        tol: tolerance,
    };
    let p0 = prob.point(to_params(pieces, kmax))?;
    let out = damped::iterate(
        &mut prob,
        p0,
        &Schedule::levenberg_marquardt(max_iterations, 1e-3),
    );
    let path = TractorPath {
        start,
        pieces: from_params(&out.point.x, kmax),
    };
    (path.end(v).error_to(goal) <= tolerance
        && path.max_abs_phi(v) <= v.phi_max
        && path.max_curvature() <= kmax)
        .then_some(path.pieces)
}

/// Drops pieces shorter than `1e-12` m (nothing a vehicle drives; pieces
/// below [`crate::MIN_PIECE`] stay but do not count as gear changes).
fn tidy(pieces: Vec<Piece>) -> Vec<Piece> {
    pieces
        .into_iter()
        .filter(|p| p.length.abs() > 1e-12)
        .collect()
}

fn to_params(pieces: &[Piece], kmax: f64) -> DVector<f64> {
    DVector::from_iterator(
        2 * pieces.len(),
        pieces
            .iter()
            .flat_map(|p| [p.length, (p.curvature / kmax).clamp(-1.0, 1.0).asin()]),
    )
}

fn from_params(x: &DVector<f64>, kmax: f64) -> Vec<Piece> {
    x.as_slice()
        .chunks(2)
        .map(|c| Piece {
            length: c[0],
            curvature: kmax * c[1].sin(),
        })
        .collect()
}

struct Shoot<'a> {
    v: &'a Tractor,
    start: State,
    goal: State,
    kmax: f64,
    tol: f64,
}

#[derive(Clone)]
struct At {
    x: DVector<f64>,
    /// End error (4 rows), then the joint-limit excess after each piece.
    r: DVector<f64>,
    error: f64,
}

impl Shoot<'_> {
    fn point(&self, x: DVector<f64>) -> Option<At> {
        let pieces = from_params(&x, self.kmax);
        let mut q = self.start;
        let mut r = DVector::zeros(4 + pieces.len());
        for (i, p) in pieces.iter().enumerate() {
            q = advance(self.v, q, *p, p.length).state;
            // φ is monotone along a piece of constant curvature (a scalar
            // autonomous ODE), so |φ| ≤ φ_max at the piece ends is the limit
            // along the whole path.
            r[4 + i] = (q.phi.abs() - (self.v.phi_max - 4.0 * self.tol)).max(0.0);
        }
        let e = residual(q, self.goal);
        r.fixed_rows_mut::<4>(0).copy_from(&e);
        let error = r.amax();
        error.is_finite().then_some(At { x, r, error })
    }
}

fn residual(q: State, goal: State) -> Vector4<f64> {
    Vector4::new(
        q.x - goal.x,
        q.y - goal.y,
        wrap_pi(q.theta - goal.theta),
        q.phi - goal.phi,
    )
}

impl Damped for Shoot<'_> {
    type Point = At;
    type Linear = DMatrix<f64>;

    fn merit(&self, p: &At) -> f64 {
        p.r.norm()
    }

    fn converged(&self, p: &At) -> bool {
        p.error <= 0.25 * self.tol
    }

    fn linearize(&mut self, p: &At) -> Result<DMatrix<f64>, Stop> {
        let pieces = from_params(&p.x, self.kmax);
        let n = pieces.len();
        // Forward pass: states after each piece and the per-piece data.
        let mut q = self.start;
        let mut ends = Vec::with_capacity(n);
        let mut adv = Vec::with_capacity(n);
        for piece in &pieces {
            let a = advance(self.v, q, *piece, piece.length);
            q = a.state;
            ends.push(q);
            adv.push(a);
        }
        let fin = q;
        // ∂φ_f/∂φ at the end of piece i: the product of later v's.
        let mut tail = vec![1.0; n];
        for i in (0..n.saturating_sub(1)).rev() {
            tail[i] = tail[i + 1] * adv[i + 1].dphi_dphi0;
        }
        let mut j = DMatrix::zeros(4 + n, 2 * n);
        for i in 0..n {
            let e = ends[i];
            let k = pieces[i].curvature;
            // A perturbation of the state after piece i, carried to the end.
            let carry = |d: [f64; 4]| {
                [
                    d[0] - d[2] * (fin.y - e.y),
                    d[1] + d[2] * (fin.x - e.x),
                    d[2],
                    d[3] * tail[i],
                ]
            };
            let (s, c) = e.theta.sin_cos();
            let dl = carry([c, s, k, adv[i].phi_rate]);
            let rho = p.x[2 * i + 1];
            let dk_drho = self.kmax * rho.cos();
            let dk = carry([
                adv[i].dxy_dkappa[0],
                adv[i].dxy_dkappa[1],
                pieces[i].length,
                adv[i].dphi_dkappa,
            ]);
            for r in 0..4 {
                j[(r, 2 * i)] = dl[r];
                j[(r, 2 * i + 1)] = dk[r] * dk_drho;
            }
        }
        // Joint-limit rows: φ after piece i depends on pieces j ≤ i.
        for i in 0..n {
            let excess = p.r[4 + i];
            if excess <= 0.0 {
                continue;
            }
            let sign = ends[i].phi.signum();
            let mut carry = 1.0; // ∂φ_i/∂φ after piece jj
            for jj in (0..=i).rev() {
                let rho = p.x[2 * jj + 1];
                j[(4 + i, 2 * jj)] = sign * carry * adv[jj].phi_rate;
                j[(4 + i, 2 * jj + 1)] = sign * carry * adv[jj].dphi_dkappa * self.kmax * rho.cos();
                carry *= adv[jj].dphi_dphi0;
            }
        }
        if j.iter().all(|x| x.is_finite()) {
            Ok(j)
        } else {
            Err(Stop::Singular)
        }
    }

    fn trial(&mut self, p: &At, j: &DMatrix<f64>, lambda: f64) -> Trial<At> {
        let mut m = j * j.transpose();
        for d in 0..m.nrows() {
            m[(d, d)] += lambda.max(1e-300);
        }
        let Some(y) = m.cholesky().map(|ch| ch.solve(&p.r)) else {
            return Trial::Unsolvable;
        };
        let step = -(j.transpose() * y);
        match self.point(&p.x + step) {
            Some(q) => Trial::Point(q),
            None => Trial::NotEvaluable,
        }
    }
}
