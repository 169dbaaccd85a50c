//! The planner front end: the staged multi-start search behind [`plan()`]
//! and [`repark_plan`].

use hitch_trailer::coords::Coords;
use hitch_trailer::{SimOptions, TrailerPose, TrailerRobot, wrap_angle};
use std::time::Instant;

use crate::PlannerError;
use crate::exact::{RefineOptions, refine_with};
use crate::park::{Chain, improved_until, iterate_until};
use crate::piece::{Piece, PlanLaw, chain_end, pose_error};
use crate::prec::{SIM_TOL, TARGET_ERROR};
use crate::repark::repark;
use crate::step::{check_mu, nilpotent_step};

pub use crate::query::{Method, Plan, PlanOptions};
pub use crate::samples::Samples;

/// The exact steering of the staged search: plain Newton
/// ([`RefineOptions::plain`]; a start converging only through the stall
/// handling would end the search early with a worse plan), under the
/// caller's deadline.
fn plain(opts: &PlanOptions) -> RefineOptions {
    RefineOptions {
        deadline: opts.deadline,
        plain: true,
    }
}

/// [`PlannerError::TimeLimit`] once the caller's deadline has passed.
fn check_deadline(opts: &PlanOptions, best_error: f64) -> Result<(), PlannerError> {
    if opts.deadline.expired() {
        Err(PlannerError::TimeLimit { best_error })
    } else {
        Ok(())
    }
}

/// The options' weight and joint limit are in their domains.
fn validate_options(opts: &PlanOptions) -> Result<(), PlannerError> {
    check_mu(opts.alpha)?;
    if let Some(p) = opts.phi_max
        && !(p.is_finite() && p > 0.0)
    {
        return Err(PlannerError::InvalidInput {
            name: "phi_max",
            value: p,
            reason: "must be finite and > 0",
        });
    }
    Ok(())
}

fn validate_query(
    robot: &TrailerRobot,
    q0: &TrailerPose,
    q1: &TrailerPose,
) -> Result<(), PlannerError> {
    q0.validate()?;
    q1.validate()?;
    for q in [q0, q1] {
        if robot.frame_denominator(q.phi).is_err() {
            return Err(PlannerError::Singular {
                phi: q.phi,
                denominator: robot.l_t() + robot.l_r() * q.phi.cos(),
            });
        }
    }
    Ok(())
}

/// A candidate plan before it is checked.
struct Cand {
    pieces: Vec<Piece>,
    via: Vec<TrailerPose>,
    reached: TrailerPose,
    error: f64,
    iterations: usize,
}

#[allow(clippy::too_many_arguments)] // private assembly of the result
fn finish(
    robot: &TrailerRobot,
    q0: &TrailerPose,
    q1: &TrailerPose,
    opts: &PlanOptions,
    c: Cand,
    t0: Instant,
    attempts: usize,
    candidate: usize,
) -> Plan {
    let cost = c.pieces.iter().map(|p| p.weighted_cost(1.0)).sum();
    let weighted_cost = c.pieces.iter().map(|p| p.weighted_cost(opts.alpha)).sum();
    Plan {
        robot: *robot,
        start: *q0,
        goal: *q1,
        pieces: c.pieces,
        via: c.via,
        reached: c.reached,
        error: c.error,
        cost,
        weighted_cost,
        method: opts.method,
        coords: opts.coords,
        alpha: opts.alpha,
        seconds: t0.elapsed().as_secs_f64(),
        attempts,
        candidate,
        iterations: c.iterations,
        stage: None,
        extremal: None,
    }
}

fn from_chain(c: Chain) -> Cand {
    Cand {
        pieces: c.pieces,
        via: c.via,
        reached: c.reached,
        error: c.error,
        iterations: 0,
    }
}

/// How a start of the exact search is made from the query.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StartKind {
    /// One nilpotent step ([`crate::step::nilpotent_step`]).
    Step,
    /// The classical iteration, up to 6 steps ([`crate::park::iterate`]).
    Iterate,
    /// The improved parking, 4 restarts ([`crate::park::improved`]).
    Improved,
    /// Two nilpotent steps through a seeded via point (`μ = 1`).
    Via,
}

/// One start of the exact search: its kind, its chart (the options' one
/// or the other of `Paper` / `Privileged`), the factor of the options'
/// weight `α` used as the dilation `μ`, and the number of equal parts each
/// of its pieces is split into before Newton.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StartSpec {
    /// How the start is made.
    pub kind: StartKind,
    /// `true`: the other chart.
    pub other_chart: bool,
    /// `μ = mu_factor · α`.
    pub mu_factor: f64,
    /// Equal parts per piece.
    pub split: usize,
}

/// One stage of the exact search: its starts are refined in parallel, and
/// the cheapest converged one (ties by index) ends the search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stage {
    /// A short name.
    pub name: &'static str,
    /// The starts, in candidate order.
    pub starts: &'static [StartSpec],
}

const fn spec(kind: StartKind, other_chart: bool, mu_factor: f64, split: usize) -> StartSpec {
    StartSpec {
        kind,
        other_chart,
        mu_factor,
        split,
    }
}

/// The stages of exact steering ([`Method::Exact`]), tried in this order
/// until one yields a converged candidate; [`Plan::stage`] records which
/// one answered and [`Plan::candidate`] the start (counted over all
/// stages). The via points of the last stage are seeded by
/// [`PlanOptions::seed`].
///
/// | stage | starts (kind, chart, μ/α, split) |
/// |---|---|
/// | 0 nilpotent step | step, same, 1, 3 |
/// | 1 alternatives | step, same, 1, 5; iterate, same, 1, 2; step, other, 1, 3; improved, same, 1, 1 |
/// | 2 dilations | step ×½ and ×2 (split 3); iterate ×½ and ×2 (split 2); improved, other, 1, 1; step, same, 1, 1 |
/// | 3 seeded via points | 8 × via, same, 1, 2 |
pub const EXACT_STAGES: [Stage; 4] = {
    use StartKind::{Improved, Iterate, Step, Via};
    [
        Stage {
            name: "nilpotent step",
            starts: &[spec(Step, false, 1.0, 3)],
        },
        Stage {
            name: "alternatives",
            starts: &[
                spec(Step, false, 1.0, 5),
                spec(Iterate, false, 1.0, 2),
                spec(Step, true, 1.0, 3),
                spec(Improved, false, 1.0, 1),
            ],
        },
        Stage {
            name: "dilations",
            starts: &[
                spec(Step, false, 0.5, 3),
                spec(Step, false, 2.0, 3),
                spec(Iterate, false, 0.5, 2),
                spec(Iterate, false, 2.0, 2),
                spec(Improved, true, 1.0, 1),
                spec(Step, false, 1.0, 1),
            ],
        },
        Stage {
            name: "seeded via points",
            starts: &[spec(Via, false, 1.0, 2); 8],
        },
    ]
};

/// The starting chains of exact steering, in a fixed order (the candidate
/// index), stage by stage.
#[derive(Debug, Clone, Copy)]
enum Start {
    Step(Coords, f64),
    Iterate(Coords, f64),
    Improved(Coords, f64),
    Via(TrailerPose, Coords),
}

fn start_chain(
    robot: &TrailerRobot,
    q0: &TrailerPose,
    q1: &TrailerPose,
    s: Start,
    deadline: hitch_core::Deadline,
) -> Result<Cand, PlannerError> {
    Ok(match s {
        Start::Step(c, mu) => {
            // Only the controls are needed: refinement simulates.
            let piece = crate::step::nilpotent_piece(robot, q0, q1, c, mu)?;
            Cand {
                pieces: vec![piece],
                via: vec![],
                reached: *q0,
                error: f64::INFINITY,
                iterations: 0,
            }
        }
        Start::Iterate(c, mu) => from_chain(iterate_until(robot, q0, q1, c, mu, 6, deadline)?.0),
        Start::Improved(c, mu) => from_chain(improved_until(robot, q0, q1, c, mu, 4, deadline)?.0),
        Start::Via(v, c) => {
            let a = nilpotent_step(robot, q0, &v, c, 1.0)?;
            let b = nilpotent_step(robot, &a.reached, q1, c, 1.0)?;
            Cand {
                pieces: vec![a.piece, b.piece],
                via: vec![a.reached],
                reached: b.reached,
                error: b.error,
                iterations: 0,
            }
        }
    })
}

/// Does the chain respect the joint limit?
fn within_limit(
    robot: &TrailerRobot,
    q0: &TrailerPose,
    pieces: &[Piece],
    phi_max: Option<f64>,
) -> bool {
    let Some(pm) = phi_max else { return true };
    let Ok(law) = PlanLaw::new(pieces) else {
        return false;
    };
    let o = SimOptions::default().with_tolerance(1e-9).with_phi_max(pm);
    match robot.simulate_with(*q0, &law, &o) {
        Ok(t) => t.phi_violation().is_none(),
        Err(_) => false,
    }
}

/// Plan a motion from `q0` to `q1` (module doc of the crate).
///
/// # Errors
/// [`PlannerError::Singular`] where `l_t + l_r cos φ = 0` at an end,
/// non-finite input, and for [`Method::Exact`]
/// [`PlannerError::Unreached`] when no candidate reaches `ε ≤ 1e-9` within
/// the joint limit.
pub fn plan(
    robot: &TrailerRobot,
    q0: &TrailerPose,
    q1: &TrailerPose,
    opts: &PlanOptions,
) -> Result<Plan, PlannerError> {
    // The one-off table build of the Engel solver is not plan time.
    crate::par::warm_up();
    let t0 = Instant::now();
    validate_query(robot, q0, q1)?;
    validate_options(opts)?;
    let mu = opts.alpha;
    match opts.method {
        Method::Nilpotent => {
            let st = nilpotent_step(robot, q0, q1, opts.coords, mu)?;
            let c = Cand {
                pieces: vec![st.piece],
                via: vec![],
                reached: st.reached,
                error: st.error,
                iterations: 0,
            };
            Ok(finish(robot, q0, q1, opts, c, t0, 1, 0))
        }
        Method::Improved => {
            let (chain, _) =
                improved_until(robot, q0, q1, opts.coords, mu, opts.rounds, opts.deadline)?;
            check_deadline(opts, chain.error)?;
            let c = from_chain(chain);
            Ok(finish(robot, q0, q1, opts, c, t0, 1, 0))
        }
        Method::Exact => exact(robot, q0, q1, opts, t0, None),
        Method::Optimal => {
            let mut more = vec![];
            let ex = exact(robot, q0, q1, opts, t0, Some(&mut more))?;
            check_deadline(opts, ex.error)?;
            let mut starts = vec![ex];
            starts.extend(more);
            for c in [Coords::Privileged, Coords::Paper] {
                if let Ok(st) = nilpotent_step(robot, q0, q1, c, mu) {
                    let c = Cand {
                        pieces: vec![st.piece],
                        via: vec![],
                        reached: st.reached,
                        error: st.error,
                        iterations: 0,
                    };
                    starts.push(finish(robot, q0, q1, opts, c, t0, 1, 0));
                }
            }
            optimal_plan(starts, opts, t0)
        }
    }
}

/// The optimal plan from its starts (`starts[0]` the exact plan).
pub(crate) fn optimal_plan(
    starts: Vec<Plan>,
    opts: &PlanOptions,
    t0: Instant,
) -> Result<Plan, PlannerError> {
    let best_start = starts.first().map_or(f64::INFINITY, |p| p.error);
    let e = match crate::optimal::refine_optimal_until(&starts, opts.deadline) {
        Err(PlannerError::TimeLimit { .. }) => {
            return Err(PlannerError::TimeLimit {
                best_error: best_start,
            });
        }
        r => r?,
    };
    let mut p = starts
        .into_iter()
        .next()
        .ok_or(PlannerError::InvalidInput {
            name: "plans",
            value: 0.0,
            reason: "no plan to start from",
        })?;
    if e.error > TARGET_ERROR {
        return Err(PlannerError::Unreached {
            goal: p.goal,
            best_error: e.error,
            attempts: 1,
            reason: "the verified extremal misses the goal",
        });
    }
    let law = PlanLaw::extremal(&e)?;
    if let Some(pm) = opts.phi_max {
        let o = SimOptions::default().with_tolerance(1e-9).with_phi_max(pm);
        let ok = p
            .robot
            .simulate_with(p.start, &law, &o)
            .map(|t| t.phi_violation().is_none())
            .unwrap_or(false);
        if !ok {
            return Err(PlannerError::Unreached {
                goal: p.goal,
                best_error: e.error,
                attempts: 1,
                reason: "the optimal extremal violates the joint limit",
            });
        }
    }
    #[allow(clippy::float_cmp)] // the unweighted case, exactly
    let unweighted = opts.alpha == 1.0;
    p.weighted_cost = if unweighted {
        e.cost
    } else {
        hitch_trailer::control::weighted_length(&law, opts.alpha).unwrap_or(f64::NAN)
    };
    p.reached = e.reached;
    p.error = e.error;
    p.cost = e.cost;
    p.method = Method::Optimal;
    p.iterations = e.iterations;
    p.via = vec![];
    p.extremal = Some(e);
    p.seconds = t0.elapsed().as_secs_f64();
    Ok(p)
}

/// Exact steering. With `more = Some(v)`, the first two stages always run
/// and every other converged candidate of the stages run is pushed to `v`
/// (further starts of the optimal refinement); the result is the same.
fn exact(
    robot: &TrailerRobot,
    q0: &TrailerPose,
    q1: &TrailerPose,
    opts: &PlanOptions,
    t0: Instant,
    mut more: Option<&mut Vec<Plan>>,
) -> Result<Plan, PlannerError> {
    let c = opts.coords;
    let other = match c {
        Coords::Paper => Coords::Privileged,
        _ => Coords::Paper,
    };
    let mu = opts.alpha;
    // The declared stages ([`EXACT_STAGES`]) with the options' chart and
    // weight: (start, number of equal parts each piece is split into).
    let chart = |other_chart: bool| if other_chart { other } else { c };
    let mut rng = hitch_core::Rng(opts.seed ^ 0x5EED_0FC0_FFEE);
    let span = ((q1.x - q0.x).abs().max((q1.y - q0.y).abs())).max(1.0);
    let stages: Vec<Vec<(Start, usize)>> = EXACT_STAGES
        .iter()
        .map(|stage| {
            stage
                .starts
                .iter()
                .map(|st| {
                    let (c, m) = (chart(st.other_chart), st.mu_factor * mu);
                    let start = match st.kind {
                        StartKind::Step => Start::Step(c, m),
                        StartKind::Iterate => Start::Iterate(c, m),
                        StartKind::Improved => Start::Improved(c, m),
                        // Midpoints perturbed, and random poses in the box
                        // spanned by the query.
                        StartKind::Via => Start::Via(
                            TrailerPose::new(
                                0.5 * (q0.x + q1.x) + rng.uniform(-0.5, 0.5) * span,
                                0.5 * (q0.y + q1.y) + rng.uniform(-0.5, 0.5) * span,
                                q0.theta
                                    + 0.5 * wrap_angle(q1.theta - q0.theta)
                                    + rng.uniform(-0.8, 0.8),
                                rng.uniform(-0.8, 0.8),
                            ),
                            c,
                        ),
                    };
                    (start, st.split)
                })
                .collect()
        })
        .collect();
    let mut attempts = 0;
    let mut best_err = f64::INFINITY;
    let mut reason = "no candidate converged";
    let mut index0 = 0;
    let mut found: Option<Plan> = None;
    for (si, stage) in stages.into_iter().enumerate() {
        if found.is_some() && (more.is_none() || si >= 2) {
            break;
        }
        if found.is_none() {
            check_deadline(opts, best_err)?;
        }
        let refine = plain(opts);
        let results: Vec<Option<Cand>> = crate::par::par_map(&stage, |&(s, k)| {
            if opts.deadline.expired() {
                return None;
            }
            let c0 = start_chain(robot, q0, q1, s, opts.deadline).ok()?;
            let mut pieces = Vec::with_capacity(k * c0.pieces.len());
            for p in &c0.pieces {
                pieces.extend(p.split(k).ok()?);
            }
            let r = refine_with(robot, *q0, *q1, &pieces, &refine).ok()?;
            Some(Cand {
                pieces: r.pieces,
                via: r.via,
                reached: r.reached,
                error: r.error,
                iterations: r.iterations,
            })
        });
        attempts += stage.len();
        // Recompute via points of refined chains and check the limit.
        let mut best: Option<(usize, Cand, f64)> = None;
        let mut others: Vec<(usize, Cand)> = vec![];
        for (i, r) in results.into_iter().enumerate() {
            let Some(mut r) = r else { continue };
            best_err = best_err.min(r.error);
            if r.error > TARGET_ERROR {
                continue;
            }
            if !within_limit(robot, q0, &r.pieces, opts.phi_max) {
                reason = "every converged candidate violates the joint limit";
                continue;
            }
            // The via poses come from refine's verifying simulation.
            if r.via.len() + 1 != r.pieces.len() {
                let mut v = vec![];
                let mut q = *q0;
                for p in &r.pieces[..r.pieces.len() - 1] {
                    q = chain_end(robot, q, std::slice::from_ref(p), SIM_TOL).unwrap_or(q);
                    v.push(q);
                }
                r.via = v;
            }
            let cost: f64 = r.pieces.iter().map(|p| p.weighted_cost(opts.alpha)).sum();
            // Best by (cost, index) among the converged.
            if best.as_ref().is_none_or(|b| cost < b.2) {
                if let Some((j, old, _)) = best.take() {
                    others.push((j, old));
                }
                best = Some((index0 + i, r, cost));
            } else {
                others.push((index0 + i, r));
            }
        }
        index0 += stage.len();
        if let Some(v) = more.as_deref_mut() {
            others.sort_by_key(|o| o.0);
            for (j, r) in others {
                let mut p = finish(robot, q0, q1, opts, r, t0, attempts, j);
                p.stage = Some(si);
                v.push(p);
            }
        }
        if let Some((i, r, _)) = best {
            let mut p = finish(robot, q0, q1, opts, r, t0, attempts, i);
            p.stage = Some(si);
            match (&found, more.as_deref_mut()) {
                (None, _) => found = Some(p),
                (Some(_), Some(v)) => v.push(p),
                (Some(_), None) => {}
            }
        }
    }
    if let Some(p) = found {
        return Ok(p);
    }
    check_deadline(opts, best_err)?;
    Err(PlannerError::Unreached {
        goal: *q1,
        best_error: best_err,
        attempts,
        reason,
    })
}

/// Reparking plan (`x = y = θ = 0` at both ends after the plane motion that
/// puts the start at the origin): the figure-eight search of
/// [`crate::repark`], refined by Newton for [`Method::Exact`] (falling back
/// to [`plan`] when the figure-eight start does not converge).
///
/// # Errors
/// As [`repark`] and [`plan`].
pub fn repark_plan(
    robot: &TrailerRobot,
    phi0: f64,
    phi1: f64,
    opts: &PlanOptions,
) -> Result<Plan, PlannerError> {
    crate::par::warm_up();
    let t0 = Instant::now();
    let q0 = TrailerPose::new(0.0, 0.0, 0.0, phi0);
    let q1 = TrailerPose::new(0.0, 0.0, 0.0, phi1);
    validate_query(robot, &q0, &q1)?;
    validate_options(opts)?;
    check_deadline(opts, f64::INFINITY)?;
    let r = repark(robot, phi0, phi1, opts.coords, opts.alpha)?;
    check_deadline(opts, r.error)?;
    let refine = plain(opts);
    let c = Cand {
        pieces: vec![r.piece],
        via: vec![],
        reached: r.reached,
        error: r.error,
        iterations: 0,
    };
    if opts.method == Method::Optimal {
        let ex = repark_plan(
            robot,
            phi0,
            phi1,
            &PlanOptions {
                method: Method::Exact,
                ..*opts
            },
        )?;
        let mut starts = vec![ex];
        // Exact plans from the figure-eight at other phases.
        if let Ok(ps) =
            crate::repark::figure_eight_pieces(robot, phi0, phi1, opts.coords, opts.alpha, 6)
        {
            let refined = crate::par::par_map(&ps, |p| {
                let pieces = p.split(3).ok()?;
                if opts.deadline.expired() {
                    return None;
                }
                let r = refine_with(robot, q0, q1, &pieces, &refine).ok()?;
                (r.error <= TARGET_ERROR).then_some(r)
            });
            for r in refined.into_iter().flatten() {
                let c = Cand {
                    pieces: r.pieces,
                    via: r.via,
                    reached: r.reached,
                    error: r.error,
                    iterations: r.iterations,
                };
                starts.push(finish(robot, &q0, &q1, opts, c, t0, 1, 0));
            }
        }
        for k in [Coords::Privileged, Coords::Paper] {
            if let Ok(r) = repark(robot, phi0, phi1, k, opts.alpha) {
                let c = Cand {
                    pieces: vec![r.piece],
                    via: vec![],
                    reached: r.reached,
                    error: r.error,
                    iterations: 0,
                };
                starts.push(finish(robot, &q0, &q1, opts, c, t0, 1, 0));
            }
        }
        check_deadline(opts, starts[0].error)?;
        return optimal_plan(starts, opts, t0);
    }
    if opts.method != Method::Exact {
        return Ok(finish(robot, &q0, &q1, opts, c, t0, 1, 0));
    }
    if c.error <= TARGET_ERROR && within_limit(robot, &q0, &c.pieces, opts.phi_max) {
        return Ok(finish(robot, &q0, &q1, opts, c, t0, 1, 0));
    }
    let rf = refine_with(robot, q0, q1, &c.pieces, &refine)?;
    if rf.error <= TARGET_ERROR && within_limit(robot, &q0, &rf.pieces, opts.phi_max) {
        let c = Cand {
            pieces: rf.pieces,
            via: vec![],
            reached: rf.reached,
            error: rf.error,
            iterations: rf.iterations,
        };
        return Ok(finish(robot, &q0, &q1, opts, c, t0, 1, 0));
    }
    let mut p = plan(robot, &q0, &q1, opts)?;
    p.attempts += 1;
    p.candidate += 1;
    p.seconds = t0.elapsed().as_secs_f64();
    Ok(p)
}

/// Is this the end error of a successful exact plan?
pub fn reached(error: f64) -> bool {
    error <= TARGET_ERROR
}

#[allow(dead_code)]
fn _assert_pose_error_used(a: &TrailerPose, b: &TrailerPose) -> f64 {
    pose_error(a, b)
}

impl crate::query::Query {
    /// Plan with `opts` ([`plan()`]).
    ///
    /// ```
    /// use hitch_planner::{PlanOptions, Query};
    /// use hitch_trailer::{TrailerPose, TrailerRobot};
    /// let query = Query::new(
    ///     TrailerRobot::new(1.0, 4.0)?,
    ///     TrailerPose::new(0.0, 0.0, 0.0, 0.3),
    ///     TrailerPose::new(-1.0, 0.5, 0.4, 0.0),
    /// );
    /// let p = query.plan(&PlanOptions::default())?;
    /// assert!(query.error_of(&p.reached) <= 1e-9);
    /// # Ok::<(), hitch_planner::PlannerError>(())
    /// ```
    ///
    /// # Errors
    /// As [`plan()`].
    pub fn plan(&self, opts: &PlanOptions) -> Result<Plan, PlannerError> {
        plan(&self.robot, &self.start, &self.goal, opts)
    }

    /// A reparking plan ([`repark_plan`]) for a query with `x = y = θ = 0`
    /// at both ends ([`crate::Query::reparking`]).
    ///
    /// # Errors
    /// [`PlannerError::InvalidInput`] for a query that is not a reparking;
    /// as [`repark_plan`].
    pub fn repark_plan(&self, opts: &PlanOptions) -> Result<Plan, PlannerError> {
        if !self.is_reparking() {
            return Err(PlannerError::InvalidInput {
                name: "query",
                value: self.goal.x,
                reason: "a reparking has x = y = theta = 0 at both ends",
            });
        }
        repark_plan(&self.robot, self.start.phi, self.goal.phi, opts)
    }
}

/// Step of the scan for sign changes of `u₁` (control time).
const CUSP_SCAN: f64 = 1e-3;
/// Largest quadrature cell of the arc length `s(t) = ∫|u₁| dt`.
const ARC_CELL: f64 = 1e-2;

/// Gauss–Legendre nodes and weights on `[−1, 1]` (5 points: exact for
/// polynomials of degree 9).
const GL5: [(f64, f64); 5] = [
    (0.0, 0.568_888_888_888_888_9),
    (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
    (0.906_179_845_938_664, 0.236_926_885_056_189_1),
];

/// One stretch of constant sign of `u₁`: law segment, time interval,
/// quadrature cells (start times and cumulative arc lengths).
struct ArcStretch {
    seg: usize,
    t0: f64,
    t1: f64,
    cell_t: Vec<f64>,
    cell_s: Vec<f64>,
}

fn abs_u1_integral<C: hitch_trailer::ControlLaw + ?Sized>(
    law: &C,
    seg: usize,
    a: f64,
    b: f64,
) -> f64 {
    let (m, h) = (0.5 * (a + b), 0.5 * (b - a));
    GL5.iter()
        .map(|&(x, w)| w * law.control(seg, m + h * x).0.abs())
        .sum::<f64>()
        * h
}

/// Cell boundaries on `[a, b]` where 5-point Gauss–Legendre of `|u₁|`
/// agrees with its two halves to `1e-13` per unit time (cells of at most
/// [`ARC_CELL`]; at most 2⁴⁰ times finer).
fn arc_cells<C: hitch_trailer::ControlLaw + ?Sized>(
    law: &C,
    seg: usize,
    a: f64,
    b: f64,
) -> Vec<f64> {
    let mut out = vec![a];
    let mut stack = vec![(b, 0u32)];
    let mut lo = a;
    while let Some((hi, depth)) = stack.pop() {
        let m = 0.5 * (lo + hi);
        let whole = abs_u1_integral(law, seg, lo, hi);
        let halves = abs_u1_integral(law, seg, lo, m) + abs_u1_integral(law, seg, m, hi);
        let fine = (whole - halves).abs() <= 1e-13 * (hi - lo) && hi - lo <= ARC_CELL;
        if fine || depth >= 40 || m <= lo || m >= hi {
            out.push(hi);
            lo = hi;
        } else {
            stack.push((hi, depth + 1));
            stack.push((m, depth + 1));
        }
    }
    out
}

impl ArcStretch {
    fn new<C: hitch_trailer::ControlLaw + ?Sized>(law: &C, seg: usize, t0: f64, t1: f64) -> Self {
        let cell_t = if t1 > t0 {
            arc_cells(law, seg, t0, t1)
        } else {
            vec![t0, t1]
        };
        let mut cell_s = Vec::with_capacity(cell_t.len());
        let mut s = 0.0;
        cell_s.push(0.0);
        for w in cell_t.windows(2) {
            s += abs_u1_integral(law, seg, w[0], w[1]);
            cell_s.push(s);
        }
        ArcStretch {
            seg,
            t0,
            t1,
            cell_t,
            cell_s,
        }
    }

    fn length(&self) -> f64 {
        self.cell_s.last().copied().unwrap_or(0.0)
    }

    /// The time at which the arc length from `t0` is `l` (safeguarded
    /// Newton inside the quadrature cell holding `l`).
    fn time_at<C: hitch_trailer::ControlLaw + ?Sized>(&self, law: &C, l: f64) -> f64 {
        if l <= 0.0 {
            return self.t0;
        }
        if l >= self.length() {
            return self.t1;
        }
        let i = self.cell_s.partition_point(|&s| s <= l).saturating_sub(1);
        let (mut a, mut b) = (
            self.cell_t[i],
            self.cell_t[(i + 1).min(self.cell_t.len() - 1)],
        );
        let base = self.cell_s[i];
        let f = |t: f64| base + abs_u1_integral(law, self.seg, self.cell_t[i], t) - l;
        let mut t = 0.5 * (a + b);
        for _ in 0..60 {
            let ft = f(t);
            if ft.abs() <= 1e-15 * (1.0 + l) {
                return t;
            }
            if ft > 0.0 {
                b = t;
            } else {
                a = t;
            }
            if b - a <= 1e-15 * (1.0 + b.abs()) {
                break;
            }
            let d = law.control(self.seg, t).0.abs();
            let newton = t - ft / d;
            t = if d > 0.0 && newton > a && newton < b {
                newton
            } else {
                0.5 * (a + b)
            };
        }
        t
    }
}

/// A trailer robot's motion under `law`, simulated as `traj`, sampled at
/// the arc-length spacing `ds` of the robot's reference point
/// ([`hitch_core::trajectory`]): the stretches are the law's segments cut
/// at the sign changes of `u₁` (found on a scan at step 1e-3 of control
/// time, refined by bisection), `s(t) = ∫|u₁| dt` by 5-point
/// Gauss–Legendre on cells of at most 1e-2, inverted by safeguarded
/// Newton; poses from the simulation's dense output, `κ = u₂/u₁`
/// (infinite where the robot stops and turns, `0` where it rests), the
/// trailer's axle from [`TrailerRobot::hitch_and_axle`].
///
/// # Errors
/// [`TrajectoryError`](hitch_core::trajectory::TrajectoryError): `ds`
/// invalid, too many samples, or a time outside the simulation.
pub fn resample_law<C: hitch_trailer::ControlLaw + ?Sized>(
    robot: &TrailerRobot,
    traj: &hitch_trailer::Trajectory,
    law: &C,
    ds: f64,
) -> Result<hitch_core::trajectory::Trajectory, hitch_core::trajectory::TrajectoryError> {
    use hitch_core::trajectory::{Point, Stretch, TrailerSample, Trajectory};
    let mut parts: Vec<ArcStretch> = vec![];
    let mut gears: Vec<i8> = vec![];
    for seg in 0..law.segments() {
        let (a, b) = law.segment(seg);
        if b.is_nan() || b <= a {
            continue;
        }
        let u1 = |t: f64| law.control(seg, t).0;
        // Probe times: the adaptive cells' ends and midpoints, and a scan
        // at CUSP_SCAN.
        let mut probes: Vec<f64> = vec![];
        let cells = arc_cells(law, seg, a, b);
        for w in cells.windows(2) {
            probes.push(w[0]);
            probes.push(0.5 * (w[0] + w[1]));
        }
        let n = ((b - a) / CUSP_SCAN).ceil().max(1.0) as usize;
        probes.extend((0..n).map(|i| a + (b - a) * i as f64 / n as f64));
        probes.push(b);
        probes.sort_by(f64::total_cmp);
        let mut cuts = vec![a];
        let mut last_sign = 0.0f64;
        let mut last_t = a;
        for &t in &probes {
            let v = u1(t);
            if v != 0.0 {
                let sg = v.signum();
                if last_sign != 0.0 && sg * last_sign < 0.0 {
                    // Bisect the sign change in (last_t, t).
                    let (mut lo, mut hi) = (last_t, t);
                    for _ in 0..80 {
                        let m = 0.5 * (lo + hi);
                        if m <= lo || m >= hi {
                            break;
                        }
                        if u1(m) * last_sign > 0.0 {
                            lo = m;
                        } else {
                            hi = m;
                        }
                    }
                    cuts.push(0.5 * (lo + hi));
                }
                last_sign = sg;
                last_t = t;
            }
        }
        cuts.push(b);
        for w in cuts.windows(2) {
            let st = ArcStretch::new(law, seg, w[0], w[1]);
            let mid = law.control(seg, 0.5 * (w[0] + w[1])).0;
            // The sign over the stretch: of its arc-length-weighted u₁.
            let g = if mid < 0.0 { -1 } else { 1 };
            gears.push(g);
            parts.push(st);
        }
    }
    if parts.is_empty() {
        let (a, _) = law.span();
        parts.push(ArcStretch::new(law, 0, a, a));
        gears.push(1);
    }
    let stretches: Vec<Stretch> = parts
        .iter()
        .zip(&gears)
        .map(|(p, &gear)| Stretch {
            length: p.length(),
            gear,
        })
        .collect();
    let (t_lo, t_hi) = traj.span();
    Trajectory::build(&stretches, ds, |k, l| {
        let p = &parts[k];
        let t = p.time_at(law, l).clamp(t_lo, t_hi);
        let q = traj.pose_at(t)?;
        let (u1, u2) = law.control(p.seg, t);
        let kappa = if u1 != 0.0 {
            u2 / u1
        } else if u2 != 0.0 {
            // Stopped while turning: the sign the heading turns with
            // respect to the gear of the stretch.
            f64::INFINITY * u2.signum() * f64::from(gears[k])
        } else {
            0.0
        };
        let (_, axle) = robot.hitch_and_axle(&q);
        Ok::<_, hitch_trailer::TrailerError>(Point {
            x: q.x,
            y: q.y,
            theta: q.theta,
            kappa,
            trailer: Some(TrailerSample {
                phi: q.phi,
                x: axle[0],
                y: axle[1],
                theta: q.theta + q.phi,
            }),
        })
    })
}

impl Plan {
    /// The plan sampled at the arc-length spacing `ds` of the robot's
    /// reference point, with curvature, gear, `φ` and the trailer's axle
    /// pose per sample ([`resample_law`], [`hitch_core::trajectory`]).
    ///
    /// ```
    /// use hitch_planner::{PlanOptions, Query};
    /// use hitch_trailer::{TrailerPose, TrailerRobot};
    /// let query = Query::new(
    ///     TrailerRobot::new(1.0, 4.0)?,
    ///     TrailerPose::new(0.0, 0.0, 0.0, 0.3),
    ///     TrailerPose::new(-1.0, 0.5, 0.4, 0.0),
    /// );
    /// let plan = query.plan(&PlanOptions::default())?;
    /// let mut tr = plan.resample(0.05)?;
    /// tr.time_parametrize(&Default::default())?;
    /// let end = tr.samples().last().unwrap();
    /// assert!((end.x - plan.reached.x).abs() < 1e-9);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    ///
    /// # Errors
    /// As [`resample_law`]; a plan whose controls cannot be simulated.
    pub fn resample(
        &self,
        ds: f64,
    ) -> Result<hitch_core::trajectory::Trajectory, hitch_core::trajectory::TrajectoryError> {
        let fail = |e: PlannerError| hitch_core::trajectory::TrajectoryError::Evaluation {
            s: 0.0,
            reason: e.to_string(),
        };
        let law = self.law().map_err(fail)?;
        let traj = self.trajectory().map_err(fail)?;
        resample_law(&self.robot, &traj, &law, ds)
    }
}
